//! drbench: episodes, metrics, reports, benchmarks and the command line,
//! on top of the `sim` world and the `agents`.

#![warn(missing_docs)]

pub mod bench;
pub mod cli;
pub mod dataset;
pub mod drift;
pub mod episode;
pub mod kitti;
pub mod metrics;
pub mod output;
pub mod plots;
pub mod ranker;
pub mod recording;
pub mod run;
pub mod stats;
pub mod study;
pub mod summary;
pub mod tally;
