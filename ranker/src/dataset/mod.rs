//! The ranker's dataset on disk: `manifest.json` (one `Sample` per image:
//! scene, lateral offset, station s, drift over the stretch ahead, seed) and
//! `images.bin`, the images in manifest order as little-endian u16 of the
//! network input (eq. 3 value x 65535): 57.6 kB an image; and `classes.bin`,
//! the class each pixel saw (one byte, `sim::Class`), for the analysis of
//! what GradCAM lights up (never an input of the network).

pub mod shard;
pub mod stations;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sim::Class;
use util::{fnv1a, fnv1a_continue};

use crate::inference::network::{COLUMNS, ROWS};

/// The format tag in every manifest.
pub const FORMAT: &str = "drbench-ranker-dataset/1";
/// File of the manifest in a dataset's directory.
pub const MANIFEST: &str = "manifest.json";
/// File of the images: u16 per pixel.
pub const IMAGES: &str = "images.bin";
/// File of the classes each pixel saw.
pub const CLASSES: &str = "classes.bin";
const PIXELS: usize = ROWS * COLUMNS;

/// One image's provenance and label.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// The scene it was taken in.
    pub scene: String,
    /// The lateral offset the ego held (m, Frenet d).
    pub offset_m: f64,
    /// The episode seed of the drive.
    pub seed: u64,
    /// Index of the station (every `station_spacing_m` from the start).
    pub station: u32,
    /// Arc length of the station (m).
    pub s_m: f64,
    /// Drift the odometry accumulated over the next `horizon_m` of road (m).
    pub drift_m: f64,
    /// The drift rate over that stretch: the ground-plane error of each
    /// frame's motion, summed, per metre of road. Absent in datasets made
    /// before it was recorded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drift_rate: Option<f64>,
    /// The odometry's error over that stretch in the ground plane (m):
    /// along the heading and to the left at the stretch's true end. Its
    /// spread over the seeds is `Label::Spread`. Absent in datasets made
    /// before it was recorded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error_xy_m: Option<[f64; 2]>,
    /// LOAM edge features (less sharp) the odometry found in the station's
    /// sweep: `ladfn`'s cue, for the ceiling's baseline. Absent in
    /// datasets made before it was recorded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edges: Option<u32>,
}

/// A dataset's `manifest.json`: how it was made and every sample.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The format tag (`FORMAT`).
    pub format: String,
    /// Image rows.
    pub rows: usize,
    /// Image columns.
    pub columns: usize,
    /// Range that maps to pixel 0 (m).
    pub r_max_m: f32,
    /// Road length over which the drift label is measured (m).
    pub horizon_m: f64,
    /// Distance between stations (m).
    pub station_spacing_m: f64,
    /// The lateral offsets driven (m).
    pub offsets_m: Vec<f64>,
    /// Images left out (one drive's station each) because the drive came
    /// near traffic within their stretch. Absent in datasets made before
    /// they were.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub near_traffic_dropped: Option<usize>,
    /// The command that made it.
    pub command: String,
    /// The part of a run this is, when made with `--shard K/N`; absent in
    /// a whole run's dataset.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<shard::Shard>,
    /// Every image's sample, in file order.
    pub samples: Vec<Sample>,
}

/// What a station's offsets are ordered by.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Label {
    #[default]
    /// The drift over the next `horizon_m` of road (m): the paper's.
    Drift,
    /// The drift rate over it (m of error per m of road).
    Rate,
    /// A Monte-Carlo localizability: how far the odometry's ground-plane
    /// error over the stretch scatters over the seeds (m), the root mean
    /// square distance of the seeds' error vectors from their mean. On a
    /// static scene the seeds re-simulate the sweeps at the same true poses
    /// with other noise, so this is the error the noise alone causes there,
    /// without the bias all seeds share. Needs two seeds or more.
    Spread,
}

impl Label {
    /// The label of one (scene, station, offset) from its samples, one per
    /// seed, with its standard error (`None` with too few seeds to tell).
    /// `None` if a sample lacks what the label is made of (a dataset made
    /// before it was recorded), or, for the spread, with one seed.
    pub fn over_seeds(self, samples: &[&Sample]) -> Option<(f64, Option<f64>)> {
        let values = |f: fn(&Sample) -> Option<f64>| samples.iter().map(|s| f(s)).collect::<Option<Vec<f64>>>();
        match self {
            Label::Drift => Some(mean_and_standard_error(&values(|s| Some(s.drift_m))?)),
            Label::Rate => Some(mean_and_standard_error(&values(|s| s.drift_rate)?)),
            Label::Spread => {
                let errors = samples.iter().map(|s| s.error_xy_m).collect::<Option<Vec<[f64; 2]>>>()?;
                let n = errors.len() as f64;
                if errors.len() < 2 {
                    return None;
                }
                let mean = [0, 1].map(|k| errors.iter().map(|e| e[k]).sum::<f64>() / n);
                let sum_sq: f64 = errors.iter().map(|e| (e[0] - mean[0]).powi(2) + (e[1] - mean[1]).powi(2)).sum();
                let spread = (sum_sq / (n - 1.0)).sqrt();
                // For Gaussian errors, sum_sq / sigma^2 is chi-squared with
                // 2 (n - 1) degrees of freedom, so the relative standard
                // error of the spread is about 1 / sqrt(4 (n - 1)).
                Some((spread, Some(spread / (4.0 * (n - 1.0)).sqrt())))
            }
        }
    }

    /// Whether `sample` holds what this label is made of.
    pub fn recorded(self, sample: &Sample) -> bool {
        match self {
            Label::Drift => true,
            Label::Rate => sample.drift_rate.is_some(),
            Label::Spread => sample.error_xy_m.is_some(),
        }
    }
}

impl std::str::FromStr for Label {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "drift" => Ok(Label::Drift),
            "rate" => Ok(Label::Rate),
            "spread" => Ok(Label::Spread),
            _ => Err(format!("`{s}`: the labels are `drift`, `rate` and `spread`")),
        }
    }
}

/// A station's mean label per offset (keyed by the offset's bits).
pub type StationLabels = BTreeMap<u64, f64>;
/// Mean label per (scene, station) and offset.
pub type Labels<'a> = BTreeMap<(&'a str, u32), StationLabels>;
/// The samples per (scene, station) and offset, in sample order.
type Groups<'a> = BTreeMap<(&'a str, u32), BTreeMap<u64, Vec<&'a Sample>>>;

/// `samples` grouped by (scene, station) and offset.
fn groups<'a>(samples: impl Iterator<Item = &'a Sample>) -> Groups<'a> {
    let mut out: Groups = BTreeMap::new();
    for s in samples {
        out.entry((s.scene.as_str(), s.station)).or_default().entry(s.offset_m.to_bits()).or_default().push(s);
    }
    out
}

/// The mean of one (scene, station, offset)'s values over the seeds, and
/// its standard error, sqrt(sample variance / n) (`None` of one value).
pub fn mean_and_standard_error(values: &[f64]) -> (f64, Option<f64>) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let variance = || values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (values.len() > 1).then(|| (variance() / n).sqrt()))
}

/// A label and its standard error per (scene, station) and offset.
pub type LabelStats<'a> = BTreeMap<(&'a str, u32), BTreeMap<u64, (f64, Option<f64>)>>;

/// `label` over the seeds of each (scene, station, offset) of `samples`
/// (`Label::over_seeds`); the ones it cannot be made for are left out.
pub fn station_labels<'a>(samples: impl Iterator<Item = &'a Sample>, label: Label) -> LabelStats<'a> {
    groups(samples)
        .into_iter()
        .map(|(k, m)| (k, m.into_iter().filter_map(|(o, g)| Some((o, label.over_seeds(&g)?))).collect()))
        .collect()
}

/// The mean over the seeds of each (scene, station, offset) of `value`,
/// over the samples it has one for.
pub fn station_means<'a>(samples: &'a [Sample], value: &dyn Fn(&Sample) -> Option<f64>) -> Labels<'a> {
    let mean = |g: Vec<&Sample>| mean_and_standard_error(&g.into_iter().filter_map(value).collect::<Vec<f64>>()).0;
    groups(samples.iter().filter(|s| value(s).is_some()))
        .into_iter()
        .map(|(k, m)| (k, m.into_iter().map(|(o, g)| (o, mean(g))).collect()))
        .collect()
}

/// Why a dataset cannot be read or written; each names the path.
#[derive(Debug, thiserror::Error)]
pub enum DatasetError {
    /// The file cannot be read or written.
    #[error("{path}: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        error: std::io::Error,
    },
    /// The file is not a dataset of this format.
    #[error("{path}: {reason}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
}

/// A ranker dataset in memory: the manifest, the images and their classes.
pub struct Dataset {
    /// How it was made, and every sample.
    pub manifest: Manifest,
    images: Vec<u16>,
    classes: Vec<Class>,
}

impl Manifest {
    /// The manifest of the dataset in `dir`, checked, without its images
    /// (what `drbench dataset-stats` needs).
    pub fn load(dir: &Path) -> Result<Manifest, DatasetError> {
        Self::load_hashed(dir).map(|(manifest, _)| manifest)
    }

    /// `load`, and the FNV-1a of the file's bytes (a reference's
    /// fingerprint), from one read.
    pub fn load_hashed(dir: &Path) -> Result<(Manifest, u64), DatasetError> {
        let path = dir.join(MANIFEST);
        let invalid = |reason: String| DatasetError::Invalid { path: path.clone(), reason };
        let text = std::fs::read(&path).map_err(|error| DatasetError::Io { path: path.clone(), error })?;
        let manifest: Manifest = serde_json::from_slice(&text).map_err(|e| invalid(e.to_string()))?;
        if manifest.format != FORMAT {
            return Err(invalid(format!("format is {:?}, this drbench reads {FORMAT:?}", manifest.format)));
        }
        if (manifest.rows, manifest.columns) != (ROWS, COLUMNS) {
            return Err(invalid(format!(
                "images are {}x{}, the ranker takes {ROWS}x{COLUMNS}",
                manifest.rows, manifest.columns
            )));
        }
        if let Some((i, s)) = manifest.samples.iter().enumerate().find(|(_, s)| !s.drift_m.is_finite()) {
            return Err(invalid(format!("samples[{i}].drift_m is {} (scene {})", s.drift_m, s.scene)));
        }
        let bad_rate = |s: &Sample| s.drift_rate.is_some_and(|r| !r.is_finite());
        if let Some((i, s)) = manifest.samples.iter().enumerate().find(|(_, s)| bad_rate(s)) {
            return Err(invalid(format!("samples[{i}].drift_rate is {:?} (scene {})", s.drift_rate, s.scene)));
        }
        Ok((manifest, fnv1a(&text)))
    }
}

impl Dataset {
    /// An empty dataset with `manifest`'s settings (its samples are replaced).
    pub fn new(manifest: Manifest) -> Self {
        Self { manifest, images: Vec::new(), classes: Vec::new() }
    }

    /// Adds one image (eq. 3 values, 16 x 1800) with its sample and the
    /// class of each pixel.
    pub fn push(&mut self, sample: Sample, image: &[f32], classes: &[Class]) {
        assert_eq!(image.len(), PIXELS);
        assert_eq!(classes.len(), PIXELS);
        self.classes.extend_from_slice(classes);
        self.manifest.samples.push(sample);
        self.images.extend(image.iter().map(|v| (v.clamp(0.0, 1.0) * 65535.0).round() as u16));
    }

    /// Adds every image of `other`, with its sample and classes, as stored
    /// (no second rounding).
    pub fn append(&mut self, other: Dataset) {
        self.manifest.samples.extend(other.manifest.samples);
        self.images.extend(other.images);
        self.classes.extend(other.classes);
    }

    /// One dataset of the images of `parts`, in order, each part with the
    /// directory it was read from (for the errors). Their settings (range,
    /// horizon, station spacing, offsets) must agree, and no scene may be in
    /// two parts: a scene's name does not tell whether two parts drove the
    /// same scene file; but the shards of one run (`shard`) are put back in
    /// the run's order, whatever scenes they share. The manifest's command
    /// is `command`, followed by each part's own, so the merged data keeps
    /// how every part was made.
    pub fn merge(parts: Vec<(PathBuf, Dataset)>, command: &str) -> Result<Dataset, DatasetError> {
        let Some((first_dir, first)) = parts.first() else {
            return Err(DatasetError::Invalid { path: PathBuf::new(), reason: "no datasets to merge".into() });
        };
        let settings = |m: &Manifest| {
            [
                ("r_max_m", m.r_max_m.to_string()),
                ("horizon_m", m.horizon_m.to_string()),
                ("station_spacing_m", m.station_spacing_m.to_string()),
                ("offsets_m", format!("{:?}", m.offsets_m)),
            ]
        };
        let expected = settings(&first.manifest);
        for (dir, part) in &parts[1..] {
            let differ = settings(&part.manifest).into_iter().zip(expected.clone()).find(|(a, b)| a != b);
            if let Some(((field, ours), (_, theirs))) = differ {
                return Err(DatasetError::Invalid {
                    path: dir.join(MANIFEST),
                    reason: format!(
                        "{field} is {ours}, {}'s is {theirs}: labels of other stretches or offsets do not rank together",
                        first_dir.display()
                    ),
                });
            }
        }
        if parts.iter().any(|p| p.1.manifest.shard.is_some()) {
            return shard::merge_shards(parts, command);
        }
        let mut parts = parts.into_iter();
        let (first_dir, first) = parts.next().expect("one part at least");
        let mut commands = vec![format!("{}: {}", first_dir.display(), first.manifest.command)];
        let mut merged = first;
        let mut seen: BTreeMap<String, PathBuf> = merged.scenes().into_iter().map(|s| (s, first_dir.clone())).collect();
        for (dir, part) in parts {
            for scene in part.scenes() {
                if let Some(other) = seen.get(&scene) {
                    return Err(DatasetError::Invalid {
                        path: dir.join(MANIFEST),
                        reason: format!("scene {scene} is in {} too", other.display()),
                    });
                }
                seen.insert(scene, dir.clone());
            }
            let dropped = merged.manifest.near_traffic_dropped.zip(part.manifest.near_traffic_dropped);
            merged.manifest.near_traffic_dropped = dropped.map(|(a, b)| a + b);
            commands.push(format!("{}: {}", dir.display(), part.manifest.command));
            merged.append(part);
        }
        merged.manifest.command = format!("{command} (merging {})", commands.join("; "));
        Ok(merged)
    }

    /// The lowest seed of its samples: the one drive per (scene, offset)
    /// that analyses of one seed take (0 unless made with `--first-seed`).
    pub fn first_seed(&self) -> u64 {
        self.manifest.samples.iter().map(|s| s.seed).min().unwrap_or(0)
    }

    /// Number of images.
    pub fn len(&self) -> usize {
        self.manifest.samples.len()
    }

    /// Whether it has no images.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Image `i` as network input.
    pub fn image(&self, i: usize) -> Vec<f32> {
        self.images[i * PIXELS..(i + 1) * PIXELS].iter().map(|&v| v as f32 / 65535.0).collect()
    }

    /// The class each pixel of image `i` saw.
    pub fn classes(&self, i: usize) -> &[Class] {
        &self.classes[i * PIXELS..(i + 1) * PIXELS]
    }

    /// Writes the directory; each file through a temporary one.
    pub fn save(&self, dir: &Path) -> Result<(), DatasetError> {
        std::fs::create_dir_all(dir).map_err(|error| DatasetError::Io { path: dir.to_path_buf(), error })?;
        let mut bytes = Vec::with_capacity(self.images.len() * 2);
        for v in &self.images {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        write_atomic(&dir.join(IMAGES), &bytes)?;
        write_atomic(&dir.join(CLASSES), &self.classes.iter().map(|c| *c as u8).collect::<Vec<u8>>())?;
        let json = serde_json::to_vec_pretty(&self.manifest).expect("a manifest serialises");
        write_atomic(&dir.join(MANIFEST), &json)
    }

    /// Loads the dataset in `dir`, checking its files agree.
    pub fn load(dir: &Path) -> Result<Self, DatasetError> {
        let invalid = |path: &Path, reason: String| DatasetError::Invalid { path: path.to_path_buf(), reason };
        let manifest = Manifest::load(dir)?;
        let ipath = dir.join(IMAGES);
        let bytes = std::fs::read(&ipath).map_err(|error| DatasetError::Io { path: ipath.clone(), error })?;
        let expected = manifest.samples.len() * PIXELS * 2;
        if bytes.len() != expected {
            return Err(invalid(
                &ipath,
                format!("{} bytes, the manifest's {} samples need {expected}", bytes.len(), manifest.samples.len()),
            ));
        }
        let images = bytes.chunks_exact(2).map(|b| u16::from_le_bytes([b[0], b[1]])).collect();
        let cpath = dir.join(CLASSES);
        let bytes = std::fs::read(&cpath).map_err(|error| DatasetError::Io { path: cpath.clone(), error })?;
        if bytes.len() != manifest.samples.len() * PIXELS {
            return Err(invalid(
                &cpath,
                format!("{} bytes, the manifest's samples need {}", bytes.len(), expected / 2),
            ));
        }
        let classes = bytes
            .iter()
            .map(|&b| Class::ALL.get(b as usize).copied())
            .collect::<Option<Vec<Class>>>()
            .ok_or_else(|| invalid(&cpath, "a byte is not a class of sim::Class".into()))?;
        Ok(Self { manifest, images, classes })
    }

    /// FNV-1a (64 bit) of the manifest, the images and the classes: the
    /// dataset's identity in a model's provenance. The manifest's command is
    /// left out, so the same data made from scene files at other paths (a
    /// clone elsewhere) has the same hash.
    pub fn hash(&self) -> String {
        let manifest = Manifest { command: String::new(), ..self.manifest.clone() };
        let manifest = serde_json::to_vec(&manifest).expect("a manifest serialises");
        let hash = self.images.iter().fold(fnv1a(&manifest), |h, v| fnv1a_continue(h, &v.to_le_bytes()));
        let hash = self.classes.iter().fold(hash, |h, &c| fnv1a_continue(h, &[c as u8]));
        format!("{hash:016x}")
    }

    /// The scenes, in first-seen order.
    pub fn scenes(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for s in &self.manifest.samples {
            if !out.contains(&s.scene) {
                out.push(s.scene.clone());
            }
        }
        out
    }
}

fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), DatasetError> {
    util::write_atomic(path, bytes).map_err(|e| DatasetError::Io { path: e.path, error: e.error })
}
