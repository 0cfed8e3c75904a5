//! `view-ranker`: chooses where to drive by the drift its ranker predicts at
//! candidate offsets across the road, not by where the features are. The
//! current sweep, in the world, is seen again from each candidate offset
//! (the sensor moved across the road, its attitude kept) and re-projected
//! into a range image; the drift ranker scores each view, and the planner
//! takes the car to the best candidate, which it keeps until another scores
//! better by a margin (hysteresis: no weaving on the scores' noise).
//!
//! A view from elsewhere lacks what the sensor could not see from where it
//! is: the ranker is asked about images with such holes, which it was not
//! trained on (docs/notes/2026-12-24-where-ours-loses-the-headroom.md has
//! what choosing by the ranker gains on real images of every offset).

use std::time::Instant;

use ranker::inference::network::R_MAX;
use ranker::{DriftRanker, RangeImage};

use crate::candidates::{choice_telemetry, held_or_best};
use crate::planned::FeatureSource;
use crate::{Observation, Telemetry};

/// Candidate offsets (m, + left of the centre line): the oracle's grid.
pub const CANDIDATES_M: [f64; 9] = [-5.0, -3.75, -2.5, -1.25, 0.0, 1.25, 2.5, 3.75, 5.0];
/// Views scored per frame: all candidates are scored again every
/// `CANDIDATES_M.len() / VIEWS_PER_FRAME` frames, so that a frame's cost
/// stays flat.
pub const VIEWS_PER_FRAME: usize = 3;

/// The perception of `view-ranker`.
pub struct ViewRanker {
    ranker: DriftRanker,
    /// How much better (in rank units) another candidate must score than
    /// the one driven to before the target moves.
    pub margin: f32,
    /// The latest score of each candidate, `None` before its first view.
    scores: [Option<f32>; CANDIDATES_M.len()],
    /// The candidate to score next.
    next: usize,
    /// The candidate driven to, once every candidate has a score.
    target: Option<usize>,
}

/// Rank units of hysteresis by default (`ViewRanker::margin`): of 0.25,
/// 0.5, 1 and 2, the margin of least drift against `vc` on the ten hand-made
/// training scenes, 2 seeds (`studies/view_ranker_margin.rs`,
/// docs/notes/2026-12-24-view-ranker.md).
pub const MARGIN: f32 = 1.0;

impl ViewRanker {
    /// A perception with `ranker` and the default margin.
    pub fn new(ranker: DriftRanker) -> Self {
        Self { ranker, margin: MARGIN, scores: [None; CANDIDATES_M.len()], next: 0, target: None }
    }

    /// The range images of the sweep seen from lateral offsets `offsets_m`
    /// (m, Frenet d), the network's input each.
    fn views(obs: &Observation, offsets_m: &[f64]) -> Vec<Vec<f32>> {
        let scan = obs.scan;
        // Every return in the world, through the pose its column fired from.
        let rotations: Vec<[[f64; 3]; 3]> = scan.column_pose.iter().map(|p| p.rotation()).collect();
        let world: Vec<[f64; 3]> = (0..scan.range.len())
            .filter(|&i| scan.has_return(i))
            .map(|i| {
                let c = i % scan.columns;
                scan.column_pose[c].to_world_with(&rotations[c], scan.points[i].map(f64::from))
            })
            .collect();
        let end = scan.column_pose[scan.columns - 1];
        let r = rotations[scan.columns - 1];
        let heading = obs.road.center(obs.ego.s).heading;
        let left = [-heading.sin(), heading.cos()];
        offsets_m
            .iter()
            .map(|&offset| {
                // The sensor moved across the road to the offset, attitude kept.
                let shift = offset - obs.ego.d;
                let o = [end.x + shift * left[0], end.y + shift * left[1], end.z];
                let seen = world.iter().map(|p| {
                    let d = [p[0] - o[0], p[1] - o[1], p[2] - o[2]];
                    // R^T d: the world offset in the sensor's axes.
                    [0, 1, 2].map(|j| r[0][j] * d[0] + r[1][j] * d[1] + r[2][j] * d[2])
                });
                RangeImage::vlp16().project(seen).normalized(R_MAX)
            })
            .collect()
    }
}

impl FeatureSource for ViewRanker {
    fn name(&self) -> &'static str {
        crate::AgentKind::ViewRanker.name()
    }

    fn reset(&mut self) {
        (self.scores, self.next, self.target) = ([None; CANDIDATES_M.len()], 0, None);
    }

    fn y_feat(&mut self, obs: &Observation) -> (f64, Telemetry) {
        let t = Instant::now();
        // The next few candidates, round the grid.
        let which: Vec<usize> = (0..VIEWS_PER_FRAME).map(|j| (self.next + j) % CANDIDATES_M.len()).collect();
        self.next = (self.next + VIEWS_PER_FRAME) % CANDIDATES_M.len();
        let views = Self::views(obs, &which.iter().map(|&k| CANDIDATES_M[k]).collect::<Vec<f64>>());
        let refs: Vec<&[f32]> = views.iter().map(|v| v.as_slice()).collect();
        for (&k, z) in which.iter().zip(self.ranker.rank(&refs)) {
            self.scores[k] = Some(z);
        }
        // Once every candidate has a score: the best, unless the one driven
        // to is within the margin of it.
        if let Some(scores) = self.scores.iter().copied().collect::<Option<Vec<f32>>>() {
            self.target = held_or_best(self.target, &scores, self.margin);
        }
        let y_feat = self.target.map_or(obs.lane_d, |k| CANDIDATES_M[k]);
        (y_feat, choice_telemetry("view", &CANDIDATES_M, &self.scores, y_feat, t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sim::{Scene, World};

    /// The view from where the car is is the scan's own range image, but
    /// for the few pixels whose returns the re-projection merges; a view
    /// from 5 m to the left differs in most pixels.
    #[test]
    fn a_view_from_another_offset_sees_the_world_from_there() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/scenes/short_poles.yaml");
        let scene = Scene::load(&path).unwrap();
        let world = World::new(&scene, 0);
        let scan = world.initial_scan();
        let obs = Observation::of_world(&world, &scan, &[]);
        let raw = crate::ours::range_image_of(&scan).0.normalized(R_MAX);
        let views = ViewRanker::views(&obs, &[obs.ego.d, obs.ego.d + 5.0]);
        let returns = raw.iter().filter(|&&v| v > 0.0).count();
        let alike = |v: &[f32]| raw.iter().zip(v).filter(|(a, b)| **a > 0.0 && (**a - **b).abs() < 0.01).count();
        assert!(alike(&views[0]) as f64 > 0.9 * returns as f64, "{} of {returns}", alike(&views[0]));
        assert!((alike(&views[1]) as f64) < 0.5 * returns as f64, "{} of {returns}", alike(&views[1]));
    }
}
