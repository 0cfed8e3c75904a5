//! Accuracy with an interval. A model, the trivial rules and the labels'
//! ceiling are scored on the same items: every pair and triplet of offsets
//! at every (scene, station), against the mean label over the seeds (as
//! `ceiling` scores the rules). Neither an item nor a station is an
//! independent draw: the offsets of one station share its place, and
//! stations closer than the label's horizon share the road the label is
//! measured on. So the interval resamples stretches of road: runs of
//! `block` consecutive stations, with replacement within each scene (a
//! scene keeps its weight).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::dataset::{station_labels, station_means, Label, Labels, Sample, StationLabels};
use crate::evaluation::ceiling::{station_agreement, values, Rule, RULES};

/// Resamples of the stretch bootstrap.
const RESAMPLES: usize = 2000;

/// One (scene, station)'s summed scores and counts: of its pairs, and of
/// its triplets (a predictor with a key per seed's image has its items
/// counted once per seed).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlaceScore {
    /// Sum of the pairs' scores, and how many.
    pub pairs: (f64, usize),
    /// Sum of the triplets' scores, and how many.
    pub triplets: (f64, usize),
}

/// A (scene, station).
pub type Place<'a> = (&'a str, u32);

/// Scores per (scene, station).
pub type ByPlace<'a> = BTreeMap<Place<'a>, PlaceScore>;

/// The scores of `keys` (each a station's key per offset, lower predicted
/// to drift less; several per station allowed) against `labels`.
pub fn place_scores<'a>(keys: impl Iterator<Item = (Place<'a>, StationLabels)>, labels: &Labels) -> ByPlace<'a> {
    let mut out = ByPlace::new();
    for (place, key) in keys {
        let Some(label) = labels.get(&place) else { continue };
        let (pairs, triplets) = station_agreement(&key, label);
        let score = out.entry(place).or_default();
        score.pairs.0 += pairs.iter().sum::<f64>();
        score.pairs.1 += pairs.len();
        score.triplets.0 += triplets.iter().sum::<f64>();
        score.triplets.1 += triplets.len();
    }
    out
}

/// Which items a share counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Items {
    /// Pairs of offsets (chance 0.5).
    Pairs,
    /// Triplets of offsets (chance 1/6).
    Triplets,
}

impl Items {
    fn of(self, s: &PlaceScore) -> (f64, usize) {
        match self {
            Items::Pairs => s.pairs,
            Items::Triplets => s.triplets,
        }
    }
}

/// A share and its 95% interval (percentile stretch bootstrap).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    /// The share (or difference of shares) on the data as they are.
    pub value: f64,
    /// Its 2.5% and 97.5% quantiles over the resamples.
    pub ci95: (f64, f64),
}

impl Interval {
    /// Whether the interval leaves out 0 (for a difference).
    pub fn excludes_zero(&self) -> bool {
        self.ci95.0 > 0.0 || self.ci95.1 < 0.0
    }
}

/// The stretches of each scene: the places of `scores`, grouped by scene
/// and by `station / block`.
fn stretches<'a>(scores: &ByPlace<'a>, block: u32) -> Vec<Vec<Vec<Place<'a>>>> {
    let mut by_scene: BTreeMap<&str, BTreeMap<u32, Vec<Place>>> = BTreeMap::new();
    for &place in scores.keys() {
        by_scene.entry(place.0).or_default().entry(place.1 / block.max(1)).or_default().push(place);
    }
    by_scene.into_values().map(|s| s.into_values().collect()).collect()
}

/// The share of `a`'s items that agree with the labels, minus `b`'s if
/// given (scored over the places both have), with its interval; `None`
/// without items (or without a resample that has any). `key` seeds the resampling, so the interval is
/// reproducible.
pub fn share(a: &ByPlace, b: Option<&ByPlace>, items: Items, block: u32, key: u64) -> Option<Interval> {
    let places: ByPlace =
        a.iter().filter(|(p, _)| b.is_none_or(|b| b.contains_key(*p))).map(|(p, s)| (*p, *s)).collect();
    let stat = |chosen: &mut dyn Iterator<Item = &Place>| {
        let (mut sa, mut na, mut sb, mut nb) = (0.0, 0usize, 0.0, 0usize);
        for p in chosen {
            let (s, n) = items.of(&places[p]);
            (sa, na) = (sa + s, na + n);
            if let Some(b) = b {
                let (s, n) = items.of(&b[p]);
                (sb, nb) = (sb + s, nb + n);
            }
        }
        let share = |s: f64, n: usize| if n == 0 { f64::NAN } else { s / n as f64 };
        share(sa, na) - if b.is_some() { share(sb, nb) } else { 0.0 }
    };
    let value = stat(&mut places.keys());
    if !value.is_finite() {
        return None;
    }
    let scenes = stretches(&places, block);
    let mut rng = util::KeyedRng::new(&[key, 0x57E7C4]);
    let mut draws: Vec<f64> = (0..RESAMPLES)
        .map(|_| {
            let mut chosen = Vec::new();
            for stretches in &scenes {
                let n = stretches.len() as u64;
                for _ in 0..n {
                    chosen.extend(&stretches[(rng.next_u64() % n) as usize]);
                }
            }
            stat(&mut chosen.iter())
        })
        .filter(|v| v.is_finite())
        .collect();
    Some(Interval { value, ci95: util::ci95_of_draws(&mut draws)? })
}

/// A predictor's share of pairs and of triplets, each with its interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Shares {
    /// Of the pairs.
    pub pairs: Option<Interval>,
    /// Of the triplets.
    pub triplets: Option<Interval>,
}

impl Shares {
    fn of(a: &ByPlace, b: Option<&ByPlace>, block: u32, key: u64) -> Self {
        Shares {
            pairs: share(a, b, Items::Pairs, block, key),
            triplets: share(a, b, Items::Triplets, block, key.wrapping_add(1)),
        }
    }
}

/// A rival's shares (a trivial rule's or another model's), and the
/// model's lead over it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rival {
    /// The rule (`ceiling::RULES`, or `edges`: more LOAM edges drifts
    /// less), or the other model's name.
    pub name: String,
    /// Whether it is a trivial rule (else a model).
    pub rule: bool,
    /// Its shares.
    pub shares: Shares,
    /// The model's share minus the rival's, on the same items.
    pub model_minus_it: Shares,
}

/// A model against its rivals on the same items, with intervals.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Versus {
    /// Stations per resampled stretch of road.
    pub block_stations: u32,
    /// The model's shares.
    pub model: Shares,
    /// Each rival's, and the model's lead over it: the rules, then the
    /// other models.
    pub rivals: Vec<Rival>,
}

/// Ranks of images (higher: predicted to drift less), by sample index.
pub type Ranks = BTreeMap<usize, f64>;

/// The scores of the model of ranks `z`, which keys each seed's images of
/// a station on their own, against `labels`.
fn model_scores<'a>(samples: &'a [Sample], z: &Ranks, labels: &Labels) -> ByPlace<'a> {
    let mut per_seed: BTreeMap<(&str, u64, u32), StationLabels> = BTreeMap::new();
    for (&i, &zi) in z {
        let s = &samples[i];
        per_seed.entry((s.scene.as_str(), s.seed, s.station)).or_default().insert(s.offset_m.to_bits(), -zi);
    }
    place_scores(per_seed.into_iter().map(|((scene, _, station), k)| ((scene, station), k)), labels)
}

/// The model of ranks `z` against the trivial rules and the `others`
/// models (named, with their ranks of the same images), scored by `label`
/// over `samples`, on the stations of the images `z` ranks; `block` is the
/// stations per stretch.
pub fn versus(samples: &[Sample], z: &Ranks, others: &[(String, Ranks)], label: Label, block: u32) -> Versus {
    let labels = values(station_labels(samples.iter(), label));
    let model = model_scores(samples, z, &labels);
    // The rivals are scored on the model's places only: the same items.
    let labels: Labels = labels.into_iter().filter(|(p, _)| model.contains_key(p)).collect();
    let rule_keys = |key: Rule| {
        labels.iter().map(move |(&p, l)| (p, l.keys().map(|&o| (o, key(f64::from_bits(o)))).collect::<StationLabels>()))
    };
    let mut rivals: Vec<(String, bool, ByPlace)> =
        RULES.iter().map(|&(name, key)| (name.to_string(), true, place_scores(rule_keys(key), &labels))).collect();
    // Fewer edges key higher: predicted to drift more.
    if samples.iter().all(|s| s.edges.is_some()) {
        let edges = station_means(samples, &|s| s.edges.map(|e| -f64::from(e)));
        rivals.push(("edges".to_string(), true, place_scores(edges.into_iter(), &labels)));
    }
    for (name, ranks) in others {
        rivals.push((name.clone(), false, model_scores(samples, ranks, &labels)));
    }
    Versus {
        block_stations: block,
        model: Shares::of(&model, None, block, 0),
        rivals: rivals
            .iter()
            .enumerate()
            .map(|(k, (name, rule, scores))| Rival {
                name: name.clone(),
                rule: *rule,
                shares: Shares::of(scores, None, block, 10 + 2 * k as u64),
                model_minus_it: Shares::of(&model, Some(scores), block, 100 + 2 * k as u64),
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Offsets -1, 0, 1 of `stations` stations of scene "a", labelled so
    /// that the centre drifts least and the left most.
    fn labels(stations: u32) -> Labels<'static> {
        (0..stations)
            .map(|k| (("a", k), [(-1.0f64, 3.0), (0.0, 1.0), (1.0, 2.0)].map(|(o, l)| (o.to_bits(), l)).into()))
            .collect()
    }

    fn keyed(stations: u32, key: fn(u32, f64) -> f64) -> impl Iterator<Item = ((&'static str, u32), StationLabels)> {
        (0..stations).map(move |k| (("a", k), [-1.0f64, 0.0, 1.0].map(|o| (o.to_bits(), key(k, o))).into()))
    }

    #[test]
    fn a_perfect_key_scores_one_and_a_reversed_key_zero() {
        let l = labels(20);
        let perfect = place_scores(keyed(20, |_, o| [3.0, 1.0, 2.0][(o + 1.0) as usize]), &l);
        let reversed = place_scores(keyed(20, |_, o| -[3.0, 1.0, 2.0][(o + 1.0) as usize]), &l);
        for items in [Items::Pairs, Items::Triplets] {
            assert_eq!(share(&perfect, None, items, 5, 1), Some(Interval { value: 1.0, ci95: (1.0, 1.0) }));
            assert_eq!(share(&reversed, None, items, 5, 1).unwrap().value, 0.0);
            let d = share(&perfect, Some(&reversed), items, 5, 1).unwrap();
            assert_eq!(d.value, 1.0);
            assert!(d.excludes_zero());
        }
    }

    #[test]
    fn the_interval_widens_with_fewer_stretches_and_covers_the_share() {
        let l = labels(200);
        // Right on even stretches of 5 stations, reversed on odd ones: half the pairs.
        let half =
            |k: u32, o: f64| if (k / 5).is_multiple_of(2) { 1.0 } else { -1.0 } * [3.0, 1.0, 2.0][(o + 1.0) as usize];
        let wide = share(&place_scores(keyed(200, half), &l), None, Items::Pairs, 5, 7).unwrap();
        assert_eq!(wide.value, 0.5);
        assert!(wide.ci95.0 < 0.5 && wide.ci95.1 > 0.5, "{wide:?}");
        // Resampled by single stations, the stretches' dependence is missed:
        // the interval is narrower than the honest one.
        let narrow = share(&place_scores(keyed(200, half), &l), None, Items::Pairs, 1, 7).unwrap();
        assert!(narrow.ci95.1 - narrow.ci95.0 < wide.ci95.1 - wide.ci95.0, "{narrow:?} {wide:?}");
        // Same key, same interval.
        assert_eq!(share(&place_scores(keyed(200, half), &l), None, Items::Pairs, 5, 7).unwrap(), wide);
    }
}
