//! The scene file's schema: what a YAML scene may say, with its defaults.
//! Objects whose every field has a default take it from `Default`; fields a
//! scene must give (a road's pieces, the run length, a wall's length, ...)
//! have no default, so serde names them when they are missing.

use serde::Deserialize;

/// A scene file as written: the road, the ego's drive, the objects, the traffic and sensor overrides.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// Defaults to the file stem.
    #[serde(default)]
    pub name: Option<String>,
    /// Seed of the layout's jitter; episode seeds add sensor noise and traffic jitter.
    pub seed: u64,
    /// The road's cross-section and centreline.
    pub road: RoadSpec,
    /// Where the ego starts and how far it drives.
    pub ego: EgoSpec,
    /// Static objects, singly or in rows.
    #[serde(default)]
    pub objects: Vec<ObjectSpec>,
    /// Traffic vehicles.
    #[serde(default)]
    pub traffic: Vec<TrafficSpec>,
    /// Overrides of the sensor model (none in the benchmark scenes).
    #[serde(default)]
    pub sensor: SensorOverrides,
    /// The study the scene is a point of, for the report's figure of it.
    #[serde(default)]
    pub ablation: Option<Ablation>,
}

/// A study whose scenes differ in one variable, read from the scene itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Ablation {
    /// The paper's ablation (Table I, Fig. 8): drift against the density of
    /// poles, the spacing of the scene's pole rows (all one spacing).
    PoleSpacing,
}

impl SceneSpec {
    /// The spacing of the pole rows (m) of a scene of the pole-spacing
    /// ablation: its variable. `None` for other scenes, and for an ablation
    /// scene without one spacing (which the validation refuses).
    pub fn pole_spacing_m(&self) -> Option<f64> {
        match self.ablation? {
            Ablation::PoleSpacing => {
                let mut spacings = self.pole_row_spacings();
                let first = spacings.next()?;
                spacings.all(|s| s == first).then_some(first)
            }
        }
    }

    /// The spacing of every row of poles (m).
    pub(crate) fn pole_row_spacings(&self) -> impl Iterator<Item = f64> + '_ {
        self.objects.iter().filter(|o| o.pole.is_some()).filter_map(|o| o.row.as_ref()).map(|r| r.spacing)
    }
}

/// The road: cross-section and centreline.
#[derive(Clone, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RoadSpec {
    /// Carriageway width between the curbs (m).
    pub width: f64,
    /// Lanes across the carriageway; lane 0 is the rightmost.
    pub lanes: u32,
    /// Curb height above the carriageway (m).
    pub curb_height: f64,
    /// Width of the raised sidewalk beyond each curb (m).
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

/// One piece of centreline.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum PieceSpec {
    /// `straight: 40` (m), or `straight: { length: 40, grade: 0.03 }`.
    Straight(StraightSpec),
    /// `angle_deg > 0` turns left.
    Arc {
        /// Radius of the centreline (m).
        radius: f64,
        /// Angle turned (deg); positive turns left.
        angle_deg: f64,
        /// Rise per metre along the road (0.03: 3% uphill); 0 by default.
        #[serde(default)]
        grade: f64,
    },
}

/// A straight piece: its length alone, or with a grade.
#[derive(Clone, Copy, Debug)]
pub enum StraightSpec {
    /// Length (m), level.
    Length(f64),
    /// Length (m) and grade.
    Graded(GradedStraight),
}

/// A straight piece with a grade.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GradedStraight {
    /// Length (m).
    pub length: f64,
    /// Rise per metre along the road (0.03: 3% uphill); 0 by default.
    #[serde(default)]
    pub grade: f64,
}

/// A number is the level form, a map the graded one (whose unknown keys
/// are refused by name, which serde's untagged enums cannot do).
impl<'de> Deserialize<'de> for StraightSpec {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Form;
        impl<'de> serde::de::Visitor<'de> for Form {
            type Value = StraightSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a length in metres or { length, grade }")
            }
            fn visit_f64<E>(self, v: f64) -> Result<StraightSpec, E> {
                Ok(StraightSpec::Length(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<StraightSpec, E> {
                Ok(StraightSpec::Length(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<StraightSpec, E> {
                Ok(StraightSpec::Length(v as f64))
            }
            fn visit_map<M: serde::de::MapAccess<'de>>(self, map: M) -> Result<StraightSpec, M::Error> {
                GradedStraight::deserialize(serde::de::value::MapAccessDeserializer::new(map)).map(StraightSpec::Graded)
            }
        }
        deserializer.deserialize_any(Form)
    }
}

impl PieceSpec {
    /// The piece's grade.
    pub fn grade(&self) -> f64 {
        match *self {
            PieceSpec::Straight(StraightSpec::Length(_)) => 0.0,
            PieceSpec::Straight(StraightSpec::Graded(g)) => g.grade,
            PieceSpec::Arc { grade, .. } => grade,
        }
    }
}

/// The ego's drive.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EgoSpec {
    /// Arc length of the rear axle at the start (m).
    #[serde(default = "d_start_s")]
    pub start_s: f64,
    /// Lane to start in (0 = rightmost); `d` overrides it.
    #[serde(default)]
    pub lane: u32,
    /// Lateral offset to hold instead of a lane centre (m, + left).
    #[serde(default)]
    pub d: Option<f64>,
    /// Desired speed (m/s).
    #[serde(default = "d_vdes")]
    pub v_des: f64,
    /// Distance along the road to cover (m).
    pub run_length: f64,
    /// Simulated seconds before the episode is cut; default 3x the nominal time + 20 s.
    #[serde(default)]
    pub time_limit: Option<f64>,
    /// End the episode at the first collision.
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
    /// The time limit (s): `time_limit`, or 3x the nominal time + 20 s.
    pub fn time_limit(&self) -> f64 {
        self.time_limit.unwrap_or(3.0 * self.run_length / self.v_des + 20.0)
    }
}

/// One static object, or a row of them: exactly one shape key and exactly
/// one of `at` / `row`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    /// A street-light pole.
    pub pole: Option<PoleSpec>,
    /// A tree: trunk and porous crown.
    pub tree: Option<TreeSpec>,
    /// A wall, optionally with pillars or recesses.
    pub wall: Option<WallSpec>,
    /// A building block.
    pub building: Option<BuildingSpec>,
    /// A bus stop.
    pub platform: Option<PlatformSpec>,
    /// A sign on a post.
    pub sign: Option<SignSpec>,
    /// A low porous hedge along the road.
    pub hedge: Option<HedgeSpec>,
    /// A car parked beyond the curb: structure the agents drive past.
    pub parked_car: Option<ParkedCarSpec>,
    /// A fence or railing along the road: posts, rails and pickets.
    pub fence: Option<FenceSpec>,
    /// A street lamp: a pole, an arm over the road and its head.
    pub lamp: Option<LampSpec>,
    /// A litter bin.
    pub bin: Option<BinSpec>,
    /// A bollard.
    pub bollard: Option<BollardSpec>,
    /// A bush: a porous crown on the ground.
    pub bush: Option<BushSpec>,
    /// One object at (s, d).
    pub at: Option<At>,
    /// A row of objects along the road.
    pub row: Option<RowSpec>,
}

/// Where one object stands. For poles, trees, signs, parked cars, lamps,
/// bins, bollards and bushes `d` is the centre (a lamp's pole's); for
/// walls, buildings, platforms, hedges and fences it is the face nearest
/// the road, and `s` is where the object starts along the road.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct At {
    /// Arc length along the road (m).
    pub s: f64,
    /// Lateral offset (m, + left).
    pub d: f64,
}

/// A side of the road.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// Left of the centreline (d > 0).
    Left,
    /// Right of the centreline (d < 0).
    Right,
}

impl Side {
    /// +1 on the left, -1 on the right.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
}

/// A row of objects along one side of the road.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RowSpec {
    /// The side of the road.
    pub side: Side,
    /// Unsigned lateral distance from the centreline (m).
    pub offset: f64,
    /// Arc length of the first object (m).
    pub start: f64,
    /// Arc length past which no object stands (m).
    pub end: f64,
    /// Distance between objects along the road (m).
    pub spacing: f64,
    /// Seeded uniform jitter along the road, +- this (m).
    #[serde(default)]
    pub jitter: f64,
    /// Seeded uniform jitter across the road, +- this (m).
    #[serde(default)]
    pub lateral_jitter: f64,
}

/// A pole.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PoleSpec {
    /// Radius (m).
    pub radius: f64,
    /// Height (m).
    pub height: f64,
}

impl Default for PoleSpec {
    fn default() -> Self {
        Self { radius: 0.12, height: 6.0 }
    }
}

/// A tree.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TreeSpec {
    /// Radius of the trunk, mean over trees (m).
    pub trunk_radius: f64,
    /// Height of the canopy's underside, mean over trees (m).
    pub trunk_height: f64,
    /// Radius of the spherical crown, mean over trees (m).
    pub canopy_radius: f64,
    /// Beer-Lambert extinction coefficient of the canopy (1/m).
    pub foliage_density: f64,
    /// Each tree's canopy underside is drawn uniformly within +- this of
    /// `trunk_height` (m): by default 1.3-3.1 m, so some crowns hang below
    /// the sensor (1.75 m) and into its level beams.
    pub trunk_height_jitter: f64,
    /// Each tree's trunk and crown radii are drawn uniformly within +- this
    /// share of their means.
    pub radius_jitter: f64,
    /// Each tree's trunk leans by an angle drawn uniformly in [0, this]
    /// (deg), toward a side drawn uniformly; its crown sits on its top.
    pub trunk_lean_deg: f64,
}

impl Default for TreeSpec {
    fn default() -> Self {
        Self {
            trunk_radius: 0.2,
            trunk_height: 2.2,
            canopy_radius: 2.0,
            foliage_density: 0.8,
            trunk_height_jitter: 0.9,
            radius_jitter: 0.25,
            trunk_lean_deg: 4.0,
        }
    }
}

/// A wall along the road.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// Length along the road (m).
    pub length: f64,
    /// Height (m).
    #[serde(default = "d_wall_h")]
    pub height: f64,
    /// Thickness (m).
    #[serde(default = "d_wall_t")]
    pub thickness: f64,
    /// Pillars standing out of the face.
    #[serde(default)]
    pub pillars: Option<Relief>,
    /// Recesses set into the face.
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
    /// Distance between pillars or recesses along the wall (m).
    pub spacing: f64,
    /// Width along the wall (m).
    #[serde(default = "d_relief_w")]
    pub width: f64,
    /// Depth out of or into the face (m).
    #[serde(default = "d_relief_d")]
    pub depth: f64,
}
fn d_relief_w() -> f64 {
    0.5
}
fn d_relief_d() -> f64 {
    0.3
}

/// A building block.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BuildingSpec {
    /// Length along the road (m).
    pub length: f64,
    /// Depth away from the road (m).
    #[serde(default = "d_bld_depth")]
    pub depth: f64,
    /// Height (m).
    #[serde(default = "d_bld_h")]
    pub height: f64,
    /// Storeys of windows set into the face, some with balconies; without
    /// it the face is one plain plane.
    #[serde(default)]
    pub facade: Option<FacadeSpec>,
}
fn d_bld_depth() -> f64 {
    10.0
}
fn d_bld_h() -> f64 {
    9.0
}

/// A building's face in storeys: on each, a row of windows set into the
/// face; above the ground storey, balconies in front of some of them. The
/// defaults are a residential block's (docs/world.md, "Street structure").
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FacadeSpec {
    /// Floor-to-floor height (m).
    pub storey_height: f64,
    /// Distance between window centres along the face (m).
    pub window_spacing: f64,
    /// Width of a window (m).
    pub window_width: f64,
    /// Height of a window, centred in its storey (m).
    pub window_height: f64,
    /// How deep a window is set into the face (m).
    pub window_depth: f64,
    /// Share of the windows above the ground storey with a balcony, each
    /// drawn from the scene seed.
    pub balconies: f64,
    /// How far a balcony stands out of the face (m).
    pub balcony_depth: f64,
    /// A door in place of the ground storey's middle window and of every
    /// `door_every`-th window either side of it (0: none).
    pub door_every: u32,
    /// Width of a door (m), set in as deep as the windows.
    pub door_width: f64,
    /// Height of a door from the ground (m), at most the ground storey's
    /// window heads.
    pub door_height: f64,
}

impl Default for FacadeSpec {
    fn default() -> Self {
        Self {
            storey_height: 3.0,
            window_spacing: 2.5,
            window_width: 1.2,
            window_height: 1.5,
            window_depth: 0.2,
            balconies: 0.3,
            balcony_depth: 1.2,
            door_every: 8,
            door_width: 1.0,
            door_height: 2.1,
        }
    }
}

impl FacadeSpec {
    /// Height of the ground storey's window heads (m): the windows are
    /// centred in their storeys.
    pub fn window_head(&self) -> f64 {
        (self.storey_height + self.window_height) / 2.0
    }
}

/// A bus stop: raised floor, posts, back panel and roof.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlatformSpec {
    /// Length along the road (m).
    pub length: f64,
    /// Depth away from the road (m).
    pub depth: f64,
    /// Height of the roof (m).
    pub height: f64,
}

impl Default for PlatformSpec {
    fn default() -> Self {
        Self { length: 6.0, depth: 2.0, height: 2.6 }
    }
}

/// A hedge: a porous box along the road, `d` its face nearest the road and
/// `s` where it starts, like a wall.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HedgeSpec {
    /// Length along the road (m).
    pub length: f64,
    /// Height (m).
    pub height: f64,
    /// Depth away from the road (m).
    pub depth: f64,
    /// Beer-Lambert extinction coefficient of the foliage (1/m): a clipped
    /// hedge is denser than a crown (leaf area density 2-5 m^2/m^3 with half
    /// the leaf area facing the beam gives 1-2.5).
    pub foliage_density: f64,
}

impl Default for HedgeSpec {
    fn default() -> Self {
        Self { length: 10.0, height: 1.2, depth: 0.8, foliage_density: 2.0 }
    }
}

/// A sign board on a post.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SignSpec {
    /// Height of the board's top (m).
    pub height: f64,
    /// Width of the board (m).
    pub width: f64,
}

impl Default for SignSpec {
    fn default() -> Self {
        Self { height: 2.6, width: 0.8 }
    }
}

/// A car parked beyond the curb, in a bay of the sidewalk (the carriageway
/// stays free for every agent's offsets): a body on four wheels and a
/// cabin, along the road. The defaults are a compact car's (docs/world.md,
/// "Street structure").
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ParkedCarSpec {
    /// Length (m).
    pub length: f64,
    /// Width (m).
    pub width: f64,
    /// Height of the roof (m).
    pub height: f64,
    /// Share of the places (of a row, or the one `at`) that hold a car,
    /// each drawn from the scene seed: a row with gaps.
    pub occupancy: f64,
}

impl Default for ParkedCarSpec {
    fn default() -> Self {
        Self { length: 4.3, width: 1.8, height: 1.45, occupancy: 1.0 }
    }
}

/// A fence or railing: posts, rails between them and, for a picket fence,
/// vertical bars; `d` its line and `s` where it starts, like a wall.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FenceSpec {
    /// Length along the road (m).
    pub length: f64,
    /// Height of the top rail (m).
    #[serde(default = "d_fence_h")]
    pub height: f64,
    /// Distance between posts (m).
    #[serde(default = "d_post_spacing")]
    pub post_spacing: f64,
    /// Horizontal rails, the top one included.
    #[serde(default = "d_rails")]
    pub rails: u32,
    /// Distance between pickets (m); none when absent: a railing.
    #[serde(default)]
    pub picket_spacing: Option<f64>,
}
impl FenceSpec {
    /// The square section of a picket (m).
    pub const PICKET_M: f64 = 0.02;
    /// The square section of a rail (m).
    pub const RAIL_M: f64 = 0.05;
    /// How high the lowest rail's underside is (m).
    pub const LOWEST_RAIL_M: f64 = 0.15;

    /// The lowest fence its rails fit in: the lowest rail, and each rail's
    /// section once more above it (m).
    pub fn min_height(&self) -> f64 {
        Self::LOWEST_RAIL_M + Self::RAIL_M * (self.rails as f64 + 1.0)
    }
}
fn d_fence_h() -> f64 {
    1.1
}
fn d_post_spacing() -> f64 {
    2.5
}
fn d_rails() -> u32 {
    2
}

/// A street lamp: a pole with an arm reaching over the road at its top and
/// the lamp's head at the arm's end.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LampSpec {
    /// Height of the arm (m).
    pub height: f64,
    /// Radius of the pole (m).
    pub radius: f64,
    /// How far the arm reaches toward the road's centre (m).
    pub arm: f64,
}

impl Default for LampSpec {
    fn default() -> Self {
        Self { height: 8.0, radius: 0.1, arm: 1.5 }
    }
}

/// A litter bin: an upright cylinder.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BinSpec {
    /// Radius (m).
    pub radius: f64,
    /// Height (m).
    pub height: f64,
}

impl Default for BinSpec {
    fn default() -> Self {
        Self { radius: 0.3, height: 1.0 }
    }
}

/// A bollard: a short post.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BollardSpec {
    /// Radius (m).
    pub radius: f64,
    /// Height (m).
    pub height: f64,
}

impl Default for BollardSpec {
    fn default() -> Self {
        Self { radius: 0.1, height: 0.9 }
    }
}

/// A bush: a porous sphere resting on the ground.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BushSpec {
    /// Radius (m).
    pub radius: f64,
    /// Beer-Lambert extinction coefficient of the foliage (1/m), a hedge's.
    pub foliage_density: f64,
}

impl Default for BushSpec {
    fn default() -> Self {
        Self { radius: 0.8, foliage_density: 2.0 }
    }
}

/// A traffic vehicle.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrafficSpec {
    /// Lane to drive in (0 = rightmost); `d` overrides it.
    #[serde(default)]
    pub lane: u32,
    /// Lateral offset of its centre instead of a lane centre (m, + left).
    #[serde(default)]
    pub d: Option<f64>,
    /// Arc length of its centre at t = 0 (m).
    pub start_s: f64,
    /// Seeded uniform jitter of `start_s`, +- this (m), drawn per episode.
    #[serde(default)]
    pub start_jitter: f64,
    /// Constant speed (m/s), or a piecewise-linear `profile` over time.
    #[serde(default)]
    pub speed: Option<f64>,
    /// Piecewise-linear speed over time, held beyond its ends.
    #[serde(default)]
    pub profile: Option<Vec<SpeedPoint>>,
    /// Drives toward decreasing s.
    #[serde(default)]
    pub oncoming: bool,
    /// Length (m).
    #[serde(default = "d_car_l")]
    pub length: f64,
    /// Width (m).
    #[serde(default = "d_car_w")]
    pub width: f64,
    /// Height (m).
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

/// One point of a speed profile.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedPoint {
    /// Time (s).
    pub t: f64,
    /// Speed (m/s).
    pub v: f64,
}

/// Overrides of the VLP-16 model; each defaults to `LidarConfig::default()`.
#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorOverrides {
    /// Gaussian range noise (m).
    pub range_noise_sigma: Option<f64>,
    /// Probability that a return is lost.
    pub dropout_probability: Option<f64>,
    /// Horizontal beam divergence (rad); 0 casts rays.
    pub beam_divergence: Option<f64>,
    /// Range at which the reference target is detected half the time (m).
    pub detection_range: Option<f64>,
    /// Largest range reported (m).
    pub max_range: Option<f64>,
    /// Smallest range reported (m).
    pub min_range: Option<f64>,
    /// Sensor height above the ground (m).
    pub mount_height: Option<f64>,
}
