//! Files in and out: an episode's outputs, KITTI, rerun logs, plots.

pub mod kitti;
pub mod output;
pub mod plots;
pub mod recording;
