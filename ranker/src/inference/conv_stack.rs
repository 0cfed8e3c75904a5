//! The ranker's convolutional stack for inference, outside burn: each
//! block's BatchNorm folded into its convolution (evaluation mode: the
//! running statistics are constants), the convolution as one matrix
//! product over an im2col buffer (`matrixmultiply`, one thread), then the
//! LeakyReLU. What `Ranker::features` computes, to float rounding (a test
//! holds the two together), in a fraction of its time: burn's CPU
//! convolution fills its im2col tiles one scalar at a time, which was most
//! of the ranker's 4.5 ms a scan (docs/benchmarks.md).
//!
//! One image at a time and one thread: an episode already runs on one core
//! of the pool, and a product that is never split gives the same bits
//! whatever the thread count.

use burn::prelude::*;

use crate::inference::network::{ConvBlock, Ranker, COLUMNS, ROWS};

/// One block folded: y = LeakyReLU(W' * x + b'), with
/// W' = W gamma / sqrt(var + eps) and b' = (b - mean) gamma / sqrt(var + eps) + beta.
#[derive(Clone, Debug)]
struct FoldedBlock {
    /// \[out channels, in channels x kernel rows x kernel columns\], row-major.
    weight: Vec<f32>,
    bias: Vec<f32>,
    channels: [usize; 2],
    kernel: [usize; 2],
    /// Along the width; the height's is 1.
    width_stride: usize,
    /// Columns wrapped around on each side (the image is a full turn).
    width_pad: usize,
    /// The block's LeakyReLU slope below zero.
    negative_slope: f32,
}

/// The folded stack of a network's blocks.
#[derive(Clone, Debug)]
pub struct ConvStack {
    blocks: Vec<FoldedBlock>,
}

fn values<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.into_data().try_to_vec::<f32>().expect("f32 tensor")
}

impl ConvStack {
    /// The stack of `model`, which must be in evaluation mode (its
    /// BatchNorms use their running statistics).
    pub fn of(model: &Ranker) -> Self {
        Self { blocks: model.blocks().iter().map(fold).collect() }
    }

    /// The explained layer's activations of one 16 x 1800 image, \[C, 16, W\]
    /// row-major, with their shape.
    pub fn features(&self, image: &[f32]) -> (Vec<f32>, [usize; 3]) {
        assert_eq!(image.len(), ROWS * COLUMNS, "a ranker input is 16 x 1800");
        let mut x = image.to_vec();
        let mut width = COLUMNS;
        let mut columns = Vec::new();
        for block in &self.blocks {
            let (y, w) = block.forward(&x, width, &mut columns);
            x = y;
            width = w;
        }
        let channels = self.blocks.last().map_or(1, |b| b.channels[1]);
        (x, [channels, ROWS, width])
    }
}

/// `block`'s convolution with its BatchNorm folded in.
fn fold(block: &ConvBlock) -> FoldedBlock {
    let (conv, norm) = (&block.conv, &block.norm);
    let [out, inp, kh, kw] = conv.weight.val().dims();
    assert_eq!(conv.stride[0], 1, "the ranker's blocks keep the image's rows");
    assert_eq!(conv.groups, 1, "the ranker's convolutions are not grouped");
    let gamma = values(norm.gamma.val());
    let beta = values(norm.beta.val());
    let mean = values(norm.running_mean.value());
    let var = values(norm.running_var.value());
    let bias = conv.bias.as_ref().map_or(vec![0.0; out], |b| values(b.val()));
    let mut weight = values(conv.weight.val());
    let per_out = inp * kh * kw;
    let mut folded_bias = Vec::with_capacity(out);
    for o in 0..out {
        let scale = gamma[o] / (var[o] + norm.epsilon as f32).sqrt();
        weight[o * per_out..(o + 1) * per_out].iter_mut().for_each(|w| *w *= scale);
        folded_bias.push((bias[o] - mean[o]) * scale + beta[o]);
    }
    FoldedBlock {
        weight,
        bias: folded_bias,
        channels: [inp, out],
        kernel: [kh, kw],
        width_stride: conv.stride[1],
        width_pad: block.width_pad,
        negative_slope: block.act.negative_slope as f32,
    }
}

impl FoldedBlock {
    /// The block on `x` (\[in channels, ROWS, width\]); returns the output
    /// and its width. `columns` is the im2col buffer, reused across blocks.
    fn forward(&self, x: &[f32], width: usize, columns: &mut Vec<f32>) -> (Vec<f32>, usize) {
        let [inp, out] = self.channels;
        let [kh, kw] = self.kernel;
        let (p, stride) = (self.width_pad, self.width_stride);
        let padded_width = width + 2 * p;
        let out_width = (padded_width - kw) / stride + 1;
        let pixels = ROWS * out_width;
        // The input padded circularly along the width, one row at a time.
        let mut padded = vec![0.0f32; inp * ROWS * padded_width];
        for (src, dst) in x.chunks_exact(width).zip(padded.chunks_exact_mut(padded_width)) {
            dst[..p].copy_from_slice(&src[width - p..]);
            dst[p..p + width].copy_from_slice(src);
            dst[p + width..].copy_from_slice(&src[..p]);
        }
        // im2col: row (c, a, b) holds, at output pixel (h, j), the input at
        // (c, h + a - kh / 2, j stride + b); zero above and below the image.
        let k = inp * kh * kw;
        // Every element is written below, so the buffer is not cleared first
        // (that memset was a tenth of the stack's time).
        columns.resize(k * pixels, 0.0);
        for c in 0..inp {
            for a in 0..kh {
                for b in 0..kw {
                    let row = &mut columns[((c * kh + a) * kw + b) * pixels..][..pixels];
                    for h in 0..ROWS {
                        let Some(src_h) = (h + a).checked_sub(kh / 2).filter(|&r| r < ROWS) else {
                            row[h * out_width..(h + 1) * out_width].fill(0.0);
                            continue;
                        };
                        let src = &padded[(c * ROWS + src_h) * padded_width + b..];
                        let dst = &mut row[h * out_width..(h + 1) * out_width];
                        if stride == 1 {
                            dst.copy_from_slice(&src[..out_width]);
                        } else {
                            dst.iter_mut().zip(src.iter().step_by(stride)).for_each(|(d, s)| *d = *s);
                        }
                    }
                }
            }
        }
        let mut y = vec![0.0f32; out * pixels];
        // SAFETY: the slices hold out x k, k x pixels and out x pixels
        // floats, row-major, as the strides say.
        unsafe {
            matrixmultiply::sgemm(
                out,
                k,
                pixels,
                1.0,
                self.weight.as_ptr(),
                k as isize,
                1,
                columns.as_ptr(),
                pixels as isize,
                1,
                0.0,
                y.as_mut_ptr(),
                pixels as isize,
                1,
            );
        }
        for (plane, bias) in y.chunks_exact_mut(pixels).zip(&self.bias) {
            for v in plane {
                let z = *v + bias;
                *v = if z >= 0.0 { z } else { self.negative_slope * z };
            }
        }
        (y, out_width)
    }
}

#[cfg(test)]
mod tests {
    use burn::module::RunningState;

    use super::*;
    use crate::inference::network::HeadKind;

    /// The folded stack computes the network's features: on a network
    /// whose BatchNorms have statistics of their own (not the fresh 0 and
    /// 1, under which folding would change nothing), on an image with
    /// structure across the wrap-around.
    #[test]
    fn the_folded_stack_computes_the_networks_features() {
        let device = Device::flex();
        let mut model = Ranker::seeded(HeadKind::Sectors, 5, &device);
        for (i, block) in model.blocks_mut().iter_mut().enumerate() {
            let n = block.norm.gamma.val().dims()[0];
            let ramp = |a: f32, b: f32| {
                let v: Vec<f32> = (0..n).map(|j| a + b * ((j * 7 + i * 3) % 11) as f32 / 11.0).collect();
                Tensor::<1>::from_data(TensorData::new(v, [n]), &device)
            };
            block.norm.running_mean = RunningState::new(ramp(-0.2, 0.4));
            block.norm.running_var = RunningState::new(ramp(0.5, 1.5));
            block.norm.gamma = burn::module::Param::from_tensor(ramp(0.7, 0.6));
            block.norm.beta = burn::module::Param::from_tensor(ramp(-0.1, 0.3));
        }
        let model = model.valid();
        let image: Vec<f32> = (0..ROWS * COLUMNS).map(|i| ((i * 7919) % 1000) as f32 / 1000.0).collect();
        let x = Tensor::<4>::from_data(TensorData::new(image.clone(), [1, 1, ROWS, COLUMNS]), &device);
        let expected = values(model.features(x));
        let (got, shape) = ConvStack::of(&model).features(&image);
        assert_eq!(shape, [8, ROWS, COLUMNS / 8]);
        assert_eq!(got.len(), expected.len());
        let scale = expected.iter().fold(0.0f32, |m, v| m.max(v.abs()));
        let worst = got.iter().zip(&expected).fold(0.0f32, |m, (a, b)| m.max((a - b).abs()));
        assert!(scale > 0.1, "the features are not all near zero ({scale})");
        assert!(worst <= 1e-5 * scale, "largest difference {worst} at feature scale {scale}");
    }
}
