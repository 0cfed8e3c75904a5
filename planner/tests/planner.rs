//! The CEM-MPC planner on fixed scenarios.

use planner::{CemPlanner, Obstacle, Plan, PlannerConfig, Problem, Trajectory};

fn problem(y_feat: f64, obstacles: Vec<Obstacle>) -> Problem {
    Problem::reference(y_feat, obstacles)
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

fn ellipse_r(o: &Obstacle, t: f64, s: f64, d: f64) -> f64 {
    (((s - (o.s + o.vs * t)) / o.a).powi(2) + ((d - (o.d + o.vd * t)) / o.b).powi(2)).sqrt()
}

#[test]
fn an_obstacle_in_the_lane_is_passed_outside_its_ellipse() {
    // A slow car 12 m ahead in the ego's lane; the ego wants to stay in it.
    // A car stopped 12 m ahead in the ego's lane, features in the next lane.
    let car = Obstacle { s: 12.0, d: -1.75, vs: 0.0, vd: 0.0, a: 4.5, b: 2.1 };
    let mut planner = CemPlanner::new(PlannerConfig::default());
    let pr = problem(1.75, vec![car]);
    let (plans, path) = receding(&mut planner, pr, 120);
    // Every plan respects the ellipse at every step (within the tolerance) ...
    for (cycle, p) in plans.iter().enumerate() {
        assert!(p.feasible, "cycle {cycle}: residual {}", p.obstacle_residual);
    }
    // ... and the path driven does too, in the road frame.
    for (k, &(s, d)) in path.iter().enumerate() {
        let t = (k + 1) as f64 * 0.1;
        let r = ellipse_r(&car, t, s, d);
        assert!(r > 0.98, "step {k}: inside the ellipse (r = {r}) at s {s} d {d}");
    }
    // It got past the car, and came back toward its lane.
    let (s_end, _) = *path.last().unwrap();
    assert!(s_end > car.s + car.a, "still behind: {s_end}");
}

/// The planner's rework's obstacle cases: an oncoming car in the ego's lane, and a slower
/// car ahead in it. Over receding cycles every plan keeps its residuals within
/// the feasibility tolerance (no fallback) and the path driven stays outside
/// the predicted ellipses.
#[test]
fn head_on_and_overtaking_plans_keep_every_constraint() {
    let oncoming = Obstacle { s: 40.0, d: -1.75, vs: -3.0, vd: 0.0, a: 4.5, b: 2.1 };
    let slower = Obstacle { s: 10.0, d: -1.75, vs: 1.0, vd: 0.0, a: 4.5, b: 2.1 };
    for (name, car, y_feat) in [("head-on", oncoming, -1.75), ("overtaking", slower, 1.75)] {
        let mut planner = CemPlanner::new(PlannerConfig::default());
        let (plans, path) = receding(&mut planner, problem(y_feat, vec![car]), 100);
        for (cycle, p) in plans.iter().enumerate() {
            let tolerance = planner::cem::FEASIBILITY_TOLERANCE;
            assert!(
                p.feasible && !p.fallback && p.obstacle_residual <= tolerance && p.dynamics_residual <= tolerance,
                "{name}, cycle {cycle}: {p:?}"
            );
        }
        for (k, &(s, d)) in path.iter().enumerate() {
            let r = ellipse_r(&car, (k + 1) as f64 * 0.1, s, d);
            assert!(r > 0.98, "{name}, step {k}: inside the ellipse (r = {r}) at s {s} d {d}");
        }
    }
}

/// The paper's Fig. 4: a stopped car ahead, a little left of the ego's line,
/// features on the left. Started from the straight line alone, the
/// optimizer is pushed to the right of the car and stays in that poor local
/// minimum; CEM's samples find the passage on the left, near the features.
#[test]
fn cem_finds_the_homotopy_near_the_features() {
    let car = Obstacle { s: 10.0, d: -0.5, vs: 0.0, vd: 0.0, a: 4.5, b: 2.1 };
    let pr = problem(2.0, vec![car]);
    let mut planner = CemPlanner::new(PlannerConfig::default());
    let single = planner.plan_from(&pr, &planner.straight_line(&pr));
    let cem = planner.plan(&pr);
    // Lateral position when passing the car.
    let d_at = |p: &Plan| {
        let b = &p.best;
        let k = (0..b.s.len()).min_by(|&i, &j| (b.s[i] - car.s).abs().total_cmp(&(b.s[j] - car.s).abs())).unwrap();
        b.d[k]
    };
    assert!(d_at(&single) < car.d, "the single start should pass right, passed at d = {}", d_at(&single));
    assert!(d_at(&cem) > car.d, "CEM should pass left, passed at d = {}", d_at(&cem));
    assert!(cem.feasible);
    assert!(cem.meta_cost < 0.5 * single.meta_cost, "CEM {} vs single {}", cem.meta_cost, single.meta_cost);
}

#[test]
fn the_same_seed_gives_the_same_plan_on_one_and_two_threads() {
    let cars = vec![
        Obstacle { s: 9.0, d: -1.75, vs: 1.0, vd: 0.0, a: 4.5, b: 2.1 },
        Obstacle { s: -5.0, d: 1.75, vs: 4.0, vd: 0.0, a: 4.5, b: 2.1 },
    ];
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut planner = CemPlanner::new(PlannerConfig { seed: 7, ..PlannerConfig::default() });
            let pr = problem(3.0, cars.clone());
            (0..3).map(|_| planner.plan(&pr).best).collect::<Vec<_>>()
        })
    };
    assert_eq!(run(1), run(2));
    let sequential = {
        let mut planner = CemPlanner::new(PlannerConfig { seed: 7, parallel: false, ..PlannerConfig::default() });
        let pr = problem(3.0, cars.clone());
        (0..3).map(|_| planner.plan(&pr).best).collect::<Vec<_>>()
    };
    assert_eq!(sequential, run(2), "on the calling thread alone, the same plans");
    let other = {
        let mut planner = CemPlanner::new(PlannerConfig { seed: 8, ..PlannerConfig::default() });
        planner.plan(&problem(3.0, cars.clone())).best
    };
    assert_ne!(other, run(1)[0], "another seed explores differently");
}

#[test]
fn a_wall_of_traffic_gives_the_braking_fallback_and_a_flag() {
    // Stopped cars across every lane, 6 m ahead: no way through.
    let wall = [-5.25, -1.75, 1.75, 5.25].map(|d| Obstacle { s: 6.0, d, vs: 0.0, vd: 0.0, a: 4.5, b: 2.1 }).to_vec();
    let mut planner = CemPlanner::new(PlannerConfig::default());
    let pr = problem(0.0, wall);
    for cycle in 1..=3 {
        let plan = planner.plan(&pr);
        assert!(!plan.feasible && plan.fallback, "a wall of traffic cannot be passed");
        assert_eq!(planner.fallbacks, cycle);
        let b = &plan.best;
        assert!(b.s.iter().chain(&b.d).chain(&b.vs).chain(&b.as_).all(|v| v.is_finite()));
        assert!(plan.meta_cost.is_finite() && plan.obstacle_residual.is_finite());
        // Braking in lane to a stop, within the acceleration bound.
        assert!(b.d.iter().all(|d| (d - pr.d0[0]).abs() < 1e-6), "{:?}", b.d);
        let v0 = pr.s0[1];
        let slowing = b.vs.windows(2).take(b.vs.len() / 2).all(|w| w[1] <= w[0] + 0.02);
        assert!((b.vs[0] - v0).abs() < 0.05 * v0 && slowing, "{:?}", b.vs);
        // Stopped, to the ringing of the degree-10 fit (a tenth of a m/s at the horizon's end).
        assert!(b.vs.iter().skip(b.vs.len() / 2).all(|v| v.abs() < 0.15), "not stopped: {:?}", b.vs);
        assert!(b.as_.iter().all(|a| *a >= -pr.a_max * 1.1), "{:?}", b.as_);
        assert!(!plan.elites.is_empty(), "the search's elites are still shown");
    }
}

#[test]
fn residuals_fall_with_the_inner_iterations() {
    // The bench's five moving cars; one CEM iteration from the straight line.
    let pr = Problem::five_cars();
    let mut means = Vec::new();
    for inner in [1, 2, 4, 8, 16, 32] {
        let mut planner =
            CemPlanner::new(PlannerConfig { inner_iterations: inner, cem_iterations: 1, ..PlannerConfig::default() });
        let plan = planner.plan(&pr);
        means.push((inner, plan.obstacle_residual + plan.road_residual, plan.meta_cost));
    }
    eprintln!("inner iterations, best residual, best meta-cost: {means:?}");
    // The residual within the feasibility tolerance (the best plan may keep
    // a few mm of it for a lower cost: the ranking is by feasibility, then
    // meta-cost), the meta-cost lower.
    assert!(means[5].1 <= planner::cem::FEASIBILITY_TOLERANCE && means[5].2 < means[0].2, "{means:?}");
    assert!(means[3].2 < means[0].2, "{means:?}");
}

/// A NaN target spoils the CEM distribution; the planner must come back
/// (it once looped forever factorising a NaN covariance) and say it reset.
#[test]
fn a_nan_target_does_not_hang_the_planner() {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut planner = CemPlanner::new(PlannerConfig { samples: 50, ..PlannerConfig::default() });
        for _ in 0..3 {
            planner.plan(&problem(f64::NAN, vec![]));
        }
        let resets = planner.resets;
        // And it plans normally again once the input is finite.
        let plan = planner.plan(&problem(1.0, vec![]));
        tx.send((resets, plan.best.s.iter().all(|v| v.is_finite()))).unwrap();
    });
    let (resets, finite) =
        rx.recv_timeout(std::time::Duration::from_secs(60)).expect("the planner hung on a NaN target");
    assert!(resets > 0, "the spoilt distribution was not reset");
    assert!(finite, "no finite plan after the input became finite");
}

/// The problem's s is measured from the ego's rear axle, so a plan for the
/// car's centre starts at s0 != 0 (agents::planned). Moving s0 and every
/// obstacle by the same distance must move every cycle's plan by it: the
/// warm start once re-centred the next cycle's mean on s = 0, s0 behind.
#[test]
fn plans_move_with_the_initial_position_over_cycles() {
    let plans = |s0: f64| {
        let mut planner = CemPlanner::new(PlannerConfig { samples: 200, ..PlannerConfig::default() });
        let car = Obstacle { s: 12.0 + s0, d: -1.75, vs: 1.0, vd: 0.0, a: 4.0, b: 1.6 };
        let mut pr = problem(1.0, vec![car]);
        pr.s0[0] = s0;
        (0..4).map(|_| planner.plan(&pr).best).collect::<Vec<_>>()
    };
    let shift = 1.3;
    for (cycle, (a, b)) in plans(0.0).iter().zip(&plans(shift)).enumerate() {
        let worst = a.s.iter().zip(&b.s).map(|(a, b)| (b - a - shift).abs()).fold(0.0, f64::max);
        let worst_d = a.d.iter().zip(&b.d).map(|(a, b)| (b - a).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-3 && worst_d < 1e-3, "cycle {cycle}: s off by {worst} m, d by {worst_d} m");
    }
}

/// A plan never drives backwards along s, even where backing away from a
/// car coming down a lane too narrow to pass would keep out of its ellipse:
/// the planner once returned such plans (-0.5 to -1.2 m/s) as feasible.
#[test]
fn plans_never_reverse() {
    for (s, vs) in [(9.0, -1.5), (7.0, -1.0), (12.0, -2.5)] {
        let car = Obstacle { s, d: -1.75, vs, vd: 0.0, a: 4.0, b: 1.6 };
        let mut pr = problem(-1.75, vec![car]);
        (pr.d_min, pr.d_max) = (-2.0, -1.5);
        pr.s0[1] = 0.0;
        let plan = CemPlanner::new(PlannerConfig::default()).plan(&pr);
        let slowest = plan.best.vs.iter().fold(f64::INFINITY, |a, &b| a.min(b));
        assert!(slowest > -0.05, "car at {s} m: the plan reverses at {slowest} m/s: {:?}", plan.best.vs);
    }
}

/// The trace shows every iteration of a first cycle's batch, and the
/// optimizer takes it closer to the ellipses (on the bench's five cars the
/// median obstacle residual falls from 6.0 to 0 within 20 iterations).
#[test]
fn the_trace_shows_the_batch_converging_on_the_obstacles() {
    let ob = |s: f64, d: f64, vs: f64| Obstacle { s, d, vs, vd: 0.0, a: 4.0, b: 2.1 };
    let pr = problem(4.0, vec![ob(9.0, -1.75, 1.0), ob(-6.0, 1.75, 4.0), ob(20.0, 5.25, -3.0), ob(30.0, -5.25, 2.0)]);
    let planner = CemPlanner::new(PlannerConfig { samples: 200, ..PlannerConfig::default() });
    let trace = planner.trace(&pr, 20);
    assert_eq!(trace.iter().map(|p| p.iteration).collect::<Vec<_>>(), (1..=20).collect::<Vec<_>>());
    assert!(trace.iter().all(|p| p.cost.is_finite() && (0.0..=1.0).contains(&p.feasible)));
    assert!(trace[19].obstacle < 0.1 * trace[0].obstacle, "{:?} -> {:?}", trace[0], trace[19]);
}

/// The medians (cost, obstacle, road and dynamics residuals, feasible share)
/// after 10 iterations on the first cycle's samples, recorded with the
/// default weights and tolerance when they last changed (the bounds'
/// penalties to 10, one tolerance of 0.05): a faster optimizer must be no
/// worse on any, to rounding. (The stacked iteration gave the medians of the
/// one before it to 1e-12.)
#[test]
fn the_optimizer_is_no_worse_than_its_reference() {
    let obstacle = |s: f64, d: f64, vs: f64| Obstacle { s, d, vs, vd: 0.0, a: 4.0, b: 2.1 };
    let cases = [
        ("free", problem(4.0, vec![]), [552.162, 0.0, 0.0, 0.126, 0.392]),
        ("head-on", problem(-1.75, vec![obstacle(25.0, -1.75, -3.0)]), [83.666, 0.0, 0.0, 0.0, 0.56]),
        ("bench", Problem::five_cars(), [631.277, 0.316, 0.0, 0.322, 0.101]),
    ];
    let planner = CemPlanner::new(PlannerConfig::default());
    let got: Vec<_> = cases.iter().map(|(name, pr, _)| (name, planner.trace(pr, 10)[9])).collect();
    for ((_, _, [cost, obstacle, road, dynamics, feasible]), (name, p)) in cases.iter().zip(&got) {
        let all = format!("{name} is worse; all: {got:#?}");
        assert!(p.cost <= cost * 1.005 + 0.01, "{all}");
        assert!(p.obstacle <= obstacle + 0.005 && p.road <= road + 0.005, "{all}");
        assert!(p.dynamics <= dynamics + 0.01, "{all}");
        assert!(p.feasible >= feasible - 0.01, "{all}");
    }
}
