//! The batch non-convex trajectory optimizer (after Adajania et al., RA-L
//! 2022): many copies of the planning problem solved at once by alternating
//! minimisation. Ellipse, speed and acceleration constraints are rewritten
//! in polar form and projected in closed form for every sample, step and
//! obstacle; the coefficients then come from a QP whose KKT matrix is the
//! same for every sample, factorised once and applied to the whole batch as
//! one matrix product. The convex groups (speed and acceleration bounds,
//! road edges) carry scaled-ADMM duals per step, so that a batch converges
//! to the QP's optimum when its bounds are active (tests/qp_optimum.rs); the
//! obstacles keep the reference's multipliers per coefficient, which make
//! samples collision-free in fewer iterations.

use nalgebra::{DMatrix, DVector};

use crate::bernstein::Basis;

/// The projection of a velocity (vx, vy) onto the plans' set: no faster
/// than `v_max` and never backwards along s (the half-disc vx >= 0,
/// |v| <= v_max).
fn project_velocity(vx: f64, vy: f64, v_max: f64) -> (f64, f64) {
    let v2 = vx * vx + vy * vy;
    if vx < 0.0 {
        // Behind the half-disc's straight edge the nearest point is on it.
        (0.0, vy.clamp(-v_max, v_max))
    } else if v2 > v_max * v_max {
        let scale = v_max / v2.sqrt();
        (vx * scale, vy * scale)
    } else {
        (vx, vy)
    }
}

/// The unit direction of a velocity (vx, vy), along s when it is zero: the
/// direction of the speed term's target.
fn direction(vx: f64, vy: f64) -> (f64, f64) {
    let v2 = vx * vx + vy * vy;
    if v2 > 1e-12 {
        let inv = 1.0 / v2.sqrt();
        (vx * inv, vy * inv)
    } else {
        (1.0, 0.0)
    }
}

/// The closed-form projections of one iteration, for one sample at a time.
struct Projection<'a> {
    pr: &'a Problem,
    weights: Weights,
    /// The problem's obstacles: centre per step (s, d) and semi-axes (a, b).
    tracks: Vec<(Vec<f64>, Vec<f64>, f64, f64)>,
    /// Obstacle slots the problem leaves empty.
    empty_slots: f64,
    /// Steps.
    n: usize,
}

impl Projection<'_> {
    /// Dual values per sample: velocity and acceleration (x, y) and the
    /// lane, each per step.
    fn duals(&self) -> usize {
        5 * self.n
    }

    /// One sample's targets from its trajectories `traj` ([x; x'; x''] along
    /// s and d), each constraint group's times its penalty, in `target`
    /// (same layout); the speed term's targets in `speed`.
    ///
    /// The convex groups (speed and acceleration bounds, road edges) as
    /// scaled ADMM has them: for a group's value a (A c) and dual u, p = a + u
    /// is projected onto the group's set, z = proj(p); the dual becomes
    /// u = p - z and the target is z - u = 2 z - p. At a fixed point the duals
    /// are the constraints' scaled multipliers, so an active bound is held
    /// where the optimum holds it, not wherever the sample first met it. The
    /// obstacles (non-convex) keep the reference's form: the target is the
    /// projection of the point itself, and their residual, penalty times
    /// (projection - point) summed over slots, goes in `obstacle_residual`
    /// for the multipliers kept per coefficient.
    fn sample(
        &self,
        traj: (&[f64], &[f64]),
        dual: &mut [f64],
        target: (&mut [f64], &mut [f64]),
        speed: (&mut [f64], &mut [f64]),
        obstacle_residual: (&mut [f64], &mut [f64]),
    ) {
        let (n, w, pr) = (self.n, &self.weights, self.pr);
        let (dual_v, rest) = dual.split_at_mut(2 * n);
        let (dual_a, dual_lane) = rest.split_at_mut(2 * n);
        let (x, y) = (&traj.0[..n], &traj.1[..n]);
        let (ox, oy) = (&mut target.0[..n], &mut target.1[..n]);
        // Obstacles: the nearest point outside each ellipse, summed over
        // slots (an empty slot's projection is the point itself).
        for t in 0..n {
            ox[t] = self.empty_slots * x[t];
            oy[t] = self.empty_slots * y[t];
        }
        for (cs, cd, a, b) in &self.tracks {
            let (cs, cd, ia2, ib2) = (&cs[..n], &cd[..n], 1.0 / (a * a), 1.0 / (b * b));
            let r2 = |t: usize| {
                let (dx, dy) = (x[t] - cs[t], y[t] - cd[t]);
                dx * dx * ia2 + dy * dy * ib2
            };
            // Most samples pass most obstacles by: one cheap pass finds
            // those, whose projection is the point itself.
            if (0..n).map(r2).fold(f64::INFINITY, f64::min) >= 1.0 {
                for t in 0..n {
                    ox[t] += x[t];
                    oy[t] += y[t];
                }
                continue;
            }
            for t in 0..n {
                let r2 = r2(t);
                let (px, py) = if r2 >= 1.0 {
                    (x[t], y[t])
                } else if r2 > 1e-18 {
                    // Onto the boundary along the ray from the centre.
                    let r = r2.sqrt();
                    (cs[t] + (x[t] - cs[t]) / r, cd[t] + (y[t] - cd[t]) / r)
                } else {
                    // A point at the centre is pushed sideways.
                    (cs[t], cd[t] + b)
                };
                ox[t] += px;
                oy[t] += py;
            }
        }
        let slots = self.empty_slots + self.tracks.len() as f64;
        let (rx, ry) = (&mut obstacle_residual.0[..n], &mut obstacle_residual.1[..n]);
        for t in 0..n {
            rx[t] = w.rho_obstacle * (ox[t] - slots * x[t]);
            ry[t] = w.rho_obstacle * (oy[t] - slots * y[t]);
        }
        for t in 0..n {
            let p = y[t] + dual_lane[t];
            let z = p.clamp(pr.d_min, pr.d_max);
            dual_lane[t] = p - z;
            ox[t] *= w.rho_obstacle;
            oy[t] = w.rho_obstacle * oy[t] + w.rho_lane * (2.0 * z - p);
        }
        let (xd, yd) = (&traj.0[n..2 * n], &traj.1[n..2 * n]);
        let (vx, vy) = (&mut target.0[n..2 * n], &mut target.1[n..2 * n]);
        let (sx, sy) = (&mut speed.0[..n], &mut speed.1[..n]);
        let (dvx, dvy) = dual_v.split_at_mut(n);
        for t in 0..n {
            let (px, py) = (xd[t] + dvx[t], yd[t] + dvy[t]);
            let z = project_velocity(px, py, pr.v_max);
            (dvx[t], dvy[t]) = (px - z.0, py - z.1);
            (vx[t], vy[t]) = (w.rho_velocity * (2.0 * z.0 - px), w.rho_velocity * (2.0 * z.1 - py));
            let u = direction(xd[t], yd[t]);
            (sx[t], sy[t]) = (u.0 * pr.v_des, u.1 * pr.v_des);
        }
        let (xdd, ydd) = (&traj.0[2 * n..], &traj.1[2 * n..]);
        let (ax, ay) = (&mut target.0[2 * n..], &mut target.1[2 * n..]);
        let (dax, day) = dual_a.split_at_mut(n);
        for t in 0..n {
            let (px, py) = (xdd[t] + dax[t], ydd[t] + day[t]);
            let a2 = px * px + py * py;
            let scale = if a2 > pr.a_max * pr.a_max { pr.a_max / a2.sqrt() } else { 1.0 };
            let (zx, zy) = (px * scale, py * scale);
            (dax[t], day[t]) = (px - zx, py - zy);
            (ax[t], ay[t]) = (w.rho_acceleration * (2.0 * zx - px), w.rho_acceleration * (2.0 * zy - py));
        }
    }
}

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

/// The per-axis QP, factorised: c = m1 q + m2 b_eq.
struct AxisQp {
    m1: DMatrix<f64>,
    m2: DMatrix<f64>,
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
        AxisQp { m1: inv.view((0, 0), (n, n)).into_owned(), m2: inv.view((0, n), (n, e)).into_owned() }
    }
}

/// The factorised problem structure shared by every sample and cycle.
pub struct BatchOptimizer {
    /// The trajectories' Bernstein basis.
    pub basis: Basis,
    /// Cost weights and penalties.
    pub weights: Weights,
    qp_s: AxisQp,
    qp_d: AxisQp,
    /// Position, velocity and acceleration at every step from the
    /// coefficients: [P; P'; P''] (3 steps x coefficients), and its transpose.
    forward: DMatrix<f64>,
    backward: DMatrix<f64>,
    /// The velocity block's transpose, for the speed term's targets.
    pdot_t: DMatrix<f64>,
    /// The position block's transpose, for the obstacles' multipliers.
    p_t: DMatrix<f64>,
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
        BatchOptimizer {
            qp_s,
            qp_d,
            backward: forward.transpose(),
            forward,
            pdot_t: pd.transpose(),
            p_t: p.transpose(),
            obstacles,
            basis,
            weights,
        }
    }

    /// The equality right-hand sides of a problem, per axis.
    fn b_eq(&self, pr: &Problem) -> (DVector<f64>, DVector<f64>) {
        let s = DVector::from_vec(vec![pr.s0[0], pr.s0[1], pr.s0[2], 0.0]);
        let d = DVector::from_vec(vec![pr.d0[0], pr.d0[1], pr.d0[2], 0.0, 0.0]);
        (s, d)
    }

    /// The problem's obstacles' centres per step: (s, d, semi-axis a, semi-axis b).
    fn obstacle_tracks(&self, pr: &Problem) -> Vec<(Vec<f64>, Vec<f64>, f64, f64)> {
        let t = &self.basis.times;
        pr.obstacles
            .iter()
            .take(self.obstacles)
            .map(|o| (t.iter().map(|t| o.s + o.vs * t).collect(), t.iter().map(|t| o.d + o.vd * t).collect(), o.a, o.b))
            .collect()
    }

    /// Runs `iterations` of alternating minimisation on every sample.
    pub fn optimize(&self, pr: &Problem, batch: &mut Batch, iterations: usize) {
        self.optimize_observed(pr, batch, iterations, &mut |_, _| {});
    }

    /// `optimize`, showing `observe` the batch after each iteration (1-based).
    ///
    /// Each iteration: the trajectories from the coefficients; their
    /// closed-form projections onto the constraint sets, the bounds' duals
    /// and the targets (`Projection::sample`); the obstacles' multipliers;
    /// the QP for every sample at once. Obstacle slots the problem leaves
    /// empty project every point onto itself (as an obstacle far away would),
    /// so they add rho x to the targets without a projection.
    pub fn optimize_observed(
        &self,
        pr: &Problem,
        batch: &mut Batch,
        iterations: usize,
        observe: &mut dyn FnMut(usize, &Batch),
    ) {
        let w = self.weights;
        let b = &self.basis;
        let (n, nc, m) = (b.steps(), b.coefficients(), batch.cs.ncols());
        let (bs, bd) = self.b_eq(pr);
        // The objective's linear term toward y_feat, constant like the
        // equality constraints, joins their part of the QP's solution.
        let lateral = DVector::from_fn(nc, |i, _| b.p.column(i).sum() * w.lateral * pr.y_feat);
        let offset_s = &self.qp_s.m2 * &bs;
        let offset_d = &self.qp_d.m2 * &bd + &self.qp_d.m1 * &lateral;
        let tracks = self.obstacle_tracks(pr);
        let projection = Projection { pr, weights: w, empty_slots: (self.obstacles - tracks.len()) as f64, tracks, n };
        // Per axis: trajectories [x; x'; x''] and targets (3 steps x samples),
        // A^T targets and the QP's right-hand side (coefficients x
        // samples); the speed term's targets (steps x samples); the duals.
        let buffer = |rows| (DMatrix::<f64>::zeros(rows, m), DMatrix::<f64>::zeros(rows, m));
        let ((mut traj_s, mut traj_d), (mut target_s, mut target_d)) = (buffer(3 * n), buffer(3 * n));
        let ((mut back_s, mut back_d), (mut speed_s, mut speed_d)) = (buffer(nc), buffer(n));
        let ((mut residual_s, mut residual_d), (mut lam_s, mut lam_d)) = (buffer(n), buffer(nc));
        let mut duals = vec![0.0; projection.duals() * m];
        for iteration in 0..iterations {
            traj_s.gemm(1.0, &self.forward, &batch.cs, 0.0);
            traj_d.gemm(1.0, &self.forward, &batch.cd, 0.0);
            // Column-major: sample k's trajectory is column k, contiguous.
            let columns = traj_s.as_slice().chunks_exact(3 * n).zip(traj_d.as_slice().chunks_exact(3 * n));
            let targets =
                target_s.as_mut_slice().chunks_exact_mut(3 * n).zip(target_d.as_mut_slice().chunks_exact_mut(3 * n));
            let speeds = speed_s.as_mut_slice().chunks_exact_mut(n).zip(speed_d.as_mut_slice().chunks_exact_mut(n));
            let per_sample = duals.chunks_exact_mut(projection.duals());
            let residuals =
                residual_s.as_mut_slice().chunks_exact_mut(n).zip(residual_d.as_mut_slice().chunks_exact_mut(n));
            for ((((traj, target), speed), dual), residual) in
                columns.zip(targets).zip(speeds).zip(per_sample).zip(residuals)
            {
                projection.sample(traj, dual, target, speed, residual);
            }
            // The obstacles' multipliers: A^T rho (projection - A c) for the
            // current coefficients (a satisfied constraint leaves them be).
            if iteration > 0 {
                lam_s.gemm(1.0, &self.p_t, &residual_s, 1.0);
                lam_d.gemm(1.0, &self.p_t, &residual_d, 1.0);
            }
            // The QP for all samples at once: A^T (rho target), the speed
            // term and the obstacles' multipliers.
            back_s.gemm(1.0, &self.backward, &target_s, 0.0);
            back_d.gemm(1.0, &self.backward, &target_d, 0.0);
            back_s.gemm(w.speed, &self.pdot_t, &speed_s, 1.0);
            back_d.gemm(w.speed, &self.pdot_t, &speed_d, 1.0);
            back_s += &lam_s;
            back_d += &lam_d;
            batch.cs.gemm(1.0, &self.qp_s.m1, &back_s, 0.0);
            batch.cd.gemm(1.0, &self.qp_d.m1, &back_d, 0.0);
            for k in 0..m {
                batch.cs.column_mut(k).axpy(1.0, &offset_s, 1.0);
                batch.cd.column_mut(k).axpy(1.0, &offset_d, 1.0);
            }
            observe(iteration + 1, batch);
        }
    }

    /// Cost and residuals of every sample.
    pub fn score(&self, pr: &Problem, batch: &Batch, kappa_max: f64) -> Scores {
        let w = self.weights;
        let n = self.basis.steps();
        let m = batch.cs.ncols();
        let (traj_s, traj_d) = (&self.forward * &batch.cs, &self.forward * &batch.cd);
        let tracks = self.obstacle_tracks(pr);
        let mut s = Scores {
            cost: vec![0.0; m],
            obstacle: vec![0.0; m],
            road: vec![0.0; m],
            dynamics: vec![0.0; m],
            curvature: vec![0.0; m],
        };
        let columns = traj_s.as_slice().chunks_exact(3 * n).zip(traj_d.as_slice().chunks_exact(3 * n));
        for (k, (ts, td)) in columns.enumerate() {
            let (x, xd, xdd) = (&ts[..n], &ts[n..2 * n], &ts[2 * n..]);
            let (y, yd, ydd) = (&td[..n], &td[n..2 * n], &td[2 * n..]);
            for t in 0..n {
                let speed = (xd[t] * xd[t] + yd[t] * yd[t]).sqrt();
                let accel = (xdd[t] * xdd[t] + ydd[t] * ydd[t]).sqrt();
                s.cost[k] += w.acceleration * accel * accel
                    + w.lateral * (y[t] - pr.y_feat).powi(2)
                    + w.speed * (speed - pr.v_des).powi(2);
                for (cs, cd, a, b) in &tracks {
                    let r = (((x[t] - cs[t]) / a).powi(2) + ((y[t] - cd[t]) / b).powi(2)).sqrt();
                    s.obstacle[k] += (1.0 - r).max(0.0);
                }
                s.road[k] += (y[t] - pr.d_max).max(0.0) + (pr.d_min - y[t]).max(0.0);
                s.dynamics[k] += (speed - pr.v_max).max(0.0) + (-xd[t]).max(0.0) + (accel - pr.a_max).max(0.0);
                let kappa = (xd[t] * ydd[t] - yd[t] * xdd[t]) / (speed.powi(3) + 1e-3);
                s.curvature[k] += (kappa.abs() - kappa_max).max(0.0);
            }
        }
        s
    }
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
