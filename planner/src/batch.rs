//! The batch non-convex trajectory optimizer (after Adajania et al., RA-L
//! 2022): many copies of the planning problem solved at once by alternating
//! minimisation. Ellipse, speed and acceleration constraints are rewritten
//! in polar form and projected in closed form for every sample, step and
//! obstacle; the coefficients then come from a QP whose KKT matrix is the
//! same for every sample, factorised once and applied to the whole batch as
//! one matrix product; Lagrange multipliers accumulate what is left.

use nalgebra::{DMatrix, DVector};

use crate::bernstein::Basis;

/// The projection of a velocity (vx, vy) onto the plans' set: no faster
/// than `v_max` and never backwards along s (the half-disc vx >= 0, |v| <=
/// v_max), and the unit direction of the speed term's target (along s when
/// the velocity is zero).
fn velocity_target(vx: f64, vy: f64, v_max: f64) -> ((f64, f64), (f64, f64)) {
    let v2 = vx * vx + vy * vy;
    let projected = if vx < 0.0 {
        // Nearest point of the half-disc: on its straight edge.
        (0.0, vy.clamp(-v_max, v_max))
    } else if v2 > v_max * v_max {
        let scale = v_max / v2.sqrt();
        (vx * scale, vy * scale)
    } else {
        (vx, vy)
    };
    let direction = if v2 > 1e-12 { (vx / v2.sqrt(), vy / v2.sqrt()) } else { (1.0, 0.0) };
    (projected, direction)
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
        // The paper's eq. 4 weighs its three terms equally.
        Self {
            acceleration: 1.0,
            lateral: 1.0,
            speed: 1.0,
            rho_obstacle: 3.0,
            rho_velocity: 1.0,
            rho_acceleration: 1.0,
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
    /// Gram matrices for the multiplier updates.
    ptp: DMatrix<f64>,
    pdtpd: DMatrix<f64>,
    pddtpdd: DMatrix<f64>,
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
    /// `obstacles`: how many obstacle slots the factorisation is for (fewer
    /// are padded with far-away ones).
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
        BatchOptimizer { basis, weights, qp_s, qp_d, ptp, pdtpd, pddtpdd, obstacles }
    }

    /// The equality right-hand sides of a problem, per axis.
    fn b_eq(&self, pr: &Problem) -> (DVector<f64>, DVector<f64>) {
        let s = DVector::from_vec(vec![pr.s0[0], pr.s0[1], pr.s0[2], 0.0]);
        let d = DVector::from_vec(vec![pr.d0[0], pr.d0[1], pr.d0[2], 0.0, 0.0]);
        (s, d)
    }

    /// Obstacle positions per step, padded to the factorised slot count
    /// with obstacles far behind.
    fn obstacle_tracks(&self, pr: &Problem) -> Vec<(Vec<f64>, Vec<f64>, f64, f64)> {
        let t = &self.basis.times;
        (0..self.obstacles)
            .map(|j| match pr.obstacles.get(j) {
                Some(o) => {
                    (t.iter().map(|t| o.s + o.vs * t).collect(), t.iter().map(|t| o.d + o.vd * t).collect(), o.a, o.b)
                }
                None => (vec![-1e4; t.len()], vec![0.0; t.len()], 1.0, 1.0),
            })
            .collect()
    }

    /// Runs `iterations` of alternating minimisation on every sample.
    pub fn optimize(&self, pr: &Problem, batch: &mut Batch, iterations: usize) {
        self.optimize_observed(pr, batch, iterations, &mut |_, _| {});
    }

    /// `optimize`, showing `observe` the batch after each iteration (1-based).
    pub fn optimize_observed(
        &self,
        pr: &Problem,
        batch: &mut Batch,
        iterations: usize,
        observe: &mut dyn FnMut(usize, &Batch),
    ) {
        let w = self.weights;
        let b = &self.basis;
        let (n, m) = (b.steps(), batch.cs.ncols());
        let (bs, bd) = self.b_eq(pr);
        let offset_s = &self.qp_s.m2 * &bs;
        let offset_d = &self.qp_d.m2 * &bd;
        let tracks = self.obstacle_tracks(pr);
        let (pt, pdt, pddt) = (b.p.transpose(), b.pdot.transpose(), b.pddot.transpose());
        let mut lam_s = DMatrix::<f64>::zeros(b.coefficients(), m);
        let mut lam_d = DMatrix::<f64>::zeros(b.coefficients(), m);
        let (mut ox, mut oy) = (DMatrix::<f64>::zeros(n, m), DMatrix::<f64>::zeros(n, m));
        let (mut vx, mut vy) = (DMatrix::<f64>::zeros(n, m), DMatrix::<f64>::zeros(n, m));
        let (mut ax, mut ay) = (DMatrix::<f64>::zeros(n, m), DMatrix::<f64>::zeros(n, m));
        let mut lane = DMatrix::<f64>::zeros(n, m);
        let mo = self.obstacles as f64 * w.rho_obstacle;
        // The speed term's targets: v_des along the current velocity, since
        // (|v| - v_des)^2 = min over unit u of |v - v_des u|^2 (paper eq. 4).
        let (mut ux, mut uy) = (DMatrix::<f64>::zeros(n, m), DMatrix::<f64>::zeros(n, m));
        // The objective's linear term toward y_feat.
        let lateral_term = DMatrix::from_fn(b.coefficients(), m, |i, _| pt.row(i).sum() * w.lateral * pr.y_feat);
        for iteration in 0..iterations {
            let (x, y) = (&b.p * &batch.cs, &b.p * &batch.cd);
            let (xd, yd) = (&b.pdot * &batch.cs, &b.pdot * &batch.cd);
            let (xdd, ydd) = (&b.pddot * &batch.cs, &b.pddot * &batch.cd);
            // Closed-form projections onto the constraint sets (column-major
            // slices: step t of sample k is at k n + t).
            ox.fill(0.0);
            oy.fill(0.0);
            let (xs, ys) = (x.as_slice(), y.as_slice());
            for (ts, td, a, bb) in &tracks {
                let (ia, ib) = (1.0 / a, 1.0 / bb);
                let (oxs, oys) = (ox.as_mut_slice(), oy.as_mut_slice());
                for col in 0..m {
                    for t in 0..n {
                        let i = col * n + t;
                        let (dx, dy) = (xs[i] - ts[t], ys[i] - td[t]);
                        let r2 = (dx * ia).powi(2) + (dy * ib).powi(2);
                        if r2 >= 1.0 {
                            oxs[i] += xs[i];
                            oys[i] += ys[i];
                        } else if r2 > 1e-18 {
                            let r = r2.sqrt();
                            oxs[i] += ts[t] + dx / r;
                            oys[i] += td[t] + dy / r;
                        } else {
                            // A point at the centre is pushed sideways.
                            oxs[i] += ts[t];
                            oys[i] += td[t] + bb;
                        }
                    }
                }
            }
            let (xds, yds, xdds, ydds) = (xd.as_slice(), yd.as_slice(), xdd.as_slice(), ydd.as_slice());
            let (vxs, vys) = (vx.as_mut_slice(), vy.as_mut_slice());
            let (uxs, uys) = (ux.as_mut_slice(), uy.as_mut_slice());
            for i in 0..xds.len() {
                let (projected, direction) = velocity_target(xds[i], yds[i], pr.v_max);
                (vxs[i], vys[i]) = projected;
                (uxs[i], uys[i]) = (direction.0 * pr.v_des, direction.1 * pr.v_des);
            }
            let (axs, ays) = (ax.as_mut_slice(), ay.as_mut_slice());
            for i in 0..xdds.len() {
                let a2 = xdds[i] * xdds[i] + ydds[i] * ydds[i];
                let sa = if a2 > pr.a_max * pr.a_max { pr.a_max / a2.sqrt() } else { 1.0 };
                axs[i] = xdds[i] * sa;
                ays[i] = ydds[i] * sa;
            }
            for (l, &yi) in lane.as_mut_slice().iter_mut().zip(ys) {
                *l = yi.clamp(pr.d_min, pr.d_max);
            }
            // Back-projections of the targets (A^T target per group).
            let back_os = &pt * &ox * w.rho_obstacle;
            let back_od = &pt * &oy * w.rho_obstacle;
            let back_vs = &pdt * &vx * w.rho_velocity;
            let back_vd = &pdt * &vy * w.rho_velocity;
            let speed_s = &pdt * &ux * w.speed;
            let speed_d = &pdt * &uy * w.speed;
            let back_as = &pddt * &ax * w.rho_acceleration;
            let back_ad = &pddt * &ay * w.rho_acceleration;
            let back_ld = &pt * &lane * w.rho_lane;
            // Multipliers: minus rho A^T (A c - target) per group, for the
            // current coefficients against their own projections (so a
            // satisfied constraint leaves them be).
            if iteration > 0 {
                let grad = |c: &DMatrix<f64>| {
                    (&self.ptp * c) * mo + (&self.pdtpd * c) * w.rho_velocity + (&self.pddtpdd * c) * w.rho_acceleration
                };
                lam_s -= grad(&batch.cs) - &back_os - &back_vs - &back_as;
                lam_d -=
                    grad(&batch.cd) + (&self.ptp * &batch.cd) * w.rho_lane - &back_od - &back_vd - &back_ad - &back_ld;
            }
            // The QP for all samples at once.
            let qs = &back_os + (&back_vs + &speed_s) + &back_as + &lam_s;
            let qd = &back_od + (&back_vd + &speed_d) + &back_ad + (&back_ld + &lateral_term) + &lam_d;
            batch.cs = &self.qp_s.m1 * qs;
            batch.cd = &self.qp_d.m1 * qd;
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
        let b = &self.basis;
        let (n, m) = (b.steps(), batch.cs.ncols());
        let (x, y) = (&b.p * &batch.cs, &b.p * &batch.cd);
        let (xd, yd) = (&b.pdot * &batch.cs, &b.pdot * &batch.cd);
        let (xdd, ydd) = (&b.pddot * &batch.cs, &b.pddot * &batch.cd);
        let tracks = self.obstacle_tracks(pr);
        let mut s = Scores {
            cost: vec![0.0; m],
            obstacle: vec![0.0; m],
            road: vec![0.0; m],
            dynamics: vec![0.0; m],
            curvature: vec![0.0; m],
        };
        for k in 0..m {
            for t in 0..n {
                let (vxk, vyk, axk, ayk) = (xd[(t, k)], yd[(t, k)], xdd[(t, k)], ydd[(t, k)]);
                s.cost[k] += w.acceleration * (axk * axk + ayk * ayk)
                    + w.lateral * (y[(t, k)] - pr.y_feat).powi(2)
                    + w.speed * (vxk.hypot(vyk) - pr.v_des).powi(2);
                for (ts, td, a, bb) in &tracks {
                    let r = (((x[(t, k)] - ts[t]) / a).powi(2) + ((y[(t, k)] - td[t]) / bb).powi(2)).sqrt();
                    s.obstacle[k] += (1.0 - r).max(0.0);
                }
                s.road[k] += (y[(t, k)] - pr.d_max).max(0.0) + (pr.d_min - y[(t, k)]).max(0.0);
                s.dynamics[k] +=
                    (vxk.hypot(vyk) - pr.v_max).max(0.0) + (-vxk).max(0.0) + (axk.hypot(ayk) - pr.a_max).max(0.0);
                let speed = vxk.hypot(vyk);
                let kappa = (vxk * ayk - vyk * axk) / (speed.powi(3) + 1e-3);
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
