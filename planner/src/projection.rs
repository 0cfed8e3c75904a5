//! One optimizer iteration's closed-form projections for a block of
//! samples, in the optimizer's lane layout: a row per quantity and step
//! (x, x', x'' at every step, one block per axis), the samples along it.
//! Every loop runs over the samples at one step (and one obstacle) and has
//! no branches, so it vectorises.
//!
//! The convex groups (speed and acceleration bounds, road edges) are
//! treated as scaled ADMM has them: for a group's value a (A c) and dual u,
//! p = a + u is projected onto the group's set, z = proj(p); the dual
//! becomes u = p - z and the QP's target is z - u = 2 z - p. At a fixed
//! point the duals are the constraints' scaled multipliers, so an active
//! bound is held where the optimum holds it, not wherever the sample first
//! met it. The obstacles (non-convex) keep the reference's form: the target
//! is the projection of the point itself, and rho (projection - point) adds
//! up into their multipliers.
//!
//! The lanes hold f32: twice the samples per instruction of f64, and
//! far more precision than the plans need (positions within 30 m to a few
//! micrometres); the problem is built in f64, the scores in f64.

use std::ops::{Add, Div, Mul, Sub};

use crate::batch::{Problem, Weights};

/// The lanes' number type.
pub(crate) type Lane = f32;

/// An obstacle's centre at every step (m) and its ellipse's semi-axes (m).
pub(crate) struct Track<T> {
    pub s: Vec<T>,
    pub d: Vec<T>,
    pub a: T,
    pub b: T,
}

impl Track<f64> {
    /// The same in the lanes' type.
    pub fn lanes(&self) -> Track<Lane> {
        let to = |v: &[f64]| v.iter().map(|&x| x as Lane).collect();
        Track { s: to(&self.s), d: to(&self.d), a: self.a as Lane, b: self.b as Lane }
    }
}

/// The problem's bounds and the weights the projections use, in the lanes' type.
#[derive(Clone, Copy)]
struct Constants {
    d_min: Lane,
    d_max: Lane,
    v_max: Lane,
    a_max: Lane,
    v_des: Lane,
    speed: Lane,
    rho_obstacle: Lane,
    rho_lane: Lane,
    rho_velocity: Lane,
    rho_acceleration: Lane,
}

/// The projection of (x, y) onto the disc of `radius` about the origin.
#[inline(always)]
fn project_disc(x: Lane, y: Lane, radius: Lane) -> (Lane, Lane) {
    let r2 = x * x + y * y;
    let shrink = radius / r2.max(TINY).sqrt();
    let scale = if r2 > radius * radius { shrink } else { 1.0 };
    (x * scale, y * scale)
}

/// The projection of a velocity (vx, vy) onto the plans' set: no faster
/// than `v_max` and never backwards along s (the half-disc vx >= 0,
/// |v| <= v_max).
#[inline(always)]
fn project_velocity(vx: Lane, vy: Lane, v_max: Lane) -> (Lane, Lane) {
    let (zx, zy) = project_disc(vx, vy, v_max);
    // Behind the half-disc's straight edge the nearest point is on it.
    let behind = vx < 0.0;
    (if behind { 0.0 } else { zx }, if behind { vy.max(-v_max).min(v_max) } else { zy })
}

/// The unit direction of a velocity (vx, vy), along s when it is zero: the
/// direction of the speed term's target.
#[inline(always)]
fn direction(vx: Lane, vy: Lane) -> (Lane, Lane) {
    let v2 = vx * vx + vy * vy;
    let inv = 1.0 / v2.max(TINY).sqrt();
    let moving = v2 > 1e-12;
    (if moving { vx * inv } else { 1.0 }, if moving { vy * inv } else { 0.0 })
}

/// A floor for squared norms before a square root is divided by: far
/// below any that matters, and a normal f32.
const TINY: Lane = 1e-30;

/// Into `r2`, each point (x, y)'s squared radius in `track`'s ellipse at
/// step `t` (below 1 inside it); whether any point is inside (an OR over
/// all, so that it vectorises).
#[inline(always)]
pub(crate) fn ellipse_radii2<T>(track: &Track<T>, t: usize, x: &[T], y: &[T], r2: &mut [T]) -> bool
where
    T: Copy + PartialOrd + From<u8> + Add<Output = T> + Sub<Output = T> + Mul<Output = T> + Div<Output = T>,
{
    let one = T::from(1);
    let (cs, cd, ia2, ib2) = (track.s[t], track.d[t], one / (track.a * track.a), one / (track.b * track.b));
    let m = r2.len();
    let (x, y) = (&x[..m], &y[..m]);
    // An OR of integers as wide as the lanes, which vectorises without
    // packing (a bool's does not vectorise, a byte's packs every vector).
    let mut inside = 0u32;
    for k in 0..m {
        let (ex, ey) = (x[k] - cs, y[k] - cd);
        r2[k] = ex * ex * ia2 + ey * ey * ib2;
        inside |= (r2[k] < one) as u32;
    }
    inside != 0
}

/// Adds to (dx, dy) each point (x, y)'s displacement to its projection
/// onto the boundary of the ellipse about (cs, cd) it is inside (`r2`,
/// its squared radius there, below 1), along the ray from the centre; a
/// point at the centre is pushed sideways by the semi-axis `b`. Its own
/// function, so that its slices are known not to overlap and it
/// vectorises.
#[inline(always)]
fn displace(x: &[Lane], y: &[Lane], r2: &[Lane], (cs, cd, b): (Lane, Lane, Lane), dx: &mut [Lane], dy: &mut [Lane]) {
    let m = r2.len();
    let (x, y, dx, dy) = (&x[..m], &y[..m], &mut dx[..m], &mut dy[..m]);
    for k in 0..m {
        let (ex, ey) = (x[k] - cs, y[k] - cd);
        let inv = 1.0 / r2[k].max(TINY).sqrt();
        let centred = r2[k] <= 1e-18;
        let (px, py) = (if centred { cs } else { cs + ex * inv }, if centred { cd + b } else { cd + ey * inv });
        // Zero outside by a bit mask, not a select: LLVM turns the select
        // into masked loads and stores, which are slow on AMD's cores.
        let inside = (-((r2[k] < 1.0) as i32)) as u32;
        dx[k] += Lane::from_bits((px - x[k]).to_bits() & inside);
        dy[k] += Lane::from_bits((py - y[k]).to_bits() & inside);
    }
}

/// Row `r` (of `m` samples) of a lane-layout buffer.
pub(crate) fn row<T>(v: &[T], r: usize, m: usize) -> &[T] {
    &v[r * m..(r + 1) * m]
}

fn row_mut<T>(v: &mut [T], r: usize, m: usize) -> &mut [T] {
    &mut v[r * m..(r + 1) * m]
}

/// The projections of one block of `m` samples over `n` steps, with the
/// state they keep across iterations.
pub(crate) struct Projection {
    c: Constants,
    tracks: Vec<Track<Lane>>,
    /// Obstacle slots of the factorisation: an empty one projects every
    /// point onto itself.
    slots: Lane,
    n: usize,
    m: usize,
    /// Scaled ADMM duals, steps x samples: velocity and acceleration (x, y), lane.
    dual_vx: Vec<Lane>,
    dual_vy: Vec<Lane>,
    dual_ax: Vec<Lane>,
    dual_ay: Vec<Lane>,
    dual_lane: Vec<Lane>,
    /// The obstacles' multipliers in step space (steps x samples): the sum
    /// over iterations of rho (projection - point). The reference keeps P^T
    /// of this per coefficient; P^T is applied with the targets.
    multiplier_s: Vec<Lane>,
    multiplier_d: Vec<Lane>,
    /// One row's scratch: radius^2 to an obstacle, and the displacement to
    /// the obstacles' projections summed over them.
    r2: Vec<Lane>,
    dx: Vec<Lane>,
    dy: Vec<Lane>,
}

impl Projection {
    pub fn new(pr: &Problem, w: Weights, tracks: &[Track<f64>], slots: usize, n: usize, m: usize) -> Projection {
        let z = || vec![0.0; n * m];
        let c = Constants {
            d_min: pr.d_min as Lane,
            d_max: pr.d_max as Lane,
            v_max: pr.v_max as Lane,
            a_max: pr.a_max as Lane,
            v_des: pr.v_des as Lane,
            speed: w.speed as Lane,
            rho_obstacle: w.rho_obstacle as Lane,
            rho_lane: w.rho_lane as Lane,
            rho_velocity: w.rho_velocity as Lane,
            rho_acceleration: w.rho_acceleration as Lane,
        };
        Projection {
            c,
            tracks: tracks.iter().map(Track::lanes).collect(),
            slots: slots as Lane,
            n,
            m,
            dual_vx: z(),
            dual_vy: z(),
            dual_ax: z(),
            dual_ay: z(),
            dual_lane: z(),
            multiplier_s: z(),
            multiplier_d: z(),
            r2: vec![0.0; m],
            dx: vec![0.0; m],
            dy: vec![0.0; m],
        }
    }

    /// The QP's targets for the trajectories `traj` ([x; x'; x''] per axis,
    /// lane layout), in `target` (same layout): each group's target times
    /// its penalty, the speed term's and the obstacles' multipliers folded
    /// in, so that the QP's right-hand side is [P; P'; P'']^T target. With
    /// `update_multipliers`, this iteration's obstacle residual joins the
    /// multipliers first (the reference skips it on the first iteration).
    pub fn targets(&mut self, traj: (&[Lane], &[Lane]), target: (&mut [Lane], &mut [Lane]), update_multipliers: bool) {
        crate::simd::widest(
            #[inline(always)]
            || self.targets_lanes(traj, target, update_multipliers),
        )
    }

    #[inline(always)]
    fn targets_lanes(
        &mut self,
        traj: (&[Lane], &[Lane]),
        target: (&mut [Lane], &mut [Lane]),
        update_multipliers: bool,
    ) {
        let (n, m, c) = (self.n, self.m, self.c);
        let (ts, td) = traj;
        let (gs, gd) = target;
        for t in 0..n {
            // Positions: the obstacles, their multipliers, the lane.
            let (x, y) = (row(ts, t, m), row(td, t, m));
            self.obstacle_displacement(t, x, y);
            let (dx, dy) = (&self.dx[..m], &self.dy[..m]);
            let (ms, md) = (row_mut(&mut self.multiplier_s, t, m), row_mut(&mut self.multiplier_d, t, m));
            if update_multipliers {
                for k in 0..m {
                    ms[k] += c.rho_obstacle * dx[k];
                    md[k] += c.rho_obstacle * dy[k];
                }
            }
            let lane = row_mut(&mut self.dual_lane, t, m);
            let (gx, gy) = (row_mut(gs, t, m), row_mut(gd, t, m));
            for k in 0..m {
                let p = y[k] + lane[k];
                let z = p.max(c.d_min).min(c.d_max);
                lane[k] = p - z;
                gx[k] = c.rho_obstacle * (self.slots * x[k] + dx[k]) + ms[k];
                gy[k] = c.rho_obstacle * (self.slots * y[k] + dy[k]) + c.rho_lane * (2.0 * z - p) + md[k];
            }
            // Velocities: the speed bound and the speed term, (|v| - v_des)^2
            // by alternation: v_des along the current velocity's direction.
            let (xd, yd) = (row(ts, n + t, m), row(td, n + t, m));
            let (ux, uy) = (row_mut(&mut self.dual_vx, t, m), row_mut(&mut self.dual_vy, t, m));
            let (gx, gy) = (row_mut(gs, n + t, m), row_mut(gd, n + t, m));
            for k in 0..m {
                let (px, py) = (xd[k] + ux[k], yd[k] + uy[k]);
                let (zx, zy) = project_velocity(px, py, c.v_max);
                (ux[k], uy[k]) = (px - zx, py - zy);
                let (ex, ey) = direction(xd[k], yd[k]);
                gx[k] = c.rho_velocity * (2.0 * zx - px) + c.speed * c.v_des * ex;
                gy[k] = c.rho_velocity * (2.0 * zy - py) + c.speed * c.v_des * ey;
            }
            // Accelerations: the bound.
            let (xdd, ydd) = (row(ts, 2 * n + t, m), row(td, 2 * n + t, m));
            let (ux, uy) = (row_mut(&mut self.dual_ax, t, m), row_mut(&mut self.dual_ay, t, m));
            let (gx, gy) = (row_mut(gs, 2 * n + t, m), row_mut(gd, 2 * n + t, m));
            for k in 0..m {
                let (px, py) = (xdd[k] + ux[k], ydd[k] + uy[k]);
                let (zx, zy) = project_disc(px, py, c.a_max);
                (ux[k], uy[k]) = (px - zx, py - zy);
                gx[k] = c.rho_acceleration * (2.0 * zx - px);
                gy[k] = c.rho_acceleration * (2.0 * zy - py);
            }
        }
    }

    /// Into `dx`, `dy`: the displacement from each point (x, y) at step `t`
    /// to its nearest point outside every obstacle's ellipse, summed over
    /// the obstacles (zero outside all of them).
    #[inline(always)]
    fn obstacle_displacement(&mut self, t: usize, x: &[Lane], y: &[Lane]) {
        let m = self.m;
        let (x, y) = (&x[..m], &y[..m]);
        let (r2, dx, dy) = (&mut self.r2[..m], &mut self.dx[..m], &mut self.dy[..m]);
        dx.fill(0.0);
        dy.fill(0.0);
        for tr in &self.tracks {
            // Most obstacles are clear of every sample at a step.
            if !ellipse_radii2(tr, t, x, y, r2) {
                continue;
            }
            displace(x, y, r2, (tr.s[t], tr.d[t], tr.b), dx, dy);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::batch::Obstacle;
    use crate::simd::{run, Width};
    use util::KeyedRng;

    /// Every instruction set gives the same bits: targets and duals after a
    /// few iterations on random trajectories that cross obstacles and bounds.
    #[test]
    fn every_vector_width_computes_the_same_bits() {
        let (n, m) = (30, 37);
        let car = |s, d| Obstacle { s, d, vs: 1.0, vd: 0.0, a: 4.0, b: 2.1 };
        let pr = Problem::reference(4.0, vec![car(9.0, -1.75), car(20.0, 1.75)]);
        let tracks: Vec<Track<f64>> = pr
            .obstacles
            .iter()
            .map(|o| Track {
                s: (0..n).map(|t| o.s + o.vs * t as f64 * 0.17).collect(),
                d: vec![o.d; n],
                a: o.a,
                b: o.b,
            })
            .collect();
        let mut rng = KeyedRng::new(&[3]);
        let mut draw = |scale: f64| (0..3 * n * m).map(|_| (scale * rng.normal()) as Lane).collect::<Vec<Lane>>();
        let (mut ts, td) = (draw(6.0), draw(3.0));
        ts[0] = 9.0; // exactly at an obstacle's centre
        let outputs = |width: Width| {
            let mut p = Projection::new(&pr, Weights::default(), &tracks, 5, n, m);
            let (mut gs, mut gd) = (vec![0.0; 3 * n * m], vec![0.0; 3 * n * m]);
            for iteration in 0..3 {
                run(
                    width,
                    #[inline(always)]
                    || p.targets_lanes((&ts, &td), (&mut gs, &mut gd), iteration > 0),
                );
            }
            let bits = |v: &[Lane]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            [bits(&gs), bits(&gd), bits(&p.dual_vx), bits(&p.dual_ay), bits(&p.dual_lane), bits(&p.multiplier_s)]
        };
        let baseline = outputs(Width::Baseline);
        for width in [Width::Avx2, Width::Avx512] {
            assert!(outputs(width) == baseline, "{width:?} differs from the baseline");
        }
    }
}
