//! The wire format of the external-agent protocol, version 1
//! (docs/agent-protocol.md): newline-delimited JSON, one message per line,
//! each with a `type`; a binary scan follows its observation's line.
//! These types are the protocol: changing a field changes the version.

use serde::{Deserialize, Serialize};
use sim::{Primitive, Scene, Shape, TrafficState, VehicleParams, VehicleState};

use crate::Observation;

/// The protocol version this build speaks.
pub const PROTOCOL: u32 = 1;

/// Spacing of the centreline samples in the episode message (m).
pub const CENTERLINE_STEP_M: f64 = 1.0;

/// drbench's first line: who is asked to drive, in which protocol.
#[derive(Serialize)]
pub struct HarnessHello<'a> {
    /// Always "hello".
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// [`PROTOCOL`].
    pub protocol: u32,
    /// The agent's name in this run.
    pub agent: &'a str,
    /// The scene's name.
    pub scene: &'a str,
    /// The episode's seed.
    pub seed: u64,
}

/// The agent's first line: the protocol it speaks and what it wants sent.
#[derive(Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AgentHello {
    /// Must be "hello".
    #[serde(rename = "type")]
    pub kind: String,
    /// Must equal [`PROTOCOL`].
    pub protocol: u32,
    /// How each observation carries the sweep.
    #[serde(default)]
    pub scan: ScanFormat,
    /// Whether the episode message lists the scene's static objects.
    #[serde(default)]
    pub objects: bool,
}

/// How an observation carries the sweep.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ScanFormat {
    /// No sweep.
    #[default]
    None,
    /// The ranges as a JSON array in the observation.
    Json,
    /// Ranges and points as little-endian f32 after the observation's line.
    Binary,
}

/// Sent once after the hellos: the task, the road, the car and the sensor.
#[derive(Serialize)]
pub struct EpisodeMessage<'a> {
    /// Always "episode".
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// The control period (s): one sweep.
    pub dt: f64,
    /// The speed to hold (m/s).
    pub v_des: f64,
    /// Lateral offset of the lane the ego starts in (m, + left).
    pub lane_d: f64,
    /// Distance along the road to cover (m).
    pub run_length: f64,
    /// Simulated time after which the episode is cut (s).
    pub time_limit: f64,
    /// The road.
    pub road: RoadMessage,
    /// The ego's dimensions and limits.
    pub vehicle: &'a VehicleParams,
    /// The lidar.
    pub sensor: SensorMessage,
    /// The static objects, if the agent asked for them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub objects: Option<Vec<ObjectMessage>>,
}

/// The road: its cross-section and its centreline sampled every metre.
#[derive(Serialize)]
pub struct RoadMessage {
    /// Centreline length (m).
    pub length: f64,
    /// Carriageway width between the curbs (m).
    pub width: f64,
    /// Lanes; lane 0 is the rightmost.
    pub lanes: u32,
    /// Lateral offset of each lane's centre, lane 0 first (m, + left).
    pub lane_centers: Vec<f64>,
    /// Curb height (m).
    pub curb_height: f64,
    /// Sidewalk width beyond each curb (m).
    pub sidewalk_width: f64,
    /// [s, x, y, z, heading, curvature] every [`CENTERLINE_STEP_M`], both ends included (m, rad, 1/m).
    pub centerline: Vec<[f64; 6]>,
}

/// The lidar's geometry: enough to turn a range into a point.
#[derive(Serialize)]
pub struct SensorMessage {
    /// Beams.
    pub rings: usize,
    /// Firings per revolution.
    pub columns: usize,
    /// Sweep period (s).
    pub period: f64,
    /// Returns nearer than this are not reported (m).
    pub min_range: f64,
    /// Returns beyond this are not reported (m).
    pub max_range: f64,
    /// Height above the ground on the rear axle (m).
    pub mount_height: f64,
    /// Elevation of each ring, ring 0 the top beam (rad).
    pub elevations: Vec<f64>,
    /// Azimuth atan2(y, x) of each column in the sensor frame (rad); column
    /// order is firing order.
    pub azimuths: Vec<f64>,
}

/// One static object: its class and its shape, in world coordinates (m, rad).
#[derive(Serialize)]
pub struct ObjectMessage {
    /// The class's name ("pole", "wall", ...).
    pub class: &'static str,
    /// The shape and its parameters.
    #[serde(flatten)]
    pub shape: ShapeMessage,
}

/// A shape on the wire.
#[derive(Serialize)]
#[serde(tag = "shape", rename_all = "lowercase")]
pub enum ShapeMessage {
    /// An upright box.
    Cuboid {
        /// Centre.
        center: [f32; 3],
        /// Half extents along its axes.
        half: [f32; 3],
        /// Rotation about z.
        yaw: f32,
    },
    /// A cylinder standing on its base, its axis moving by `lean` per metre of height.
    Cylinder {
        /// Centre of the bottom face.
        base: [f32; 3],
        /// Radius.
        radius: f32,
        /// Height.
        height: f32,
        /// Horizontal offset of the axis per metre of height.
        lean: [f32; 2],
    },
    /// A porous sphere (a tree crown).
    Canopy {
        /// Centre.
        center: [f32; 3],
        /// Radius.
        radius: f32,
        /// Beer-Lambert extinction coefficient (1/m).
        density: f32,
    },
    /// A porous upright box (a hedge).
    Foliage {
        /// Centre.
        center: [f32; 3],
        /// Half extents.
        half: [f32; 3],
        /// Rotation about z.
        yaw: f32,
        /// Beer-Lambert extinction coefficient (1/m).
        density: f32,
    },
}

/// One frame's observation.
#[derive(Serialize)]
pub struct ObservationMessage<'a> {
    /// Always "observation".
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// Frame number, 0 first.
    pub frame: u64,
    /// Simulation time (s).
    pub time: f64,
    /// The ego's ground truth.
    pub ego: EgoMessage,
    /// Every traffic vehicle, as the built-in agents see it.
    pub traffic: &'a [TrafficState],
    /// The latest sweep, in the agent's format; absent for "none".
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scan: Option<ScanMessage<'a>>,
}

/// The ego's ground-truth state, also in the road's Frenet frame.
#[derive(Serialize)]
pub struct EgoMessage {
    /// Rear-axle pose, speed (m/s), wheel angle (rad), acceleration (m/s^2).
    #[serde(flatten)]
    pub state: VehicleState,
    /// Rear axle's arc length (m).
    pub s: f64,
    /// Rear axle's lateral offset (m, + left).
    pub d: f64,
    /// Road heading minus ego heading at s (rad).
    pub heading_error: f64,
}

/// The sweep's header, and its ranges in the JSON format.
#[derive(Serialize)]
pub struct ScanMessage<'a> {
    /// Simulation time at the sweep's start (s).
    pub stamp: f64,
    /// Rows (rings).
    pub rings: usize,
    /// Columns.
    pub columns: usize,
    /// Format "json": the ranges, row-major (ring * columns + column), 0 for no return (m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range: Option<&'a [f32]>,
    /// Format "binary": the byte length of what follows the line.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bytes: Option<usize>,
}

/// The agent's reply to an observation.
#[derive(Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ControlMessage {
    /// Must be "control".
    #[serde(rename = "type")]
    pub kind: String,
    /// Acceleration (m/s^2); the car clamps it to its limits.
    pub accel: f64,
    /// Wheel angle asked for (rad, + left); the car clamps it and its rate.
    pub steer: f64,
    /// Named scalars to log beside the drive.
    #[serde(default)]
    pub telemetry: serde_json::Map<String, serde_json::Value>,
}

/// drbench's last line, before it closes the agent's input.
#[derive(Serialize)]
pub struct EndMessage {
    /// Always "end".
    #[serde(rename = "type")]
    pub kind: &'static str,
}

impl RoadMessage {
    /// The road of `scene`, its centreline sampled every [`CENTERLINE_STEP_M`].
    pub fn of(scene: &Scene) -> RoadMessage {
        let road = &scene.road;
        let centerline = road
            .sample(0.0, road.length(), CENTERLINE_STEP_M)
            .into_iter()
            .map(|(s, c)| [s, c.x, c.y, road.height(s), c.heading, c.curvature])
            .collect();
        RoadMessage {
            length: road.length(),
            width: road.width,
            lanes: road.lanes,
            lane_centers: (0..road.lanes).map(|l| road.lane_center(l)).collect(),
            curb_height: road.curb_height,
            sidewalk_width: road.sidewalk_width,
            centerline,
        }
    }
}

impl SensorMessage {
    /// The lidar of `scene`.
    pub fn of(scene: &Scene) -> SensorMessage {
        let c = &scene.lidar;
        SensorMessage {
            rings: c.rings,
            columns: c.columns,
            period: c.period,
            min_range: c.min_range,
            max_range: c.max_range,
            mount_height: c.mount_height,
            elevations: (0..c.rings).map(|r| c.elevation(r)).collect(),
            azimuths: (0..c.columns).map(|k| c.azimuth(k)).collect(),
        }
    }
}

impl From<&Primitive> for ObjectMessage {
    fn from(p: &Primitive) -> ObjectMessage {
        let shape = match p.shape {
            Shape::Cuboid { center, half, yaw } => {
                ShapeMessage::Cuboid { center: center.to_array(), half: half.to_array(), yaw }
            }
            Shape::Cylinder { base, radius, height, lean } => {
                ShapeMessage::Cylinder { base: base.to_array(), radius, height, lean }
            }
            Shape::Canopy { center, radius, density } => {
                ShapeMessage::Canopy { center: center.to_array(), radius, density }
            }
            Shape::Foliage { center, half, yaw, density } => {
                ShapeMessage::Foliage { center: center.to_array(), half: half.to_array(), yaw, density }
            }
        };
        ObjectMessage { class: p.class.name(), shape }
    }
}

impl<'a> ObservationMessage<'a> {
    /// The observation `obs` at `frame`, with the sweep's header (and
    /// ranges, for "json") as `format` asks.
    pub fn of(obs: &'a Observation, frame: u64, format: ScanFormat) -> ObservationMessage<'a> {
        let scan = obs.scan;
        let header =
            |range, bytes| ScanMessage { stamp: scan.stamp, rings: scan.rings, columns: scan.columns, range, bytes };
        ObservationMessage {
            kind: "observation",
            frame,
            time: obs.time,
            ego: EgoMessage { state: obs.ego.state, s: obs.ego.s, d: obs.ego.d, heading_error: obs.ego.heading_error },
            traffic: obs.traffic,
            scan: match format {
                ScanFormat::None => None,
                ScanFormat::Json => Some(header(Some(&scan.range), None)),
                ScanFormat::Binary => Some(header(None, Some(binary_scan_len(scan)))),
            },
        }
    }
}

/// Bytes of a binary sweep: every range, then every point (x, y, z), as f32.
pub fn binary_scan_len(scan: &sim::Scan) -> usize {
    4 * (scan.range.len() + 3 * scan.points.len())
}

/// A binary sweep: the ranges (m, row-major, 0 for no return), then the
/// points in the sensor frame at their firing times (m), little-endian f32.
pub fn binary_scan(scan: &sim::Scan) -> Vec<u8> {
    let mut out = Vec::with_capacity(binary_scan_len(scan));
    out.extend(scan.range.iter().flat_map(|r| r.to_le_bytes()));
    out.extend(scan.points.iter().flatten().flat_map(|v| v.to_le_bytes()));
    out
}
