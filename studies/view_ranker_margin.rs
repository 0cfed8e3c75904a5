//! The hysteresis of `view-ranker`, chosen on training scenes: `vc` and
//! `view-ranker` at several margins (rank units a candidate must score above
//! the one driven to before the target moves), the APE of each against `vc`
//! pooled over the scenes, with its interval.
//!
//!     cargo run --release --example view_ranker_margin -- --seeds 2 scenes/train/*.yaml
//!
//! Episodes go to results/runs/view_ranker_margin (a run resumes).

use std::path::PathBuf;

use agents::planned::PlannerAgent;
use agents::view_ranker::ViewRanker;
use agents::AgentKind;
use drbench::commands::run::{load_scenes, run_agents, RunOptions};
use drbench::episode::roster::AgentChoice;

/// The margins tried (rank units; the ranker's scores of one sweep's views
/// spread over a few units).
const MARGINS: [f32; 4] = [0.25, 0.5, 1.0, 2.0];

fn main() -> anyhow::Result<()> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut seeds = 2;
    if let Some(i) = args.iter().position(|a| a == "--seeds") {
        seeds = args.get(i + 1).and_then(|s| s.parse().ok()).ok_or_else(|| anyhow::anyhow!("--seeds N"))?;
        args.drain(i..i + 2);
    }
    let scenes: Vec<PathBuf> = args.into_iter().map(PathBuf::from).collect();
    anyhow::ensure!(!scenes.is_empty(), "give the training scenes to choose the margin on");
    let mut opts = RunOptions::new(scenes, "results/runs/view_ranker_margin".into());
    opts.seeds = seeds;
    let ranker = ranker::DriftRanker::load_or_built_in(None)?;
    let mut agents = vec![AgentChoice::BuiltIn(AgentKind::Vc)];
    for margin in MARGINS {
        let ranker = ranker.clone();
        let name = format!("view-ranker-m{margin}").replace('.', "_");
        agents.push(AgentChoice::custom(&name, &format!("margin {margin}, v1"), move |_, _| {
            let mut source = ViewRanker::new(ranker.clone());
            source.margin = margin;
            Box::new(PlannerAgent::for_episodes(source))
        })?);
    }
    let report = run_agents(&opts, &load_scenes(&opts.scenes)?, &agents)?;
    println!("{}", report.summary.comparison_markdown());
    Ok(())
}
