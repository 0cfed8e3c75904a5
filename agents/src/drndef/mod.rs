//! DRNDEF perception (paper section III): range images, the learned drift
//! ranker, its dataset and training, its explanation (GradCAM or the sector
//! head's own), and the features it hands to the planner.

pub mod by_place;
pub mod ceiling;
pub mod conv_stack;
pub mod dataset;
pub mod deletion;
pub mod features;
pub mod gradcam;
pub mod ground;
pub mod loss;
pub mod model_file;
pub mod network;
pub mod range_image;
pub mod sector_head;
pub mod stations;
pub mod train;

pub use dataset::{Dataset, DatasetError, Label, Manifest, Sample};
pub use features::{select, PixelFacts, Selection, SelectionConfig};
pub use gradcam::{explain, explain_activations, grad_cam, Explained};
pub use model_file::{DriftRanker, ModelError};
pub use network::{HeadKind, Ranker};
pub use range_image::RangeImage;
pub use stations::{Pair, Station, StationConfig, Triplet};
pub use train::{train, EpochReport, TrainConfig, Trained};
