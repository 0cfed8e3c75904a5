//! The range image against the simulator's own organised scans.

use std::path::Path;

use ranker::RangeImage;
use sim::{Control, Scene, World};

#[test]
fn projecting_a_scan_puts_every_point_back_in_its_ring_and_column() {
    let s = Scene::load(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/traffic_curved_road.yaml"))).unwrap();
    let mut world = World::new(&s, 0);
    let mut scan = world.initial_scan();
    for _ in 0..30 {
        scan = world.step(Control { accel: 1.0, steer: 0.05 }).0;
    }
    let image = RangeImage::vlp16();
    let mut checked = 0;
    for i in (0..scan.range.len()).filter(|&i| scan.has_return(i)) {
        let p = scan.points[i].map(f64::from);
        assert_eq!(image.pixel_of(p), (scan.ring_of(i), scan.column_of(i)), "point {i}");
        checked += 1;
    }
    assert!(checked > 10_000, "{checked}");
    // The whole projection reproduces the organised ranges exactly.
    let projected =
        image.project((0..scan.range.len()).filter(|&i| scan.has_return(i)).map(|i| scan.points[i].map(f64::from)));
    for i in 0..scan.range.len() {
        assert!(
            (projected.range[i] - scan.range[i]).abs() < 1e-4,
            "pixel {i}: {} vs {}",
            projected.range[i],
            scan.range[i]
        );
    }
    // The organised sweep placed pixel by pixel (`range_image_of`) is the
    // same image and labels, to the bit, as the point-by-point projection.
    let returns = || (0..scan.range.len()).filter(|&i| scan.has_return(i));
    let general =
        RangeImage::vlp16().project_labelled(returns().map(|i| (scan.points[i].map(f64::from), scan.class[i])));
    assert_eq!(agents::ours::range_image_of(&scan), general);
    let px = projected.normalized(45.0);
    assert!(px.iter().all(|v| (0.0..=1.0).contains(v)));
    assert!(px.iter().filter(|v| **v == 0.0).count() >= scan.range.iter().filter(|r| **r == 0.0).count());
}

#[test]
fn left_is_the_first_half_and_straight_ahead_is_column_900() {
    let image = RangeImage::vlp16();
    assert_eq!(image.pixel_of([10.0, 0.001, 0.0]).1, 899);
    assert_eq!(image.pixel_of([10.0, -0.001, 0.0]).1, 900);
    assert!(image.pixel_of([0.0, 5.0, 0.0]).1 < 900);
    assert!(image.pixel_of([0.0, -5.0, 0.0]).1 >= 900);
    assert_eq!(image.pixel_of([10.0, 0.0, 10.0 * 15f64.to_radians().tan()]).0, 0);
    assert_eq!(image.pixel_of([10.0, 0.0, -10.0]).0, 15, "clamped below the bottom beam");
}
