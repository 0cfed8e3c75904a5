//! A scene: its file parsed (`schema`), checked (`validate`) and built into
//! the road and the sensor it runs with. A scene that is malformed or
//! impossible is refused with the file, the field (and the line and column
//! where YAML gives one) and the problem.

mod schema;
mod validate;

use std::path::{Path, PathBuf};

pub use schema::*;

use crate::road::{Piece, Road};
use crate::sensor::LidarConfig;

#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("{file}: cannot read the scene: {error}")]
    Io { file: PathBuf, error: std::io::Error },
    #[error("{file}: {message}")]
    Parse { file: PathBuf, message: String },
    #[error("{file}: invalid scene:\n{}", problems.iter().map(|(f, p)| format!("  - {f}: {p}")).collect::<Vec<_>>().join("\n"))]
    Invalid { file: PathBuf, problems: Vec<(String, String)> },
}

/// A validated scene, ready to build a world from.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: String,
    pub file: PathBuf,
    /// FNV-1a hash of the file's bytes, to tell a changed scene on resume.
    pub content_hash: u64,
    pub spec: SceneSpec,
    pub road: Road,
    pub lidar: LidarConfig,
}

impl Scene {
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|error| SceneError::Io { file: path.into(), error })?;
        Self::from_yaml(&text, path)
    }

    pub fn from_yaml(text: &str, path: &Path) -> Result<Scene, SceneError> {
        let spec: SceneSpec =
            serde_yaml::from_str(text).map_err(|e| SceneError::Parse { file: path.into(), message: e.to_string() })?;
        let problems = validate::validate(&spec);
        if !problems.is_empty() {
            return Err(SceneError::Invalid { file: path.into(), problems });
        }
        let r = &spec.road;
        let pieces = r.pieces.iter().map(|p| match *p {
            PieceSpec::Straight(length) => Piece::Straight { length },
            PieceSpec::Arc { radius, angle_deg } => {
                Piece::Arc { curvature: angle_deg.signum() / radius, length: radius * angle_deg.abs().to_radians() }
            }
        });
        let road = Road::new(pieces.collect(), r.width, r.lanes, r.curb_height, r.sidewalk_width);
        let o = spec.sensor;
        let d = LidarConfig::default();
        let lidar = LidarConfig {
            range_noise_sigma: o.range_noise_sigma.unwrap_or(d.range_noise_sigma),
            dropout_probability: o.dropout_probability.unwrap_or(d.dropout_probability),
            max_range: o.max_range.unwrap_or(d.max_range),
            min_range: o.min_range.unwrap_or(d.min_range),
            mount_height: o.mount_height.unwrap_or(d.mount_height),
            ..d
        };
        let name = spec.name.clone().unwrap_or_else(|| {
            path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scene".into())
        });
        Ok(Scene { name, file: path.into(), content_hash: util::fnv1a(text.as_bytes()), spec, road, lidar })
    }
}
