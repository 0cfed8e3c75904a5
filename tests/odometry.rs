//! The odometry's drift on simulated scans: what must come out of LOAM
//! matching the sweeps, in scenes built to show it.

use std::path::{Path, PathBuf};

use agents::{Action, Agent, Observation};
use drbench::episode::{run_episode, EpisodeOutput};
use sim::{Control, Scene};

fn scene(name: &str) -> Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/scenes").join(name);
    Scene::load(Path::new(&path)).unwrap()
}

fn drive(name: &str, seed: u64) -> EpisodeOutput {
    let mut vc = agents::by_name("vc", None).unwrap();
    run_episode(&scene(name), vc.as_mut(), seed)
}

/// Brakes to a stop and stays there.
struct Standstill;
impl Agent for Standstill {
    fn name(&self) -> &'static str {
        "standstill"
    }
    fn reset(&mut self) {}
    fn act(&mut self, _: &Observation) -> Action {
        Action { control: Control { accel: -1.0, steer: 0.0 }, ..Default::default() }
    }
}

#[test]
fn a_standing_ego_stays_within_a_few_centimetres() {
    // No traffic: a passing car would be taken for moving world.
    let mut s = scene("poles_rows.yaml");
    s.spec.ego.time_limit = Some(8.0);
    let out = run_episode(&s, &mut Standstill, 0);
    assert_eq!(out.odometry.len(), 81);
    assert!(out.metrics.ape_m.max < 0.03, "standing still drifted {:?}", out.metrics.ape_m);
}

#[test]
fn a_drive_past_dense_poles_ends_with_a_small_error() {
    let out = drive("poles_rows.yaml", 0);
    assert!(out.metrics.finished);
    // 45 m: a few decimetres at most (LOAM on KITTI drifts about 1%).
    assert!(out.metrics.final_error_m < 0.45, "{:?}", out.metrics);
    assert!(out.metrics.ape_m.rmse < 0.3, "{:?}", out.metrics.ape_m);
    assert!(out.metrics.ape_m.max > 0.0, "an error of exactly zero would mean the odometry saw the truth");
}

#[test]
fn a_smooth_corridor_loses_the_motion_along_the_road() {
    let corridor = drive("corridor.yaml", 0);
    let poles = drive("poles_rows.yaml", 0);
    let (gt, est) = (corridor.groundtruth.last().unwrap().pose, corridor.odometry.last().unwrap().pose);
    let err = gt.translation.vector - est.translation.vector;
    // The road runs along x: the error is almost all along it.
    assert!(err.x.abs() > 10.0 * err.y.abs().max(err.z.abs()), "error {err:?}");
    assert!(err.x.abs() > 5.0, "the corridor should not be observable along the road: {err:?}");
    // LOAM's degeneracy measure collapses there.
    let (c, p) = (corridor.metrics.median_min_eigenvalue, poles.metrics.median_min_eigenvalue);
    assert!(c < 0.2 * p, "smallest eigenvalue {c} in the corridor against {p} among poles");
    // And its direction is translation along the road.
    let d = corridor.diagnostics[corridor.diagnostics.len() / 2].min_eigenvector;
    assert!(d[3].abs() > 0.9, "degenerate direction {d:?}");
}

#[test]
fn porous_canopies_drift_more_than_the_same_trees_made_solid() {
    let mean = |name: &str| (0..2).map(|seed| drive(name, seed).metrics.ape_m.mean).sum::<f64>() / 2.0;
    let (porous, solid) = (mean("trees_porous.yaml"), mean("trees_solid.yaml"));
    assert!(porous > 1.5 * solid, "porous {porous} m against solid {solid} m");
}
