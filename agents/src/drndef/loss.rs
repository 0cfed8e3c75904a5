//! The directional triplet loss of paper eq. 1. Higher rank z means lower
//! drift: the positive (least drift) must rank above the negative by the
//! margin beta, with the anchor between them.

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
