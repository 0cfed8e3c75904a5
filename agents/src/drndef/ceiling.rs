//! How much a dataset's labels can teach (issue 12): the ceiling of any
//! ranker, measured before any model is trained. The seeds are split into
//! two disjoint halves, and each half's mean label per (scene, station,
//! offset) is computed. Pairs and triplets of offsets at one station are
//! then counted by how often the two halves order them the same way. That
//! agreement is what a perfect predictor of one half scores on the other.
//! Trivial baselines are scored against the full labels.

use serde::Serialize;

use super::dataset::{station_labels, Sample, StationLabels};

/// A dataset's ceiling and baselines; shares of pairs or triplets of
/// offsets at one station (`None` when there is none to count).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Ceiling {
    /// Samples.
    pub samples: usize,
    /// Distinct scenes.
    pub scenes: usize,
    /// Distinct seeds.
    pub seeds: usize,
    /// Distinct (scene, station)s.
    pub stations: usize,
    /// Distinct offsets (m).
    pub offsets: Vec<f64>,
    /// Pairs of offsets whose order the two halves of the seeds agree on
    /// (chance 0.5): the pairwise accuracy a perfect predictor of one half
    /// gets on the other.
    pub split_half_pairs: Option<f64>,
    /// Triplets the two halves order the same way (chance 1/6).
    pub split_half_triplets: Option<f64>,
    /// Pairwise accuracy against the full labels of: the offset further
    /// left drifts less; further right; nearer the centreline; further out.
    pub baseline_left: Option<f64>,
    /// Further right drifts less.
    pub baseline_right: Option<f64>,
    /// Nearer the centreline (smaller |offset|) drifts less.
    pub baseline_centre: Option<f64>,
    /// Further out (larger |offset|) drifts less.
    pub baseline_outer: Option<f64>,
}

/// The mean of per-item scores (1 agree, 0 disagree, a half for a tie);
/// `None` for no items.
fn share(scores: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, n) = scores.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// 1 if `a` and `b` order the same way, 0 if opposite, a half if either ties.
fn same_order(a: f64, b: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        0.5
    } else if (a > 0.0) == (b > 0.0) {
        1.0
    } else {
        0.0
    }
}

/// The ceiling and the baselines of `samples`.
pub fn ceiling(samples: &[Sample]) -> Ceiling {
    let distinct = |f: &dyn Fn(&Sample) -> u64| samples.iter().map(f).collect::<std::collections::BTreeSet<_>>();
    let seeds: Vec<u64> = distinct(&|s| s.seed).into_iter().collect();
    let mut offsets: Vec<f64> = distinct(&|s| s.offset_m.to_bits()).into_iter().map(f64::from_bits).collect();
    offsets.sort_by(f64::total_cmp);
    let all = station_labels(samples, &|_| true);
    // Seeds alternate between the halves in sorted order.
    let in_a = |s: &Sample| seeds.iter().position(|&x| x == s.seed).is_some_and(|i| i % 2 == 0);
    // With one seed the second half is empty: nothing to agree on.
    let (a, b) = (station_labels(samples, &|s| in_a(s)), station_labels(samples, &|s| !in_a(s)));
    let pairs_of = |m: &StationLabels| {
        let keys: Vec<u64> = m.keys().copied().collect();
        let mut out = Vec::new();
        for i in 0..keys.len() {
            for j in i + 1..keys.len() {
                out.push((keys[i], keys[j]));
            }
        }
        out
    };
    let halves: Vec<(&StationLabels, &StationLabels)> = a.iter().filter_map(|(k, la)| Some((la, b.get(k)?))).collect();
    let split_half_pairs = share(halves.iter().flat_map(|(la, lb)| {
        pairs_of(la).into_iter().filter_map(|(o1, o2)| Some(same_order(la[&o1] - la[&o2], lb.get(&o1)? - lb.get(&o2)?)))
    }));
    let split_half_triplets = share(halves.iter().flat_map(|(la, lb)| {
        let keys: Vec<u64> = la.keys().copied().filter(|o| lb.contains_key(o)).collect();
        let mut out = Vec::new();
        for i in 0..keys.len() {
            for j in i + 1..keys.len() {
                for k in j + 1..keys.len() {
                    let rank = |l: &StationLabels| {
                        let mut t = [keys[i], keys[j], keys[k]];
                        t.sort_by(|x, y| l[x].total_cmp(&l[y]));
                        t
                    };
                    out.push(if rank(la) == rank(lb) { 1.0 } else { 0.0 });
                }
            }
        }
        out
    }));
    // A baseline scores each offset; the higher score is predicted to drift less.
    let baseline = |score: fn(f64) -> f64| {
        share(all.values().flat_map(|l| {
            pairs_of(l).into_iter().map(move |(o1, o2)| {
                let (x1, x2) = (f64::from_bits(o1), f64::from_bits(o2));
                // Less drift is better: label(o2) - label(o1) > 0 when o1 is better.
                same_order(score(x1) - score(x2), l[&o2] - l[&o1])
            })
        }))
    };
    Ceiling {
        samples: samples.len(),
        scenes: samples.iter().map(|s| &s.scene).collect::<std::collections::BTreeSet<_>>().len(),
        seeds: seeds.len(),
        stations: all.len(),
        offsets,
        split_half_pairs,
        split_half_triplets,
        baseline_left: baseline(|o| o),
        baseline_right: baseline(|o| -o),
        baseline_centre: baseline(|o| -o.abs()),
        baseline_outer: baseline(|o| o.abs()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(station: u32, offset_m: f64, seed: u64, drift_m: f64) -> Sample {
        Sample { scene: "s".into(), offset_m, seed, station, s_m: station as f64 * 2.0, drift_m }
    }

    /// Labels that are the place's (drift falls to the left, the same on
    /// every seed) reach the ceiling and the left baseline; labels that are
    /// noise split like a coin.
    #[test]
    fn signal_reaches_the_ceiling_and_noise_is_chance() {
        let offsets = [-5.0, -2.5, 0.0, 2.5, 5.0];
        let mut rng = util::KeyedRng::new(&[7]);
        let (mut signal, mut noise) = (Vec::new(), Vec::new());
        for station in 0..200 {
            for seed in 0..4 {
                for &o in &offsets {
                    signal.push(sample(station, o, seed, 0.1 - 0.01 * o + 0.001 * rng.normal()));
                    noise.push(sample(station, o, seed, 0.1 + 0.01 * rng.normal()));
                }
            }
        }
        let c = ceiling(&signal);
        assert_eq!((c.samples, c.scenes, c.seeds, c.stations, c.offsets.len()), (4000, 1, 4, 200, 5));
        assert!(c.split_half_pairs.unwrap() > 0.99 && c.split_half_triplets.unwrap() > 0.97, "{c:?}");
        assert!(c.baseline_left.unwrap() > 0.99 && c.baseline_right.unwrap() < 0.01, "{c:?}");
        let n = ceiling(&noise);
        assert!((n.split_half_pairs.unwrap() - 0.5).abs() < 0.05, "{n:?}");
        assert!((n.split_half_triplets.unwrap() - 1.0 / 6.0).abs() < 0.05, "{n:?}");
        assert!((n.baseline_centre.unwrap() - 0.5).abs() < 0.05, "{n:?}");
        // One seed cannot be split.
        assert_eq!(ceiling(&signal[..5]).split_half_pairs, None);
    }
}
