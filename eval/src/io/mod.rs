//! Files in and out: an episode's outputs, KITTI, rerun logs, plots, and
//! the ranker's reports as text.

pub mod kitti;
pub mod output;
pub mod plots;
pub mod recording;
