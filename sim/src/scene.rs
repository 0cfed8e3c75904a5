//! The scene file: a YAML schema (serde) and its validation. A scene that is
//! malformed or impossible is refused with the file, the field (and the line
//! and column where YAML gives one) and the problem.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::lidar::LidarConfig;
use crate::road::{Piece, Road};

#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("{file}: cannot read the scene: {error}")]
    Io { file: PathBuf, error: std::io::Error },
    #[error("{file}: {message}")]
    Parse { file: PathBuf, message: String },
    #[error("{file}: invalid scene:\n{}", problems.iter().map(|(f, p)| format!("  - {f}: {p}")).collect::<Vec<_>>().join("\n"))]
    Invalid { file: PathBuf, problems: Vec<(String, String)> },
}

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
#[serde(deny_unknown_fields)]
pub struct RoadSpec {
    /// Carriageway width between the curbs (m).
    #[serde(default = "d_width")]
    pub width: f64,
    #[serde(default = "d_lanes")]
    pub lanes: u32,
    #[serde(default = "d_curb")]
    pub curb_height: f64,
    #[serde(default = "d_sidewalk")]
    pub sidewalk_width: f64,
    /// `- straight: 40` or `- arc: { radius: 60, angle_deg: 45 }`.
    #[serde(with = "serde_yaml::with::singleton_map_recursive")]
    pub pieces: Vec<PieceSpec>,
}
fn d_width() -> f64 {
    7.0
}
fn d_lanes() -> u32 {
    2
}
fn d_curb() -> f64 {
    0.15
}
fn d_sidewalk() -> f64 {
    3.0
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
#[serde(deny_unknown_fields)]
pub struct PoleSpec {
    #[serde(default = "d_pole_r")]
    pub radius: f64,
    #[serde(default = "d_pole_h")]
    pub height: f64,
}
fn d_pole_r() -> f64 {
    0.12
}
fn d_pole_h() -> f64 {
    6.0
}

#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TreeSpec {
    #[serde(default = "d_trunk_r")]
    pub trunk_radius: f64,
    /// Height of the canopy's underside (m).
    #[serde(default = "d_trunk_h")]
    pub trunk_height: f64,
    #[serde(default = "d_canopy_r")]
    pub canopy_radius: f64,
    /// Beer-Lambert extinction coefficient of the canopy (1/m).
    #[serde(default = "d_foliage")]
    pub foliage_density: f64,
}
fn d_trunk_r() -> f64 {
    0.2
}
fn d_trunk_h() -> f64 {
    2.2
}
fn d_canopy_r() -> f64 {
    2.0
}
fn d_foliage() -> f64 {
    0.8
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
#[serde(deny_unknown_fields)]
pub struct PlatformSpec {
    #[serde(default = "d_plat_l")]
    pub length: f64,
    #[serde(default = "d_plat_d")]
    pub depth: f64,
    #[serde(default = "d_plat_h")]
    pub height: f64,
}
fn d_plat_l() -> f64 {
    6.0
}
fn d_plat_d() -> f64 {
    2.0
}
fn d_plat_h() -> f64 {
    2.6
}

#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SignSpec {
    #[serde(default = "d_sign_h")]
    pub height: f64,
    #[serde(default = "d_sign_w")]
    pub width: f64,
}
fn d_sign_h() -> f64 {
    2.6
}
fn d_sign_w() -> f64 {
    0.8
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
        let problems = validate(&spec);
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

/// Collects every problem of a parsed scene: (field path, problem).
struct Checker {
    problems: Vec<(String, String)>,
}

impl Checker {
    fn fail(&mut self, field: impl Into<String>, problem: impl Into<String>) {
        self.problems.push((field.into(), problem.into()));
    }
    /// Finite and > 0.
    fn positive(&mut self, field: String, v: f64) {
        if !v.is_finite() {
            self.fail(field, format!("must be a finite number, got {v}"));
        } else if v <= 0.0 {
            self.fail(field, format!("must be positive, got {v}"));
        }
    }
    fn non_negative(&mut self, field: String, v: f64) {
        if !v.is_finite() || v < 0.0 {
            self.fail(field, format!("must be a finite number >= 0, got {v}"));
        }
    }
    fn finite(&mut self, field: String, v: f64) -> bool {
        let ok = v.is_finite();
        if !ok {
            self.fail(field, format!("must be a finite number, got {v}"));
        }
        ok
    }
}

fn validate(spec: &SceneSpec) -> Vec<(String, String)> {
    let mut c = Checker { problems: Vec::new() };
    let r = &spec.road;
    c.positive("road.width".into(), r.width);
    c.non_negative("road.curb_height".into(), r.curb_height);
    c.non_negative("road.sidewalk_width".into(), r.sidewalk_width);
    if r.lanes == 0 {
        c.fail("road.lanes", "must be at least 1");
    }
    if r.pieces.is_empty() {
        c.fail("road.pieces", "needs at least one piece");
    }
    let mut road_length = 0.0;
    for (i, p) in r.pieces.iter().enumerate() {
        match *p {
            PieceSpec::Straight(l) => {
                c.positive(format!("road.pieces[{i}].straight"), l);
                road_length += l;
            }
            PieceSpec::Arc { radius, angle_deg } => {
                c.positive(format!("road.pieces[{i}].arc.radius"), radius);
                if c.finite(format!("road.pieces[{i}].arc.angle_deg"), angle_deg)
                    && (angle_deg == 0.0 || angle_deg.abs() > 180.0)
                {
                    c.fail(
                        format!("road.pieces[{i}].arc.angle_deg"),
                        format!("must be in [-180, 180] and not 0, got {angle_deg}"),
                    );
                }
                let half_span = r.width / 2.0 + r.sidewalk_width;
                if radius.is_finite() && radius <= half_span {
                    c.fail(
                        format!("road.pieces[{i}].arc.radius"),
                        format!("{radius} m is tighter than the road's half width with sidewalk ({half_span} m)"),
                    );
                }
                road_length += radius * angle_deg.abs().to_radians();
            }
        }
    }

    let e = &spec.ego;
    c.non_negative("ego.start_s".into(), e.start_s);
    c.positive("ego.run_length".into(), e.run_length);
    if !(e.v_des.is_finite() && e.v_des > 0.0 && e.v_des <= 20.0) {
        c.fail("ego.v_des", format!("must be in (0, 20] m/s, got {}", e.v_des));
    }
    if let Some(t) = e.time_limit {
        c.positive("ego.time_limit".into(), t);
    }
    if e.lane >= r.lanes && e.d.is_none() {
        c.fail("ego.lane", format!("lane {} does not exist: the road has {} lanes", e.lane, r.lanes));
    }
    if let Some(d) = e.d {
        if c.finite("ego.d".into(), d) && d.abs() > r.width / 2.0 - 1.0 {
            c.fail("ego.d", format!("{d} m puts the ego off the carriageway (half width {} m)", r.width / 2.0));
        }
    }
    // Leave the vehicle's length of road beyond the finish.
    let end = e.start_s + e.run_length + 5.0;
    if end.is_finite() && road_length.is_finite() && end > road_length {
        c.fail(
            "ego.run_length",
            format!("start_s + run_length + 5 m = {end:.1} m runs past the road's end at {road_length:.1} m"),
        );
    }

    for (i, o) in spec.objects.iter().enumerate() {
        check_object(&mut c, &format!("objects[{i}]"), o, r.width / 2.0);
    }

    for (i, t) in spec.traffic.iter().enumerate() {
        let f = format!("traffic[{i}]");
        c.finite(format!("{f}.start_s"), t.start_s);
        c.non_negative(format!("{f}.start_jitter"), t.start_jitter);
        c.positive(format!("{f}.length"), t.length);
        c.positive(format!("{f}.width"), t.width);
        c.positive(format!("{f}.height"), t.height);
        if t.lane >= r.lanes && t.d.is_none() {
            c.fail(format!("{f}.lane"), format!("lane {} does not exist: the road has {} lanes", t.lane, r.lanes));
        }
        if let Some(d) = t.d {
            c.finite(format!("{f}.d"), d);
        }
        match (&t.speed, &t.profile) {
            (Some(v), None) => c.non_negative(format!("{f}.speed"), *v),
            (None, Some(p)) => {
                if p.is_empty() {
                    c.fail(format!("{f}.profile"), "needs at least one point");
                }
                for (j, sp) in p.iter().enumerate() {
                    c.non_negative(format!("{f}.profile[{j}].t"), sp.t);
                    c.non_negative(format!("{f}.profile[{j}].v"), sp.v);
                    if j > 0 && sp.t <= p[j - 1].t {
                        c.fail(format!("{f}.profile[{j}].t"), "times must increase");
                    }
                }
            }
            _ => c.fail(f, "give exactly one of `speed` and `profile`"),
        }
    }

    let s = &spec.sensor;
    let opt = |c: &mut Checker, name: &str, v: Option<f64>, lo: f64, hi: f64| {
        if let Some(v) = v {
            if !(v.is_finite() && v >= lo && v <= hi) {
                c.fail(format!("sensor.{name}"), format!("must be in [{lo}, {hi}], got {v}"));
            }
        }
    };
    opt(&mut c, "range_noise_sigma", s.range_noise_sigma, 0.0, 1.0);
    opt(&mut c, "dropout_probability", s.dropout_probability, 0.0, 1.0);
    opt(&mut c, "max_range", s.max_range, 1.0, 300.0);
    opt(&mut c, "min_range", s.min_range, 0.0, 10.0);
    opt(&mut c, "mount_height", s.mount_height, 0.5, 5.0);
    c.problems
}

/// Half extents of an object across the road: (near, far) offsets from its
/// `d`, so the footprint spans |d| - near .. |d| + far.
fn check_object(c: &mut Checker, f: &str, o: &ObjectSpec, half_width: f64) {
    let shapes = [
        o.pole.is_some(),
        o.tree.is_some(),
        o.wall.is_some(),
        o.building.is_some(),
        o.platform.is_some(),
        o.sign.is_some(),
    ];
    if shapes.iter().filter(|&&b| b).count() != 1 {
        c.fail(f, "give exactly one of pole, tree, wall, building, platform, sign");
        return;
    }
    // How far the object reaches toward the road from its `d`.
    let reach = if let Some(p) = &o.pole {
        c.positive(format!("{f}.pole.radius"), p.radius);
        c.positive(format!("{f}.pole.height"), p.height);
        p.radius
    } else if let Some(t) = &o.tree {
        c.positive(format!("{f}.tree.trunk_radius"), t.trunk_radius);
        c.positive(format!("{f}.tree.trunk_height"), t.trunk_height);
        c.positive(format!("{f}.tree.canopy_radius"), t.canopy_radius);
        c.positive(format!("{f}.tree.foliage_density"), t.foliage_density);
        t.trunk_radius // the canopy may overhang the road, above the traffic
    } else if let Some(w) = &o.wall {
        c.positive(format!("{f}.wall.length"), w.length);
        c.positive(format!("{f}.wall.height"), w.height);
        c.positive(format!("{f}.wall.thickness"), w.thickness);
        for (name, rel) in [("pillars", w.pillars), ("recesses", w.recesses)] {
            if let Some(rel) = rel {
                c.positive(format!("{f}.wall.{name}.spacing"), rel.spacing);
                c.positive(format!("{f}.wall.{name}.width"), rel.width);
                c.positive(format!("{f}.wall.{name}.depth"), rel.depth);
                if rel.width >= rel.spacing {
                    c.fail(format!("{f}.wall.{name}.width"), "must be smaller than the spacing");
                }
            }
        }
        w.pillars.map_or(0.0, |p| p.depth)
    } else if let Some(b) = &o.building {
        c.positive(format!("{f}.building.length"), b.length);
        c.positive(format!("{f}.building.depth"), b.depth);
        c.positive(format!("{f}.building.height"), b.height);
        0.0
    } else if let Some(p) = &o.platform {
        c.positive(format!("{f}.platform.length"), p.length);
        c.positive(format!("{f}.platform.depth"), p.depth);
        c.positive(format!("{f}.platform.height"), p.height);
        0.0
    } else if let Some(s) = &o.sign {
        c.positive(format!("{f}.sign.height"), s.height);
        c.positive(format!("{f}.sign.width"), s.width);
        s.width / 2.0
    } else {
        unreachable!()
    };
    let nearest = match (&o.at, &o.row) {
        (Some(at), None) => {
            c.finite(format!("{f}.at.s"), at.s);
            if !c.finite(format!("{f}.at.d"), at.d) {
                return;
            }
            at.d.abs() - reach
        }
        (None, Some(row)) => {
            c.positive(format!("{f}.row.offset"), row.offset);
            c.finite(format!("{f}.row.start"), row.start);
            c.positive(format!("{f}.row.spacing"), row.spacing);
            c.non_negative(format!("{f}.row.jitter"), row.jitter);
            c.non_negative(format!("{f}.row.lateral_jitter"), row.lateral_jitter);
            if c.finite(format!("{f}.row.end"), row.end) && row.end < row.start {
                c.fail(format!("{f}.row.end"), format!("{} is before start {}", row.end, row.start));
            }
            row.offset - row.lateral_jitter - reach
        }
        _ => {
            c.fail(f, "give exactly one of `at` (one object) and `row` (a row of them)");
            return;
        }
    };
    if nearest.is_finite() && nearest < half_width {
        c.fail(f, format!("stands on the road: its nearest edge is {nearest:.2} m from the centreline, inside the carriageway's half width {half_width} m"));
    }
}
