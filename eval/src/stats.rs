//! Intervals for means over seeds: a claim that one configuration drifts
//! less than another needs several seeds and an interval, not a mean of two.

/// Two-sided 97.5% quantiles of Student's t for 1..=30 degrees of freedom
/// (beyond 30 the normal's 1.960 is within 2%).
const T_975: [f64; 30] = [
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
    2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042,
];

/// Mean of `values` and the half-width of its 95% confidence interval
/// (Student's t on the sample standard deviation); the half-width is NaN
/// for fewer than two values.
pub fn mean_ci95(values: &[f64]) -> (f64, f64) {
    let n = values.len();
    if n == 0 {
        return (f64::NAN, f64::NAN);
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    if n < 2 {
        return (mean, f64::NAN);
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    let t = T_975.get(n - 2).copied().unwrap_or(1.960);
    (mean, t * (var / n as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_interval_of_a_known_sample() {
        // Mean 3, sample sd sqrt(2.5), n 5: half-width 2.776 x sqrt(2.5 / 5).
        let (m, h) = mean_ci95(&[1.0, 2.0, 3.0, 4.0, 5.0]);
        assert!((m - 3.0).abs() < 1e-12 && (h - 2.776 * 0.5f64.sqrt()).abs() < 1e-9, "{m} {h}");
        assert!(mean_ci95(&[2.0]).1.is_nan() && mean_ci95(&[]).0.is_nan());
        // Many seeds: the normal quantile.
        let many: Vec<f64> = (0..100).map(|i| (i % 2) as f64).collect();
        let (_, h) = mean_ci95(&many);
        assert!((h - 1.960 * (0.25f64 * 100.0 / 99.0 / 100.0).sqrt()).abs() < 1e-9);
    }
}
