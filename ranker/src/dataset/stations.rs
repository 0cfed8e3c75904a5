//! What training is made of: the images of one (scene, seed, station), the
//! offsets the ego held there, with their triplets (paper eq. 1) and their
//! pairs with soft targets (the ranking loss). An image is labelled by the
//! mean over the dataset's seeds of its (scene, station, offset): one seed's
//! drift over a stretch is mostly sensor noise, the mean keeps what the
//! place and the offset cause, and the seeds' spread gives the mean's
//! standard error, from which a pair's target is the probability that its
//! order is right.

use serde::{Deserialize, Serialize};

use crate::dataset::{station_labels, Dataset, DatasetError, Label};

/// Image indices of a triplet: label(positive) < label(anchor) < label(negative).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Triplet {
    /// Index of the anchor image.
    pub anchor: usize,
    /// Index of the image with less drift than the anchor.
    pub positive: usize,
    /// Index of the image with more drift than the anchor.
    pub negative: usize,
}

/// Image indices of a pair, the one with the lower mean label first, and
/// the probability that it drifts less (0.5 to 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pair {
    /// Index of the image with the lower mean label.
    pub less: usize,
    /// Index of the other.
    pub more: usize,
    /// P(its true label is the lower), from the two means and their
    /// standard errors: Phi(gap / sqrt(se_less^2 + se_more^2)).
    pub target: f64,
}

/// One station's training items.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Station {
    /// Every triplet of its offsets whose neighbouring labels are at least
    /// the minimum gap apart, so that the order is more than noise.
    pub triplets: Vec<Triplet>,
    /// Every pair of its offsets.
    pub pairs: Vec<Pair>,
}

/// How the labels of a dataset's stations are made.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StationConfig {
    /// The label.
    pub label: Label,
    /// Smallest drift difference between neighbours of a triplet (m; the
    /// spread's too): for the drift rate, this over the dataset's horizon.
    pub min_gap_m: f64,
    /// Only the images of the seeds below this make stations (the labels
    /// are over every seed); `None`: all.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image_seeds: Option<u64>,
}

/// The label over the seeds and its standard error (0 with one seed) of
/// each image's (scene, station, offset).
fn labels(data: &Dataset, label: Label) -> Result<Vec<(f64, f64)>, DatasetError> {
    let samples = &data.manifest.samples;
    let invalid = |reason: String| DatasetError::Invalid { path: crate::dataset::MANIFEST.into(), reason };
    if let Some(i) = samples.iter().position(|s| !label.recorded(s)) {
        return Err(invalid(format!("samples[{i}] has no {label:?} label (a dataset made before it was recorded)")));
    }
    let stats = station_labels(samples.iter(), label);
    samples
        .iter()
        .enumerate()
        .map(|(i, s)| match stats[&(s.scene.as_str(), s.station)].get(&s.offset_m.to_bits()) {
            Some(&(value, se)) => Ok((value, se.unwrap_or(0.0))),
            None => Err(invalid(format!("samples[{i}]: the {label:?} label needs two seeds or more, it has one"))),
        })
        .collect()
}

/// The standard normal distribution function (Abramowitz and Stegun
/// 7.1.26 for erf: absolute error below 1.5e-7).
pub fn normal_cdf(x: f64) -> f64 {
    let z = x.abs() / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.3275911 * z);
    let poly = t * (0.254829592 + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429))));
    let erf = 1.0 - poly * (-z * z).exp();
    0.5 * (1.0 + erf.copysign(x))
}

impl Dataset {
    /// The stations of `scenes`, in first-seen order, each with its
    /// triplets and pairs under `config`. Stations of one image are left out.
    pub fn stations(&self, scenes: &[String], config: &StationConfig) -> Result<Vec<Station>, DatasetError> {
        let labels = labels(self, config.label)?;
        let gap = match config.label {
            Label::Drift | Label::Spread => config.min_gap_m,
            Label::Rate => config.min_gap_m / self.manifest.horizon_m,
        };
        // The images of each (scene, seed, station), in first-seen order.
        let mut index: std::collections::HashMap<(&str, u64, u32), usize> = Default::default();
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let kept =
            |s: &crate::dataset::Sample| scenes.contains(&s.scene) && config.image_seeds.is_none_or(|n| s.seed < n);
        for (i, s) in self.manifest.samples.iter().enumerate().filter(|(_, s)| kept(s)) {
            let k = *index.entry((s.scene.as_str(), s.seed, s.station)).or_insert_with(|| {
                groups.push(Vec::new());
                groups.len() - 1
            });
            groups[k].push(i);
        }
        let mean = |i: usize| labels[i].0;
        Ok(groups
            .into_iter()
            .filter(|g| g.len() > 1)
            .map(|mut idx| {
                idx.sort_by(|&a, &b| mean(a).total_cmp(&mean(b)).then(a.cmp(&b)));
                let mut station = Station::default();
                for p in 0..idx.len() {
                    for a in p + 1..idx.len() {
                        let (less, more) = (idx[p], idx[a]);
                        let spread = (labels[less].1.powi(2) + labels[more].1.powi(2)).sqrt();
                        let gap_lm = mean(more) - mean(less);
                        let target = if spread > 0.0 {
                            normal_cdf(gap_lm / spread)
                        } else if gap_lm > 0.0 {
                            1.0
                        } else {
                            0.5
                        };
                        station.pairs.push(Pair { less, more, target });
                        for n in a + 1..idx.len() {
                            let (dp, da, dn) = (mean(idx[p]), mean(idx[a]), mean(idx[n]));
                            if da - dp >= gap && dn - da >= gap {
                                station.triplets.push(Triplet { anchor: idx[a], positive: idx[p], negative: idx[n] });
                            }
                        }
                    }
                }
                station
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::{Manifest, Sample, FORMAT};
    use crate::inference::network::{COLUMNS, ROWS};

    /// One station at offsets -1, 0, 1 with two seeds each: the drifts of
    /// the seeds, per offset.
    fn dataset(drifts: [[f64; 2]; 3]) -> Dataset {
        let mut data = Dataset::new(Manifest {
            format: FORMAT.into(),
            rows: ROWS,
            columns: COLUMNS,
            r_max_m: 45.0,
            horizon_m: 20.0,
            station_spacing_m: 2.0,
            offsets_m: vec![-1.0, 0.0, 1.0],
            near_traffic_dropped: Some(0),
            command: "test".into(),
            shard: None,
            samples: Vec::new(),
        });
        let (image, classes) = (vec![0.0; ROWS * COLUMNS], vec![sim::Class::None; ROWS * COLUMNS]);
        for (k, seeds) in drifts.iter().enumerate() {
            for (seed, &drift_m) in seeds.iter().enumerate() {
                let offset_m = k as f64 - 1.0;
                let sample = Sample {
                    scene: "s".into(),
                    offset_m,
                    seed: seed as u64,
                    station: 0,
                    s_m: 0.0,
                    drift_m,
                    drift_rate: Some(drift_m / 20.0),
                    error_xy_m: Some([drift_m, 0.0]),
                    edges: None,
                };
                data.push(sample, &image, &classes);
            }
        }
        data
    }

    /// A pair's target is the probability that its order is right: near 1
    /// where the means are many standard errors apart, 1/2 where they are
    /// equal; triplets need the gap; a missing label is refused.
    #[test]
    fn pairs_are_as_sure_as_the_seeds_make_them() {
        // Means 0.10, 0.11, 0.30; standard errors 0.01, 0.01, 0 (sd / sqrt 2).
        let data = dataset([[0.09, 0.11], [0.10, 0.12], [0.30, 0.30]]);
        let config = StationConfig { label: Label::Drift, min_gap_m: 0.005, image_seeds: None };
        let stations = data.stations(&["s".into()], &config).unwrap();
        // One station per (scene, seed, station).
        assert_eq!(stations.len(), 2);
        let p = &stations[0].pairs;
        assert_eq!(p.len(), 3);
        let se = (0.01f64.powi(2) * 2.0).sqrt();
        let (lo, mid, hi) = (0, 2, 4); // seed 0's images of offsets -1, 0, 1
        assert_eq!((p[0].less, p[0].more), (lo, mid));
        assert!((p[0].target - normal_cdf(0.01 / se)).abs() < 1e-9, "{p:?}");
        assert!(p[1].more == hi && p[1].target > 0.999 && p[2].target > 0.999, "{p:?}");
        // The triplet's neighbours are 0.01 and 0.19 apart.
        assert_eq!(stations[0].triplets, vec![Triplet { anchor: mid, positive: lo, negative: hi }]);
        let wide = StationConfig { min_gap_m: 0.02, ..config };
        assert!(data.stations(&["s".into()], &wide).unwrap()[0].triplets.is_empty());
        // The images of seed 0 only: its station, with the labels of both seeds.
        let first = StationConfig { image_seeds: Some(1), ..config };
        assert_eq!(data.stations(&["s".into()], &first).unwrap(), stations[..1]);
        // Equal means: a target of 1/2.
        let tied = dataset([[0.1, 0.1], [0.1, 0.1], [0.2, 0.2]]);
        assert_eq!(tied.stations(&["s".into()], &config).unwrap()[0].pairs[0].target, 0.5);
        // The rate's gap is the drift's over the horizon: the same triplet.
        let rate = StationConfig { label: Label::Rate, ..config };
        assert_eq!(data.stations(&["s".into()], &rate).unwrap()[0].triplets, stations[0].triplets);
        let mut old = dataset([[0.09, 0.11], [0.10, 0.12], [0.30, 0.30]]);
        old.manifest.samples[3].drift_rate = None;
        let e = old.stations(&["s".into()], &rate).unwrap_err().to_string();
        assert!(e.contains("samples[3]") && e.contains("Rate"), "{e}");
        // By the spread over the seeds, offset 1's agreeing seeds come first.
        let spread = StationConfig { label: Label::Spread, ..config };
        assert_eq!(data.stations(&["s".into()], &spread).unwrap()[0].pairs[0].less, hi);
        let mut one = dataset([[0.09, 0.11], [0.10, 0.12], [0.30, 0.30]]);
        one.manifest.samples.retain(|s| s.seed == 0);
        let e = one.stations(&["s".into()], &spread).unwrap_err().to_string();
        assert!(e.contains("samples[0]") && e.contains("two seeds"), "{e}");
    }

    #[test]
    fn normal_cdf_matches_its_table() {
        for (x, p) in [(0.0, 0.5), (1.0, 0.841345), (-1.0, 0.158655), (1.96, 0.975002), (-3.0, 0.001350)] {
            assert!((normal_cdf(x) - p).abs() < 1e-6, "{x}: {}", normal_cdf(x));
        }
    }
}
