//! The hysteresis of `view-ranker` (or, with `--agent offset-ranker`, of
//! `offset-ranker`), chosen on training scenes: `vc` and the agent at
//! several margins (score units a candidate must score above the one driven
//! to before the target moves), the APE of each against `vc` pooled over the
//! scenes, with its interval.
//!
//!     cargo run --release --example view_ranker_margin -- --seeds 2 scenes/train/*.yaml
//!     cargo run --release --example view_ranker_margin -- --agent offset-ranker --seeds 2 scenes/train/*.yaml
//!
//! Episodes go to results/runs/view_ranker_margin (or
//! results/runs/offset_ranker_margin; a run resumes).

use std::path::PathBuf;

use agents::offset_ranker::OffsetChoice;
use agents::planned::PlannerAgent;
use agents::view_ranker::ViewRanker;
use agents::AgentKind;
use drbench::commands::run::{load_scenes, run_agents, RunOptions};
use drbench::episode::roster::AgentChoice;

/// The margins tried (score units: the ranker's scores of one sweep's views
/// spread over a few units; sigmoid(margin) is the offset ranker's
/// probability that a candidate drifts less, 0.56 to 0.88).
const MARGINS: [f32; 4] = [0.25, 0.5, 1.0, 2.0];

fn main() -> anyhow::Result<()> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut seeds = 2;
    if let Some(i) = args.iter().position(|a| a == "--seeds") {
        seeds = args.get(i + 1).and_then(|s| s.parse().ok()).ok_or_else(|| anyhow::anyhow!("--seeds N"))?;
        args.drain(i..i + 2);
    }
    let mut agent = AgentKind::ViewRanker;
    if let Some(i) = args.iter().position(|a| a == "--agent") {
        agent = args.get(i + 1).map(|s| s.parse()).transpose()?.ok_or_else(|| anyhow::anyhow!("--agent NAME"))?;
        args.drain(i..i + 2);
    }
    anyhow::ensure!(
        matches!(agent, AgentKind::ViewRanker | AgentKind::OffsetRanker),
        "--agent: view-ranker or offset-ranker"
    );
    let scenes: Vec<PathBuf> = args.into_iter().map(PathBuf::from).collect();
    anyhow::ensure!(!scenes.is_empty(), "give the training scenes to choose the margin on");
    let out = format!("results/runs/{}_margin", agent.name().replace('-', "_"));
    let mut opts = RunOptions::new(scenes, out.into());
    opts.seeds = seeds;
    let mut agents = vec![AgentChoice::BuiltIn(AgentKind::Vc)];
    for margin in MARGINS {
        let name = format!("{agent}-m{margin}").replace('.', "_");
        let version = format!("margin {margin}, v1");
        agents.push(if agent == AgentKind::ViewRanker {
            let ranker = ranker::DriftRanker::load_or_built_in(None)?;
            AgentChoice::custom(&name, &version, move |_, _| {
                let mut source = ViewRanker::new(ranker.clone());
                source.margin = margin;
                Box::new(PlannerAgent::for_episodes(source))
            })?
        } else {
            let ranker = ranker::OffsetRanker::load_or_built_in(None)?;
            AgentChoice::custom(&name, &version, move |_, _| {
                let mut source = OffsetChoice::new(ranker.clone());
                source.margin = margin;
                Box::new(PlannerAgent::for_episodes(source))
            })?
        });
    }
    let report = run_agents(&opts, &load_scenes(&opts.scenes)?, &agents)?;
    println!("{}", report.summary.comparison_markdown());
    Ok(())
}
