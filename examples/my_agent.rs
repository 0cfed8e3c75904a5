//! A Rust agent of your own, benchmarked by the library as `drbench run`
//! benchmarks the built-in ones: every episode's files, the summary, and the
//! comparison with `vc` with intervals.
//!
//!     cargo run --release --example my_agent -- scenes/alternating_sides.yaml scenes/walls_corridor.yaml
//!
//! The agent is `vc` holding 1.25 m left of the centre line; replace `act`
//! with yours. No enum to edit: `AgentChoice::custom` takes its name, a
//! version (change it when the agent changes, and its finished episodes are
//! driven again) and a constructor of a fresh agent per episode.

use std::path::PathBuf;

use agents::{Action, Agent, AgentFault, AgentKind, Observation, Stanley};
use drbench::commands::run::{load_scenes, run_agents, RunOptions};
use drbench::episode::roster::AgentChoice;

/// Holds a fixed lateral offset with Stanley's steering.
struct Hold(Stanley);

impl Agent for Hold {
    fn name(&self) -> &str {
        "hold"
    }
    fn reset(&mut self) {
        self.0.reset()
    }
    fn act(&mut self, obs: &Observation) -> Result<Action, AgentFault> {
        self.0.act(obs)
    }
}

fn main() -> anyhow::Result<()> {
    let mut scenes: Vec<PathBuf> = std::env::args().skip(1).map(PathBuf::from).collect();
    if scenes.is_empty() {
        scenes.push("scenes/alternating_sides.yaml".into());
    }
    let mut opts = RunOptions::new(scenes, "results/runs/my_agent".into());
    opts.seeds = 3;
    let hold = AgentChoice::custom("hold", "hold 1.25 m, v1", |_scene, _seed| {
        Box::new(Hold(Stanley::holding(1.25))) // m, + left of the centre line
    })?;
    let report = run_agents(&opts, &load_scenes(&opts.scenes)?, &[AgentChoice::BuiltIn(AgentKind::Vc), hold])?;
    println!("{}", report.summary.comparison_markdown());
    println!("every episode's files and the summary: {}", opts.out.display());
    Ok(())
}
