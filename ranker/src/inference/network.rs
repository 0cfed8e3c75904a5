//! The drift ranker (paper section III-C): five blocks of convolution ->
//! BatchNorm -> LeakyReLU(0.1) with circular padding along the width (the
//! image is a full turn) and zero padding along the height, then max-pooling,
//! one of two heads to one scalar rank z (higher z, lower drift): the
//! paper's max-pool, flatten and fully connected layers, or a head pooled
//! over azimuth sectors; or, instead of one rank, a score for each candidate
//! offset across the road (the offset head).
//!
//! Sized for a 2-core CPU (docs/ranker.md, "The parts"): the first block strides
//! the full 16 x 1800 image by 4 along the width, the second by 2, so the
//! deep blocks work on 16 x 225 maps; about 0.2 M parameters.

use burn::module::{ModuleVisitor, Param};
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::pool::{MaxPool2d, MaxPool2dConfig};
use burn::nn::{BatchNorm, BatchNormConfig, LeakyRelu, LeakyReluConfig, Linear, LinearConfig, PaddingConfig2d};
use burn::prelude::*;
use std::sync::{Mutex, MutexGuard};

pub use crate::inference::offset_head::OffsetHead;
pub use crate::inference::sector_head::SectorHead;

/// Image size the ranker takes: the VLP-16 range image.
pub use crate::inference::range_image::{COLUMNS, ROWS};
/// Range normalisation of the input (m), as the reference code.
pub const R_MAX: f32 = 45.0;

/// Pads the width (dim 3) circularly: the first `p` columns get the image's
/// last `p` and the other way round. burn has no circular mode; slicing and
/// concatenating is one.
pub fn circular_pad_width(x: Tensor<4>, p: usize) -> Tensor<4> {
    if p == 0 {
        return x;
    }
    let w = x.dims()[3];
    let left = x.clone().narrow(3, w - p, p);
    let right = x.clone().narrow(3, 0, p);
    Tensor::cat(vec![left, x, right], 3)
}

/// One block: circular width pad, conv (zero height pad), BatchNorm, LeakyReLU.
#[derive(Module, Debug)]
pub struct ConvBlock {
    pub(super) conv: Conv2d,
    pub(super) norm: BatchNorm,
    pub(super) act: LeakyRelu,
    #[module(skip)]
    pub(super) width_pad: usize,
}

impl ConvBlock {
    fn new(channels: [usize; 2], kernel: [usize; 2], stride: [usize; 2], width_pad: usize, device: &Device) -> Self {
        let height_pad = kernel[0] / 2;
        let conv = Conv2dConfig::new(channels, kernel)
            .with_stride(stride)
            .with_padding(PaddingConfig2d::Explicit(height_pad, 0, height_pad, 0))
            .init(device);
        Self {
            conv,
            norm: BatchNormConfig::new(channels[1]).init(device),
            act: LeakyReluConfig::new().with_negative_slope(0.1).init(),
            width_pad,
        }
    }

    /// Conv, BatchNorm and LeakyReLU of `x`, padded circularly along the width.
    pub fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        self.act.forward(self.norm.forward(self.conv.forward(circular_pad_width(x, self.width_pad))))
    }
}

/// Which head turns the deep maps into the rank.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeadKind {
    /// The paper's: max-pool, flatten and three fully connected layers. Its
    /// first layer has a weight per deep pixel, so what it learns is tied to
    /// azimuth; GradCAM explains it.
    Dense,
    /// The sector head (`sector_head.rs`): a score per deep pixel from its
    /// channels, summed with a weight per (row, azimuth sector) that a
    /// sector shares with its mirror image. The rank is a sum of pixel
    /// contributions, which are its exact explanation.
    #[default]
    Sectors,
    /// The offset head (`offset_head.rs`): not one rank of the image but a
    /// score for each candidate offset across the road, read from the image
    /// at wherever the car is. An `OffsetRanker`'s, not a `DriftRanker`'s.
    Offsets,
}

impl std::str::FromStr for HeadKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "dense" => Ok(HeadKind::Dense),
            "sectors" => Ok(HeadKind::Sectors),
            "offsets" => Ok(HeadKind::Offsets),
            _ => Err(format!("`{s}`: the heads are `sectors`, `dense` and `offsets`")),
        }
    }
}

/// The drift ranker (paper Fig. 2): five conv blocks, then one of two heads
/// to one rank, or the offset head to a score per candidate offset. The
/// dense head's layers sit at the top level (`fc1`..`fc3`), where the first
/// shipped models have them, so those still load; exactly one head is
/// present.
#[derive(Module, Debug)]
pub struct Ranker {
    blocks: Vec<ConvBlock>,
    pool: MaxPool2d,
    fc1: Option<Linear>,
    fc2: Option<Linear>,
    fc3: Option<Linear>,
    sectors: Option<SectorHead>,
    offsets: Option<OffsetHead>,
    act: LeakyRelu,
}

/// Channels of the five blocks' outputs; the fifth is the explained layer.
pub const CHANNELS: [usize; 5] = [8, 16, 16, 16, 8];
const POOL: [usize; 2] = [2, 5];
/// Width of the deep maps: 1800 / 4 / 2.
pub const DEEP_COLUMNS: usize = COLUMNS / 8;
const FLAT: usize = CHANNELS[4] * (ROWS / POOL[0]) * (DEEP_COLUMNS / POOL[1]);

/// burn draws initial weights from one generator per process
/// (`Backend::seed`), and draws a parameter's only at its first use, so a
/// seed fixes an init only if no other thread draws between the seed and the
/// last draw. Every network built here draws all its weights under this lock.
static BURN_RNG: Mutex<()> = Mutex::new(());

/// Runs `init` on burn's generator seeded with `seed` and draws every weight
/// of what it builds, no other thread drawing meanwhile: the same seed gives
/// the same weights, whatever runs beside it. `init` must not build a
/// [`Ranker`] (the lock is not reentrant); use [`Ranker::seeded`] for that.
pub fn seeded_init<M: Module>(seed: u64, device: &Device, init: impl FnOnce() -> M) -> M {
    let _drawing = drawing();
    device.seed(seed);
    drawn(init())
}

/// Holds burn's generator for this thread. A lock poisoned by a panic is
/// taken as it is: a seeded init seeds the generator afresh, so what the
/// panicking holder drew does not matter.
fn drawing() -> MutexGuard<'static, ()> {
    BURN_RNG.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// `module` with every lazily initialised weight drawn.
fn drawn<M: Module>(module: M) -> M {
    struct Draw;
    impl ModuleVisitor for Draw {
        fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
            param.val();
        }
    }
    module.visit(&mut Draw);
    module
}

impl Ranker {
    /// A network with freshly initialised weights and the `head` on `device`
    /// (drawn from burn's generator as it stands; [`Ranker::seeded`] for
    /// weights that are a function of a seed).
    pub fn new(head: HeadKind, device: &Device) -> Self {
        let _drawing = drawing();
        drawn(Self::build(head, device))
    }

    /// A network whose initial weights are a function of `seed` alone.
    pub fn seeded(head: HeadKind, seed: u64, device: &Device) -> Self {
        seeded_init(seed, device, || Self::build(head, device))
    }

    fn build(head: HeadKind, device: &Device) -> Self {
        let c = CHANNELS;
        let blocks = vec![
            // 3 x 4 kernel at stride 4: each output column sees its own 4
            // input columns, so no width padding is needed.
            ConvBlock::new([1, c[0]], [3, 4], [1, 4], 0, device),
            ConvBlock::new([c[0], c[1]], [3, 3], [1, 2], 1, device),
            ConvBlock::new([c[1], c[2]], [3, 3], [1, 1], 1, device),
            ConvBlock::new([c[2], c[3]], [3, 3], [1, 1], 1, device),
            ConvBlock::new([c[3], c[4]], [3, 3], [1, 1], 1, device),
        ];
        let dense = head == HeadKind::Dense;
        Self {
            blocks,
            pool: MaxPool2dConfig::new(POOL).init(),
            fc1: dense.then(|| LinearConfig::new(FLAT, 64).init(device)),
            fc2: dense.then(|| LinearConfig::new(64, 16).init(device)),
            fc3: dense.then(|| LinearConfig::new(16, 1).init(device)),
            sectors: (head == HeadKind::Sectors).then(|| SectorHead::new(c[4], device)),
            offsets: (head == HeadKind::Offsets).then(|| OffsetHead::new(c[4], device)),
            act: LeakyReluConfig::new().with_negative_slope(0.1).init(),
        }
    }

    /// Which head this network has.
    pub fn head_kind(&self) -> HeadKind {
        if self.sectors.is_some() {
            HeadKind::Sectors
        } else if self.offsets.is_some() {
            HeadKind::Offsets
        } else {
            HeadKind::Dense
        }
    }

    /// The five conv blocks, input first.
    pub(super) fn blocks(&self) -> &[ConvBlock] {
        &self.blocks
    }

    #[cfg(test)]
    pub(super) fn blocks_mut(&mut self) -> &mut [ConvBlock] {
        &mut self.blocks
    }

    /// The sector head, if this network has it.
    pub fn sector_head(&self) -> Option<&SectorHead> {
        self.sectors.as_ref()
    }

    /// The convolutional stack: [B, 1, 16, 1800] -> the explained layer's
    /// activations [B, 8, 16, 225].
    pub fn features(&self, x: Tensor<4>) -> Tensor<4> {
        self.blocks.iter().fold(x, |x, b| b.forward(x))
    }

    /// The head: activations -> rank z, shape \[B\]. For the offset head,
    /// the best candidate's score: how little drift the best place in view
    /// promises.
    pub fn head(&self, a: Tensor<4>) -> Tensor<1> {
        if let Some(sectors) = &self.sectors {
            return sectors.forward(a);
        }
        if let Some(offsets) = &self.offsets {
            return offsets.forward(a).max_dim(1).flatten::<1>(0, 1);
        }
        let layers = [&self.fc1, &self.fc2, &self.fc3].map(|l| l.as_ref().expect("a ranker has one head"));
        let x = self.pool.forward(a).flatten::<2>(1, 3);
        let x = self.act.forward(layers[0].forward(x));
        let x = self.act.forward(layers[1].forward(x));
        layers[2].forward(x).flatten::<1>(0, 1)
    }

    /// The offset head's scores of each activation map, \[B, CANDIDATES\];
    /// `None` for a network with another head.
    pub fn offset_scores(&self, a: Tensor<4>) -> Option<Tensor<2>> {
        self.offsets.as_ref().map(|head| head.forward(a))
    }

    /// The rank of each image of `x` (batch x 1 x rows x columns).
    pub fn forward(&self, x: Tensor<4>) -> Tensor<1> {
        self.head(self.features(x))
    }
}
