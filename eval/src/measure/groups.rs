//! A (scene, agent)'s episodes summed up: the rows of the summary, which
//! the comparisons between agents read, and how agents are compared.

use serde::Serialize;

/// Mean and population standard deviation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// Population standard deviation.
    pub std: f64,
}

impl Spread {
    /// The spread of `v`.
    pub fn of(v: &[f64]) -> Spread {
        let s = crate::measure::drift::ErrorStats::of(v);
        Spread { mean: s.mean, std: s.std }
    }
}

/// How a summary compares the agents of a run.
#[derive(Clone, Debug, PartialEq, Serialize, clap::Args)]
pub struct SummaryOptions {
    /// Baselines every other agent is compared against, paired by seed;
    /// the first is the one the oracle's headroom is measured from.
    #[arg(long = "baseline", value_name = "AGENT", value_delimiter = ',', default_values_t = ["vc".to_string(), "ladfn".to_string()])]
    pub baselines: Vec<String>,
    /// The reference whose gain over the first baseline is the headroom
    /// (`drbench oracle`, `run --reference`).
    #[arg(long, value_name = "AGENT", default_value = "oracle-offset")]
    pub oracle: String,
}

impl Default for SummaryOptions {
    fn default() -> Self {
        SummaryOptions { baselines: vec!["vc".into(), "ladfn".into()], oracle: "oracle-offset".into() }
    }
}

/// One (scene, agent) over its seeds.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GroupRow {
    /// The scene.
    pub scene: String,
    /// The agent.
    pub agent: String,
    /// Episodes.
    pub episodes: usize,
    /// Episodes that covered the run length.
    pub finished: usize,
    /// Episodes its agent ended by a fault; the means and spreads below
    /// are over the others.
    pub failed: usize,
    /// The headline: APE in the ground plane, mean per episode (no
    /// alignment, m). This and the spreads below are the mean and spread
    /// over seeds.
    pub ape_xy_mean_m: Spread,
    /// APE in 3D, mean per episode (m).
    pub ape_mean_m: Spread,
    /// APE in 3D, RMSE per episode (m).
    pub ape_rmse_m: Spread,
    /// RPE over 10 m (m).
    pub rpe_10m_m: Spread,
    /// Final error in percent of the distance.
    pub drift_pct: Spread,
    /// Distance driven (m).
    pub drl_m: Spread,
    /// Distance to cover (m).
    pub run_length_m: f64,
    /// DRL relative to the run length, minus one (percent): the detour.
    pub drl_excess_pct: f64,
    /// Collision events over all episodes.
    pub collisions: u32,
    /// Smallest clearance to traffic over all episodes (m).
    pub min_traffic_clearance_m: Option<f64>,
    /// Road departures over all episodes.
    pub road_departures: u32,
    /// Time to cover the run length (s).
    pub time_to_finish_s: Spread,
}
