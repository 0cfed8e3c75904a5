//! Training the offset head: each image of a station is asked to order the
//! station's candidate offsets as their labels do. The station's pairs
//! (of its images, with soft targets) become pairs of the image's outputs:
//! the pair (image at offset a, image at offset b) says where the car
//! drifts less, and every image of the station, whichever offset it was
//! taken from, sees the same place and must say it too. Mirrored, an image
//! is the mirrored world's, whose candidates are the original's reversed.

use burn::prelude::*;

use crate::dataset::stations::Station;
use crate::dataset::Dataset;
use crate::inference::network::{Ranker, COLUMNS, ROWS};
use crate::inference::offset_head::{candidate_index, mirrored_candidate, CANDIDATES};
use crate::inference::offset_ranker::{OffsetRanker, OffsetScores};
use crate::inference::range_image::RangeImage;
use crate::training::loss::{order_credit, ordered, pair_loss, pair_loss_value};
use crate::training::{images_of, Evaluation, LossKind, TrainConfig};

/// The candidate index of each image's offset, `None` where it is not a
/// candidate (such images make no item).
pub fn candidates_of(data: &Dataset) -> Vec<Option<usize>> {
    data.manifest.samples.iter().map(|s| candidate_index(s.offset_m)).collect()
}

/// The (less, more, target) candidate pairs a station asks each of its
/// images for, in the orientation given.
fn output_pairs(station: &Station, candidates: &[Option<usize>], mirrored: bool) -> Vec<(usize, usize, f32)> {
    let orient = |k: usize| if mirrored { mirrored_candidate(k) } else { k };
    station
        .pairs
        .iter()
        .filter_map(|p| Some((orient(candidates[p.less]?), orient(candidates[p.more]?), p.target as f32)))
        .collect()
}

/// Items a station gives: its images (each asked for all its pairs).
pub fn items(station: &Station) -> usize {
    images_of([station], LossKind::Ranking).len()
}

/// One Adam step's loss on a batch of stations, each mirrored or not: the
/// pair loss over every image's output pairs, plus the centring term on
/// every score.
pub fn batch_loss(
    model: &Ranker,
    data: &Dataset,
    candidates: &[Option<usize>],
    batch: &[(&Station, bool)],
    config: &TrainConfig,
    device: &Device,
) -> Tensor<1> {
    let (mut pixels, mut less, mut more, mut target) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut images = 0i64;
    for &(station, mirrored) in batch {
        let pairs = output_pairs(station, candidates, mirrored);
        for i in images_of([station], LossKind::Ranking) {
            let image = data.image(i);
            pixels.extend(if mirrored { RangeImage::mirrored(&image, COLUMNS) } else { image });
            for &(l, m, t) in &pairs {
                less.push(images * CANDIDATES as i64 + l as i64);
                more.push(images * CANDIDATES as i64 + m as i64);
                target.push(t);
            }
            images += 1;
        }
    }
    let x = Tensor::<4>::from_data(TensorData::new(pixels, [images as usize, 1, ROWS, COLUMNS]), device);
    let z = model.offset_scores(model.features(x)).expect("training the offset head").flatten::<1>(0, 1);
    let pick = |idx: Vec<i64>| {
        let n = idx.len();
        z.clone().select(0, Tensor::<1, Int>::from_data(TensorData::new(idx, [n]), device))
    };
    let n = target.len();
    let target = Tensor::<1>::from_data(TensorData::new(target, [n]), device);
    let centring = z.clone().powi_scalar(2).mean().mul_scalar(config.centring);
    pair_loss(pick(less), pick(more), target).mean() + centring
}

/// The scores of every image the stations use, by image index (`None` for
/// the others), in batches of 32.
pub fn scores(ranker: &OffsetRanker, data: &Dataset, stations: &[Station]) -> Vec<Option<OffsetScores>> {
    let mut z = vec![None; data.len()];
    for chunk in images_of(stations, LossKind::Ranking).chunks(32) {
        let pixels: Vec<Vec<f32>> = chunk.iter().map(|&i| data.image(i)).collect();
        let refs: Vec<&[f32]> = pixels.iter().map(|p| p.as_slice()).collect();
        for (&i, s) in chunk.iter().zip(ranker.scores(&refs)) {
            z[i] = Some(s);
        }
    }
    z
}

/// Loss and accuracies of the scores `z` on `stations`: each image's
/// outputs against its station's pairs and triplets (of candidates).
pub fn score(z: &[Option<OffsetScores>], candidates: &[Option<usize>], stations: &[Station]) -> Evaluation {
    let mean = |sum: f64, n: usize| if n == 0 { 0.0 } else { sum / n as f64 };
    let (mut loss, mut pairs, mut right, mut ordered_pairs) = (0.0, 0usize, 0.0, 0usize);
    let (mut triplets_right, mut triplets) = (0usize, 0usize);
    for station in stations {
        let pairs_of = output_pairs(station, candidates, false);
        let of = |i: usize| candidates[i];
        let station_triplets: Vec<[usize; 3]> =
            station.triplets.iter().filter_map(|t| Some([of(t.anchor)?, of(t.positive)?, of(t.negative)?])).collect();
        for i in images_of([station], LossKind::Ranking) {
            let Some(zi) = z[i] else { continue };
            for &(l, m, t) in &pairs_of {
                let (zl, zm) = (zi[l] as f64, zi[m] as f64);
                loss += pair_loss_value(zl, zm, t as f64);
                pairs += 1;
                if t > 0.5 {
                    ordered_pairs += 1;
                    right += order_credit(zl, zm);
                }
            }
            for &[a, p, n] in &station_triplets {
                triplets_right += ordered(zi[a] as f64, zi[p] as f64, zi[n] as f64) as usize;
                triplets += 1;
            }
        }
    }
    Evaluation {
        loss: mean(loss, pairs),
        accuracy: mean(triplets_right as f64, triplets),
        triplets,
        pair_accuracy: mean(right, ordered_pairs),
        pairs,
    }
}

/// The offset ranker's loss and accuracies on `stations`.
pub fn evaluate(ranker: &OffsetRanker, data: &Dataset, stations: &[Station]) -> Evaluation {
    score(&scores(ranker, data, stations), &candidates_of(data), stations)
}
