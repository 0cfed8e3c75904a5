//! The offset ranker ready for inference: a network with the offset head,
//! from a file or built into the binary, scoring the candidate offsets of
//! a range image. Its file is refused as a drift ranker's and the other way
//! round (the heads' parameters differ), each error naming the file.

use std::path::Path;

use crate::inference::model_file::{network_from_bytes, read_model_file, DriftRanker, ModelError};
use crate::inference::network::{HeadKind, Ranker, COLUMNS, ROWS};
use crate::inference::offset_head::CANDIDATES;

/// The offset ranker shipped in the repository (`models/offset_ranker.bpk`,
/// trained by `drbench train --head offsets` on `scenes/train_all/`, its
/// provenance beside it), built into the binary.
pub const BUILT_IN_OFFSET_MODEL: &[u8] = include_bytes!("../../../models/offset_ranker.bpk");
/// How errors and outputs name the built-in offset model.
pub const BUILT_IN_OFFSET_MODEL_NAME: &str = "built-in models/offset_ranker.bpk";

/// Scores of the candidate offsets (`offset_head::OFFSET_CANDIDATES_M`),
/// higher for less drift expected.
pub type OffsetScores = [f32; CANDIDATES];

/// An offset ranker: evaluation mode, on the plain CPU device; the conv
/// stack folded as the drift ranker's.
#[derive(Clone, Debug)]
pub struct OffsetRanker {
    inner: DriftRanker,
}

impl OffsetRanker {
    /// An offset ranker around a trained network with the offset head.
    pub fn new(model: &Ranker) -> Self {
        assert_eq!(model.head_kind(), HeadKind::Offsets, "an offset ranker runs the offset head");
        Self { inner: DriftRanker::new(model) }
    }

    /// A freshly initialised network of `seed`: what a trained one
    /// computes, with none of its knowledge (for benchmarks and tests).
    pub fn untrained(seed: u64) -> Self {
        Self::new(&Ranker::seeded(HeadKind::Offsets, seed, &burn::prelude::Device::flex()))
    }

    /// Loads and checks the model at `path`.
    pub fn load(path: &Path) -> Result<Self, ModelError> {
        Self::from_bytes(&read_model_file(path)?, path)
    }

    /// The model at `path`, or the one built into the binary if none.
    pub fn load_or_built_in(path: Option<&Path>) -> Result<Self, ModelError> {
        match path {
            Some(path) => Self::load(path),
            None => Self::from_bytes(BUILT_IN_OFFSET_MODEL, Path::new(BUILT_IN_OFFSET_MODEL_NAME)),
        }
    }

    /// Checks and loads a model file's bytes; `path` names it in errors.
    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Self, ModelError> {
        let loaded = network_from_bytes(bytes, path, &[HeadKind::Offsets])?;
        let mut ranker = Self::new(&loaded);
        ranker.inner.file_hash = format!("{:016x}", util::fnv1a(bytes));
        if !ranker.scores(&[&vec![0.5; ROWS * COLUMNS]])[0].iter().all(|z| z.is_finite()) {
            let reason = "its weights give a non-finite score".into();
            return Err(ModelError::Invalid { path: path.to_path_buf(), reason });
        }
        Ok(ranker)
    }

    /// The candidates' scores of each image (16 x 1800, eq. 3 values).
    pub fn scores(&self, images: &[&[f32]]) -> Vec<OffsetScores> {
        let network = self.inner.network();
        let z = network.offset_scores(self.inner.activations(images)).expect("an offset ranker has the offset head");
        let flat = z.into_data().try_to_vec::<f32>().expect("f32 scores");
        flat.chunks_exact(CANDIDATES).map(|c| c.try_into().expect("one score per candidate")).collect()
    }

    /// FNV-1a hash of the file it was loaded from ("in-memory" if none).
    pub fn file_hash(&self) -> &str {
        &self.inner.file_hash
    }
}
