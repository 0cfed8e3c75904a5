//! Which primitives each column of a sweep may see, and which of its rings
//! may meet each: the sweep's culling, so that a ray tests a handful of
//! candidates instead of the whole scene.

use std::f64::consts::PI;

use glam::Vec3;

use super::{largest_tilt, Lidar, SweepInput};
use crate::road::wrap_angle;
use crate::shapes::Shape;

/// Candidate primitives per column (compressed rows): `items[starts[c]..starts[c + 1]]`.
pub(super) struct ColumnBins {
    pub(super) starts: Vec<u32>,
    pub(super) items: Vec<u32>,
}

impl Lidar {
    /// Per ring, the band of slopes tan(elevation) its rays may take in the
    /// world when the sensor is tilted by up to `tilt` (rad) in roll and
    /// pitch together: tan(e -+ tilt), by the tangent's addition formula.
    pub(super) fn ring_slopes(&self, tilt: f64) -> RingSlopes {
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
    pub(super) fn bin(&self, input: &SweepInput, movers: &[(Shape, f32)]) -> ColumnBins {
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
}

/// Per ring, the lowest and highest slope its rays may take (two arrays, so
/// that `ring_mask` compares all rings at once).
pub(super) struct RingSlopes {
    lo: [f32; 16],
    hi: [f32; 16],
}

/// Which rings may meet a primitive seen from `o`: those whose slope band
/// (`Lidar::ring_slopes`) overlaps the slopes dz / dxy of the primitive's
/// bounding cylinder. Rings outside never test it.
pub(super) fn ring_mask(shape: &Shape, o: Vec3, slopes: &RingSlopes) -> u16 {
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
