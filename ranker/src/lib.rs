//! DRNDEF's drift ranker (paper section III), in four parts:
//!
//! - [`inference`]: a scan's range image, the network and its heads, the
//!   rank and its explanation (GradCAM, or the sector head's own), and the
//!   features the explanation picks for the planner. This is all an agent
//!   needs.
//! - [`dataset`]: the dataset's files (images, classes, the manifest of
//!   labels) and the stations, pairs and triplets made from them.
//! - [`training`] (feature `training`): the losses and the training loop.
//! - [`evaluation`]: what the labels allow (the split-half ceiling and the
//!   fixed rules), accuracies by place with intervals, the deletion test.

#![warn(missing_docs)]

pub mod dataset;
pub mod evaluation;
pub mod inference;
#[cfg(feature = "training")]
pub mod training;

pub use dataset::stations::{Pair, Station, StationConfig, Triplet};
pub use dataset::{Dataset, DatasetError, Label, Manifest, Sample};
pub use inference::features::{select, PixelFacts, Selection, SelectionConfig};
pub use inference::gradcam::{explain, explain_activations, grad_cam, Explained};
pub use inference::model_file::{DriftRanker, ModelError};
pub use inference::network::{HeadKind, Ranker};
pub use inference::offset_head::OFFSET_CANDIDATES_M;
pub use inference::offset_ranker::{OffsetRanker, OffsetScores};
pub use inference::range_image::RangeImage;
#[cfg(feature = "training")]
pub use training::{train, EpochReport, TrainConfig, Trained};
