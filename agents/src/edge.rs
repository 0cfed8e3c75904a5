//! `ladfn`: the LADFN-like edge heuristic. LOAM's sharp edge points of the
//! current sweep (the odometry's own feature extraction), counted on each
//! side of the road within a window ahead; the side with more wins, and the
//! mean lateral offset of its edges is the planner's y_feat.

use odometry::features::{extract, FeatureConfig};

use crate::lidar_input::sweep_of;
use crate::planned::FeatureSource;
use crate::{Observation, Telemetry};

/// The window ahead of the rear axle in which edges count (m along s).
pub const WINDOW_AHEAD: (f64, f64) = (0.0, 30.0);

/// `ladfn`'s perception: the side of the road with more LOAM edge points.
#[derive(Default)]
pub struct EdgeCount {
    config: FeatureConfig,
    /// The side chosen last, kept when neither side has edges.
    last: Option<f64>,
}

impl FeatureSource for EdgeCount {
    fn name(&self) -> &'static str {
        crate::AgentKind::Ladfn.name()
    }

    fn reset(&mut self) {
        self.last = None;
    }

    fn y_feat(&mut self, obs: &Observation) -> (f64, Telemetry) {
        let scan = obs.scan;
        let features = extract(&sweep_of(scan), &self.config);
        let (mut left, mut right) = (Vec::new(), Vec::new());
        let mut points = Vec::new();
        for f in &features.sharp {
            // Into the world through the column's pose (control uses ground
            // truth, as in the paper), then into the Frenet frame.
            let w = scan.column_pose[f.column as usize].to_world([f.p.x, f.p.y, f.p.z]);
            let (s, d) = obs.road.to_frenet(w[0], w[1]);
            let ahead = s - obs.ego.s;
            if ahead < WINDOW_AHEAD.0 || ahead > WINDOW_AHEAD.1 {
                continue;
            }
            points.push(w);
            if d >= 0.0 {
                left.push(d)
            } else {
                right.push(d)
            }
        }
        let side = if left.len() >= right.len() { &left } else { &right };
        let y_feat = if side.is_empty() {
            self.last.unwrap_or(obs.lane_d)
        } else {
            side.iter().sum::<f64>() / side.len() as f64
        };
        self.last = Some(y_feat);
        let telemetry = Telemetry {
            scalars: vec![("edges_left".into(), left.len() as f64), ("edges_right".into(), right.len() as f64)],
            points: vec![("ladfn/edges", points)],
            ..Telemetry::default()
        };
        (y_feat, telemetry)
    }
}
