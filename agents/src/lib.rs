//! Agents drive the ego: an observation in, a control and telemetry out.
//! Agents never touch files, rerun or the CLI; what they want shown goes in
//! their `Telemetry`, and the harness logs it.

#![warn(missing_docs)]

pub mod candidates;
pub mod edge;
pub mod external;
pub mod lidar_input;
pub mod moving_traffic;
pub mod offset_ranker;
pub mod ours;
pub mod planned;
pub mod stanley;
pub mod tracking;
pub mod view_ranker;

use std::borrow::Cow;

use sim::road::wrap_angle;
use sim::{Control, Road, Scan, TrafficState, VehicleParams, VehicleState, World};

pub use stanley::Stanley;

/// The ego's ground-truth state, also in the road's Frenet frame.
#[derive(Clone, Copy, Debug)]
pub struct EgoObservation {
    /// The vehicle's state (rear-axle pose, speed, steering).
    pub state: VehicleState,
    /// Rear axle's arc length (m).
    pub s: f64,
    /// Rear axle's lateral offset (m, + left).
    pub d: f64,
    /// Road heading minus ego heading at s (rad).
    pub heading_error: f64,
}

/// Everything an agent sees at one frame. Control uses ground truth, as in
/// the paper; the drift is measured on the odometry that runs beside it.
pub struct Observation<'a> {
    /// Simulation time (s) and the control period (s).
    pub time: f64,
    /// The control period (s).
    pub dt: f64,
    /// The latest sweep.
    pub scan: &'a Scan,
    /// The ego's ground-truth state.
    pub ego: EgoObservation,
    /// The ego's dimensions and limits.
    pub vehicle: &'a VehicleParams,
    /// Every traffic vehicle's state.
    pub traffic: &'a [TrafficState],
    /// The road.
    pub road: &'a Road,
    /// Desired speed (m/s) and the lane the scene starts the ego in.
    pub v_des: f64,
    /// Lateral offset of the lane the scene starts the ego in (m).
    pub lane_d: f64,
}

impl<'a> Observation<'a> {
    /// What the agent sees of `world` now: its ground truth, the latest
    /// sweep `scan` and the traffic's states `traffic` (`World::traffic_states`).
    pub fn of_world(world: &'a World, scan: &'a Scan, traffic: &'a [TrafficState]) -> Observation<'a> {
        let scene = &world.scene;
        let ego = &scene.spec.ego;
        let state = world.ego_state();
        let (s, d) = world.ego_frenet();
        Observation {
            time: world.time,
            dt: world.period(),
            scan,
            ego: EgoObservation {
                state,
                s,
                d,
                heading_error: wrap_angle(scene.road.center(s).heading - state.pose.yaw),
            },
            vehicle: &world.ego.params,
            traffic,
            road: &scene.road,
            v_des: ego.v_des,
            lane_d: ego.d.unwrap_or_else(|| scene.road.lane_center(ego.lane)),
        }
    }
}

/// What an agent wants shown beside the drive: named scalars, named
/// polylines (planned paths) and point sets (features) in world
/// coordinates, and named images (range image, GradCAM map).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Telemetry {
    /// Named values per frame (the built-ins' names are static; an
    /// external agent's come from its replies).
    pub scalars: Vec<(Cow<'static, str>, f64)>,
    /// Named wall-clock durations (ms): shown in rerun, kept out of the
    /// files that must be reproducible (telemetry.csv).
    pub timings: Vec<(&'static str, f64)>,
    /// Named polylines in the world (m).
    pub paths: Vec<(&'static str, Vec<[f64; 3]>)>,
    /// Named point sets in the world (m).
    pub points: Vec<(&'static str, Vec<[f64; 3]>)>,
    /// Named images.
    pub images: Vec<(&'static str, GrayImage)>,
}

/// A row-major single-channel image with values in 0..1.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GrayImage {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub columns: usize,
    /// Values in 0..1, row-major.
    pub data: Vec<f32>,
}

/// What an agent does at one frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Action {
    /// Acceleration and steering.
    pub control: Control,
    /// What to show beside the drive.
    pub telemetry: Telemetry,
}

/// A driving policy. Stateful: `reset` starts a new episode.
pub trait Agent: Send {
    /// The agent's name in outputs.
    fn name(&self) -> &str;
    /// Forgets everything of the last episode.
    fn reset(&mut self);
    /// The control for this frame, or the agent's own fault (an external
    /// agent that crashed, hung or replied nonsense), which ends its episode.
    fn act(&mut self, obs: &Observation) -> Result<Action, AgentFault>;
}

/// Why an agent gave no control: its own fault, which ends its episode as
/// failed (and only that episode).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct AgentFault(pub String);

/// Why an agent cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum AgentError {
    /// No agent of that name.
    #[error("unknown agent `{0}` (known: {known})", known = AgentKind::names().join(", "))]
    Unknown(String),
    /// The ranker model of `ours` cannot be loaded.
    #[error(transparent)]
    Model(#[from] ranker::ModelError),
}

/// The agents this build knows, by their command-line names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum AgentKind {
    /// Stanley lane keeping: the vanilla controller.
    Vc,
    /// The planner toward the side with more lidar edges (LADFN-like).
    Ladfn,
    /// The planner toward the ranker's features (DRNDEF), traffic masked by
    /// the simulator's class as in the paper's code.
    Ours,
    /// `ours` with the traffic mask from the lidar alone (moving objects):
    /// run when named, not in the default roster.
    OursLidar,
    /// The planner toward the candidate offset whose view of the sweep the
    /// drift ranker scores best (`view_ranker.rs`): run when named.
    ViewRanker,
    /// The planner toward the candidate offset a network scores best from
    /// the sweep as it is (`offset_ranker.rs`): run when named.
    OffsetRanker,
}

impl AgentKind {
    /// The default roster, in the order reports list them.
    pub const ALL: [AgentKind; 3] = [AgentKind::Vc, AgentKind::Ladfn, AgentKind::Ours];
    /// Agents run only when named: variants of the roster's.
    pub const VARIANTS: [AgentKind; 3] = [AgentKind::OursLidar, AgentKind::ViewRanker, AgentKind::OffsetRanker];

    /// The command-line name, also the `agent` of its metrics.
    pub fn name(self) -> &'static str {
        match self {
            AgentKind::Vc => "vc",
            AgentKind::Ladfn => "ladfn",
            AgentKind::Ours => "ours",
            AgentKind::OursLidar => "ours-lidar",
            AgentKind::ViewRanker => "view-ranker",
            AgentKind::OffsetRanker => "offset-ranker",
        }
    }

    /// Every built-in agent, the roster's first.
    pub fn every() -> impl Iterator<Item = AgentKind> {
        Self::ALL.into_iter().chain(Self::VARIANTS)
    }

    /// Every agent's command-line name, the roster's first.
    pub fn names() -> Vec<&'static str> {
        Self::every().map(|k| k.name()).collect()
    }

    /// Whether the agent runs the drift ranker (and its model file).
    pub fn uses_ranker(self) -> bool {
        matches!(self, AgentKind::Ours | AgentKind::OursLidar | AgentKind::ViewRanker)
    }

    /// A fresh agent; `ours` runs `ranker`, or the built-in model if none;
    /// `offset-ranker` its own built-in model.
    pub fn build(self, ranker: Option<&ranker::DriftRanker>) -> Result<Box<dyn Agent>, AgentError> {
        let the_ranker = || -> Result<ranker::DriftRanker, AgentError> {
            Ok(match ranker {
                Some(r) => r.clone(),
                None => ranker::DriftRanker::load_or_built_in(None)?,
            })
        };
        Ok(match self {
            AgentKind::Vc => Box::new(Stanley::default()),
            AgentKind::Ladfn => Box::new(planned::PlannerAgent::for_episodes(edge::EdgeCount::default())),
            AgentKind::OffsetRanker => {
                let ranker = ranker::OffsetRanker::load_or_built_in(None)?;
                Box::new(planned::PlannerAgent::for_episodes(offset_ranker::OffsetChoice::new(ranker)))
            }
            AgentKind::ViewRanker => {
                Box::new(planned::PlannerAgent::for_episodes(view_ranker::ViewRanker::new(the_ranker()?)))
            }
            AgentKind::Ours | AgentKind::OursLidar => {
                let ranker = the_ranker()?;
                let traffic = match self {
                    AgentKind::OursLidar => ours::TrafficMask::Lidar(Default::default()),
                    _ => ours::TrafficMask::Class,
                };
                Box::new(planned::PlannerAgent::for_episodes(ours::GradCamFeatures::new(ranker, traffic)))
            }
        })
    }
}

impl std::str::FromStr for AgentKind {
    type Err = AgentError;
    fn from_str(s: &str) -> Result<Self, AgentError> {
        Self::every().find(|k| k.name() == s).ok_or_else(|| AgentError::Unknown(s.to_string()))
    }
}

impl std::fmt::Display for AgentKind {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Whether `name` can name an agent outside the built-ins (an external
/// program, an oracle reference, a custom Rust agent): 1 to 40 letters,
/// digits, `_` or `-`, starting with a letter, so that it is a plain
/// directory name in a run's outputs.
pub fn is_plain_name(name: &str) -> bool {
    let plain = name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    !name.is_empty() && name.len() <= 40 && plain && name.starts_with(|c: char| c.is_ascii_alphabetic())
}

/// Builds an agent by its command-line name; `ours` runs `ranker`.
pub fn by_name(name: &str, ranker: Option<&ranker::DriftRanker>) -> Result<Box<dyn Agent>, AgentError> {
    name.parse::<AgentKind>()?.build(ranker)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agent_kinds_parse_by_name_and_unknown_names_list_the_known() {
        for kind in AgentKind::every() {
            assert_eq!(kind.name().parse::<AgentKind>().unwrap(), kind);
            assert_eq!(kind.to_string(), kind.name());
        }
        let err = "nope".parse::<AgentKind>().unwrap_err().to_string();
        assert_eq!(err, "unknown agent `nope` (known: vc, ladfn, ours, ours-lidar, view-ranker, offset-ranker)");
        let with_ranker = [AgentKind::Ours, AgentKind::OursLidar, AgentKind::ViewRanker];
        assert!(AgentKind::every().filter(|k| k.uses_ranker()).eq(with_ranker));
    }
}
