//! Training the ranker on triplets (paper eq. 1): Adam, lr 1e-3, batches of
//! about 32 triplets, validation on scenes held out of training.
//!
//! A batch is made of whole stations (all the triplets one longitudinal
//! position gives), so each image goes through the network once per batch
//! however many triplets it is in: about 20 images for 32 triplets instead
//! of 96.

use std::time::Instant;

use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::prelude::*;
use serde::{Deserialize, Serialize};
use util::KeyedRng;

use super::dataset::{Dataset, Triplet};
use super::loss::{ordered, triplet_loss, triplet_loss_value, BETA};
use super::model_file::DriftRanker;
use super::network::{Ranker, COLUMNS, ROWS};

/// Training settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainConfig {
    /// Epochs to train.
    pub epochs: usize,
    /// Adam's learning rate.
    pub learning_rate: f64,
    /// Triplets per batch (whole stations are kept together).
    pub batch_triplets: usize,
    /// Seed of the split, the initialisation and the batch order.
    pub seed: u64,
    /// The margin beta of the loss (eq. 1).
    pub beta: f64,
    /// Smallest drift difference between neighbours of a triplet (m).
    pub min_gap_m: f64,
    /// Share of the scenes held out for validation.
    pub validation_share: f64,
}

impl Default for TrainConfig {
    fn default() -> Self {
        Self {
            epochs: 8,
            learning_rate: 1e-3,
            batch_triplets: 32,
            seed: 0,
            beta: BETA,
            min_gap_m: 0.005,
            validation_share: 0.2,
        }
    }
}

/// Loss and triplet ordering accuracy (share with z_p > z_a > z_n).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Mean loss over the triplets.
    pub loss: f64,
    /// Share of triplets ordered right (z_p > z_a > z_n).
    pub accuracy: f64,
    /// Triplets evaluated.
    pub triplets: usize,
}

/// One epoch's figures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpochReport {
    /// Epoch number, from 1.
    pub epoch: usize,
    /// Mean training loss.
    pub train_loss: f64,
    /// Loss and accuracy on the validation scenes.
    pub validation: Evaluation,
    /// Training throughput (triplets/s).
    pub triplets_per_s: f64,
    /// Wall time of the epoch (s).
    pub seconds: f64,
}

/// Splits scenes into training and validation by scene (never by sample:
/// the images of one scene are alike), seeded.
pub fn split_by_scene(scenes: &[String], seed: u64, validation_share: f64) -> (Vec<String>, Vec<String>) {
    let mut order: Vec<String> = scenes.to_vec();
    order.sort();
    KeyedRng::new(&[seed, 0x5711]).shuffle(&mut order);
    let held = if order.len() < 2 { 0 } else { ((order.len() as f64 * validation_share).round() as usize).max(1) };
    let mut validation = order.split_off(order.len() - held);
    order.sort();
    validation.sort();
    (order, validation)
}

/// The images the triplets use, each once, in index order.
fn images_of<'a>(triplets: impl IntoIterator<Item = &'a Triplet>) -> Vec<usize> {
    let mut images: Vec<usize> = triplets.into_iter().flat_map(|t| [t.anchor, t.positive, t.negative]).collect();
    images.sort_unstable();
    images.dedup();
    images
}

/// The rank z of each image of `data` the stations' triplets use (0 for the
/// others), in batches of 32.
pub fn ranks(ranker: &DriftRanker, data: &Dataset, stations: &[Vec<Triplet>]) -> Vec<f64> {
    let mut z = vec![0.0f64; data.len()];
    for chunk in images_of(stations.iter().flatten()).chunks(32) {
        let pixels: Vec<Vec<f32>> = chunk.iter().map(|&i| data.image(i)).collect();
        let refs: Vec<&[f32]> = pixels.iter().map(|p| p.as_slice()).collect();
        for (&i, r) in chunk.iter().zip(ranker.rank(&refs)) {
            z[i] = r as f64;
        }
    }
    z
}

/// The ranker's loss and accuracy on the triplets of `stations`.
pub fn evaluate(ranker: &DriftRanker, data: &Dataset, stations: &[Vec<Triplet>], beta: f64) -> Evaluation {
    score(&ranks(ranker, data, stations), stations, beta)
}

/// Loss and accuracy of the triplets of `stations` under the ranks `z`
/// (indexed by image).
pub fn score(z: &[f64], stations: &[Vec<Triplet>], beta: f64) -> Evaluation {
    let triplets: Vec<Triplet> = stations.iter().flatten().copied().collect();
    if triplets.is_empty() {
        return Evaluation::default();
    }
    let (mut loss, mut right) = (0.0, 0usize);
    for t in &triplets {
        let (za, zp, zn) = (z[t.anchor], z[t.positive], z[t.negative]);
        loss += triplet_loss_value(za, zp, zn, beta);
        right += ordered(za, zp, zn) as usize;
    }
    Evaluation {
        loss: loss / triplets.len() as f64,
        accuracy: right as f64 / triplets.len() as f64,
        triplets: triplets.len(),
    }
}

/// A trained ranker: the model of the epoch with the best validation
/// accuracy (lower validation loss breaks ties, then the earlier epoch), and
/// every epoch's report.
pub struct Trained {
    /// The best epoch's network.
    pub model: Ranker,
    /// Which epoch that was.
    pub best_epoch: usize,
    /// Every epoch's figures.
    pub epochs: Vec<EpochReport>,
}

/// Trains a ranker. Without validation triplets, the training triplets
/// stand in.
pub fn train(
    data: &Dataset,
    train_stations: &[Vec<Triplet>],
    validation_stations: &[Vec<Triplet>],
    config: &TrainConfig,
    on_epoch: &mut dyn FnMut(&EpochReport),
) -> Trained {
    let device = Device::flex().autodiff();
    device.seed(config.seed);
    let mut model = Ranker::new(&device);
    let mut optimizer: ModuleOptimizer = AdamConfig::new().init();
    let checked = if validation_stations.iter().all(|s| s.is_empty()) { train_stations } else { validation_stations };
    let mut best: Option<(Ranker, Evaluation, usize)> = None;
    let mut reports = Vec::new();
    for epoch in 1..=config.epochs {
        let start = Instant::now();
        let mut order: Vec<usize> = (0..train_stations.len()).collect();
        KeyedRng::new(&[config.seed, epoch as u64]).shuffle(&mut order);
        let (mut loss_sum, mut seen) = (0.0, 0usize);
        let mut batch: Vec<Triplet> = Vec::new();
        for (k, &st) in order.iter().enumerate() {
            batch.extend_from_slice(&train_stations[st]);
            if batch.len() < config.batch_triplets && k + 1 < order.len() {
                continue;
            }
            let (next, loss) = step(model, &mut optimizer, data, &batch, config, &device);
            model = next;
            loss_sum += loss * batch.len() as f64;
            seen += batch.len();
            batch.clear();
        }
        let seconds = start.elapsed().as_secs_f64();
        let validation = evaluate(&DriftRanker::new(&model), data, checked, config.beta);
        let report = EpochReport {
            epoch,
            train_loss: loss_sum / seen.max(1) as f64,
            validation,
            triplets_per_s: seen as f64 / seconds.max(1e-9),
            seconds,
        };
        on_epoch(&report);
        reports.push(report);
        let better = match &best {
            None => true,
            Some((_, b, _)) => {
                validation.accuracy > b.accuracy || (validation.accuracy == b.accuracy && validation.loss < b.loss)
            }
        };
        if better {
            best = Some((model.valid(), validation, epoch));
        }
    }
    let (model, _, best_epoch) = best.unwrap_or_else(|| (model.valid(), Evaluation::default(), 0));
    Trained { model, best_epoch, epochs: reports }
}

/// One Adam step on a batch; returns the model and the batch's mean loss.
fn step(
    model: Ranker,
    optimizer: &mut ModuleOptimizer,
    data: &Dataset,
    batch: &[Triplet],
    config: &TrainConfig,
    device: &Device,
) -> (Ranker, f64) {
    let images = images_of(batch);
    let slot = |i: usize| images.binary_search(&i).expect("image in batch") as i64;
    let mut pixels = Vec::with_capacity(images.len() * ROWS * COLUMNS);
    for &i in &images {
        pixels.extend(data.image(i));
    }
    let x = Tensor::<4>::from_data(TensorData::new(pixels, [images.len(), 1, ROWS, COLUMNS]), device);
    let z = model.forward(x);
    let pick = |f: &dyn Fn(&Triplet) -> usize| {
        let idx: Vec<i64> = batch.iter().map(|t| slot(f(t))).collect();
        z.clone().select(0, Tensor::<1, Int>::from_data(TensorData::new(idx, [batch.len()]), device))
    };
    let (za, zp, zn) = (pick(&|t| t.anchor), pick(&|t| t.positive), pick(&|t| t.negative));
    let loss = triplet_loss(za, zp, zn, config.beta).mean();
    let value: f32 = loss.clone().into_scalar::<f32>();
    let grads = GradientsParams::from_grads(loss.backward(), &model);
    (optimizer.step(config.learning_rate, model, grads), value as f64)
}
