//! The summary of a run: one row per (scene, agent) over its seeds, as
//! Markdown, CSV (one row per episode) and JSON. Built only from the
//! episodes' metrics, so `drbench report` rebuilds exactly what `run` wrote.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;
use serde::Serialize;

use crate::episode::EpisodeMetrics;
use crate::output::write_atomic;

/// Mean and population standard deviation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Spread {
    pub mean: f64,
    pub std: f64,
}

impl Spread {
    pub fn of(v: &[f64]) -> Spread {
        let s = crate::drift::ErrorStats::of(v);
        Spread { mean: s.mean, std: s.std }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GroupRow {
    pub scene: String,
    pub agent: String,
    pub episodes: usize,
    pub finished: usize,
    /// Per-episode APE mean and RMSE (no alignment), RPE over 10 m, and the
    /// final error in percent of the distance: mean and spread over seeds.
    pub ape_mean_m: Spread,
    pub ape_rmse_m: Spread,
    pub rpe_10m_m: Spread,
    pub drift_pct: Spread,
    pub drl_m: Spread,
    pub run_length_m: f64,
    /// DRL relative to the run length, minus one (percent): the detour.
    pub drl_excess_pct: f64,
    pub collisions: u32,
    pub min_traffic_clearance_m: Option<f64>,
    pub road_departures: u32,
    pub time_to_finish_s: Spread,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub groups: Vec<GroupRow>,
    pub episodes: Vec<EpisodeMetrics>,
}

impl Summary {
    /// Groups episodes by (scene, agent); the input order does not matter.
    pub fn new(mut episodes: Vec<EpisodeMetrics>) -> Summary {
        episodes.sort_by(|a, b| (&a.scene, &a.agent, a.seed).cmp(&(&b.scene, &b.agent, b.seed)));
        let mut groups: Vec<GroupRow> = Vec::new();
        for chunk in episodes.chunk_by(|a, b| a.scene == b.scene && a.agent == b.agent) {
            let drl: Vec<f64> = chunk.iter().map(|m| m.drl_m).collect();
            let over = |f: fn(&EpisodeMetrics) -> f64| Spread::of(&chunk.iter().map(f).collect::<Vec<_>>());
            let finish: Vec<f64> = chunk.iter().filter_map(|m| m.time_to_finish_s).collect();
            let run_length = chunk[0].run_length_m;
            let drl_mean = Spread::of(&drl).mean;
            groups.push(GroupRow {
                scene: chunk[0].scene.clone(),
                agent: chunk[0].agent.clone(),
                episodes: chunk.len(),
                finished: chunk.iter().filter(|m| m.finished).count(),
                ape_mean_m: over(|m| m.ape_m.mean),
                ape_rmse_m: over(|m| m.ape_m.rmse),
                rpe_10m_m: over(|m| m.rpe_10m_m.mean),
                drift_pct: over(|m| m.drift_pct),
                drl_m: Spread::of(&drl),
                run_length_m: run_length,
                drl_excess_pct: 100.0 * (drl_mean / run_length - 1.0),
                collisions: chunk.iter().map(|m| m.collisions).sum(),
                min_traffic_clearance_m: chunk.iter().filter_map(|m| m.min_traffic_clearance_m).reduce(f64::min),
                road_departures: chunk.iter().map(|m| m.road_departures).sum(),
                time_to_finish_s: Spread::of(&finish),
            });
        }
        Summary { groups, episodes }
    }

    pub fn markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "| scene | agent | episodes | finished | APE mean (m) | APE RMSE (m) | RPE 10 m (m) | drift | DRL (m) | DRL excess | collisions | min clearance (m) | road departures | time to finish (s) |");
        let _ = writeln!(s, "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
        for g in &self.groups {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {:.3} ± {:.3} | {:.3} ± {:.3} | {:.3} | {:.2}% | {:.2} ± {:.2} | {:+.2}% | {} | {} | {} | {:.1} ± {:.1} |",
                g.scene,
                g.agent,
                g.episodes,
                g.finished,
                g.ape_mean_m.mean,
                g.ape_mean_m.std,
                g.ape_rmse_m.mean,
                g.ape_rmse_m.std,
                g.rpe_10m_m.mean,
                g.drift_pct.mean,
                g.drl_m.mean,
                g.drl_m.std,
                g.drl_excess_pct,
                g.collisions,
                g.min_traffic_clearance_m.map_or("-".into(), |c| format!("{c:.2}")),
                g.road_departures,
                g.time_to_finish_s.mean,
                g.time_to_finish_s.std,
            );
        }
        s
    }

    pub fn csv(&self) -> String {
        let mut s = String::from("scene,agent,seed,finished,frames,run_length_m,progress_m,drl_m,ape_mean_m,ape_rmse_m,ape_median_m,ape_max_m,ape_std_m,ape_aligned_rmse_m,rpe_10m_mean_m,final_error_m,drift_pct,median_min_eigenvalue,collisions,min_traffic_clearance_m,road_departures,time_off_road_s,time_to_finish_s,mean_speed_mps,max_abs_d_m\n");
        for m in &self.episodes {
            let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                m.scene,
                m.agent,
                m.seed,
                m.finished,
                m.frames,
                m.run_length_m,
                m.progress_m,
                m.drl_m,
                m.ape_m.mean,
                m.ape_m.rmse,
                m.ape_m.median,
                m.ape_m.max,
                m.ape_m.std,
                m.ape_aligned_m.rmse,
                m.rpe_10m_m.mean,
                m.final_error_m,
                m.drift_pct,
                m.median_min_eigenvalue,
                m.collisions,
                opt(m.min_traffic_clearance_m),
                m.road_departures,
                m.time_off_road_s,
                opt(m.time_to_finish_s),
                m.mean_speed_mps,
                m.max_abs_d_m,
            );
        }
        s
    }

    /// Writes summary.md, summary.csv and summary.json into `dir`.
    pub fn write(&self, dir: &Path) -> Result<()> {
        let md = format!("# drbench summary\n\n{} episodes.\n\n{}", self.episodes.len(), self.markdown());
        write_atomic(&dir.join("summary.md"), md.as_bytes())?;
        write_atomic(&dir.join("summary.csv"), self.csv().as_bytes())?;
        write_atomic(&dir.join("summary.json"), serde_json::to_string_pretty(self)?.as_bytes())?;
        Ok(())
    }
}
