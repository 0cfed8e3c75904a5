//! A Rust agent of your own, driven through one episode by the library:
//! `cargo run --release --example my_agent -- scenes/alternating_sides.yaml`.
//! It is `vc` holding 1.25 m left of the centre line; replace `act` with yours.

use agents::{Action, Agent, AgentFault, Observation, Stanley};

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
        self.0.target_d = Some(1.25); // m, + left of the centre line
        self.0.act(obs)
    }
}

fn main() -> anyhow::Result<()> {
    let path = std::env::args().nth(1).unwrap_or_else(|| "scenes/alternating_sides.yaml".into());
    let scene = sim::Scene::load(path.as_ref())?;
    let out = drbench::episode::run_episode(&scene, &mut Hold(Stanley::default()), 0);
    println!("{}: APE xy {:.3} m, DRL {:.1} m", scene.name, out.metrics.ape_xy_m.mean, out.metrics.drl_m);
    Ok(())
}
