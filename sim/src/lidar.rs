//! A Velodyne VLP-16 by ray casting: 16 beams, 1800 columns, each column
//! fired at its own time in the sweep with the ego and the traffic where they
//! are then. Each beam is two half-beams whose echoes `beam.rs` turns into
//! what the sensor reports. Range noise, detection, dropouts and porous
//! canopies are drawn from generators keyed by (scene seed, episode seed,
//! frame, ray), so a scan does not depend on the number of threads.

use std::f64::consts::PI;

use crate::beam::{self, Echo};
use crate::ground::Ground;
use crate::road::{wrap_angle, Road};
use crate::scan::{Scan, SensorPose};
use crate::sensor::LidarConfig;
use crate::shapes::{Class, Primitive, RayHit, SeenFrom, Shape};
use crate::traffic::TrafficVehicle;
use crate::vehicle::Pose3;
use glam::Vec3;
use rayon::prelude::*;
use util::KeyedRng;

/// What a sweep needs from the world.
pub struct SweepInput<'a> {
    /// The static primitives (the ground is implicit).
    pub statics: &'a [Primitive],
    /// The traffic, moved to each column's firing time.
    pub traffic: &'a [TrafficVehicle],
    /// The road (for the traffic's poses).
    pub road: &'a Road,
    /// The ground under everything.
    pub ground: &'a Ground,
    /// Ego rear-axle poses at equal time steps over the sweep, start and end
    /// included.
    pub ego_path: &'a [Pose3],
    /// Time at the sweep's start (s).
    pub t0: f64,
    /// The frame number, part of every ray's random key.
    pub frame: u64,
    /// (scene seed, episode seed): with frame and ray, the noise key.
    pub seeds: [u64; 2],
}

#[derive(Clone, Copy, Default)]
struct Ray {
    range: f32,
    point: [f32; 3],
    class: Class,
}

/// Candidate primitives per column (compressed rows): `items[starts[c]..starts[c + 1]]`.
struct ColumnBins {
    starts: Vec<u32>,
    items: Vec<u32>,
}

/// The VLP-16 ray caster: sweeps the world column by column.
#[derive(Clone, Debug)]
pub struct Lidar {
    /// The sensor's physical parameters.
    pub config: LidarConfig,
    /// Per ring: (cos elevation, sin elevation).
    elev: Vec<(f32, f32)>,
    /// Per ring: tan elevation.
    elev_tan: Vec<f32>,
    /// Per column: (cos azimuth, sin azimuth).
    azim: Vec<(f32, f32)>,
    /// Per column: (cos, sin) of the azimuths of the beam's two halves.
    halves: Vec<[(f32, f32); 2]>,
}

/// A primitive a column may see, from the column's origin, and the rings
/// that may meet it (bit r).
struct Candidate {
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

impl Lidar {
    /// A caster with these parameters.
    pub fn new(config: LidarConfig) -> Self {
        assert!(config.rings <= 16, "a sweep holds at most 16 rings per column");
        let elev = (0..config.rings)
            .map(|r| {
                let e = config.elevation(r) as f32;
                (e.cos(), e.sin())
            })
            .collect();
        let elev_tan = (0..config.rings).map(|r| config.elevation(r).tan() as f32).collect();
        let azim = (0..config.columns)
            .map(|c| {
                let a = config.azimuth(c) as f32;
                (a.cos(), a.sin())
            })
            .collect();
        // The centres of the footprint's two halves, a quarter of the
        // divergence either side of the beam's axis.
        let quarter = config.beam_divergence / 4.0;
        let halves = (0..config.columns)
            .map(|c| {
                let a = config.azimuth(c);
                [a + quarter, a - quarter].map(|a| (a.cos() as f32, a.sin() as f32))
            })
            .collect();
        Self { config, elev, elev_tan, azim, halves }
    }

    /// Sensor pose at sweep fraction `u` in [0, 1], `mount_height` above
    /// the body frame's origin along the body's z, and its rotation matrix.
    fn sensor_pose(&self, path: &[Pose3], u: f64) -> (SensorPose, [[f64; 3]; 3]) {
        let n = path.len() - 1;
        let x = (u * n as f64).clamp(0.0, n as f64);
        let i = (x.floor() as usize).min(n.saturating_sub(1));
        let body = if n == 0 { path[0] } else { path[i].lerp(&path[i + 1], x - i as f64) };
        let rot = body.rotation();
        let [x, y, z] = body.to_world_with(&rot, [0.0, 0.0, self.config.mount_height]);
        (Pose3 { x, y, z, ..body }, rot)
    }

    /// Per ring, the band of slopes tan(elevation) its rays may take in the
    /// world when the sensor is tilted by up to `tilt` (rad) in roll and
    /// pitch together: tan(e -+ tilt), by the tangent's addition formula.
    fn ring_slopes(&self, tilt: f64) -> RingSlopes {
        let t = (tilt + 1e-3).tan() as f32;
        // Rings the sensor does not have meet nothing.
        let mut out = RingSlopes { lo: [f32::INFINITY; 16], hi: [f32::NEG_INFINITY; 16] };
        for (r, &e) in self.elev_tan.iter().enumerate() {
            (out.lo[r], out.hi[r]) = ((e - t) / (1.0 + e * t), (e + t) / (1.0 - e * t));
        }
        out
    }

    /// Which primitives each column can see: every primitive's bounding
    /// circle, widened by the sensor's motion over the sweep, is projected to
    /// an azimuth interval from the sweep's start pose.
    fn bin(&self, input: &SweepInput, movers: &[(Shape, f32)]) -> ColumnBins {
        let cfg = &self.config;
        let path = input.ego_path;
        let o = path[0];
        // Roll and pitch move the sensor sideways over its mount and turn a
        // beam's azimuth by at most tilt x tan(elevation).
        let tilt = largest_tilt(path);
        let steepest = cfg.fov_up_deg.abs().max(cfg.fov_down_deg.abs()).to_radians().tan();
        let travel =
            path.iter().map(|p| (p.x - o.x).hypot(p.y - o.y)).fold(0.0, f64::max) + 0.05 + cfg.mount_height * tilt;
        let turn = path.iter().map(|p| wrap_angle(p.yaw - o.yaw).abs()).fold(0.0, f64::max) + tilt * steepest;
        let w = cfg.columns as i64;
        let col_width = 2.0 * PI / w as f64;
        let mut spans: Vec<(u32, i64, i64)> = Vec::with_capacity(input.statics.len() + movers.len());
        let bounds = input
            .statics
            .iter()
            .map(|p| (p.shape.bounds(), 0.0))
            .chain(movers.iter().map(|(s, extra)| (s.bounds(), *extra as f64)));
        for (i, ((c, r, _z), extra)) in bounds.enumerate() {
            let (dx, dy) = (c[0] as f64 - o.x, c[1] as f64 - o.y);
            let dist = dx.hypot(dy);
            let reach = r as f64 + extra + travel;
            if dist - reach > cfg.max_range {
                continue;
            }
            if dist <= reach + 0.1 {
                spans.push((i as u32, 0, w - 1));
                continue;
            }
            let az = wrap_angle(dy.atan2(dx) - o.yaw);
            let half = (reach / dist).min(1.0).asin() + turn + col_width;
            if half >= PI {
                spans.push((i as u32, 0, w - 1));
                continue;
            }
            // Columns increase as azimuth decreases.
            let to_col = |a: f64| (1.0 - a / PI) * w as f64 / 2.0 - 0.5;
            let lo = to_col(az + half).floor() as i64;
            let hi = to_col(az - half).ceil() as i64;
            spans.push((i as u32, lo, hi));
        }
        let mut counts = vec![0u32; cfg.columns + 1];
        let each = |lo: i64, hi: i64, f: &mut dyn FnMut(usize)| {
            if hi - lo + 1 >= w {
                (0..w as usize).for_each(&mut *f);
            } else {
                // The span, wrapped once around the sweep's seam.
                let (start, w) = (lo.rem_euclid(w) as usize, w as usize);
                (start..start + (hi - lo + 1) as usize).for_each(|c| f(if c >= w { c - w } else { c }));
            }
        };
        for &(_, lo, hi) in &spans {
            each(lo, hi, &mut |c| counts[c + 1] += 1);
        }
        for c in 0..cfg.columns {
            counts[c + 1] += counts[c];
        }
        let mut fill = counts.clone();
        let mut items = vec![0u32; counts[cfg.columns] as usize];
        for &(i, lo, hi) in &spans {
            each(lo, hi, &mut |c| {
                items[fill[c] as usize] = i;
                fill[c] += 1;
            });
        }
        ColumnBins { starts: counts, items }
    }

    /// Casts one full sweep.
    pub fn sweep(&self, input: &SweepInput) -> Scan {
        let cfg = &self.config;
        let t_mid = input.t0 + cfg.period / 2.0;
        let movers: Vec<(Shape, f32)> = input
            .traffic
            .iter()
            .map(|v| (v.shape(input.road, t_mid), (v.max_speed() * cfg.period / 2.0 + 0.05) as f32))
            .collect();
        let statics = input.statics;
        let bins = self.bin(input, &movers);
        let n_static = statics.len() as u32;
        let sweep_rng = KeyedRng::new(&[input.seeds[0], input.seeds[1], input.frame]);
        // One band per ring for the whole sweep, for the largest tilt on the
        // path: a column's own tilt, between its poses', is no larger (the
        // sum of two linear functions' magnitudes peaks at an end).
        let rings = self.ring_slopes(largest_tilt(input.ego_path));

        let columns: Vec<(SensorPose, [Ray; 16])> = (0..cfg.columns)
            .into_par_iter()
            .map_init(Vec::new, |local: &mut Vec<Candidate>, c| {
                let dt = cfg.column_time(c);
                let (pose, rot) = self.sensor_pose(input.ego_path, dt / cfg.period);
                let t = input.t0 + dt;
                let cands = &bins.items[bins.starts[c] as usize..bins.starts[c + 1] as usize];
                // Traffic where it is when this column fires.
                let shape_of = |k: u32| -> (Shape, Class) {
                    if k < n_static {
                        (statics[k as usize].shape, statics[k as usize].class)
                    } else {
                        (input.traffic[(k - n_static) as usize].shape(input.road, t), Class::Vehicle)
                    }
                };
                let origin = Vec3::new(pose.x as f32, pose.y as f32, pose.z as f32);
                local.clear();
                local.extend(cands.iter().map(|&k| {
                    let (shape, class) = shape_of(k);
                    let seen = shape.seen_from(origin);
                    Candidate { shape, seen, class, rings: ring_mask(&shape, origin, &rings) }
                }));
                let local = &local[..];
                let seen_rings = local.iter().fold(0, |m, c| m | c.rings);
                let rot = rot.map(|row| Vec3::new(row[0] as f32, row[1] as f32, row[2] as f32));
                let to_world = |v: Vec3| Vec3::new(rot[0].dot(v), rot[1].dot(v), rot[2].dot(v));
                let (ac, as_) = self.azim[c];
                let t_max = cfg.max_range as f32 * 1.2;
                let mut rays = [Ray::default(); 16];
                let (mut halves, mut whole) = ([Crossings::EMPTY; 2], [Crossings::EMPTY; 1]);
                for (r, ray) in rays.iter_mut().enumerate().take(cfg.rings) {
                    let (ec, es) = self.elev[r];
                    let dir_s = Vec3::new(ec * ac, ec * as_, es);
                    let ray_index = (r * cfg.columns + c) as u64;
                    let mut rng = sweep_rng.with(ray_index);
                    let bit = 1u16 << r;
                    let echo = if cfg.beam_divergence > 0.0 {
                        // Two half-beams; the second reuses the first's ground crossing.
                        let [(c0, s0), (c1, s1)] = self.halves[c];
                        let (d0, d1) =
                            (to_world(Vec3::new(ec * c0, ec * s0, es)), to_world(Vec3::new(ec * c1, ec * s1, es)));
                        // Nothing in the ring's slopes and both halves above level: no echo.
                        if seen_rings & bit == 0 && d0.z >= 0.0 && d1.z >= 0.0 {
                            continue;
                        }
                        cross(local, bit, [d0, d1], t_max, &mut halves);
                        let [met0, met1] = &mut halves;
                        let first = end_of_ray(input.ground, met0, origin, d0, None, &mut rng);
                        let hint = first.as_ref().filter(|h| h.class == Class::Ground).map(|h| GroundHint {
                            t: h.t,
                            normal: h.normal,
                            dir: d0,
                        });
                        let second = end_of_ray(input.ground, met1, origin, d1, hint, &mut rng);
                        let echo = |h: Hit, dir: Vec3| Echo::new(h.t, h.class, h.normal.dot(dir), 0.5);
                        beam::report(first.map(|h| echo(h, d0)), second.map(|h| echo(h, d1)))
                    } else {
                        let dir = to_world(dir_s);
                        if seen_rings & bit == 0 && dir.z >= 0.0 {
                            continue;
                        }
                        cross(local, bit, [dir], t_max, &mut whole);
                        end_of_ray(input.ground, &mut whole[0], origin, dir, None, &mut rng)
                            .map(|h| Echo::new(h.t, h.class, h.normal.dot(dir), 1.0))
                    };
                    let Some(echo) = echo else { continue };
                    if rng.uniform() >= beam::detection_probability(echo.power, cfg.detection_range)
                        || rng.uniform() < cfg.dropout_probability
                    {
                        continue;
                    }
                    let range = echo.range as f64 + cfg.range_noise_sigma * rng.normal_ziggurat();
                    if range < cfg.min_range || range > cfg.max_range {
                        continue;
                    }
                    let range = range as f32;
                    *ray = Ray { range, point: (dir_s * range).to_array(), class: echo.class };
                }
                (pose, rays)
            })
            .collect();

        let n = cfg.rays();
        let none = Ray::default();
        let mut scan = Scan {
            frame: input.frame,
            stamp: input.t0,
            rings: cfg.rings,
            columns: cfg.columns,
            period: cfg.period,
            fov_deg: [cfg.fov_up_deg, cfg.fov_down_deg],
            range: vec![none.range; n],
            points: vec![none.point; n],
            class: vec![none.class; n],
            column_time: (0..cfg.columns).map(|c| cfg.column_time(c) as f32).collect(),
            column_pose: columns.iter().map(|(pose, _)| *pose).collect(),
        };
        // Row-major (ring by ring): each column read once, its rays written
        // to their rows (a pass per row over the columns was 0.2 ms a sweep).
        for (c, (_, rays)) in columns.iter().enumerate() {
            for (r, ray) in rays.iter().enumerate().take(cfg.rings) {
                let i = r * cfg.columns + c;
                (scan.range[i], scan.points[i], scan.class[i]) = (ray.range, ray.point, ray.class);
            }
        }
        scan
    }
}

/// The largest |roll| + |pitch| (rad) of the poses on `path`.
fn largest_tilt(path: &[Pose3]) -> f64 {
    path.iter().map(|p| p.roll.abs() + p.pitch.abs()).fold(0.0, f64::max)
}

/// Per ring, the lowest and highest slope its rays may take (two arrays, so
/// that `ring_mask` compares all rings at once).
struct RingSlopes {
    lo: [f32; 16],
    hi: [f32; 16],
}

/// Which rings may meet a primitive seen from `o`: those whose slope band
/// (`Lidar::ring_slopes`) overlaps the slopes dz / dxy of the primitive's
/// bounding cylinder. Rings outside never test it.
fn ring_mask(shape: &Shape, o: Vec3, slopes: &RingSlopes) -> u16 {
    let ([cx, cy], r, [z0, z1]) = shape.bounds();
    let (dx, dy) = (cx - o.x, cy - o.y);
    let d = (dx * dx + dy * dy).sqrt();
    let (near, far) = (d - r, d + r);
    if near <= 0.05 {
        return u16::MAX;
    }
    let (dz0, dz1) = (z0 - o.z, z1 - o.z);
    let lowest = dz0 / if dz0 < 0.0 { near } else { far };
    let highest = dz1 / if dz1 > 0.0 { near } else { far };
    let mut mask = 0;
    for ring in 0..16 {
        mask |= (((slopes.hi[ring] >= lowest) & (slopes.lo[ring] <= highest)) as u16) << ring;
    }
    mask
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
