//! The offset head: from one range image, a score for each of the
//! candidate lateral offsets across the road (higher, less drift expected
//! there), wherever the car is now.
//!
//! Each deep pixel (row r, deep column j) gets a score u_k for each
//! candidate k from its channels alone (two 1 x 1 convolutions), and
//! z_k = sum over (r, j) of w[k, sector(j), r] u_k[r, j] / SECTOR_COLUMNS,
//! with the width cut into the sector head's 15 azimuth sectors of 24 deg.
//! Unlike the sector head, a sector does not share its weight with its
//! mirror image: which side a pole row stands on decides which offset is
//! nearer it. Mirror augmentation (the image mirrored, the candidates
//! reversed) teaches the symmetry instead. As in the sector head, each z_k
//! is a sum of pixel contributions.

use burn::module::Param;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::{LeakyRelu, LeakyReluConfig};
use burn::prelude::*;

use crate::inference::network::DEEP_COLUMNS;
use crate::inference::range_image::ROWS;
use crate::inference::sector_head::{SECTORS, SECTOR_COLUMNS};

/// The candidate offsets (m, Frenet d, + left of the centre line) the head
/// scores: the ranker's dataset's default offsets, whose labels it learns
/// from. Symmetric, so that mirroring reverses them.
pub const OFFSET_CANDIDATES_M: [f64; 5] = [-5.0, -2.5, 0.0, 2.5, 5.0];
/// How many candidates.
pub const CANDIDATES: usize = OFFSET_CANDIDATES_M.len();
/// Channels of the per-pixel scores' hidden layer.
const HIDDEN: usize = 16;

/// The index of `offset_m` among the candidates, if it is one (to 1 mm).
pub fn candidate_index(offset_m: f64) -> Option<usize> {
    OFFSET_CANDIDATES_M.iter().position(|c| (c - offset_m).abs() < 1e-3)
}

/// The index of candidate `k` in the mirrored world: the offsets reversed.
pub fn mirrored_candidate(k: usize) -> usize {
    CANDIDATES - 1 - k
}

/// The head (see the module's doc).
#[derive(Module, Debug)]
pub struct OffsetHead {
    hidden: Conv2d,
    score: Conv2d,
    /// w, \[CANDIDATES, SECTORS, ROWS\].
    weights: Param<Tensor<3>>,
    act: LeakyRelu,
}

impl OffsetHead {
    /// A head over `channels` input channels, every weight 1 / ROWS (as the
    /// sector head's, so that a sector's evidence counts at the scale of one
    /// score).
    pub fn new(channels: usize, device: &Device) -> Self {
        let weights = Tensor::ones([CANDIDATES, SECTORS, ROWS], device).div_scalar(ROWS as f32);
        Self {
            hidden: Conv2dConfig::new([channels, HIDDEN], [1, 1]).init(device),
            score: Conv2dConfig::new([HIDDEN, CANDIDATES], [1, 1]).init(device),
            weights: Param::from_tensor(weights),
            act: LeakyReluConfig::new().with_negative_slope(0.1).init(),
        }
    }

    /// Each deep pixel's share of each candidate's score,
    /// \[B, CANDIDATES, ROWS, DEEP_COLUMNS\], from the activations
    /// \[B, C, ROWS, DEEP_COLUMNS\]; over the pixels they sum to z_k.
    pub fn contributions(&self, activations: Tensor<4>) -> Tensor<4> {
        let u = self.score.forward(self.act.forward(self.hidden.forward(activations)));
        let w = self.weights.val();
        let sector: Vec<i64> = (0..DEEP_COLUMNS).map(|j| (j / SECTOR_COLUMNS) as i64).collect();
        let sector = Tensor::<1, Int>::from_data(TensorData::new(sector, [DEEP_COLUMNS]), &w.device());
        // [K, DEEP_COLUMNS, ROWS] -> [1, K, ROWS, DEEP_COLUMNS]
        let per_pixel = w.select(1, sector).swap_dims(1, 2).div_scalar(SECTOR_COLUMNS as f32);
        u * per_pixel.unsqueeze::<4>()
    }

    /// The candidates' scores of each activation map, \[B, CANDIDATES\].
    pub fn forward(&self, activations: Tensor<4>) -> Tensor<2> {
        self.contributions(activations).sum_dim(3).sum_dim(2).flatten::<2>(1, 3)
    }
}
