//! DRNDEF perception (paper section III): range images, the learned drift
//! ranker, its dataset and training, GradCAM, and the features it hands to
//! the planner.

pub mod ceiling;
pub mod dataset;
pub mod features;
pub mod gradcam;
pub mod loss;
pub mod model_file;
pub mod network;
pub mod range_image;
pub mod stations;
pub mod train;

pub use dataset::{Dataset, DatasetError, Label, Manifest, Sample};
pub use features::{select, Selection, SelectionConfig};
pub use gradcam::{explain, grad_cam, Explained};
pub use model_file::{DriftRanker, ModelError};
pub use network::Ranker;
pub use range_image::RangeImage;
pub use stations::{Pair, Station, StationConfig, Triplet};
pub use train::{train, EpochReport, TrainConfig, Trained};
