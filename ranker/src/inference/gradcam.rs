//! Where a rank comes from, as a map over the image. For the paper's dense
//! head, GradCAM (Selvaraju et al. 2017) on the last convolution with
//! respect to the rank z: channel weights are the spatial means of dz/dA,
//! the map is ReLU(sum_c w_c A_c). For the sector head, the pixels' exact
//! contributions to z, ReLU'd: what raises the rank. Either map is brought
//! to the image's 16 x 1800 and min-max normalised to 0..1.

use burn::prelude::*;

use crate::inference::network::{Ranker, COLUMNS, ROWS};

/// The rank of one image and where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Explained {
    /// The ranker's output: higher is less drift.
    pub rank: f32,
    /// 16 x 1800, row-major, 0..1.
    pub map: Vec<f32>,
}

/// Rank and map of each image in `input` ([B, 1, 16, 1800]), by the
/// explanation that fits the model's head. The model is in evaluation mode
/// on a plain device.
pub fn explain(model: &Ranker, input: Tensor<4>) -> Vec<Explained> {
    explain_activations(model, model.features(input))
}

/// As `explain`, from the explained layer's `activations` ([B, C, 16, W]).
pub fn explain_activations(model: &Ranker, activations: Tensor<4>) -> Vec<Explained> {
    match model.sector_head() {
        Some(head) => {
            let contributions = head.contributions(activations);
            let z = contributions.clone().flatten::<2>(1, 3).sum_dim(1).flatten::<1>(0, 1);
            maps(contributions.clamp_min(0.0), z)
        }
        None => grad_cam(activations, |a| model.head(a)),
    }
}

/// GradCAM of `head` at `activations` ([B, C, 16, W]): only the head runs
/// under autodiff, from the activations as a leaf.
pub fn grad_cam(activations: Tensor<4>, head: impl Fn(Tensor<4>) -> Tensor<1>) -> Vec<Explained> {
    let leaf = activations.clone().autodiff().require_grad();
    let z = head(leaf.clone());
    let grads = z.clone().sum().backward();
    let gradient = leaf.grad(&grads).expect("the activations are a leaf that requires its gradient");
    let weights = gradient.mean_dim(3).mean_dim(2); // [B, C, 1, 1]
    let cam = (activations * weights).sum_dim(1).clamp_min(0.0); // [B, 1, H, W]
    maps(cam, z.without_autodiff())
}

/// Each image's rank and its deep map `cam` ([B, 1, 16, W]), upsampled and normalised.
fn maps(cam: Tensor<4>, z: Tensor<1>) -> Vec<Explained> {
    let [batch, _, rows, columns] = cam.dims();
    let cam: Vec<f32> = cam.into_data().try_to_vec::<f32>().expect("f32 map");
    let ranks: Vec<f32> = z.into_data().try_to_vec::<f32>().expect("f32 ranks");
    (0..batch)
        .map(|b| {
            let deep = &cam[b * rows * columns..(b + 1) * rows * columns];
            Explained { rank: ranks[b], map: normalise(upsample(deep, rows, columns)) }
        })
        .collect()
}

/// Linear interpolation to 16 x 1800, wrapping around the width (the image
/// is a full turn); deep pixel k covers image columns [k f, (k + 1) f).
fn upsample(deep: &[f32], rows: usize, columns: usize) -> Vec<f32> {
    assert_eq!(rows, ROWS, "the ranker keeps the image's rows");
    let f = COLUMNS as f32 / columns as f32;
    // Each image column's two deep neighbours and weight, the same on every row.
    let taps: Vec<(usize, usize, f32)> = (0..COLUMNS)
        .map(|c| {
            let x = (c as f32 + 0.5) / f - 0.5;
            let k0 = x.floor();
            let i0 = (k0 as isize).rem_euclid(columns as isize) as usize;
            (i0, (i0 + 1) % columns, x - k0)
        })
        .collect();
    let mut out = vec![0.0; ROWS * COLUMNS];
    for (row, out) in deep.chunks_exact(columns).zip(out.chunks_exact_mut(COLUMNS)) {
        for (o, &(i0, i1, t)) in out.iter_mut().zip(&taps) {
            *o = (1.0 - t) * row[i0] + t * row[i1];
        }
    }
    out
}

fn normalise(mut map: Vec<f32>) -> Vec<f32> {
    let (lo, hi) = map.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    let span = hi - lo;
    for v in &mut map {
        *v = if span > 0.0 { (*v - lo) / span } else { 0.0 };
    }
    map
}
