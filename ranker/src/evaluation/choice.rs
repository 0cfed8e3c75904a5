//! What an offset ranker's choices are worth on a dataset: at each image,
//! the candidate it scores best, and the station's label there, against the
//! centre line's, the best single offset's and the station's best offset's.
//! This is the drift a car would meet choosing from that image alone, before
//! any planner or hysteresis. An image of seed k is priced in the labels
//! over the other seeds, so that no choice is scored on its own drive's
//! noise (`scripts/choose_by_rank.py` prices the drift ranker's choices
//! alike).

use serde::{Deserialize, Serialize};

use std::collections::BTreeMap;

use crate::dataset::{Dataset, Label, Sample};
use crate::inference::offset_head::{candidate_index, CANDIDATES, OFFSET_CANDIDATES_M};
use crate::inference::offset_ranker::OffsetScores;

/// Mean labels over the images that have every candidate's label over
/// other seeds than their own.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ChoiceReport {
    /// Images scored.
    pub images: usize,
    /// The label at the candidate each image scores best.
    pub chosen: f64,
    /// The label at the centre line (offset 0).
    pub centre: f64,
    /// The label of the one offset with the least mean over these images
    /// (chosen on them: optimistic), and that offset (m).
    pub best_fixed: f64,
    /// Its offset (m).
    pub best_fixed_offset_m: f64,
    /// The label at each station's best candidate: the perception oracle.
    pub oracle: f64,
    /// (centre - chosen) / (centre - oracle): the share of the headroom over
    /// the centre line the choices take.
    pub headroom_share: f64,
    /// How often each candidate is chosen, by candidate.
    pub chosen_share: Vec<f64>,
}

/// The report of scores `z` (by image; `None` for images not scored) on
/// `data` under `label`.
pub fn choices(data: &Dataset, z: &[Option<OffsetScores>], label: Label) -> ChoiceReport {
    // The samples of each (scene, station), by candidate.
    let mut at: BTreeMap<(&str, u32), [Vec<&Sample>; CANDIDATES]> = BTreeMap::new();
    for s in &data.manifest.samples {
        if let Some(k) = candidate_index(s.offset_m) {
            at.entry((s.scene.as_str(), s.station)).or_default()[k].push(s);
        }
    }
    let centre = candidate_index(0.0).expect("the centre line is a candidate");
    let (mut chosen, mut at_centre, mut oracle, mut fixed) = (0.0, 0.0, 0.0, [0.0; CANDIDATES]);
    let mut counts = [0usize; CANDIDATES];
    let mut images = 0usize;
    for (sample, scores) in data.manifest.samples.iter().zip(z) {
        let Some(scores) = scores else { continue };
        let station = &at[&(sample.scene.as_str(), sample.station)];
        let others =
            |k: usize| -> Vec<&Sample> { station[k].iter().copied().filter(|s| s.seed != sample.seed).collect() };
        let labels: Option<Vec<f64>> =
            (0..CANDIDATES).map(|k| Some(label.over_seeds(&Some(others(k)).filter(|o| !o.is_empty())?)?.0)).collect();
        let Some(labels) = labels else { continue };
        let best = (0..CANDIDATES).max_by(|&a, &b| scores[a].total_cmp(&scores[b]).then(b.cmp(&a))).unwrap_or(centre);
        chosen += labels[best];
        at_centre += labels[centre];
        oracle += labels.iter().copied().fold(f64::INFINITY, f64::min);
        for (f, l) in fixed.iter_mut().zip(&labels) {
            *f += l;
        }
        counts[best] += 1;
        images += 1;
    }
    let n = images.max(1) as f64;
    let k = (0..CANDIDATES).min_by(|&a, &b| fixed[a].total_cmp(&fixed[b])).unwrap_or(centre);
    let (chosen, centre, oracle) = (chosen / n, at_centre / n, oracle / n);
    ChoiceReport {
        images,
        chosen,
        centre,
        best_fixed: fixed[k] / n,
        best_fixed_offset_m: OFFSET_CANDIDATES_M[k],
        oracle,
        headroom_share: if centre > oracle { (centre - chosen) / (centre - oracle) } else { 0.0 },
        chosen_share: counts.iter().map(|&c| c as f64 / n).collect(),
    }
}
