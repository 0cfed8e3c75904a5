//! One column of a sweep: its candidates where they are when it fires, and
//! each ring's beam through them (`ray`): the beam's two halves, detection
//! and noise.

use glam::Vec3;

use super::bins::ring_mask;
use super::ray::{ray_end, Candidate, Crossings, GroundHint, Hit, Surroundings};
use super::{Lidar, SweepShared};
use crate::beam::{self, Echo};
use crate::scan::SensorPose;
use crate::shapes::{Class, Prepared};
use util::KeyedRng;

#[derive(Clone, Copy, Default)]
pub(super) struct Ray {
    pub(super) range: f32,
    pub(super) point: [f32; 3],
    pub(super) class: Class,
}

/// A thread's buffers for one column at a time: its candidates, nearest
/// first by the sweep's bound (`ColumnBins::nearest`), and per ring the
/// places of those its ring may meet, in the same order.
#[derive(Default)]
pub(super) struct ColumnBuffer {
    cands: Vec<Candidate>,
    by_ring: [Vec<u32>; 16],
}

/// Column `c`'s candidates into `local`, seen from `origin`, the traffic
/// where it is at `t` (s), when the column fires.
fn candidates(sweep: &SweepShared, c: usize, t: f64, origin: Vec3, local: &mut ColumnBuffer) {
    let input = sweep.input;
    let (statics, bins) = (input.statics, &sweep.bins);
    let shape_of = |k: u32| -> (Prepared, Class) {
        match statics.get(k as usize) {
            Some(p) => (sweep.statics[k as usize], p.class),
            None => (Prepared::new(input.traffic[k as usize - statics.len()].shape(input.road, t)), Class::Vehicle),
        }
    };
    local.cands.clear();
    local.by_ring.iter_mut().for_each(Vec::clear);
    for &k in &bins.items[bins.starts[c] as usize..bins.starts[c + 1] as usize] {
        let (prepared, class) = shape_of(k);
        let place = local.cands.len() as u32;
        let mut rings = ring_mask(&prepared.bounds, origin, &sweep.rings);
        while rings != 0 {
            local.by_ring[rings.trailing_zeros() as usize].push(place);
            rings &= rings - 1;
        }
        local.cands.push(Candidate::new(&prepared, class, origin, bins.nearest[k as usize], k));
    }
}

impl Lidar {
    /// Column `c` of `sweep`: the sensor's pose when it fires and its rays
    /// (a range of 0: no return). `local` is the thread's buffer.
    pub(super) fn column(&self, sweep: &SweepShared, c: usize, local: &mut ColumnBuffer) -> (SensorPose, [Ray; 16]) {
        let (cfg, input) = (&self.config, sweep.input);
        let dt = cfg.column_time(c);
        let (pose, rot) = self.sensor_pose(input.ego_path, dt / cfg.period);
        let origin = Vec3::new(pose.x as f32, pose.y as f32, pose.z as f32);
        candidates(sweep, c, input.t0 + dt, origin, local);
        let around =
            Surroundings { ground: input.ground, cands: &local.cands, origin, t_max: cfg.max_range as f32 * 1.2 };
        let rot = rot.map(|row| Vec3::new(row[0] as f32, row[1] as f32, row[2] as f32));
        let to_world = |v: Vec3| Vec3::new(rot[0].dot(v), rot[1].dot(v), rot[2].dot(v));
        let (ac, as_) = self.azim[c];
        let mut rays = [Ray::default(); 16];
        let mut met = Crossings::EMPTY;
        for (r, ray) in rays.iter_mut().enumerate().take(cfg.rings) {
            let (ec, es) = self.elev[r];
            let dir_s = Vec3::new(ec * ac, ec * as_, es);
            let mut rng = sweep.rng.with((r * cfg.columns + c) as u64);
            let Some(echo) = self.echo(&around, &local.by_ring[r], c, r, to_world, &mut met, &mut rng) else {
                continue;
            };
            if let Some(range) = self.reported_range(&echo, &mut rng) {
                *ray = Ray { range, point: (dir_s * range).to_array(), class: echo.class };
            }
        }
        (pose, rays)
    }

    /// What ring `r`'s beam of column `c` reports before detection, among
    /// the candidates at the places `ring` lists: two half-beams merged by
    /// `beam::report` when the beam diverges, else one ray along the beam's
    /// axis. `to_world` turns the sensor's frame into the world's. `None`:
    /// nothing met.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn echo(
        &self,
        around: &Surroundings,
        ring: &[u32],
        c: usize,
        r: usize,
        to_world: impl Fn(Vec3) -> Vec3,
        met: &mut Crossings,
        rng: &mut KeyedRng,
    ) -> Option<Echo> {
        let (ec, es) = self.elev[r];
        if self.config.beam_divergence > 0.0 {
            // Two half-beams; the second reuses the first's ground crossing.
            let [(c0, s0), (c1, s1)] = self.halves[c];
            let (d0, d1) = (to_world(Vec3::new(ec * c0, ec * s0, es)), to_world(Vec3::new(ec * c1, ec * s1, es)));
            let first = ray_end(around, ring, d0, None, met, rng);
            let hint = first.as_ref().and_then(|h| GroundHint::of(h, d0));
            let second = ray_end(around, ring, d1, hint, met, rng);
            let echo = |h: Hit, dir: Vec3| Echo::new(h.t, h.class, h.normal.dot(dir), 0.5);
            beam::report(first.map(|h| echo(h, d0)), second.map(|h| echo(h, d1)))
        } else {
            let (ac, as_) = self.azim[c];
            let dir = to_world(Vec3::new(ec * ac, ec * as_, es));
            ray_end(around, ring, dir, None, met, rng).map(|h| Echo::new(h.t, h.class, h.normal.dot(dir), 1.0))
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
