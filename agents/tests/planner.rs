//! The CEM-MPC planner on fixed scenarios.

use agents::planner::{CemPlanner, Obstacle, Plan, PlannerConfig, Problem, Trajectory};

fn problem(y_feat: f64, obstacles: Vec<Obstacle>) -> Problem {
    Problem {
        s0: [0.0, 3.0, 0.0],
        d0: [-1.75, 0.0, 0.0],
        v_des: 3.0,
        y_feat,
        d_min: -6.0,
        d_max: 6.0,
        v_max: 6.0,
        a_max: 2.0,
        obstacles,
    }
}

/// The planned state after `dt` seconds (linear between steps).
fn state_at(b: &Trajectory, dt: f64) -> ([f64; 3], [f64; 3]) {
    let h = b.t[1];
    let (i, u) = ((dt / h).floor() as usize, (dt / h).fract());
    let l = |v: &[f64]| v[i] + (v[i + 1] - v[i]) * u;
    ([l(&b.s), l(&b.vs), l(&b.as_)], [l(&b.d), l(&b.vd), l(&b.ad)])
}

/// Follows each plan for 0.1 s and replans, `cycles` times; returns the
/// plans and the path driven (s, d) in the road frame.
fn receding(planner: &mut CemPlanner, mut pr: Problem, cycles: usize) -> (Vec<Plan>, Vec<(f64, f64)>) {
    let (mut plans, mut path) = (Vec::new(), Vec::new());
    let mut s_abs = 0.0;
    for _ in 0..cycles {
        let plan = planner.plan(&pr);
        let (s, d) = state_at(&plan.best, 0.1);
        s_abs += s[0];
        path.push((s_abs, d[0]));
        for o in &mut pr.obstacles {
            o.s += o.vs * 0.1 - s[0];
            o.d += o.vd * 0.1;
        }
        pr.s0 = [0.0, s[1], s[2]];
        pr.d0 = d;
        plans.push(plan);
    }
    (plans, path)
}

#[test]
fn without_obstacles_the_plan_converges_to_the_features_at_v_des() {
    let mut planner = CemPlanner::new(PlannerConfig::default());
    let (plans, path) = receding(&mut planner, problem(4.0, vec![]), 80);
    let last = plans.last().unwrap();
    let (_, d_end) = *path.last().unwrap();
    assert!((d_end - 4.0).abs() < 0.2, "reached d = {d_end}");
    assert!((last.best.vs[0] - 3.0).abs() < 0.15, "speed {}", last.best.vs[0]);
    assert!(plans.iter().all(|p| p.feasible));
    // Smoothly: monotone up to a small overshoot, and within the road.
    assert!(path.iter().all(|&(_, d)| (-1.8..=4.3).contains(&d)), "{path:?}");
    assert!(path.windows(2).take(40).all(|w| w[1].1 >= w[0].1 - 1e-3), "not monotone: {path:?}");
    for (i, p) in plans.iter().enumerate() {
        let worst = p.best.ad.iter().zip(&p.best.as_).map(|(a, b)| a.hypot(*b)).fold(0.0, f64::max);
        assert!(worst <= 2.0 * 1.1, "cycle {i}: acceleration {worst}");
    }
}
