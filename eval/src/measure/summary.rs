//! The summary of a run: one row per (scene, agent) over its seeds, as
//! Markdown, CSV (one row per episode) and JSON. Built only from the
//! episodes' metrics, so `drbench report` rebuilds exactly what `run` wrote.

use std::fmt::Write as _;
use std::path::Path;

use agents::AgentKind;
use anyhow::Result;
use serde::Serialize;

use crate::measure::comparison::{self, PooledComparison, SceneComparison};
use crate::measure::groups::{GroupRow, Spread, SummaryOptions};
use crate::measure::metrics::EpisodeMetrics;
use util::write_atomic;

/// A run's summary: per (scene, agent), per scene, and every episode.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Per (scene, agent), over seeds.
    pub groups: Vec<GroupRow>,
    /// How the agents are compared.
    pub options: SummaryOptions,
    /// Per scene, the agents against the baselines.
    pub comparisons: Vec<SceneComparison>,
    /// The changes pooled over the static and the traffic scenes.
    pub pooled: Vec<PooledComparison>,
    /// Every episode's metrics.
    pub episodes: Vec<EpisodeMetrics>,
}

/// `text` as one CSV field: quoted, with quotes doubled, when it holds a
/// comma, a quote or a line break.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// A scene name with its runs of digits compared as numbers, so that
/// `pole_spacing_4m` comes before `pole_spacing_10m`.
fn natural_key(name: &str) -> Vec<(String, u64)> {
    let mut out = Vec::new();
    let mut rest = name;
    while !rest.is_empty() {
        let text_len = rest.find(|c: char| c.is_ascii_digit()).unwrap_or(rest.len());
        let (text, tail) = rest.split_at(text_len);
        let digits_len = tail.find(|c: char| !c.is_ascii_digit()).unwrap_or(tail.len());
        let (digits, tail) = tail.split_at(digits_len);
        out.push((text.to_string(), digits.parse().unwrap_or(0)));
        rest = tail;
    }
    out
}

/// The agents of `groups` in the order tables show them: the roster's
/// built-ins first, then the others by name.
fn agent_order(groups: &[GroupRow]) -> Vec<String> {
    let mut agents: Vec<String> = Vec::new();
    for known in AgentKind::ALL.iter().map(|a| a.to_string()).chain(groups.iter().map(|g| g.agent.clone())) {
        if groups.iter().any(|g| g.agent == known) && !agents.contains(&known) {
            agents.push(known);
        }
    }
    agents
}

impl Summary {
    /// Groups episodes by (scene, agent); the input order does not matter.
    pub fn new(mut episodes: Vec<EpisodeMetrics>, options: &SummaryOptions) -> Summary {
        episodes.sort_by(|a, b| {
            natural_key(&a.scene).cmp(&natural_key(&b.scene)).then((&a.agent, a.seed).cmp(&(&b.agent, b.seed)))
        });
        let mut groups: Vec<GroupRow> = Vec::new();
        for all in episodes.chunk_by(|a, b| a.scene == b.scene && a.agent == b.agent) {
            let chunk: Vec<&EpisodeMetrics> = all.iter().filter(|m| m.failure.is_none()).collect();
            let drl: Vec<f64> = chunk.iter().map(|m| m.drl_m).collect();
            let over = |f: fn(&EpisodeMetrics) -> f64| Spread::of(&chunk.iter().map(|m| f(m)).collect::<Vec<_>>());
            let finish: Vec<f64> = chunk.iter().filter_map(|m| m.time_to_finish_s).collect();
            let run_length = all[0].run_length_m;
            let drl_mean = Spread::of(&drl).mean;
            groups.push(GroupRow {
                scene: all[0].scene.clone(),
                agent: all[0].agent.clone(),
                episodes: all.len(),
                finished: chunk.iter().filter(|m| m.finished).count(),
                failed: all.len() - chunk.len(),
                ape_xy_mean_m: over(|m| m.ape_xy_m.mean),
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
        let order = agent_order(&groups);
        let comparisons = comparison::comparisons(&groups, &episodes, &order, options);
        let pooled = comparison::pooled(&comparisons, &episodes, &order, options);
        Summary { options: options.clone(), comparisons, pooled, groups, episodes }
    }

    /// The agents in the order the tables show them.
    pub fn agents(&self) -> Vec<String> {
        agent_order(&self.groups)
    }

    /// The paper's Fig. 7 numbers as a table: APE per scene and agent, and
    /// the changes of ours with their intervals; then the pooled changes
    /// over static and traffic scenes.
    pub fn comparison_markdown(&self) -> String {
        comparison::markdown(&self.comparisons, &self.pooled, &self.agents(), &self.options)
    }

    /// The full per-(scene, agent) table.
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "| scene | agent | episodes | finished | APE xy (m) | APE 3D (m) | APE 3D RMSE (m) | RPE 10 m (m) | drift | DRL (m) | DRL excess | collisions | min clearance (m) | road departures | time to finish (s) |");
        let _ = writeln!(s, "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
        for g in &self.groups {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {:.3} ± {:.3} | {:.3} ± {:.3} | {:.3} ± {:.3} | {:.3} | {:.2}% | {:.2} ± {:.2} | {:+.2}% | {} | {} | {} | {:.1} ± {:.1} |",
                g.scene,
                g.agent,
                g.episodes,
                g.finished,
                g.ape_xy_mean_m.mean,
                g.ape_xy_mean_m.std,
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

    /// Every episode's metrics as CSV, one line each.
    pub fn csv(&self) -> String {
        let mut s = String::from("scene,agent,seed,finished,frames,run_length_m,progress_m,drl_m,ape_xy_mean_m,ape_mean_m,ape_rmse_m,ape_median_m,ape_max_m,ape_std_m,ape_aligned_rmse_m,rpe_10m_mean_m,final_error_m,drift_pct,median_min_eigenvalue,collisions,min_traffic_clearance_m,road_departures,time_off_road_s,time_to_finish_s,mean_speed_mps,max_abs_d_m,failure\n");
        for m in &self.episodes {
            let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                m.scene,
                m.agent,
                m.seed,
                m.finished,
                m.frames,
                m.run_length_m,
                m.progress_m,
                m.drl_m,
                m.ape_xy_m.mean,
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
                csv_field(m.failure.as_deref().unwrap_or("")),
            );
        }
        s
    }

    /// summary.md: the comparison, the full table, and the figures.
    pub fn report_markdown(&self) -> String {
        let mut md = format!("# drbench summary\n\n{} episodes.\n\n", self.episodes.len());
        let _ = writeln!(md, "## Drift (APE) and control cost (DRL) per scene\n\nMean ± spread over seeds; relative changes are of the means (negative: the agent lower than the baseline), with their 95% intervals.\n\n{}", self.comparison_markdown());
        let _ = writeln!(md, "## Every (scene, agent)\n\n{}", self.markdown());
        let failed: Vec<&EpisodeMetrics> = self.episodes.iter().filter(|m| m.failure.is_some()).collect();
        if !failed.is_empty() {
            let _ = writeln!(md, "## Failed episodes\n\nEnded by their agent's fault; left out of the means above.\n");
            for m in failed {
                let _ =
                    writeln!(md, "- {}/{}-seed{}: {}", m.scene, m.agent, m.seed, m.failure.as_deref().unwrap_or(""));
            }
            md.push('\n');
        }
        let _ = writeln!(md, "## Figures\n");
        let _ = writeln!(md, "![APE against DRL](plots/ape_vs_drl.png)\n");
        if self.comparisons.iter().any(|c| c.headroom.is_some()) {
            let _ = writeln!(md, "![The headroom and each agent's gain](plots/headroom.png)\n");
        }
        if self.episodes.iter().any(|m| m.pole_spacing_m.is_some()) {
            let _ = writeln!(md, "![APE against pole density](plots/ape_vs_pole_density.png)\n");
        }
        for c in &self.comparisons {
            let _ = writeln!(md, "![{0}](plots/paths_{0}.png)\n", c.scene);
        }
        md
    }

    /// Writes summary.md, summary.csv and summary.json into `dir`.
    pub fn write(&self, dir: &Path) -> Result<()> {
        let md = self.report_markdown();
        write_atomic(&dir.join("summary.md"), md.as_bytes())?;
        write_atomic(&dir.join("summary.csv"), self.csv().as_bytes())?;
        write_atomic(&dir.join("summary.json"), serde_json::to_string_pretty(self)?.as_bytes())?;
        Ok(())
    }
}
