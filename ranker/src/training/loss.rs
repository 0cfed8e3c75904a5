//! The ranker's losses; higher rank z means lower drift. The paper's
//! directional triplet loss (eq. 1): the positive (least drift) must rank
//! above the negative by the margin beta, with the anchor between them. And
//! the default, a pairwise ranking loss with soft targets over every pair
//! of a station's offsets, with a small centring term.

use burn::prelude::*;

/// The paper's margin.
pub const BETA: f64 = 1.0;

/// L = max(beta + z_n - z_p + (z_a - z_n)^2 + (z_a - z_p)^2, 0) per triplet.
pub fn triplet_loss(za: Tensor<1>, zp: Tensor<1>, zn: Tensor<1>, beta: f64) -> Tensor<1> {
    let spread = (za.clone() - zn.clone()).powi_scalar(2) + (za - zp.clone()).powi_scalar(2);
    (zn - zp + spread).add_scalar(beta).clamp_min(0.0)
}

/// The same on plain numbers, for reports and tests.
pub fn triplet_loss_value(za: f64, zp: f64, zn: f64, beta: f64) -> f64 {
    (beta + zn - zp + (za - zn).powi(2) + (za - zp).powi(2)).max(0.0)
}

/// The ordering the ranker must learn: z_p > z_a > z_n.
pub fn ordered(za: f64, zp: f64, zn: f64) -> bool {
    zp > za && za > zn
}

/// The credit of ordering a pair by its ranks: 1 if the one with less drift
/// ranks higher, 1/2 for a tie, 0 otherwise.
pub fn order_credit(z_less: f64, z_more: f64) -> f64 {
    if z_less > z_more {
        1.0
    } else if z_less == z_more {
        0.5
    } else {
        0.0
    }
}

/// The weight of the ranking loss's centring term.
pub const CENTRING: f64 = 0.01;

/// The ranking loss of one pair: the logistic (cross-entropy) loss of
/// P(less drifts less) = sigmoid(z_less - z_more) against the soft target
/// p, softplus(d) - p d with d = z_less - z_more. Unlike eq. 1 it reaches
/// its minimum, -p ln p - (1 - p) ln(1 - p), where sigmoid(d) = p; and a
/// pair whose order the seeds leave uncertain (p near 1/2) asks for little.
pub fn pair_loss(z_less: Tensor<1>, z_more: Tensor<1>, target: Tensor<1>) -> Tensor<1> {
    let d = z_less - z_more;
    burn::tensor::activation::softplus(d.clone(), 1.0) - d * target
}

/// The same on plain numbers, for reports and tests.
pub fn pair_loss_value(z_less: f64, z_more: f64, target: f64) -> f64 {
    let d = z_less - z_more;
    // softplus(d) = max(d, 0) + ln(1 + e^-|d|), exact at any |d|.
    d.max(0.0) + (-d.abs()).exp().ln_1p() - target * d
}
