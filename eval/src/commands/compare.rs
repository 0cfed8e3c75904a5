//! `drbench compare BEFORE AFTER`: one agent's drift and control cost in two
//! runs (another model, another build, another parameter), paired by scene
//! and seed. Per (scene, agent) and pooled over each agent's static and
//! traffic scenes, the relative change of the APE (xy) and the DRL with its
//! 95% paired-bootstrap interval and Wilcoxon test, as the summary's `ours`
//! against the baselines. A change whose interval covers 0 is "not
//! distinguishable".

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{bail, Result};
use serde::Serialize;

use crate::io::output::collect_metrics;
use crate::measure::comparison::{ape, drl, has_traffic, key, Measure};
use crate::measure::metrics::EpisodeMetrics;
use crate::measure::stats::{mean_ci95, paired_change, PairedChange};

/// One agent on one scene (or one group of scenes), AFTER against BEFORE.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunChange {
    /// The scene, or "static (pooled)" / "traffic (pooled)".
    pub scene: String,
    /// The agent.
    pub agent: String,
    /// Seeds finished in both runs (summed over scenes when pooled).
    pub pairs: usize,
    /// Mean APE (xy, m) over those seeds in BEFORE and in AFTER (pooled: the
    /// mean over scenes of the scenes' means).
    pub ape_m: (f64, f64),
    /// The APE's change, AFTER against BEFORE.
    pub ape: Option<PairedChange>,
    /// Mean DRL (m) in BEFORE and in AFTER.
    pub drl_m: (f64, f64),
    /// The DRL's change.
    pub drl: Option<PairedChange>,
}

/// The (after, before) episodes of every seed both runs finished for a
/// scene and agent, in seed order.
fn pairs<'a>(
    before: &'a [EpisodeMetrics],
    after: &'a [EpisodeMetrics],
    scene: &str,
    agent: &str,
) -> Vec<(&'a EpisodeMetrics, &'a EpisodeMetrics)> {
    let finished = |runs: &'a [EpisodeMetrics], seed: u64| {
        runs.iter().find(|m| m.scene == scene && m.agent == agent && m.seed == seed && m.failure.is_none())
    };
    let mut seeds: Vec<u64> = after.iter().filter(|m| m.scene == scene && m.agent == agent).map(|m| m.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    seeds.into_iter().filter_map(|s| Some((finished(after, s)?, finished(before, s)?))).collect()
}

/// The mean over strata of each stratum's mean of `measure`, before and after.
fn means(strata: &[Vec<(&EpisodeMetrics, &EpisodeMetrics)>], measure: Measure) -> (f64, f64) {
    let of = |pick: &dyn Fn(&(&EpisodeMetrics, &EpisodeMetrics)) -> f64| {
        let scene_means: Vec<f64> =
            strata.iter().map(|s| mean_ci95(&s.iter().map(pick).collect::<Vec<_>>()).0).collect();
        mean_ci95(&scene_means).0
    };
    (of(&|p| measure(p.1)), of(&|p| measure(p.0)))
}

/// One row: the (scene, agent) `keys` pooled, each a stratum; `None` when
/// no seed was finished in both runs.
fn row(
    scene: &str,
    agent: &str,
    keys: &[&(String, String)],
    before: &[EpisodeMetrics],
    after: &[EpisodeMetrics],
) -> Option<RunChange> {
    let strata: Vec<_> = keys.iter().map(|(s, a)| pairs(before, after, s, a)).filter(|p| !p.is_empty()).collect();
    if strata.is_empty() {
        return None;
    }
    let change = |measure: Measure, what: &str| {
        let values: Vec<Vec<(f64, f64)>> =
            strata.iter().map(|s| s.iter().map(|(a, b)| (measure(a), measure(b))).collect()).collect();
        paired_change(&values, key(&format!("compare/{scene}/{agent}/{what}")))
    };
    Some(RunChange {
        scene: scene.to_string(),
        agent: agent.to_string(),
        pairs: strata.iter().map(Vec::len).sum(),
        ape_m: means(&strata, ape),
        ape: change(ape, "ape"),
        drl_m: means(&strata, drl),
        drl: change(drl, "drl"),
    })
}

/// Every (scene, agent) both runs have a finished seed of, then per agent the
/// static and the traffic scenes pooled (each scene a stratum).
pub fn compare(before: &[EpisodeMetrics], after: &[EpisodeMetrics]) -> Vec<RunChange> {
    let mut keys: Vec<(String, String)> = after.iter().map(|m| (m.scene.clone(), m.agent.clone())).collect();
    keys.sort();
    keys.dedup();
    let mut out: Vec<RunChange> = keys.iter().filter_map(|k| row(&k.0, &k.1, &[k], before, after)).collect();
    let mut agents: Vec<&String> = keys.iter().map(|k| &k.1).collect();
    agents.sort();
    agents.dedup();
    for agent in agents {
        for (group, traffic) in [("static (pooled)", false), ("traffic (pooled)", true)] {
            let of_group: Vec<&(String, String)> =
                keys.iter().filter(|k| &k.1 == agent && has_traffic(after, &k.0) == traffic).collect();
            out.extend(row(group, agent, &of_group, before, after));
        }
    }
    out
}

/// `compare` on two run directories; an error when they share no finished
/// episode.
pub fn compare_runs(before: &Path, after: &Path) -> Result<Vec<RunChange>> {
    let (b, a) = (collect_metrics(before)?, collect_metrics(after)?);
    let rows = compare(&b, &a);
    if rows.is_empty() {
        bail!(
            "{} and {} share no finished episode (the same scene, agent and seed): nothing to compare",
            before.display(),
            after.display()
        );
    }
    Ok(rows)
}

/// The table: a row per (scene, agent), then the pooled rows.
pub fn markdown(rows: &[RunChange], before: &Path, after: &Path) -> String {
    let cell = |c: &Option<PairedChange>| c.as_ref().map_or("-".into(), PairedChange::label);
    let mut s = format!(
        "AFTER = {} against BEFORE = {}, paired by seed; change of the means, 95% paired-bootstrap interval \
         (n.d.: not distinguishable)\n\n",
        after.display(),
        before.display()
    );
    s.push_str("| scene | agent | pairs | APE xy before (m) | after (m) | APE change | DRL before (m) | after (m) | DRL change |\n");
    s.push_str("|---|---|---:|---:|---:|---|---:|---:|---|\n");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.3} | {:.3} | {} | {:.1} | {:.1} | {} |",
            r.scene,
            r.agent,
            r.pairs,
            r.ape_m.0,
            r.ape_m.1,
            cell(&r.ape),
            r.drl_m.0,
            r.drl_m.1,
            cell(&r.drl)
        );
    }
    s
}
