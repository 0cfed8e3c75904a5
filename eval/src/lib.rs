//! drbench: episodes, metrics, reports, benchmarks and the command line,
//! on top of the `sim` world and the `agents`.

#![warn(missing_docs)]

/// drbench's version and the git commit it was built from, e.g.
/// `0.1.0 (4ce826fb2a1c)`: `--version`, and `metrics.json`'s
/// `drbench_version`, so that `run` redoes the episodes of another build.
pub const VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), " (", env!("DRBENCH_COMMIT"), ")");

pub mod bench;
pub mod cli;
pub mod compare;
pub mod comparison;
pub mod dataset;
pub mod drift;
pub mod episode;
pub mod feature_classes;
pub mod heap;
pub mod kitti;
pub mod metrics;
pub mod oracle;
pub mod output;
pub mod plots;
pub mod ranker;
pub mod ranker_text;
pub mod recording;
pub mod reference;
pub mod repeat;
pub mod roster;
pub mod run;
pub mod stats;
pub mod study;
pub mod summary;
pub mod tally;
