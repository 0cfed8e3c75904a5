//! Turns a planned trajectory into the ego's (acceleration, steering):
//! the plan's acceleration plus speed feedback, and pure pursuit of a point
//! on the plan through the bicycle model.

use sim::{Control, Road};

use planner::Trajectory;

/// Sample `v` of a trajectory at time `t` (linear between steps).
pub fn sample_at(traj: &Trajectory, v: &[f64], t: f64) -> f64 {
    let h = traj.t[1] - traj.t[0];
    let x = (t / h).clamp(0.0, (traj.t.len() - 1) as f64);
    let i = (x.floor() as usize).min(traj.t.len() - 2);
    v[i] + (v[i + 1] - v[i]) * (x - i as f64)
}

/// The plan's points in world coordinates (z = 0), for telemetry.
pub fn to_world(traj: &Trajectory, road: &Road, ego_s: f64) -> Vec<[f64; 3]> {
    traj.s
        .iter()
        .zip(&traj.d)
        .map(|(s, d)| {
            let (x, y) = road.to_xy(ego_s + s, *d);
            [x, y, 0.05]
        })
        .collect()
}

/// Control that follows `traj` (ego-centred Frenet, s = 0 at the rear axle).
pub fn track(traj: &Trajectory, road: &Road, ego_s: f64, pose: sim::Pose2, speed: f64, wheelbase: f64) -> Control {
    let v_ref = sample_at(traj, &traj.vs, 0.3);
    let accel = sample_at(traj, &traj.as_, 0.1) + 1.0 * (v_ref - speed);
    // Pure pursuit: the first plan point beyond the look-ahead distance.
    let lookahead = (1.5 * speed).max(4.0);
    let Some(k) = traj.s.iter().position(|s| *s >= lookahead).or(traj.s.len().checked_sub(1)) else {
        return Control { accel, steer: 0.0 };
    };
    let (x, y) = road.to_xy(ego_s + traj.s[k], traj.d[k]);
    let (dx, dy) = (x - pose.x, y - pose.y);
    let (sy, cy) = pose.yaw.sin_cos();
    let (lx, ly) = (cy * dx + sy * dy, -sy * dx + cy * dy);
    let dist2 = lx * lx + ly * ly;
    let steer = if dist2 > 1e-6 { (2.0 * wheelbase * ly / dist2).atan() } else { 0.0 };
    Control { accel, steer }
}
