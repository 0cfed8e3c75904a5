//! Small pieces every drbench crate may use without depending on another:
//! a content hash and keyed random numbers, the two things that make runs
//! reproducible byte for byte, the rounding of written numbers, the one
//! way files are written (whole or not at all), and the one way a run is
//! split into shards (`K/N`).

#![warn(missing_docs)]

pub mod fs;
pub mod hash;
pub mod rng;

pub use fs::{temp_path, write_atomic, WriteError};
pub use hash::{fnv1a, fnv1a_continue};
pub use rng::KeyedRng;

/// The 2.5% and 97.5% quantiles of `draws` (a percentile bootstrap's 95%
/// interval), sorting them; `None` of none.
pub fn ci95_of_draws(draws: &mut [f64]) -> Option<(f64, f64)> {
    if draws.is_empty() {
        return None;
    }
    draws.sort_by(f64::total_cmp);
    let quantile = |q: f64| draws[((draws.len() - 1) as f64 * q).round() as usize];
    Some((quantile(0.025), quantile(0.975)))
}

/// Rounds to `digits` decimals, so written numbers do not carry float noise.
pub fn round(v: f64, digits: i32) -> f64 {
    let k = 10f64.powi(digits);
    (v * k).round() / k
}

/// Parses a shard `K/N`, 1 <= K <= N: the K-th of N parts of a run
/// (`drbench run --shard`, `drbench dataset --shard`).
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (k, n) = s.split_once('/').ok_or_else(|| format!("`{s}`: expected K/N, e.g. 2/8"))?;
    let k: usize = k.trim().parse().map_err(|_| format!("`{s}`: K is not a number"))?;
    let n: usize = n.trim().parse().map_err(|_| format!("`{s}`: N is not a number"))?;
    if n == 0 || k == 0 || k > n {
        return Err(format!("`{s}`: need 1 <= K <= N"));
    }
    Ok((k, n))
}
