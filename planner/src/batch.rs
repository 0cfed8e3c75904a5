//! The batch non-convex trajectory optimizer (after Adajania et al., RA-L
//! 2022): many copies of the planning problem solved at once by alternating
//! minimisation. Ellipse, speed and acceleration constraints are rewritten
//! in polar form and projected in closed form for every sample, step and
//! obstacle; the coefficients then come from a QP whose KKT matrix is the
//! same for every sample, factorised once and applied to the whole batch as
//! one matrix product. The convex groups (speed and acceleration bounds,
//! road edges) carry scaled-ADMM duals per step, so that a batch converges
//! to the QP's optimum when its bounds are active (tests/qp_optimum.rs); the
//! obstacles keep the reference's multipliers, which make samples
//! collision-free in fewer iterations (`projection`).
//!
//! An iteration is two products per axis: the trajectories from the
//! coefficients' free part (the coefficients less their constant part, in
//! the equality constraints' null space: 7 and 6 numbers, not 11), and that
//! free part from the targets through the KKT inverse and the basis'
//! transpose, premultiplied. Between them the trajectories lie in lanes (a
//! row per quantity and step, the samples along it), so that the
//! projections vectorise over samples.

use nalgebra::{DMatrix, DVector};

use crate::bernstein::Basis;
use crate::gemm::{gemm, Layout};
use crate::lane_product::{product, LaneMatrix};
use crate::projection::{ellipse_radii2, row, Lane, Projection, Track};

/// A traffic vehicle, predicted at constant velocity, in the ego-centred
/// Frenet frame (s relative to the ego's, d as the road's), with the
/// semi-axes (m) of the axis-aligned ellipse the ego's centre must stay out of.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Obstacle {
    /// Position along s relative to the ego (m).
    pub s: f64,
    /// Lateral position (m).
    pub d: f64,
    /// Velocity along s (m/s).
    pub vs: f64,
    /// Lateral velocity (m/s).
    pub vd: f64,
    /// Semi-axis along s (m).
    pub a: f64,
    /// Semi-axis along d (m).
    pub b: f64,
}

/// One planning problem (paper eq. 4), in the ego-centred Frenet frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// Initial (position, velocity, acceleration) along s and d.
    pub s0: [f64; 3],
    /// Initial (position, velocity, acceleration) along d.
    pub d0: [f64; 3],
    /// Desired speed (m/s).
    pub v_des: f64,
    /// Lateral offset to go to (the features' side).
    pub y_feat: f64,
    /// Road edges for the ego's centre (m).
    pub d_min: f64,
    /// Road edge for the ego's centre on the left (m).
    pub d_max: f64,
    /// Speed bound (m/s).
    pub v_max: f64,
    /// Acceleration bound (m/s^2).
    pub a_max: f64,
    /// Vehicles to keep out of, predicted at constant velocity.
    pub obstacles: Vec<Obstacle>,
}

impl Problem {
    /// The planner's reference problem, used by its tests and `drbench bench
    /// planner`: the ego at 3 m/s in the right lane (d = -1.75 m) of a
    /// four-lane road (centre bounds +-6 m), v_des 3 m/s, speed bound 6 m/s,
    /// acceleration bound 2 m/s^2, going to `y_feat` among `obstacles`.
    pub fn reference(y_feat: f64, obstacles: Vec<Obstacle>) -> Problem {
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

    /// The reference problem toward `y_feat` 4 m among five moving cars (in
    /// both lanes of each direction, ahead, beside and behind): the problem
    /// `drbench bench planner` times and the planner's regression tests use.
    pub fn five_cars() -> Problem {
        let car = |s: f64, d: f64, vs: f64| Obstacle { s, d, vs, vd: 0.0, a: 4.0, b: 2.1 };
        Problem::reference(
            4.0,
            vec![
                car(9.0, -1.75, 1.0),
                car(-6.0, 1.75, 4.0),
                car(20.0, 5.25, -3.0),
                car(30.0, -5.25, 2.0),
                car(4.0, 5.25, 3.0),
            ],
        )
    }
}

/// Weights of the cost terms and penalties of the constraint groups.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Weights {
    /// Weight of the squared acceleration.
    pub acceleration: f64,
    /// Weight of the squared lateral offset from `y_feat`.
    pub lateral: f64,
    /// Weight of the squared speed error.
    pub speed: f64,
    /// Penalty parameters of the constraint groups (fixed, so the KKT
    /// factorisation is fixed).
    pub rho_obstacle: f64,
    /// Penalty of the speed bound.
    pub rho_velocity: f64,
    /// Penalty of the acceleration bound.
    pub rho_acceleration: f64,
    /// Penalty of the road edges.
    pub rho_lane: f64,
}

impl Default for Weights {
    fn default() -> Self {
        // The paper's eq. 4 weighs its three terms equally. The speed and
        // acceleration bounds' penalties are ten times the others': at 1
        // the batches' residual in them grew with the iterations (docs/planner.md).
        Self {
            acceleration: 1.0,
            lateral: 1.0,
            speed: 1.0,
            rho_obstacle: 3.0,
            rho_velocity: 10.0,
            rho_acceleration: 10.0,
            rho_lane: 2.0,
        }
    }
}

/// The per-axis QP, factorised: c = m1 q + m2 b_eq. Every such c keeps the
/// equality constraints, so it is c0 + N z for the constant part c0 = m2
/// b_eq (+ m1 of a constant q) and an orthonormal basis N of the
/// constraints' null space, with z = N^T m1 q: the optimizer iterates on z,
/// 7 and 6 numbers a sample per axis instead of 11.
struct AxisQp {
    m1: DMatrix<f64>,
    m2: DMatrix<f64>,
    /// N (coefficients x free directions).
    null: DMatrix<f64>,
}

impl AxisQp {
    fn new(h: &DMatrix<f64>, a_eq: DMatrix<f64>) -> AxisQp {
        let n = h.nrows();
        let e = a_eq.nrows();
        let mut k = DMatrix::zeros(n + e, n + e);
        k.view_mut((0, 0), (n, n)).copy_from(h);
        k.view_mut((0, n), (n, e)).copy_from(&a_eq.transpose());
        k.view_mut((n, 0), (e, n)).copy_from(&a_eq);
        let inv = k.lu().try_inverse().expect("the planner's KKT matrix is invertible by construction");
        // The null space: the eigenvectors of the projector onto it,
        // I - A^+ A, with eigenvalue 1 (the others are 0).
        let pinv = a_eq.clone().pseudo_inverse(1e-12).expect("the constraints' pseudo-inverse exists");
        let projector = DMatrix::identity(n, n) - pinv * &a_eq;
        let eigen = projector.symmetric_eigen();
        let free: Vec<_> =
            (0..n).filter(|&i| eigen.eigenvalues[i] > 0.5).map(|i| eigen.eigenvectors.column(i)).collect();
        assert_eq!(free.len(), n - e, "the planner's equality constraints are independent by construction");
        AxisQp {
            m1: inv.view((0, 0), (n, n)).into_owned(),
            m2: inv.view((0, n), (n, e)).into_owned(),
            null: DMatrix::from_columns(&free),
        }
    }

    /// Free directions.
    fn free(&self) -> usize {
        self.null.ncols()
    }
}

/// What `optimize_observed` shows the batch to after each iteration.
pub type Observer<'a> = dyn FnMut(usize, &Batch) + 'a;

/// The factorised problem structure shared by every sample and cycle.
pub struct BatchOptimizer {
    /// The trajectories' Bernstein basis.
    pub basis: Basis,
    /// Cost weights and penalties.
    pub weights: Weights,
    qp_s: AxisQp,
    qp_d: AxisQp,
    /// Position, velocity and acceleration at every step from the
    /// coefficients: [P; P'; P''] (3 steps x coefficients).
    forward: DMatrix<f64>,
    /// `forward` in the lanes' type, packed for `lane_product`.
    forward_lanes: LaneMatrix,
    /// Per axis, the free part z of the coefficients from the targets:
    /// N^T M1 [P; P'; P'']^T (free directions x 3 steps), M1 the KKT
    /// inverse's cost block, in the lanes' type, packed.
    solve_s: LaneMatrix,
    solve_d: LaneMatrix,
    obstacles: usize,
}

/// A batch of samples: coefficient columns along s and d.
#[derive(Clone, Debug)]
pub struct Batch {
    /// Coefficients along s, one column per sample.
    pub cs: DMatrix<f64>,
    /// Coefficients along d, one column per sample.
    pub cd: DMatrix<f64>,
}

impl Batch {
    /// The batch of one sample whose coefficients are (c_s, c_d) stacked.
    pub fn one(c: &DVector<f64>) -> Batch {
        let nc = c.len() / 2;
        Batch {
            cs: DMatrix::from_column_slice(nc, 1, &c.as_slice()[..nc]),
            cd: DMatrix::from_column_slice(nc, 1, &c.as_slice()[nc..]),
        }
    }
}

/// What a batch's samples are worth after optimisation.
#[derive(Clone, Debug, Default)]
pub struct Scores {
    /// The problem's cost (eq. 4's objective) per sample.
    pub cost: Vec<f64>,
    /// Constraint residuals per sample: obstacle, road, speed and acceleration.
    pub obstacle: Vec<f64>,
    /// Road-edge residual per sample.
    pub road: Vec<f64>,
    /// Speed and acceleration residual per sample.
    pub dynamics: Vec<f64>,
    /// Curvature excess over kappa_max, summed over steps.
    pub curvature: Vec<f64>,
}

impl Scores {
    /// Appends another batch's scores (the next samples).
    pub fn append(&mut self, mut other: Scores) {
        self.cost.append(&mut other.cost);
        self.obstacle.append(&mut other.obstacle);
        self.road.append(&mut other.road);
        self.dynamics.append(&mut other.dynamics);
        self.curvature.append(&mut other.curvature);
    }
}

impl BatchOptimizer {
    /// `obstacles`: how many obstacle slots the factorisation is for (a
    /// slot the problem leaves empty projects every point onto itself).
    pub fn new(basis: Basis, weights: Weights, obstacles: usize) -> BatchOptimizer {
        let w = weights;
        let (p, pd, pdd) = (&basis.p, &basis.pdot, &basis.pddot);
        let ptp = p.transpose() * p;
        let pdtpd = pd.transpose() * pd;
        let pddtpdd = pdd.transpose() * pdd;
        let m = obstacles as f64;
        let common =
            &pddtpdd * (w.acceleration + w.rho_acceleration) + &pdtpd * w.rho_velocity + &ptp * (w.rho_obstacle * m);
        // The speed term (|v| - v_des)^2 acts on both axes' velocities.
        let common = common + &pdtpd * w.speed;
        let h_s = common.clone();
        let h_d = &common + &ptp * (w.lateral + w.rho_lane);
        let last = basis.steps() - 1;
        let rows = |rows: &[(&DMatrix<f64>, usize)]| {
            DMatrix::from_rows(&rows.iter().map(|(m, r)| m.row(*r).into_owned()).collect::<Vec<_>>())
        };
        // s: initial position, velocity, acceleration, final acceleration;
        // d: the same and the final lateral velocity.
        let a_s = rows(&[(p, 0), (pd, 0), (pdd, 0), (pdd, last)]);
        let a_d = rows(&[(p, 0), (pd, 0), (pdd, 0), (pd, last), (pdd, last)]);
        let qp_s = AxisQp::new(&h_s, a_s);
        let qp_d = AxisQp::new(&h_d, a_d);
        let forward = DMatrix::from_rows(
            &p.row_iter().chain(pd.row_iter()).chain(pdd.row_iter()).map(|r| r.into_owned()).collect::<Vec<_>>(),
        );
        let backward = forward.transpose();
        BatchOptimizer {
            solve_s: lane_matrix(&(qp_s.null.transpose() * &qp_s.m1 * &backward)),
            solve_d: lane_matrix(&(qp_d.null.transpose() * &qp_d.m1 * &backward)),
            forward_lanes: lane_matrix(&forward),
            qp_s,
            qp_d,
            forward,
            obstacles,
            basis,
            weights,
        }
    }

    /// Floating-point operations of one iteration's matrix products for
    /// `samples` samples: per axis the trajectories (3 steps x (free
    /// directions + 1), the last column the constant part) and the free
    /// part from the targets (free directions x 3 steps), a multiply and an
    /// add each. The first iteration's trajectories, from the samples' own
    /// coefficients (3 steps x coefficients), are counted as the others'.
    pub fn product_flop_per_iteration(&self, samples: usize) -> f64 {
        let rows = 3 * self.basis.steps();
        let axis = |qp: &AxisQp| rows * (qp.free() + 1) + qp.free() * rows;
        (2 * (axis(&self.qp_s) + axis(&self.qp_d)) * samples) as f64
    }

    /// The equality right-hand sides of a problem, per axis.
    fn b_eq(&self, pr: &Problem) -> (DVector<f64>, DVector<f64>) {
        let s = DVector::from_vec(vec![pr.s0[0], pr.s0[1], pr.s0[2], 0.0]);
        let d = DVector::from_vec(vec![pr.d0[0], pr.d0[1], pr.d0[2], 0.0, 0.0]);
        (s, d)
    }

    /// The problem's obstacles' centres at every step, and semi-axes.
    fn obstacle_tracks(&self, pr: &Problem) -> Vec<Track<f64>> {
        let t = &self.basis.times;
        pr.obstacles
            .iter()
            .take(self.obstacles)
            .map(|o| Track {
                s: t.iter().map(|t| o.s + o.vs * t).collect(),
                d: t.iter().map(|t| o.d + o.vd * t).collect(),
                a: o.a,
                b: o.b,
            })
            .collect()
    }

    /// Runs `iterations` of alternating minimisation on every sample.
    pub fn optimize(&self, pr: &Problem, batch: &mut Batch, iterations: usize) {
        self.iterate(pr, batch, iterations, None);
    }

    /// `optimize`, showing `observe` the batch after each iteration (1-based).
    pub fn optimize_observed(
        &self,
        pr: &Problem,
        batch: &mut Batch,
        iterations: usize,
        observe: &mut dyn FnMut(usize, &Batch),
    ) {
        self.iterate(pr, batch, iterations, Some(observe));
    }

    /// Each iteration: the trajectories from the coefficients; their
    /// closed-form projections onto the constraint sets, the bounds' duals,
    /// the obstacles' multipliers and the QP's targets (`Projection`); the
    /// QP for every sample at once. Obstacle slots the problem leaves empty
    /// project every point onto itself (as an obstacle far away would).
    fn iterate(&self, pr: &Problem, batch: &mut Batch, iterations: usize, mut observe: Option<&mut Observer>) {
        let w = self.weights;
        let b = &self.basis;
        let (n, nc, m) = (b.steps(), b.coefficients(), batch.cs.ncols());
        let (bs, bd) = self.b_eq(pr);
        // The constant part of the QP's solution c0: the equality
        // constraints' and the objective's linear term toward y_feat's.
        let lateral = DVector::from_fn(nc, |i, _| b.p.column(i).sum() * w.lateral * pr.y_feat);
        let offset_s = &self.qp_s.m2 * &bs;
        let offset_d = &self.qp_d.m2 * &bd + &self.qp_d.m1 * &lateral;
        // Per axis, c = [N | c0] [z; 1], and the trajectories [P; P'; P''] c.
        let lift = |qp: &AxisQp, c0: &DVector<f64>| {
            let mut lift = DMatrix::zeros(nc, qp.free() + 1);
            lift.view_mut((0, 0), (nc, qp.free())).copy_from(&qp.null);
            lift.set_column(qp.free(), c0);
            lift
        };
        let (lift_s, lift_d) = (lift(&self.qp_s, &offset_s), lift(&self.qp_d, &offset_d));
        let (forward_s, forward_d) = (lane_matrix(&(&self.forward * &lift_s)), lane_matrix(&(&self.forward * &lift_d)));
        let (lift_s, lift_d) = (lane_matrix(&lift_s), lane_matrix(&lift_d));
        let (fs, fd) = (self.qp_s.free(), self.qp_d.free());
        let mut projection = Projection::new(pr, w, &self.obstacle_tracks(pr), self.obstacles, n, m);
        // Every buffer in lanes: the coefficients (a row per coefficient),
        // [z; 1] (a row per free direction and a row of ones), the
        // trajectories and the targets (a row per quantity and step).
        let (mut cs, mut cd) = (row_major(&batch.cs), row_major(&batch.cd));
        let free = |f: usize| {
            let mut z = vec![0.0; (f + 1) * m];
            z[f * m..].fill(1.0);
            z
        };
        let (mut zs, mut zd) = (free(fs), free(fd));
        let (mut traj_s, mut traj_d) = (vec![0.0; 3 * n * m], vec![0.0; 3 * n * m]);
        let (mut target_s, mut target_d) = (vec![0.0; 3 * n * m], vec![0.0; 3 * n * m]);
        let lift_to_lanes = |cs: &mut [Lane], cd: &mut [Lane], zs: &[Lane], zd: &[Lane]| {
            product(&lift_s, zs, cs);
            product(&lift_d, zd, cd);
        };
        // A lane buffer is its matrix row by row.
        let to_batch = |batch: &mut Batch, cs: &[Lane], cd: &[Lane]| {
            batch.cs = DMatrix::from_row_slice(nc, m, cs).map(f64::from);
            batch.cd = DMatrix::from_row_slice(nc, m, cd).map(f64::from);
        };
        for iteration in 0..iterations {
            if iteration == 0 {
                // The samples as drawn, which need not keep the constraints.
                product(&self.forward_lanes, &cs, &mut traj_s);
                product(&self.forward_lanes, &cd, &mut traj_d);
            } else {
                product(&forward_s, &zs, &mut traj_s);
                product(&forward_d, &zd, &mut traj_d);
            }
            projection.targets((&traj_s, &traj_d), (&mut target_s, &mut target_d), iteration > 0);
            // z = N^T M1 [P; P'; P'']^T target, every sample at once (the
            // ones row below z stays).
            product(&self.solve_s, &target_s, &mut zs[..fs * m]);
            product(&self.solve_d, &target_d, &mut zd[..fd * m]);
            if let Some(observe) = observe.as_mut() {
                lift_to_lanes(&mut cs, &mut cd, &zs, &zd);
                to_batch(batch, &cs, &cd);
                observe(iteration + 1, batch);
            }
        }
        if iterations > 0 {
            lift_to_lanes(&mut cs, &mut cd, &zs, &zd);
        }
        to_batch(batch, &cs, &cd);
    }

    /// Cost and residuals of every sample.
    pub fn score(&self, pr: &Problem, batch: &Batch, kappa_max: f64) -> Scores {
        let n = self.basis.steps();
        let m = batch.cs.ncols();
        let (mut traj_s, mut traj_d) = (vec![0.0; 3 * n * m], vec![0.0; 3 * n * m]);
        let nc = self.basis.coefficients();
        trajectories_of(self.forward.as_slice(), nc, batch.cs.as_slice(), &mut traj_s);
        trajectories_of(self.forward.as_slice(), nc, batch.cd.as_slice(), &mut traj_d);
        let tracks = self.obstacle_tracks(pr);
        crate::simd::widest(
            #[inline(always)]
            || self.score_lanes(pr, (&traj_s, &traj_d), &tracks, kappa_max),
        )
    }

    /// `score` of trajectories in lanes.
    #[inline(always)]
    fn score_lanes(&self, pr: &Problem, traj: (&[f64], &[f64]), tracks: &[Track<f64>], kappa_max: f64) -> Scores {
        let (w, n) = (self.weights, self.basis.steps());
        let m = traj.0.len() / (3 * n);
        let (traj_s, traj_d) = traj;
        let (mut cost, mut obstacle, mut road) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
        let (mut dynamics, mut curvature, mut r2) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
        for t in 0..n {
            let (x, xd, xdd) = (row(traj_s, t, m), row(traj_s, n + t, m), row(traj_s, 2 * n + t, m));
            let (y, yd, ydd) = (row(traj_d, t, m), row(traj_d, n + t, m), row(traj_d, 2 * n + t, m));
            for k in 0..m {
                let speed = (xd[k] * xd[k] + yd[k] * yd[k]).sqrt();
                let accel2 = xdd[k] * xdd[k] + ydd[k] * ydd[k];
                let (lateral, slow) = (y[k] - pr.y_feat, speed - pr.v_des);
                cost[k] += w.acceleration * accel2 + w.lateral * lateral * lateral + w.speed * slow * slow;
                road[k] += (y[k] - pr.d_max).max(0.0) + (pr.d_min - y[k]).max(0.0);
                dynamics[k] += (speed - pr.v_max).max(0.0) + (-xd[k]).max(0.0) + (accel2.sqrt() - pr.a_max).max(0.0);
                let kappa = (xd[k] * ydd[k] - yd[k] * xdd[k]) / (speed * speed * speed + 1e-3);
                curvature[k] += (kappa.abs() - kappa_max).max(0.0);
            }
            for tr in tracks {
                if !ellipse_radii2(tr, t, x, y, &mut r2) {
                    continue;
                }
                for k in 0..m {
                    obstacle[k] += (1.0 - r2[k].sqrt()).max(0.0);
                }
            }
        }
        Scores { cost, obstacle, road, dynamics, curvature }
    }
}

/// The trajectories [x; x'; x''] of every sample along one axis, in lanes
/// (column-major samples x 3 steps), into `traj`, from `forward` (3 steps x
/// `k`, column-major) and `k` numbers per sample in `c` (column-major, one
/// column per sample), in f64 for the scores.
fn trajectories_of(forward: &[f64], k: usize, c: &[f64], traj: &mut [f64]) {
    let (rows, m) = (forward.len() / k, c.len() / k);
    let (coefficients, lanes) = (Layout::col_major(k, m).t(), Layout::col_major(m, rows));
    let forward = (forward, Layout::col_major(rows, k).t());
    gemm(1.0, (c, coefficients), forward, 0.0, (traj, lanes));
}

/// A matrix in the lanes' type, row-major (a lane buffer when its columns
/// are samples).
fn row_major(a: &DMatrix<f64>) -> Vec<Lane> {
    a.transpose().iter().map(|&x| x as Lane).collect()
}

/// A matrix in the lanes' type, packed for `product`.
fn lane_matrix(a: &DMatrix<f64>) -> LaneMatrix {
    LaneMatrix::new(&row_major(a), a.nrows())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The speed term is (|v| - v_des)^2 (paper eq. 4), not (ds/dt - v_des)^2:
    /// a plan at v_des along s that also moves sideways is too fast.
    #[test]
    fn the_speed_cost_is_of_the_speed_not_of_ds_dt() {
        let basis = Basis::new(10, 30, 5.0);
        let fit = basis.p.clone().pseudo_inverse(1e-10).unwrap();
        let t = DMatrix::from_column_slice(basis.steps(), 1, &basis.times);
        let batch = Batch { cs: &fit * (&t * 3.0), cd: &fit * &t };
        let times = basis.times.clone();
        let opt = BatchOptimizer::new(basis, Weights::default(), 0);
        let pr = Problem {
            s0: [0.0, 3.0, 0.0],
            d0: [0.0, 1.0, 0.0],
            v_des: 3.0,
            y_feat: 0.0,
            d_min: -10.0,
            d_max: 10.0,
            v_max: 6.0,
            a_max: 2.0,
            obstacles: vec![],
        };
        let cost = opt.score(&pr, &batch, 0.23).cost[0];
        let lateral: f64 = times.iter().map(|t| t * t).sum();
        let speed = times.len() as f64 * (10f64.sqrt() - 3.0).powi(2);
        assert!((cost - lateral - speed).abs() < 1e-6, "cost {cost}, expected {}", lateral + speed);
    }
}
