//! The ride: the body's heave, pitch and roll on its suspension, over the
//! ground under its wheels. The bicycle model (`vehicle.rs`) moves the car
//! in the plane; the ride adds the three degrees of freedom it leaves out.
//!
//! Each of heave, pitch and roll is a second-order spring-damper about its
//! target: the height and attitude of the plane through the four wheel
//! contacts, plus for pitch and roll the attitude the body's inertia gives
//! under longitudinal and lateral acceleration. Heave carries the body's
//! weight, so the body rests `g / omega^2` below its unloaded height (the
//! static sag); the sensor's `mount_height` is its height at rest.
//!
//! Physical basis (typical passenger-car values, Gillespie, *Fundamentals of
//! Vehicle Dynamics*, 1992): ride frequency 1-1.5 Hz, damping ratio
//! 0.2-0.4, roll gradient 3-7 deg/g, a brake dive of 1-2 deg/g.

use crate::ground::Ground;
use crate::vehicle::{Pose2, Pose3, VehicleParams};

/// Standard gravity (m/s^2).
pub const G: f64 = 9.81;

/// The suspension's parameters (the same for every scene and agent).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RideParams {
    /// Natural frequency of heave, pitch and roll (Hz).
    pub natural_hz: f64,
    /// Damping ratio.
    pub damping: f64,
    /// Pitch per longitudinal acceleration (rad per m/s^2); braking dives
    /// the nose (positive pitch, REP 103).
    pub pitch_gradient: f64,
    /// Roll per lateral acceleration (rad per m/s^2); the body rolls out of
    /// the turn.
    pub roll_gradient: f64,
    /// Distance between the left and right wheels (m).
    pub track: f64,
}

impl Default for RideParams {
    fn default() -> Self {
        Self {
            natural_hz: 1.2,
            damping: 0.3,
            pitch_gradient: 1.5f64.to_radians() / G,
            roll_gradient: 5f64.to_radians() / G,
            track: 1.55,
        }
    }
}

impl RideParams {
    fn omega(&self) -> f64 {
        std::f64::consts::TAU * self.natural_hz
    }

    /// How far the body sits below its unloaded height at rest (m).
    pub fn static_sag(&self) -> f64 {
        G / self.omega().powi(2)
    }
}

/// The body's height above the datum at its rear axle (m), roll and pitch
/// (rad), and their rates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Ride {
    /// Height of the body frame's origin above the datum (m).
    pub z: f64,
    /// Roll (rad): positive lifts the left side.
    pub roll: f64,
    /// Pitch (rad): positive dips the nose.
    pub pitch: f64,
    rates: [f64; 3],
}

/// The plane through the four wheel contacts: height at the rear axle (m),
/// roll and pitch (rad, REP 103).
pub fn road_plane(ground: &Ground, pose: Pose2, vehicle: &VehicleParams, ride: &RideParams) -> [f64; 3] {
    let (s, c) = pose.yaw.sin_cos();
    let at = |along: f64, left: f64| ground.height(pose.x + c * along - s * left, pose.y + s * along + c * left);
    let (half, wb) = (ride.track / 2.0, vehicle.wheelbase);
    let (rl, rr, fl, fr) = (at(0.0, half), at(0.0, -half), at(wb, half), at(wb, -half));
    let rear = 0.5 * (rl + rr);
    let roll = ((rl + fl) - (rr + fr)) / (2.0 * ride.track);
    let pitch = -((fl + fr) - (rl + rr)) / (2.0 * wb);
    [rear, roll, pitch]
}

impl Ride {
    /// At rest on the plane `plane` (from `road_plane`).
    pub fn at_rest(plane: [f64; 3]) -> Ride {
        Ride { z: plane[0], roll: plane[1], pitch: plane[2], rates: [0.0; 3] }
    }

    /// Advances `h` seconds (semi-implicit Euler) over the road plane
    /// `plane` under longitudinal and lateral accelerations (m/s^2, lateral
    /// positive to the left).
    pub fn step(&mut self, plane: [f64; 3], accel: f64, lateral_accel: f64, h: f64, p: &RideParams) {
        let (w, zeta) = (p.omega(), p.damping);
        // Targets: the unloaded height (gravity pulls the body down to the
        // plane), and the attitude inertia adds to the plane's.
        let target = [
            plane[0] + p.static_sag(),
            plane[1] + p.roll_gradient * lateral_accel,
            plane[2] - p.pitch_gradient * accel,
        ];
        let gravity = [-G, 0.0, 0.0];
        let state = [&mut self.z, &mut self.roll, &mut self.pitch];
        for (k, x) in state.into_iter().enumerate() {
            let a = -w * w * (*x - target[k]) - 2.0 * zeta * w * self.rates[k] + gravity[k];
            self.rates[k] += a * h;
            *x += self.rates[k] * h;
        }
    }

    /// The body frame: the rear axle at the ground, turned by the ride.
    pub fn body(&self, pose: Pose2) -> Pose3 {
        Pose3 { x: pose.x, y: pose.y, z: self.z, roll: self.roll, pitch: self.pitch, yaw: pose.yaw }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settle(ride: &mut Ride, plane: [f64; 3], accel: f64, lateral: f64, seconds: f64) {
        let p = RideParams::default();
        for _ in 0..(seconds / 0.01) as usize {
            ride.step(plane, accel, lateral, 0.01, &p);
        }
    }

    #[test]
    fn the_body_sags_by_g_over_omega_squared_and_rests_on_the_road() {
        let p = RideParams::default();
        // 1.2 Hz: 9.81 / (2 pi 1.2)^2 = 0.173 m.
        assert!((p.static_sag() - 0.1726).abs() < 1e-3, "{}", p.static_sag());
        // Dropped from its unloaded height it settles on the plane.
        let mut ride = Ride { z: 0.3 + p.static_sag(), ..Ride::default() };
        settle(&mut ride, [0.3, 0.0, 0.0], 0.0, 0.0, 10.0);
        assert!((ride.z - 0.3).abs() < 1e-4, "{}", ride.z);
        // Underdamped: the first swing overshoots the rest height.
        let mut ride = Ride { z: p.static_sag(), ..Ride::default() };
        let mut lowest = f64::INFINITY;
        for _ in 0..100 {
            ride.step([0.0; 3], 0.0, 0.0, 0.01, &p);
            lowest = lowest.min(ride.z);
        }
        assert!(lowest < -0.01, "{lowest}");
    }

    #[test]
    fn braking_dives_the_nose_and_a_left_turn_rolls_the_body_right() {
        let p = RideParams::default();
        let mut ride = Ride::default();
        // Braking at 6 m/s^2: 1.5 deg/g x 6 / 9.81 = 16 mrad nose down.
        settle(&mut ride, [0.0; 3], -6.0, 0.0, 10.0);
        assert!((ride.pitch - 6.0 * p.pitch_gradient).abs() < 1e-5 && ride.pitch > 0.0, "{}", ride.pitch);
        // 3 m/s^2 toward the left: the left side rises (positive roll).
        let mut ride = Ride::default();
        settle(&mut ride, [0.0; 3], 0.0, 3.0, 10.0);
        assert!((ride.roll - 3.0 * p.roll_gradient).abs() < 1e-5 && ride.roll > 0.0, "{}", ride.roll);
    }

    #[test]
    fn the_road_plane_follows_the_crown_under_the_wheels() {
        use crate::road::{Piece, Road};
        let road = Road::new(vec![Piece::Straight { length: 60.0 }], 7.0, 2, 0.15, 3.0);
        let ground = Ground::new(&road, 5);
        let (v, p) = (VehicleParams::default(), RideParams::default());
        // In the right lane, heading +x: the crown rises to the left.
        let [_, roll, pitch] = road_plane(&ground, Pose2 { x: 20.0, y: -1.75, yaw: 0.0 }, &v, &p);
        assert!((roll - crate::ground::CROSS_SLOPE).abs() < 0.01, "roll {roll}");
        assert!(pitch.abs() < 0.01, "pitch {pitch}");
    }
}
