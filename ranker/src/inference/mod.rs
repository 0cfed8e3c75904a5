//! From a scan to a rank, its explanation and the features it picks.

pub mod conv_stack;
pub mod features;
pub mod gradcam;
pub mod ground;
pub mod model_file;
pub mod network;
pub mod offset_head;
pub mod offset_ranker;
pub mod range_image;
pub mod sector_head;
