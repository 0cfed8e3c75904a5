//! A road with grades carries everything on it: the ground, the objects,
//! the traffic and the car.

use std::path::Path;

use sim::shapes::Class;
use sim::{Control, Scene, World};

#[test]
fn a_graded_road_carries_the_car_the_objects_and_the_sensor() {
    let s = Scene::from_yaml(
        "seed: 4\nroad: { width: 14, lanes: 4, pieces: [ { straight: { length: 150, grade: 0.04 } } ] }\nego: { lane: 1, start_s: 20, run_length: 100 }\nobjects:\n  - pole: {}\n    row: { side: left, offset: 7.8, start: 10, end: 140, spacing: 10 }\n  - wall: { length: 120, height: 3 }\n    at: { s: 10, d: -11 }\n",
        Path::new("graded.yaml"),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let mut world = World::new(&s, 0);
    let mut scan = world.initial_scan();
    for _ in 0..40 {
        let v = world.ego.state.speed;
        let (next, events) = world.step(Control { accel: (3.0 - v).clamp(-2.0, 2.0), steer: 0.0 });
        assert!(events.contacts.is_empty(), "the car touches {:?} on the grade", events.contacts);
        scan = next;
    }
    // The car rides on the grade: at its height, pitched by atan(4%).
    let body = world.ego_body();
    let (s_ego, _) = world.ego_frenet();
    let road_z = s.road.height(s_ego);
    assert!(road_z > 0.8, "the road has risen {road_z} m by s {s_ego}");
    assert!((body.z - road_z).abs() < 0.3, "body at z {}, road at {road_z}", body.z);
    assert!((body.pitch.abs() - 0.04f64.atan()).abs() < 0.01, "pitch {}", body.pitch);
    // The poles stand on the ground: none of their returns is below it.
    let mut above_ground: Vec<f64> = Vec::new();
    for i in (0..scan.range.len()).filter(|&i| scan.class[i] == Class::Pole) {
        let [x, y, z] = scan.world_point(i);
        above_ground.push(z - world.ground.height(x, y));
    }
    assert!(above_ground.len() > 50, "{} pole returns", above_ground.len());
    assert!(above_ground.iter().all(|&a| a > -0.05), "a pole return below the ground");
    // And the sweep sees the graded ground ahead as ground, not a wall.
    let ground = (0..scan.range.len()).filter(|&i| scan.class[i] == Class::Ground).count();
    assert!(ground > 2000, "{ground} ground returns");
}
