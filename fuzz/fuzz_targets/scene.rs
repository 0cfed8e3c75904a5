//! Any bytes as a scene file: the parser and the validator refuse them with
//! an error or accept them, and an accepted scene builds its world and
//! casts a sweep. A panic, a hang or an out-of-memory is a finding.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(scene) = sim::Scene::from_yaml(text, Path::new("fuzz.yaml")) else { return };
    let world = sim::World::new(&scene, 0);
    let scan = world.initial_scan();
    assert_eq!(scan.range.len(), scan.rings * scan.columns);
});
