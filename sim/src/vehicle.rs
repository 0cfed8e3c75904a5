//! The ego vehicle: a kinematic bicycle model about the rear axle, with
//! steering, steering-rate and acceleration limits, stepped with sub-steps.

use serde::Serialize;

use crate::road::wrap_angle;

/// A planar pose: position (m) and yaw (rad).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Pose2 {
    /// Position (m).
    pub x: f64,
    /// Position (m).
    pub y: f64,
    /// Heading (rad, from +x).
    pub yaw: f64,
}

impl Pose2 {
    /// Linear interpolation, yaw along the short way.
    pub fn lerp(&self, o: &Pose2, u: f64) -> Pose2 {
        Pose2 {
            x: self.x + (o.x - self.x) * u,
            y: self.y + (o.y - self.y) * u,
            yaw: self.yaw + wrap_angle(o.yaw - self.yaw) * u,
        }
    }
}

/// A pose in 3D: position (m) and roll, pitch, yaw (rad), rotating as
/// R = Rz(yaw) Ry(pitch) Rx(roll) (REP 103: x forward, y left, z up).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Pose3 {
    /// Position (m).
    pub x: f64,
    /// Position (m).
    pub y: f64,
    /// Position (m).
    pub z: f64,
    /// Rotation about x (rad): positive lifts the left side.
    pub roll: f64,
    /// Rotation about y (rad): positive dips the nose.
    pub pitch: f64,
    /// Heading (rad, from +x).
    pub yaw: f64,
}

impl Pose3 {
    /// The rotation's matrix, row-major.
    pub fn rotation(&self) -> [[f64; 3]; 3] {
        let (sr, cr) = self.roll.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        let (sy, cy) = self.yaw.sin_cos();
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    }

    /// A point of this frame (m) in the parent's coordinates.
    pub fn to_world(&self, p: [f64; 3]) -> [f64; 3] {
        self.to_world_with(&self.rotation(), p)
    }

    /// `to_world` with this pose's `rotation()` already at hand.
    pub fn to_world_with(&self, r: &[[f64; 3]; 3], p: [f64; 3]) -> [f64; 3] {
        let row = |i: usize| r[i][0] * p[0] + r[i][1] * p[1] + r[i][2] * p[2];
        [self.x + row(0), self.y + row(1), self.z + row(2)]
    }

    /// The frame moved by `offset` (m) along its own axes, same attitude.
    pub fn offset(&self, offset: [f64; 3]) -> Pose3 {
        let [x, y, z] = self.to_world(offset);
        Pose3 { x, y, z, ..*self }
    }

    /// Linear interpolation of every coordinate, yaw along the short way.
    pub fn lerp(&self, o: &Pose3, u: f64) -> Pose3 {
        let l = |a: f64, b: f64| a + (b - a) * u;
        Pose3 {
            x: l(self.x, o.x),
            y: l(self.y, o.y),
            z: l(self.z, o.z),
            roll: l(self.roll, o.roll),
            pitch: l(self.pitch, o.pitch),
            yaw: self.yaw + wrap_angle(o.yaw - self.yaw) * u,
        }
    }
}

/// What an agent commands: longitudinal acceleration (m/s^2) and the
/// front-wheel steering angle it wants (rad). The vehicle applies its limits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Control {
    /// Longitudinal acceleration (m/s^2; negative brakes).
    pub accel: f64,
    /// Front-wheel steering angle (rad, + left).
    pub steer: f64,
}

/// The ego car's dimensions (m) and limits.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct VehicleParams {
    /// Front to rear axle (m).
    pub wheelbase: f64,
    /// Body length (m).
    pub length: f64,
    /// Body width (m).
    pub width: f64,
    /// Body height (m).
    pub height: f64,
    /// Rear axle to the car's geometric centre, forward (m).
    pub rear_axle_to_center: f64,
    /// Steering lock (rad).
    pub max_steer: f64,
    /// rad/s
    pub max_steer_rate: f64,
    /// Acceleration limit (m/s^2).
    pub max_accel: f64,
    /// Braking limit, positive (m/s^2).
    pub max_decel: f64,
    /// Top speed (m/s).
    pub max_speed: f64,
}

impl Default for VehicleParams {
    fn default() -> Self {
        // A compact car (about a VW Golf): 2.6 m wheelbase, 35 deg lock.
        Self {
            wheelbase: 2.6,
            length: 4.3,
            width: 1.8,
            height: 1.5,
            rear_axle_to_center: 1.3,
            max_steer: 35f64.to_radians(),
            max_steer_rate: 60f64.to_radians(),
            max_accel: 2.5,
            max_decel: 6.0,
            max_speed: 15.0,
        }
    }
}

/// Ground-truth state of the ego: rear-axle pose, speed, wheel angle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct VehicleState {
    /// Rear-axle pose.
    pub pose: Pose2,
    /// Speed (m/s).
    pub speed: f64,
    /// Front-wheel angle (rad).
    pub steer: f64,
    /// Acceleration applied in the last step (m/s^2).
    pub accel: f64,
}

/// The ego: a kinematic bicycle with steering-rate and acceleration limits.
#[derive(Clone, Debug)]
pub struct Vehicle {
    /// Dimensions and limits.
    pub params: VehicleParams,
    /// Where it is and how it moves.
    pub state: VehicleState,
}

impl Vehicle {
    /// A car at `pose` moving at `speed` (m/s), wheels straight.
    pub fn new(params: VehicleParams, pose: Pose2, speed: f64) -> Self {
        Self { params, state: VehicleState { pose, speed, steer: 0.0, accel: 0.0 } }
    }

    /// Advances `dt` seconds in `substeps` equal steps under `control`.
    pub fn step(&mut self, control: Control, dt: f64, substeps: usize) {
        let p = self.params;
        let h = dt / substeps as f64;
        let accel = if control.accel.is_finite() { control.accel.clamp(-p.max_decel, p.max_accel) } else { 0.0 };
        let steer_goal = if control.steer.is_finite() { control.steer.clamp(-p.max_steer, p.max_steer) } else { 0.0 };
        let s = &mut self.state;
        for _ in 0..substeps {
            let max_delta = p.max_steer_rate * h;
            s.steer += (steer_goal - s.steer).clamp(-max_delta, max_delta);
            let v0 = s.speed;
            s.speed = (s.speed + accel * h).clamp(0.0, p.max_speed);
            s.accel = (s.speed - v0) / h;
            // Midpoint integration of the rear-axle bicycle model.
            let v = 0.5 * (v0 + s.speed);
            let yaw_rate = v * s.steer.tan() / p.wheelbase;
            let yaw_mid = s.pose.yaw + 0.5 * yaw_rate * h;
            s.pose.x += v * yaw_mid.cos() * h;
            s.pose.y += v * yaw_mid.sin() * h;
            s.pose.yaw = wrap_angle(s.pose.yaw + yaw_rate * h);
        }
    }

    /// Acceleration toward the left (m/s^2) at the current speed and wheel
    /// angle: the speed times the bicycle's yaw rate, v^2 tan(steer) / wheelbase.
    pub fn lateral_accel(&self) -> f64 {
        let s = &self.state;
        s.speed * s.speed * s.steer.tan() / self.params.wheelbase
    }

    /// Geometric centre of the car body.
    pub fn center(&self) -> Pose2 {
        let q = self.state.pose;
        let r = self.params.rear_axle_to_center;
        Pose2 { x: q.x + r * q.yaw.cos(), y: q.y + r * q.yaw.sin(), yaw: q.yaw }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_steer_drives_a_circle_of_the_bicycle_radius() {
        let mut v = Vehicle::new(VehicleParams::default(), Pose2::default(), 3.0);
        let steer = 0.2;
        v.state.steer = steer;
        let radius = v.params.wheelbase / f64::tan(steer);
        for _ in 0..100 {
            v.step(Control { accel: 0.0, steer }, 0.1, 10);
        }
        // The circle's centre is at (0, R).
        let p = v.state.pose;
        let r = p.x.hypot(p.y - radius);
        assert!((r - radius).abs() < 1e-3, "r {r} vs {radius}");
    }

    #[test]
    fn pose3_rotates_as_roll_pitch_yaw() {
        let p = Pose3 { x: 1.0, y: 2.0, z: 3.0, roll: 0.0, pitch: 0.0, yaw: std::f64::consts::FRAC_PI_2 };
        let w = p.to_world([1.0, 0.0, 0.0]);
        assert!((w[0] - 1.0).abs() < 1e-12 && (w[1] - 3.0).abs() < 1e-12 && (w[2] - 3.0).abs() < 1e-12);
        // Positive pitch dips the nose: forward points down.
        let nose = Pose3 { pitch: 0.1, ..Pose3::default() }.to_world([1.0, 0.0, 0.0]);
        assert!(nose[2] < 0.0 && (nose[2] + 0.1f64.sin()).abs() < 1e-12);
        // Positive roll lifts the left side.
        let left = Pose3 { roll: 0.1, ..Pose3::default() }.to_world([0.0, 1.0, 0.0]);
        assert!(left[2] > 0.0);
    }

    #[test]
    fn limits_hold() {
        let mut v = Vehicle::new(VehicleParams::default(), Pose2::default(), 0.0);
        v.step(Control { accel: 100.0, steer: 1.0 }, 0.1, 10);
        assert!((v.state.speed - 0.25).abs() < 1e-9);
        assert!((v.state.steer - 6f64.to_radians()).abs() < 1e-9);
        v.step(Control { accel: f64::NAN, steer: f64::NAN }, 0.1, 10);
        assert!(v.state.speed.is_finite() && v.state.steer.is_finite());
    }
}
