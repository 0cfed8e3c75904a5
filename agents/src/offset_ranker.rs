//! `offset-ranker`: chooses where to drive from the sweep as it is, by a
//! network that scores each candidate offset across the road
//! (`ranker::inference::offset_head`), trained on the labels of every
//! offset at the dataset's stations. No view from elsewhere is synthesised:
//! the network learns what a roadside seen from here says about driving
//! there. The scores are smoothed over about a second (the label is the
//! drift over the 20 m ahead, several seconds of road at the benchmark's
//! speeds), and the planner
//! of `ladfn` and `ours` takes the car to the best candidate, held until
//! another scores better by a margin (no weaving on the scores' noise).

use std::time::Instant;

use ranker::inference::network::R_MAX;
use ranker::{OffsetRanker, OffsetScores, OFFSET_CANDIDATES_M};

use crate::candidates::{choice_telemetry, held_or_best};
use crate::planned::FeatureSource;
use crate::{Observation, Telemetry};

/// Time constant of the scores' smoothing (s): as `ours`'s y_feat's.
pub const SMOOTHING_S: f64 = 1.0;

/// How much better (in score units; sigmoid(margin) is the network's
/// probability that the new candidate drifts less) another candidate must
/// score than the one driven to before the target moves. Chosen on the
/// hand-made training scenes (docs/notes/2026-12-25-offset-ranker.md).
pub const MARGIN: f32 = 1.0;

/// The perception of `offset-ranker`.
pub struct OffsetChoice {
    ranker: OffsetRanker,
    /// See [`MARGIN`].
    pub margin: f32,
    /// The candidates' scores, smoothed, and the time of the last.
    smoothed: Option<(OffsetScores, f64)>,
    /// The candidate driven to.
    target: Option<usize>,
}

impl OffsetChoice {
    /// A perception with `ranker` and the default margin.
    pub fn new(ranker: OffsetRanker) -> Self {
        Self { ranker, margin: MARGIN, smoothed: None, target: None }
    }
}

impl FeatureSource for OffsetChoice {
    fn name(&self) -> &'static str {
        crate::AgentKind::OffsetRanker.name()
    }

    fn reset(&mut self) {
        (self.smoothed, self.target) = (None, None);
    }

    fn y_feat(&mut self, obs: &Observation) -> (f64, Telemetry) {
        let t = Instant::now();
        let image = crate::ours::range_image_of(obs.scan).0.normalized(R_MAX);
        let now = self.ranker.scores(&[&image])[0];
        // First-order smoothing over the time since the last frame.
        let scores = match self.smoothed {
            Some((mut s, at)) => {
                let a = 1.0 - (-(obs.time - at).max(0.0) / SMOOTHING_S).exp() as f32;
                for (s, n) in s.iter_mut().zip(now) {
                    *s += a * (n - *s);
                }
                s
            }
            None => now,
        };
        self.smoothed = Some((scores, obs.time));
        // The best, unless the one driven to is within the margin of it.
        self.target = held_or_best(self.target, &scores, self.margin);
        let y_feat = self.target.map_or(obs.lane_d, |k| OFFSET_CANDIDATES_M[k]);
        (y_feat, choice_telemetry("offset", &OFFSET_CANDIDATES_M, &scores.map(Some), y_feat, t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sim::{Scene, World};

    /// The target stays while no candidate beats it by the margin, and the
    /// smoothing keeps one frame's scores from moving it.
    #[test]
    fn the_target_holds_within_the_margin() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/scenes/short_poles.yaml");
        let scene = Scene::load(&path).unwrap();
        let world = World::new(&scene, 0);
        let scan = world.initial_scan();
        let obs = Observation::of_world(&world, &scan, &[]);
        let ranker = OffsetRanker::untrained(2);
        let mut choice = OffsetChoice::new(ranker.clone());
        let (first, telemetry) = choice.y_feat(&obs);
        assert!(OFFSET_CANDIDATES_M.contains(&first));
        assert_eq!(telemetry.scalars.len(), OFFSET_CANDIDATES_M.len() + 1);
        // An unbeatable margin: the target never moves, whatever the scores.
        choice.margin = f32::INFINITY;
        choice.target = Some(0);
        assert_eq!(choice.y_feat(&obs).0, OFFSET_CANDIDATES_M[0]);
        // No margin: the best of the same scan's (smoothed) scores.
        choice.margin = 0.0;
        let z = ranker.scores(&[&crate::ours::range_image_of(&scan).0.normalized(R_MAX)])[0];
        let best = (0..z.len()).max_by(|&a, &b| z[a].total_cmp(&z[b]).then(b.cmp(&a))).unwrap();
        assert_eq!(choice.y_feat(&obs).0, OFFSET_CANDIDATES_M[best]);
    }
}
