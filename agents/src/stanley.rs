//! `vc`: the paper's baseline. Stanley lateral control (Hoffmann et al.
//! 2007) on a target lateral offset (the lane centre by default) plus a PI
//! speed controller holding v_des.

use sim::road::wrap_angle;
use sim::Control;

use crate::{Action, Agent, AgentFault, Observation, Telemetry};

/// `vc`: Stanley lane keeping with a PI speed loop and gap keeping.
#[derive(Clone, Debug)]
pub struct Stanley {
    /// Cross-track gain of the Stanley law (1/s).
    pub k: f64,
    /// Softening speed of the Stanley law (m/s).
    pub k_soft: f64,
    /// Proportional gain of the speed loop.
    pub kp: f64,
    /// Integral gain of the speed loop.
    pub ki: f64,
    /// Lateral offset to hold; `None` holds the starting lane's centre.
    pub target_d: Option<f64>,
    integral: f64,
}

impl Default for Stanley {
    fn default() -> Self {
        // Gains for a small car at walking-to-city speeds: the speed loop is
        // the reference code's (kp 0.7, ki 0.2); the cross-track gain is
        // Hoffmann's order of magnitude for our metric units.
        Self { k: 1.5, k_soft: 1.0, kp: 0.7, ki: 0.2, target_d: None, integral: 0.0 }
    }
}

impl Stanley {
    /// A Stanley controller holding lateral offset `target_d` (m).
    pub fn holding(target_d: f64) -> Self {
        Self { target_d: Some(target_d), ..Self::default() }
    }

    /// Steering angle that brings the front axle onto the offset `d_ref`.
    pub fn steer(&self, obs: &Observation, d_ref: f64) -> f64 {
        let st = obs.ego.state;
        let p = st.pose;
        let l = obs.vehicle.wheelbase;
        let (fx, fy) = (p.x + l * p.yaw.cos(), p.y + l * p.yaw.sin());
        let (s_f, d_f) = obs.road.to_frenet(fx, fy);
        // No curvature feed-forward: measured at the front axle, the heading
        // error of a car on a circle is already the steering it needs.
        let heading_error = wrap_angle(obs.road.center(s_f).heading - p.yaw);
        let cross = d_f - d_ref;
        heading_error + (-self.k * cross).atan2(self.k_soft + st.speed)
    }
}

impl Stanley {
    /// v_des, or less behind a slower vehicle in the ego's path: a gap
    /// keeper, so the single-objective baseline follows rather than rams.
    pub fn speed_target(&self, obs: &Observation) -> f64 {
        let ego = &obs.ego;
        let front = obs.vehicle.rear_axle_to_center + obs.vehicle.length / 2.0;
        let mut v = obs.v_des;
        for t in obs.traffic {
            let lateral = (t.d - ego.d).abs() - (t.width + obs.vehicle.width) / 2.0;
            let gap = t.s - t.length / 2.0 - (ego.s + front);
            if lateral < 0.5 && gap > -1.0 && gap < 30.0 {
                let wanted = 3.0 + 1.0 * ego.state.speed;
                v = v.min((t.speed_s.max(0.0) + 0.5 * (gap - wanted)).max(0.0));
            }
        }
        v
    }
}

impl Agent for Stanley {
    fn name(&self) -> &str {
        crate::AgentKind::Vc.name()
    }

    fn reset(&mut self) {
        self.integral = 0.0;
    }

    fn act(&mut self, obs: &Observation) -> Result<Action, AgentFault> {
        let d_ref = self.target_d.unwrap_or(obs.lane_d);
        let steer = self.steer(obs, d_ref);
        let err = self.speed_target(obs) - obs.ego.state.speed;
        self.integral = (self.integral + err * obs.dt).clamp(-5.0, 5.0);
        let accel = self.kp * err + self.ki * self.integral;
        Ok(Action {
            control: Control { accel, steer },
            telemetry: Telemetry {
                scalars: vec![("cross_track_m".into(), obs.ego.d - d_ref), ("target_d_m".into(), d_ref)],
                ..Telemetry::default()
            },
        })
    }
}
