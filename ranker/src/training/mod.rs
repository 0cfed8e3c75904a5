//! Training the ranker: Adam, lr 1e-3, batches of about 32 items (triplets
//! for the paper's loss, pairs for the ranking loss), validation on scenes
//! held out of training.
//!
//! A batch is made of whole stations (all the items one longitudinal
//! position gives), so each image goes through the network once per batch
//! however many items it is in: about 20 images for 32 triplets instead
//! of 96.

pub mod loss;
pub mod offsets;

use std::time::Instant;

use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::prelude::*;
use serde::{Deserialize, Serialize};
use util::KeyedRng;

use crate::dataset::stations::{Station, StationConfig, Triplet};
use crate::dataset::{Dataset, Label};
use crate::inference::model_file::DriftRanker;
use crate::inference::network::{HeadKind, Ranker, COLUMNS, ROWS};
use crate::inference::offset_ranker::OffsetRanker;
use crate::inference::range_image::RangeImage;
use crate::training::loss::{
    order_credit, ordered, pair_loss, pair_loss_value, triplet_loss, triplet_loss_value, BETA, CENTRING,
};

/// Which loss training minimises.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LossKind {
    /// The paper's eq. 1 over triplets.
    Paper,
    /// The pairwise ranking loss with soft targets over every pair of a
    /// station, and the centring term.
    #[default]
    Ranking,
}

impl std::str::FromStr for LossKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "paper" => Ok(LossKind::Paper),
            "ranking" => Ok(LossKind::Ranking),
            _ => Err(format!("`{s}`: the losses are `ranking` and `paper`")),
        }
    }
}

/// Training settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainConfig {
    /// Epochs to train.
    pub epochs: usize,
    /// Adam's learning rate.
    pub learning_rate: f64,
    /// Items (triplets or pairs, as the loss takes) per batch; whole
    /// stations are kept together.
    pub batch_items: usize,
    /// Seed of the split, the initialisation and the batch order.
    pub seed: u64,
    /// The loss.
    pub loss: LossKind,
    /// The network's head.
    pub head: HeadKind,
    /// The label the offsets are ordered by.
    pub label: Label,
    /// The margin beta of the paper's loss (eq. 1).
    pub beta: f64,
    /// The weight of the ranking loss's centring term, on the mean of z^2
    /// over a batch's images: the ranking is unchanged by a shift of every
    /// z, and a logistic loss on pairs it orders right would push the
    /// scores apart without bound; this keeps them near 0.
    pub centring: f64,
    /// Smallest drift difference between neighbours of a triplet (m).
    pub min_gap_m: f64,
    /// Share of the scenes held out for validation.
    pub validation_share: f64,
    /// Mirror augmentation: each epoch, each training station is seen
    /// mirrored (columns c -> 1799 - c) with probability 1/2. The mirror
    /// is what the ego would see in the mirrored scene at the negated
    /// offset, whose drift is the same: the labels and their order hold.
    pub mirror: bool,
    /// Train on the images of the seeds below this only; the labels are
    /// still the means over every seed. A station's seeds see the same
    /// place with other noise, so more seeds sharpen the labels far more
    /// than the images: this keeps the training's cost while the labels
    /// grow. `None`: every seed's images.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image_seeds: Option<u64>,
}

impl Default for TrainConfig {
    fn default() -> Self {
        Self {
            epochs: 8,
            learning_rate: 1e-3,
            batch_items: 32,
            seed: 0,
            loss: LossKind::default(),
            head: HeadKind::default(),
            label: Label::default(),
            beta: BETA,
            centring: CENTRING,
            min_gap_m: 0.005,
            validation_share: 0.2,
            mirror: true,
            image_seeds: None,
        }
    }
}

impl TrainConfig {
    /// How the stations' items are made.
    pub fn stations(&self) -> StationConfig {
        StationConfig { label: self.label, min_gap_m: self.min_gap_m, image_seeds: self.image_seeds }
    }
}

/// Loss and ordering accuracy on a set of stations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Mean of the trained loss's term per item: eq. 1 per triplet, or the
    /// pair loss per pair (without the centring term).
    pub loss: f64,
    /// Share of triplets ordered right (z_p > z_a > z_n; chance 1/6).
    pub accuracy: f64,
    /// Triplets evaluated.
    pub triplets: usize,
    /// Share of pairs whose labels differ that are ordered right (a tie of
    /// z counts a half; chance 1/2).
    pub pair_accuracy: f64,
    /// Pairs evaluated.
    pub pairs: usize,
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
    /// Training throughput (items/s).
    pub items_per_s: f64,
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

/// The images the stations' items use under `loss`, each once, in index order.
pub(crate) fn images_of<'a>(stations: impl IntoIterator<Item = &'a Station>, loss: LossKind) -> Vec<usize> {
    let mut images: Vec<usize> = Vec::new();
    for st in stations {
        match loss {
            LossKind::Paper => images.extend(st.triplets.iter().flat_map(|t| [t.anchor, t.positive, t.negative])),
            LossKind::Ranking => images.extend(st.pairs.iter().flat_map(|p| [p.less, p.more])),
        }
    }
    images.sort_unstable();
    images.dedup();
    images
}

/// The items a station gives training under `config`: the offset head's
/// are the station's images, the others' its triplets or pairs.
fn items(station: &Station, config: &TrainConfig) -> usize {
    if config.head == HeadKind::Offsets {
        return offsets::items(station);
    }
    match config.loss {
        LossKind::Paper => station.triplets.len(),
        LossKind::Ranking => station.pairs.len(),
    }
}

/// The rank z of each image of `data` the stations use (0 for the
/// others), in batches of 32.
pub fn ranks(ranker: &DriftRanker, data: &Dataset, stations: &[Station]) -> Vec<f64> {
    let mut z = vec![0.0f64; data.len()];
    // Pairs cover every image of a station, triplets a subset.
    for chunk in images_of(stations, LossKind::Ranking).chunks(32) {
        let pixels: Vec<Vec<f32>> = chunk.iter().map(|&i| data.image(i)).collect();
        let refs: Vec<&[f32]> = pixels.iter().map(|p| p.as_slice()).collect();
        for (&i, r) in chunk.iter().zip(ranker.rank(&refs)) {
            z[i] = r as f64;
        }
    }
    z
}

/// The ranker's loss and accuracy on `stations`.
pub fn evaluate(ranker: &DriftRanker, data: &Dataset, stations: &[Station], config: &TrainConfig) -> Evaluation {
    score(&ranks(ranker, data, stations), stations, config)
}

/// Loss (of `config`'s kind) and accuracies of `stations` under the ranks
/// `z` (indexed by image).
pub fn score(z: &[f64], stations: &[Station], config: &TrainConfig) -> Evaluation {
    let mean = |sum: f64, n: usize| if n == 0 { 0.0 } else { sum / n as f64 };
    let (mut triplet_loss, mut right, mut triplets) = (0.0, 0usize, 0usize);
    for t in stations.iter().flat_map(|s| &s.triplets) {
        let (za, zp, zn) = (z[t.anchor], z[t.positive], z[t.negative]);
        triplet_loss += triplet_loss_value(za, zp, zn, config.beta);
        right += ordered(za, zp, zn) as usize;
        triplets += 1;
    }
    let (mut pair_loss, mut pairs_right, mut ordered_pairs, mut pairs) = (0.0, 0.0, 0usize, 0usize);
    for p in stations.iter().flat_map(|s| &s.pairs) {
        let (zl, zm) = (z[p.less], z[p.more]);
        pair_loss += pair_loss_value(zl, zm, p.target);
        pairs += 1;
        if p.target > 0.5 {
            ordered_pairs += 1;
            pairs_right += order_credit(zl, zm);
        }
    }
    Evaluation {
        loss: match config.loss {
            LossKind::Paper => mean(triplet_loss, triplets),
            LossKind::Ranking => mean(pair_loss, pairs),
        },
        accuracy: mean(right as f64, triplets),
        triplets,
        pair_accuracy: mean(pairs_right, ordered_pairs),
        pairs,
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

/// Trains a ranker. Without validation stations, the training ones stand in.
pub fn train(
    data: &Dataset,
    train_stations: &[Station],
    validation_stations: &[Station],
    config: &TrainConfig,
    on_epoch: &mut dyn FnMut(&EpochReport),
) -> Trained {
    let device = Device::flex().autodiff();
    let mut model = Ranker::seeded(config.head, config.seed, &device);
    let mut optimizer: ModuleOptimizer = AdamConfig::new().init();
    let checked = if validation_stations.is_empty() { train_stations } else { validation_stations };
    let candidates = offsets::candidates_of(data);
    let mut best: Option<(Ranker, Evaluation, usize)> = None;
    let mut reports = Vec::new();
    for epoch in 1..=config.epochs {
        let start = Instant::now();
        let mut order: Vec<usize> = (0..train_stations.len()).collect();
        KeyedRng::new(&[config.seed, epoch as u64]).shuffle(&mut order);
        let (mut loss_sum, mut seen) = (0.0, 0usize);
        let mut batch: Vec<(&Station, bool)> = Vec::new();
        let mut batch_items = 0;
        let mut coin = KeyedRng::new(&[config.seed, epoch as u64, 0x3122]);
        for (k, &st) in order.iter().enumerate() {
            let station = &train_stations[st];
            let mirrored = config.mirror && coin.uniform() < 0.5;
            if items(station, config) > 0 {
                batch.push((station, mirrored));
                batch_items += items(station, config);
            }
            if batch_items == 0 || (batch_items < config.batch_items && k + 1 < order.len()) {
                continue;
            }
            let (next, loss) = step(model, &mut optimizer, data, &candidates, &batch, config, &device);
            model = next;
            loss_sum += loss * batch_items as f64;
            seen += batch_items;
            batch.clear();
            batch_items = 0;
        }
        let seconds = start.elapsed().as_secs_f64();
        let validation = match config.head {
            HeadKind::Offsets => offsets::evaluate(&OffsetRanker::new(&model), data, checked),
            _ => evaluate(&DriftRanker::new(&model), data, checked, config),
        };
        let report = EpochReport {
            epoch,
            train_loss: loss_sum / seen.max(1) as f64,
            validation,
            items_per_s: seen as f64 / seconds.max(1e-9),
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

/// One Adam step on a batch of stations, each mirrored or not; returns the
/// model and the batch's mean loss.
fn step(
    model: Ranker,
    optimizer: &mut ModuleOptimizer,
    data: &Dataset,
    candidates: &[Option<usize>],
    batch: &[(&Station, bool)],
    config: &TrainConfig,
    device: &Device,
) -> (Ranker, f64) {
    if config.head == HeadKind::Offsets {
        let loss = offsets::batch_loss(&model, data, candidates, batch, config, device);
        return apply(model, optimizer, loss, config);
    }
    // Each image once per orientation: key 2 i + mirrored.
    let mut keys: Vec<usize> = Vec::new();
    for &(station, mirrored) in batch {
        keys.extend(images_of([station], config.loss).into_iter().map(|i| 2 * i + mirrored as usize));
    }
    keys.sort_unstable();
    keys.dedup();
    let mut pixels = Vec::with_capacity(keys.len() * ROWS * COLUMNS);
    for &key in &keys {
        let image = data.image(key / 2);
        pixels.extend(if key % 2 == 1 { RangeImage::mirrored(&image, COLUMNS) } else { image });
    }
    let x = Tensor::<4>::from_data(TensorData::new(pixels, [keys.len(), 1, ROWS, COLUMNS]), device);
    let z = model.forward(x);
    // Each item with the orientation of its station.
    let slot = |i: usize, m: bool| keys.binary_search(&(2 * i + m as usize)).expect("image in batch") as i64;
    let pick = |idx: Vec<i64>| {
        let n = idx.len();
        z.clone().select(0, Tensor::<1, Int>::from_data(TensorData::new(idx, [n]), device))
    };
    let loss = match config.loss {
        LossKind::Paper => {
            let triplets: Vec<_> = batch.iter().flat_map(|&(s, m)| s.triplets.iter().map(move |t| (t, m))).collect();
            let of = |f: &dyn Fn(&Triplet) -> usize| pick(triplets.iter().map(|&(t, m)| slot(f(t), m)).collect());
            let (za, zp, zn) = (of(&|t| t.anchor), of(&|t| t.positive), of(&|t| t.negative));
            triplet_loss(za, zp, zn, config.beta).mean()
        }
        LossKind::Ranking => {
            let pairs: Vec<_> = batch.iter().flat_map(|&(s, m)| s.pairs.iter().map(move |p| (p, m))).collect();
            let target: Vec<f32> = pairs.iter().map(|(p, _)| p.target as f32).collect();
            let target = Tensor::<1>::from_data(TensorData::new(target, [pairs.len()]), device);
            let zl = pick(pairs.iter().map(|&(p, m)| slot(p.less, m)).collect());
            let zm = pick(pairs.iter().map(|&(p, m)| slot(p.more, m)).collect());
            let centring = z.clone().powi_scalar(2).mean().mul_scalar(config.centring);
            pair_loss(zl, zm, target).mean() + centring
        }
    };
    apply(model, optimizer, loss, config)
}

/// Adam's step on `loss`; the model after it and the loss's value.
fn apply(model: Ranker, optimizer: &mut ModuleOptimizer, loss: Tensor<1>, config: &TrainConfig) -> (Ranker, f64) {
    let value: f32 = loss.clone().into_scalar::<f32>();
    let grads = GradientsParams::from_grads(loss.backward(), &model);
    (optimizer.step(config.learning_rate, model, grads), value as f64)
}
