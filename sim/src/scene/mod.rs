//! A scene: its file parsed (`schema`), checked (`validate`) and built into
//! the road and the sensor it runs with. A scene that is malformed or
//! impossible is refused with the file, the field (and the line and column
//! where YAML gives one) and the problem.

pub mod generate;
mod schema;
mod validate;

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

pub use schema::*;

use crate::ground::Ground;
use crate::road::{Piece, Road};
use crate::sensor::LidarConfig;

/// Why a scene was refused; each variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file cannot be read.
    #[error("{file}: cannot read the scene: {error}")]
    Io {
        /// The scene file.
        file: PathBuf,
        /// Why it cannot be read.
        error: std::io::Error,
    },
    /// The file is not YAML of the schema (with line and column where YAML gives them).
    #[error("{file}: {message}")]
    Parse {
        /// The scene file.
        file: PathBuf,
        /// serde_yaml's message.
        message: String,
    },
    /// The scene parses but is impossible: every (field, problem) at once.
    #[error("{file}: invalid scene:\n{}", problems.iter().map(|(f, p)| format!("  - {f}: {p}")).collect::<Vec<_>>().join("\n"))]
    Invalid {
        /// The scene file.
        file: PathBuf,
        /// (field path, problem) of every problem.
        problems: Vec<(String, String)>,
    },
}

/// A validated scene, ready to build a world from.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The scene's name: `name` in the file, else the file's stem.
    pub name: String,
    /// The file it was loaded from.
    pub file: PathBuf,
    /// FNV-1a hash of the file's bytes, to tell a changed scene on resume.
    pub content_hash: u64,
    /// The file as parsed.
    pub spec: SceneSpec,
    /// The road built from the schema.
    pub road: Road,
    /// The sensor: the VLP-16 defaults with the scene's overrides.
    pub lidar: LidarConfig,
    model: WorldModel,
    ground: GroundCache,
}

/// Which parts of the world's physics are simulated: all of them, but in
/// the odometry study's experiments (`drbench study --world`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WorldModel {
    /// The carriageway's crown (`ground::CROSS_SLOPE`).
    pub crown: bool,
    /// The road's ISO 8608 roughness.
    pub roughness: bool,
    /// The body on its suspension; without it the body stays level at the
    /// road's height under its rear axle.
    pub ride: bool,
}

impl Default for WorldModel {
    fn default() -> Self {
        Self { crown: true, roughness: true, ride: true }
    }
}

/// The ground of a scene, built on first use and shared by its clones.
#[derive(Clone, Default)]
struct GroundCache(Arc<OnceLock<Arc<Ground>>>);

impl std::fmt::Debug for GroundCache {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(if self.0.get().is_some() { "GroundCache(built)" } else { "GroundCache(not built)" })
    }
}

impl Scene {
    /// Reads, parses, validates and builds the scene at `path`.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|error| SceneError::Io { file: path.into(), error })?;
        Self::from_yaml(&text, path)
    }

    /// Parses, validates and builds a scene from YAML text; `path` names it in errors.
    pub fn from_yaml(text: &str, path: &Path) -> Result<Scene, SceneError> {
        let spec: SceneSpec =
            serde_yaml::from_str(text).map_err(|e| SceneError::Parse { file: path.into(), message: e.to_string() })?;
        let name = spec.name.clone().unwrap_or_else(|| {
            path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scene".into())
        });
        let problems = validate::validate(&spec, &name);
        if !problems.is_empty() {
            return Err(SceneError::Invalid { file: path.into(), problems });
        }
        let r = &spec.road;
        let pieces = r.pieces.iter().map(|p| match *p {
            PieceSpec::Straight(StraightSpec::Length(length) | StraightSpec::Graded(GradedStraight { length, .. })) => {
                Piece::Straight { length }
            }
            PieceSpec::Arc { radius, angle_deg, .. } => {
                Piece::Arc { curvature: angle_deg.signum() / radius, length: radius * angle_deg.abs().to_radians() }
            }
        });
        let grades: Vec<f64> = r.pieces.iter().map(PieceSpec::grade).collect();
        let road = Road::new(pieces.collect(), r.width, r.lanes, r.curb_height, r.sidewalk_width).with_grades(&grades);
        let o = spec.sensor;
        let d = LidarConfig::default();
        let lidar = LidarConfig {
            range_noise_sigma: o.range_noise_sigma.unwrap_or(d.range_noise_sigma),
            dropout_probability: o.dropout_probability.unwrap_or(d.dropout_probability),
            beam_divergence: o.beam_divergence.unwrap_or(d.beam_divergence),
            detection_range: o.detection_range.unwrap_or(d.detection_range),
            max_range: o.max_range.unwrap_or(d.max_range),
            min_range: o.min_range.unwrap_or(d.min_range),
            mount_height: o.mount_height.unwrap_or(d.mount_height),
            ..d
        };
        let content_hash = util::fnv1a(text.as_bytes());
        Ok(Scene {
            name,
            file: path.into(),
            content_hash,
            spec,
            road,
            lidar,
            model: WorldModel::default(),
            ground: GroundCache::default(),
        })
    }

    /// The ground of the road and the scene seed: built once (about a
    /// twentieth of a second for a 175 m road) and shared by every world of
    /// the scene and of its clones, which may change the ego, the traffic
    /// or the sensor but not `road` or `spec.seed`.
    pub fn ground(&self) -> Arc<Ground> {
        let m = self.model;
        self.ground.0.get_or_init(|| Arc::new(Ground::with(&self.road, self.spec.seed, m.crown, m.roughness))).clone()
    }

    /// Which parts of the physics are simulated.
    pub fn model(&self) -> WorldModel {
        self.model
    }

    /// Simulates only the parts of the physics `model` says (a new ground
    /// is built if it changes the ground's).
    pub fn set_model(&mut self, model: WorldModel) {
        if (model.crown, model.roughness) != (self.model.crown, self.model.roughness) {
            self.ground = GroundCache::default();
        }
        self.model = model;
    }
}
