//! One environment's state, free of Python: an episode stepped a frame at a
//! time (`drbench::episode::EpisodeRun`), the action turned into a control,
//! the observation's arrays and the reward. `DriftEnv` (one) and `VecEnv`
//! (several, stepped on threads without the GIL) wrap it.

use std::sync::Arc;

use agents::ours::range_image_of;
use agents::planned::{FeatureSource, PlannerAgent};
use agents::{Agent, Observation, Stanley, Telemetry};
use drbench::episode::repeat;
use drbench::episode::EpisodeRun;
use drbench::measure::drift;
use drbench::measure::tally::Verdict;
use ranker::inference::network::R_MAX;
use sim::{Control, Scene, VehicleParams};

/// The range image's layout, the ranker's (rows, columns).
pub const IMAGE: (usize, usize) = (16, 1800);

/// What an action is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ActionKind {
    /// A lateral offset target (m, + left of the centre line) that Stanley tracks.
    OffsetStanley,
    /// A lateral offset target that the built-in CEM-MPC planner tracks.
    OffsetPlanner,
    /// Raw (acceleration m/s^2, steering rad).
    Control,
}

/// How every episode of an environment is made.
#[derive(Clone, Debug)]
pub struct EnvConfig {
    /// The scene, as loaded.
    pub scene: Arc<Scene>,
    /// The action's meaning.
    pub action: ActionKind,
    /// Reward weight of the extra distance driven (per m).
    pub drl_weight: f64,
    /// Whether observations carry the sweep's points.
    pub points: bool,
    /// Seeds drive the scene's exact start instead of a repeat drive.
    pub exact_phase: bool,
}

impl EnvConfig {
    /// The action's bounds, (low, high) per component.
    pub fn action_bounds(&self) -> Vec<(f64, f64)> {
        let v = VehicleParams::default();
        match self.action {
            ActionKind::OffsetStanley | ActionKind::OffsetPlanner => {
                let half = self.scene.road.width / 2.0 - v.width / 2.0;
                vec![(-half, half)]
            }
            ActionKind::Control => vec![(-v.max_decel, v.max_accel), (-v.max_steer, v.max_steer)],
        }
    }

    /// The points' layout (rings, columns).
    pub fn sweep_shape(&self) -> (usize, usize) {
        (self.scene.lidar.rings, self.scene.lidar.columns)
    }
}

/// The planner's perception when the lateral target comes from outside.
pub struct Commanded {
    /// The target (m).
    pub d: f64,
}

impl FeatureSource for Commanded {
    fn name(&self) -> &'static str {
        "python"
    }
    fn y_feat(&mut self, _: &Observation) -> (f64, Telemetry) {
        (self.d, Telemetry::default())
    }
}

/// What turns an offset target into a control.
enum Tracker {
    Stanley(Stanley),
    Planner(Box<PlannerAgent<Commanded>>),
    None,
}

/// One observation's arrays.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ObsArrays {
    /// The normalized range image, row-major 16 x 1800 (0 where no return).
    pub image: Vec<f32>,
    /// Speed (m/s), lateral offset (m, + left), heading error (rad).
    pub ego: [f32; 3],
    /// The sweep's points in the sensor frame, rings x columns x 3 (0 where no return), if asked for.
    pub points: Option<Vec<f32>>,
}

/// The outcome of a step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepOut {
    /// The observation after the step.
    pub obs: ObsArrays,
    /// Minus the growth of the ground-plane error, minus the weighted extra distance.
    pub reward: f64,
    /// A collision or a road departure.
    pub terminated: bool,
    /// The run length covered or the time limit reached.
    pub truncated: bool,
    /// The figures of `info`.
    pub info: Info,
}

/// `info`: the episode so far.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Info {
    /// Mean ground-plane APE over the frames so far (m), as `metrics.json`'s `ape_xy_m.mean`.
    pub ape_xy_m: f64,
    /// The ground-plane error now (m).
    pub error_xy_m: f64,
    /// Distance driven (m).
    pub drl_m: f64,
    /// Distance covered along the road (m).
    pub progress_m: f64,
    /// Collisions so far.
    pub collisions: u32,
    /// Road departures so far.
    pub road_departures: u32,
    /// Frames so far.
    pub frame: u64,
    /// The seed's start phase (m).
    pub start_phase_m: f64,
}

/// Why an action was refused (the environment is left as it was).
#[derive(Debug, Clone, PartialEq)]
pub enum ActionError {
    /// Not the action's length.
    Shape(usize, usize),
    /// NaN or infinite.
    NotFinite(usize, f64),
    /// Outside its bounds.
    OutOfBounds(usize, f64, f64, f64),
    /// `step` before `reset`, or after the episode ended.
    NotRunning,
}

impl std::error::Error for ActionError {}

impl std::fmt::Display for ActionError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            ActionError::Shape(want, got) => write!(f, "action: expected {want} numbers, got {got}"),
            ActionError::NotFinite(i, v) => write!(f, "action[{i}]: {v} is not a finite number"),
            ActionError::OutOfBounds(i, v, lo, hi) => write!(f, "action[{i}]: {v} is outside [{lo}, {hi}]"),
            ActionError::NotRunning => write!(f, "step: call reset() first (the episode has ended or not begun)"),
        }
    }
}

/// One environment.
pub struct EnvCore {
    /// Its configuration.
    pub config: EnvConfig,
    run: Option<EpisodeRun>,
    tracker: Tracker,
    phase_m: f64,
    error_xy_m: f64,
    ape_sum_m: f64,
    drl_m: f64,
    progress_m: f64,
    ended: bool,
}

impl EnvCore {
    /// An environment of `config`, not yet reset.
    pub fn new(config: EnvConfig) -> EnvCore {
        let tracker = match config.action {
            ActionKind::OffsetStanley => Tracker::Stanley(Stanley::default()),
            ActionKind::OffsetPlanner => Tracker::Planner(Box::new(PlannerAgent::for_episodes(Commanded { d: 0.0 }))),
            ActionKind::Control => Tracker::None,
        };
        EnvCore {
            config,
            run: None,
            tracker,
            phase_m: 0.0,
            error_xy_m: 0.0,
            ape_sum_m: 0.0,
            drl_m: 0.0,
            progress_m: 0.0,
            ended: true,
        }
    }

    /// Starts the episode of `seed` (its repeat drive, as `drbench run`'s).
    pub fn reset(&mut self, seed: u64) -> (ObsArrays, Info) {
        let scene = &self.config.scene;
        self.phase_m = if self.config.exact_phase { 0.0 } else { repeat::start_phase_m(scene, seed) };
        let run = EpisodeRun::start(&repeat::moved_start(scene, self.phase_m), seed);
        match &mut self.tracker {
            Tracker::Stanley(s) => s.reset(),
            Tracker::Planner(p) => p.reset(),
            Tracker::None => {}
        }
        self.run = Some(run);
        self.error_xy_m = self.error_now();
        self.ape_sum_m = self.error_xy_m;
        (self.drl_m, self.progress_m, self.ended) = (0.0, 0.0, false);
        (self.observe(), self.info())
    }

    /// Checks an action against the action space.
    pub fn check(&self, action: &[f64]) -> Result<(), ActionError> {
        let bounds = self.config.action_bounds();
        if action.len() != bounds.len() {
            return Err(ActionError::Shape(bounds.len(), action.len()));
        }
        for (i, (&v, &(lo, hi))) in action.iter().zip(&bounds).enumerate() {
            if !v.is_finite() {
                return Err(ActionError::NotFinite(i, v));
            }
            if v < lo || v > hi {
                return Err(ActionError::OutOfBounds(i, v, lo, hi));
            }
        }
        if self.ended || self.run.is_none() {
            return Err(ActionError::NotRunning);
        }
        Ok(())
    }

    /// One frame under `action` (checked first: a refused action changes nothing).
    pub fn step(&mut self, action: &[f64]) -> Result<StepOut, ActionError> {
        self.check(action)?;
        let control = self.control(action);
        let run = self.run.as_mut().expect("checked: running");
        let (collisions, departures) = (run.tally().collisions, run.tally().road_departures);
        let verdict = run.step(control, &mut |_| Ok(())).expect("no observer to fail");
        let tally = run.tally();
        let terminated = tally.collisions > collisions || tally.road_departures > departures;
        let truncated = !terminated && verdict != Verdict::Continue;
        let (drl, progress) = (tally.drl_m, tally.progress_m);
        let error = self.error_now();
        // Minus the error's growth, minus the weighted distance beyond the road's own.
        let extra = (drl - self.drl_m) - (progress - self.progress_m);
        let reward = -(error - self.error_xy_m) - self.config.drl_weight * extra;
        (self.error_xy_m, self.drl_m, self.progress_m) = (error, drl, progress);
        self.ape_sum_m += error;
        self.ended = terminated || truncated;
        Ok(StepOut { obs: self.observe(), reward, terminated, truncated, info: self.info() })
    }

    /// The control of `action` at the current frame.
    fn control(&mut self, action: &[f64]) -> Control {
        let run = self.run.as_ref().expect("checked: running");
        let traffic = run.world.traffic_states();
        let obs = Observation::of_world(&run.world, &run.scan, &traffic);
        let act = |agent: &mut dyn Agent| agent.act(&obs).map(|a| a.control).unwrap_or_default();
        match &mut self.tracker {
            Tracker::Stanley(s) => {
                s.target_d = Some(action[0]);
                act(s)
            }
            Tracker::Planner(p) => {
                p.source.d = action[0];
                act(p.as_mut())
            }
            Tracker::None => Control { accel: action[0], steer: action[1] },
        }
    }

    /// The ground-plane distance between the true and the estimated sensor position now (m).
    fn error_now(&self) -> f64 {
        let run = self.run.as_ref().expect("running");
        let (t, e) = (run.groundtruth.last().expect("start pose"), run.odometry_poses().last().expect("start pose"));
        let d = t.pose.translation.vector - e.pose.translation.vector;
        d.x.hypot(d.y)
    }

    fn info(&self) -> Info {
        let run = self.run.as_ref().expect("running");
        let tally = run.tally();
        Info {
            ape_xy_m: self.ape_sum_m / run.groundtruth.len() as f64,
            error_xy_m: self.error_xy_m,
            drl_m: tally.drl_m,
            progress_m: tally.progress_m,
            collisions: tally.collisions,
            road_departures: tally.road_departures,
            frame: run.world.frame,
            start_phase_m: drift::round(self.phase_m, 6),
        }
    }

    /// The observation of the current frame.
    pub fn observe(&self) -> ObsArrays {
        let run = self.run.as_ref().expect("running");
        let (image, _) = range_image_of(&run.scan);
        let (s, d) = run.world.ego_frenet();
        let state = run.world.ego_state();
        let heading_error = sim::road::wrap_angle(run.world.scene.road.center(s).heading - state.pose.yaw);
        let points = self.config.points.then(|| run.scan.points.iter().flatten().copied().collect());
        ObsArrays { image: image.normalized(R_MAX), ego: [state.speed as f32, d as f32, heading_error as f32], points }
    }

    /// Ends the episode: its metrics as `metrics.json` holds them, under
    /// the agent name `agent` (None before any reset).
    pub fn finish(&mut self, agent: &str) -> Option<drbench::measure::metrics::EpisodeMetrics> {
        let mut metrics = self.run.take()?.finish(agent, None).metrics;
        metrics.start_phase_m = drift::round(self.phase_m, 6);
        self.ended = true;
        Some(metrics)
    }
}
