//! The odometry's drift on simulated scans: what must come out of LOAM
//! matching the sweeps, in scenes built to show it.

use std::path::{Path, PathBuf};

use agents::{Action, Agent, AgentFault, Observation};
use drbench::commands::study::{end_error, EndError};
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
    fn name(&self) -> &str {
        "standstill"
    }
    fn reset(&mut self) {}
    fn act(&mut self, _: &Observation) -> Result<Action, AgentFault> {
        Ok(Action { control: Control { accel: -1.0, steer: 0.0 }, ..Default::default() })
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

/// `vc`'s signed end errors on `name` over seeds 0-2, in the true end
/// pose's frame (along the travel, to its left, up).
fn end_errors(name: &str) -> Vec<EndError> {
    (0..3)
        .map(|seed| {
            let out = drive(name, seed);
            let poses = |v: &[drbench::measure::drift::StampedPose]| v.iter().map(|p| p.pose).collect::<Vec<_>>();
            end_error(&poses(&out.groundtruth), &poses(&out.odometry))
        })
        .collect()
}

/// Past a wall with pillars and a row of poles on the benchmark's road
/// (curbs, crown, roughness, the ride), straight and through a 60-degree
/// turn. The ground observes the height in every sweep, so an unbiased
/// odometry ends at the right height but for noise: the seeds' spread is
/// about 1 cm here, and 5 cm is five of it. The odometry before the plane
/// gate sank by 0.08 m (straight, 80 m) and 0.11 m (turn, 95 m) and fails.
#[test]
fn the_height_does_not_drift_past_walls_and_poles() {
    for name in ["bias_straight.yaml", "bias_turn.yaml"] {
        let heights: Vec<f64> = end_errors(name).iter().map(|e| e.height_m).collect();
        let mean = heights.iter().sum::<f64>() / heights.len() as f64;
        assert!(mean.abs() < 0.05, "{name}: height error {mean:+.3} m, seeds {heights:?}");
    }
}

/// The same drives along the road, with square posts (flat faces) where
/// the poles were: the seeds agree to about 1 cm, so an unbiased odometry
/// ends within a few of them of the truth; 0.1% of the distance (8-10 cm)
/// allows that. LOAM's edges at silhouettes (the last return, up to a
/// column step inside the face) end behind by 0.2% (-0.17 m straight, -0.23
/// m in the turn) and fail. Round poles are left out: their visible face
/// moves with the sensor, a bias any LOAM's point-to-line edges share and
/// that the benchmark keeps (docs/odometry-study.md, experiments 7 and 8).
/// The posts replaced the poles after the fix, when the pole scenes still
/// ended 0.23-0.26% behind; the band is the one set before it. The turn
/// passes with room to spare of 14% (-0.082 against 0.095 m).
#[test]
fn the_along_road_error_is_noise_not_bias() {
    for (name, distance) in [("bias_posts_straight.yaml", 80.0), ("bias_posts_turn.yaml", 95.0)] {
        let along: Vec<f64> = end_errors(name).iter().map(|e| e.along_m).collect();
        let mean = along.iter().sum::<f64>() / along.len() as f64;
        assert!(mean.abs() < 0.001 * distance, "{name}: along-road error {mean:+.3} m, seeds {along:?}");
    }
}
