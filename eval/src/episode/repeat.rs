//! Seeds as repeat drives. Drift depends on the exact path: a start moved by
//! less than a sweep's travel spreads `vc`'s APE several times more than the
//! sensor's noise does (docs/notes/2026-12-24-repeat-drives.md). So a
//! benchmark seed, like a real repeat drive, starts the ego a random fraction
//! of a sweep's travel further along the road; every agent of a seed starts
//! at the same place, so agents stay paired by seed.

use sim::Scene;

/// How far the ego travels in one sweep at its desired speed (m): the
/// spacing of a drive's sweeps along the road, at most 2 m in a valid scene.
pub fn sweep_travel_m(scene: &Scene) -> f64 {
    scene.spec.ego.v_des * scene.lidar.period
}

/// How much further along the road than the scene's `ego.start_s` seed
/// `seed` starts (m): uniform in [0, one sweep's travel), keyed by the
/// scene's own seed and the episode's.
pub fn start_phase_m(scene: &Scene, seed: u64) -> f64 {
    util::KeyedRng::new(&[scene.spec.seed, seed, 0x9E7_D81E]).range(0.0, sweep_travel_m(scene))
}

/// The scene as seed `seed` drives it: its start moved by `phase_m` (m).
/// A valid scene keeps 5 m of road past its run, more than a sweep's travel.
pub fn moved_start(scene: &Scene, phase_m: f64) -> Scene {
    let mut moved = scene.clone();
    moved.spec.ego.start_s += phase_m;
    moved
}

/// The scene as `drbench run` drives seed `seed`, and how far its start
/// moved (m, rounded as `metrics.json` writes it): the seed's repeat drive,
/// or the scene's exact start with `exact_phase`.
pub fn seed_drive(scene: &Scene, seed: u64, exact_phase: bool) -> (Scene, f64) {
    let phase_m = if exact_phase { 0.0 } else { start_phase_m(scene, seed) };
    (moved_start(scene, phase_m), util::round(phase_m, 6))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phases_cover_one_sweep_and_depend_on_the_seed_only() {
        let scene = Scene::load(std::path::Path::new("scenes/alternating_sides.yaml")).unwrap();
        let travel = sweep_travel_m(&scene);
        let phases: Vec<f64> = (0..200).map(|s| start_phase_m(&scene, s)).collect();
        assert!(phases.iter().all(|&p| (0.0..travel).contains(&p)), "{phases:?}");
        // Spread over the sweep, not stuck at one place.
        let (lo, hi) = phases.iter().fold((f64::MAX, f64::MIN), |(l, h), &p| (l.min(p), h.max(p)));
        assert!(lo < 0.1 * travel && hi > 0.9 * travel, "{lo} {hi} of {travel}");
        assert_eq!(start_phase_m(&scene, 7), start_phase_m(&scene, 7));
        let moved = moved_start(&scene, phases[3]);
        assert_eq!(moved.spec.ego.start_s, scene.spec.ego.start_s + phases[3]);
        assert_eq!(moved.content_hash, scene.content_hash);
    }
}
