//! Bernstein polynomial trajectories: position, velocity and acceleration at
//! N steps over a horizon T as matrix products P c, Pdot c, Pddot c.

use nalgebra::DMatrix;

/// Bernstein polynomials sampled over the horizon: position = `p c`, velocity = `pdot c`, acceleration = `pddot c`.
pub struct Basis {
    /// N x (degree + 1): position, velocity (1/s) and acceleration (1/s^2).
    pub p: DMatrix<f64>,
    /// Velocity matrix (1/s).
    pub pdot: DMatrix<f64>,
    /// Acceleration matrix (1/s^2).
    pub pddot: DMatrix<f64>,
    /// Horizon (s).
    pub horizon: f64,
    /// Sample times (s).
    pub times: Vec<f64>,
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// B_{i,n}(tau), 0 outside 0..=n.
fn bernstein(n: usize, i: i64, tau: f64) -> f64 {
    if i < 0 || i as usize > n {
        return 0.0;
    }
    let i = i as usize;
    binomial(n, i) * tau.powi(i as i32) * (1.0 - tau).powi((n - i) as i32)
}

impl Basis {
    /// `steps` samples at t = 0, T/(steps-1), ..., T.
    pub fn new(degree: usize, steps: usize, horizon: f64) -> Basis {
        let n = degree;
        let times: Vec<f64> = (0..steps).map(|k| horizon * k as f64 / (steps - 1) as f64).collect();
        let (mut p, mut pdot, mut pddot) =
            (DMatrix::zeros(steps, n + 1), DMatrix::zeros(steps, n + 1), DMatrix::zeros(steps, n + 1));
        for (k, &t) in times.iter().enumerate() {
            let tau = t / horizon;
            for i in 0..=n {
                let ii = i as i64;
                p[(k, i)] = bernstein(n, ii, tau);
                // d/dtau B_{i,n} = n (B_{i-1,n-1} - B_{i,n-1}); likewise twice.
                let d1 = n as f64 * (bernstein(n - 1, ii - 1, tau) - bernstein(n - 1, ii, tau));
                let d2 = (n * (n - 1)) as f64
                    * (bernstein(n - 2, ii - 2, tau) - 2.0 * bernstein(n - 2, ii - 1, tau) + bernstein(n - 2, ii, tau));
                pdot[(k, i)] = d1 / horizon;
                pddot[(k, i)] = d2 / (horizon * horizon);
            }
        }
        Basis { p, pdot, pddot, horizon, times }
    }

    /// Number of sample times.
    pub fn steps(&self) -> usize {
        self.p.nrows()
    }

    /// Number of coefficients (degree + 1).
    pub fn coefficients(&self) -> usize {
        self.p.ncols()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    #[test]
    fn derivatives_of_a_fitted_cubic_are_exact() {
        let b = Basis::new(10, 41, 4.0);
        let f = |t: f64| 1.0 + 2.0 * t - 0.5 * t * t + 0.1 * t * t * t;
        let y = DVector::from_iterator(41, b.times.iter().map(|&t| f(t)));
        let c = b.p.clone().svd(true, true).solve(&y, 1e-12).unwrap();
        let v = &b.pdot * &c;
        let a = &b.pddot * &c;
        for (k, &t) in b.times.iter().enumerate() {
            assert!((v[k] - (2.0 - t + 0.3 * t * t)).abs() < 1e-6, "v at {t}");
            assert!((a[k] - (-1.0 + 0.6 * t)).abs() < 1e-5, "a at {t}");
        }
        // Partition of unity.
        assert!((b.p.row(7).sum() - 1.0).abs() < 1e-12);
    }
}
