//! CEM-MPC around the batch optimizer (paper section IV): draw initial
//! trajectories from a Gaussian over the coefficients, optimise them all,
//! rank by the meta-cost (paper eq. 5), refit the Gaussian to the elites plus
//! fresh smooth noise, and warm-start the next receding-horizon cycle.

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use util::KeyedRng;

use crate::batch::{Batch, BatchOptimizer, Problem, Scores, Weights};
use crate::bernstein::Basis;

/// The planner's settings (paper section IV; `Default` is the benchmark's).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannerConfig {
    /// Degree of the Bernstein polynomials.
    pub degree: usize,
    /// Sample times over the horizon.
    pub steps: usize,
    /// Planning horizon (s).
    pub horizon: f64,
    /// Samples per CEM iteration.
    pub samples: usize,
    /// Elites refitted per CEM iteration.
    pub elites: usize,
    /// CEM iterations per cycle. One by default, as the paper's CEM-MPC
    /// refits its distribution once per MPC iteration, warm-starting the
    /// next (docs/notes/2026-12-20-planner-one-cem-iteration.md).
    pub cem_iterations: usize,
    /// Optimizer iterations per CEM iteration.
    pub inner_iterations: usize,
    /// Obstacle slots of the factorisation: the nearest this many vehicles.
    pub max_obstacles: usize,
    /// Cost weights and penalties.
    pub weights: Weights,
    /// Curvature bound of the meta-cost (1/m), the reference code's 0.23.
    pub kappa_max: f64,
    /// Standard deviation of the smooth (STOMP) exploration noise along s
    /// and d (m), mixed into every refit so exploration does not collapse.
    pub noise_s: f64,
    /// Standard deviation of the exploration noise along d (m).
    pub noise_d: f64,
    /// Share of the samples sent to a random lateral offset (see `sample`).
    pub lateral_share: f64,
    /// Seed of the sampling; with the cycle it keys every draw.
    pub seed: u64,
    /// Time between two cycles (s): how far the warm start advances the
    /// last plan. The agents set it to the control period.
    pub period: f64,
    /// Sample and optimise on rayon's threads; false keeps the planner on
    /// the calling thread (the plan is the same either way).
    pub parallel: bool,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        Self {
            degree: 10,
            steps: 30,
            horizon: 5.0,
            samples: 1000,
            elites: 50,
            cem_iterations: 1,
            inner_iterations: 10,
            max_obstacles: 5,
            weights: Weights::default(),
            kappa_max: 0.23,
            noise_s: 1.0,
            noise_d: 1.5,
            lateral_share: 0.2,
            seed: 0,
            period: 0.1,
            parallel: true,
        }
    }
}

/// A planned trajectory in the ego-centred Frenet frame, sampled at the
/// basis' steps.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trajectory {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Position along s, from the ego's rear axle (m).
    pub s: Vec<f64>,
    /// Lateral position (m).
    pub d: Vec<f64>,
    /// Velocity along s (m/s).
    pub vs: Vec<f64>,
    /// Lateral velocity (m/s).
    pub vd: Vec<f64>,
    /// Acceleration along s (m/s^2).
    pub as_: Vec<f64>,
    /// Lateral acceleration (m/s^2).
    pub ad: Vec<f64>,
}

/// One cycle's result.
#[derive(Clone, Debug, Default)]
pub struct Plan {
    /// The plan to follow.
    pub best: Trajectory,
    /// The elites, for telemetry.
    pub elites: Vec<Trajectory>,
    /// The best sample's meta-cost, cost and constraint residuals.
    pub meta_cost: f64,
    /// Its cost (eq. 4's objective).
    pub cost: f64,
    /// Its obstacle residual.
    pub obstacle_residual: f64,
    /// Its road-edge residual.
    pub road_residual: f64,
    /// Its speed and acceleration residual.
    pub dynamics_residual: f64,
    /// Whether this plan keeps every constraint (obstacle ellipses, road
    /// edges, speed and acceleration bounds, no reversing) within its
    /// tolerance.
    pub feasible: bool,
    /// True when, nothing being feasible, the plan is the fallback: brake
    /// at the acceleration bound, holding the lateral position.
    pub fallback: bool,
}

/// The batch's state after one optimizer iteration (`CemPlanner::trace`):
/// medians over the samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TracePoint {
    /// Iterations run (1-based).
    pub iteration: usize,
    /// Median cost (eq. 4's objective).
    pub cost: f64,
    /// Median obstacle residual (m, summed over steps).
    pub obstacle: f64,
    /// Median road-edge residual (m, summed over steps).
    pub road: f64,
    /// Median speed, reversing and acceleration residual (summed over steps).
    pub dynamics: f64,
    /// Share of the samples that are feasible.
    pub feasible: f64,
}

/// Residual of every constraint group (obstacle and road-edge in m, speed
/// and acceleration in m/s and m/s^2, each summed over the steps) above
/// which a plan counts as infeasible. One tolerance for all since the
/// speed and acceleration penalties are stiff enough for the batches to
/// meet their bounds (`Weights::default`, docs/planner.md).
pub const FEASIBILITY_TOLERANCE: f64 = 0.05;

/// Whether sample `k` keeps every constraint within its tolerance.
fn feasible(s: &Scores, k: usize) -> bool {
    s.obstacle[k] <= FEASIBILITY_TOLERANCE
        && s.road[k] <= FEASIBILITY_TOLERANCE
        && s.dynamics[k] <= FEASIBILITY_TOLERANCE
}

/// The samples best first: every feasible one before any infeasible one,
/// each group by meta-cost (ties by index, so the order is reproducible).
fn ranking(s: &Scores, meta: &[f64]) -> Vec<usize> {
    let ok: Vec<bool> = (0..meta.len()).map(|k| feasible(s, k)).collect();
    let mut order: Vec<usize> = (0..meta.len()).collect();
    order.sort_by(|&a, &b| ok[b].cmp(&ok[a]).then(meta[a].total_cmp(&meta[b])).then(a.cmp(&b)));
    order
}

/// The CEM-MPC planner: samples, optimises and refits each cycle, warm-starting the next.
pub struct CemPlanner {
    /// Its settings.
    pub config: PlannerConfig,
    optimizer: BatchOptimizer,
    /// Least-squares fit of coefficients to a sampled trajectory.
    fit: DMatrix<f64>,
    /// Cholesky factors of the smooth-noise covariance per axis, in coefficients.
    stomp_s: DMatrix<f64>,
    stomp_d: DMatrix<f64>,
    /// Coefficients of a smooth ramp from 0 at t = 0 to 1 from t = 2 s on.
    ramp: DVector<f64>,
    /// The Gaussian over (c_s, c_d) kept between cycles; the mean's s
    /// starts at 0, to be moved to the next problem's s0.
    mean: Option<DVector<f64>>,
    cov: DMatrix<f64>,
    /// Cycles whose sampling distribution was not finite or not
    /// positive semi-definite and was reset to the straight line.
    pub resets: u64,
    /// Cycles that found no feasible plan and returned the fallback.
    pub fallbacks: u64,
    cycle: u64,
}

/// The lower Cholesky factor of a positive semi-definite matrix, with the
/// least diagonal jitter (1e-9, 1e-8, ...) that makes it definite; `None`
/// if the matrix is not finite or stays indefinite (no unbounded loop).
fn cholesky_psd(m: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    if !m.iter().all(|v| v.is_finite()) {
        return None;
    }
    let n = m.nrows();
    let mut jitter = 1e-9;
    // A covariance of coefficients in metres needs far less than 1e3.
    while jitter <= 1e3 {
        if let Some(c) = (m + DMatrix::identity(n, n) * jitter).cholesky() {
            return Some(c.l());
        }
        jitter *= 10.0;
    }
    None
}

impl CemPlanner {
    /// A planner with `config`, its factorisation built once.
    pub fn new(config: PlannerConfig) -> CemPlanner {
        let basis = Basis::new(config.degree, config.steps, config.horizon);
        let nc = basis.coefficients();
        let n = basis.steps();
        let fit = basis.p.clone().pseudo_inverse(1e-10).expect("the Bernstein basis has full column rank");
        // STOMP: R = A^T A for the (N+2) x N second-difference matrix;
        // smooth noise ~ N(0, R^-1), here in coefficients, scaled to unit
        // peak standard deviation.
        let mut a = DMatrix::<f64>::zeros(n + 2, n);
        for i in 0..n {
            a[(i, i)] = 1.0;
            a[(i + 1, i)] = -2.0;
            a[(i + 2, i)] = 1.0;
        }
        let r_inv = (a.transpose() * a).try_inverse().expect("A^T A is positive definite");
        let peak = (0..n).map(|i| r_inv[(i, i)]).fold(0.0, f64::max);
        let cov_c = &fit * (r_inv / peak) * fit.transpose();
        let stomp_s = cholesky_psd(&(&cov_c * config.noise_s.powi(2))).expect("the STOMP covariance is definite");
        let stomp_d = cholesky_psd(&(&cov_c * config.noise_d.powi(2))).expect("the STOMP covariance is definite");
        let ramp = &fit
            * DVector::from_iterator(
                n,
                basis.times.iter().map(|t| {
                    let u = (t / 2.0).min(1.0);
                    u * u * (3.0 - 2.0 * u)
                }),
            );
        let optimizer = BatchOptimizer::new(basis, config.weights, config.max_obstacles);
        CemPlanner {
            config,
            optimizer,
            fit,
            stomp_s,
            stomp_d,
            ramp,
            mean: None,
            cov: DMatrix::zeros(2 * nc, 2 * nc),
            resets: 0,
            fallbacks: 0,
            cycle: 0,
        }
    }

    /// Floating-point operations of the batch optimizer's matrix products
    /// in one cycle (every CEM and optimizer iteration).
    pub fn product_flop_per_cycle(&self) -> f64 {
        let c = &self.config;
        self.optimizer.product_flop_per_iteration(c.samples) * (c.inner_iterations * c.cem_iterations) as f64
    }

    /// The trajectories' basis.
    pub fn basis(&self) -> &Basis {
        &self.optimizer.basis
    }

    /// Forgets the warm start: the next cycle starts from the straight line.
    pub fn reset(&mut self) {
        self.mean = None;
        self.cycle = 0;
    }

    /// Coefficients of a trajectory given at the basis' steps.
    fn coefficients(&self, s: &[f64], d: &[f64]) -> DVector<f64> {
        let cs = &self.fit * DVector::from_column_slice(s);
        let cd = &self.fit * DVector::from_column_slice(d);
        DVector::from_iterator(cs.len() * 2, cs.iter().chain(cd.iter()).copied())
    }

    /// The straight line at constant speed from the problem's initial state.
    pub fn straight_line(&self, pr: &Problem) -> DVector<f64> {
        let t = &self.basis().times;
        let s: Vec<f64> = t.iter().map(|t| pr.s0[0] + pr.s0[1].max(0.0) * t).collect();
        let d = vec![pr.d0[0]; t.len()];
        self.coefficients(&s, &d)
    }

    /// `samples` draws: mean + L_cov z + smooth noise, keyed by (seed,
    /// cycle, iteration, sample) so they do not depend on threads.
    ///
    /// A share of the samples (`lateral_share`) also moves sideways to a
    /// lateral offset drawn uniformly across the road, over the ramp's 2 s:
    /// when the Gaussian has settled on one side (behind an oncoming car, say)
    /// the other passages keep being tried.
    fn sample(
        &self,
        pr: &Problem,
        mean: &DVector<f64>,
        cov_l: &DMatrix<f64>,
        iteration: usize,
        samples: usize,
    ) -> Batch {
        let nc = self.basis().coefficients();
        let lateral_from = samples - (samples as f64 * self.config.lateral_share) as usize;
        let d_end = (self.basis().p.row(self.basis().steps() - 1) * mean.rows(nc, nc))[0];
        // Per sample (a column): 2 nc normals for the Gaussian, nc each for
        // the smooth noise along s and d, and for some the lateral shift.
        let mut z = DMatrix::<f64>::zeros(4 * nc, samples);
        let draw = |(k, column): (usize, &mut [f64])| {
            let mut rng = KeyedRng::new(&[self.config.seed, self.cycle, iteration as u64, k as u64]);
            column.iter_mut().for_each(|z| *z = rng.normal_ziggurat());
            (k >= lateral_from).then(|| pr.d_min + (pr.d_max - pr.d_min) * rng.uniform() - d_end)
        };
        let shifts: Vec<Option<f64>> = if self.config.parallel {
            z.as_mut_slice().par_chunks_mut(4 * nc).enumerate().map(draw).collect()
        } else {
            z.as_mut_slice().chunks_mut(4 * nc).enumerate().map(draw).collect()
        };
        let c = cov_l * z.rows(0, 2 * nc);
        let mut cs = c.rows(0, nc) + &self.stomp_s * z.rows(2 * nc, nc);
        let mut cd = c.rows(nc, nc) + &self.stomp_d * z.rows(3 * nc, nc);
        for (k, shift) in shifts.iter().enumerate() {
            cs.column_mut(k).axpy(1.0, &mean.rows(0, nc), 1.0);
            cd.column_mut(k).axpy(1.0, &mean.rows(nc, nc), 1.0);
            if let Some(shift) = shift {
                cd.column_mut(k).axpy(*shift, &self.ramp, 1.0);
            }
        }
        // The mean itself is always tried.
        cs.column_mut(0).copy_from(&mean.rows(0, nc));
        cd.column_mut(0).copy_from(&mean.rows(nc, nc));
        Batch { cs, cd }
    }

    /// `f` of 0..n in order, on rayon's threads if the planner is parallel.
    fn map_indices<T: Send>(&self, n: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
        if self.config.parallel {
            (0..n).into_par_iter().map(f).collect()
        } else {
            (0..n).map(f).collect()
        }
    }

    /// Optimises and scores a batch in fixed-size chunks, in parallel if the
    /// planner is: the same result whatever the thread count. A chunk's
    /// buffers stay in cache, and 128 is a whole number of vector lanes.
    fn optimize_and_score(&self, pr: &Problem, batch: &mut Batch, iterations: usize) -> Scores {
        const CHUNK: usize = 128;
        let m = batch.cs.ncols();
        let nc = batch.cs.nrows();
        let chunks: Vec<(Batch, Scores)> = self.map_indices(m.div_ceil(CHUNK), |c| {
            let (lo, hi) = (c * CHUNK, ((c + 1) * CHUNK).min(m));
            let mut part = Batch {
                cs: batch.cs.columns(lo, hi - lo).into_owned(),
                cd: batch.cd.columns(lo, hi - lo).into_owned(),
            };
            self.optimizer.optimize(pr, &mut part, iterations);
            let scores = self.optimizer.score(pr, &part, self.config.kappa_max);
            (part, scores)
        });
        let mut scores = Scores::default();
        for (c, (part, s)) in chunks.into_iter().enumerate() {
            let lo = c * CHUNK;
            batch.cs.view_mut((0, lo), (nc, part.cs.ncols())).copy_from(&part.cs);
            batch.cd.view_mut((0, lo), (nc, part.cd.ncols())).copy_from(&part.cd);
            scores.append(s);
        }
        scores
    }

    fn trajectory(&self, batch: &Batch, k: usize) -> Trajectory {
        let b = self.basis();
        let (cs, cd) = (batch.cs.column(k), batch.cd.column(k));
        let v = |m: &DMatrix<f64>, c: &nalgebra::DVectorView<f64>| (m * c).iter().copied().collect::<Vec<f64>>();
        Trajectory {
            t: b.times.clone(),
            s: v(&b.p, &cs),
            d: v(&b.p, &cd),
            vs: v(&b.pdot, &cs),
            vd: v(&b.pdot, &cd),
            as_: v(&b.pddot, &cs),
            ad: v(&b.pddot, &cd),
        }
    }

    /// How a first cycle's batch (samples around the straight line)
    /// converges: the medians over its samples after each of `iterations`
    /// optimizer iterations, for `drbench bench planner --trace`.
    pub fn trace(&self, pr: &Problem, iterations: usize) -> Vec<TracePoint> {
        let nc = self.basis().coefficients();
        let mut batch =
            self.sample(pr, &self.straight_line(pr), &DMatrix::zeros(2 * nc, 2 * nc), 0, self.config.samples);
        let median = |v: &[f64]| {
            let mut v = v.to_vec();
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let mut out = Vec::new();
        self.optimizer.optimize_observed(pr, &mut batch, iterations, &mut |iteration, b| {
            let s = self.optimizer.score(pr, b, self.config.kappa_max);
            let feasible = (0..s.cost.len()).filter(|&k| feasible(&s, k)).count() as f64 / s.cost.len() as f64;
            out.push(TracePoint {
                iteration,
                cost: median(&s.cost),
                obstacle: median(&s.obstacle),
                road: median(&s.road),
                dynamics: median(&s.dynamics),
                feasible,
            });
        });
        out
    }

    /// Optimises one problem from a single initial guess (no CEM): the
    /// baseline that CEM's sampling must beat on non-convex scenes.
    pub fn plan_from(&self, pr: &Problem, init: &DVector<f64>) -> Plan {
        let mut batch = Batch::one(init);
        self.optimizer.optimize(pr, &mut batch, self.config.inner_iterations * self.config.cem_iterations);
        let scores = self.optimizer.score(pr, &batch, self.config.kappa_max);
        let meta = meta_costs(&scores);
        self.plan_of(&batch, &scores, &meta, &[0])
    }

    fn plan_of(&self, batch: &Batch, scores: &Scores, meta: &[f64], order: &[usize]) -> Plan {
        let k = order[0];
        Plan {
            best: self.trajectory(batch, k),
            elites: order.iter().take(10).map(|&i| self.trajectory(batch, i)).collect(),
            meta_cost: meta[k],
            cost: scores.cost[k],
            obstacle_residual: scores.obstacle[k],
            road_residual: scores.road[k],
            dynamics_residual: scores.dynamics[k],
            feasible: feasible(scores, k),
            fallback: false,
        }
    }

    /// The fallback when nothing is feasible: brake to a stop within the
    /// acceleration bound, holding the lateral position, scored like a
    /// sample. The speed falls as a smoothstep over T = 1.5 v0 / a_max (its
    /// steepest slope is then a_max), smooth enough for the basis to fit.
    fn braking(&self, pr: &Problem, elites: Vec<Trajectory>) -> Plan {
        let v0 = pr.s0[1].max(0.0);
        let stop = (1.5 * v0 / pr.a_max).max(1e-3);
        let t = &self.basis().times;
        // s = s0 + v0 (t - T (u^3 - u^4 / 2)), u = t / T, the smoothstep's integral.
        let s: Vec<f64> = t
            .iter()
            .map(|&t| {
                let u = (t / stop).min(1.0);
                pr.s0[0] + v0 * (t.min(stop) - stop * (u.powi(3) - u.powi(4) / 2.0))
            })
            .collect();
        let batch = Batch::one(&self.coefficients(&s, &vec![pr.d0[0]; t.len()]));
        let scores = self.optimizer.score(pr, &batch, self.config.kappa_max);
        Plan { elites, fallback: true, ..self.plan_of(&batch, &scores, &meta_costs(&scores), &[0]) }
    }

    /// One receding-horizon cycle.
    pub fn plan(&mut self, pr: &Problem) -> Plan {
        let cfg = self.config;
        let nc = self.basis().coefficients();
        let mut mean = match self.mean.take() {
            // The Bernstein basis sums to one: adding s0 to every s
            // coefficient moves the whole plan to start at s0.
            Some(mut m) => {
                m.rows_mut(0, nc).add_scalar_mut(pr.s0[0]);
                m
            }
            None => {
                self.cov = DMatrix::zeros(2 * nc, 2 * nc);
                self.straight_line(pr)
            }
        };
        let mut result = None;
        for it in 0..cfg.cem_iterations {
            let cov_l = match cholesky_psd(&self.cov) {
                Some(l) => l,
                None => {
                    // A non-finite problem (a NaN target, say) spoilt the
                    // distribution: start again from the straight line.
                    self.resets += 1;
                    self.cov = DMatrix::zeros(2 * nc, 2 * nc);
                    mean = self.straight_line(pr);
                    DMatrix::zeros(2 * nc, 2 * nc)
                }
            };
            let mut batch = self.sample(pr, &mean, &cov_l, it, cfg.samples);
            let scores = self.optimize_and_score(pr, &mut batch, cfg.inner_iterations);
            let meta = meta_costs(&scores);
            let order = ranking(&scores, &meta);
            // Refit to the elites, weighted by exp(-(J - J_min) / T), smoothed.
            let elites = &order[..cfg.elites.min(cfg.samples)];
            let j_min = meta[elites[0]];
            let temp = (meta[elites[elites.len() - 1]] - j_min).max(1e-6);
            let wts: Vec<f64> = elites.iter().map(|&i| (-(meta[i] - j_min) / temp).exp()).collect();
            let wsum: f64 = wts.iter().sum();
            let col = |i: usize| {
                DVector::from_iterator(2 * nc, batch.cs.column(i).iter().chain(batch.cd.column(i).iter()).copied())
            };
            let mut em = DVector::zeros(2 * nc);
            for (&i, w) in elites.iter().zip(&wts) {
                em.axpy(w / wsum, &col(i), 1.0);
            }
            let mut ec = DMatrix::zeros(2 * nc, 2 * nc);
            for (&i, w) in elites.iter().zip(&wts) {
                let dv = col(i) - &em;
                ec += (&dv * dv.transpose()) * (w / wsum);
            }
            mean = &mean * 0.4 + em * 0.6;
            self.cov = &self.cov * 0.4 + ec * 0.6 + DMatrix::identity(2 * nc, 2 * nc) * 0.01;
            if it + 1 == cfg.cem_iterations {
                result = Some(self.plan_of(&batch, &scores, &meta, &order));
            }
        }
        let plan = result.expect("at least one CEM iteration");
        // The search goes on from its best sample, feasible or not.
        self.warm_start(&plan);
        self.cycle += 1;
        if plan.feasible {
            return plan;
        }
        self.fallbacks += 1;
        self.braking(pr, plan.elites)
    }

    /// The next cycle starts from this plan, advanced by one period and
    /// re-centred so that it starts at s = 0 (`plan` moves it to s0).
    fn warm_start(&mut self, plan: &Plan) {
        let dt = self.config.period;
        let b = &plan.best;
        let at = |v: &[f64], t: f64| {
            let x = (t / b.t[b.t.len() - 1] * (b.t.len() - 1) as f64).min((b.t.len() - 1) as f64);
            let i = (x.floor() as usize).min(b.t.len() - 2);
            v[i] + (v[i + 1] - v[i]) * (x - i as f64)
        };
        let s0 = at(&b.s, dt);
        let (s, d): (Vec<f64>, Vec<f64>) = self
            .basis()
            .times
            .iter()
            .map(|&t| {
                let te = t + dt;
                let beyond = (te - b.t[b.t.len() - 1]).max(0.0);
                (at(&b.s, te) + b.vs[b.vs.len() - 1] * beyond - s0, at(&b.d, te))
            })
            .unzip();
        self.mean = Some(self.coefficients(&s, &d));
    }
}

/// Paper eq. 5: cost + curvature excess + road-boundary excess, plus the
/// constraint residuals, which order the infeasible plans among themselves
/// (`ranking` puts every feasible one first).
fn meta_costs(s: &Scores) -> Vec<f64> {
    (0..s.cost.len())
        .map(|k| s.cost[k] + s.curvature[k] + 1e3 * (s.obstacle[k] + s.road[k]) + 1e2 * s.dynamics[k])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scores(cost: &[f64], obstacle: &[f64], dynamics: &[f64]) -> Scores {
        let zeros = vec![0.0; cost.len()];
        Scores {
            cost: cost.to_vec(),
            obstacle: obstacle.to_vec(),
            road: zeros.clone(),
            dynamics: dynamics.to_vec(),
            curvature: zeros,
        }
    }

    /// A costly feasible plan outranks a cheap one through an obstacle (the
    /// residual's weight once let it win), and a plan over the speed or
    /// acceleration bound is not feasible.
    #[test]
    fn feasible_plans_rank_first_whatever_their_cost() {
        let s = scores(&[5000.0, 100.0, 50.0, 4000.0], &[0.0, 0.5, 0.0, 0.0], &[0.0, 0.0, 1.5, 0.0]);
        let meta = meta_costs(&s);
        assert!(meta[1] < meta[0], "the cheap infeasible plan has the lower meta-cost");
        assert_eq!(ranking(&s, &meta), vec![3, 0, 2, 1]);
        assert!(!feasible(&s, 2), "over the dynamic bounds");
    }
}
