//! An agent that drives by the CEM-MPC planner toward a lateral offset
//! chosen by its perception (`FeatureSource`): `ladfn` and `ours` differ
//! only in that source.

use std::time::Instant;

use planner::{CemPlanner, Obstacle, PlannerConfig, Problem};

use crate::tracking;
use crate::{Action, Agent, AgentFault, Observation, Telemetry};

/// Perception: where the planner should take the ego laterally.
pub trait FeatureSource: Send {
    /// The agent's name in outputs.
    fn name(&self) -> &'static str;
    /// y_feat (m, Frenet d), and what to show for it.
    fn y_feat(&mut self, obs: &Observation) -> (f64, Telemetry);
    /// Forgets everything of the last episode.
    fn reset(&mut self) {}
}

/// The lane centre the scene starts the ego in: the planner without
/// perception, for tests and as a reference.
pub struct LaneCentre;

impl FeatureSource for LaneCentre {
    fn name(&self) -> &'static str {
        "planner-lane"
    }
    fn y_feat(&mut self, obs: &Observation) -> (f64, Telemetry) {
        (obs.lane_d, Telemetry::default())
    }
}

/// Clearances (m) added around a traffic vehicle's and the ego's half
/// sizes for its ellipse, along and across the road.
const MARGIN_S: f64 = 1.5;
const MARGIN_D: f64 = 0.6;
/// Acceleration bound of the plans (m/s^2), below the car's limits.
const PLAN_ACCEL: f64 = 2.0;
/// How far the ego's centre keeps from the curbs (m).
const EDGE_MARGIN: f64 = 0.4;
/// Traffic this far ahead and behind (m along s) is planned around; an
/// oncoming vehicle ahead within `AHEAD` also closes its lane to the plan.
const AHEAD: f64 = 60.0;
const BEHIND: f64 = 30.0;

/// An agent that plans with CEM-MPC toward its perception's lateral target.
pub struct PlannerAgent<F: FeatureSource> {
    /// Its perception.
    pub source: F,
    planner: CemPlanner,
}

impl<F: FeatureSource> PlannerAgent<F> {
    /// An agent with perception `source` and planner settings `config`.
    pub fn new(source: F, config: PlannerConfig) -> Self {
        Self { source, planner: CemPlanner::new(config) }
    }

    /// An agent with perception `source` and the planner of a run's
    /// episodes. Episodes are the unit of parallelism: a planner inside one
    /// stays on its thread. Nested in the episodes' pool, a planner waiting
    /// for its chunks could take up another episode's work, and its plan_ms
    /// counted it; this way plan_ms is one cycle on one core.
    pub fn for_episodes(source: F) -> Self {
        Self::new(source, PlannerConfig { parallel: false, ..PlannerConfig::default() })
    }

    /// The planning problem of an observation: Frenet state, road edges and
    /// the nearest traffic, predicted at constant velocity. The plan is for
    /// the car's centre, with s measured from the rear axle (the Frenet s the
    /// observation gives), so it starts at s = rear axle to centre.
    pub fn problem(obs: &Observation, y_feat: f64, slots: usize) -> Problem {
        let st = obs.ego.state;
        let v = obs.vehicle;
        let (vs, vd) = (st.speed * obs.ego.heading_error.cos(), -st.speed * obs.ego.heading_error.sin());
        let half_road = obs.road.width / 2.0 - v.width / 2.0 - EDGE_MARGIN;
        let mut obstacles: Vec<Obstacle> = obs
            .traffic
            .iter()
            .map(|t| Obstacle {
                s: t.s - obs.ego.s,
                d: t.d,
                vs: t.speed_s,
                vd: 0.0,
                a: (t.length + v.length) / 2.0 + MARGIN_S,
                b: (t.width + v.width) / 2.0 + MARGIN_D,
            })
            .filter(|o| o.s > -BEHIND && o.s < AHEAD)
            .collect();
        obstacles.sort_by(|a, b| a.s.abs().total_cmp(&b.s.abs()));
        obstacles.truncate(slots);
        // Traffic rule: never plan into the lane of an oncoming vehicle
        // ahead. Head-on, an ellipse leaves the point-mass plans the choice
        // of braking, which does not avoid a car that keeps coming.
        let (mut d_min, mut d_max) = (-half_road, half_road);
        let keep = v.width / 2.0 + EDGE_MARGIN;
        for t in obs.traffic.iter().filter(|t| t.speed_s < 0.0) {
            if !(-v.length..AHEAD).contains(&(t.s - obs.ego.s)) {
                continue;
            }
            // The plan keeps to the ego's side of that lane, unless the car
            // does not fit there.
            let (lo, hi) = obs.road.lane_bounds(obs.road.lane_of(t.d));
            let (fits_right, fits_left) = (lo - keep >= -half_road, hi + keep <= half_road);
            if (obs.ego.d < (lo + hi) / 2.0 && fits_right) || !fits_left {
                d_max = d_max.min(lo - keep);
            } else {
                d_min = d_min.max(hi + keep);
            }
        }
        if d_min > d_max {
            (d_min, d_max) = (-half_road, half_road);
        }
        // A bound the ego is already past (in a lane an oncoming car just
        // closed, above all) cannot hold from the plan's first step: every
        // sample would be infeasible and the fallback would brake there, in
        // the oncoming car's path. The bound then stays where the ego is,
        // and the target lies within the bounds.
        let y_feat = y_feat.clamp(d_min, d_max);
        let (d_min, d_max) = (d_min.min(obs.ego.d), d_max.max(obs.ego.d));
        Problem {
            s0: [v.rear_axle_to_center, vs, st.accel.clamp(-PLAN_ACCEL, PLAN_ACCEL)],
            d0: [obs.ego.d, vd, 0.0],
            v_des: obs.v_des,
            y_feat,
            d_min,
            d_max,
            v_max: (obs.v_des * 2.0).min(v.max_speed),
            a_max: PLAN_ACCEL,
            obstacles,
        }
    }
}

impl<F: FeatureSource> Agent for PlannerAgent<F> {
    fn name(&self) -> &str {
        self.source.name()
    }

    fn reset(&mut self) {
        self.planner.reset();
        self.source.reset();
    }

    fn act(&mut self, obs: &Observation) -> Result<Action, AgentFault> {
        let (y_feat, mut telemetry) = self.source.y_feat(obs);
        let pr = Self::problem(obs, y_feat, self.planner.config.max_obstacles);
        self.planner.config.period = obs.dt;
        let t = Instant::now();
        let plan = self.planner.plan(&pr);
        let plan_ms = t.elapsed().as_secs_f64() * 1e3;
        let st = obs.ego.state;
        let control = tracking::track(&plan.best, obs.road, obs.ego.s, st.pose, st.speed, obs.vehicle.wheelbase);
        let b = &plan.best;
        let max_of = |f: &dyn Fn(usize) -> f64| (0..b.t.len()).map(f).fold(0.0, f64::max);
        telemetry.scalars.extend(
            [
                ("y_feat_m", pr.y_feat),
                ("plan_meta_cost", plan.meta_cost),
                ("plan_feasible", if plan.feasible { 1.0 } else { 0.0 }),
                ("plan_fallback", if plan.fallback { 1.0 } else { 0.0 }),
                ("plan_obstacle_residual", plan.obstacle_residual),
                ("plan_road_residual", plan.road_residual),
                ("plan_dynamics_residual", plan.dynamics_residual),
                ("plan_max_speed_excess", max_of(&|k| (b.vs[k].hypot(b.vd[k]) - pr.v_max).max(0.0))),
                ("plan_max_accel_excess", max_of(&|k| (b.as_[k].hypot(b.ad[k]) - pr.a_max).max(0.0))),
            ]
            .map(|(name, v)| (name.into(), v)),
        );
        telemetry.timings.push(("plan_ms", plan_ms));
        telemetry.paths.push(("plan/best", tracking::to_world(&plan.best, obs.road, obs.ego.s)));
        for (k, e) in plan.elites.iter().enumerate().take(5) {
            const NAMES: [&str; 5] = ["plan/elite0", "plan/elite1", "plan/elite2", "plan/elite3", "plan/elite4"];
            telemetry.paths.push((NAMES[k], tracking::to_world(e, obs.road, obs.ego.s)));
        }
        Ok(Action { control, telemetry })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sim::{Scene, World};

    /// The problem of the first frame of a four-lane test scene with the ego
    /// at lateral offset `d` and one car coming 40 m ahead in the leftmost
    /// lane; and that lane's right edge.
    fn problem_at(d: f64) -> (Problem, f64) {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/scenes/short_poles.yaml");
        let scene = Scene::load(&path).unwrap();
        let world = World::new(&scene, 0);
        let scan = world.initial_scan();
        let s = world.ego_frenet().0;
        let lane = scene.road.lane_center(3);
        let oncoming = sim::TrafficState {
            pose: sim::Pose2 { x: s + 40.0, y: lane, yaw: std::f64::consts::PI },
            s: s + 40.0,
            d: lane,
            speed_s: -4.0,
            length: 4.5,
            width: 1.9,
            height: 1.6,
        };
        let traffic = [oncoming];
        let mut obs = Observation::of_world(&world, &scan, &traffic);
        obs.ego.state.pose.y = d;
        obs.ego.d = d;
        let closed_lane_edge = scene.road.lane_bounds(3).0;
        (PlannerAgent::<LaneCentre>::problem(&obs, 6.0, 5), closed_lane_edge)
    }

    #[test]
    fn an_ego_in_the_lane_of_an_oncoming_car_is_sent_out_of_it_not_held_infeasible() {
        let keep = sim::VehicleParams::default().width / 2.0 + EDGE_MARGIN;
        let (outside, edge) = problem_at(-1.75);
        assert!((outside.d_max - (edge - keep)).abs() < 1e-9, "{outside:?}");
        // In that lane: the bound stays at the ego, the target out of the lane.
        let (inside, edge) = problem_at(4.5);
        assert!(inside.d_max >= 4.5 && inside.d0[0] <= inside.d_max, "{inside:?}");
        assert!(inside.y_feat <= edge - keep + 1e-9, "{inside:?}");
    }
}
