//! One episode: a scene, an agent and a seed, driven until the run length is
//! covered (or the time limit, or a collision when the scene says so).

use std::time::Instant;

use agents::lidar_input::sweep_of;
use agents::{Agent, EgoObservation, Observation, Telemetry};
use nalgebra::{Isometry3, Vector3};
use odometry::{Diagnostics, Loam, OdometryConfig, SweepEstimate};
use serde::{Deserialize, Serialize};
use sim::road::wrap_angle;
use sim::{Scan, Scene, World};

use crate::drift::{self, ErrorStats, Pose};
use crate::recording::{OdometryView, Recorder};

/// Identifies an episode: what `drbench run` iterates over.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct EpisodeKey {
    pub scene: String,
    pub agent: String,
    pub seed: u64,
}

impl EpisodeKey {
    /// Directory of the episode's outputs below the run's directory.
    pub fn dir_name(&self) -> String {
        format!("{}/{}-seed{}", self.scene, self.agent, self.seed)
    }
}

/// The deterministic outcome of an episode (`metrics.json`): the same
/// inputs and seeds give the same bytes, whatever the thread count.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeMetrics {
    pub scene: String,
    pub agent: String,
    pub seed: u64,
    /// FNV-1a hash of the scene file's bytes, and the drbench version that
    /// ran it, to tell a stale episode on resume.
    pub scene_hash: String,
    pub drbench_version: String,
    /// The run length was covered.
    pub finished: bool,
    pub frames: u64,
    pub sim_time_s: f64,
    /// Simulated time to cover the run length, if it was covered.
    pub time_to_finish_s: Option<f64>,
    pub run_length_m: f64,
    /// Distance covered along the road (m).
    pub progress_m: f64,
    /// DRL: distance actually driven to cover the run length (m): the
    /// control cost. Up to the cut if the episode did not finish.
    pub drl_m: f64,
    /// Collision events (onsets of contact with anything solid).
    pub collisions: u32,
    pub collision_classes: Vec<String>,
    /// Smallest distance from the ego's body to a traffic vehicle (m).
    pub min_traffic_clearance_m: Option<f64>,
    /// Times the body's footprint left the carriageway, and time off it (s).
    pub road_departures: u32,
    pub time_off_road_s: f64,
    pub mean_speed_mps: f64,
    pub max_abs_d_m: f64,
    /// Drift of the odometry: APE per frame without alignment (both start
    /// at the same pose), the same after Umeyama SE(3) alignment, RPE over
    /// 10 m of travel, and the final error in percent of the distance driven.
    pub ape_m: ErrorStats,
    pub ape_aligned_m: ErrorStats,
    pub rpe_10m_m: ErrorStats,
    pub final_error_m: f64,
    pub drift_pct: f64,
    /// Median over sweeps of LOAM's degeneracy measure, and the sweeps with
    /// a degenerate direction.
    pub median_min_eigenvalue: f64,
    pub degenerate_sweeps: u64,
    /// Sweeps whose registration failed (too few matches, a singular or
    /// non-finite system) and kept the constant-velocity prediction, and input
    /// points dropped as non-finite (see odometry.csv).
    #[serde(default)]
    pub odometry_failed_sweeps: u64,
    #[serde(default)]
    pub odometry_dropped_points: u64,
    /// FNV-1a hash of the ranker model file `ours` ran (none for the others),
    /// so that resuming with another model redoes its episodes.
    #[serde(default)]
    pub model_hash: Option<String>,
}

/// Wall-clock cost per frame (`timing.json`): not reproducible, so kept
/// apart from the metrics.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct EpisodeTiming {
    /// Simulator (vehicle, traffic, rapier, lidar sweep) per frame, ms.
    pub sim_ms_median: f64,
    pub sim_ms_mean: f64,
    /// Odometry per sweep, ms.
    pub odometry_ms_median: f64,
    pub odometry_ms_mean: f64,
    pub agent_ms_median: f64,
    pub agent_ms_mean: f64,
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

/// A sensor pose at a time (TUM: t x y z qx qy qz qw).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StampedPose {
    pub t: f64,
    pub pose: Pose,
}

pub struct EpisodeOutput {
    pub metrics: EpisodeMetrics,
    /// Sensor poses at each frame's end: the truth, and the odometry's
    /// estimate anchored at the true start pose.
    pub groundtruth: Vec<StampedPose>,
    pub odometry: Vec<StampedPose>,
    pub diagnostics: Vec<Diagnostics>,
    /// The agent's telemetry scalars, per frame.
    pub telemetry: Vec<Vec<(&'static str, f64)>>,
    pub timing: EpisodeTiming,
}

/// Signed lateral offsets of the body's four corners.
fn footprint_d(world: &World) -> [f64; 4] {
    let c = world.ego.center();
    let (hl, hw) = (world.ego.params.length / 2.0, world.ego.params.width / 2.0);
    let (s, co) = c.yaw.sin_cos();
    [(hl, hw), (hl, -hw), (-hl, hw), (-hl, -hw)]
        .map(|(a, b)| world.scene.road.to_frenet(c.x + co * a - s * b, c.y + s * a + co * b).1)
}

/// Runs one episode. `on_scan` sees every sweep, the one taken standing
/// at the start first (progress, exports).
pub fn run_episode(
    scene: &Scene,
    agent: &mut dyn Agent,
    seed: u64,
    mut recorder: Option<&mut Recorder>,
    on_scan: &mut dyn FnMut(&Scan),
) -> EpisodeOutput {
    let wall = Instant::now();
    let mut world = World::new(scene, seed);
    agent.reset();
    let ego_spec = &scene.spec.ego;
    let lane_d = ego_spec.d.unwrap_or_else(|| scene.road.lane_center(ego_spec.lane));
    let half_width = scene.road.width / 2.0;
    let mount = world.lidar.config.mount_height;
    let (s_start, _) = world.ego_frenet();
    if let Some(r) = recorder.as_deref_mut() {
        r.log_scene(&world);
    }

    let sensor_pose = |w: &World| {
        let p = w.ego.state.pose;
        StampedPose { t: w.time, pose: Isometry3::new(Vector3::new(p.x, p.y, mount), Vector3::new(0.0, 0.0, p.yaw)) }
    };
    let mut groundtruth = vec![sensor_pose(&world)];
    // The odometry knows the true start pose and nothing else of the truth.
    let start = groundtruth[0].pose;
    let mut loam = Loam::new(OdometryConfig::default());
    let mut scan: Scan = world.initial_scan();
    on_scan(&scan);
    let mut estimate: SweepEstimate = loam.process(&sweep_of(&scan));
    let mut odometry = vec![StampedPose { t: world.time, pose: start * estimate.pose }];
    let mut diagnostics = vec![estimate.diagnostics];
    let mut telemetry = Vec::new();
    let (mut sim_ms, mut agent_ms, mut odo_ms) = (Vec::new(), Vec::new(), vec![estimate.diagnostics.total_ms]);
    let (mut drl, mut progress) = (0.0, 0.0);
    let mut time_to_finish = None;
    let (mut collisions, mut in_contact, mut classes) = (0u32, false, Vec::<String>::new());
    let mut min_clearance: Option<f64> = None;
    let (mut departures, mut off_road, mut time_off_road) = (0u32, false, 0.0);
    let mut max_abs_d: f64 = 0.0;
    let time_limit = ego_spec.time_limit();

    loop {
        let traffic = world.traffic_states();
        let state = world.ego_state();
        let (s, d) = world.ego_frenet();
        let obs = Observation {
            time: world.time,
            dt: world.period(),
            scan: &scan,
            ego: EgoObservation {
                state,
                s,
                d,
                heading_error: wrap_angle(scene.road.center(s).heading - state.pose.yaw),
            },
            vehicle: &world.ego.params,
            traffic: &traffic,
            road: &scene.road,
            v_des: ego_spec.v_des,
            lane_d,
        };
        let t = Instant::now();
        let action = agent.act(&obs);
        agent_ms.push(t.elapsed().as_secs_f64() * 1e3);
        telemetry.push(action.telemetry.scalars.clone());
        if let Some(r) = recorder.as_deref_mut() {
            let view = OdometryView {
                estimate: &estimate,
                truth: groundtruth.last().unwrap(),
                odometry: odometry.last().unwrap(),
            };
            r.log_frame(&world, &scan, &action.telemetry, &view);
        }

        let before = world.ego.state.pose;
        let t = Instant::now();
        let (next_scan, events) = world.step(action.control);
        sim_ms.push(t.elapsed().as_secs_f64() * 1e3);
        scan = next_scan;
        on_scan(&scan);
        estimate = loam.process(&sweep_of(&scan));
        odo_ms.push(estimate.diagnostics.total_ms);
        diagnostics.push(estimate.diagnostics);
        odometry.push(StampedPose { t: world.time, pose: start * estimate.pose });
        let after = world.ego.state.pose;
        let step_len = (after.x - before.x).hypot(after.y - before.y);
        let (s_now, d_now) = world.ego_frenet();
        let new_progress = s_now - s_start;
        max_abs_d = max_abs_d.max(d_now.abs());

        // Contacts and clearance at the end of the step.
        let hit = !events.contacts.is_empty();
        if hit && !in_contact {
            collisions += 1;
            for c in &events.contacts {
                let name = c.name().to_string();
                if !classes.contains(&name) {
                    classes.push(name);
                }
            }
        }
        in_contact = hit;
        if let Some(c) = events.traffic_clearance {
            min_clearance = Some(min_clearance.map_or(c, |m| m.min(c)));
        }
        let off = footprint_d(&world).iter().any(|d| d.abs() > half_width);
        if off && !off_road {
            departures += 1;
        }
        off_road = off;
        if off {
            time_off_road += world.period();
        }

        groundtruth.push(sensor_pose(&world));
        if new_progress >= ego_spec.run_length {
            // Count only the part of the last step up to the finish line.
            let frac = ((ego_spec.run_length - progress) / (new_progress - progress).max(1e-9)).clamp(0.0, 1.0);
            drl += frac * step_len;
            progress = ego_spec.run_length;
            time_to_finish = Some(world.time - world.period() * (1.0 - frac));
            break;
        }
        drl += step_len;
        progress = new_progress;
        if world.time >= time_limit - 1e-9 || (hit && ego_spec.stop_on_collision) {
            break;
        }
    }
    if let Some(r) = recorder {
        let view = OdometryView {
            estimate: &estimate,
            truth: groundtruth.last().unwrap(),
            odometry: odometry.last().unwrap(),
        };
        r.log_frame(&world, &scan, &Telemetry::default(), &view);
    }

    let truth: Vec<Pose> = groundtruth.iter().map(|p| p.pose).collect();
    let est: Vec<Pose> = odometry.iter().map(|p| p.pose).collect();
    let ape = ErrorStats::of(&drift::ape_errors(&truth, &est));
    let ape_aligned = ErrorStats::of(&drift::ape_errors(&truth, &drift::align(&truth, &est)));
    let rpe = ErrorStats::of(&drift::rpe_errors(&truth, &est, 10.0));
    let final_error = (truth[truth.len() - 1].translation.vector - est[est.len() - 1].translation.vector).norm();
    let driven = drift::path_length(&truth);
    let eig: Vec<f64> = diagnostics.iter().skip(2).map(|d| d.min_eigenvalue).filter(|e| e.is_finite()).collect();

    let sim_time = world.time;
    let metrics = EpisodeMetrics {
        scene: scene.name.clone(),
        agent: agent.name().to_string(),
        seed,
        scene_hash: format!("{:016x}", scene.content_hash),
        drbench_version: env!("CARGO_PKG_VERSION").to_string(),
        finished: time_to_finish.is_some(),
        frames: world.frame,
        sim_time_s: round(sim_time, 3),
        time_to_finish_s: time_to_finish.map(|t| round(t, 3)),
        run_length_m: ego_spec.run_length,
        progress_m: round(progress, 4),
        drl_m: round(drl, 4),
        collisions,
        collision_classes: classes,
        min_traffic_clearance_m: min_clearance.map(|c| round(c, 4)),
        road_departures: departures,
        time_off_road_s: round(time_off_road, 3),
        mean_speed_mps: round(if sim_time > 0.0 { drl / time_to_finish.unwrap_or(sim_time) } else { 0.0 }, 4),
        max_abs_d_m: round(max_abs_d, 4),
        ape_m: ape.rounded(4),
        ape_aligned_m: ape_aligned.rounded(4),
        rpe_10m_m: rpe.rounded(4),
        final_error_m: round(final_error, 4),
        drift_pct: round(if driven > 0.0 { 100.0 * final_error / driven } else { 0.0 }, 3),
        median_min_eigenvalue: round(ErrorStats::of(&eig).median, 3),
        degenerate_sweeps: diagnostics.iter().filter(|d| d.degenerate_directions > 0).count() as u64,
        odometry_failed_sweeps: diagnostics.iter().filter(|d| d.map_status.is_failure()).count() as u64,
        odometry_dropped_points: diagnostics.iter().map(|d| d.dropped_points as u64).sum(),
        model_hash: None,
    };
    let timing = EpisodeTiming {
        sim_ms_median: ErrorStats::of(&sim_ms).median,
        sim_ms_mean: ErrorStats::of(&sim_ms).mean,
        odometry_ms_median: ErrorStats::of(&odo_ms).median,
        odometry_ms_mean: ErrorStats::of(&odo_ms).mean,
        agent_ms_median: ErrorStats::of(&agent_ms).median,
        agent_ms_mean: ErrorStats::of(&agent_ms).mean,
        wall_s: wall.elapsed().as_secs_f64(),
    };
    EpisodeOutput { metrics, groundtruth, odometry, diagnostics, telemetry, timing }
}

/// Rounds to `digits` decimals, so printed metrics do not carry float noise.
pub fn round(v: f64, digits: i32) -> f64 {
    let k = 10f64.powi(digits);
    (v * k).round() / k
}
