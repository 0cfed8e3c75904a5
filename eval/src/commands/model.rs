//! `drbench train` and what the ranker is judged by: triplet accuracy per
//! scene on held-out data, which classes its features land on, and the
//! deletion test of those features.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use ranker::dataset::Dataset;
use ranker::evaluation::by_place::{versus, Ranks, Versus};
use ranker::evaluation::ceiling::{split_half, Accuracy};
use ranker::evaluation::choice::{choices, ChoiceReport};
use ranker::evaluation::deletion::{deletion, Deletion};
use ranker::inference::features::vehicle_pixels;
use ranker::inference::ground::heights_above_ground;
use ranker::inference::network::R_MAX;
use ranker::training::{offsets, ranks, score, split_by_scene, EpochReport, Evaluation, TrainConfig};
use ranker::{
    select, train, DriftRanker, Explained, HeadKind, OffsetRanker, PixelFacts, RangeImage, Selection, SelectionConfig,
    Station, Trained,
};
use serde::{Deserialize, Serialize};

pub use crate::measure::feature_classes::ClassShare;
use crate::measure::feature_classes::FeatureClasses;
use util::write_atomic;

/// The ranker's accuracy on one scene.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SceneAccuracy {
    /// The scene.
    pub scene: String,
    /// Triplets evaluated.
    pub triplets: usize,
    /// Share of triplets ordered right.
    pub accuracy: f64,
    /// Pairs evaluated.
    pub pairs: usize,
    /// Share of pairs (whose labels differ) ordered right.
    pub pair_accuracy: f64,
    /// The scene's ceiling: how often two halves of its seeds order its
    /// pairs and triplets alike by the label trained on (every pair and
    /// triplet, where the accuracy counts those the labels tell apart).
    #[serde(default)]
    pub ceiling: Option<Accuracy>,
    /// The model against its rivals on the scene's every pair and triplet
    /// (`RankerReport::versus`).
    #[serde(default)]
    pub versus: Option<Versus>,
}

/// How a model does on one dataset.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RankerReport {
    /// The dataset's directory.
    pub dataset: String,
    /// The dataset's FNV-1a hash.
    pub dataset_hash: String,
    /// Loss and accuracies over all stations.
    pub overall: Evaluation,
    /// The ceiling over all its scenes (see `SceneAccuracy::ceiling`).
    #[serde(default)]
    pub ceiling: Option<Accuracy>,
    /// Accuracy per scene.
    pub scenes: Vec<SceneAccuracy>,
    /// Where the features fall, by class.
    pub classes: Vec<ClassShare>,
    /// The deletion test of the features.
    pub deletion: DeletionSummary,
    /// The model against the trivial rules and any other models on the
    /// same items (every pair and triplet of each station), with intervals
    /// over stretches of road as long as the label's horizon.
    #[serde(default)]
    pub versus: Option<Versus>,
}

/// What the judged model is scored against, besides the trivial rules.
pub enum RivalRanks<'a> {
    /// Another model, ranking the same images.
    Model(&'a DriftRanker),
    /// Ranks given per image of the dataset, in manifest order (higher,
    /// predicted to drift less), e.g. a script's predictions (`read_ranks`).
    Given(Vec<f64>),
}

/// The ranks of a file of one number per line, one line per image of a
/// dataset of `images` images in manifest order (higher, predicted to
/// drift less); a wrong count or a number that is not finite is an error
/// naming the file and the line.
pub fn read_ranks(path: &Path, images: usize) -> Result<Vec<f64>> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read the ranks", path.display()))?;
    let z = text
        .lines()
        .enumerate()
        .map(|(n, line)| match line.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => bail!("{}: line {}: `{}` is not a finite rank", path.display(), n + 1, line.trim()),
        })
        .collect::<Result<Vec<f64>>>()?;
    if z.len() != images {
        bail!(
            "{}: {} ranks for a dataset of {images} images (one line per image, in manifest order)",
            path.display(),
            z.len()
        );
    }
    Ok(z)
}

/// Writes `ranker`'s rank of every image of `data` to `path`, one per line in
/// manifest order: the format `read_ranks` reads.
pub fn write_ranks(ranker: &DriftRanker, data: &Dataset, path: &Path) -> Result<()> {
    let mut text = String::with_capacity(data.len() * 12);
    let indices: Vec<usize> = (0..data.len()).collect();
    for chunk in indices.chunks(32) {
        let pixels: Vec<Vec<f32>> = chunk.iter().map(|&i| data.image(i)).collect();
        let refs: Vec<&[f32]> = pixels.iter().map(|p| p.as_slice()).collect();
        for z in ranker.rank(&refs) {
            text.push_str(&format!("{z}\n"));
        }
    }
    write_atomic(path, text.as_bytes())?;
    Ok(())
}

/// Judges `ranker` on the scenes of `data` given (all if empty), against
/// the trivial rules and the `rivals` (named) on the same items; `hash` is
/// the dataset's.
pub fn judge(
    ranker: &DriftRanker,
    rivals: &[(String, RivalRanks)],
    data: &Dataset,
    dir: &Path,
    hash: &str,
    scenes: &[String],
    config: &TrainConfig,
) -> Result<RankerReport> {
    let scenes = if scenes.is_empty() { data.scenes() } else { scenes.to_vec() };
    let stations = data.stations(&scenes, &config.stations()).with_context(|| dir.display().to_string())?;
    // Every image ranked once; each scene scored from the same ranks.
    let z = ranks(ranker, data, &stations);
    let overall = score(&z, &stations, config);
    let label = config.stations().label;
    let ceiling_of =
        |keep: &dyn Fn(&str) -> bool| Some(split_half(data.manifest.samples.iter().filter(|s| keep(&s.scene)), label));
    // Every image the stations rank, by sample index; stretches as long as the label's horizon.
    let images: BTreeSet<usize> = stations.iter().flat_map(|s| &s.pairs).flat_map(|p| [p.less, p.more]).collect();
    let ranked = |z: &[f64], scene: Option<&str>| -> Ranks {
        let keep = |i: &usize| scene.is_none_or(|s| data.manifest.samples[*i].scene == s);
        images.iter().filter(|i| keep(i)).map(|&i| (i, z[i])).collect()
    };
    let rival_z: Vec<(String, Vec<f64>)> = rivals
        .iter()
        .map(|(n, r)| match r {
            RivalRanks::Model(m) => (n.clone(), ranks(m, data, &stations)),
            RivalRanks::Given(z) => (n.clone(), z.clone()),
        })
        .collect();
    let versus_of = |scene: Option<&str>| {
        let others: Vec<(String, Ranks)> = rival_z.iter().map(|(n, z)| (n.clone(), ranked(z, scene))).collect();
        let block = (data.manifest.horizon_m / data.manifest.station_spacing_m).ceil().max(1.0) as u32;
        versus(&data.manifest.samples, &ranked(&z, scene), &others, label, block)
    };
    let mut per_scene = Vec::new();
    for s in &scenes {
        let e = score(&z, &data.stations(std::slice::from_ref(s), &config.stations())?, config);
        per_scene.push(SceneAccuracy {
            scene: s.clone(),
            triplets: e.triplets,
            accuracy: e.accuracy,
            pairs: e.pairs,
            pair_accuracy: e.pair_accuracy,
            ceiling: ceiling_of(&|name| name == s),
            versus: Some(versus_of(Some(s))),
        });
    }
    let (feature_classes, deletions) = explanations(ranker, data, &scenes);
    Ok(RankerReport {
        dataset: dir.display().to_string(),
        dataset_hash: hash.to_string(),
        overall,
        ceiling: ceiling_of(&|name| scenes.iter().any(|s| s == name)),
        scenes: per_scene,
        classes: feature_classes.shares(),
        deletion: DeletionSummary::of(&deletions),
        versus: Some(versus_of(None)),
    })
}

/// What the explanation picks on the images of `scenes`: the classes of
/// its feature pixels, and the deletion test once per station and offset
/// (the seeds' images differ only by noise).
fn explanations(ranker: &DriftRanker, data: &Dataset, scenes: &[String]) -> (FeatureClasses, Vec<Deletion>) {
    let mut feature_classes = FeatureClasses::default();
    let mut deletions = Vec::new();
    let first_seed = data.first_seed();
    for i in (0..data.len()).filter(|&i| scenes.contains(&data.manifest.samples[i].scene)) {
        let classes = data.classes(i);
        let (image, _, chosen) = features_of(ranker, data, i);
        let sample = &data.manifest.samples[i];
        feature_classes.add(&sample.scene, sample.station, chosen.pixels.iter().map(|&p| classes[p]), classes);
        if sample.seed == first_seed && !chosen.pixels.is_empty() {
            deletions.push(deletion(ranker, &image, data.manifest.columns, &chosen, &[i as u64, 0xde1]));
        }
    }
    (feature_classes, deletions)
}

/// Image `i` of `data` (the network's input), its explanation, and the
/// feature pixels drbench's selection takes from it (with no side before).
pub fn features_of(ranker: &DriftRanker, data: &Dataset, i: usize) -> (Vec<f32>, Explained, Selection) {
    let image = data.image(i);
    let explained = ranker.explain(&image);
    let heights = heights_above_ground(&RangeImage::vlp16_from_normalized(&image, R_MAX));
    let classes = data.classes(i);
    // The dataset keeps no poses, so the traffic mask is the class's, as `ours`'s.
    let traffic = vehicle_pixels(classes);
    let facts = PixelFacts { columns: data.manifest.columns, classes, heights: &heights, traffic: &traffic };
    let chosen = select(&explained.map, facts, &SelectionConfig::default(), None);
    (image, explained, chosen)
}

/// The deletion test (`ranker::evaluation::deletion`) over a dataset's images:
/// mean changes of the rank z.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct DeletionSummary {
    /// Images tested (seed 0 of each station and offset, with features).
    pub images: usize,
    /// Mean change of z with the chosen pixels removed.
    pub chosen: f64,
    /// Mean change with as many random candidates of the same side removed.
    pub random: f64,
    /// Share of images whose z falls more without the chosen pixels than
    /// without the random ones.
    pub chosen_below_random: f64,
    /// Mean change with the chosen half removed.
    pub chosen_half: f64,
    /// Mean change with the other half removed.
    pub other_half: f64,
}

impl DeletionSummary {
    fn of(tests: &[Deletion]) -> Self {
        let n = tests.len().max(1) as f64;
        let mean = |f: fn(&Deletion) -> f32| tests.iter().map(|d| f(d) as f64).sum::<f64>() / n;
        DeletionSummary {
            images: tests.len(),
            chosen: mean(|d| d.chosen),
            random: mean(|d| d.random),
            chosen_below_random: tests.iter().filter(|d| d.chosen < d.random).count() as f64 / n,
            chosen_half: mean(|d| d.chosen_half),
            other_half: mean(|d| d.other_half),
        }
    }
}

/// The model's provenance, written beside it as `<model>.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Provenance {
    /// The drbench version that trained it.
    pub drbench_version: String,
    /// The command that trained it.
    pub command: String,
    /// The training dataset's directory.
    pub dataset: String,
    /// The training dataset's FNV-1a hash.
    pub dataset_hash: String,
    /// The command that made the training dataset (its manifest's), which
    /// names the scene files; a generated scene's first line names the
    /// command that wrote it.
    #[serde(default)]
    pub dataset_command: String,
    /// The training settings.
    pub config: TrainConfig,
    /// Scenes trained on.
    pub train_scenes: Vec<String>,
    /// Scenes held out for validation.
    pub validation_scenes: Vec<String>,
    /// Training triplets.
    pub train_triplets: usize,
    /// Validation triplets.
    pub validation_triplets: usize,
    /// Training pairs.
    pub train_pairs: usize,
    /// Validation pairs.
    pub validation_pairs: usize,
    /// Every epoch's figures.
    pub epochs: Vec<EpochReport>,
    /// The epoch whose model was kept.
    pub best_epoch: usize,
    /// How the kept model does on the validation scenes (a drift ranker's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validation: Option<RankerReport>,
    /// Scenes of their own, never trained on (the benchmark's, for the default model).
    pub test: Option<RankerReport>,
    /// An offset ranker's choices on the validation scenes, and on the test
    /// set's (`ranker::evaluation::choice`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub choices: Option<OffsetChoices>,
}

/// An offset ranker's accuracy and choices on its validation scenes and on
/// a test set.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct OffsetChoices {
    /// On the validation scenes: each image's outputs against its station's
    /// pairs and triplets.
    pub validation: Evaluation,
    /// The drift at the chosen candidates on the validation scenes.
    pub validation_choices: ChoiceReport,
    /// The same on the test set, if one was given.
    pub test: Option<(Evaluation, ChoiceReport)>,
}

/// Where the provenance of `model` is written: beside it, `.json`.
pub fn provenance_path(model: &Path) -> PathBuf {
    model.with_extension("json")
}

/// What `drbench train` trains.
pub struct TrainOptions {
    /// The training dataset's directory.
    pub dataset: PathBuf,
    /// Where the model goes.
    pub out: PathBuf,
    /// A dataset of scenes never trained on, to report on.
    pub test: Option<PathBuf>,
    /// The training settings.
    pub config: TrainConfig,
    /// The command line, for the provenance.
    pub command: String,
}

/// An offset ranker on each group of scenes of `data` (in `dir`): each
/// image's outputs against its station's pairs and triplets, and what its
/// choices are worth. Every image is scored once, whatever groups it is in.
pub fn judge_offsets(
    ranker: &OffsetRanker,
    data: &Dataset,
    dir: &Path,
    groups: &[&[String]],
    config: &TrainConfig,
) -> Result<Vec<(Evaluation, ChoiceReport)>> {
    let stations =
        |scenes: &[String]| data.stations(scenes, &config.stations()).with_context(|| dir.display().to_string());
    let every: Vec<String> =
        groups.iter().flat_map(|g| g.iter().cloned()).collect::<BTreeSet<_>>().into_iter().collect();
    let z = offsets::scores(ranker, data, &stations(&every)?);
    let candidates = offsets::candidates_of(data);
    groups
        .iter()
        .map(|group| {
            let in_group: Vec<_> =
                z.iter().zip(&data.manifest.samples).map(|(z, s)| z.filter(|_| group.contains(&s.scene))).collect();
            Ok((offsets::score(&in_group, &candidates, &stations(group)?), choices(data, &in_group, config.label)))
        })
        .collect()
}

/// Trains, keeps the best epoch's model, and writes it with its provenance.
pub fn run_training(opts: &TrainOptions, on_epoch: &mut dyn FnMut(&EpochReport)) -> Result<Provenance> {
    let data = Dataset::load(&opts.dataset)?;
    let test = opts.test.as_ref().map(|d| Dataset::load(d).map(|t| (d, t))).transpose()?;
    let c = &opts.config;
    if c.epochs == 0 || c.batch_items == 0 || !(c.learning_rate.is_finite() && c.learning_rate > 0.0) {
        bail!("--epochs and the batch must be at least 1 and the learning rate positive");
    }
    let (train_scenes, validation_scenes) = split_by_scene(&data.scenes(), c.seed, c.validation_share);
    let of =
        |scenes: &[String]| data.stations(scenes, &c.stations()).with_context(|| opts.dataset.display().to_string());
    if c.head == HeadKind::Offsets {
        let candidates = &ranker::OFFSET_CANDIDATES_M;
        if let Some(s) =
            data.manifest.samples.iter().find(|s| ranker::inference::offset_head::candidate_index(s.offset_m).is_none())
        {
            bail!(
                "{}: the offset head learns the offsets {candidates:?}; this dataset has images at {} m (make it with the default --offsets)",
                opts.dataset.display(),
                s.offset_m
            );
        }
    }
    let (train_st, val_st) = (of(&train_scenes)?, of(&validation_scenes)?);
    let triplets = |s: &[Station]| s.iter().map(|s| s.triplets.len()).sum::<usize>();
    let pairs = |s: &[Station]| s.iter().map(|s| s.pairs.len()).sum::<usize>();
    let usable = match c.loss {
        ranker::training::LossKind::Paper => triplets(&train_st),
        ranker::training::LossKind::Ranking => pairs(&train_st),
    };
    if usable == 0 {
        bail!(
            "{}: nothing to train on (no {:?} item) in the training scenes {:?}",
            opts.dataset.display(),
            c.loss,
            train_scenes
        );
    }
    let Trained { model, best_epoch, epochs } = train(&data, &train_st, &val_st, c, on_epoch);
    if let Some(dir) = opts.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    DriftRanker::save(&model, &opts.out)?;
    let dataset_hash = data.hash();
    // The test set is judged on every seed's images.
    let every_image = TrainConfig { image_seeds: None, ..c.clone() };
    let (validation, test, choices) = if c.head == HeadKind::Offsets {
        let ranker = OffsetRanker::load(&opts.out)?;
        let (validation, validation_choices) =
            judge_offsets(&ranker, &data, &opts.dataset, &[&validation_scenes], c)?.remove(0);
        let test = test
            .map(|(dir, t)| {
                Ok::<_, anyhow::Error>(judge_offsets(&ranker, &t, dir, &[&t.scenes()], &every_image)?.remove(0))
            })
            .transpose()?;
        (None, None, Some(OffsetChoices { validation, validation_choices, test }))
    } else {
        let ranker = DriftRanker::load(&opts.out)?;
        let validation = judge(&ranker, &[], &data, &opts.dataset, &dataset_hash, &validation_scenes, c)?;
        let test = test.map(|(dir, t)| judge(&ranker, &[], &t, dir, &t.hash(), &[], &every_image)).transpose()?;
        (Some(validation), test, None)
    };
    let provenance = Provenance {
        drbench_version: env!("CARGO_PKG_VERSION").to_string(),
        command: opts.command.clone(),
        dataset: opts.dataset.display().to_string(),
        dataset_hash,
        dataset_command: data.manifest.command.clone(),
        config: c.clone(),
        train_triplets: triplets(&train_st),
        validation_triplets: triplets(&val_st),
        train_pairs: pairs(&train_st),
        validation_pairs: pairs(&val_st),
        train_scenes,
        validation_scenes,
        epochs,
        best_epoch,
        validation,
        test,
        choices,
    };
    write_atomic(&provenance_path(&opts.out), serde_json::to_string_pretty(&provenance)?.as_bytes())?;
    Ok(provenance)
}

/// `drbench explain`: for each scene of a dataset, the picture of its
/// middle station (offset closest to 0, seed 0) with the model's GradCAM.
pub fn explain_pictures(ranker: &DriftRanker, data: &Dataset, out: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let (rows, columns) = (data.manifest.rows, data.manifest.columns);
    let map_name = match ranker.head_kind() {
        HeadKind::Dense => "GradCAM map",
        HeadKind::Sectors => "each pixel's share of the rank (the sector head's exact map)",
        HeadKind::Offsets => "GradCAM map of the best candidate's score",
    };
    let mut written = Vec::new();
    let first_seed = data.first_seed();
    for scene in data.scenes() {
        let of_scene: Vec<usize> = (0..data.len())
            .filter(|&i| data.manifest.samples[i].scene == scene && data.manifest.samples[i].seed == first_seed)
            .collect();
        let max_station = of_scene.iter().map(|&i| data.manifest.samples[i].station).max().unwrap_or(0);
        let Some(&i) = of_scene.iter().min_by(|&&a, &&b| {
            let key = |i: usize| {
                let s = &data.manifest.samples[i];
                (s.station.abs_diff(max_station / 2), (s.offset_m.abs() * 1000.0) as i64)
            };
            key(a).cmp(&key(b))
        }) else {
            continue;
        };
        let classes = data.classes(i);
        let (image, explained, chosen) = features_of(ranker, data, i);
        let s = &data.manifest.samples[i];
        let title = format!(
            "{scene}: s = {:.0} m, offset {:+.1} m, rank z = {:.3}, drift over the next {} m {:.3} m; features on the {}",
            s.s_m,
            s.offset_m,
            explained.rank,
            data.manifest.horizon_m,
            s.drift_m,
            if chosen.left { "left" } else { "right" }
        );
        let path = out.join(format!("gradcam_{scene}.png"));
        let map = (map_name, explained.map.as_slice());
        crate::io::plots::gradcam_picture(&path, &title, &image, map, classes, &chosen.pixels, (rows, columns))?;
        written.push(path);
    }
    Ok(written)
}
