//! Files on disk: atomic writes (temp + rename), TUM trajectories, and the
//! layout of a run's directory.

use std::borrow::Cow;
use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use odometry::Diagnostics;

use crate::measure::drift::StampedPose;
use crate::measure::metrics::EpisodeMetrics;

/// Identifies an episode: what `drbench run` iterates over.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct EpisodeKey {
    /// The scene's name.
    pub scene: String,
    /// The agent's name.
    pub agent: String,
    /// The seed.
    pub seed: u64,
}

impl EpisodeKey {
    /// Directory of the episode's outputs below the run's directory.
    pub fn dir_name(&self) -> String {
        format!("{}/{}-seed{}", self.scene, self.agent, self.seed)
    }
}

/// A trajectory in TUM format: `t x y z qx qy qz qw`, one pose a line.
pub fn tum(poses: &[StampedPose]) -> String {
    let mut out = String::with_capacity(poses.len() * 90);
    for p in poses {
        let t = p.pose.translation.vector;
        let q = p.pose.rotation.coords; // (i, j, k, w)
        let _ =
            writeln!(out, "{:.3} {:.6} {:.6} {:.6} {:.9} {:.9} {:.9} {:.9}", p.t, t.x, t.y, t.z, q.x, q.y, q.z, q.w);
    }
    out
}

/// The agent's telemetry scalars as CSV: a row per frame it acted on (its
/// time from `truth`, the true poses at each frame), a column per name in
/// order of first appearance, empty where a frame did not give it.
pub fn telemetry_csv(frames: &[Vec<(Cow<'static, str>, f64)>], truth: &[StampedPose]) -> String {
    let mut names: Vec<&str> = Vec::new();
    for (name, _) in frames.iter().flatten() {
        if !names.contains(&name.as_ref()) {
            names.push(name);
        }
    }
    let mut out = format!("frame,time_s{}\n", names.iter().map(|n| format!(",{n}")).collect::<String>());
    for (k, (frame, pose)) in frames.iter().zip(truth).enumerate() {
        let _ = write!(out, "{k},{:.3}", pose.t);
        for name in &names {
            let value = frame.iter().find(|(n, _)| n == name).map_or(String::new(), |(_, v)| v.to_string());
            let _ = write!(out, ",{value}");
        }
        out.push('\n');
    }
    out
}

/// The odometry's per-sweep diagnostics as CSV (wall-clock times are left
/// to timing.json, so this file is reproducible).
pub fn diagnostics_csv(diags: &[Diagnostics]) -> String {
    let mut out = String::from("frame,points,sharp,less_sharp,flat,less_flat,map_edge_matches,map_plane_matches,map_iterations,min_eigenvalue,ev_rx,ev_ry,ev_rz,ev_tx,ev_ty,ev_tz,degenerate_directions,map_points,dropped_points,map_status\n");
    for (k, d) in diags.iter().enumerate() {
        let v = d.min_eigenvector;
        let _ = writeln!(
            out,
            "{k},{},{},{},{},{},{},{},{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{},{},{},{}",
            d.points,
            d.sharp,
            d.less_sharp,
            d.flat,
            d.less_flat,
            d.map_edge_matches,
            d.map_plane_matches,
            d.map_iterations,
            d.min_eigenvalue,
            v[0],
            v[1],
            v[2],
            v[3],
            v[4],
            v[5],
            d.degenerate_directions,
            d.map_points,
            d.dropped_points,
            d.map_status.name(),
        );
    }
    out
}

/// The episode's directory below `run_dir`.
pub fn episode_dir(run_dir: &Path, key: &EpisodeKey) -> PathBuf {
    run_dir.join(key.dir_name())
}

/// The episode's metrics: written last, its presence marks the episode complete.
pub const METRICS: &str = "metrics.json";
/// True sensor poses (TUM).
pub const GROUNDTRUTH: &str = "groundtruth.tum";
/// The odometry's sensor poses (TUM).
pub const ODOMETRY: &str = "odometry.tum";
/// The odometry's diagnostics per sweep (CSV).
pub const DIAGNOSTICS: &str = "odometry.csv";
/// The agent's telemetry scalars per frame (CSV).
pub const TELEMETRY: &str = "telemetry.csv";
/// Wall-clock costs (not reproducible).
pub const TIMING: &str = "timing.json";
/// The rerun log, with `--rerun`.
pub const RERUN: &str = "episode.rrd";
/// The KITTI export's directory, with `--save-scans`.
pub const KITTI: &str = "kitti";

/// The metrics of a finished episode in `dir`, if it is there and was run
/// on the same scene file (and ranker model, or external agent) by this drbench version. `metrics.json` is written
/// last, so its presence marks a complete episode.
pub fn finished_metrics(
    dir: &Path,
    scene_hash: &str,
    model_hash: Option<&str>,
    agent_hash: Option<&str>,
) -> Option<EpisodeMetrics> {
    let text = fs::read_to_string(dir.join(METRICS)).ok()?;
    let m: EpisodeMetrics = serde_json::from_str(&text).ok()?;
    (m.scene_hash == scene_hash
        && m.drbench_version == crate::VERSION
        && m.model_hash.as_deref() == model_hash
        && m.agent_hash.as_deref() == agent_hash)
        .then_some(m)
}

/// Every finished episode below a run directory (scene/agent-seedK/metrics.json).
pub fn collect_metrics(run_dir: &Path) -> Result<Vec<EpisodeMetrics>> {
    let mut out = Vec::new();
    let scenes =
        fs::read_dir(run_dir).with_context(|| format!("cannot read the run directory {}", run_dir.display()))?;
    for scene in scenes.flatten().filter(|e| e.path().is_dir()) {
        for ep in fs::read_dir(scene.path())?.flatten() {
            let path = ep.path().join(METRICS);
            if !path.is_file() {
                continue;
            }
            let text = fs::read_to_string(&path).with_context(|| format!("cannot read {}", path.display()))?;
            let m: EpisodeMetrics = serde_json::from_str(&text)
                .with_context(|| format!("{}: not a drbench metrics file", path.display()))?;
            out.push(m);
        }
    }
    out.sort_by(|a, b| (&a.scene, &a.agent, a.seed).cmp(&(&b.scene, &b.agent, b.seed)));
    Ok(out)
}
