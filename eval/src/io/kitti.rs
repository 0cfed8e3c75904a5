//! Sweeps in the KITTI odometry layout, so that any external odometry
//! (KISS-ICP, A-LOAM, ...) can run on exactly the sweeps ours saw:
//! `velodyne/NNNNNN.bin` (float32 x y z intensity, sensor frame, as fired:
//! not deskewed), `poses.txt` (ground truth, the 3x4 [R | t] of the sensor
//! at each sweep's end in the first sweep's frame), `times.txt` and
//! `calib.txt` (identity lidar-to-camera: the poses are the lidar's own);
//! and a run's exports gathered as one KITTI odometry dataset.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use sim::Scan;

use crate::episode::EpisodeObserver;
use crate::measure::drift::StampedPose;
use util::write_atomic;

/// Writes an episode's sweeps in the KITTI odometry layout below a directory.
pub struct KittiWriter {
    dir: PathBuf,
    frames: usize,
}

impl KittiWriter {
    /// A writer into `dir`.
    pub fn new(dir: &Path) -> KittiWriter {
        KittiWriter { dir: dir.to_path_buf(), frames: 0 }
    }

    /// Writes one sweep's returns. Intensity is not simulated and written as 0.
    pub fn add(&mut self, scan: &Scan) -> Result<()> {
        let mut bytes = Vec::with_capacity(scan.returns() * 16);
        for i in (0..scan.range.len()).filter(|&i| scan.has_return(i)) {
            for v in scan.points[i].iter().chain(&[0.0f32]) {
                bytes.extend_from_slice(&v.to_le_bytes());
            }
        }
        write_atomic(&self.dir.join(format!("velodyne/{:06}.bin", self.frames)), &bytes)?;
        self.frames += 1;
        Ok(())
    }

    /// Writes poses.txt, times.txt and calib.txt for the sweeps added.
    pub fn finish(&self, groundtruth: &[StampedPose]) -> Result<()> {
        let first = groundtruth[0].pose.inverse();
        let (mut poses, mut times) = (String::new(), String::new());
        for (k, p) in groundtruth.iter().take(self.frames).enumerate() {
            // The first pose is the identity by definition (not by rounding).
            let m = if k == 0 { nalgebra::Matrix4::identity() } else { (first * p.pose).to_homogeneous() };
            let row = |r: usize| format!("{:.9e} {:.9e} {:.9e} {:.9e}", m[(r, 0)], m[(r, 1)], m[(r, 2)], m[(r, 3)]);
            let _ = writeln!(poses, "{} {} {}", row(0), row(1), row(2));
            let _ = writeln!(times, "{:.6e}", p.t - groundtruth[0].t);
        }
        let id = "1 0 0 0 0 1 0 0 0 0 1 0";
        let calib = format!("P0: {id}\nP1: {id}\nP2: {id}\nP3: {id}\nTr: {id}\n");
        write_atomic(&self.dir.join("poses.txt"), poses.as_bytes())?;
        write_atomic(&self.dir.join("times.txt"), times.as_bytes())?;
        Ok(write_atomic(&self.dir.join("calib.txt"), calib.as_bytes())?)
    }
}

impl EpisodeObserver for KittiWriter {
    fn on_scan(&mut self, scan: &Scan) -> Result<()> {
        self.add(scan)
    }
}

/// Gathers the exports of a run's episodes (`(scene, agent, seed)`, in any
/// order) as one KITTI odometry dataset in `<run>/kitti/`, one sequence per
/// episode in the order of (scene, agent, seed): `sequences/NN/{velodyne/,
/// calib.txt, times.txt, poses.txt}`, the truth again as `poses/NN.txt`
/// (where KITTI keeps it), and `sequences.txt` naming each sequence's
/// episode. Sweeps are hard links to the episodes' files (copies where a
/// link cannot be made). Built beside and then moved into place, so that an
/// interrupted gathering leaves the last whole one. Returns how many
/// sequences it wrote.
pub fn gather_sequences(run: &Path, episodes: &[(String, String, u64)]) -> Result<usize> {
    let mut episodes = episodes.to_vec();
    episodes.sort();
    let partial = run.join(".kitti.partial");
    if partial.exists() {
        std::fs::remove_dir_all(&partial).with_context(|| format!("cannot remove {}", partial.display()))?;
    }
    let mut index = String::new();
    let mut n = 0;
    for (scene, agent, seed) in &episodes {
        let from = run.join(scene).join(format!("{agent}-seed{seed}")).join(crate::io::output::KITTI);
        if !from.join("poses.txt").is_file() {
            continue;
        }
        if n == 0 {
            let poses = partial.join("poses");
            std::fs::create_dir_all(&poses).with_context(|| format!("cannot create {}", poses.display()))?;
        }
        let to = partial.join(format!("sequences/{n:02}"));
        std::fs::create_dir_all(to.join("velodyne")).with_context(|| format!("cannot create {}", to.display()))?;
        let mut sweeps: Vec<PathBuf> = std::fs::read_dir(from.join("velodyne"))
            .with_context(|| format!("cannot read {}", from.display()))?
            .flatten()
            .map(|e| e.path())
            .collect();
        sweeps.sort();
        for sweep in &sweeps {
            let target = to.join("velodyne").join(sweep.file_name().unwrap_or_default());
            if std::fs::hard_link(sweep, &target).is_err() {
                std::fs::copy(sweep, &target).with_context(|| format!("cannot copy {}", sweep.display()))?;
            }
        }
        for file in ["calib.txt", "times.txt", "poses.txt"] {
            std::fs::copy(from.join(file), to.join(file))
                .with_context(|| format!("cannot copy {}", from.join(file).display()))?;
        }
        std::fs::copy(from.join("poses.txt"), partial.join(format!("poses/{n:02}.txt")))?;
        let _ = writeln!(index, "{n:02} {scene} {agent} {seed}");
        n += 1;
    }
    if n == 0 {
        return Ok(0);
    }
    write_atomic(&partial.join("sequences.txt"), index.as_bytes())?;
    let done = run.join(crate::io::output::KITTI);
    if done.exists() {
        std::fs::remove_dir_all(&done).with_context(|| format!("cannot replace {}", done.display()))?;
    }
    std::fs::rename(&partial, &done).with_context(|| format!("cannot move {} into place", partial.display()))?;
    Ok(n)
}
