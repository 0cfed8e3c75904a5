//! One episode: a scene, an agent and a seed, driven until the run length is
//! covered (or the time limit, or a collision when the scene says so).
//!
//! Each frame the agent sees the ground truth and the latest sweep and acts;
//! the world steps (the sweep is cast meanwhile); the odometry registers the
//! new sweep; the tally counts the step. An agent's fault (an external
//! agent that crashed or hung) ends the episode as failed, with the reason
//! in its metrics. Observers (the rerun log, the KITTI
//! export, progress bars, dataset capture) are shown each stage and never
//! change what happens.

pub mod lateral;
pub mod reference;
pub mod repeat;
pub mod roster;

use std::borrow::Cow;
use std::time::Instant;

use agents::lidar_input::sweep_of;
use agents::{Agent, Observation, Telemetry};
use anyhow::Result;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use odometry::{Diagnostics, Loam, OdometryConfig, SweepEstimate};
use sim::{Control, Scan, Scene, World};

use crate::measure::drift::{Pose, StampedPose};
use crate::measure::metrics::{EpisodeMetrics, EpisodeTiming, EpisodeTrace, StageTimes};
use crate::measure::tally::{Tally, Verdict};

/// What an observer is shown of a frame, after the agent has acted on it.
pub struct Frame<'a> {
    /// The world as the agent saw it, before this frame's step (at the
    /// last call, the world as the episode ended).
    pub world: &'a World,
    /// The sweep the agent acted on.
    pub scan: &'a Scan,
    /// What the agent wants shown.
    pub telemetry: &'a Telemetry,
    /// The odometry's estimate for that sweep, and the true and estimated
    /// sensor poses in the world at its end.
    pub estimate: &'a SweepEstimate,
    /// The true sensor pose.
    pub truth: &'a StampedPose,
    /// The odometry's sensor pose.
    pub odometry: &'a StampedPose,
}

/// Sees an episode as it runs; an error stops the episode. Every method
/// defaults to doing nothing.
pub trait EpisodeObserver {
    /// The world as built, before the first sweep.
    fn on_start(&mut self, _world: &World) -> Result<()> {
        Ok(())
    }
    /// Every sweep, the one taken standing at the start first.
    fn on_scan(&mut self, _scan: &Scan) -> Result<()> {
        Ok(())
    }
    /// Every frame once the agent has acted, and the last state once more
    /// (with empty telemetry) when the episode ends.
    fn on_frame(&mut self, _frame: &Frame) -> Result<()> {
        Ok(())
    }
}

/// An observer of the sweeps alone, from a closure.
pub struct OnScan<F: FnMut(&Scan)>(pub F);

impl<F: FnMut(&Scan)> EpisodeObserver for OnScan<F> {
    fn on_scan(&mut self, scan: &Scan) -> Result<()> {
        (self.0)(scan);
        Ok(())
    }
}

/// Stops an episode that runs longer than `limit` of wall time (checked
/// every frame), so that one stuck episode cannot hold a job forever.
pub struct Timeout {
    start: Instant,
    limit: std::time::Duration,
}

impl Timeout {
    /// A limit of `seconds` from now.
    pub fn new(seconds: f64) -> Timeout {
        Timeout { start: Instant::now(), limit: std::time::Duration::from_secs_f64(seconds) }
    }
}

impl EpisodeObserver for Timeout {
    fn on_frame(&mut self, frame: &Frame) -> Result<()> {
        let elapsed = self.start.elapsed();
        if elapsed > self.limit {
            anyhow::bail!(
                "stopped after {:.1} s of wall time (--episode-timeout {} s), at frame {} (simulated {:.1} s)",
                elapsed.as_secs_f64(),
                self.limit.as_secs_f64(),
                frame.world.frame,
                frame.world.time
            );
        }
        Ok(())
    }
}

/// What an episode leaves behind.
pub struct EpisodeOutput {
    /// The reproducible figures (`metrics.json`).
    pub metrics: EpisodeMetrics,
    /// Sensor poses at each frame's end: the truth, and the odometry's
    /// estimate anchored at the true start pose.
    pub groundtruth: Vec<StampedPose>,
    /// The odometry's sensor poses at the same times.
    pub odometry: Vec<StampedPose>,
    /// The odometry's diagnostics per sweep.
    pub diagnostics: Vec<Diagnostics>,
    /// The agent's telemetry scalars, per frame.
    pub telemetry: Vec<Vec<(Cow<'static, str>, f64)>>,
    /// Wall-clock costs (`timing.json`).
    pub timing: EpisodeTiming,
}

/// Runs one episode with no one watching.
pub fn run_episode(scene: &Scene, agent: &mut dyn Agent, seed: u64) -> EpisodeOutput {
    run_observed(scene, agent, seed, &mut []).expect("an episode without observers cannot fail")
}

/// Runs one episode, showing it to `observers` in order.
pub fn run_observed(
    scene: &Scene,
    agent: &mut dyn Agent,
    seed: u64,
    observers: &mut [&mut dyn EpisodeObserver],
) -> Result<EpisodeOutput> {
    let mut run = EpisodeRun::start(scene, seed);
    agent.reset();
    for o in observers.iter_mut() {
        o.on_start(&run.world)?;
    }
    notify_scan(observers, &run.scan)?;
    let mut failure = None;
    loop {
        // 1. Observe: the ground-truth state and the latest sweep.
        let traffic = run.world.traffic_states();
        let obs = Observation::of_world(&run.world, &run.scan, &traffic);
        // 2. Act, unless the agent fails.
        let action = match StageTimes::time(&mut run.times.agent_ms, || agent.act(&obs)) {
            Ok(action) => action,
            Err(fault) => {
                failure = Some(fault.0);
                break;
            }
        };
        run.telemetry.push(action.telemetry.scalars.clone());
        notify_frame(observers, &run, &action.telemetry)?;
        // 3-5. Step the world, the odometry and the tally; stop at the finish line or a cut.
        if run.step(action.control, &mut |scan| notify_scan(observers, scan))? != Verdict::Continue {
            break;
        }
    }
    notify_frame(observers, &run, &Telemetry::default())?;
    Ok(run.finish(agent.name(), failure))
}

/// An episode driven a frame at a time: the world, the odometry beside it
/// and the tally. `run_observed` drives one to its end; a caller that acts
/// from outside (the Python environment) steps one itself.
pub struct EpisodeRun {
    /// The world, as the agent sees it before the next step.
    pub world: World,
    /// The latest sweep.
    pub scan: Scan,
    /// True sensor poses, the start's first and one per step.
    pub groundtruth: Vec<StampedPose>,
    /// The agent's telemetry scalars, per frame (the caller's to fill).
    pub telemetry: Vec<Vec<(Cow<'static, str>, f64)>>,
    /// Wall-clock samples of the stages.
    pub times: StageTimes,
    odometry: Odometry,
    tally: Tally,
    seed: u64,
    wall: Instant,
}

impl EpisodeRun {
    /// The world of `scene` for `seed` as built, its first sweep taken
    /// standing, and the odometry started on it.
    pub fn start(scene: &Scene, seed: u64) -> EpisodeRun {
        let wall = Instant::now();
        let world = World::new(scene, seed);
        let mut times = StageTimes::default();
        let scan = world.initial_scan();
        let groundtruth = vec![sensor_pose(&world)];
        // The odometry knows the true start pose and nothing else of the truth.
        let odometry = Odometry::start(groundtruth[0].pose, &scan, world.time, &mut times);
        let tally = Tally::new(&world);
        EpisodeRun { world, scan, groundtruth, telemetry: Vec::new(), times, odometry, tally, seed, wall }
    }

    /// Applies `control` for one frame: the world steps (the new sweep is
    /// shown to `on_scan`, whose error stops the step), the odometry
    /// registers the sweep, and the tally counts the step.
    pub fn step(&mut self, control: Control, on_scan: &mut dyn FnMut(&Scan) -> Result<()>) -> Result<Verdict> {
        // Step the world: ego, traffic and the sweep cast meanwhile.
        let before = self.world.ego.state.pose;
        let (next, events) = StageTimes::time(&mut self.times.sim_ms, || self.world.step(control));
        self.scan = next;
        on_scan(&self.scan)?;
        // Odometry on the new sweep, beside the truth.
        self.odometry.process(&self.scan, self.world.time, &mut self.times);
        self.groundtruth.push(sensor_pose(&self.world));
        // Tally the step.
        Ok(self.tally.step(&self.world, before, &events))
    }

    /// The counts so far: progress, DRL, collisions, departures.
    pub fn tally(&self) -> &Tally {
        &self.tally
    }

    /// The odometry's sensor poses so far, at the times of `groundtruth`.
    pub fn odometry_poses(&self) -> &[StampedPose] {
        &self.odometry.poses
    }

    /// The episode's outputs, as of now; `failure` is the agent's fault
    /// that ended it, if any.
    pub fn finish(self, agent: &str, failure: Option<String>) -> EpisodeOutput {
        let mut metrics = EpisodeMetrics::of(&EpisodeTrace {
            scene: &self.world.scene,
            agent,
            seed: self.seed,
            frames: self.world.frame,
            sim_time_s: self.world.time,
            tally: &self.tally,
            groundtruth: &self.groundtruth,
            odometry: &self.odometry.poses,
            diagnostics: &self.odometry.diagnostics,
        });
        metrics.failure = failure;
        let timing = self.times.summary(self.wall.elapsed().as_secs_f64());
        EpisodeOutput {
            metrics,
            groundtruth: self.groundtruth,
            odometry: self.odometry.poses,
            diagnostics: self.odometry.diagnostics,
            telemetry: self.telemetry,
            timing,
        }
    }
}

/// The true sensor pose at the end of the latest sweep.
fn sensor_pose(world: &World) -> StampedPose {
    let p = world.sensor_pose();
    let rotation = UnitQuaternion::from_euler_angles(p.roll, p.pitch, p.yaw);
    StampedPose { t: world.time, pose: Isometry3::from_parts(Translation3::new(p.x, p.y, p.z), rotation) }
}

/// The odometry's run over the episode: its latest estimate, the poses it
/// gives in the world (anchored at the true start) and its diagnostics.
struct Odometry {
    loam: Loam,
    start: Pose,
    estimate: SweepEstimate,
    poses: Vec<StampedPose>,
    diagnostics: Vec<Diagnostics>,
}

impl Odometry {
    fn start(start: Pose, scan: &Scan, time: f64, times: &mut StageTimes) -> Odometry {
        let mut loam = Loam::new(OdometryConfig::default());
        let estimate = loam.process(&sweep_of(scan));
        times.odometry_ms.push(estimate.diagnostics.total_ms);
        let poses = vec![StampedPose { t: time, pose: start * estimate.pose }];
        Odometry { loam, start, diagnostics: vec![estimate.diagnostics], estimate, poses }
    }

    fn process(&mut self, scan: &Scan, time: f64, times: &mut StageTimes) {
        self.estimate = self.loam.process(&sweep_of(scan));
        times.odometry_ms.push(self.estimate.diagnostics.total_ms);
        self.diagnostics.push(self.estimate.diagnostics);
        self.poses.push(StampedPose { t: time, pose: self.start * self.estimate.pose });
    }
}

fn notify_scan(observers: &mut [&mut dyn EpisodeObserver], scan: &Scan) -> Result<()> {
    observers.iter_mut().try_for_each(|o| o.on_scan(scan))
}

fn notify_frame(observers: &mut [&mut dyn EpisodeObserver], run: &EpisodeRun, telemetry: &Telemetry) -> Result<()> {
    if observers.is_empty() {
        return Ok(());
    }
    let frame = Frame {
        world: &run.world,
        scan: &run.scan,
        telemetry,
        estimate: &run.odometry.estimate,
        truth: run.groundtruth.last().expect("the truth starts with the start pose"),
        odometry: run.odometry.poses.last().expect("the odometry starts with the start pose"),
    };
    observers.iter_mut().try_for_each(|o| o.on_frame(&frame))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Counts what it is shown; fails at the `fail_at`-th sweep if given.
    #[derive(Default)]
    struct Counter {
        starts: usize,
        scans: usize,
        frames: usize,
        fail_at: Option<usize>,
    }

    impl EpisodeObserver for Counter {
        fn on_start(&mut self, _: &World) -> Result<()> {
            self.starts += 1;
            Ok(())
        }
        fn on_scan(&mut self, _: &Scan) -> Result<()> {
            self.scans += 1;
            match self.fail_at {
                Some(n) if self.scans == n => anyhow::bail!("disk full at sweep {n}"),
                _ => Ok(()),
            }
        }
        fn on_frame(&mut self, _: &Frame) -> Result<()> {
            self.frames += 1;
            Ok(())
        }
    }

    fn short_scene() -> Scene {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/scenes/short_poles.yaml");
        let mut scene = Scene::load(std::path::Path::new(path)).unwrap();
        scene.spec.ego.run_length = 4.0;
        scene
    }

    #[test]
    fn observers_see_every_sweep_and_frame_and_change_nothing() {
        let scene = short_scene();
        let mut a = Counter::default();
        let mut b = Counter::default();
        let watched = run_observed(&scene, &mut agents::Stanley::default(), 0, &mut [&mut a, &mut b]).unwrap();
        let frames = watched.metrics.frames as usize;
        assert!(watched.metrics.finished && frames > 10, "{:?}", watched.metrics);
        for c in [&a, &b] {
            // The standing sweep and one per frame; one frame per step and the end.
            assert_eq!((c.starts, c.scans, c.frames), (1, frames + 1, frames + 1));
        }
        let alone = run_episode(&scene, &mut agents::Stanley::default(), 0);
        assert_eq!(alone.metrics, watched.metrics);
        assert_eq!(alone.odometry, watched.odometry);
    }

    #[test]
    fn an_observer_error_stops_the_episode_at_once() {
        let scene = short_scene();
        let mut failing = Counter { fail_at: Some(3), ..Counter::default() };
        let mut after = Counter::default();
        let err = run_observed(&scene, &mut agents::Stanley::default(), 0, &mut [&mut failing, &mut after])
            .err()
            .expect("the observer's error ends the episode");
        assert!(err.to_string().contains("disk full at sweep 3"), "{err}");
        // Nothing after the failure: the later observer never saw the third sweep.
        assert_eq!((failing.scans, after.scans), (3, 2));
    }
}
