//! How fast the batch optimizer converges from the straight line: cost and
//! residuals after N iterations on the obstacle-free QP problems of
//! `tests/qp_optimum.rs` (their optima: 62.1, 26.7, 123.1) and on a lane
//! change past a stopped car. `cargo run --release -p planner --example
//! convergence` (docs/notes/2026-12-14-planner-convergence.md).

use planner::batch::{Batch, BatchOptimizer};
use planner::bernstein::Basis;
use planner::{CemPlanner, Obstacle, PlannerConfig, Problem};

fn problem(v0: f64, v_des: f64, a_max: f64, y_feat: f64, obstacles: Vec<Obstacle>) -> Problem {
    Problem {
        s0: [0.0, v0, 0.0],
        d0: [-1.75, 0.0, 0.0],
        v_des,
        y_feat,
        d_min: -6.0,
        d_max: 6.0,
        v_max: 2.0 * v_des,
        a_max,
        obstacles,
    }
}

fn main() {
    let cfg = PlannerConfig::default();
    let planner = CemPlanner::new(cfg);
    let optimizer = BatchOptimizer::new(Basis::new(cfg.degree, cfg.steps, cfg.horizon), cfg.weights, cfg.max_obstacles);
    let car = Obstacle { s: 15.0, d: -1.75, vs: 0.0, vd: 0.0, a: 4.0, b: 2.1 };
    let cases = [
        ("1 -> 4 m/s, a_max 2", problem(1.0, 4.0, 2.0, -1.75, vec![])),
        ("5 -> 3 m/s, a_max 2", problem(5.0, 3.0, 2.0, -1.75, vec![])),
        ("1 -> 4 m/s, a_max 0.5", problem(1.0, 4.0, 0.5, -1.75, vec![])),
        ("past a stopped car, y_feat 1.75", problem(3.0, 3.0, 2.0, 1.75, vec![car])),
    ];
    println!("problem | iterations | cost | obstacle | road | dynamics");
    for (name, pr) in &cases {
        for iterations in [5, 10, 20, 50, 200, 1000] {
            let mut batch = Batch::one(&planner.straight_line(pr));
            optimizer.optimize(pr, &mut batch, iterations);
            let s = optimizer.score(pr, &batch, cfg.kappa_max);
            println!(
                "{name} | {iterations} | {:.1} | {:.3} | {:.3} | {:.3}",
                s.cost[0], s.obstacle[0], s.road[0], s.dynamics[0]
            );
        }
    }
}
