//! Where the explanation's feature pixels fall, by class, against how often
//! each class is seen: the paper's claim that the maps pick poles and
//! platforms. The lift of a class is its share of the chosen off-ground
//! pixels over its share of the off-ground returns (1: picked as often as
//! seen), with a 95% interval from a bootstrap over stations (the images of
//! one station, every offset and seed, resampled together).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use sim::Class;

/// Bootstrap resamples of the stations.
const RESAMPLES: usize = 2000;

/// One class's shares.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ClassShare {
    /// The class.
    pub class: String,
    /// Share of the selected feature pixels.
    pub features: f64,
    /// Share of all pixels with a return.
    pub returns: f64,
    /// Off the ground (not carriageway or sidewalk): share of the chosen
    /// off-ground pixels over share of the off-ground returns; `None` for
    /// the ground's classes.
    #[serde(default)]
    pub lift: Option<f64>,
    /// The lift's 95% interval over stations.
    #[serde(default)]
    pub lift_ci95: Option<(f64, f64)>,
}

/// Counts per class: (chosen pixels, returns).
type Counts = ([u64; Class::ALL.len()], [u64; Class::ALL.len()]);

/// Counts of chosen pixels and returns by class, per station.
#[derive(Default)]
pub struct FeatureClasses {
    stations: BTreeMap<(String, u32), Counts>,
}

fn off_ground(c: usize) -> bool {
    ![Class::None, Class::Ground, Class::Sidewalk].contains(&Class::ALL[c])
}

impl FeatureClasses {
    /// Adds an image of `station` on `scene`: the classes of its chosen
    /// pixels and of all its pixels.
    pub fn add(&mut self, scene: &str, station: u32, chosen: impl Iterator<Item = Class>, all: &[Class]) {
        let (features, returns) = self.stations.entry((scene.to_string(), station)).or_default();
        for c in chosen {
            features[c as usize] += 1;
        }
        for &c in all.iter().filter(|&&c| c != Class::None) {
            returns[c as usize] += 1;
        }
    }

    /// Every class seen or chosen, with its lift's interval.
    pub fn shares(&self) -> Vec<ClassShare> {
        let all: Vec<&Counts> = self.stations.values().collect();
        let total = sum(all.iter().copied());
        let lifts = lifts_of(&total);
        let mut rng = util::KeyedRng::new(&[0xC1A55, all.len() as u64]);
        let mut draws: Vec<Vec<f64>> = vec![Vec::with_capacity(RESAMPLES); Class::ALL.len()];
        for _ in 0..RESAMPLES {
            let n = all.len() as u64;
            let resampled = sum((0..n).map(|_| all[(rng.next_u64() % n) as usize]));
            for (c, l) in lifts_of(&resampled).into_iter().enumerate() {
                if let Some(l) = l.filter(|l| l.is_finite()) {
                    draws[c].push(l);
                }
            }
        }
        let (fsum, rsum) = (total.0.iter().sum::<u64>().max(1) as f64, total.1.iter().sum::<u64>().max(1) as f64);
        Class::ALL
            .iter()
            .filter(|c| total.0[**c as usize] + total.1[**c as usize] > 0)
            .map(|&c| ClassShare {
                class: c.name().to_string(),
                features: total.0[c as usize] as f64 / fsum,
                returns: total.1[c as usize] as f64 / rsum,
                lift: lifts[c as usize],
                lift_ci95: lifts[c as usize].and_then(|_| util::ci95_of_draws(&mut draws[c as usize])),
            })
            .collect()
    }
}

fn sum<'a>(counts: impl Iterator<Item = &'a Counts>) -> Counts {
    counts.fold(([0; Class::ALL.len()], [0; Class::ALL.len()]), |mut t, c| {
        for k in 0..Class::ALL.len() {
            t.0[k] += c.0[k];
            t.1[k] += c.1[k];
        }
        t
    })
}

/// Each off-ground class's lift in `counts`; `None` for the ground's
/// classes and for a class never returned.
fn lifts_of((features, returns): &Counts) -> Vec<Option<f64>> {
    let off = |v: &[u64; Class::ALL.len()]| (0..v.len()).filter(|&c| off_ground(c)).map(|c| v[c]).sum::<u64>() as f64;
    let (f, r) = (off(features), off(returns));
    (0..Class::ALL.len())
        .map(|c| {
            (off_ground(c) && returns[c] > 0 && f > 0.0).then(|| (features[c] as f64 / f) / (returns[c] as f64 / r))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_class_chosen_twice_as_often_as_seen_has_a_lift_of_two() {
        let mut fc = FeatureClasses::default();
        // Every station: off the ground, half poles and half trunks; the
        // chosen pixels two thirds poles; the ground is left out.
        for station in 0..20 {
            let all = [[Class::Pole; 3], [Class::Trunk; 3], [Class::Ground; 3]].concat();
            let chosen = [Class::Pole, Class::Pole, Class::Trunk, Class::Ground];
            fc.add("s", station, chosen.into_iter(), &all);
        }
        let shares = fc.shares();
        let get = |name: &str| shares.iter().find(|s| s.class == name).unwrap();
        assert!((get("pole").lift.unwrap() - 4.0 / 3.0).abs() < 1e-12);
        assert!((get("trunk").lift.unwrap() - 2.0 / 3.0).abs() < 1e-12);
        // Every station alike: no spread.
        let (lo, hi) = get("pole").lift_ci95.unwrap();
        assert!((lo - 4.0 / 3.0).abs() < 1e-12 && (hi - 4.0 / 3.0).abs() < 1e-12);
        assert!(get("ground").lift.is_none() && (get("ground").features - 0.25).abs() < 1e-12);
    }
}
