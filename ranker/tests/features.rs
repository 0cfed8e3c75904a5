//! From the explanation map to feature pixels: the selection's masks, side
//! and sector, the height above the local ground it filters by, and the
//! deletion test of what it chose.

use burn::prelude::*;
use ranker::evaluation::deletion::deletion;
use ranker::inference::features::vehicle_pixels;
use ranker::inference::ground::heights_above_ground;
use ranker::inference::network::{HeadKind, Ranker, COLUMNS, ROWS};
use ranker::{select, DriftRanker, PixelFacts, RangeImage, Selection, SelectionConfig};
use sim::Class;

#[test]
fn selection_masks_traffic_keeps_the_stronger_half_and_drops_empty_pixels() {
    let (rows, columns) = (4, 20);
    let mut map = vec![0.1f32; rows * columns];
    let mut classes = vec![Class::Pole; rows * columns];
    // Right half is stronger overall; its strongest pixel has no return and
    // one strong pixel sits next to traffic.
    for r in 0..rows {
        for c in 10..20 {
            map[r * columns + c] = 0.5;
        }
    }
    map[columns + 15] = 1.0;
    classes[columns + 15] = Class::None;
    map[2 * columns + 12] = 0.9;
    classes[2 * columns + 13] = Class::Vehicle;
    map[3 * columns + 18] = 0.8;
    let heights = vec![1.0f32; rows * columns];
    let traffic = vehicle_pixels(&classes);
    let facts = PixelFacts { columns, classes: &classes, heights: &heights, traffic: &traffic };
    let config = SelectionConfig { top_k: 3, traffic_dilation: [3, 3], ..SelectionConfig::reference() };
    let s = select(&map, facts, &config, None);
    assert!(!s.left);
    assert_eq!(s.pixels[0], 3 * columns + 18, "no-return and traffic pixels never chosen: {:?}", s.pixels);
    assert!(s.pixels.iter().all(|&p| p % columns >= 10 && p != columns + 15 && p != 2 * columns + 12));
    assert_eq!(s.pixels.len(), 3);
    assert!(s.pixels.iter().all(|p| s.candidates.contains(p)));
    assert!(!s.candidates.contains(&(columns + 15)) && !s.candidates.contains(&(2 * columns + 12)));
}

/// drbench's selection: nothing low, nothing behind, and a side kept until
/// the other is clearly stronger.
#[test]
fn selection_drops_low_and_rear_pixels_and_holds_its_side() {
    let (rows, columns) = (2, 40);
    let classes = vec![Class::Pole; rows * columns];
    // Columns 0..10 and 30..40 look backwards (|azimuth| > 90 deg).
    let forward = |c: usize| (10..30).contains(&c);
    let mut map = vec![0.2f32; rows * columns];
    let mut heights = vec![1.0f32; rows * columns];
    map[5] = 1.0; // strongest, but behind
    map[12] = 0.9; // forward left, but on the road surface
    heights[12] = 0.1;
    map[columns + 14] = 0.7; // forward left, high
    heights[columns + 3] = f32::NAN; // no height known: never a feature
    let config = SelectionConfig { top_k: 1, traffic_dilation: [1, 1], ..SelectionConfig::default() };
    let traffic = vec![false; rows * columns];
    let facts = PixelFacts { columns, classes: &classes, heights: &heights, traffic: &traffic };
    let s = select(&map, facts, &config, None);
    assert!(s.left);
    assert_eq!(s.pixels, vec![columns + 14]);
    assert!(s.candidates.iter().all(|&i| forward(i % columns) && heights[i] >= 0.3), "{:?}", s.candidates);
    // The reference keeps the whole half and the road.
    let reference = SelectionConfig { top_k: 1, traffic_dilation: [1, 1], ..SelectionConfig::reference() };
    assert_eq!(select(&map, facts, &reference, None).pixels, vec![5]);

    // Hysteresis: the right side a little stronger does not take the
    // target from the left; clearly stronger does.
    let side_sums = |right: f32| {
        let mut map = vec![0.0f32; rows * columns];
        for r in 0..rows {
            for c in 10..20 {
                map[r * columns + c] = 1.0;
            }
            for c in 20..30 {
                map[r * columns + c] = right;
            }
        }
        map
    };
    let heights = vec![1.0f32; rows * columns];
    let facts = PixelFacts { columns, classes: &classes, heights: &heights, traffic: &traffic };
    let chosen_ok = |map: &[f32], previous: Option<bool>| select(map, facts, &config, previous).left;
    let slightly = side_sums(1.1);
    assert!(!chosen_ok(&slightly, None), "without a side before, the stronger wins");
    assert!(chosen_ok(&slightly, Some(true)), "10% stronger does not pass a 25% margin");
    assert!(!chosen_ok(&side_sums(1.3), Some(true)));
    assert!(!chosen_ok(&side_sums(0.9), Some(false)), "nor the other way");
}

/// A pixel's height above the ground, on a road that climbs at 5% ahead
/// with a wall 4 m tall 5 m to the left, the sensor level and 1.75 m up: every road
/// pixel is ground (height 0), and the wall stands at its true height above
/// the road at its foot.
#[test]
fn heights_above_ground_follow_a_graded_road_and_stand_a_wall_on_it() {
    let image = RangeImage::vlp16();
    let (grade, mount, wall_y) = (0.05f64, 1.75f64, 5.0f64);
    let ground_z = |x: f64| -mount + grade * x;
    // Each pixel's ray (sensor frame) cast at the road and the wall.
    let mut range = vec![0.0f32; ROWS * COLUMNS];
    let mut truth = vec![f64::NAN; ROWS * COLUMNS];
    for r in 0..ROWS {
        for c in 0..COLUMNS {
            let d = image.point_of(r, c, 1.0);
            // Road: z = -mount + grade x along the ray t d.
            let t_road = {
                let denominator = d[2] - grade * d[0];
                if denominator < 0.0 {
                    -mount / denominator
                } else {
                    f64::INFINITY
                }
            };
            // The wall is 4 m tall: a ray over its top goes on.
            let t_wall = if d[1] > 0.0 { wall_y / d[1] } else { f64::INFINITY };
            let t_wall = if t_wall * d[2] - ground_z(t_wall * d[0]) < 4.0 { t_wall } else { f64::INFINITY };
            let (t, on_wall) = if t_wall < t_road { (t_wall, true) } else { (t_road, false) };
            if t < 90.0 {
                range[r * COLUMNS + c] = t as f32;
                truth[r * COLUMNS + c] = if on_wall { t * d[2] - ground_z(t * d[0]) } else { 0.0 };
            }
        }
    }
    let heights = heights_above_ground(&RangeImage { range, ..image });
    let (mut road, mut wall, mut close) = (0usize, 0usize, 0usize);
    for i in 0..ROWS * COLUMNS {
        match (truth[i], heights[i]) {
            (t, h) if t.is_nan() => assert!(h.is_nan(), "pixel {i}: no return, height {h}"),
            (0.0, h) => {
                assert!(h.abs() < 0.05, "road pixel {i} ({}, {}): height {h}", i / COLUMNS, i % COLUMNS);
                road += 1;
            }
            (t, h) if t > 0.3 => {
                let h = h as f64;
                // Never much higher than it is (0.1 m + 5%: the wall's foot in
                // the lowest beam tilts the ground plane a little, and the
                // grade is continued from the last ground return). Lower by at
                // most what one ring step allows: far off, a wall's foot
                // between two rings 3 m apart can pass the 10 deg slope
                // test as ground, and the wall is then measured from it.
                assert!(h < t + 0.1 + 0.05 * t && h > t - 0.6, "wall pixel {i}: height {h}, true {t}");
                close += ((h - t).abs() < 0.1 + 0.05 * t) as usize;
                wall += 1;
            }
            _ => {}
        }
    }
    assert!(road > 5000 && wall > 1000, "{road} road and {wall} wall pixels");
    assert!(close * 10 >= wall * 9, "{close} of {wall} wall pixels within 0.1 m + 5% of their height");
}

#[test]
fn the_deletion_test_removes_what_it_says() {
    let device = Device::flex();
    let ranker = DriftRanker::new(&Ranker::seeded(HeadKind::Sectors, 5, &device));
    let image: Vec<f32> = (0..ROWS * COLUMNS).map(|i| ((i * 7919) % 1000) as f32 / 2000.0).collect();
    let z = ranker.rank(&[&image])[0];
    let nothing = Selection { left: true, pixels: vec![], candidates: vec![1, 2, 3], left_sum: 1.0, right_sum: 0.0 };
    let d = deletion(&ranker, &image, COLUMNS, &nothing, &[0]);
    assert_eq!((d.rank, d.chosen, d.random), (z, 0.0, 0.0), "no pixel chosen, none removed");
    // One chosen pixel: the random draw takes one candidate too; removing
    // a half changes the rank.
    let one = Selection { pixels: vec![10], candidates: vec![10, 20], ..nothing };
    let d = deletion(&ranker, &image, COLUMNS, &one, &[0]);
    let without = |i: usize| {
        let mut im = image.clone();
        im[i] = 0.0;
        ranker.rank(&[&im])[0] - z
    };
    assert_eq!(d.chosen, without(10));
    assert!(d.random == without(10) || d.random == without(20), "{d:?}");
    assert!(d.chosen_half != 0.0 && d.other_half != 0.0 && d.chosen_half != d.other_half, "{d:?}");
}
