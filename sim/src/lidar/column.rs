//! One column of a sweep: its candidates where they are when it fires, and
//! each ring's ray through them to the nearest surface, the canopies'
//! Beer-Lambert draws, the beam's two halves, detection and noise.

use glam::Vec3;

use super::bins::ring_mask;
use super::{Lidar, SweepShared};
use crate::beam::{self, Echo};
use crate::ground::Ground;
use crate::scan::SensorPose;
use crate::shapes::{Class, RayHit, SeenFrom, Shape};
use util::KeyedRng;

#[derive(Clone, Copy, Default)]
pub(super) struct Ray {
    pub(super) range: f32,
    pub(super) point: [f32; 3],
    pub(super) class: Class,
}

/// A primitive a column may see, from the column's origin, and the rings
/// that may meet it (bit r).
pub(super) struct Candidate {
    shape: Shape,
    seen: SeenFrom,
    class: Class,
    rings: u16,
}

/// A canopy or hedge on a ray: (enter, exit, extinction, class).
type Porous = (f32, f32, f32, Class);

/// Where the other half of a beam met the ground: its range along `dir`
/// (m) and the ground's normal there.
#[derive(Clone, Copy)]
struct GroundHint {
    t: f32,
    normal: Vec3,
    dir: Vec3,
}

/// Where one half-beam ended.
struct Hit {
    t: f32,
    class: Class,
    /// The surface's unit normal there; for foliage the ray's own direction
    /// (its orientation is in its reflectivity).
    normal: Vec3,
}

/// One column's view: its candidates from where it fires, the rings that
/// may meet any, and the sensor's rotation then.
struct ColumnView<'a> {
    cands: &'a [Candidate],
    seen_rings: u16,
    origin: Vec3,
    /// The sensor's rotation, rows.
    rot: [Vec3; 3],
    /// Farthest a ray is followed (m).
    t_max: f32,
}

impl ColumnView<'_> {
    fn to_world(&self, v: Vec3) -> Vec3 {
        Vec3::new(self.rot[0].dot(v), self.rot[1].dot(v), self.rot[2].dot(v))
    }
}

impl Lidar {
    /// Column `c` of `sweep`: the sensor's pose when it fires and its rays
    /// (a range of 0: no return). `local` is the thread's candidate buffer.
    pub(super) fn column(&self, sweep: &SweepShared, c: usize, local: &mut Vec<Candidate>) -> (SensorPose, [Ray; 16]) {
        let (cfg, input) = (&self.config, sweep.input);
        let dt = cfg.column_time(c);
        let (pose, rot) = self.sensor_pose(input.ego_path, dt / cfg.period);
        let origin = Vec3::new(pose.x as f32, pose.y as f32, pose.z as f32);
        candidates(sweep, c, input.t0 + dt, origin, local);
        let view = ColumnView {
            cands: local,
            seen_rings: local.iter().fold(0, |m, c| m | c.rings),
            origin,
            rot: rot.map(|row| Vec3::new(row[0] as f32, row[1] as f32, row[2] as f32)),
            t_max: cfg.max_range as f32 * 1.2,
        };
        let (ac, as_) = self.azim[c];
        let mut rays = [Ray::default(); 16];
        let mut crossings = ([Crossings::EMPTY; 2], [Crossings::EMPTY; 1]);
        for (r, ray) in rays.iter_mut().enumerate().take(cfg.rings) {
            let (ec, es) = self.elev[r];
            let dir_s = Vec3::new(ec * ac, ec * as_, es);
            let mut rng = sweep.rng.with((r * cfg.columns + c) as u64);
            let Some(echo) = self.echo(&view, input.ground, c, r, dir_s, &mut crossings, &mut rng) else { continue };
            if let Some(range) = self.reported_range(&echo, &mut rng) {
                *ray = Ray { range, point: (dir_s * range).to_array(), class: echo.class };
            }
        }
        (pose, rays)
    }

    /// What ring `r`'s beam of column `c` reports before detection: two
    /// half-beams merged by `beam::report` when the beam diverges, else one
    /// ray along `dir_s` (the sensor frame). `None`: nothing met.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn echo<'a>(
        &self,
        view: &ColumnView<'a>,
        ground: &Ground,
        c: usize,
        r: usize,
        dir_s: Vec3,
        (halves, whole): &mut ([Crossings<'a>; 2], [Crossings<'a>; 1]),
        rng: &mut KeyedRng,
    ) -> Option<Echo> {
        let (ec, es) = self.elev[r];
        let bit = 1u16 << r;
        let origin = view.origin;
        if self.config.beam_divergence > 0.0 {
            // Two half-beams; the second reuses the first's ground crossing.
            let [(c0, s0), (c1, s1)] = self.halves[c];
            let (d0, d1) =
                (view.to_world(Vec3::new(ec * c0, ec * s0, es)), view.to_world(Vec3::new(ec * c1, ec * s1, es)));
            // Nothing in the ring's slopes and both halves above level: no echo.
            if view.seen_rings & bit == 0 && d0.z >= 0.0 && d1.z >= 0.0 {
                return None;
            }
            cross(view.cands, bit, [d0, d1], view.t_max, halves);
            let [met0, met1] = halves;
            let first = end_of_ray(ground, met0, origin, d0, None, rng);
            let hint = first.as_ref().filter(|h| h.class == Class::Ground).map(|h| GroundHint {
                t: h.t,
                normal: h.normal,
                dir: d0,
            });
            let second = end_of_ray(ground, met1, origin, d1, hint, rng);
            let echo = |h: Hit, dir: Vec3| Echo::new(h.t, h.class, h.normal.dot(dir), 0.5);
            beam::report(first.map(|h| echo(h, d0)), second.map(|h| echo(h, d1)))
        } else {
            let dir = view.to_world(dir_s);
            if view.seen_rings & bit == 0 && dir.z >= 0.0 {
                return None;
            }
            cross(view.cands, bit, [dir], view.t_max, whole);
            end_of_ray(ground, &mut whole[0], origin, dir, None, rng)
                .map(|h| Echo::new(h.t, h.class, h.normal.dot(dir), 1.0))
        }
    }

    /// The range the sensor reports of `echo` (m), with its noise: `None`
    /// when the echo is too weak to detect, dropped, or out of range.
    #[inline(always)]
    fn reported_range(&self, echo: &Echo, rng: &mut KeyedRng) -> Option<f32> {
        let cfg = &self.config;
        if rng.uniform() >= beam::detection_probability(echo.power, cfg.detection_range)
            || rng.uniform() < cfg.dropout_probability
        {
            return None;
        }
        let range = echo.range as f64 + cfg.range_noise_sigma * rng.normal_ziggurat();
        (cfg.min_range..=cfg.max_range).contains(&range).then_some(range as f32)
    }
}

/// Column `c`'s candidates into `local`, seen from `origin`, the traffic
/// where it is at `t` (s), when the column fires.
fn candidates(sweep: &SweepShared, c: usize, t: f64, origin: Vec3, local: &mut Vec<Candidate>) {
    let input = sweep.input;
    let (statics, bins) = (input.statics, &sweep.bins);
    let n_static = statics.len() as u32;
    let shape_of = |k: u32| -> (Shape, Class) {
        if k < n_static {
            (statics[k as usize].shape, statics[k as usize].class)
        } else {
            (input.traffic[(k - n_static) as usize].shape(input.road, t), Class::Vehicle)
        }
    };
    local.clear();
    local.extend(bins.items[bins.starts[c] as usize..bins.starts[c + 1] as usize].iter().map(|&k| {
        let (shape, class) = shape_of(k);
        let seen = shape.seen_from(origin);
        Candidate { shape, seen, class, rings: ring_mask(&shape, origin, &sweep.rings) }
    }));
}

/// What one ray met among a column's candidates: the nearest solid
/// surface in front of `t_max` and the canopies in front of that.
#[derive(Clone, Copy)]
struct Crossings<'a> {
    /// Range (m) and class of the nearest solid surface (`Class::None`: none).
    solid: (f32, Class),
    shape: Option<&'a Shape>,
    /// The nearest eight canopies on the ray, the first `n_porous` in use.
    porous: [Porous; 8],
    n_porous: usize,
}

impl<'a> Crossings<'a> {
    const EMPTY: Self =
        Crossings { solid: (0.0, Class::None), shape: None, porous: [(0.0, 0.0, 0.0, Class::None); 8], n_porous: 0 };

    #[inline]
    fn add(&mut self, hit: Option<RayHit>, cand: &'a Candidate) {
        match hit {
            Some(RayHit::Solid(t)) => (self.solid, self.shape) = ((t, cand.class), Some(&cand.shape)),
            Some(RayHit::Porous { enter, exit, density }) => {
                let canopy = (enter, exit, density, cand.class);
                // Keep the nearest canopies: when full, the farthest gives way.
                if self.n_porous < self.porous.len() {
                    self.porous[self.n_porous] = canopy;
                    self.n_porous += 1;
                } else if let Some(far) =
                    self.porous.iter_mut().max_by(|a, b| a.0.total_cmp(&b.0)).filter(|f| f.0 > enter)
                {
                    *far = canopy;
                }
            }
            None => {}
        }
    }
}

/// What `N` rays from one origin (a beam's halves) meet among the
/// candidates, in one pass over them, into `out` (reused from ray to ray,
/// so that its canopies are not cleared each time): only the candidates
/// whose ring mask has `ring_bit` are tested.
#[inline]
fn cross<'a, const N: usize>(
    cands: &'a [Candidate],
    ring_bit: u16,
    dirs: [Vec3; N],
    t_max: f32,
    out: &mut [Crossings<'a>; N],
) {
    for ray in out.iter_mut() {
        (ray.solid, ray.shape, ray.n_porous) = ((t_max, Class::None), None, 0);
    }
    for cand in cands.iter().filter(|c| c.rings & ring_bit != 0) {
        for (ray, &dir) in out.iter_mut().zip(&dirs) {
            ray.add(cand.seen.cast(dir, ray.solid.0), cand);
        }
    }
}

/// Where one ray ends, given what it met among the candidates: the nearest
/// solid surface (the ground included), unless a canopy in front of it
/// stops the beam first. Canopies are tried nearest first, each with its
/// own draw. `ground_hint`: where the other half of the beam crossed the
/// ground.
#[inline(always)]
fn end_of_ray(
    ground: &Ground,
    met: &mut Crossings,
    o: Vec3,
    dir: Vec3,
    ground_hint: Option<GroundHint>,
    rng: &mut KeyedRng,
) -> Option<Hit> {
    let (mut best, mut best_shape) = (met.solid, met.shape);
    // The ground last: only up to the nearest solid surface.
    let (on_ground, mut ground_normal) = match ground_hint {
        // Nothing in front of where the other half met the ground: the
        // footprint (centimetres) lies on one tangent plane there.
        Some(h) if best.0 > h.t + beam::MERGE_SEPARATION => {
            (Some(h.t * h.normal.dot(h.dir) / h.normal.dot(dir)), Some(h.normal))
        }
        _ => (ground.cast(o, dir, best.0), None),
    };
    match on_ground.filter(|&t| t < best.0) {
        Some(t) => (best, best_shape) = ((t, Class::Ground), None),
        None => ground_normal = None,
    }
    let porous = &mut met.porous[..met.n_porous];
    porous.sort_by(|a, b| a.0.total_cmp(&b.0));
    for &(enter, exit, density, class) in porous.iter() {
        if enter >= best.0 {
            break;
        }
        // Beer-Lambert: free path l with P(l < x) = 1 - exp(-density x).
        let l = -(1.0 - rng.uniform() as f32).ln() / density;
        if enter + l < exit.min(best.0) {
            return Some(Hit { t: enter + l, class, normal: -dir });
        }
    }
    let (t, class) = best;
    if class == Class::None {
        return None;
    }
    let p = o + dir * t;
    let normal = match (best_shape, ground_normal) {
        (Some(shape), _) => shape.normal_at(p),
        (None, Some(normal)) => normal,
        (None, None) => ground.normal_at(p.x, p.y),
    };
    Some(Hit { t, class, normal })
}
