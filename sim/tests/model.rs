//! The physics switches of the odometry study (`WorldModel`): each removes
//! its part of the world and nothing else.

use std::path::Path;

use sim::scene::WorldModel;
use sim::{Control, Scene, World};

fn scene() -> Scene {
    Scene::from_yaml(
        "seed: 9\nroad: { width: 14, lanes: 4, pieces: [ { straight: 80 } ] }\nego: { lane: 1, run_length: 60 }\n",
        Path::new("model.yaml"),
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// Accelerates for 2 s; the largest |roll| + |pitch| of the body.
fn tilt_while_accelerating(scene: &Scene) -> f64 {
    let mut world = World::new(scene, 0);
    (0..20)
        .map(|_| {
            world.step(Control { accel: 2.0, steer: 0.0 });
            let b = world.ego_body();
            b.roll.abs() + b.pitch.abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_flat_road_is_level_and_a_body_without_ride_stays_level() {
    let mut s = scene();
    let (x, y) = s.road.to_xy(30.0, -1.75);
    let built = s.ground().height(x, y);
    assert!(built.abs() > 0.01, "the crowned lane is {built} m up");
    assert!(tilt_while_accelerating(&s) > 1e-3, "the ride pitches the body under acceleration");

    s.set_model(WorldModel { crown: false, roughness: false, ..WorldModel::default() });
    let flat = s.ground();
    for (s_, d) in [(5.0, 0.0), (30.0, -1.75), (60.0, 6.0), (40.0, -20.0)] {
        let (x, y) = s.road.to_xy(s_, d);
        assert_eq!(flat.height(x, y), 0.0, "at s {s_} d {d}");
    }
    // The flat ground is still seen.
    let scan = World::new(&s, 0).initial_scan();
    assert!(scan.class.contains(&sim::Class::Ground));

    s.set_model(WorldModel { ride: false, ..WorldModel::default() });
    assert_eq!(tilt_while_accelerating(&s), 0.0);
}
