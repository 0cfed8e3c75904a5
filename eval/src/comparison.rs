//! `ours` against the baselines (the paper's Fig. 7 numbers): per scene
//! and pooled over the static and the traffic scenes, the relative change
//! of the APE and the DRL with a 95% paired-bootstrap interval over the
//! seeds and a Wilcoxon signed-rank test over (scene, seed) pairs. A change
//! whose interval covers 0 is "not distinguishable".

use std::fmt::Write as _;

use agents::AgentKind;
use serde::Serialize;

use crate::metrics::EpisodeMetrics;
use crate::stats::{paired_change, PairedChange};
use crate::summary::{GroupRow, Spread};

/// One scene's drift and control cost across agents, and the change of
/// `ours` against each baseline (negative: ours lower).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneComparison {
    /// The scene.
    pub scene: String,
    /// Scenes named `traffic_*` have moving traffic.
    pub traffic: bool,
    /// (agent, APE mean over seeds, its spread, DRL mean, collisions).
    pub agents: Vec<(String, Spread, f64, u32)>,
    /// APE of `ours` against `ladfn`, paired by seed.
    pub ape_ours_vs_ladfn: Option<PairedChange>,
    /// APE of `ours` against `vc`.
    pub ape_ours_vs_vc: Option<PairedChange>,
    /// DRL of `ours` against `ladfn`.
    pub drl_ours_vs_ladfn: Option<PairedChange>,
    /// DRL of `ours` against `vc`.
    pub drl_ours_vs_vc: Option<PairedChange>,
}

/// What a comparison measures of an episode.
pub(crate) type Measure = fn(&EpisodeMetrics) -> f64;

/// The headline drift: APE in the ground plane (m).
pub(crate) fn ape(m: &EpisodeMetrics) -> f64 {
    m.ape_xy_m.mean
}

/// The control cost: distance driven (m).
pub(crate) fn drl(m: &EpisodeMetrics) -> f64 {
    m.drl_m
}

/// Scenes named `traffic_*` have moving traffic; the others are static.
pub(crate) fn has_traffic(scene: &str) -> bool {
    scene.starts_with("traffic_")
}

/// (ours, base) of `measure` for every seed both ran on `scene`.
fn pairs(episodes: &[EpisodeMetrics], scene: &str, base: AgentKind, measure: Measure) -> Vec<(f64, f64)> {
    let of = |agent: AgentKind, seed: u64| {
        episodes
            .iter()
            .find(|m| m.scene == scene && m.agent == agent.name() && m.seed == seed && m.failure.is_none())
            .map(measure)
    };
    let mut seeds: Vec<u64> =
        episodes.iter().filter(|m| m.scene == scene && m.agent == AgentKind::Ours.name()).map(|m| m.seed).collect();
    seeds.sort_unstable();
    seeds.into_iter().filter_map(|s| Some((of(AgentKind::Ours, s)?, of(base, s)?))).collect()
}

/// The bootstrap's key: the comparison's name, so every interval is reproducible.
pub(crate) fn key(what: &str) -> u64 {
    util::fnv1a(what.as_bytes())
}

/// Per scene (in the groups' order), the agents against each other.
pub fn comparisons(groups: &[GroupRow], episodes: &[EpisodeMetrics]) -> Vec<SceneComparison> {
    let mut out = Vec::new();
    for chunk in groups.chunk_by(|a, b| a.scene == b.scene) {
        let scene = chunk[0].scene.as_str();
        let change = |base: AgentKind, name: &str, measure: Measure| {
            paired_change(&[pairs(episodes, scene, base, measure)], key(&format!("{scene}/{name}/{base}")))
        };
        out.push(SceneComparison {
            scene: scene.to_string(),
            traffic: has_traffic(scene),
            agents: chunk.iter().map(|g| (g.agent.clone(), g.ape_xy_mean_m, g.drl_m.mean, g.collisions)).collect(),
            ape_ours_vs_ladfn: change(AgentKind::Ladfn, "ape", ape),
            ape_ours_vs_vc: change(AgentKind::Vc, "ape", ape),
            drl_ours_vs_ladfn: change(AgentKind::Ladfn, "drl", drl),
            drl_ours_vs_vc: change(AgentKind::Vc, "drl", drl),
        });
    }
    out
}

/// The changes of `ours` pooled over a group of scenes, each scene a stratum
/// of the bootstrap.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PooledComparison {
    /// "static" or "traffic".
    pub group: String,
    /// Scenes in the group.
    pub scenes: usize,
    /// APE of `ours` against `ladfn`, paired by (scene, seed).
    pub ape_ours_vs_ladfn: Option<PairedChange>,
    /// APE of `ours` against `vc`.
    pub ape_ours_vs_vc: Option<PairedChange>,
    /// DRL of `ours` against `ladfn`.
    pub drl_ours_vs_ladfn: Option<PairedChange>,
    /// DRL of `ours` against `vc`.
    pub drl_ours_vs_vc: Option<PairedChange>,
}

/// The pooled changes over the static and over the traffic scenes (a group
/// without scenes is left out).
pub fn pooled(comparisons: &[SceneComparison], episodes: &[EpisodeMetrics]) -> Vec<PooledComparison> {
    let mut out = Vec::new();
    for (name, traffic) in [("static", false), ("traffic", true)] {
        let scenes: Vec<&SceneComparison> = comparisons.iter().filter(|c| c.traffic == traffic).collect();
        if scenes.is_empty() {
            continue;
        }
        let change = |base: AgentKind, what: &str, measure: Measure| {
            let strata: Vec<Vec<(f64, f64)>> =
                scenes.iter().map(|c| pairs(episodes, &c.scene, base, measure)).collect();
            paired_change(&strata, key(&format!("{name}/{what}/{base}")))
        };
        out.push(PooledComparison {
            group: name.to_string(),
            scenes: scenes.len(),
            ape_ours_vs_ladfn: change(AgentKind::Ladfn, "ape", ape),
            ape_ours_vs_vc: change(AgentKind::Vc, "ape", ape),
            drl_ours_vs_ladfn: change(AgentKind::Ladfn, "drl", drl),
            drl_ours_vs_vc: change(AgentKind::Vc, "drl", drl),
        });
    }
    out
}

fn cell(c: &Option<PairedChange>) -> String {
    c.as_ref().map_or("-".into(), PairedChange::label)
}

/// The comparison table (APE per scene and agent, the changes of ours) and
/// the pooled changes over the static and the traffic scenes.
pub fn markdown(comparisons: &[SceneComparison], pooled: &[PooledComparison], agents: &[String]) -> String {
    let mut s = String::new();
    let _ = write!(s, "| scene |");
    for a in agents {
        let _ = write!(s, " APE xy {a} (m) |");
    }
    let _ = writeln!(
        s,
        " APE ours vs ladfn | APE ours vs vc | DRL ours vs ladfn | DRL ours vs vc | collisions ({}) |",
        agents.join("/")
    );
    let _ = writeln!(s, "|---|{}---:|---:|---:|---:|---:|", "---:|".repeat(agents.len()));
    for c in comparisons {
        let _ = write!(s, "| {} |", c.scene);
        for a in agents {
            match c.agents.iter().find(|x| &x.0 == a) {
                Some((_, ape, _, _)) => {
                    let _ = write!(s, " {:.3} ± {:.3} |", ape.mean, ape.std);
                }
                None => s.push_str(" - |"),
            }
        }
        let coll: Vec<String> = agents
            .iter()
            .map(|a| c.agents.iter().find(|x| &x.0 == a).map_or("-".into(), |x| x.3.to_string()))
            .collect();
        let _ = writeln!(
            s,
            " {} | {} | {} | {} | {} |",
            cell(&c.ape_ours_vs_ladfn),
            cell(&c.ape_ours_vs_vc),
            cell(&c.drl_ours_vs_ladfn),
            cell(&c.drl_ours_vs_vc),
            coll.join("/")
        );
    }
    let _ = writeln!(
        s,
        "\nChanges are of the means over seeds, with the 95% paired-bootstrap interval over the seeds; n.d.: the interval covers 0, not distinguishable."
    );
    let mut lines = Vec::new();
    for p in pooled {
        let scenes: Vec<&SceneComparison> =
            comparisons.iter().filter(|c| c.traffic == (p.group == "traffic")).collect();
        // Scenes where ours is distinguishably lower, of those compared.
        let lower = |f: fn(&SceneComparison) -> &Option<PairedChange>| {
            let v: Vec<&PairedChange> = scenes.iter().filter_map(|c| f(c).as_ref()).collect();
            (v.iter().filter(|c| c.change_pct < 0.0 && c.distinguishable()).count(), v.len())
        };
        let text = |c: &Option<PairedChange>, (lower, of): (usize, usize)| match c {
            None => "-".to_string(),
            Some(c) => format!(
                "{} ({}; Wilcoxon p = {:.3} over {} pairs; distinguishably lower on {lower} of {of} scenes)",
                c.interval(),
                if c.distinguishable() { "distinguishable" } else { "not distinguishable" },
                c.wilcoxon_p,
                c.pairs,
            ),
        };
        lines.push(format!(
            "- {} scenes ({}): APE of ours against ladfn {}, against vc {}; DRL {} against ladfn, {} against vc.",
            p.group,
            p.scenes,
            text(&p.ape_ours_vs_ladfn, lower(|c| &c.ape_ours_vs_ladfn)),
            text(&p.ape_ours_vs_vc, lower(|c| &c.ape_ours_vs_vc)),
            cell(&p.drl_ours_vs_ladfn),
            cell(&p.drl_ours_vs_vc),
        ));
    }
    if !lines.is_empty() {
        let _ = writeln!(s, "\n{}", lines.join("\n"));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::drift::ErrorStats;
    use crate::summary::Summary;

    fn episode(scene: &str, agent: &str, seed: u64, ape: f64) -> EpisodeMetrics {
        EpisodeMetrics {
            scene: scene.into(),
            agent: agent.into(),
            seed,
            ape_xy_m: ErrorStats { mean: ape, ..ErrorStats::default() },
            drl_m: 100.0,
            run_length_m: 100.0,
            ..EpisodeMetrics::default()
        }
    }

    /// A change within the seeds' spread reads "n.d." and "not
    /// distinguishable"; a change on every seed has an interval excluding 0.
    #[test]
    fn changes_come_with_intervals_and_a_verdict() {
        let mut e = Vec::new();
        for seed in 0..5 {
            let noise = [0.0, 0.1, -0.1, 0.05, -0.05][seed as usize];
            // ladfn on `a` 20% above ours on every seed; vc on `a` ours +- noise.
            e.push(episode("a", "ours", seed, 1.0 + noise));
            e.push(episode("a", "ladfn", seed, 1.25 * (1.0 + noise)));
            e.push(episode("a", "vc", seed, 1.0 - noise));
        }
        let summary = Summary::new(e);
        let c = &summary.comparisons[0];
        let l = c.ape_ours_vs_ladfn.unwrap();
        assert!((l.change_pct + 20.0).abs() < 1e-9 && l.distinguishable() && l.pairs == 5, "{l:?}");
        let v = c.ape_ours_vs_vc.unwrap();
        assert!(!v.distinguishable() && v.wilcoxon_p > 0.5, "{v:?}");
        let md = summary.comparison_markdown();
        assert!(md.contains("-20.0% [-20.0, -20.0]") && md.contains("n.d."), "{md}");
        assert!(md.contains("against vc") && md.contains("not distinguishable"), "{md}");
        // No DRL difference at all: an interval of zero width at 0, not distinguishable.
        assert!(!c.drl_ours_vs_vc.unwrap().distinguishable());
    }
}
