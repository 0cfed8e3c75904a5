//! `drbench dataset`: the ranker's training data. The `vc` agent drives each
//! scene holding each of several lateral offsets while the odometry runs;
//! every `station_spacing_m` along the road the range image is kept, with
//! the drift the odometry accumulates over the next `horizon_m` of road:
//! the RPE over that segment, |trans((T_i^-1 T_j)^-1 (E_i^-1 E_j))| with j
//! the first frame `horizon_m` of path after i, its ground-plane vector
//! (for the spread over the seeds, `Label::Spread`), and the drift rate over
//! the same stretch (`drift::drift_rates`). The drive is kinematic (Stanley does
//! not yield to traffic), so a station whose stretch passes nearer than
//! `NEAR_TRAFFIC_M` to a vehicle is left out and counted: no car would
//! drive there, and the odometry's loss on it is not the place's.
//!
//! Each finished drive is kept on disk until the dataset is written
//! (`DRIVES`), so an interrupted `drbench dataset` loses no finished drive:
//! the same command run again drives only the others, and writes the same
//! bytes as an uninterrupted run.

use std::fs;
use std::path::{Path, PathBuf};

use agents::ours::range_image_of;
use agents::Stanley;
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use ranker::dataset::shard::{self, Shard};
use ranker::dataset::{Dataset, Manifest, Sample, FORMAT};
use ranker::inference::network::{COLUMNS, ROWS, R_MAX};
use rayon::prelude::*;
use sim::{Class, Scene};

use crate::commands::run::load_scenes;
use crate::episode::lateral::check_lateral_offset;
use crate::episode::repeat::sweep_travel_m;
use crate::episode::{run_observed, EpisodeObserver, Frame};
use crate::measure::drift::round;
use crate::measure::drift::{self, Pose};
use util::write_atomic;

/// What `drbench dataset` generates (also its command-line arguments).
#[derive(Clone, Debug, clap::Args)]
pub struct DatasetOptions {
    /// Scene files.
    #[arg(required = true)]
    pub scenes: Vec<PathBuf>,
    /// The dataset's directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Lateral offsets (m, + left) the ego holds, comma-separated.
    #[arg(long = "offsets", value_delimiter = ',', allow_hyphen_values = true, default_value = DEFAULT_OFFSETS)]
    pub offsets_m: Vec<f64>,
    /// Seeds per (scene, offset); an image's label is the mean drift over them.
    #[arg(long, default_value_t = SEEDS)]
    pub seeds: u64,
    /// The first seed: the drives' seeds are this one and the next
    /// `seeds - 1` (seeds the benchmark does not use: 100 and up).
    #[arg(long, default_value_t = 0)]
    pub first_seed: u64,
    /// Make only shard K of N of the run's drives (e.g. `--shard 2/8`):
    /// every N-th drive, each shard on a machine of its own;
    /// `drbench dataset-merge` puts the N shards together into the run's
    /// dataset, the same images, classes and samples as one run.
    #[arg(long, value_name = "K/N", value_parser = util::parse_shard)]
    pub shard: Option<(usize, usize)>,
    /// Road length over which the drift label is measured (m).
    #[arg(long = "horizon", default_value_t = HORIZON_M)]
    pub horizon_m: f64,
    /// Distance between the stations images are kept at (m).
    #[arg(long = "spacing", default_value_t = STATION_SPACING_M)]
    pub station_spacing_m: f64,
    /// Start every seed's drive at the scene's start, so that every seed's
    /// sweeps fall at the same places along the road (the only way before
    /// 2026-12-23). By default each seed's drive starts a uniform fraction
    /// of one sweep's travel further along, as a repeat drive's sweeps
    /// would fall, and a label over the seeds is the place's rather than
    /// one exact path's (docs/notes/2026-12-23-ceiling-and-place.md). The stations stay where they are either way.
    #[arg(long)]
    pub exact_phase: bool,
    /// Each seed's drive holds its offset plus a uniform draw in [-J, J]
    /// (m), as a repeat drive's lane keeping would; the samples keep the
    /// nominal offset.
    #[arg(long = "lateral-jitter", default_value_t = 0.0)]
    pub lateral_jitter_m: f64,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Draw a progress bar on the terminal.
    #[arg(skip = true)]
    pub show_progress: bool,
    /// The command line, for the manifest.
    #[arg(skip)]
    pub command: String,
}

/// Lateral offsets driven by default (m).
pub const DEFAULT_OFFSETS: &str = "-5,-2.5,0,2.5,5";
/// Road length over which the drift label is measured by default (m).
pub const HORIZON_M: f64 = 20.0;
/// Seeds per (scene, offset) by default.
pub const SEEDS: u64 = 8;
/// Distance between stations by default (m).
pub const STATION_SPACING_M: f64 = 2.0;
/// Most drives a dataset may take (scenes x offsets x seeds).
pub const MAX_DRIVES: usize = 1_000_000;

/// The closest a station's stretch may pass to a vehicle (m, body to
/// body). Nearer than this the kinematic drive scrapes or passes through
/// the vehicle, which no driver would.
pub const NEAR_TRAFFIC_M: f64 = 0.5;

/// Where each finished drive waits, below the dataset's directory, until
/// the dataset is written: `drives/<scene>_<offset>_seed<N>/`, a dataset of
/// its own, with `DRIVE_DONE` written last. The directory goes once the
/// dataset is written.
pub const DRIVES: &str = "drives";
/// A finished drive's record, written after its images.
const DRIVE_DONE: &str = "drive.json";

/// What a finished drive was made with: it is reused only if all of it
/// matches (as `run` reuses an episode of the same scene file and build).
#[derive(Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct DriveKey {
    drbench_version: String,
    scene_hash: String,
    offset_m: f64,
    seed: u64,
    horizon_m: f64,
    station_spacing_m: f64,
    /// Absent in the records of drives made before it was an option: those started at the scene's start.
    #[serde(default)]
    phase_jitter: bool,
    #[serde(default)]
    lateral_jitter_m: f64,
}

/// A dataset written by `generate`, and how many of its drives an earlier,
/// interrupted run had already finished.
pub struct Generated {
    /// The dataset.
    pub data: Dataset,
    /// Drives reused from `DRIVES`.
    pub reused: usize,
}

/// The first sweep at a station: (station, frame, s, (input, classes)).
type AtStation = (u32, usize, f64, (Vec<f32>, Vec<Class>));

/// What a drive keeps as it runs: the first sweep at each station, and the
/// ego's clearance to traffic at each frame.
struct Capture<'a> {
    scene: &'a Scene,
    /// Where station 0 is (m of arc length): the scene's start, before any jitter.
    origin_s: f64,
    spacing_m: f64,
    stations: Vec<AtStation>,
    sweeps: usize,
    /// Per frame, the smallest distance to a vehicle (m); infinite without traffic.
    clearance_m: Vec<f64>,
}

impl EpisodeObserver for Capture<'_> {
    fn on_scan(&mut self, scan: &sim::Scan) -> Result<()> {
        let end = scan.column_pose[scan.columns - 1];
        let s = self.scene.road.to_frenet(end.x, end.y).0;
        let station = ((s - self.origin_s) / self.spacing_m).floor();
        if station >= 0.0 && self.stations.last().is_none_or(|k| (k.0 as f64) < station) {
            let (image, class) = range_image_of(scan);
            self.stations.push((station as u32, self.sweeps, s, (image.normalized(R_MAX), class)));
        }
        self.sweeps += 1;
        Ok(())
    }

    fn on_frame(&mut self, frame: &Frame) -> Result<()> {
        let k = frame.world.frame as usize;
        self.clearance_m.resize(k + 1, f64::INFINITY);
        self.clearance_m[k] = frame.world.events().traffic_clearance.unwrap_or(f64::INFINITY);
        Ok(())
    }
}

/// One drive's dataset: its samples in station order, and in its manifest
/// how many stations were left out near traffic.
fn drive(scene: &Scene, offset: f64, seed: u64, opts: &DatasetOptions) -> Result<Dataset> {
    let origin_s = scene.spec.ego.start_s;
    let (along_m, across_m) = jitter(scene, offset, seed, opts);
    let mut scene = scene.clone();
    scene.spec.ego.d = Some(offset + across_m);
    // At most one sweep's travel (2 m at the largest valid v_des) further
    // along: inside the 5 m of road a valid scene keeps past its run.
    scene.spec.ego.start_s += along_m;
    let mut capture = Capture {
        scene: &scene,
        origin_s,
        spacing_m: opts.station_spacing_m,
        stations: Vec::new(),
        sweeps: 0,
        clearance_m: Vec::new(),
    };
    let out = run_observed(&scene, &mut Stanley::default(), seed, &mut [&mut capture])?;
    let truth: Vec<Pose> = out.groundtruth.iter().map(|p| p.pose).collect();
    let est: Vec<Pose> = out.odometry.iter().map(|p| p.pose).collect();
    // One stretch, RPE and rate per start frame.
    let stretches = drift::segments(&truth, opts.horizon_m);
    let rpe = drift::rpe_vectors(&truth, &est, opts.horizon_m);
    let rate = drift::drift_rates(&truth, &est, opts.horizon_m);
    // One clearance per true pose, as the observer sees every frame.
    let clear = |i: usize, j: usize| capture.clearance_m[i..=j].iter().all(|&c| c >= NEAR_TRAFFIC_M);
    let mut data = Dataset::new(manifest(opts, 0));
    let mut dropped = 0;
    for (station, k, s, (image, class)) in std::mem::take(&mut capture.stations) {
        let Some(&(_, j, _)) = stretches.get(k) else { continue };
        if !clear(k, j) {
            dropped += 1;
            continue;
        }
        let sample = Sample {
            scene: scene.name.clone(),
            offset_m: offset,
            seed,
            station,
            s_m: round(s, 3),
            drift_m: round(rpe[k].norm(), 5),
            error_xy_m: Some([round(rpe[k].x, 5), round(rpe[k].y, 5)]),
            drift_rate: Some(round(rate[k], 7)),
            edges: out.diagnostics.get(k).map(|d| d.less_sharp as u32),
        };
        data.push(sample, &image, &class);
    }
    data.manifest.near_traffic_dropped = Some(dropped);
    Ok(data)
}

/// How far a seed's drive is moved from the nominal one, (along, across)
/// the road (m): keyed by the scene's seed, the episode's and the offset, so
/// that every (offset, seed) is its own repeat drive.
fn jitter(scene: &Scene, offset: f64, seed: u64, opts: &DatasetOptions) -> (f64, f64) {
    let mut rng = util::KeyedRng::new(&[scene.spec.seed, seed, 0x0D21F7, offset.to_bits()]);
    let along = if opts.exact_phase { 0.0 } else { rng.range(0.0, sweep_travel_m(scene)) };
    let j = opts.lateral_jitter_m;
    let across = if j > 0.0 { rng.range(-j, j) } else { 0.0 };
    (along, across)
}

/// The drive's dataset: the one finished in `dir` if it was made the same
/// way (and `true`), else driven now and kept in `dir`.
fn kept_drive(dir: &Path, scene: &Scene, offset: f64, seed: u64, opts: &DatasetOptions) -> Result<(Dataset, bool)> {
    let key = DriveKey {
        drbench_version: crate::VERSION.to_string(),
        scene_hash: format!("{:016x}", scene.content_hash),
        offset_m: offset,
        seed,
        horizon_m: opts.horizon_m,
        station_spacing_m: opts.station_spacing_m,
        phase_jitter: !opts.exact_phase,
        lateral_jitter_m: opts.lateral_jitter_m,
    };
    let done = dir.join(DRIVE_DONE);
    let finished = fs::read(&done).ok().and_then(|text| serde_json::from_slice::<DriveKey>(&text).ok());
    if finished.as_ref() == Some(&key) {
        // A record whose images cannot be read is a drive to make again.
        if let Ok(data) = Dataset::load(dir) {
            return Ok((data, true));
        }
    }
    // Without its record while the images are rewritten.
    if done.exists() {
        fs::remove_file(&done).with_context(|| format!("cannot remove {}", done.display()))?;
    }
    let data = drive(scene, offset, seed, opts)?;
    data.save(dir)?;
    write_atomic(&done, &serde_json::to_vec_pretty(&key)?)?;
    Ok((data, false))
}

/// The dataset's settings, with no samples.
fn manifest(opts: &DatasetOptions, near_traffic_dropped: usize) -> Manifest {
    Manifest {
        format: FORMAT.to_string(),
        rows: ROWS,
        columns: COLUMNS,
        r_max_m: R_MAX,
        horizon_m: opts.horizon_m,
        station_spacing_m: opts.station_spacing_m,
        offsets_m: opts.offsets_m.clone(),
        near_traffic_dropped: Some(near_traffic_dropped),
        command: opts.command.clone(),
        shard: None,
        samples: Vec::new(),
    }
}

/// One drive to make: its place in the dataset (scene by scene, offset by
/// offset, seed by seed) and its (scene, offset, seed).
type Drive<'a, S> = (usize, (&'a S, f64, u64));

/// The drives in the order they are made, which is their number in the run
/// (`shard::drive_number`): seed by seed, so that a long run stopped early
/// has finished its first seeds for every (scene, offset), and those drives
/// (hard-linked into another directory's `DRIVES`) make a dataset of fewer
/// seeds without driving again.
fn drive_order<'a, S>(scenes: &'a [S], offsets_m: &[f64], seeds: &[u64]) -> Vec<Drive<'a, S>> {
    let (n_scenes, n_offsets, n_seeds) = (scenes.len(), offsets_m.len(), seeds.len());
    let mut drives = Vec::with_capacity(n_scenes * n_offsets * n_seeds);
    for (k, &seed) in seeds.iter().enumerate() {
        for (i, scene) in scenes.iter().enumerate() {
            for (j, &o) in offsets_m.iter().enumerate() {
                debug_assert_eq!(drives.len(), shard::drive_number(k, i, j, n_scenes, n_offsets));
                drives.push((shard::place(k, i, j, n_offsets, n_seeds), (scene, o, seed)));
            }
        }
    }
    drives
}

/// Refuses options that cannot make a dataset of `scenes`: too few offsets,
/// no seeds, a horizon or spacing that is not a length, a jitter or offset
/// off the road, more drives than `MAX_DRIVES`.
fn check_options(opts: &DatasetOptions, scenes: &[std::sync::Arc<Scene>]) -> Result<()> {
    if opts.offsets_m.len() < 3 {
        bail!("--offsets: need at least 3 lateral offsets to form a triplet, got {}", opts.offsets_m.len());
    }
    if opts.seeds == 0 {
        bail!("--seeds must be at least 1");
    }
    for (name, v) in [("horizon", opts.horizon_m), ("station spacing", opts.station_spacing_m)] {
        if !(v.is_finite() && v > 0.0) {
            bail!("{name} must be a positive number of metres, got {v}");
        }
    }
    let j = opts.lateral_jitter_m;
    if !(j.is_finite() && j >= 0.0) {
        bail!("--lateral-jitter must be a non-negative number of metres, got {j}");
    }
    for scene in scenes {
        for &o in &opts.offsets_m {
            check_lateral_offset(scene, o)?;
            for held in [o - j, o + j] {
                check_lateral_offset(scene, held)
                    .with_context(|| format!("--offsets {o} m with --lateral-jitter {j} m"))?;
            }
        }
    }
    let drives = scenes.len() as u128 * opts.offsets_m.len() as u128 * opts.seeds as u128;
    if drives > MAX_DRIVES as u128 {
        bail!(
            "--seeds {} x {} offsets x {} scenes = {drives} drives; at most {MAX_DRIVES} (a 64-seed dataset of 30 scenes at 5 offsets is 9,600)",
            opts.seeds,
            opts.offsets_m.len(),
            scenes.len()
        );
    }
    Ok(())
}

/// Drives every (scene, offset, seed) not finished by an interrupted run
/// into `opts.out`, keeps the images and labels, and saves the dataset.
pub fn generate(opts: &DatasetOptions) -> Result<Generated> {
    let scenes = load_scenes(&opts.scenes)?;
    check_options(opts, &scenes)?;
    let Some(last_seed) = opts.first_seed.checked_add(opts.seeds - 1) else {
        bail!("--first-seed {} with --seeds {}: the seeds run past 2^64", opts.first_seed, opts.seeds);
    };
    let seeds: Vec<u64> = (opts.first_seed..=last_seed).collect();
    let shard = match opts.shard {
        None => None,
        Some((index, count)) => {
            let scenes = scenes.iter().map(|s| (s.name.clone(), format!("{:016x}", s.content_hash))).collect();
            Some(Shard { index, count, scenes, seeds: seeds.clone(), drbench_version: crate::VERSION.to_string() })
        }
    };
    let mut drives = drive_order(&scenes, &opts.offsets_m, &seeds);
    if let Some(shard) = &shard {
        drives = drives.into_iter().enumerate().filter(|(n, _)| shard.takes(*n)).map(|(_, d)| d).collect();
    }
    let bar = ProgressBar::new(drives.len() as u64);
    if !opts.show_progress {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    bar.set_style(ProgressStyle::with_template("drives {bar:30} {pos}/{len} {elapsed_precise} eta {eta}").unwrap());
    let pool = rayon::ThreadPoolBuilder::new().num_threads(opts.jobs.unwrap_or(0)).build()?;
    let kept = opts.out.join(DRIVES);
    let mut results: Vec<(usize, (Dataset, bool))> = pool.install(|| {
        drives
            .iter()
            .par_bridge() // the threads take the drives in order, so whole seeds finish first
            .map(|&(place, (scene, o, seed))| {
                let r = kept_drive(&kept.join(format!("{}_{o}_seed{seed}", scene.name)), scene, o, seed, opts);
                bar.inc(1);
                Ok((place, r?))
            })
            .collect::<Result<_>>()
    })?;
    results.sort_unstable_by_key(|r| r.0);
    let results: Vec<(Dataset, bool)> = results.into_iter().map(|r| r.1).collect();
    bar.finish_and_clear();
    let reused = results.iter().filter(|r| r.1).count();
    let dropped = results.iter().map(|r| r.0.manifest.near_traffic_dropped.unwrap_or(0)).sum();
    let mut data = Dataset::new(Manifest { shard, ..manifest(opts, dropped) });
    for (drive, _) in results {
        data.append(drive);
    }
    data.save(&opts.out)?;
    fs::remove_dir_all(&kept).with_context(|| format!("cannot remove {}", kept.display()))?;
    Ok(Generated { data, reused })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drives_are_made_seed_by_seed_and_kept_in_dataset_order() {
        let order = drive_order(&["a", "b"], &[-1.0, 0.0, 1.0], &[0, 1, 2]);
        // Made seed by seed: the first 6 drives are seed 0 of every (scene, offset).
        let seeds: Vec<u64> = order.iter().map(|d| d.1 .2).collect();
        assert_eq!(seeds, [[0; 6], [1; 6], [2; 6]].concat());
        // Their places are the dataset's order: scene, then offset, then seed.
        let mut placed: Vec<_> = order.iter().map(|&(place, (s, o, seed))| (place, (*s, o, seed))).collect();
        placed.sort_by_key(|d| d.0);
        let mut expected = Vec::new();
        for s in ["a", "b"] {
            for o in [-1.0, 0.0, 1.0] {
                for seed in 0..3 {
                    expected.push((expected.len(), (s, o, seed)));
                }
            }
        }
        assert_eq!(placed, expected);
    }

    fn options(exact_phase: bool, lateral_jitter_m: f64) -> DatasetOptions {
        DatasetOptions {
            scenes: vec![concat!(env!("CARGO_MANIFEST_DIR"), "/tests/scenes/short_poles.yaml").into()],
            out: PathBuf::new(),
            offsets_m: vec![-2.0, 0.0, 2.0],
            seeds: 2,
            first_seed: 0,
            shard: None,
            horizon_m: 5.0,
            station_spacing_m: 2.0,
            exact_phase,
            lateral_jitter_m,
            jobs: Some(1),
            show_progress: false,
            command: String::new(),
        }
    }

    #[test]
    fn a_repeat_drive_moves_by_at_most_a_sweep_along_and_the_jitter_across() {
        let opts = options(false, 0.05);
        let scene = &load_scenes(&opts.scenes).unwrap()[0];
        let travel = sweep_travel_m(scene);
        let draws: Vec<(f64, f64)> = (0..50)
            .flat_map(|seed| opts.offsets_m.iter().map(move |&o| (o, seed)))
            .map(|(o, seed)| jitter(scene, o, seed, &opts))
            .collect();
        assert!(
            draws.iter().all(|&(along, across)| (0.0..travel).contains(&along) && across.abs() <= 0.05),
            "{draws:?}"
        );
        // Every (offset, seed) is its own drive, and the draws fill their ranges.
        let mut alongs: Vec<f64> = draws.iter().map(|d| d.0).collect();
        alongs.sort_by(f64::total_cmp);
        alongs.dedup();
        assert_eq!(alongs.len(), draws.len());
        assert!(alongs[0] < 0.1 * travel && alongs[alongs.len() - 1] > 0.9 * travel);
        assert!(draws.iter().any(|d| d.1 < -0.04) && draws.iter().any(|d| d.1 > 0.04));
        assert_eq!(jitter(scene, 0.0, 3, &options(true, 0.0)), (0.0, 0.0));
    }

    #[test]
    fn a_phase_jittered_drive_keeps_its_stations_where_they_are() {
        let opts = options(true, 0.0);
        let scene = &load_scenes(&opts.scenes).unwrap()[0];
        let travel = sweep_travel_m(scene);
        let stations = |exact_phase: bool| {
            let data = drive(scene, 0.0, 1, &options(exact_phase, 0.0)).unwrap();
            data.manifest.samples.iter().map(|s| (s.station, s.s_m, s.drift_m)).collect::<Vec<_>>()
        };
        let (exact, moved) = (stations(true), stations(false));
        assert!(exact.len() >= 3 && exact.len() == moved.len(), "{exact:?} {moved:?}");
        for (station, s_m, _) in exact.iter().chain(&moved) {
            // A station's image is the drive's first sweep past the station.
            let past = s_m - scene.spec.ego.start_s - opts.station_spacing_m * *station as f64;
            assert!((0.0..1.5 * travel).contains(&past), "station {station} at {s_m} m");
        }
        // The sweeps fall elsewhere along the road, and the odometry sees it.
        let column = |v: &[(u32, f64, f64)], f: fn(&(u32, f64, f64)) -> f64| v.iter().map(f).collect::<Vec<f64>>();
        assert_ne!(column(&exact, |s| s.1), column(&moved, |s| s.1));
        assert_ne!(column(&exact, |s| s.2), column(&moved, |s| s.2));
    }
}
