//! Without obstacles and lateral motion the batch problem is a QP: eq. 4's
//! cost is then acceleration^2 + (ds/dt - v_des)^2 under linear equality
//! constraints (initial state, final acceleration) and linear bounds
//! (|s''| <= a_max, 0 <= s' <= v_max). Clarabel, an interior-point solver,
//! gives its optimum; the batch optimizer must converge to within 1% of it
//! while keeping the bounds.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT};
use nalgebra::{DMatrix, DVector};
use planner::batch::{Batch, BatchOptimizer};
use planner::bernstein::Basis;
use planner::{CemPlanner, PlannerConfig, Problem};

/// A straight run from speed `v0` toward `v_des` with the acceleration bound `a_max`.
fn problem(v0: f64, v_des: f64, a_max: f64) -> Problem {
    Problem {
        s0: [0.0, v0, 0.0],
        d0: [-1.75, 0.0, 0.0],
        v_des,
        y_feat: -1.75,
        d_min: -6.0,
        d_max: 6.0,
        v_max: 2.0 * v_des,
        a_max,
        obstacles: vec![],
    }
}

/// The QP's optimal cost, with the batch optimizer's weights.
fn qp_optimum(pr: &Problem, cfg: &PlannerConfig) -> f64 {
    let planner = CemPlanner::new(*cfg);
    let b = planner.basis();
    let w = cfg.weights;
    let (n, nc) = (b.steps(), b.coefficients());
    let (pd, pdd) = (&b.pdot, &b.pddot);
    // Cost: w_a |Pdd c|^2 + w_v |Pd c - v_des|^2 = 1/2 c^T H c + q^T c + k.
    let h = (pdd.transpose() * pdd * w.acceleration + pd.transpose() * pd * w.speed) * 2.0;
    let q = pd.transpose() * DVector::from_element(n, -2.0 * w.speed * pr.v_des);
    let k = w.speed * n as f64 * pr.v_des * pr.v_des;
    // Upper triangle only, as Clarabel takes P.
    let upper = DMatrix::from_fn(nc, nc, |i, j| if i <= j { h[(i, j)] } else { 0.0 });
    // Rows: 4 equalities (s, s', s'' at 0; s'' at the end), then the bounds
    // as A c + slack = b with slack >= 0.
    let last = n - 1;
    let mut rows: Vec<(Vec<f64>, f64)> = vec![
        (b.p.row(0).iter().copied().collect(), pr.s0[0]),
        (pd.row(0).iter().copied().collect(), pr.s0[1]),
        (pdd.row(0).iter().copied().collect(), pr.s0[2]),
        (pdd.row(last).iter().copied().collect(), 0.0),
    ];
    for t in 0..n {
        let a: Vec<f64> = pdd.row(t).iter().copied().collect();
        let v: Vec<f64> = pd.row(t).iter().copied().collect();
        rows.push((a.clone(), pr.a_max));
        rows.push((a.iter().map(|x| -x).collect(), pr.a_max));
        rows.push((v.clone(), pr.v_max));
        rows.push((v.iter().map(|x| -x).collect(), 0.0));
    }
    let a_rows: Vec<Vec<f64>> = rows.iter().map(|r| r.0.clone()).collect();
    let a = CscMatrix::from(&a_rows);
    let rhs: Vec<f64> = rows.iter().map(|r| r.1).collect();
    let upper_rows: Vec<Vec<f64>> = (0..nc).map(|i| upper.row(i).iter().copied().collect()).collect();
    let p = CscMatrix::from(&upper_rows);
    let cones = [ZeroConeT(4), NonnegativeConeT(4 * n)];
    let settings = DefaultSettings { verbose: false, ..DefaultSettings::default() };
    let mut solver = DefaultSolver::new(&p, q.as_slice(), &a, &rhs, &cones, settings).unwrap();
    solver.solve();
    assert_eq!(solver.solution.status, SolverStatus::Solved);
    solver.solution.obj_val + k
}

/// The batch optimizer's cost and speed/acceleration residual after
/// `iterations` from the straight line, with the default configuration.
fn converged(pr: &Problem, iterations: usize) -> (f64, f64) {
    let cfg = PlannerConfig::default();
    let planner = CemPlanner::new(cfg);
    let optimizer = BatchOptimizer::new(Basis::new(cfg.degree, cfg.steps, cfg.horizon), cfg.weights, cfg.max_obstacles);
    let mut batch = Batch::one(&planner.straight_line(pr));
    optimizer.optimize(pr, &mut batch, iterations);
    let s = optimizer.score(pr, &batch, cfg.kappa_max);
    (s.cost[0], s.dynamics[0])
}

#[test]
fn with_its_bounds_inactive_the_batch_optimizer_converges_to_the_qp_optimum() {
    // Speeding up and slowing down within the acceleration bound.
    for (v0, v_des, a_max) in [(1.0, 4.0, 2.0), (5.0, 3.0, 2.0), (3.0, 3.0, 2.0)] {
        let pr = problem(v0, v_des, a_max);
        let optimum = qp_optimum(&pr, &PlannerConfig::default());
        let (cost, dynamics) = converged(&pr, 1000);
        let case = format!("v0 {v0}, v_des {v_des}, a_max {a_max}: cost {cost} against the optimum {optimum}");
        assert!((cost - optimum).abs() <= 0.01 * optimum.max(1.0), "{case}");
        assert!(dynamics <= 0.05, "{case}: residual {dynamics}");
    }
}

/// With the acceleration bound active. The reference's multipliers, kept
/// per coefficient, stopped changing once a sample was feasible, whatever
/// their value: 53-62% above the optimum after 1000 iterations (rho 1 / 10).
/// The bounds' ADMM duals hold it where the optimum does (docs/planner.md).
#[test]
fn with_its_acceleration_bound_active_the_batch_optimizer_converges_to_the_qp_optimum() {
    let pr = problem(1.0, 4.0, 0.5);
    let optimum = qp_optimum(&pr, &PlannerConfig::default());
    let (cost, dynamics) = converged(&pr, 1000);
    assert!((cost - optimum).abs() <= 0.01 * optimum, "cost {cost} against the optimum {optimum}");
    assert!(dynamics <= 0.05, "residual {dynamics}");
}
