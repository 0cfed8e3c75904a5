//! Every agent against the baselines (the paper's Fig. 7 numbers, for any
//! agent of a run): per scene and pooled over the static and the traffic
//! scenes, the relative change of the APE and the DRL with a 95%
//! paired-bootstrap interval over the seeds and a Wilcoxon signed-rank test
//! over (scene, seed) pairs. A change whose interval covers 0 is "not
//! distinguishable". With an oracle reference in the run, the headroom (the
//! first baseline's APE minus the oracle's) and each agent's share of it.

use std::fmt::Write as _;

use serde::Serialize;

use crate::measure::groups::{GroupRow, Spread, SummaryOptions};
use crate::measure::metrics::EpisodeMetrics;
use crate::measure::stats::{headroom_share, paired_change, HeadroomShare, PairedChange};

/// One agent against one baseline, paired by seed (negative: the agent lower).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Change {
    /// The agent.
    pub agent: String,
    /// The baseline.
    pub baseline: String,
    /// Of the APE xy.
    pub ape: Option<PairedChange>,
    /// Of the DRL.
    pub drl: Option<PairedChange>,
}

/// How much drift the oracle saves against the first baseline.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Headroom {
    /// The oracle's APE against the baseline's.
    pub change: PairedChange,
    /// The baseline's mean APE minus the oracle's, over the paired seeds (m).
    pub metres: f64,
    /// The oracle is distinguishably lower: a headroom to capture. Scenes
    /// without one are left out of the pooled shares.
    pub exists: bool,
}

/// One scene's drift and control cost across agents, and the changes of
/// each agent against each baseline.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneComparison {
    /// The scene.
    pub scene: String,
    /// The scene has moving traffic (its episodes measured a clearance to it).
    pub traffic: bool,
    /// (agent, APE mean over seeds, its spread, DRL mean, collisions).
    pub agents: Vec<(String, Spread, f64, u32)>,
    /// Every agent against every baseline of the run but itself.
    pub changes: Vec<Change>,
    /// With an oracle in the run.
    pub headroom: Option<Headroom>,
    /// Each agent's share of the headroom (not the baseline's nor the
    /// oracle's), where there is one.
    pub shares: Vec<(String, HeadroomShare)>,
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

/// `scene` has moving traffic: its episodes measured a clearance to a
/// vehicle, which the world does whenever the scene has one.
pub(crate) fn has_traffic(episodes: &[EpisodeMetrics], scene: &str) -> bool {
    episodes.iter().any(|m| m.scene == scene && m.min_traffic_clearance_m.is_some())
}

/// The bootstrap's key: the comparison's name, so every interval is reproducible.
pub(crate) fn key(what: &str) -> u64 {
    util::fnv1a(what.as_bytes())
}

/// `measure` of `agent`'s episode of `seed` on `scene`, if it finished without a fault.
fn value(episodes: &[EpisodeMetrics], scene: &str, agent: &str, seed: u64, measure: Measure) -> Option<f64> {
    episodes.iter().find(|m| m.scene == scene && m.agent == agent && m.seed == seed && m.failure.is_none()).map(measure)
}

/// The seeds `agent` ran on `scene`, in order.
fn seeds(episodes: &[EpisodeMetrics], scene: &str, agent: &str) -> Vec<u64> {
    let mut seeds: Vec<u64> =
        episodes.iter().filter(|m| m.scene == scene && m.agent == agent).map(|m| m.seed).collect();
    seeds.sort_unstable();
    seeds
}

/// (agent, base) of `measure` for every seed both ran on `scene`.
fn pairs(episodes: &[EpisodeMetrics], scene: &str, agent: &str, base: &str, measure: Measure) -> Vec<(f64, f64)> {
    let of = |who: &str, seed: u64| value(episodes, scene, who, seed, measure);
    seeds(episodes, scene, agent).into_iter().filter_map(|s| Some((of(agent, s)?, of(base, s)?))).collect()
}

/// (agent, base, oracle) APE for every seed all three ran on `scene`.
fn triples(episodes: &[EpisodeMetrics], scene: &str, agent: &str, base: &str, oracle: &str) -> Vec<(f64, f64, f64)> {
    let of = |who: &str, seed: u64| value(episodes, scene, who, seed, ape);
    seeds(episodes, scene, agent)
        .into_iter()
        .filter_map(|s| Some((of(agent, s)?, of(base, s)?, of(oracle, s)?)))
        .collect()
}

/// The (agent, baseline) pairs to compare among `present`, in `order`.
fn compared<'a>(present: &[&'a str], opts: &'a SummaryOptions) -> Vec<(&'a str, &'a str)> {
    let mut out = Vec::new();
    for &agent in present {
        for base in opts.baselines.iter().filter(|b| b.as_str() != agent && present.contains(&b.as_str())) {
            out.push((agent, base.as_str()));
        }
    }
    out
}

/// Every (agent, baseline) of `compared`, its APE and DRL changes by `change`.
fn changes_of(
    present: &[&str],
    opts: &SummaryOptions,
    change: impl Fn(&str, &str, &str, Measure) -> Option<PairedChange>,
) -> Vec<Change> {
    compared(present, opts)
        .into_iter()
        .map(|(agent, base)| Change {
            agent: agent.to_string(),
            baseline: base.to_string(),
            ape: change(agent, base, "ape", ape),
            drl: change(agent, base, "drl", drl),
        })
        .collect()
}

/// The agents whose share of the headroom is measured: all but the
/// baseline and the oracle.
fn sharers<'a>(present: &[&'a str], base: &str, oracle: &str) -> Vec<&'a str> {
    present.iter().copied().filter(|&a| a != base && a != oracle).collect()
}

/// Per scene (in the groups' order), every agent against the baselines;
/// `order` is the agents' order in the tables.
pub fn comparisons(
    groups: &[GroupRow],
    episodes: &[EpisodeMetrics],
    order: &[String],
    opts: &SummaryOptions,
) -> Vec<SceneComparison> {
    let mut out = Vec::new();
    for chunk in groups.chunk_by(|a, b| a.scene == b.scene) {
        let scene = chunk[0].scene.as_str();
        let present: Vec<&str> =
            order.iter().map(String::as_str).filter(|a| chunk.iter().any(|g| g.agent == *a)).collect();
        let change = |agent: &str, base: &str, what: &str, measure: Measure| {
            paired_change(
                &[pairs(episodes, scene, agent, base, measure)],
                key(&format!("{scene}/{what}/{agent}/{base}")),
            )
        };
        let changes = changes_of(&present, opts, change);
        let base = opts.baselines.first().map(String::as_str).unwrap_or_default();
        let oracle = opts.oracle.as_str();
        let headroom = (present.contains(&base) && present.contains(&oracle) && base != oracle)
            .then(|| {
                let p = pairs(episodes, scene, oracle, base, ape);
                let change =
                    paired_change(std::slice::from_ref(&p), key(&format!("{scene}/headroom/{oracle}/{base}")))?;
                let metres = p.iter().map(|(o, b)| b - o).sum::<f64>() / p.len() as f64;
                let exists = change.distinguishable() && change.change_pct < 0.0;
                Some(Headroom { change, metres, exists })
            })
            .flatten();
        let shares = match &headroom {
            Some(h) if h.exists => sharers(&present, base, oracle)
                .into_iter()
                .filter_map(|a| {
                    let t = triples(episodes, scene, a, base, oracle);
                    Some((a.to_string(), headroom_share(&[t], key(&format!("{scene}/share/{a}/{base}/{oracle}")))?))
                })
                .collect(),
            _ => Vec::new(),
        };
        out.push(SceneComparison {
            scene: scene.to_string(),
            traffic: has_traffic(episodes, scene),
            agents: chunk
                .iter()
                .filter(|g| present.contains(&g.agent.as_str()))
                .map(|g| (g.agent.clone(), g.ape_xy_mean_m, g.drl_m.mean, g.collisions))
                .collect(),
            changes,
            headroom,
            shares,
        });
    }
    out
}

/// The changes pooled over a group of scenes, each scene a stratum of the
/// bootstrap.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PooledComparison {
    /// "static" or "traffic".
    pub group: String,
    /// Scenes in the group.
    pub scenes: usize,
    /// Every (agent, baseline) compared on a scene of the group, paired by (scene, seed).
    pub changes: Vec<Change>,
    /// The group's scenes with a headroom.
    pub headroom_scenes: Vec<String>,
    /// Each agent's share of the headroom summed over those scenes.
    pub shares: Vec<(String, HeadroomShare)>,
}

/// The pooled changes over the static and over the traffic scenes (a group
/// without scenes is left out).
pub fn pooled(
    comparisons: &[SceneComparison],
    episodes: &[EpisodeMetrics],
    order: &[String],
    opts: &SummaryOptions,
) -> Vec<PooledComparison> {
    let mut out = Vec::new();
    for (name, traffic) in [("static", false), ("traffic", true)] {
        let scenes: Vec<&SceneComparison> = comparisons.iter().filter(|c| c.traffic == traffic).collect();
        if scenes.is_empty() {
            continue;
        }
        let present: Vec<&str> = order
            .iter()
            .map(String::as_str)
            .filter(|a| scenes.iter().any(|c| c.agents.iter().any(|x| x.0 == *a)))
            .collect();
        let change = |agent: &str, base: &str, what: &str, measure: Measure| {
            let strata: Vec<Vec<(f64, f64)>> =
                scenes.iter().map(|c| pairs(episodes, &c.scene, agent, base, measure)).collect();
            paired_change(&strata, key(&format!("{name}/{what}/{agent}/{base}")))
        };
        let changes = changes_of(&present, opts, change);
        let with_headroom: Vec<&SceneComparison> =
            scenes.iter().copied().filter(|c| c.headroom.as_ref().is_some_and(|h| h.exists)).collect();
        let base = opts.baselines.first().map(String::as_str).unwrap_or_default();
        let oracle = opts.oracle.as_str();
        let shares = if with_headroom.is_empty() {
            Vec::new()
        } else {
            sharers(&present, base, oracle)
                .into_iter()
                .filter_map(|a| {
                    let strata: Vec<_> =
                        with_headroom.iter().map(|c| triples(episodes, &c.scene, a, base, oracle)).collect();
                    Some((a.to_string(), headroom_share(&strata, key(&format!("{name}/share/{a}/{base}/{oracle}")))?))
                })
                .collect()
        };
        out.push(PooledComparison {
            group: name.to_string(),
            scenes: scenes.len(),
            changes,
            headroom_scenes: with_headroom.iter().map(|c| c.scene.clone()).collect(),
            shares,
        });
    }
    out
}

fn cell(c: &Option<PairedChange>) -> String {
    c.as_ref().map_or("-".into(), PairedChange::label)
}

/// The change of `agent` against `base` in `changes`, as a table cell.
fn change_cell(changes: &[Change], agent: &str, base: &str, f: fn(&Change) -> &Option<PairedChange>) -> String {
    changes.iter().find(|c| c.agent == agent && c.baseline == base).map_or("-".into(), |c| cell(f(c)))
}

/// The comparison tables: APE per scene and agent; each agent's changes
/// against the baselines and its share of the headroom; the headroom per
/// scene; then the pooled changes over the static and the traffic scenes.
pub fn markdown(
    comparisons: &[SceneComparison],
    pooled: &[PooledComparison],
    agents: &[String],
    opts: &SummaryOptions,
) -> String {
    let mut s = String::new();
    let bases: Vec<&String> = opts.baselines.iter().filter(|b| agents.contains(b)).collect();
    let has_oracle = comparisons.iter().any(|c| c.headroom.is_some());
    ape_table(&mut s, comparisons, agents);
    if !bases.is_empty() {
        changes_table(&mut s, comparisons, agents, &bases, has_oracle);
    }
    if has_oracle {
        headroom_table(&mut s, comparisons, opts, &bases);
    }
    pooled_lines(&mut s, comparisons, pooled, agents, has_oracle);
    s
}

/// APE per scene and agent, and the collisions.
fn ape_table(s: &mut String, comparisons: &[SceneComparison], agents: &[String]) {
    let _ = write!(s, "| scene |");
    for a in agents {
        let _ = write!(s, " APE xy {a} (m) |");
    }
    let _ = writeln!(s, " collisions ({}) |", agents.join("/"));
    let _ = writeln!(s, "|---|{}---:|", "---:|".repeat(agents.len()));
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
        let _ = writeln!(s, " {} |", coll.join("/"));
    }
}

/// Each agent's changes against each baseline, per scene, and its share of the headroom.
fn changes_table(
    s: &mut String,
    comparisons: &[SceneComparison],
    agents: &[String],
    bases: &[&String],
    has_oracle: bool,
) {
    let _ = write!(s, "\n| scene | agent |");
    for b in bases {
        let _ = write!(s, " APE vs {b} |");
    }
    for b in bases {
        let _ = write!(s, " DRL vs {b} |");
    }
    if has_oracle {
        s.push_str(" share of the headroom |");
    }
    let _ = writeln!(s, "\n|---|---|{}", "---:|".repeat(2 * bases.len() + usize::from(has_oracle)));
    for c in comparisons {
        for a in agents.iter().filter(|a| c.changes.iter().any(|x| &x.agent == *a)) {
            let _ = write!(s, "| {} | {a} |", c.scene);
            for b in bases {
                let _ = write!(s, " {} |", change_cell(&c.changes, a, b, |c| &c.ape));
            }
            for b in bases {
                let _ = write!(s, " {} |", change_cell(&c.changes, a, b, |c| &c.drl));
            }
            if has_oracle {
                let share = c.shares.iter().find(|x| &x.0 == a).map_or("-".into(), |x| x.1.label());
                let _ = write!(s, " {share} |");
            }
            s.push('\n');
        }
    }
    let _ = writeln!(
        s,
        "\nChanges are of the means over seeds, with the 95% paired-bootstrap interval over the seeds; n.d.: the interval covers 0, not distinguishable."
    );
}

/// The oracle's headroom against the first baseline, per scene.
fn headroom_table(s: &mut String, comparisons: &[SceneComparison], opts: &SummaryOptions, bases: &[&String]) {
    let _ = writeln!(
        s,
        "\n| scene | headroom: {} against {} | (m) |\n|---|---:|---:|",
        opts.oracle,
        bases.first().map_or("-", |b| b.as_str())
    );
    for c in comparisons {
        if let Some(h) = &c.headroom {
            let verdict = if h.exists { String::new() } else { " (no headroom)".into() };
            let _ = writeln!(s, "| {} | {}{verdict} | {:.3} |", c.scene, h.change.label(), h.metres);
        }
    }
    let _ = writeln!(
        s,
        "\nThe share of the headroom is (APE of the baseline - APE of the agent) / (APE of the baseline - APE of the oracle), the means over the seeds all three ran, with a paired-bootstrap 95% interval; pooled, the gains are summed over the scenes with headroom. 100% is the oracle's gain, below 0 more drift than the baseline."
    );
}

/// The pooled changes over the static and the traffic scenes, one line per agent.
fn pooled_lines(
    s: &mut String,
    comparisons: &[SceneComparison],
    pooled: &[PooledComparison],
    agents: &[String],
    has_oracle: bool,
) {
    let mut lines = Vec::new();
    for p in pooled {
        let scenes: Vec<&SceneComparison> =
            comparisons.iter().filter(|c| c.traffic == (p.group == "traffic")).collect();
        for agent in agents.iter().filter(|a| p.changes.iter().any(|c| &c.agent == *a)) {
            let mut parts = Vec::new();
            for c in p.changes.iter().filter(|c| &c.agent == agent) {
                let Some(ape) = c.ape else { continue };
                // Scenes where the agent is distinguishably lower, of those compared.
                let per_scene: Vec<PairedChange> = scenes
                    .iter()
                    .filter_map(|s| s.changes.iter().find(|x| x.agent == c.agent && x.baseline == c.baseline))
                    .filter_map(|x| x.ape)
                    .collect();
                let lower = per_scene.iter().filter(|x| x.change_pct < 0.0 && x.distinguishable()).count();
                parts.push(format!(
                    "APE against {} {} ({}; Wilcoxon p = {:.3} over {} pairs; distinguishably lower on {lower} of {} scenes), DRL {}",
                    c.baseline,
                    ape.interval(),
                    if ape.distinguishable() { "distinguishable" } else { "not distinguishable" },
                    ape.wilcoxon_p,
                    ape.pairs,
                    per_scene.len(),
                    cell(&c.drl),
                ));
            }
            if let Some((_, share)) = p.shares.iter().find(|x| &x.0 == agent) {
                parts.push(format!("share of the headroom {} over {} scenes", share.label(), share.scenes));
            }
            if !parts.is_empty() {
                lines.push(format!("- {} scenes ({}), {agent}: {}.", p.group, p.scenes, parts.join("; ")));
            }
        }
        if has_oracle {
            lines.push(format!(
                "- {} scenes with headroom: {} of {}{}.",
                p.group,
                p.headroom_scenes.len(),
                p.scenes,
                if p.headroom_scenes.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", p.headroom_scenes.join(", "))
                }
            ));
        }
    }
    if !lines.is_empty() {
        let _ = writeln!(s, "\n{}", lines.join("\n"));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::drift::ErrorStats;
    use crate::measure::summary::Summary;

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

    fn find<'a>(c: &'a [Change], agent: &str, base: &str) -> &'a Change {
        c.iter().find(|c| c.agent == agent && c.baseline == base).unwrap()
    }

    /// A change within the seeds' spread reads "n.d." and "not
    /// distinguishable"; a change on every seed has an interval excluding 0.
    #[test]
    fn changes_come_with_intervals_and_a_verdict() {
        let mut e = Vec::new();
        for seed in 0..5 {
            let noise = [0.0, 0.1, -0.1, 0.05, -0.05][seed as usize];
            // ladfn on `a` 25% above ours on every seed; vc on `a` ours +- noise.
            e.push(episode("a", "ours", seed, 1.0 + noise));
            e.push(episode("a", "ladfn", seed, 1.25 * (1.0 + noise)));
            e.push(episode("a", "vc", seed, 1.0 - noise));
        }
        let summary = Summary::new(e, &SummaryOptions::default());
        let c = &summary.comparisons[0];
        let l = find(&c.changes, "ours", "ladfn").ape.unwrap();
        assert!((l.change_pct + 20.0).abs() < 1e-9 && l.distinguishable() && l.pairs == 5, "{l:?}");
        let v = find(&c.changes, "ours", "vc").ape.unwrap();
        assert!(!v.distinguishable() && v.wilcoxon_p > 0.5, "{v:?}");
        // Every agent against every other baseline: ladfn against vc too, vc against ladfn.
        assert!(find(&c.changes, "ladfn", "vc").ape.unwrap().change_pct > 0.0);
        assert_eq!(c.changes.len(), 4, "{:?}", c.changes);
        let md = summary.comparison_markdown();
        assert!(md.contains("-20.0% [-20.0, -20.0]") && md.contains("n.d."), "{md}");
        assert!(md.contains("ours: APE against vc") && md.contains("not distinguishable"), "{md}");
        // No DRL difference at all: an interval of zero width at 0, not distinguishable.
        assert!(!find(&c.changes, "ours", "vc").drl.unwrap().distinguishable());
        assert!(c.headroom.is_none() && !md.contains("headroom"), "{md}");
    }

    /// Any agent of a run (an external one here) is compared with the
    /// baseline and read as a share of the oracle's headroom; a scene whose
    /// oracle is not distinguishably lower says "no headroom" and is left
    /// out of the pooled share.
    #[test]
    fn every_agent_gets_its_share_of_the_oracles_headroom() {
        let mut e = Vec::new();
        for seed in 0..6 {
            let noise = 0.01 * [0.0, 1.0, -1.0, 0.5, -0.5, 0.2][seed as usize];
            // Scene a: vc 1.0, the oracle 0.6, `side` 0.8: half of it.
            e.push(episode("a", "vc", seed, 1.0 + noise));
            e.push(episode("a", "oracle-offset", seed, 0.6 + noise));
            e.push(episode("a", "side", seed, 0.8 + noise));
            // Scene b: the oracle level with vc, give or take the noise.
            e.push(episode("b", "vc", seed, 1.0 + noise));
            e.push(episode("b", "oracle-offset", seed, 1.0 - noise));
            e.push(episode("b", "side", seed, 2.0));
        }
        let opts = SummaryOptions { baselines: vec!["vc".into()], ..SummaryOptions::default() };
        let summary = Summary::new(e, &opts);
        let [a, b] = &summary.comparisons[..] else { panic!("two scenes") };
        let h = a.headroom.as_ref().unwrap();
        assert!(h.exists && (h.metres - 0.4).abs() < 1e-9, "{h:?}");
        let share = a.shares.iter().find(|s| s.0 == "side").unwrap().1;
        assert!((share.share - 0.5).abs() < 1e-9, "{share:?}");
        assert!(find(&a.changes, "side", "vc").ape.unwrap().distinguishable());
        assert!(!b.headroom.as_ref().unwrap().exists && b.shares.is_empty());
        // Pooled over the one scene with headroom: b's loss does not count.
        let p = &summary.pooled[0];
        assert_eq!(p.headroom_scenes, ["a"]);
        assert!((p.shares.iter().find(|s| s.0 == "side").unwrap().1.share - 0.5).abs() < 1e-9);
        let md = summary.comparison_markdown();
        assert!(md.contains("(no headroom)") && md.contains("side: APE against vc"), "{md}");
        assert!(md.contains("share of the headroom 50% [50, 50] over 1 scenes"), "{md}");
    }
}
