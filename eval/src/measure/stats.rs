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

/// Resamples of the paired bootstrap.
pub const BOOTSTRAP_RESAMPLES: usize = 10_000;

/// A relative change of one configuration against another over paired
/// episodes (same scene, same seed): the change of the means in percent,
/// its 95% paired-bootstrap interval, and the Wilcoxon signed-rank test of
/// the per-pair relative differences.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PairedChange {
    /// Pairs compared.
    pub pairs: usize,
    /// 100 (mean of ours - mean of base) / mean of base; pooled over
    /// scenes, the mean of the scenes' changes.
    pub change_pct: f64,
    /// 2.5% and 97.5% quantiles of the change over bootstrap resamples of
    /// the seeds (within each scene when pooled); NaN (null in JSON) when a
    /// scene has one seed, whose spread no resample can show.
    pub ci95_pct: (f64, f64),
    /// Two-sided p-value of the Wilcoxon signed-rank test of the pairs'
    /// relative differences (ours - base) / base; 1 with no pairs.
    pub wilcoxon_p: f64,
}

impl PairedChange {
    /// Whether the interval excludes no change (never without an interval).
    pub fn distinguishable(&self) -> bool {
        self.ci95_pct.0 > 0.0 || self.ci95_pct.1 < 0.0
    }

    /// The change and its interval, e.g. `-12.3% [-20.1, -4.0]`.
    pub fn interval(&self) -> String {
        let (lo, hi) = self.ci95_pct;
        if lo.is_nan() {
            return format!("{:+.1}% [no interval: one seed]", self.change_pct);
        }
        format!("{:+.1}% [{lo:+.1}, {hi:+.1}]", self.change_pct)
    }

    /// `interval`, with ` n.d.` when the interval covers 0.
    pub fn label(&self) -> String {
        let nd = if self.distinguishable() || self.ci95_pct.0.is_nan() { "" } else { " n.d." };
        format!("{}{nd}", self.interval())
    }
}

/// Paired change of `ours` against `base` over strata (scenes), each a list
/// of (ours, base) values of the same seed; `key` seeds the bootstrap, so
/// the interval is reproducible. `None` when no stratum has a pair with a
/// positive base mean.
pub fn paired_change(strata: &[Vec<(f64, f64)>], key: u64) -> Option<PairedChange> {
    let strata: Vec<&Vec<(f64, f64)>> =
        strata.iter().filter(|s| !s.is_empty() && s.iter().map(|p| p.1).sum::<f64>() > 0.0).collect();
    if strata.is_empty() {
        return None;
    }
    // The change of the means of one stratum's pairs, and the mean of those.
    let change = |pairs: &mut dyn Iterator<Item = (f64, f64)>| {
        let (o, b) = pairs.fold((0.0, 0.0), |(o, b), (po, pb)| (o + po, b + pb));
        100.0 * (o - b) / b
    };
    let change_pct = strata.iter().map(|s| change(&mut s.iter().copied())).sum::<f64>() / strata.len() as f64;
    let mean = |changes: &[f64]| changes.iter().fold(0.0, |sum, c| sum + c) / changes.len() as f64;
    let ci95_pct = stratified_ci95(&strata, [key, 0xB007], change, mean)?;
    let differences: Vec<f64> =
        strata.iter().flat_map(|s| s.iter()).filter(|p| p.1 > 0.0).map(|&(o, b)| (o - b) / b).collect();
    Some(PairedChange {
        pairs: strata.iter().map(|s| s.len()).sum(),
        change_pct,
        ci95_pct,
        wilcoxon_p: wilcoxon_signed_rank_p(&differences),
    })
}

/// The share of a headroom that an agent captures: over strata (scenes),
/// each a list of (agent, baseline, reference) values of the same seed,
/// the sum over strata of (baseline - agent) over the sum of (baseline -
/// reference), the means over each stratum's seeds; 1 is all the
/// reference's gain, 0 none, below 0 more drift than the baseline.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct HeadroomShare {
    /// Strata (scenes) pooled.
    pub scenes: usize,
    /// Seeds with all three values, over the strata.
    pub seeds: usize,
    /// The share.
    pub share: f64,
    /// 2.5% and 97.5% quantiles of the share over bootstrap resamples of
    /// the seeds within each stratum (the three values of a seed together);
    /// NaN (null in JSON) when a stratum has one seed.
    pub ci95: (f64, f64),
}

impl HeadroomShare {
    /// The share and its interval in percent, e.g. `42% [10, 71]`.
    pub fn label(&self) -> String {
        if self.ci95.0.is_nan() {
            return format!("{:.0}% [no interval: one seed]", 100.0 * self.share);
        }
        format!("{:.0}% [{:.0}, {:.0}]", 100.0 * self.share, 100.0 * self.ci95.0, 100.0 * self.ci95.1)
    }
}

/// `HeadroomShare` of `strata` of (agent, baseline, reference) per seed;
/// `key` seeds the bootstrap. `None` without seeds or without headroom
/// (the reference's summed gain not above 0).
pub fn headroom_share(strata: &[Vec<(f64, f64, f64)>], key: u64) -> Option<HeadroomShare> {
    let strata: Vec<&Vec<(f64, f64, f64)>> = strata.iter().filter(|s| !s.is_empty()).collect();
    // (gain of the agent, gain of the reference) of a stratum's seeds, means.
    let gains = |seeds: &mut dyn Iterator<Item = (f64, f64, f64)>| {
        let (mut a, mut r, mut n) = (0.0, 0.0, 0.0);
        for (agent, base, reference) in seeds {
            a += base - agent;
            r += base - reference;
            n += 1.0;
        }
        (a / n, r / n)
    };
    let share = |sums: (f64, f64)| sums.0 / sums.1;
    let total = strata.iter().map(|s| gains(&mut s.iter().copied())).fold((0.0, 0.0), |t, g| (t.0 + g.0, t.1 + g.1));
    if strata.is_empty() || total.1 <= 0.0 {
        return None;
    }
    // A resample without headroom has no share to speak of.
    let pooled_share = |gains: &[(f64, f64)]| {
        let sums = gains.iter().fold((0.0, 0.0), |t, g| (t.0 + g.0, t.1 + g.1));
        if sums.1 > 0.0 {
            share(sums)
        } else {
            f64::NAN
        }
    };
    let ci95 = stratified_ci95(&strata, [key, 0x5_4A2E], gains, pooled_share)?;
    Some(HeadroomShare { scenes: strata.len(), seeds: strata.iter().map(|s| s.len()).sum(), share: share(total), ci95 })
}

/// The 95% bootstrap interval of a statistic of seeds in strata (scenes):
/// each resample draws every stratum's seeds again, with replacement,
/// within the stratum; `per_stratum` reduces a stratum's draws and `pooled`
/// the strata's reductions to the statistic, whose non-finite values are
/// left out. NaN where a stratum has one seed (it resamples to itself: no
/// spread); `None` when no resample gives a finite statistic. `key` seeds
/// the draws, so the interval is reproducible.
fn stratified_ci95<T: Copy, S>(
    strata: &[&Vec<T>],
    key: [u64; 2],
    per_stratum: impl Fn(&mut dyn Iterator<Item = T>) -> S,
    pooled: impl Fn(&[S]) -> f64,
) -> Option<(f64, f64)> {
    if strata.iter().any(|s| s.len() < 2) {
        return Some((f64::NAN, f64::NAN));
    }
    let mut rng = util::KeyedRng::new(&key);
    let mut reduced = Vec::with_capacity(strata.len());
    let mut draws: Vec<f64> = (0..BOOTSTRAP_RESAMPLES)
        .map(|_| {
            reduced.clear();
            for s in strata {
                let n = s.len() as u64;
                reduced.push(per_stratum(&mut (0..n).map(|_| s[(rng.next_u64() % n) as usize])));
            }
            pooled(&reduced)
        })
        .filter(|c| c.is_finite())
        .collect();
    util::ci95_of_draws(&mut draws)
}

/// Two-sided p-value of the Wilcoxon signed-rank test that `differences`
/// are centred on 0: zeros dropped, ties given their mean rank; exact (by
/// counting the rank sums of every sign pattern) up to 200 differences,
/// the normal approximation with the tie correction beyond.
pub fn wilcoxon_signed_rank_p(differences: &[f64]) -> f64 {
    let mut d: Vec<f64> = differences.iter().copied().filter(|v| *v != 0.0 && v.is_finite()).collect();
    let n = d.len();
    if n == 0 {
        return 1.0;
    }
    d.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    // Doubled ranks, so that mean ranks of ties stay integers.
    let mut ranks2 = vec![0usize; n];
    let mut ties = 0.0;
    let mut i = 0;
    while i < n {
        let mut j = i;
        while j + 1 < n && d[j + 1].abs() == d[i].abs() {
            j += 1;
        }
        let t = (j - i + 1) as f64;
        ties += t * t * t - t;
        for r in &mut ranks2[i..=j] {
            *r = i + j + 2; // 2 x the mean of ranks i+1 ..= j+1
        }
        i = j + 1;
    }
    let w_plus2: usize = d.iter().zip(&ranks2).filter(|(v, _)| **v > 0.0).map(|(_, r)| r).sum();
    let total2: usize = ranks2.iter().sum();
    // The smaller tail of W+ (doubled), by symmetry of its null distribution.
    let tail2 = w_plus2.min(total2 - w_plus2);
    if n <= 200 {
        // ways[s]: sign patterns whose doubled W+ is s (as f64: 2^200 overflows integers).
        let mut ways = vec![0.0f64; total2 + 1];
        ways[0] = 1.0;
        for &r in &ranks2 {
            for s in (r..=total2).rev() {
                ways[s] += ways[s - r];
            }
        }
        let all: f64 = ways.iter().sum();
        let low: f64 = ways[..=tail2].iter().sum();
        return (2.0 * low / all).min(1.0);
    }
    let nf = n as f64;
    let mean = nf * (nf + 1.0) / 4.0;
    let sd = (nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0 - ties / 48.0).sqrt();
    let z = (tail2 as f64 / 2.0 - mean + 0.5) / sd; // continuity-corrected
    (2.0 * normal_cdf(z)).min(1.0)
}

/// The standard normal's distribution function (Abramowitz-Stegun 7.1.26
/// for erf, error below 1.5e-7).
fn normal_cdf(z: f64) -> f64 {
    let x = z.abs() / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.327_591_1 * x);
    let poly =
        t * (0.254_829_592 + t * (-0.284_496_736 + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))));
    let erf = 1.0 - poly * (-x * x).exp();
    if z >= 0.0 {
        0.5 * (1.0 + erf)
    } else {
        0.5 * (1.0 - erf)
    }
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

    #[test]
    fn wilcoxon_matches_scipy() {
        // scipy.stats.wilcoxon 1.17: its documentation's example (exact), and
        // one with ties (its default: the exact distribution of the mid-rank sum).
        let d = [6.0, 8.0, 14.0, 16.0, 23.0, 24.0, 28.0, 29.0, 41.0, -48.0, 49.0, 56.0, 60.0, -67.0, 75.0];
        assert!((wilcoxon_signed_rank_p(&d) - 0.041259765625).abs() < 1e-12);
        let tied = [1.0, 2.0, 2.0, 3.0, -1.0, 4.0, 5.0, -2.0, 6.0, 7.0];
        assert!((wilcoxon_signed_rank_p(&tied) - 0.025390625).abs() < 1e-12, "{}", wilcoxon_signed_rank_p(&tied));
        // Five of one sign: 2 / 2^5; none: no evidence.
        assert!((wilcoxon_signed_rank_p(&[1.0, 2.0, 3.0, 4.0, 5.0]) - 0.0625).abs() < 1e-12);
        assert_eq!(wilcoxon_signed_rank_p(&[]), 1.0);
        // 200 differences counted exactly, 201 by the normal approximation
        // (scipy's method='exact', and method='approx' with correction).
        let many: Vec<f64> = (1..=201).map(|i| if i % 3 == 0 { -(i as f64) } else { i as f64 }).collect();
        let exact = wilcoxon_signed_rank_p(&many[..200]);
        let approx = wilcoxon_signed_rank_p(&many);
        assert!((exact / 2.487906424697428e-05 - 1.0).abs() < 1e-9, "{exact}");
        assert!((approx / 5.919378624820904e-05 - 1.0).abs() < 1e-3, "{approx}");
    }

    #[test]
    fn a_change_within_the_seeds_noise_is_not_distinguishable() {
        // ours 10% lower on every seed of two scenes: distinguishable.
        let clear = vec![vec![(0.9, 1.0), (1.8, 2.0), (0.45, 0.5)], vec![(0.27, 0.3), (0.36, 0.4)]];
        let c = paired_change(&clear, 1).unwrap();
        assert!((c.change_pct + 10.0).abs() < 1e-9 && c.distinguishable(), "{c:?}");
        assert!(c.ci95_pct.0 <= -10.0 + 1e-9 && c.ci95_pct.1 >= -10.0 - 1e-9);
        assert_eq!(c.pairs, 5);
        // Lower on one seed, higher on the other: the interval covers 0.
        let noisy = vec![vec![(0.8, 1.0), (1.2, 1.0)]];
        let n = paired_change(&noisy, 1).unwrap();
        assert!(!n.distinguishable() && n.label().ends_with("n.d."), "{n:?}");
        // The same key gives the same interval.
        assert_eq!(paired_change(&noisy, 1), paired_change(&noisy, 1));
        assert!(paired_change(&[vec![]], 1).is_none());
    }

    #[test]
    fn one_seed_of_a_scene_gives_no_interval() {
        // 10% lower on the one seed of each of two scenes: a change, but no
        // resample can show the seeds' spread, so no interval and no claim.
        let one_each = vec![vec![(0.9, 1.0)], vec![(1.8, 2.0)]];
        let c = paired_change(&one_each, 1).unwrap();
        assert!((c.change_pct + 10.0).abs() < 1e-9 && !c.distinguishable(), "{c:?}");
        assert_eq!(c.label(), "-10.0% [no interval: one seed]");
        // One scene of one seed beside one of two: still none.
        assert!(!paired_change(&[vec![(0.9, 1.0), (0.8, 1.0)], vec![(0.9, 1.0)]], 1).unwrap().distinguishable());
        let share = headroom_share(&[vec![(0.8, 1.0, 0.6)]], 3).unwrap();
        assert_eq!(share.label(), "50% [no interval: one seed]");
    }

    #[test]
    fn a_share_of_the_headroom_is_the_gains_ratio_summed_over_scenes() {
        // Scene 1: baseline 1.0, reference 0.6 (gain 0.4), agent 0.8 (0.2);
        // scene 2: baseline 2.0, reference 1.8 (0.2), agent 2.0 (0): 0.2 / 0.6.
        let strata = vec![vec![(0.8, 1.0, 0.6); 4], vec![(2.0, 2.0, 1.8); 3]];
        let s = headroom_share(&strata, 3).unwrap();
        assert!((s.share - 1.0 / 3.0).abs() < 1e-12 && s.scenes == 2 && s.seeds == 7, "{s:?}");
        // Every seed alike: an interval of no width.
        assert!((s.ci95.0 - s.share).abs() < 1e-12 && (s.ci95.1 - s.share).abs() < 1e-12, "{s:?}");
        assert_eq!(s.label(), "33% [33, 33]");
        // An agent above the baseline has a negative share; noise widens it.
        let noisy = vec![vec![(1.1, 1.0, 0.5), (0.7, 1.0, 0.5), (1.0, 1.2, 0.6)]];
        let n = headroom_share(&noisy, 3).unwrap();
        assert!(n.ci95.0 < n.share && n.share < n.ci95.1, "{n:?}");
        // No headroom: no share.
        assert!(headroom_share(&[vec![(1.0, 1.0, 1.1)]], 3).is_none());
        assert!(headroom_share(&[vec![]], 3).is_none());
    }
}
