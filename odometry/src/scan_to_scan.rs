//! Scan-to-scan matching (A-LOAM's laserOdometry): the current sweep's sharp
//! and flat points against lines and planes through the previous sweep's
//! less-sharp and less-flat points, found ring by ring.

use nalgebra::Vector3;

use crate::features::FeaturePoint;
use crate::fit::fit_plane;
use crate::kdtree::KdTree;
use crate::registration::{Correspondence, Target};
use crate::se3::Pose;

/// A feature set with one tree over all points and one per ring.
pub struct RingIndex {
    all: KdTree,
    rings: Vec<u16>,
    per_ring: Vec<Option<(KdTree, Vec<usize>)>>,
}

impl RingIndex {
    pub fn new(points: &[FeaturePoint]) -> RingIndex {
        let n_rings = points.iter().map(|p| p.ring as usize + 1).max().unwrap_or(0);
        let per_ring = (0..n_rings)
            .map(|r| {
                let idx: Vec<usize> = (0..points.len()).filter(|&i| points[i].ring as usize == r).collect();
                (!idx.is_empty()).then(|| (KdTree::new(idx.iter().map(|&i| points[i].p).collect()), idx))
            })
            .collect();
        RingIndex {
            all: KdTree::new(points.iter().map(|p| p.p).collect()),
            rings: points.iter().map(|p| p.ring).collect(),
            per_ring,
        }
    }

    /// Nearest point to `q` in ring `ring` at least `MIN_BASELINE` from the
    /// point `from`, within `max_d2` of `q`.
    fn nearest_in_ring(
        &self,
        ring: i32,
        q: &Vector3<f64>,
        from: usize,
        max_d2: f64,
        buf: &mut Vec<(usize, f64)>,
    ) -> Option<usize> {
        let (tree, idx) = self.per_ring.get(usize::try_from(ring).ok()?)?.as_ref()?;
        // In another ring the nearest point is nearly always far enough.
        let k = if self.rings[from] as i32 == ring { 4 } else { 1 };
        tree.nearest(q, k, max_d2, buf);
        let x = self.all.point(from);
        buf.iter()
            .map(|&(i, _)| idx[i])
            .find(|&g| (self.all.point(g) - x).norm_squared() >= MIN_BASELINE * MIN_BASELINE)
    }
}

/// Nearest-neighbour distance limit (A-LOAM: 25 m^2) and ring window.
const MAX_D2: f64 = 25.0;
const NEARBY_RINGS: i32 = 2;
/// Shortest side of a line's or a plane's support (m): with 1.5 cm range
/// noise, two points a few cm apart along a ring give a direction off by
/// tens of degrees, and a plane through them tilts accordingly.
const MIN_BASELINE: f64 = 0.3;
/// A plane's support must lie within this of it (m), a few range-noise
/// sigmas, and spread this much along its second axis (m^2).
const PLANE_DEV: f64 = 0.05;
const PLANE_SPREAD2: f64 = 0.01;

/// Edge correspondences: each sharp point (body frame) against the line
/// through its nearest previous less-sharp point and the nearest one in a
/// neighbouring ring. Points are deskewed to their sweep's end; `motion`
/// maps the current sweep-end frame into the previous one.
pub fn edge_correspondences(sharp: &[FeaturePoint], prev: &RingIndex, motion: &Pose, out: &mut Vec<Correspondence>) {
    let mut buf = Vec::new();
    let mut ring_buf = Vec::new();
    for f in sharp {
        let q = motion * nalgebra::Point3::from(f.p);
        prev.all.nearest(&q.coords, 1, MAX_D2, &mut buf);
        let Some(&(j, _)) = buf.first() else { continue };
        let rj = prev.rings[j] as i32;
        let mut best: Option<(usize, f64)> = None;
        for dr in (-NEARBY_RINGS..=NEARBY_RINGS).filter(|&d| d != 0) {
            if let Some(l) = prev.nearest_in_ring(rj + dr, &q.coords, j, MAX_D2, &mut ring_buf) {
                let d2 = (prev.all.point(l) - q.coords).norm_squared();
                if best.is_none_or(|b| d2 < b.1) {
                    best = Some((l, d2));
                }
            }
        }
        let Some((l, _)) = best else { continue };
        let (a, b) = (*prev.all.point(j), *prev.all.point(l));
        let ab = b - a;
        if ab.norm() < 1e-6 {
            continue;
        }
        out.push(Correspondence { p: f.p, target: Target::Line { a, u: ab.normalize() } });
    }
}

/// Plane correspondences: each flat point against the plane through its
/// nearest previous less-flat point, the nearest other one in the same ring,
/// and the nearest one in a neighbouring ring.
pub fn plane_correspondences(flat: &[FeaturePoint], prev: &RingIndex, motion: &Pose, out: &mut Vec<Correspondence>) {
    let mut buf = Vec::new();
    let mut ring_buf = Vec::new();
    for f in flat {
        let q = (motion * nalgebra::Point3::from(f.p)).coords;
        prev.all.nearest(&q, 1, MAX_D2, &mut buf);
        let Some(&(j, _)) = buf.first() else { continue };
        let rj = prev.rings[j] as i32;
        let Some(l) = prev.nearest_in_ring(rj, &q, j, MAX_D2, &mut ring_buf) else {
            continue;
        };
        let mut best: Option<(usize, f64)> = None;
        for dr in (-NEARBY_RINGS..=NEARBY_RINGS).filter(|&d| d != 0) {
            if let Some(m) = prev.nearest_in_ring(rj + dr, &q, j, MAX_D2, &mut ring_buf) {
                let d2 = (prev.all.point(m) - q).norm_squared();
                if best.is_none_or(|b| d2 < b.1) {
                    best = Some((m, d2));
                }
            }
        }
        let Some((m, _)) = best else { continue };
        // A fourth point, beside m in its ring, so that one stray point
        // (the top of a curb, a pole) cannot tilt the plane unnoticed.
        let Some(m2) = prev.nearest_in_ring(prev.rings[m] as i32, &q, m, MAX_D2, &mut ring_buf) else { continue };
        let support = [j, l, m, m2].map(|i| *prev.all.point(i));
        let Some((n, d)) = fit_plane(&support, PLANE_DEV, PLANE_SPREAD2) else { continue };
        out.push(Correspondence { p: f.p, target: Target::Plane { n, d } });
    }
}
