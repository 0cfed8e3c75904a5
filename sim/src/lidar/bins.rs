//! Which primitives each column of a sweep may see, and which of its rings
//! may meet each: the sweep's culling, so that a ray tests a handful of
//! candidates instead of the whole scene.

use std::f64::consts::{FRAC_PI_2, PI};

use glam::Vec3;

use super::{largest_tilt, Lidar};
use crate::road::wrap_angle;
use crate::shapes::{Prepared, Shape};
use crate::vehicle::Pose3;

/// Candidate primitives per column (compressed rows):
/// `items[starts[c]..starts[c + 1]]`, each row nearest first by `nearest`.
pub(super) struct ColumnBins {
    pub(super) starts: Vec<u32>,
    pub(super) items: Vec<u32>,
    /// Per primitive (the statics, then the traffic), a bound on its
    /// horizontal distance from every column's origin (m): no ray of the
    /// sweep meets it nearer.
    pub(super) nearest: Vec<f32>,
}

impl Lidar {
    /// Per ring, the band of slopes tan(elevation) its rays may take in the
    /// world when the sensor is tilted by up to `tilt` (rad) in roll and
    /// pitch together: tan(e -+ tilt), by the tangent's addition formula.
    pub(super) fn ring_slopes(&self, tilt: f64) -> RingSlopes {
        let t = (tilt + 1e-3).tan() as f32;
        // Rings the sensor does not have meet nothing: no slope reaches
        // their highest (and `ring_mask` counts none of them as too high).
        let mut out = RingSlopes { lo: [f32::NEG_INFINITY; 16], hi: [f32::NEG_INFINITY; 16] };
        for (r, &e) in self.elev_tan.iter().enumerate() {
            (out.lo[r], out.hi[r]) = ((e - t) / (1.0 + e * t), (e + t) / (1.0 - e * t));
        }
        out
    }

    /// Which primitives each column can see: every primitive's azimuths
    /// from the sweep's start pose (a box's between its corners', a round
    /// shape's across its bounding circle), widened by the sensor's motion
    /// over the sweep. Each column's are listed nearest first, by their
    /// distance from there less that motion.
    pub(super) fn bin(&self, statics: &[Prepared], movers: &[(Shape, f32)], path: &[Pose3]) -> ColumnBins {
        let cfg = &self.config;
        let o = path[0];
        // Roll and pitch move the sensor sideways over its mount and turn a
        // beam's azimuth by at most tilt x tan(elevation).
        let tilt = largest_tilt(path);
        let steepest = cfg.fov_up_deg.abs().max(cfg.fov_down_deg.abs()).to_radians().tan();
        let travel =
            path.iter().map(|p| (p.x - o.x).hypot(p.y - o.y)).fold(0.0, f64::max) + 0.05 + cfg.mount_height * tilt;
        let turn = path.iter().map(|p| wrap_angle(p.yaw - o.yaw).abs()).fold(0.0, f64::max) + tilt * steepest;
        let w = cfg.columns;
        let col_width = 2.0 * PI / w as f64;
        let widen = turn + col_width + ATAN2_ERROR;
        let o32 = Vec3::new(o.x as f32, o.y as f32, (o.z + cfg.mount_height) as f32);
        let nearest: Vec<f32> = statics
            .iter()
            .map(|p| p.seen_from(o32).horizontal_distance())
            .chain(movers.iter().map(|(s, extra)| {
                let ([cx, cy], r, _) = s.bounds();
                ((cx - o32.x).powi(2) + (cy - o32.y).powi(2)).sqrt() - r - extra
            }))
            .map(|d| d - travel as f32)
            .collect();
        let shapes = statics
            .iter()
            .map(|p| (p.bounds, p.footprint, 0.0))
            .chain(movers.iter().map(|(s, extra)| (s.bounds(), None, *extra as f64)));
        // Per primitive in view, its columns: (primitive, first, last), the
        // last past the first by less than a turn (the seam wrapped later).
        let mut spans: Vec<(u32, i64, i64)> = Vec::with_capacity(statics.len() + movers.len());
        for (i, ((c, r, _z), footprint, extra)) in shapes.enumerate() {
            let (dx, dy) = (c[0] as f64 - o.x, c[1] as f64 - o.y);
            let dist = (dx * dx + dy * dy).sqrt();
            let reach = r as f64 + extra + travel;
            if dist - reach > cfg.max_range {
                continue;
            }
            if dist <= reach + 0.1 {
                spans.push((i as u32, 0, w as i64 - 1));
                continue;
            }
            // The azimuths it covers (rad from the start heading), before the sweep's turn.
            let (first, last) = match footprint {
                // A box lies between its corners' azimuths, each turned by
                // at most asin(travel / distance) seen from where a column
                // fires; a long box seen along its length covers far fewer
                // columns than its bounding circle.
                Some(corners) if nearest[i] > 0.1 => {
                    let x = travel / (nearest[i] as f64 + travel);
                    // tan(asin x) >= asin x.
                    let margin = x / (1.0 - x * x).sqrt();
                    let az = atan2_approx(dy, dx);
                    let offsets = corners.map(|[x, y]| wrap_angle(atan2_approx(y as f64 - o.y, x as f64 - o.x) - az));
                    let (lo, hi) = offsets.iter().fold((0.0f64, 0.0f64), |(lo, hi), &a| (lo.min(a), hi.max(a)));
                    (az + lo - margin, az + hi + margin)
                }
                _ => {
                    let (az, half) = (atan2_approx(dy, dx), (reach / dist).min(1.0).asin());
                    (az - half, az + half)
                }
            };
            let start = wrap_angle(first - o.yaw);
            let (first, last) = (start - widen, start + (last - first) + widen);
            if last - first >= 2.0 * PI {
                spans.push((i as u32, 0, w as i64 - 1));
                continue;
            }
            // Columns increase as azimuth decreases.
            let to_col = |a: f64| (1.0 - a / PI) * w as f64 / 2.0 - 0.5;
            spans.push((i as u32, to_col(last).floor() as i64, to_col(first).ceil() as i64));
        }
        // Filled in this order, every column's row comes out nearest first.
        spans.sort_unstable_by(|a, b| nearest[a.0 as usize].total_cmp(&nearest[b.0 as usize]).then(a.0.cmp(&b.0)));
        // A span as at most two runs of columns, wrapped once around the seam.
        let runs = |lo: i64, hi: i64| -> [std::ops::Range<usize>; 2] {
            if hi - lo + 1 >= w as i64 {
                return [0..w, 0..0];
            }
            let (start, end) =
                (lo.rem_euclid(w as i64) as usize, lo.rem_euclid(w as i64) as usize + (hi - lo + 1) as usize);
            if end <= w {
                [start..end, 0..0]
            } else {
                [start..w, 0..end - w]
            }
        };
        // Per column, how many spans start there less how many have ended.
        let mut starts = vec![0i64; w + 1];
        for &(_, lo, hi) in &spans {
            for run in runs(lo, hi) {
                starts[run.start] += 1;
                starts[run.end] -= 1;
            }
        }
        let mut counts = vec![0u32; w + 1];
        let mut open = 0;
        for c in 0..w {
            open += starts[c];
            counts[c + 1] = counts[c] + open as u32;
        }
        let mut fill = counts.clone();
        let mut items = vec![0u32; counts[w] as usize];
        for &(i, lo, hi) in &spans {
            for run in runs(lo, hi) {
                for slot in &mut fill[run] {
                    items[*slot as usize] = i;
                    *slot += 1;
                }
            }
        }
        ColumnBins { starts: counts, items, nearest }
    }
}

/// The largest error of `atan2_approx` (rad), with room for rounding:
/// azimuths binned by it are widened by this much.
const ATAN2_ERROR: f64 = 1e-4;

/// atan2(y, x) (rad) within 2e-5: Abramowitz & Stegun 4.4.49, the
/// arctangent on [0, 1] as a polynomial of degree 9 (|error| <= 1e-5 there;
/// 1.15e-5 measured all round with the coefficients' seven digits),
/// carried to the other octants by symmetry. Four times faster than
/// libm's, for the sweep's binning of thousands of corners.
fn atan2_approx(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let (num, den) = if ay > ax { (ax, ay) } else { (ay, ax) };
    if den == 0.0 {
        return 0.0;
    }
    let t = num / den;
    let t2 = t * t;
    let mut a = t * (0.999_866_0 + t2 * (-0.330_299_5 + t2 * (0.180_141_0 + t2 * (-0.085_133_0 + t2 * 0.020_835_1))));
    if ay > ax {
        a = FRAC_PI_2 - a;
    }
    if x < 0.0 {
        a = PI - a;
    }
    if y < 0.0 {
        -a
    } else {
        a
    }
}

/// Per ring, the lowest and highest slope its rays may take (two arrays, so
/// that `ring_mask` compares all rings at once). Ring 0 looks highest, and
/// both slopes fall from ring to ring.
pub(super) struct RingSlopes {
    lo: [f32; 16],
    hi: [f32; 16],
}

/// A shape's bounding circle and heights (`Shape::bounds`).
pub(super) type Bounds = ([f32; 2], f32, [f32; 2]);

/// Which rings may meet a primitive seen from `o`: those whose slope band
/// (`Lidar::ring_slopes`) overlaps the slopes dz / dxy of the primitive's
/// bounding cylinder (`bounds`). Rings outside never test it.
pub(super) fn ring_mask(bounds: &Bounds, o: Vec3, slopes: &RingSlopes) -> u16 {
    let ([cx, cy], r, [z0, z1]) = *bounds;
    let (dx, dy) = (cx - o.x, cy - o.y);
    let d = (dx * dx + dy * dy).sqrt();
    let (near, far) = (d - r, d + r);
    if near <= 0.05 {
        return u16::MAX;
    }
    let (dz0, dz1) = (z0 - o.z, z1 - o.z);
    let lowest = dz0 / if dz0 < 0.0 { near } else { far };
    let highest = dz1 / if dz1 > 0.0 { near } else { far };
    // The rings that reach the lowest slope come first, those whose lowest
    // slope is above the highest too; the mask is the run between.
    let reach = slopes.hi.iter().filter(|&&h| h >= lowest).count();
    let above = slopes.lo.iter().filter(|&&l| l > highest || highest.is_nan()).count();
    if reach <= above {
        return 0;
    }
    (((1u32 << reach) - 1) & !((1u32 << above) - 1)) as u16
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_approximate_arctangent_is_within_its_bound_all_round() {
        let worst = (0..100_000)
            .map(|k| {
                let a = -PI + 2.0 * PI * k as f64 / 100_000.0;
                let (y, x) = (3.7 * a.sin(), 3.7 * a.cos());
                wrap_angle(atan2_approx(y, x) - y.atan2(x)).abs()
            })
            .fold(0.0, f64::max);
        assert!(worst <= 2e-5 && 2e-5 < ATAN2_ERROR, "{worst}");
        assert_eq!(atan2_approx(0.0, 0.0), 0.0);
    }

    #[test]
    fn a_ring_mask_is_every_ring_whose_band_meets_the_shapes_slopes() {
        let mut rng = util::KeyedRng::new(&[5]);
        for rings in [16, 9] {
            let lidar = Lidar::new(crate::LidarConfig { rings, ..crate::LidarConfig::default() });
            let slopes = lidar.ring_slopes(0.02);
            for _ in 0..20_000 {
                let bounds: Bounds = (
                    [rng.range(-40.0, 40.0) as f32, rng.range(-40.0, 40.0) as f32],
                    rng.range(0.05, 6.0) as f32,
                    [rng.range(-2.0, 3.0) as f32, rng.range(-1.0, 20.0) as f32],
                );
                let o = Vec3::new(0.0, 0.0, rng.range(0.0, 4.0) as f32);
                let ([cx, cy], r, [z0, z1]) = bounds;
                let d = (cx * cx + cy * cy).sqrt();
                let (near, far) = (d - r, d + r);
                let (dz0, dz1) = (z0 - o.z, z1 - o.z);
                let lowest = dz0 / if dz0 < 0.0 { near } else { far };
                let highest = dz1 / if dz1 > 0.0 { near } else { far };
                // Ring by ring, as the definition reads.
                let each = (0..rings).fold(0u16, |m, ring| {
                    m | (((slopes.hi[ring] >= lowest) & (slopes.lo[ring] <= highest)) as u16) << ring
                });
                let expected = if near <= 0.05 { u16::MAX } else { each };
                assert_eq!(ring_mask(&bounds, o, &slopes), expected, "{rings} rings: {bounds:?} from {o:?}");
            }
        }
    }
}
