//! The ranker on disk: burn's burnpack file of the `Ranker`, loaded for
//! inference on the CPU. Every way a file can be wrong (missing, truncated,
//! another network's weights, NaN weights) is an error naming the file.

use std::path::{Path, PathBuf};

use burn::prelude::*;

use rayon::prelude::*;

use crate::inference::conv_stack::ConvStack;
use crate::inference::gradcam::{explain_activations, Explained};
use crate::inference::network::{HeadKind, Ranker, COLUMNS, ROWS};

/// The ranker model shipped in the repository (`models/ranker.bpk`, trained
/// by `drbench train` on `scenes/train_open/`, its provenance beside it), built
/// into the binary so that an installed `drbench` needs no file.
pub const BUILT_IN_MODEL: &[u8] = include_bytes!("../../../models/ranker.bpk");
/// How errors and outputs name the built-in model.
pub const BUILT_IN_MODEL_NAME: &str = "built-in models/ranker.bpk";

/// Why a ranker model cannot be read or written; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The file cannot be read.
    #[error("{path}: cannot read the ranker model: {error}")]
    Missing {
        /// The file.
        path: PathBuf,
        /// Why it cannot be read.
        error: std::io::Error,
    },
    /// The file is not a ranker model of this drbench.
    #[error("{path}: not a drift ranker model of this drbench ({reason})")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// The file cannot be written.
    #[error("{path}: cannot write the ranker model: {reason}")]
    Write {
        /// The file.
        path: PathBuf,
        /// Why it cannot be written.
        reason: String,
    },
}

/// A ranker ready for inference: evaluation mode (BatchNorm's running
/// statistics), on the plain CPU device.
#[derive(Clone, Debug)]
pub struct DriftRanker {
    model: Ranker,
    /// The model's conv blocks folded for inference (`conv_stack.rs`).
    stack: ConvStack,
    device: Device,
    /// FNV-1a hash of the file it was loaded from ("in-memory" if none).
    pub file_hash: String,
}

impl DriftRanker {
    /// A ranker around a trained network (with no file behind it).
    pub fn new(model: &Ranker) -> Self {
        let device = Device::flex();
        let model = model.valid().to_device(&device);
        Self { stack: ConvStack::of(&model), model, device, file_hash: "in-memory".into() }
    }

    /// A freshly initialised network with `head`: what a trained one
    /// computes, with none of its knowledge (for benchmarks and tests).
    pub fn untrained(head: HeadKind) -> Self {
        Self::new(&Ranker::new(head, &Device::flex()))
    }

    /// Loads and checks the model at `path`.
    pub fn load(path: &Path) -> Result<Self, ModelError> {
        Self::from_bytes(&read_model_file(path)?, path)
    }

    /// The model at `path`, or the one built into the binary if none.
    pub fn load_or_built_in(path: Option<&Path>) -> Result<Self, ModelError> {
        match path {
            Some(path) => Self::load(path),
            None => Self::from_bytes(BUILT_IN_MODEL, Path::new(BUILT_IN_MODEL_NAME)),
        }
    }

    /// Checks and loads a model file's bytes; `path` names it in errors.
    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Self, ModelError> {
        let loaded = network_from_bytes(bytes, path, &[HeadKind::Sectors, HeadKind::Dense])?;
        let ranker = Self { file_hash: format!("{:016x}", util::fnv1a(bytes)), ..Self::new(&loaded) };
        let z = ranker.rank(&[&vec![0.5; ROWS * COLUMNS]]);
        if !z[0].is_finite() {
            return Err(ModelError::Invalid {
                path: path.to_path_buf(),
                reason: "its weights give a non-finite rank".into(),
            });
        }
        Ok(ranker)
    }

    /// Writes `model` to `path` through a temporary file, so an interrupted
    /// save never leaves half a model.
    pub fn save(model: &Ranker, path: &Path) -> Result<(), ModelError> {
        let write = |reason: String| ModelError::Write { path: path.to_path_buf(), reason };
        let bytes = Self::file_bytes(model).map_err(write)?;
        util::write_atomic(path, &bytes).map_err(|e| write(e.error.to_string()))
    }

    /// The model file's bytes: burn's record of the weights, without the
    /// parameter ids burn draws at random for every parameter (they matter
    /// only to an optimizer's state), so that the same weights give the same
    /// file.
    fn file_bytes(model: &Ranker) -> Result<Vec<u8>, String> {
        let record = model.valid().into_record().into_bytes().map_err(|e| e.to_string())?;
        let without_ids = || -> Result<Vec<u8>, burn_pack::Error> {
            let mut tensors = Vec::new();
            for t in burn_pack::Reader::from_bytes(record)?.into_tensors()? {
                let (name, dtype, shape, _id, bytes) = t.into_parts()?;
                tensors.push(burn_pack::Tensor::new(name, dtype, shape, None, bytes));
            }
            Ok(burn_pack::Writer::new(tensors).into_bytes()?.to_vec())
        };
        without_ids().map_err(|e| e.to_string())
    }

    /// The network it runs.
    pub(crate) fn network(&self) -> &Ranker {
        &self.model
    }

    /// Network inputs (each 16 x 1800, eq. 3 values) as one batch.
    pub fn input(&self, images: &[&[f32]]) -> Tensor<4> {
        let mut data = Vec::with_capacity(images.len() * ROWS * COLUMNS);
        for im in images {
            assert_eq!(im.len(), ROWS * COLUMNS, "a ranker input is 16 x 1800");
            data.extend_from_slice(im);
        }
        Tensor::from_data(TensorData::new(data, [images.len(), 1, ROWS, COLUMNS]), &self.device)
    }

    /// The explained layer's activations of each image (16 x 1800, eq. 3
    /// values) as one batch, by the folded stack; the images in parallel.
    pub(crate) fn activations(&self, images: &[&[f32]]) -> Tensor<4> {
        let features: Vec<(Vec<f32>, [usize; 3])> = images.par_iter().map(|im| self.stack.features(im)).collect();
        let [c, h, w] = features.first().map_or([0; 3], |f| f.1);
        let data: Vec<f32> = features.into_iter().flat_map(|f| f.0).collect();
        Tensor::from_data(TensorData::new(data, [images.len(), c, h, w]), &self.device)
    }

    /// The rank z of each image.
    pub fn rank(&self, images: &[&[f32]]) -> Vec<f32> {
        self.model.head(self.activations(images)).into_data().try_to_vec::<f32>().expect("f32 ranks")
    }

    /// Rank and explanation map of one image.
    pub fn explain(&self, image: &[f32]) -> Explained {
        explain_activations(&self.model, self.activations(&[image])).remove(0)
    }

    /// Which head the network has.
    pub fn head_kind(&self) -> HeadKind {
        self.model.head_kind()
    }
}

/// The bytes of the model file at `path`.
pub(crate) fn read_model_file(path: &Path) -> Result<Vec<u8>, ModelError> {
    std::fs::read(path).map_err(|error| ModelError::Missing { path: path.to_path_buf(), error })
}

/// The network of a model file's bytes with one of `heads`; `path` names it
/// in errors. The file does not say its head: the one whose parameters it
/// holds exactly is it (a load refuses missing and unused tensors).
pub(crate) fn network_from_bytes(bytes: &[u8], path: &Path, heads: &[HeadKind]) -> Result<Ranker, ModelError> {
    let invalid = |reason: String| ModelError::Invalid { path: path.to_path_buf(), reason };
    let device = Device::flex();
    // Not a model file at all: one reason.
    let record =
        unpanicking(|| burn::store::ModuleRecord::from_bytes(burn::tensor::Bytes::from_bytes_vec(bytes.to_vec())))
            .map_err(invalid)?;
    let mut refusals = Vec::new();
    for &head in heads {
        match unpanicking(|| Ranker::new(head, &device).try_load_record(record.clone())) {
            Ok(model) => return Ok(model),
            Err(e) => refusals.push(format!("as a {} head network: {e}", format!("{head:?}").to_lowercase())),
        }
    }
    Err(invalid(refusals.join("; ")))
}

/// `f`'s result, its error as text; a panic inside it (burn's on some
/// corrupt files) is an error too: the loader must not take the process
/// down.
fn unpanicking<T, E: std::fmt::Display>(f: impl FnOnce() -> Result<T, E>) -> Result<T, String> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f))
        .map_err(|_| "the file does not parse".to_string())?
        .map_err(|e| e.to_string())
}
