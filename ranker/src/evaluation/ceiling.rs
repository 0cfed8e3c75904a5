//! How much a dataset's labels can teach (the ranker's second version): the ceiling of any
//! ranker, measured before any model is trained. The seeds are split into
//! two disjoint halves, and each half's mean label per (scene, station,
//! offset) is computed. Pairs and triplets of offsets at one station are
//! then counted by how often the two halves order them the same way. That
//! agreement is what a perfect predictor of one half scores on the other.
//! Trivial baselines are scored against the full labels. Each kind of
//! label a dataset has (`Label`) gets its own ceiling and baselines.

use serde::{Deserialize, Serialize};

use crate::dataset::{station_labels, station_means, Label, LabelStats, Labels, Sample, StationLabels};

/// How often a predictor orders the offsets of a station as the labels do:
/// shares of pairs (chance 0.5) and of triplets (chance 1/6); `None` when
/// there is none to count.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Accuracy {
    /// Pairs of offsets ordered the same way (a tie counts a half).
    pub pairs: Option<f64>,
    /// Triplets ranked the same way (a tie counts as each order it allows).
    pub triplets: Option<f64>,
}

/// A dataset's ceiling and baselines, for each label it has.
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
    /// The paper's label: the drift over the next stretch of road.
    pub drift: LabelCeiling,
    /// The drift rate over it; `None` for a dataset made before it was recorded.
    pub rate: Option<LabelCeiling>,
    /// The spread of the error over the seeds (`Label::Spread`); `None` for
    /// a dataset made before the error vectors were recorded.
    pub spread: Option<LabelCeiling>,
}

/// What one kind of label can teach.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LabelCeiling {
    /// How often the two halves of the seeds agree: the accuracy a perfect
    /// predictor of one half gets on the other.
    pub split_half: Accuracy,
    /// The median over (scene, station, offset) of the label's standard
    /// error over the seeds (the label's unit); `None` with one seed.
    pub standard_error: Option<f64>,
    /// The median over stations of the range of the mean labels across
    /// the offsets: what the standard error is to be set against.
    pub offset_range: Option<f64>,
    /// Against the full labels: the offset further left drifts less.
    pub baseline_left: Accuracy,
    /// Further right drifts less.
    pub baseline_right: Accuracy,
    /// Nearer the centreline (smaller |offset|) drifts less.
    pub baseline_centre: Accuracy,
    /// Further out (larger |offset|) drifts less.
    pub baseline_outer: Accuracy,
    /// More LOAM edges in the station's sweep (mean over seeds) drifts
    /// less: `ladfn`'s cue. `None`s for a dataset without edge counts.
    pub baseline_edges: Accuracy,
}

/// The mean of per-item scores (1 agree, 0 disagree, a share for a tie);
/// `None` for no items.
fn share(scores: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, n) = scores.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// The median, `None` of none.
fn median(values: &mut [f64]) -> Option<f64> {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    (n > 0).then(|| if n % 2 == 1 { values[n / 2] } else { (values[n / 2 - 1] + values[n / 2]) / 2.0 })
}

/// A key of the offset (m): lower, predicted to drift less.
pub type Rule = fn(f64) -> f64;

/// The trivial rules, each a key of the offset (m, + left; lower: predicted
/// to drift less): further left, further right, nearer the centreline,
/// further out.
pub const RULES: [(&str, Rule); 4] =
    [("left", |o| -o), ("right", |o| o), ("centre", |o| o.abs()), ("outer", |o| -o.abs())];

/// The orders of two items, and of three.
const PAIR_ORDERS: [[usize; 2]; 2] = [[0, 1], [1, 0]];
const TRIPLET_ORDERS: [[usize; 3]; 6] = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];

/// How far two keyings of `items` (lower first) rank them alike: of the
/// `orders` of the items that `a` allows (more than one where it ties), the
/// share that `b` allows too. 1 or 0 where neither ties.
fn rank_agreement<const N: usize>(
    items: [u64; N],
    orders: &[[usize; N]],
    a: &dyn Fn(u64) -> f64,
    b: &dyn Fn(u64) -> f64,
) -> f64 {
    let sorted =
        |key: &dyn Fn(u64) -> f64, order: &[usize; N]| order.windows(2).all(|w| key(items[w[0]]) <= key(items[w[1]]));
    let allowed: Vec<&[usize; N]> = orders.iter().filter(|o| sorted(a, o)).collect();
    allowed.iter().filter(|o| sorted(b, o)).count() as f64 / allowed.len() as f64
}

/// The pairs and triplets of offsets of one station's labels.
fn combinations(labels: &StationLabels) -> (Vec<[u64; 2]>, Vec<[u64; 3]>) {
    let keys: Vec<u64> = labels.keys().copied().collect();
    let (mut pairs, mut triplets) = (Vec::new(), Vec::new());
    for i in 0..keys.len() {
        for j in i + 1..keys.len() {
            pairs.push([keys[i], keys[j]]);
            triplets.extend((j + 1..keys.len()).map(|k| [keys[i], keys[j], keys[k]]));
        }
    }
    (pairs, triplets)
}

/// How the keys of one station's offsets (lower: predicted to drift less)
/// rank them against its labels, over the offsets both know: the score of
/// each pair, and of each triplet (1 agree, 0 disagree, a share for a tie).
pub fn station_agreement(predicted: &StationLabels, labels: &StationLabels) -> (Vec<f64>, Vec<f64>) {
    let (a, b) = (|o: u64| predicted[&o], |o: u64| labels[&o]);
    let known = |o: &u64| labels.contains_key(o);
    let (p, t) = combinations(predicted);
    let pairs = p.into_iter().filter(|x| x.iter().all(known)).map(|x| rank_agreement(x, &PAIR_ORDERS, &a, &b));
    let triplets = t.into_iter().filter(|x| x.iter().all(known)).map(|x| rank_agreement(x, &TRIPLET_ORDERS, &a, &b));
    (pairs.collect(), triplets.collect())
}

/// How the keys of the offsets per station rank them against the labels
/// (`station_agreement`), over all the stations.
fn accuracy(stations: &[(&StationLabels, &StationLabels)]) -> Accuracy {
    let (mut pairs, mut triplets) = (Vec::new(), Vec::new());
    for &(predicted, labels) in stations {
        let (p, t) = station_agreement(predicted, labels);
        pairs.extend(p);
        triplets.extend(t);
    }
    Accuracy { pairs: share(pairs.into_iter()), triplets: share(triplets.into_iter()) }
}

/// The ceiling and the baselines of `samples`, for each label they have.
pub fn ceiling(samples: &[Sample]) -> Ceiling {
    let distinct = |f: &dyn Fn(&Sample) -> u64| samples.iter().map(f).collect::<std::collections::BTreeSet<_>>();
    let mut offsets: Vec<f64> = distinct(&|s| s.offset_m.to_bits()).into_iter().map(f64::from_bits).collect();
    offsets.sort_by(f64::total_cmp);
    let has = |f: fn(&Sample) -> bool| !samples.is_empty() && samples.iter().all(f);
    Ceiling {
        samples: samples.len(),
        scenes: samples.iter().map(|s| &s.scene).collect::<std::collections::BTreeSet<_>>().len(),
        seeds: distinct(&|s| s.seed).len(),
        stations: samples
            .iter()
            .map(|s| (s.scene.as_str(), s.station))
            .collect::<std::collections::BTreeSet<_>>()
            .len(),
        offsets,
        drift: label_ceiling(samples, Label::Drift),
        rate: has(|s| s.drift_rate.is_some()).then(|| label_ceiling(samples, Label::Rate)),
        spread: has(|s| s.error_xy_m.is_some()).then(|| label_ceiling(samples, Label::Spread)),
    }
}

/// The labels of `stats` without their standard errors.
pub fn values(stats: LabelStats) -> Labels {
    stats.into_iter().map(|(k, m)| (k, m.into_iter().map(|(o, (v, _))| (o, v)).collect())).collect()
}

/// How often the two halves of the seeds of `samples` order the offsets
/// of a station alike by `label`: the ceiling of a ranker of that label.
pub fn split_half<'a>(samples: impl Iterator<Item = &'a Sample> + Clone, label: Label) -> Accuracy {
    let seeds: Vec<u64> =
        samples.clone().map(|s| s.seed).collect::<std::collections::BTreeSet<_>>().into_iter().collect();
    let labels = |keep: &dyn Fn(&Sample) -> bool| values(station_labels(samples.clone().filter(|s| keep(s)), label));
    // Seeds alternate between the halves in sorted order.
    let in_a = |s: &Sample| seeds.iter().position(|&x| x == s.seed).is_some_and(|i| i % 2 == 0);
    // With one seed the second half is empty: nothing to agree on.
    let (a, b) = (labels(&|s| in_a(s)), labels(&|s| !in_a(s)));
    let halves: Vec<_> = a.iter().filter_map(|(k, la)| Some((la, b.get(k)?))).collect();
    accuracy(&halves)
}

/// The ceiling and baselines of one label.
fn label_ceiling(samples: &[Sample], label: Label) -> LabelCeiling {
    let all_stats = station_labels(samples.iter(), label);
    let mut errors: Vec<f64> = all_stats.values().flat_map(|m| m.values()).filter_map(|&(_, se)| se).collect();
    let all = values(all_stats);
    // A baseline keys each offset by a function of it, lower drifting less.
    let baseline = |key: fn(f64) -> f64| {
        let keys: Vec<StationLabels> =
            all.values().map(|l| l.keys().map(|&o| (o, key(f64::from_bits(o)))).collect()).collect();
        accuracy(&keys.iter().zip(all.values()).collect::<Vec<_>>())
    };
    // Fewer edges key higher: predicted to drift more.
    let edges = station_means(samples, &|s| s.edges.map(|e| -f64::from(e)));
    let with_labels: Vec<_> = edges.iter().filter_map(|(k, e)| Some((e, all.get(k)?))).collect();
    // Each station's range of labels across its offsets.
    let mut ranges: Vec<f64> = all
        .values()
        .filter(|m| m.len() > 1)
        .map(|m| {
            m.values().fold(f64::NEG_INFINITY, |a, &b| a.max(b)) - m.values().fold(f64::INFINITY, |a, &b| a.min(b))
        })
        .collect();
    LabelCeiling {
        split_half: split_half(samples.iter(), label),
        standard_error: median(&mut errors),
        offset_range: median(&mut ranges),
        baseline_left: baseline(RULES[0].1),
        baseline_right: baseline(RULES[1].1),
        baseline_centre: baseline(RULES[2].1),
        baseline_outer: baseline(RULES[3].1),
        baseline_edges: accuracy(&with_labels),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(station: u32, offset_m: f64, seed: u64, drift_m: f64) -> Sample {
        // More edges where the drift is less: a cue that is right.
        let edges = Some((1000.0 / (1.0 + drift_m)) as u32);
        // A rate that is the drift's, over 20 m.
        let drift_rate = Some(drift_m / 20.0);
        // An error along the road whose norm is the drift.
        let error_xy_m = Some([drift_m, 0.0]);
        Sample {
            scene: "s".into(),
            offset_m,
            seed,
            station,
            s_m: station as f64 * 2.0,
            drift_m,
            drift_rate,
            error_xy_m,
            edges,
        }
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
        let all = ceiling(&signal);
        assert_eq!((all.samples, all.scenes, all.seeds, all.stations, all.offsets.len()), (4000, 1, 4, 200, 5));
        // The rate orders as the drift does.
        let c = all.drift;
        assert_eq!(all.rate.as_ref().map(|r| r.split_half), Some(c.split_half));
        // Four seeds of noise 0.001: standard error 0.0005 (the median a little
        // less); the offsets' labels 0.1 apart.
        let se = c.standard_error.unwrap();
        assert!((se - 0.0005).abs() < 0.00015 && (c.offset_range.unwrap() - 0.1).abs() < 0.001, "{c:?}");
        assert!(c.split_half.pairs.unwrap() > 0.99 && c.split_half.triplets.unwrap() > 0.97, "{c:?}");
        assert!(c.baseline_left.pairs.unwrap() > 0.99 && c.baseline_right.pairs.unwrap() < 0.01, "{c:?}");
        assert!(c.baseline_left.triplets.unwrap() > 0.99 && c.baseline_right.triplets.unwrap() < 0.01, "{c:?}");
        let n = ceiling(&noise).drift;
        assert!((n.split_half.pairs.unwrap() - 0.5).abs() < 0.05, "{n:?}");
        assert!((n.split_half.triplets.unwrap() - 1.0 / 6.0).abs() < 0.05, "{n:?}");
        assert!((n.baseline_centre.pairs.unwrap() - 0.5).abs() < 0.05, "{n:?}");
        assert!((n.baseline_centre.triplets.unwrap() - 1.0 / 6.0).abs() < 0.05, "{n:?}");
        // One seed cannot be split.
        let one = ceiling(&signal[..5]).drift;
        assert_eq!((one.split_half.pairs, one.standard_error), (None, None));
        // A dataset made before rates were recorded has no rate ceiling.
        let old: Vec<Sample> = signal.iter().map(|s| Sample { drift_rate: None, ..s.clone() }).collect();
        assert_eq!(ceiling(&old).rate, None);
    }

    /// The spread is a label of its own: where the odometry's error
    /// scatters more to the left, on every station, eight seeds order the
    /// offsets by it nearly as the place does, whatever the mean error.
    #[test]
    fn the_spread_over_the_seeds_is_a_label_of_its_own() {
        let offsets = [-5.0, -2.5, 0.0, 2.5, 5.0];
        let mut rng = util::KeyedRng::new(&[11]);
        let mut samples = Vec::new();
        for station in 0..200 {
            for seed in 0..8 {
                for &o in &offsets {
                    // The scatter doubles at each step to the left; the shared bias does not change.
                    let sigma = 0.01 * 2f64.powf(o / 2.5);
                    let e = [0.05 + sigma * rng.normal(), sigma * rng.normal()];
                    let mut s = sample(station, o, seed, e[0].hypot(e[1]));
                    s.error_xy_m = Some(e);
                    samples.push(s);
                }
            }
        }
        let c = ceiling(&samples).spread.expect("error vectors recorded");
        assert!(c.split_half.pairs.unwrap() > 0.85, "{c:?}");
        assert!(c.baseline_right.pairs.unwrap() > 0.9 && c.baseline_left.pairs.unwrap() < 0.1, "{c:?}");
        // At the middle offset the spread is 0.01 m, with 8 seeds known to about 18%.
        let se = c.standard_error.unwrap();
        assert!(se > 0.0005 && se < 0.004, "{c:?}");
        // One seed has no spread; a dataset without error vectors has no spread ceiling.
        assert_eq!(Label::Spread.over_seeds(&[&samples[0]]), None);
        let old: Vec<Sample> = samples.iter().map(|s| Sample { error_xy_m: None, ..s.clone() }).collect();
        assert_eq!(ceiling(&old).spread, None);
    }

    /// Ties in a baseline's key count as each order they allow: with the
    /// labels 1 < 2 < 3 on the offsets -2.5, 0, 2.5, "nearer the centre"
    /// ranks 0 first and leaves the other two tied: neither order it allows
    /// is the labels', and the tied pair (-2.5, 2.5) scores a half.
    #[test]
    fn a_tie_counts_as_each_order_it_allows() {
        let c = ceiling(&[sample(0, -2.5, 0, 1.0), sample(0, 0.0, 0, 2.0), sample(0, 2.5, 0, 3.0)]).drift;
        // Pairs: (-2.5, 0) wrong, (-2.5, 2.5) tied, (0, 2.5) right.
        assert_eq!(c.baseline_centre, Accuracy { pairs: Some(0.5), triplets: Some(0.0) });
        // Offsets are positive to the left: "right drifts less" is right.
        assert_eq!(c.baseline_right, Accuracy { pairs: Some(1.0), triplets: Some(1.0) });
        assert_eq!(c.baseline_left, Accuracy { pairs: Some(0.0), triplets: Some(0.0) });
        assert_eq!(c.baseline_edges, Accuracy { pairs: Some(1.0), triplets: Some(1.0) });
        // Without edge counts there is nothing to score.
        let unknown: Vec<Sample> =
            [(-2.5, 1.0), (0.0, 2.0), (2.5, 3.0)].map(|(o, d)| Sample { edges: None, ..sample(0, o, 0, d) }).into();
        assert_eq!(ceiling(&unknown).drift.baseline_edges, Accuracy { pairs: None, triplets: None });
    }
}
