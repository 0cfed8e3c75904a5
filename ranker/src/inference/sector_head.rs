//! The sector head: the rank as a sum of deep-pixel contributions.
//!
//! Each deep pixel (row r, deep column j) gets a score u from its channels
//! alone (two 1 x 1 convolutions), and the rank is
//! z = sum over (r, j) of w[class(j), r] u[r, j] / SECTOR_COLUMNS,
//! with the width cut into `SECTORS` azimuth sectors of 24 deg and one
//! weight per (row, sector) that a sector shares with its mirror image
//! (left and right alike, as mirror augmentation assumes). Unlike the
//! paper's fully connected head, no weight belongs to one azimuth pixel;
//! and since z is linear in the contributions, they are its exact
//! explanation (a class activation map in the sense of Zhou et al. 2016),
//! where GradCAM on a nonlinear head is an approximation.

use burn::module::Param;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::{LeakyRelu, LeakyReluConfig};
use burn::prelude::*;

use crate::inference::network::DEEP_COLUMNS;
use crate::inference::range_image::ROWS;

/// Azimuth sectors across the deep map's width (24 deg each).
pub const SECTORS: usize = 15;
/// Deep columns a sector spans.
pub const SECTOR_COLUMNS: usize = DEEP_COLUMNS / SECTORS;
/// Sectors up to mirroring: the forward sector and seven left/right pairs,
/// numbered by distance from the front.
pub const SECTOR_CLASSES: usize = SECTORS / 2 + 1;
/// Channels of the per-pixel score's hidden layer.
const HIDDEN: usize = 16;

/// The sector class of deep column `j`: 0 for the sector straight ahead
/// (deep column 112, image column 900), up to 7 for the one behind. The
/// mirror image's column 224 - j has the same class.
pub fn sector_class(j: usize) -> usize {
    (j / SECTOR_COLUMNS).abs_diff(SECTORS / 2)
}

/// The head (see the module's doc).
#[derive(Module, Debug)]
pub struct SectorHead {
    hidden: Conv2d,
    score: Conv2d,
    /// w, \[SECTOR_CLASSES, ROWS\].
    weights: Param<Tensor<2>>,
    act: LeakyRelu,
}

impl SectorHead {
    /// A head over `channels` input channels, every weight w = 1 / ROWS, so
    /// that a fresh head's rank is the sum over the sectors of their mean
    /// score: each sector's evidence counts at the scale of one score, and
    /// Adam's steps (lr 1e-3) move the weights by a useful fraction.
    pub fn new(channels: usize, device: &Device) -> Self {
        let weights = Tensor::ones([SECTOR_CLASSES, ROWS], device).div_scalar(ROWS as f32);
        Self {
            hidden: Conv2dConfig::new([channels, HIDDEN], [1, 1]).init(device),
            score: Conv2dConfig::new([HIDDEN, 1], [1, 1]).init(device),
            weights: Param::from_tensor(weights),
            act: LeakyReluConfig::new().with_negative_slope(0.1).init(),
        }
    }

    /// Each deep pixel's share of the rank, \[B, 1, ROWS, DEEP_COLUMNS\], from
    /// the activations \[B, C, ROWS, DEEP_COLUMNS\]; they sum to z.
    pub fn contributions(&self, activations: Tensor<4>) -> Tensor<4> {
        let u = self.score.forward(self.act.forward(self.hidden.forward(activations)));
        let w = self.weights.val();
        let class: Vec<i64> = (0..DEEP_COLUMNS).map(|j| sector_class(j) as i64).collect();
        let class = Tensor::<1, Int>::from_data(TensorData::new(class, [DEEP_COLUMNS]), &w.device());
        // [DEEP_COLUMNS, ROWS] -> [1, 1, ROWS, DEEP_COLUMNS]
        let per_pixel = w.select(0, class).transpose().div_scalar(SECTOR_COLUMNS as f32);
        u * per_pixel.unsqueeze::<4>()
    }

    /// The rank z of each activation map, \[B\].
    pub fn forward(&self, activations: Tensor<4>) -> Tensor<1> {
        self.contributions(activations).flatten::<2>(1, 3).sum_dim(1).flatten::<1>(0, 1)
    }
}
