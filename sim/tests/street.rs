//! Street clutter as the sensor sees it: parked cars, a row of places with
//! gaps, fences' pickets, a lamp's arm
//! over the road, bins, bollards and bushes.

use std::path::Path;

use sim::layout::static_primitives;
use sim::shapes::Class;
use sim::{Scan, Scene, World};

/// A scene on a straight 100 m road (14 m wide) with `objects`, seen by an
/// exact ray caster.
fn scene(objects: &str) -> Scene {
    let yaml = format!(
        "seed: 5\nroad: {{ width: 14, lanes: 4, pieces: [ {{ straight: 100 }} ] }}\nego: {{ lane: 1, run_length: 50 }}\n\
         sensor: {{ beam_divergence: 0, range_noise_sigma: 0, dropout_probability: 0 }}\nobjects:\n{objects}"
    );
    Scene::from_yaml(&yaml, Path::new("street.yaml")).unwrap_or_else(|e| panic!("{e}\n{yaml}"))
}

/// The returns of `class` as (s, d, z) in the road's frame.
fn returns(scene: &Scene, scan: &Scan, class: Class) -> Vec<[f64; 3]> {
    (0..scan.range.len())
        .filter(|&i| scan.has_return(i) && scan.class[i] == class)
        .map(|i| {
            let w = scan.world_point(i);
            let (s, d) = scene.road.to_frenet(w[0], w[1]);
            [s, d, w[2]]
        })
        .collect()
}

#[test]
fn a_parked_car_is_seen_beside_the_road_as_structure() {
    let s = scene("  - parked_car: {}\n    at: { s: 12, d: -8 }\n");
    let scan = World::new(&s, 0).initial_scan();
    let car = returns(&s, &scan, Class::ParkedCar);
    assert!(car.len() > 100, "{} returns off the car", car.len());
    for [along, d, z] in &car {
        // 4.3 x 1.8 x 1.45 m centred 8 m right, on the 0.15 m sidewalk.
        assert!((9.8..=14.2).contains(along) && (-8.95..=-7.05).contains(d), "a car return at s {along}, d {d}");
        assert!((0.14..=1.61).contains(z), "a car return {z} m up");
    }
    // Its cabin stands above its beltline: returns up to the roof.
    assert!(car.iter().any(|p| p[2] > 1.3), "nothing seen of the cabin");
    // It is structure, not traffic: the world has no vehicle.
    assert!(returns(&s, &scan, Class::Vehicle).is_empty());
}

#[test]
fn a_row_of_parking_places_holds_cars_with_gaps_drawn_from_the_seed() {
    let cars = |occupancy: f64| {
        let s = scene(&format!(
            "  - parked_car: {{ occupancy: {occupancy} }}\n    row: {{ side: right, offset: 8, start: 5, end: 95, spacing: 6 }}\n"
        ));
        // Six boxes to a car.
        static_primitives(&s).iter().filter(|p| p.class == Class::ParkedCar).count() / 6
    };
    assert_eq!(cars(1.0), 16);
    assert_eq!(cars(0.0), 0);
    let some = cars(0.6);
    assert!((5..=14).contains(&some), "{some} of 16 places hold a car at occupancy 0.6");
    assert_eq!(some, cars(0.6), "the same scene seed draws the same gaps");
}

#[test]
fn a_picket_fence_returns_more_than_a_railing_and_lets_the_wall_behind_be_seen() {
    let fence = |pickets: &str| {
        let s = scene(&format!(
            "  - fence: {{ length: 40, height: 1.2{pickets} }}\n    at: {{ s: 0, d: -8 }}\n  - wall: {{ length: 40, height: 3 }}\n    at: {{ s: 0, d: -11 }}\n"
        ));
        let scan = World::new(&s, 0).initial_scan();
        let fence = returns(&s, &scan, Class::Fence);
        for [_, d, z] in &fence {
            assert!((-8.07..=-7.99).contains(d) && *z <= 1.21, "a fence return at d {d}, z {z}");
        }
        let behind = returns(&s, &scan, Class::Wall).iter().filter(|p| p[2] < 1.1).count();
        (fence.len(), behind)
    };
    let (railing, behind_railing) = fence("");
    let (pickets, behind_pickets) = fence(", picket_spacing: 0.12");
    assert!(railing > 20 && pickets > 2 * railing, "{railing} returns off the railing, {pickets} off the pickets");
    assert!(behind_pickets > 50 && behind_pickets < behind_railing, "{behind_railing} / {behind_pickets} behind");
}

#[test]
fn a_lamp_reaches_over_the_road_above_the_traffic_and_furniture_stands_on_the_sidewalk() {
    let s = scene(
        "  - lamp: { arm: 2 }\n    at: { s: 15, d: -7.5 }\n  - bin: {}\n    at: { s: 8, d: -8 }\n  \
         - bollard: {}\n    at: { s: 10, d: 7.6 }\n  - bush: {}\n    at: { s: 14, d: 9 }\n",
    );
    let prims = static_primitives(&s);
    // The arm and the head reach to 5.5 m from the centreline, at 8 m.
    let over_road = prims.iter().filter(|p| p.class == Class::Pole && p.shape.bounds().2[0] > 7.7).count();
    assert_eq!(over_road, 2, "the arm and the head above the road");
    let scan = World::new(&s, 0).initial_scan();
    let furniture = returns(&s, &scan, Class::Furniture);
    assert!(
        furniture.iter().any(|p| p[1] < 0.0) && furniture.iter().any(|p| p[1] > 0.0),
        "the bin and the bollard seen"
    );
    assert!(furniture.iter().all(|p| p[2] <= 1.01), "nothing of them above 1 m");
    let bush = returns(&s, &scan, Class::Hedge);
    for [along, d, z] in &bush {
        let r = ((along - 14.0).powi(2) + (d - 9.0).powi(2) + (z - 0.8).powi(2)).sqrt();
        assert!(r <= 0.81, "a bush return {r} m from its centre");
    }
    assert!(bush.len() > 10, "{} returns off the bush", bush.len());
}
