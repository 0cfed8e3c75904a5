//! Small pieces every drbench crate may use without depending on another:
//! a content hash and keyed random numbers, the two things that make runs
//! reproducible byte for byte, and the rounding of written numbers.

#![warn(missing_docs)]

pub mod hash;
pub mod rng;

pub use hash::{fnv1a, fnv1a_continue};
pub use rng::KeyedRng;

/// Rounds to `digits` decimals, so written numbers do not carry float noise.
pub fn round(v: f64, digits: i32) -> f64 {
    let k = 10f64.powi(digits);
    (v * k).round() / k
}
