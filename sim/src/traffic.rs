//! Traffic: vehicles driving along their lanes with a speed profile over
//! time. Their pose is a pure function of time, so the lidar can place them
//! exactly where they are when each column fires.

use glam::Vec3;
use serde::Serialize;

use crate::road::Road;
use crate::scene::{Scene, SpeedPoint};
use crate::shapes::Shape;
use crate::vehicle::Pose2;
use util::KeyedRng;

/// A traffic vehicle as the scene gives it, after the episode's jitter.
#[derive(Clone, Debug)]
pub struct TrafficVehicle {
    /// Lateral offset of its centre (m, + left).
    pub d: f64,
    /// Arc length of its centre at t = 0 (m).
    pub start_s: f64,
    /// Drives toward decreasing s.
    pub oncoming: bool,
    /// Piecewise-linear speed over time, held beyond its ends.
    pub profile: Vec<SpeedPoint>,
    /// Length (m).
    pub length: f64,
    /// Width (m).
    pub width: f64,
    /// Height (m).
    pub height: f64,
}

/// A traffic vehicle's state at one instant, as agents and metrics see it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TrafficState {
    /// Geometric centre and heading.
    pub pose: Pose2,
    /// Arc length of the centre (m).
    pub s: f64,
    /// Lateral offset of the centre (m, + left).
    pub d: f64,
    /// Signed speed along s (m/s): negative for oncoming traffic.
    pub speed_s: f64,
    /// Length (m).
    pub length: f64,
    /// Width (m).
    pub width: f64,
    /// Height (m).
    pub height: f64,
}

impl TrafficVehicle {
    /// Distance covered after `t` seconds: the integral of the profile.
    fn distance(&self, t: f64) -> f64 {
        let p = &self.profile;
        let t = t.max(0.0);
        let mut dist = p[0].v * t.min(p[0].t);
        for w in p.windows(2) {
            let (a, b) = (w[0], w[1]);
            if t <= a.t {
                break;
            }
            let te = t.min(b.t);
            let ve = a.v + (b.v - a.v) * (te - a.t) / (b.t - a.t);
            dist += 0.5 * (a.v + ve) * (te - a.t);
        }
        let last = p[p.len() - 1];
        dist + last.v * (t - last.t).max(0.0)
    }

    fn speed(&self, t: f64) -> f64 {
        let p = &self.profile;
        if t <= p[0].t {
            return p[0].v;
        }
        for w in p.windows(2) {
            if t <= w[1].t {
                return w[0].v + (w[1].v - w[0].v) * (t - w[0].t) / (w[1].t - w[0].t);
            }
        }
        p[p.len() - 1].v
    }

    /// Where the vehicle is at time `t` (s) on `road`.
    pub fn state(&self, road: &Road, t: f64) -> TrafficState {
        let sign = if self.oncoming { -1.0 } else { 1.0 };
        let s = self.start_s + sign * self.distance(t);
        let (x, y) = road.to_xy(s, self.d);
        let heading = road.center(s).heading + if self.oncoming { std::f64::consts::PI } else { 0.0 };
        TrafficState {
            pose: Pose2 { x, y, yaw: heading },
            s,
            d: self.d,
            speed_s: sign * self.speed(t),
            length: self.length,
            width: self.width,
            height: self.height,
        }
    }

    /// The body as a box at time `t`.
    pub fn shape(&self, road: &Road, t: f64) -> Shape {
        let st = self.state(road, t);
        Shape::Cuboid {
            center: Vec3::new(st.pose.x as f32, st.pose.y as f32, (road.height(st.s) + self.height / 2.0) as f32),
            half: Vec3::new((self.length / 2.0) as f32, (self.width / 2.0) as f32, (self.height / 2.0) as f32),
            yaw: st.pose.yaw as f32,
        }
    }

    /// Highest speed over the profile (m/s).
    pub fn max_speed(&self) -> f64 {
        self.profile.iter().map(|p| p.v).fold(0.0, f64::max)
    }
}

/// The scene's traffic for one episode: start positions jittered by the
/// episode seed.
pub fn traffic(scene: &Scene, episode_seed: u64) -> Vec<TrafficVehicle> {
    scene
        .spec
        .traffic
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let mut rng = KeyedRng::new(&[scene.spec.seed, episode_seed, 0x7AFF1C, i as u64]);
            let jitter = if t.start_jitter > 0.0 { rng.range(-t.start_jitter, t.start_jitter) } else { 0.0 };
            let profile = match (&t.profile, t.speed) {
                (Some(p), _) => p.clone(),
                (None, v) => vec![SpeedPoint { t: 0.0, v: v.unwrap_or(0.0) }],
            };
            TrafficVehicle {
                d: t.d.unwrap_or_else(|| scene.road.lane_center(t.lane)),
                start_s: t.start_s + jitter,
                oncoming: t.oncoming,
                profile,
                length: t.length,
                width: t.width,
                height: t.height,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profile_integrates_piecewise_linear_speed() {
        let v = TrafficVehicle {
            d: 0.0,
            start_s: 0.0,
            oncoming: false,
            profile: vec![SpeedPoint { t: 0.0, v: 0.0 }, SpeedPoint { t: 10.0, v: 4.0 }],
            length: 4.5,
            width: 1.9,
            height: 1.6,
        };
        assert!((v.distance(10.0) - 20.0).abs() < 1e-9);
        assert!((v.distance(12.0) - 28.0).abs() < 1e-9);
        assert!((v.distance(5.0) - 5.0).abs() < 1e-9);
        assert!((v.speed(5.0) - 2.0).abs() < 1e-9);
    }
}
