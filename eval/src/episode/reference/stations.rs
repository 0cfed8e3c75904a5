//! The perception oracle: the planner of `ladfn` and `ours` given, at each
//! station, the offset that a dataset's labels say drifts least over the
//! stretch ahead (the mean of the label over its seeds). It perceives
//! nothing; it says how much of the headroom a perfect perception of the
//! labels would take, through the same planner, so that what `ours` loses
//! can be told apart: in its perception or downstream of it.

use std::collections::BTreeMap;

use agents::planned::{FeatureSource, PlannerAgent};
use agents::{Observation, Telemetry};
use anyhow::{bail, Result};
use ranker::dataset::Manifest;
use sim::Scene;

use crate::episode::lateral::check_lateral_offset;

/// One scene's stations: (s of the station (m), the offset of least mean
/// label there (m)), in order along the road.
#[derive(Clone, Debug, PartialEq)]
pub struct StationTargets {
    /// (s, offset), s increasing.
    pub stations: Vec<(f64, f64)>,
}

impl StationTargets {
    /// Per scene of `data`, each station's offset of least mean drift over
    /// the seeds (of the offsets driven at it on every seed that kept it),
    /// for the scenes in `scenes`; refuses a scene the dataset lacks or an
    /// offset off the scene's road.
    pub fn of_dataset(data: &Manifest, scenes: &[std::sync::Arc<Scene>]) -> Result<BTreeMap<String, StationTargets>> {
        let mut out = BTreeMap::new();
        for scene in scenes {
            // (station) -> (offset bits) -> (sum of labels, count, sum of s)
            let mut at: BTreeMap<u32, BTreeMap<u64, (f64, usize, f64)>> = BTreeMap::new();
            for s in data.samples.iter().filter(|s| s.scene == scene.name) {
                let e = at.entry(s.station).or_default().entry(s.offset_m.to_bits()).or_insert((0.0, 0, 0.0));
                (e.0, e.1, e.2) = (e.0 + s.drift_m, e.1 + 1, e.2 + s.s_m);
            }
            if at.is_empty() {
                bail!("the dataset has no station of scene `{}`", scene.name);
            }
            let mut stations = Vec::with_capacity(at.len());
            for offsets in at.values() {
                let most = offsets.values().map(|e| e.1).max().unwrap_or(0);
                let (bits, e) = offsets
                    .iter()
                    .filter(|(_, e)| e.1 == most)
                    .min_by(|a, b| (a.1 .0 / a.1 .1 as f64).total_cmp(&(b.1 .0 / b.1 .1 as f64)))
                    .expect("a station has an offset");
                let offset = f64::from_bits(*bits);
                check_lateral_offset(scene, offset)?;
                stations.push((e.2 / e.1 as f64, offset));
            }
            stations.sort_by(|a, b| a.0.total_cmp(&b.0));
            out.insert(scene.name.clone(), StationTargets { stations });
        }
        Ok(out)
    }

    /// The offset of the last station the ego has reached at `s` (m); the
    /// first station's before it.
    pub fn offset_at(&self, s: f64) -> f64 {
        let reached = self.stations.partition_point(|st| st.0 <= s);
        self.stations[reached.saturating_sub(1)].1
    }
}

/// The perception of the oracle: the offset of the station reached.
pub struct StationSource(std::sync::Arc<StationTargets>);

impl FeatureSource for StationSource {
    fn name(&self) -> &'static str {
        "perception-oracle"
    }

    fn y_feat(&mut self, obs: &Observation) -> (f64, Telemetry) {
        (self.0.offset_at(obs.ego.s), Telemetry::default())
    }
}

/// The perception oracle: the episodes' planner toward `targets`.
pub fn station_oracle(targets: std::sync::Arc<StationTargets>) -> PlannerAgent<StationSource> {
    PlannerAgent::for_episodes(StationSource(targets))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_target_is_the_last_reached_stations() {
        let t = StationTargets { stations: vec![(10.0, -2.5), (12.0, 0.0), (14.0, 2.5)] };
        assert_eq!([t.offset_at(0.0), t.offset_at(10.0), t.offset_at(13.9), t.offset_at(99.0)], [-2.5, -2.5, 0.0, 2.5]);
    }
}
