//! drbench: episodes, metrics, reports, benchmarks and the command line,
//! on top of the `sim` world and the `agents`, in four layers, each using
//! only those before it:
//!
//! - [`measure`]: what an episode's numbers are (the tally of a drive, the
//!   drift, the metrics) and the statistics over episodes (intervals, tests,
//!   the summary's groups and comparisons);
//! - [`episode`]: the episode pipeline (world, lidar, odometry, agent, step
//!   by step), which agents a run drives, and the seeds' repeat drives;
//! - [`io`]: files in and out (episode outputs, KITTI, rerun logs, plots);
//! - [`commands`]: one module per subcommand of the `drbench` binary.

#![warn(missing_docs)]

/// drbench's version and the git commit it was built from, e.g.
/// `0.1.0 (4ce826fb2a1c)`: `--version`, and `metrics.json`'s
/// `drbench_version`, so that `run` redoes the episodes of another build.
pub const VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), " (", env!("DRBENCH_COMMIT"), ")");

pub mod cli;
pub mod commands;
pub mod episode;
pub mod heap;
pub mod io;
pub mod measure;
