//! Where an object's edge is, from the returns along a ring. The last return
//! on an object before a silhouette lies inside the object, by up to one
//! column step along its face; the step grows with the range and the
//! obliquity of the view, so the same edge seen from two places is sampled
//! at two places. Matched as one line, the map's look and the current look
//! pull the estimate toward where the map's look was taken from: behind,
//! along the road (docs/odometry-study.md, experiment 8).

use nalgebra::Vector3;

use crate::sweep::SweepPoint;

/// The smallest squared gap (m^2) between neighbouring returns at which one
/// may hide the other: A-LOAM's 0.1.
pub const OCCLUSION_GAP2: f64 = 0.1;
/// Largest angle (rad) between the nearer return's ray and the farther
/// return for the farther to lie behind it: A-LOAM's 0.1.
const OCCLUSION_ANGLE: f64 = 0.1;

/// Whether `far`, the neighbour of `near` along a ring, lies behind `near`
/// (LOAM's occlusion test): an occlusion boundary seen from the sensor.
pub fn hides(near: &Vector3<f64>, far: &Vector3<f64>) -> bool {
    if (far - near).norm_squared() <= OCCLUSION_GAP2 {
        return false; // the common case, without a square root
    }
    let (dn, df) = (near.norm(), far.norm());
    dn <= df && (far * (dn / df) - near).norm() / dn < OCCLUSION_ANGLE
}

/// The position of return `i` of a ring as an edge: its own, except at a
/// silhouette (the next column on one side has no return, or a return
/// hidden behind it, while the other side continues the face), where the
/// edge is `shift` face steps beyond it: the expected position of an edge
/// that falls anywhere in the gap to the next column is the sampler's mean
/// offset (`FeatureConfig::silhouette_shift`).
pub fn edge_position(pts: &[SweepPoint], i: usize, shift: f64) -> Vector3<f64> {
    let p = pts[i].p;
    if shift == 0.0 || i == 0 || i + 1 == pts.len() {
        return p;
    }
    // Whether the ring's face ends between i and its neighbour j.
    let ends = |j: usize| pts[i].column.abs_diff(pts[j].column) != 1 || hides(&p, &pts[j].p);
    match (ends(i - 1), ends(i + 1)) {
        (true, false) => p + (p - pts[i + 1].p) * shift,
        (false, true) => p + (p - pts[i - 1].p) * shift,
        _ => p,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edge_positions(pts: &[SweepPoint], shift: f64) -> Vec<Vector3<f64>> {
        (0..pts.len()).map(|i| edge_position(pts, i, shift)).collect()
    }

    fn ring(points: &[(u32, [f64; 3])]) -> Vec<SweepPoint> {
        points.iter().map(|&(column, p)| SweepPoint { p: Vector3::from(p), time: 0.0, column }).collect()
    }

    #[test]
    fn an_edge_lies_beyond_the_last_return_of_a_face() {
        // A far wall, a column with nothing (the sky), a face at x = 10
        // sampled every 0.035 m in y from y = 0 to 0.07, two columns of sky
        // and the far wall again.
        let mut pts = vec![(0, [30.0, -0.6, 0.0])];
        pts.extend((0..3).map(|c| (c + 2, [10.0, 0.035 * c as f64, 0.0])));
        pts.extend([(7, [30.0, 0.6, 0.0]), (8, [30.0, 0.7, 0.0])]);
        let edges = edge_positions(&ring(&pts), 0.3);
        assert!((edges[3] - Vector3::new(10.0, 0.07 + 0.3 * 0.035, 0.0)).norm() < 1e-12, "{:?}", edges[3]);
        // The face's first return is a silhouette the other way; inside it nothing moves.
        assert!((edges[1] - Vector3::new(10.0, -0.3 * 0.035, 0.0)).norm() < 1e-12, "{:?}", edges[1]);
        assert_eq!(edges[2], Vector3::new(10.0, 0.035, 0.0));
        // LOAM's edges are the returns themselves.
        assert!(edge_positions(&ring(&pts), 0.0).iter().zip(&pts).all(|(e, (_, p))| *e == Vector3::from(*p)));
    }

    #[test]
    fn an_edge_before_a_hidden_background_moves_and_the_background_does_not() {
        // A pole's returns at 10 m, then (next column) a wall 5 m behind it
        // along nearly the same ray.
        let pts = ring(&[
            (0, [10.0, -0.07, 0.0]),
            (1, [10.0, -0.035, 0.0]),
            (2, [10.0, 0.0, 0.0]),
            (3, [15.0, 0.053, 0.0]),
            (4, [15.0, 0.105, 0.0]),
        ]);
        assert!(hides(&pts[2].p, &pts[3].p) && !hides(&pts[3].p, &pts[2].p));
        let edges = edge_positions(&pts, 0.5);
        assert!((edges[2] - Vector3::new(10.0, 0.0175, 0.0)).norm() < 1e-12, "{:?}", edges[2]);
        // The hidden side is no silhouette (LOAM never takes it as a feature).
        assert_eq!(edges[3], pts[3].p);
    }
}
