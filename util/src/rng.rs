//! Counter-based randomness: every random number is a pure function of its
//! key (scene seed, episode seed, frame, ray, ...), so results never depend on
//! the number of threads or on scheduling.

/// SplitMix64 finaliser: a fast, well-mixed 64-bit hash.
#[inline]
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A tiny deterministic generator seeded from a key of several integers.
#[derive(Clone, Debug)]
pub struct KeyedRng {
    state: u64,
}

impl KeyedRng {
    /// The generator of `key`: the same key always gives the same stream.
    pub fn new(key: &[u64]) -> Self {
        let mut state = 0x5EED_D12B_E4C8_0001;
        for &k in key {
            state = mix(state ^ k);
        }
        Self { state }
    }

    /// The generator of this one's key extended by `k`: `KeyedRng::new(&[a,
    /// b]).with(c)` is `KeyedRng::new(&[a, b, c])`, without rehashing the
    /// prefix.
    #[inline]
    pub fn with(&self, k: u64) -> Self {
        Self { state: mix(self.state ^ k) }
    }

    /// The next 64 uniformly distributed bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        mix(self.state)
    }

    /// Uniform in [0, 1).
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Shuffles `items` in place (Fisher-Yates).
    pub fn shuffle<T>(&mut self, items: &mut [T]) {
        for i in (1..items.len()).rev() {
            items.swap(i, (self.next_u64() % (i as u64 + 1)) as usize);
        }
    }

    /// Standard normal (Box-Muller).
    #[inline]
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform(); // (0, 1]
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// Two independent standard normals from one Box-Muller draw: `normal`'s
    /// value and the sine branch it leaves unused, for half the cost a value.
    pub fn normal_pair(&mut self) -> (f64, f64) {
        let u1 = 1.0 - self.uniform(); // (0, 1]
        let u2 = self.uniform();
        let r = (-2.0 * u1.ln()).sqrt();
        let (sin, cos) = (std::f64::consts::TAU * u2).sin_cos();
        (r * cos, r * sin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_key_same_stream_and_keys_differ() {
        let a: Vec<u64> = (0..4).map(|_| 0).scan(KeyedRng::new(&[1, 2, 3]), |r, _| Some(r.next_u64())).collect();
        let b: Vec<u64> = (0..4).map(|_| 0).scan(KeyedRng::new(&[1, 2, 3]), |r, _| Some(r.next_u64())).collect();
        let c = KeyedRng::new(&[1, 2, 4]).next_u64();
        assert_eq!(a, b);
        assert_ne!(a[0], c);
        assert_eq!(KeyedRng::new(&[1, 2]).with(3).next_u64(), a[0]);
    }

    #[test]
    fn normal_has_unit_variance() {
        let mut r = KeyedRng::new(&[7]);
        let n = 20_000;
        let xs: Vec<f64> = (0..n).map(|_| r.normal()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.03, "mean {mean}");
        assert!((var - 1.0).abs() < 0.05, "var {var}");
    }

    #[test]
    fn normal_pairs_are_normal_and_uncorrelated() {
        let mut r = KeyedRng::new(&[7]);
        assert_eq!(r.clone().normal_pair().0, r.clone().normal());
        let n = 20_000;
        let pairs: Vec<(f64, f64)> = (0..n).map(|_| r.normal_pair()).collect();
        for xs in [pairs.iter().map(|p| p.0).collect::<Vec<_>>(), pairs.iter().map(|p| p.1).collect()] {
            let mean = xs.iter().sum::<f64>() / n as f64;
            let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
            assert!(mean.abs() < 0.03 && (var - 1.0).abs() < 0.05, "mean {mean}, var {var}");
        }
        let covariance = pairs.iter().map(|p| p.0 * p.1).sum::<f64>() / n as f64;
        assert!(covariance.abs() < 0.03, "covariance {covariance}");
    }
}
