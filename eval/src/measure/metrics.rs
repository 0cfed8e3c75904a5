//! An episode's results: the deterministic metrics (`metrics.json`) and the
//! wall-clock timing kept apart from them (`timing.json`).

use std::time::Instant;

use odometry::Diagnostics;
use serde::{Deserialize, Serialize};
use sim::Scene;

use crate::measure::drift::{self, round, ErrorStats, Pose, StampedPose};
use crate::measure::tally::Tally;

/// The deterministic outcome of an episode (`metrics.json`): the same
/// inputs and seeds give the same bytes, whatever the thread count.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EpisodeMetrics {
    /// The scene's name.
    pub scene: String,
    /// The agent's name.
    pub agent: String,
    /// The episode seed.
    pub seed: u64,
    /// FNV-1a hash of the scene file's bytes, and the drbench version that
    /// ran it, to tell a stale episode on resume.
    pub scene_hash: String,
    /// The drbench version and commit that ran it (`crate::VERSION`).
    pub drbench_version: String,
    /// How much further along the road than the scene's `ego.start_s` the
    /// ego started (m): the seed's repeat drive (`repeat::start_phase_m`),
    /// 0 with `run --exact-phase`.
    #[serde(default)]
    pub start_phase_m: f64,
    /// The spacing of the scene's pole rows (m), where the scene is a point
    /// of the pole-spacing ablation (`ablation: pole_spacing`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pole_spacing_m: Option<f64>,
    /// The run length was covered.
    pub finished: bool,
    /// The agent's fault that ended the episode early (an external agent
    /// that crashed, hung or replied nonsense); the summary's means leave
    /// such episodes out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
    /// Frames stepped.
    pub frames: u64,
    /// Simulated time when the episode ended (s).
    pub sim_time_s: f64,
    /// Simulated time to cover the run length, if it was covered.
    pub time_to_finish_s: Option<f64>,
    /// Distance along the road to cover (m).
    pub run_length_m: f64,
    /// Distance covered along the road (m).
    pub progress_m: f64,
    /// DRL: distance actually driven to cover the run length (m): the
    /// control cost. Up to the cut if the episode did not finish.
    pub drl_m: f64,
    /// Collision events (onsets of contact with anything solid).
    pub collisions: u32,
    /// Classes of what was hit, in order of first contact.
    pub collision_classes: Vec<String>,
    /// Smallest distance from the ego's body to a traffic vehicle (m).
    pub min_traffic_clearance_m: Option<f64>,
    /// Times the body's footprint left the carriageway, and time off it (s).
    pub road_departures: u32,
    /// Time the footprint spent off the carriageway (s).
    pub time_off_road_s: f64,
    /// Mean speed: DRL over the time to finish, or over the whole time (m/s).
    pub mean_speed_mps: f64,
    /// Largest |d| of the rear axle (m).
    pub max_abs_d_m: f64,
    /// Drift of the odometry: APE per frame without alignment (both start
    /// at the same pose), the same after Umeyama SE(3) alignment, RPE over
    /// 10 m of travel, and the final error in percent of the distance driven.
    pub ape_m: ErrorStats,
    /// The headline: APE in the ground plane (xy) per frame, no alignment,
    /// as the paper measures it (m).
    #[serde(default)]
    pub ape_xy_m: ErrorStats,
    /// APE after Umeyama SE(3) alignment (m).
    pub ape_aligned_m: ErrorStats,
    /// RPE over 10 m of travelled path (m).
    pub rpe_10m_m: ErrorStats,
    /// Distance between the true and estimated end positions (m).
    pub final_error_m: f64,
    /// Final error in percent of the distance driven.
    pub drift_pct: f64,
    /// Median over sweeps of LOAM's degeneracy measure, and the sweeps with
    /// a degenerate direction.
    pub median_min_eigenvalue: f64,
    /// Sweeps with at least one degenerate direction.
    pub degenerate_sweeps: u64,
    /// Sweeps whose registration failed (too few matches, a singular or
    /// non-finite system) and kept the constant-velocity prediction, and input
    /// points dropped as non-finite (see odometry.csv).
    #[serde(default)]
    pub odometry_failed_sweeps: u64,
    /// Input points the odometry dropped as non-finite.
    #[serde(default)]
    pub odometry_dropped_points: u64,
    /// FNV-1a hash of the ranker model file `ours` ran (none for the others),
    /// so that resuming with another model redoes its episodes.
    #[serde(default)]
    pub model_hash: Option<String>,
    /// An external agent's command line, and the FNV-1a of it and of the
    /// files it names (`ExternalSpec::fingerprint`), so that resuming after
    /// the agent changed redoes its episodes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub agent_command: Option<String>,
    /// The fingerprint of a non-built-in agent: an external agent's command and
    /// files, a reference's oracle file, a custom agent's version.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub agent_hash: Option<String>,
}

/// Wall-clock cost per frame (`timing.json`): not reproducible, so kept
/// apart from the metrics.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct EpisodeTiming {
    /// Simulator (vehicle, traffic, rapier, lidar sweep) per frame, ms.
    pub sim_ms_median: f64,
    /// Simulator per frame, mean (ms).
    pub sim_ms_mean: f64,
    /// Odometry per sweep, ms.
    pub odometry_ms_median: f64,
    /// Odometry per sweep, mean (ms).
    pub odometry_ms_mean: f64,
    /// Agent per frame, median (ms).
    pub agent_ms_median: f64,
    /// Agent per frame, mean (ms).
    pub agent_ms_mean: f64,
    /// The episode's wall time (s).
    pub wall_s: f64,
}

impl EpisodeTiming {
    /// The field-wise mean over episodes (all zero for none).
    pub fn mean<'a>(all: impl IntoIterator<Item = &'a EpisodeTiming>) -> EpisodeTiming {
        let (mut m, mut n) = (EpisodeTiming::default(), 0usize);
        for t in all {
            m.sim_ms_median += t.sim_ms_median;
            m.sim_ms_mean += t.sim_ms_mean;
            m.odometry_ms_median += t.odometry_ms_median;
            m.odometry_ms_mean += t.odometry_ms_mean;
            m.agent_ms_median += t.agent_ms_median;
            m.agent_ms_mean += t.agent_ms_mean;
            m.wall_s += t.wall_s;
            n += 1;
        }
        let k = 1.0 / n.max(1) as f64;
        EpisodeTiming {
            sim_ms_median: m.sim_ms_median * k,
            sim_ms_mean: m.sim_ms_mean * k,
            odometry_ms_median: m.odometry_ms_median * k,
            odometry_ms_mean: m.odometry_ms_mean * k,
            agent_ms_median: m.agent_ms_median * k,
            agent_ms_mean: m.agent_ms_mean * k,
            wall_s: m.wall_s * k,
        }
    }
}

/// What an episode leaves to be measured: the tally's counts and the drift of
/// the odometry against the truth (sensor poses at each frame's end).
pub struct EpisodeTrace<'a> {
    /// The scene driven.
    pub scene: &'a Scene,
    /// The agent's name.
    pub agent: &'a str,
    /// The episode seed.
    pub seed: u64,
    /// Frames stepped.
    pub frames: u64,
    /// Simulated time at the end (s).
    pub sim_time_s: f64,
    /// Progress and safety counts.
    pub tally: &'a Tally,
    /// True sensor poses, one per frame's end.
    pub groundtruth: &'a [StampedPose],
    /// The odometry's sensor poses at the same times.
    pub odometry: &'a [StampedPose],
    /// The odometry's diagnostics per sweep.
    pub diagnostics: &'a [Diagnostics],
}

impl EpisodeMetrics {
    /// The metrics of `trace`, rounded so they print without float noise.
    pub fn of(trace: &EpisodeTrace) -> EpisodeMetrics {
        let (scene, tally, sim_time) = (trace.scene, trace.tally, trace.sim_time_s);
        let truth: Vec<Pose> = trace.groundtruth.iter().map(|p| p.pose).collect();
        let est: Vec<Pose> = trace.odometry.iter().map(|p| p.pose).collect();
        let ape = ErrorStats::of(&drift::ape_errors(&truth, &est));
        let ape_xy = ErrorStats::of(&drift::ape_xy_errors(&truth, &est));
        let ape_aligned = ErrorStats::of(&drift::ape_errors(&truth, &drift::align(&truth, &est)));
        let rpe = ErrorStats::of(&drift::rpe_errors(&truth, &est, 10.0));
        let final_error = (truth[truth.len() - 1].translation.vector - est[est.len() - 1].translation.vector).norm();
        let driven = drift::path_length(&truth);
        let diagnostics = trace.diagnostics;
        // The first two sweeps have no map to be degenerate against.
        let eig: Vec<f64> = diagnostics.iter().skip(2).map(|d| d.min_eigenvalue).filter(|e| e.is_finite()).collect();
        let ego = &scene.spec.ego;
        EpisodeMetrics {
            scene: scene.name.clone(),
            agent: trace.agent.to_string(),
            seed: trace.seed,
            scene_hash: format!("{:016x}", scene.content_hash),
            drbench_version: crate::VERSION.to_string(),
            pole_spacing_m: scene.spec.pole_spacing_m(),
            finished: tally.time_to_finish_s.is_some(),
            frames: trace.frames,
            sim_time_s: round(sim_time, 3),
            time_to_finish_s: tally.time_to_finish_s.map(|t| round(t, 3)),
            run_length_m: ego.run_length,
            progress_m: round(tally.progress_m, 4),
            drl_m: round(tally.drl_m, 4),
            collisions: tally.collisions,
            collision_classes: tally.collision_classes.clone(),
            min_traffic_clearance_m: tally.min_traffic_clearance_m.map(|c| round(c, 4)),
            road_departures: tally.road_departures,
            time_off_road_s: round(tally.time_off_road_s, 3),
            mean_speed_mps: round(
                if sim_time > 0.0 { tally.drl_m / tally.time_to_finish_s.unwrap_or(sim_time) } else { 0.0 },
                4,
            ),
            max_abs_d_m: round(tally.max_abs_d_m, 4),
            ape_m: ape.rounded(4),
            ape_xy_m: ape_xy.rounded(4),
            ape_aligned_m: ape_aligned.rounded(4),
            rpe_10m_m: rpe.rounded(4),
            final_error_m: round(final_error, 4),
            drift_pct: round(if driven > 0.0 { 100.0 * final_error / driven } else { 0.0 }, 3),
            median_min_eigenvalue: round(ErrorStats::of(&eig).median, 3),
            degenerate_sweeps: diagnostics.iter().filter(|d| d.degenerate_directions > 0).count() as u64,
            odometry_failed_sweeps: diagnostics.iter().filter(|d| d.map_status.is_failure()).count() as u64,
            odometry_dropped_points: diagnostics.iter().map(|d| d.dropped_points as u64).sum(),
            start_phase_m: 0.0,
            model_hash: None,
            failure: None,
            agent_command: None,
            agent_hash: None,
        }
    }
}

/// Wall-clock samples of the stages of an episode (ms), per frame.
#[derive(Clone, Debug, Default)]
pub struct StageTimes {
    /// Simulator step per frame (ms).
    pub sim_ms: Vec<f64>,
    /// Agent per frame (ms).
    pub agent_ms: Vec<f64>,
    /// Odometry per sweep (ms).
    pub odometry_ms: Vec<f64>,
}

impl StageTimes {
    /// Runs `f`, adding its wall time (ms) to `samples`.
    pub fn time<T>(samples: &mut Vec<f64>, f: impl FnOnce() -> T) -> T {
        let t = Instant::now();
        let out = f();
        samples.push(t.elapsed().as_secs_f64() * 1e3);
        out
    }

    /// Medians and means of the samples, and the episode's wall time.
    pub fn summary(&self, wall_s: f64) -> EpisodeTiming {
        let (sim, odo, agent) =
            (ErrorStats::of(&self.sim_ms), ErrorStats::of(&self.odometry_ms), ErrorStats::of(&self.agent_ms));
        EpisodeTiming {
            sim_ms_median: sim.median,
            sim_ms_mean: sim.mean,
            odometry_ms_median: odo.median,
            odometry_ms_mean: odo.mean,
            agent_ms_median: agent.median,
            agent_ms_mean: agent.mean,
            wall_s,
        }
    }
}
