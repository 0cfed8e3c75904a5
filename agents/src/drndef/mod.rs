//! DRNDEF perception (paper section III): range images for the learned drift
//! ranker. (The ranker, its training and GradCAM are still to come.)

pub mod range_image;

pub use range_image::RangeImage;
