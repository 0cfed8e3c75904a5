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

/// The ziggurat's right edge R and the area V of each of its 128 blocks
/// (Doornik 2005, for 128 blocks).
const ZIGGURAT_R: f64 = 3.442619855899;
const ZIGGURAT_V: f64 = 9.91256303526217e-3;

/// The ziggurat's block edges x[i] (x[0] = V / f(R), x[1] = R, x[128] = 0)
/// and the ratios x[i + 1] / x[i] below which a draw is inside a rectangle.
struct Ziggurat {
    x: [f64; 129],
    ratio: [f64; 128],
}

impl Ziggurat {
    /// The normal of a draw in block `i` at `u`, if it lies inside the
    /// block's rectangle.
    #[inline(always)]
    fn in_rectangle(&self, i: usize, u: f64) -> Option<f64> {
        (u.abs() < self.ratio[i]).then(|| u * self.x[i])
    }
}

#[inline]
fn ziggurat() -> &'static Ziggurat {
    static TABLES: std::sync::OnceLock<Ziggurat> = std::sync::OnceLock::new();
    TABLES.get_or_init(|| {
        let mut x = [0.0; 129];
        let mut f = (-0.5 * ZIGGURAT_R * ZIGGURAT_R).exp();
        x[0] = ZIGGURAT_V / f;
        x[1] = ZIGGURAT_R;
        for i in 2..128 {
            x[i] = (-2.0 * (ZIGGURAT_V / x[i - 1] + f).ln()).sqrt();
            f = (-0.5 * x[i] * x[i]).exp();
        }
        let ratio = std::array::from_fn(|i| x[i + 1] / x[i]);
        Ziggurat { x, ratio }
    })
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

    /// A standard normal by the ziggurat method (Doornik's ZIGNOR, 128
    /// blocks; J. A. Doornik, "An Improved Ziggurat Method to Generate
    /// Normal Random Samples", 2005): one draw of 64 bits for most values,
    /// no logarithm or cosine, so several times faster than `normal`, for
    /// the planner's thousands a cycle. A different stream from `normal`.
    #[inline]
    pub fn normal_ziggurat(&mut self) -> f64 {
        let zig = ziggurat();
        let (i, u) = self.ziggurat_draw();
        // Inside the block's rectangle (most draws): inlined where it is called.
        zig.in_rectangle(i, u).unwrap_or_else(|| self.ziggurat_beyond(zig, i, u))
    }

    /// One draw of 64 bits as the ziggurat's block (the low 7 bits) and
    /// position in (-1, 1) (the top 53).
    #[inline(always)]
    fn ziggurat_draw(&mut self) -> (usize, f64) {
        let bits = self.next_u64();
        ((bits & 0x7F) as usize, 2.0 * ((bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)) - 1.0)
    }

    /// `normal_ziggurat` after a draw (`i`, `u`) outside its block's
    /// rectangle: the tail or the wedge, and the draws after a rejection
    /// (the same stream as one loop over every draw).
    #[cold]
    #[inline(never)]
    fn ziggurat_beyond(&mut self, zig: &Ziggurat, mut i: usize, mut u: f64) -> f64 {
        loop {
            // The bottom block: a draw from the tail beyond R (Marsaglia's method).
            if i == 0 {
                loop {
                    let x = (1.0 - self.uniform()).ln() / ZIGGURAT_R;
                    let y = (1.0 - self.uniform()).ln();
                    if -2.0 * y >= x * x {
                        return if u < 0.0 { x - ZIGGURAT_R } else { ZIGGURAT_R - x };
                    }
                }
            }
            // A wedge: accept under the density.
            let x = u * zig.x[i];
            let f0 = (-0.5 * (zig.x[i] * zig.x[i] - x * x)).exp();
            let f1 = (-0.5 * (zig.x[i + 1] * zig.x[i + 1] - x * x)).exp();
            if f1 + self.uniform() * (f0 - f1) < 1.0 {
                return x;
            }
            (i, u) = self.ziggurat_draw();
            if let Some(x) = zig.in_rectangle(i, u) {
                return x;
            }
        }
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

    /// Mean and variance of `n` draws of `draw`, and the draws.
    fn moments(n: usize, mut draw: impl FnMut() -> f64) -> (f64, f64, Vec<f64>) {
        let xs: Vec<f64> = (0..n).map(|_| draw()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        (mean, var, xs)
    }

    #[test]
    fn normal_has_unit_variance() {
        let mut r = KeyedRng::new(&[7]);
        let (mean, var, _) = moments(20_000, || r.normal());
        assert!(mean.abs() < 0.03, "mean {mean}");
        assert!((var - 1.0).abs() < 0.05, "var {var}");
    }

    #[test]
    fn ziggurat_normals_have_the_normal_distribution() {
        let mut r = KeyedRng::new(&[7]);
        let n = 200_000;
        let (mean, var, xs) = moments(n, || r.normal_ziggurat());
        assert!(mean.abs() < 0.01 && (var - 1.0).abs() < 0.02, "mean {mean}, var {var}");
        // The CDF at a few points, the tail beyond R included (Phi(-1) =
        // 0.1587, Phi(-2) = 0.0228, P(|x| > 3.5) = 4.65e-4), each within
        // about four standard errors.
        let share = |f: &dyn Fn(f64) -> bool| xs.iter().filter(|&&x| f(x)).count() as f64 / n as f64;
        for (p, expected, tolerance) in [
            (share(&|x| x < -1.0), 0.1587, 0.0035),
            (share(&|x| x > 1.0), 0.1587, 0.0035),
            (share(&|x| x < -2.0), 0.0228, 0.0014),
            (share(&|x| x.abs() < 0.1), 0.0797, 0.0025),
            (share(&|x| x.abs() > 3.5), 4.65e-4, 2.0e-4),
        ] {
            assert!((p - expected).abs() < tolerance, "share {p}, expected {expected}");
        }
    }
}
