//! The command line's grammar: every subcommand and its arguments. The
//! options of `run`, `dataset` and `study` are their modules' own option
//! types, so a flag is declared once.

use std::path::PathBuf;

use clap::{Parser, Subcommand};
use ranker::TrainConfig;

use crate::commands::dataset::DatasetOptions;
use crate::commands::oracle::OracleOptions;
use crate::commands::run::{RunOptions, DEFAULT_SEEDS};
use crate::commands::study::StudyOptions;
use crate::measure::groups::SummaryOptions;

/// The `drbench` command line.
#[derive(Parser)]
#[command(name = "drbench", version = crate::VERSION, about = "Simulator and benchmark harness for drift-aware lidar navigation")]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand)]
pub enum Command {
    /// Run every (scene, agent, seed) episode and write the summary.
    Run(RunOptions),
    /// Generate the ranker's dataset: drive each scene at several lateral
    /// offsets with `vc`, keep range images and the drift ahead.
    Dataset(DatasetOptions),
    /// Train the drift ranker on a dataset; saves the best model and its provenance.
    Train(TrainArgs),
    /// One dataset of the images of several (made on other machines or
    /// from other scene sets with the same settings; no scene in two).
    DatasetMerge {
        /// The datasets' directories, in the order their images go.
        #[arg(required = true, num_args = 2..)]
        datasets: Vec<PathBuf>,
        /// The merged dataset's directory (not one of the inputs).
        #[arg(long)]
        out: PathBuf,
    },
    /// What a dataset's labels can teach: the split-seed agreement on pairs
    /// and triplets of offsets (a perfect predictor's ceiling) and trivial
    /// baselines, before any model.
    DatasetStats {
        /// The dataset's directory.
        dataset: PathBuf,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Pictures of the ranker's explanation map on a dataset (one PNG per
    /// scene), and the model's accuracy, feature classes and deletion test there.
    Explain {
        /// The dataset's directory.
        dataset: PathBuf,
        /// The ranker model [default: the built-in models/ranker.bpk]; an
        /// offset ranker's (`train --head offsets`) prints what its choices
        /// are worth on each scene instead.
        #[arg(long)]
        model: Option<PathBuf>,
        /// Other models to score on the same items, each with the model's
        /// lead over it and its interval (repeatable).
        #[arg(long)]
        against: Vec<PathBuf>,
        /// Ranks to score the same way: a file of one number per line, one
        /// line per image of the dataset in manifest order, higher where
        /// less drift is predicted (e.g. `scripts/feature_rival.py
        /// --ranks-out`; repeatable).
        #[arg(long, value_name = "FILE")]
        against_ranks: Vec<PathBuf>,
        /// Also write the model's rank of every image to FILE, one per line
        /// in manifest order (what `--against-ranks` reads).
        #[arg(long, value_name = "FILE")]
        ranks_out: Option<PathBuf>,
        /// Directory of the pictures.
        #[arg(long)]
        out: PathBuf,
    },
    /// Scene files: `drbench scenes generate` writes procedural ones.
    Scenes {
        /// What to do.
        #[command(subcommand)]
        what: ScenesCommand,
    },
    /// Check scene files without running them.
    Validate {
        /// Scene files.
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
    },
    /// Rebuild (and merge) the summary from finished episodes.
    Report {
        /// Run (or shard) directories with finished episodes.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Where to write the summary [default: the first DIR].
        #[arg(long)]
        out: Option<PathBuf>,
        /// How the agents are compared.
        #[command(flatten)]
        summary: SummaryOptions,
    },
    /// The oracle reference for lateral placement: `vc` holding each of
    /// several fixed offsets on seeds the benchmark does not use; writes
    /// each scene's offset of least drift (or, with --one-for-all, the one
    /// offset best over all the scenes) for `run --reference`.
    Oracle(OracleOptions),
    /// One agent in two runs (another model, build or parameter), paired by
    /// scene and seed: the change of APE and DRL with 95% intervals.
    Compare {
        /// The run to compare against.
        before: PathBuf,
        /// The run whose change is measured.
        after: PathBuf,
        /// Print JSON instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// Experiments on where the odometry's error comes from: `vc` drives
    /// each scene, the sweeps are replayed through odometry variants, and the
    /// signed end errors are printed (means over seeds).
    Study {
        /// Scenes, seeds and variants.
        #[command(flatten)]
        options: StudyOptions,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Benchmarks: medians on this machine.
    Bench {
        /// Which benchmark.
        #[command(subcommand)]
        what: BenchCommand,
    },
}

/// The subcommands of `drbench scenes`.
#[derive(Subcommand)]
pub enum ScenesCommand {
    /// Write procedural scenes (for the ranker's training set: the
    /// benchmark's and the ablation's scenes are its test set): random
    /// per-side mixes of poles, trees, walls, buildings, platforms, signs,
    /// hedges, bends, grades and traffic, each valid under `drbench validate`.
    Generate {
        /// How many scenes.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=10_000))]
        n: u64,
        /// The generator's seed: the same seed writes the same files.
        #[arg(long)]
        seed: u64,
        /// The frontages a block may get, comma-separated, from open, trees,
        /// wall, buildings, hedge (all by default); the allowed ones keep
        /// their relative weights.
        #[arg(long, value_delimiter = ',', num_args = 1)]
        frontages: Vec<sim::scene::generate::Frontage>,
        /// Urban streets instead (scenes/urban/): parked cars, lamps, bins,
        /// bollards, fences, bushes and façades behind one near-roadside
        /// contrast of the benchmark's kind, traffic in every other scene.
        #[arg(long, conflicts_with = "frontages")]
        urban: bool,
        /// Directory of the scene files (created if missing).
        #[arg(long)]
        out: PathBuf,
    },
}

/// The arguments of `drbench train`.
#[derive(clap::Args)]
pub struct TrainArgs {
    /// The dataset's directory.
    pub dataset: PathBuf,
    /// Where the model goes (its provenance beside it).
    #[arg(long)]
    pub out: PathBuf,
    /// Epochs to train (the best is kept).
    #[arg(long, default_value_t = TrainConfig::default().epochs)]
    pub epochs: usize,
    /// Seed of the split, the initialisation and the batch order.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The loss: `ranking` (pairs with soft targets) or `paper` (eq. 1, triplets).
    #[arg(long, default_value = "ranking")]
    pub loss: ranker::training::LossKind,
    /// The network's head: `sectors` (pooled over azimuth sectors, exactly
    /// explained), `dense` (the paper's fully connected layers, GradCAM), or
    /// `offsets` (an offset ranker for `offset-ranker`: a score for each of
    /// the dataset's default offsets from every image).
    #[arg(long, default_value = "sectors")]
    pub head: ranker::HeadKind,
    /// The label the offsets are ordered by: `drift` (over the stretch
    /// ahead), `rate`, or `spread` (of the error over the seeds).
    #[arg(long, default_value = "drift")]
    pub label: ranker::Label,
    /// A dataset of scenes never trained on, to report the model's accuracy on.
    #[arg(long)]
    pub test: Option<PathBuf>,
    /// Train on the images of the seeds below N only, with labels over
    /// every seed: the training's cost stays as the labels' seeds grow.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub image_seeds: Option<u64>,
}

/// The scene the single-scene benchmarks use by default.
const BENCH_SCENE: &str = "scenes/poles_platforms_dense_vs_trees.yaml";

/// The benchmarks.
#[derive(Subcommand)]
pub enum BenchCommand {
    /// Time per VLP-16 sweep, ours against rapier's query pipeline.
    Lidar {
        /// The scene to sweep.
        #[arg(long, default_value = BENCH_SCENE)]
        scene: PathBuf,
        /// Sweeps timed.
        #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u64).range(1..))]
        scans: u64,
        /// Print JSON, one object per line.
        #[arg(long)]
        json: bool,
    },
    /// Time per CEM-MPC cycle, on all cores and on one.
    Planner {
        /// Samples per CEM iteration.
        #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(2..))]
        samples: u64,
        /// Cycles timed.
        #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..))]
        cycles: u64,
        /// Instead of timing, the medians over a first cycle's samples
        /// (cost, residuals, feasible share) after each of N optimizer iterations.
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=1000))]
        trace: Option<u64>,
        /// Print JSON, one object per line.
        #[arg(long)]
        json: bool,
    },
    /// Time per scan of ours's perception (range image, ranker, GradCAM) and training throughput.
    Ranker {
        /// The scene whose scans are perceived.
        #[arg(long, default_value = BENCH_SCENE)]
        scene: PathBuf,
        /// The ranker model [default: the built-in models/ranker.bpk].
        #[arg(long)]
        model: Option<PathBuf>,
        /// Scans timed.
        #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u64).range(1..))]
        runs: u64,
        /// Print JSON, one object per line.
        #[arg(long)]
        json: bool,
    },
    /// Every benchmark in one table, and the wall time of the default benchmark.
    All {
        /// Skip the default benchmark run (minutes).
        #[arg(long)]
        no_run: bool,
        /// Seeds of the default benchmark run.
        #[arg(long, default_value_t = DEFAULT_SEEDS, value_parser = clap::value_parser!(u64).range(1..))]
        seeds: u64,
        /// Print JSON, one object per line.
        #[arg(long)]
        json: bool,
    },
    /// Time per sweep of the whole odometry, on one core.
    Odometry {
        /// The scene `vc` drives to record the sweeps.
        #[arg(long, default_value = BENCH_SCENE)]
        scene: PathBuf,
        /// Sweeps timed.
        #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u64).range(3..))]
        sweeps: u64,
        /// Print JSON, one object per line.
        #[arg(long)]
        json: bool,
    },
}
