//! The scene file's schema: what a YAML scene may say, with its defaults.
//! Objects whose every field has a default take it from `Default`; fields a
//! scene must give (a road's pieces, the run length, a wall's length, ...)
//! have no default, so serde names them when they are missing.

use serde::Deserialize;

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// Defaults to the file stem.
    #[serde(default)]
    pub name: Option<String>,
    pub seed: u64,
    pub road: RoadSpec,
    pub ego: EgoSpec,
    #[serde(default)]
    pub objects: Vec<ObjectSpec>,
    #[serde(default)]
    pub traffic: Vec<TrafficSpec>,
    #[serde(default)]
    pub sensor: SensorOverrides,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RoadSpec {
    /// Carriageway width between the curbs (m).
    pub width: f64,
    pub lanes: u32,
    /// Curb height above the carriageway (m).
    pub curb_height: f64,
    pub sidewalk_width: f64,
    /// `- straight: 40` or `- arc: { radius: 60, angle_deg: 45 }`; none
    /// given is refused by the validation.
    #[serde(with = "serde_yaml::with::singleton_map_recursive")]
    pub pieces: Vec<PieceSpec>,
}

impl Default for RoadSpec {
    fn default() -> Self {
        Self { width: 7.0, lanes: 2, curb_height: 0.15, sidewalk_width: 3.0, pieces: Vec::new() }
    }
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum PieceSpec {
    /// Length in metres.
    Straight(f64),
    /// `angle_deg > 0` turns left.
    Arc { radius: f64, angle_deg: f64 },
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EgoSpec {
    #[serde(default = "d_start_s")]
    pub start_s: f64,
    /// Lane to start in (0 = rightmost); `d` overrides it.
    #[serde(default)]
    pub lane: u32,
    #[serde(default)]
    pub d: Option<f64>,
    #[serde(default = "d_vdes")]
    pub v_des: f64,
    /// Distance along the road to cover (m).
    pub run_length: f64,
    /// Simulated seconds before the episode is cut; default 3x the nominal time + 20 s.
    #[serde(default)]
    pub time_limit: Option<f64>,
    #[serde(default)]
    pub stop_on_collision: bool,
}
fn d_start_s() -> f64 {
    5.0
}
fn d_vdes() -> f64 {
    3.0
}

impl EgoSpec {
    pub fn time_limit(&self) -> f64 {
        self.time_limit.unwrap_or(3.0 * self.run_length / self.v_des + 20.0)
    }
}

/// One static object, or a row of them: exactly one shape key and exactly
/// one of `at` / `row`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    pub pole: Option<PoleSpec>,
    pub tree: Option<TreeSpec>,
    pub wall: Option<WallSpec>,
    pub building: Option<BuildingSpec>,
    pub platform: Option<PlatformSpec>,
    pub sign: Option<SignSpec>,
    pub at: Option<At>,
    pub row: Option<RowSpec>,
}

/// Where one object stands. For poles, trees and signs `d` is the centre;
/// for walls, buildings and platforms it is the face nearest the road, and
/// `s` is where the object starts along the road.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct At {
    pub s: f64,
    pub d: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    Left,
    Right,
}

impl Side {
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
}

#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RowSpec {
    pub side: Side,
    /// Unsigned lateral distance from the centreline (m).
    pub offset: f64,
    pub start: f64,
    pub end: f64,
    pub spacing: f64,
    /// Seeded uniform jitter along the road, +- this (m).
    #[serde(default)]
    pub jitter: f64,
    /// Seeded uniform jitter across the road, +- this (m).
    #[serde(default)]
    pub lateral_jitter: f64,
}

#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PoleSpec {
    pub radius: f64,
    pub height: f64,
}

impl Default for PoleSpec {
    fn default() -> Self {
        Self { radius: 0.12, height: 6.0 }
    }
}

#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TreeSpec {
    pub trunk_radius: f64,
    /// Height of the canopy's underside (m).
    pub trunk_height: f64,
    pub canopy_radius: f64,
    /// Beer-Lambert extinction coefficient of the canopy (1/m).
    pub foliage_density: f64,
}

impl Default for TreeSpec {
    fn default() -> Self {
        Self { trunk_radius: 0.2, trunk_height: 2.2, canopy_radius: 2.0, foliage_density: 0.8 }
    }
}

#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    pub length: f64,
    #[serde(default = "d_wall_h")]
    pub height: f64,
    #[serde(default = "d_wall_t")]
    pub thickness: f64,
    #[serde(default)]
    pub pillars: Option<Relief>,
    #[serde(default)]
    pub recesses: Option<Relief>,
}
fn d_wall_h() -> f64 {
    3.0
}
fn d_wall_t() -> f64 {
    0.3
}

/// Pillars standing out of a wall, or recesses (doors, bays) set into it.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Relief {
    pub spacing: f64,
    #[serde(default = "d_relief_w")]
    pub width: f64,
    #[serde(default = "d_relief_d")]
    pub depth: f64,
}
fn d_relief_w() -> f64 {
    0.5
}
fn d_relief_d() -> f64 {
    0.3
}

#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BuildingSpec {
    pub length: f64,
    #[serde(default = "d_bld_depth")]
    pub depth: f64,
    #[serde(default = "d_bld_h")]
    pub height: f64,
}
fn d_bld_depth() -> f64 {
    10.0
}
fn d_bld_h() -> f64 {
    9.0
}

/// A bus stop: raised floor, posts, back panel and roof.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlatformSpec {
    pub length: f64,
    pub depth: f64,
    pub height: f64,
}

impl Default for PlatformSpec {
    fn default() -> Self {
        Self { length: 6.0, depth: 2.0, height: 2.6 }
    }
}

#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SignSpec {
    pub height: f64,
    pub width: f64,
}

impl Default for SignSpec {
    fn default() -> Self {
        Self { height: 2.6, width: 0.8 }
    }
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrafficSpec {
    /// Lane to drive in (0 = rightmost); `d` overrides it.
    #[serde(default)]
    pub lane: u32,
    #[serde(default)]
    pub d: Option<f64>,
    pub start_s: f64,
    /// Seeded uniform jitter of `start_s`, +- this (m), drawn per episode.
    #[serde(default)]
    pub start_jitter: f64,
    /// Constant speed (m/s), or a piecewise-linear `profile` over time.
    #[serde(default)]
    pub speed: Option<f64>,
    #[serde(default)]
    pub profile: Option<Vec<SpeedPoint>>,
    /// Drives toward decreasing s.
    #[serde(default)]
    pub oncoming: bool,
    #[serde(default = "d_car_l")]
    pub length: f64,
    #[serde(default = "d_car_w")]
    pub width: f64,
    #[serde(default = "d_car_h")]
    pub height: f64,
}
fn d_car_l() -> f64 {
    4.5
}
fn d_car_w() -> f64 {
    1.9
}
fn d_car_h() -> f64 {
    1.6
}

#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedPoint {
    pub t: f64,
    pub v: f64,
}

#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorOverrides {
    pub range_noise_sigma: Option<f64>,
    pub dropout_probability: Option<f64>,
    pub max_range: Option<f64>,
    pub min_range: Option<f64>,
    pub mount_height: Option<f64>,
}
