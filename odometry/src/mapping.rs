//! Scan-to-map refinement (A-LOAM's laserMapping): each less-sharp and
//! less-flat point against a line or plane fitted to its 5 nearest map
//! points, accepted only where the fit is clearly a line or a plane.

use nalgebra::{Point3, Vector3};

use crate::features::FeaturePoint;
use crate::fit::{fit_level_plane, fit_line, fit_plane};
use crate::registration::{Correspondence, Target};
use crate::se3::Pose;
use crate::voxel_map::{Searcher, VoxelMap};

const K: usize = 5;
/// A-LOAM: a line where the largest eigenvalue exceeds 3x the middle one.
const LINE_RATIO: f64 = 3.0;
/// A-LOAM: a plane where all five neighbours lie within 0.2 m of it; here
/// 0.05 m, a few range-noise sigmas (also the default plane gate).
pub const PLANE_DEV: f64 = 0.05;
/// Smallest variance of a plane's neighbours along its second axis (m^2):
/// A-LOAM's n . x = -1 also accepts the collinear points of one ring's arc.
const PLANE_SPREAD2: f64 = 0.01;
/// Steepest arc taken as lying on a level surface (rad): the level test's 10 deg.
const LEVEL_SLOPE: f64 = 0.1745;

/// Candidates searched for a level point's support, and the largest height
/// difference (m) of its support from the nearest one: about 3 sigma of
/// the range noise, well below a curb's 0.15 m, above a 2% crown over 1 m.
const LEVEL_CANDIDATES: usize = 8;
const LEVEL_STEP: f64 = 0.05;

/// The 5 nearest map points of `p` at `pose`. A level point's are those at
/// the height of the nearest one: otherwise the 5 nearest of a point near a
/// curb mix road and sidewalk, five points across a 0.15 m step fit a tilted
/// plane within a few cm, and the sidewalk's points matched to it pull the
/// estimate down (docs/odometry-study.md, experiment 2).
fn neighbours(
    map: &mut Searcher,
    pose: &Pose,
    p: &Vector3<f64>,
    level: bool,
    nn: &mut Vec<(Vector3<f64>, f64)>,
) -> Option<[Vector3<f64>; K]> {
    map.nearest(&(pose * Point3::from(*p)).coords, if level { LEVEL_CANDIDATES } else { K }, nn);
    if level {
        let z0 = nn.first()?.0.z;
        nn.retain(|(q, _)| (q.z - z0).abs() < LEVEL_STEP);
    }
    (nn.len() >= K).then(|| std::array::from_fn(|i| nn[i].0))
}

/// Line correspondences for deskewed edge points at `pose`.
/// `max_dev` (m) bounds the support's distance from the line (A-LOAM: none).
pub fn edge_correspondences(
    points: &[FeaturePoint],
    map: &VoxelMap,
    pose: &Pose,
    max_dev: f64,
    out: &mut Vec<Correspondence>,
) {
    let (mut nn, mut map) = (Vec::with_capacity(K), Searcher::new(map));
    for f in points {
        let Some(support) = neighbours(&mut map, pose, &f.p, false, &mut nn) else { continue };
        // Off (infinite) by default: then no distance is computed.
        let thin = |(a, u): &(Vector3<f64>, Vector3<f64>)| {
            max_dev == f64::INFINITY || support.iter().all(|q| ((q - a) - u * u.dot(&(q - a))).norm() < max_dev)
        };
        if let Some((a, u)) = fit_line(&support, LINE_RATIO).filter(thin) {
            out.push(Correspondence { p: f.p, target: Target::Line { a, u } });
        }
    }
}

/// Plane correspondences for deskewed planar points at `pose`: the
/// total-least-squares plane through the 5 neighbours (for level points,
/// those at the nearest one's height). A 16-beam sensor's
/// rings lie more than 1 m apart on the ground, so the neighbours of a
/// ground point are often one ring's arc, which fits every plane containing
/// it; for points on level surfaces the level plane through that arc is
/// taken (a sensor mounted roughly level, as LeGO-LOAM assumes).
pub fn plane_correspondences(points: &[FeaturePoint], map: &VoxelMap, pose: &Pose, out: &mut Vec<Correspondence>) {
    let (mut nn, mut map) = (Vec::with_capacity(LEVEL_CANDIDATES), Searcher::new(map));
    for f in points {
        let Some(support) = neighbours(&mut map, pose, &f.p, f.level, &mut nn) else { continue };
        let fit = fit_plane(&support, PLANE_DEV, PLANE_SPREAD2).or_else(|| {
            if f.level {
                fit_level_plane(&support, PLANE_DEV, LEVEL_SLOPE)
            } else {
                None
            }
        });
        if let Some((n, d)) = fit {
            out.push(Correspondence { p: f.p, target: Target::Plane { n, d } });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::voxel_map::MapUpdate;

    /// A road (z = 0) and a sidewalk 0.15 m up beyond y = 7, sampled at
    /// the plane map's spacing with a jitter, and level points along the
    /// sidewalk's edge: each is matched to a level plane through its own
    /// surface. As non-level points (the plain 5 nearest), some of the same
    /// points get planes tilted across the step.
    #[test]
    fn a_level_point_beside_a_curb_gets_the_plane_of_its_own_surface() {
        let mut uniform = crate::test_rng::uniform(3);
        let mut jitter = move || (uniform() - 0.5) * 0.3;
        let mut points = Vec::new();
        for i in 0..60 {
            for j in 0..20 {
                let (x, y) = (i as f64 * 0.35 + jitter(), 4.0 + j as f64 * 0.35 + jitter());
                points.push(Vector3::new(x, y, if y < 7.0 { 0.0 } else { 0.15 }));
            }
        }
        let mut map = VoxelMap::new(0.4, MapUpdate::FirstCome);
        map.insert(points.iter().copied(), &Vector3::zeros());
        let queries: Vec<FeaturePoint> = (0..40)
            .map(|i| {
                let y = 7.05 + 0.3 * (i % 4) as f64 / 4.0;
                FeaturePoint {
                    p: Vector3::new(2.0 + 0.4 * i as f64, y, 0.15),
                    time: 1.0,
                    ring: 0,
                    column: 0,
                    level: true,
                }
            })
            .collect();
        // (matched, of them tilted or off the point's own surface)
        let tilted = |level: bool| {
            let q: Vec<FeaturePoint> = queries.iter().map(|f| FeaturePoint { level, ..*f }).collect();
            let mut out = Vec::new();
            plane_correspondences(&q, &map, &Pose::identity(), &mut out);
            let bad = out
                .iter()
                .filter(|c| match c.target {
                    Target::Plane { n, d } => n.z.abs() < 0.999 || (n.dot(&c.p) + d).abs() > 0.01,
                    Target::Line { .. } => true,
                })
                .count();
            (out.len(), bad)
        };
        let (level, plain) = (tilted(true), tilted(false));
        assert!(level.0 >= 30 && level.1 == 0, "level support: {level:?} (matched, straddling) of 40");
        assert!(plain.1 > 0, "the plain 5 nearest straddle the step, or the test could not fail: {plain:?}");
    }
}
