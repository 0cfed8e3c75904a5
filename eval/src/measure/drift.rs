//! Drift metrics of an estimated trajectory against ground truth, as evo
//! computes them: APE (translation, no alignment by default since both start
//! at the same pose; Umeyama SE(3) alignment as an option), RPE over
//! segments of travelled distance, and drift in percent of the distance.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// A rigid transform in 3D (m, rad).
pub type Pose = Isometry3<f64>;

/// A sensor pose at a time (TUM: t x y z qx qy qz qw).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StampedPose {
    /// Time (s).
    pub t: f64,
    /// The pose.
    pub pose: Pose,
}

pub use util::round;

/// evo's statistics of a set of errors (population std); all 0 when empty.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ErrorStats {
    /// Mean.
    pub mean: f64,
    /// Root mean square.
    pub rmse: f64,
    /// Median.
    pub median: f64,
    /// Largest.
    pub max: f64,
    /// Smallest.
    pub min: f64,
    /// Population standard deviation.
    pub std: f64,
    /// Number of errors.
    pub count: usize,
}

impl ErrorStats {
    /// The statistics of `errors`.
    pub fn of(errors: &[f64]) -> ErrorStats {
        if errors.is_empty() {
            return ErrorStats::default();
        }
        let n = errors.len() as f64;
        let mean = errors.iter().sum::<f64>() / n;
        let mut sorted = errors.to_vec();
        sorted.sort_by(f64::total_cmp);
        let k = sorted.len();
        let median = if k % 2 == 1 { sorted[k / 2] } else { 0.5 * (sorted[k / 2 - 1] + sorted[k / 2]) };
        ErrorStats {
            mean,
            rmse: (errors.iter().map(|e| e * e).sum::<f64>() / n).sqrt(),
            median,
            max: sorted[k - 1],
            min: sorted[0],
            std: (errors.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / n).sqrt(),
            count: k,
        }
    }

    /// The same statistics rounded for reports (`digits` decimals).
    pub fn rounded(self, digits: i32) -> ErrorStats {
        let r = |v: f64| round(v, digits);
        ErrorStats {
            mean: r(self.mean),
            rmse: r(self.rmse),
            median: r(self.median),
            max: r(self.max),
            min: r(self.min),
            std: r(self.std),
            count: self.count,
        }
    }
}

/// Per-pose translation errors |p_est - p_ref| of matching poses.
pub fn ape_errors(reference: &[Pose], estimate: &[Pose]) -> Vec<f64> {
    reference.iter().zip(estimate).map(|(r, e)| (r.translation.vector - e.translation.vector).norm()).collect()
}

/// Per-pose translation errors in the ground plane, |xy_est - xy_ref|: the
/// paper's APE (a planar car's drift; height is reported apart).
pub fn ape_xy_errors(reference: &[Pose], estimate: &[Pose]) -> Vec<f64> {
    reference.iter().zip(estimate).map(|(r, e)| (r.translation.vector - e.translation.vector).xy().norm()).collect()
}

/// Umeyama (1991) least-squares rigid alignment (no scale) of the points
/// `x` onto `y`: the (R, t) minimising sum |y - (R x + t)|^2.
pub fn umeyama(x: &[Vector3<f64>], y: &[Vector3<f64>]) -> Pose {
    let n = x.len().min(y.len());
    if n == 0 {
        return Pose::identity();
    }
    let mx = x[..n].iter().sum::<Vector3<f64>>() / n as f64;
    let my = y[..n].iter().sum::<Vector3<f64>>() / n as f64;
    let sigma = (0..n).map(|i| (y[i] - my) * (x[i] - mx).transpose()).sum::<Matrix3<f64>>() / n as f64;
    let svd = sigma.svd(true, true);
    let (u, vt) = (svd.u.unwrap(), svd.v_t.unwrap());
    let mut s = Matrix3::identity();
    if u.determinant() * vt.determinant() < 0.0 {
        s[(2, 2)] = -1.0;
    }
    let r = u * s * vt;
    let t = my - r * mx;
    Isometry3::from_parts(
        Translation3::from(t),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r)),
    )
}

/// The estimate aligned onto the reference by Umeyama on positions.
pub fn align(reference: &[Pose], estimate: &[Pose]) -> Vec<Pose> {
    let x: Vec<Vector3<f64>> = estimate.iter().map(|p| p.translation.vector).collect();
    let y: Vec<Vector3<f64>> = reference.iter().map(|p| p.translation.vector).collect();
    let t = umeyama(&x, &y);
    estimate.iter().map(|p| t * p).collect()
}

/// The segments of `segment` metres of reference path: for every start
/// pose i, the first j whose path length from i reaches `segment`, with
/// that length (m). Start poses too near the end for a whole segment have
/// none.
pub fn segments(reference: &[Pose], segment: f64) -> Vec<(usize, usize, f64)> {
    let n = reference.len();
    let mut along = vec![0.0; n];
    for i in 1..n {
        along[i] = along[i - 1] + (reference[i].translation.vector - reference[i - 1].translation.vector).norm();
    }
    let mut out = Vec::new();
    let mut j = 0;
    for i in 0..n {
        j = j.max(i);
        while j < n && along[j] - along[i] < segment {
            j += 1;
        }
        if j >= n {
            break;
        }
        out.push((i, j, along[j] - along[i]));
    }
    out
}

/// The error of the estimate's motion from pose i to pose j, in the frame of i.
fn relative_error(reference: &[Pose], estimate: &[Pose], i: usize, j: usize) -> Pose {
    (reference[i].inverse() * reference[j]).inverse() * (estimate[i].inverse() * estimate[j])
}

/// Relative pose errors (translation, m) over segments of `segment` metres
/// of reference path (see `segments`): |trans((R_i^-1 R_j)^-1 (E_i^-1 E_j))|.
pub fn rpe_errors(reference: &[Pose], estimate: &[Pose], segment: f64) -> Vec<f64> {
    rpe_vectors(reference, estimate, segment).iter().map(|e| e.norm()).collect()
}

/// The translations of those relative pose errors (m), in the frame of the
/// segment's reference end: x along the heading, y left, z up.
pub fn rpe_vectors(reference: &[Pose], estimate: &[Pose], segment: f64) -> Vec<nalgebra::Vector3<f64>> {
    let n = reference.len().min(estimate.len());
    segments(&reference[..n], segment)
        .into_iter()
        .map(|(i, j, _)| relative_error(reference, estimate, i, j).translation.vector)
        .collect()
}

/// Drift rates over segments of `segment` metres of reference path (see
/// `segments`): the sum over the frames k of a segment of the ground-plane
/// (xy) error of each frame's motion, |xy(trans((R_k^-1 R_k+1)^-1 (E_k^-1
/// E_k+1)))|, divided by the segment's length (m of error per m of road).
/// Unlike the norm of one segment's error, errors that cancel still count,
/// and one frame's error is not carried through the rest of the segment.
pub fn drift_rates(reference: &[Pose], estimate: &[Pose], segment: f64) -> Vec<f64> {
    let n = reference.len().min(estimate.len());
    // Prefix sums of the per-frame errors.
    let mut summed = vec![0.0; n];
    for k in 1..n {
        summed[k] = summed[k - 1] + relative_error(reference, estimate, k - 1, k).translation.vector.xy().norm();
    }
    segments(&reference[..n], segment).into_iter().map(|(i, j, length)| (summed[j] - summed[i]) / length).collect()
}

/// Length of a trajectory's path (m).
pub fn path_length(poses: &[Pose]) -> f64 {
    poses.windows(2).map(|w| (w[1].translation.vector - w[0].translation.vector).norm()).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(x: f64, y: f64, yaw: f64) -> Pose {
        Isometry3::new(Vector3::new(x, y, 0.0), Vector3::new(0.0, 0.0, yaw))
    }

    #[test]
    fn ape_statistics_match_hand_computation() {
        let reference = [at(0.0, 0.0, 0.0), at(1.0, 0.0, 0.0), at(2.0, 0.0, 0.0), at(3.0, 0.0, 0.0)];
        let estimate = [at(0.0, 0.0, 0.0), at(1.0, 0.3, 0.0), at(2.0, 0.0, 0.4), at(3.4, 0.3, 0.0)];
        let e = ape_errors(&reference, &estimate);
        assert_eq!(e.len(), 4);
        let s = ErrorStats::of(&e);
        // Errors 0, 0.3, 0, 0.5.
        assert!((s.mean - 0.2).abs() < 1e-12);
        assert!((s.rmse - (0.34f64 / 4.0).sqrt()).abs() < 1e-12);
        assert!((s.median - 0.15).abs() < 1e-12);
        assert!((s.max - 0.5).abs() < 1e-12 && s.min == 0.0);
        assert!((s.std - ((0.04 + 0.01 + 0.04 + 0.09) / 4.0f64).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn umeyama_recovers_a_rigid_motion_and_alignment_removes_it() {
        let reference: Vec<Pose> =
            (0..20).map(|i| at(i as f64, (i as f64 * 0.3).sin() * 2.0, 0.1 * i as f64)).collect();
        let offset = Isometry3::new(Vector3::new(3.0, -1.0, 0.5), Vector3::new(0.0, 0.0, 0.7));
        let estimate: Vec<Pose> = reference.iter().map(|p| offset * p).collect();
        let aligned = align(&reference, &estimate);
        let s = ErrorStats::of(&ape_errors(&reference, &aligned));
        assert!(s.max < 1e-9, "{s:?}");
        // Unaligned the error is the offset.
        assert!(ErrorStats::of(&ape_errors(&reference, &estimate)).min > 1.0);
        // A reflection is never returned.
        let r = umeyama(&[Vector3::x(), Vector3::y(), Vector3::z()], &[Vector3::x(), Vector3::y(), -Vector3::z()]);
        assert!(r.rotation.to_rotation_matrix().matrix().determinant() > 0.0);
    }

    #[test]
    fn rpe_over_distance_segments() {
        // Straight at 1 m per pose; the estimate over-measures each step by 10%.
        let reference: Vec<Pose> = (0..25).map(|i| at(i as f64, 0.0, 0.0)).collect();
        let estimate: Vec<Pose> = (0..25).map(|i| at(1.1 * i as f64, 0.0, 0.0)).collect();
        let e = rpe_errors(&reference, &estimate, 10.0);
        // Pairs (0, 10) ... (14, 24): 15 of them, each 1 m off.
        assert_eq!(e.len(), 15);
        assert!(e.iter().all(|&x| (x - 1.0).abs() < 1e-9));
        assert!((path_length(&reference) - 24.0).abs() < 1e-12);
        // A constant heading offset at the start shows in APE but not RPE.
        let turned: Vec<Pose> = reference.iter().map(|p| at(0.0, 0.0, 0.0) * p).collect();
        assert!(rpe_errors(&reference, &turned, 10.0).iter().all(|&x| x < 1e-12));
    }

    #[test]
    fn drift_rate_sums_each_frames_error_in_the_ground_plane() {
        let reference: Vec<Pose> = (0..25).map(|i| at(i as f64, 0.0, 0.0)).collect();
        // Each step 10% too long: 0.1 m of error per metre, as a rate 0.1.
        let long: Vec<Pose> = (0..25).map(|i| at(1.1 * i as f64, 0.0, 0.0)).collect();
        let r = drift_rates(&reference, &long, 10.0);
        assert_eq!(r.len(), 15);
        assert!(r.iter().all(|&x| (x - 0.1).abs() < 1e-9), "{r:?}");
        // Steps alternately 0.05 m left and right: the segment ends where it
        // should (RPE 0), but each frame's motion was 0.05 m off sideways.
        let zigzag: Vec<Pose> = (0..25).map(|i| at(i as f64, 0.05 * (i % 2) as f64, 0.0)).collect();
        let (r, e) = (drift_rates(&reference, &zigzag, 10.0), rpe_errors(&reference, &zigzag, 10.0));
        assert!(e[0] < 1e-12 && r.iter().all(|&x| (x - 0.05).abs() < 1e-9), "{e:?} {r:?}");
        // Height errors are not in the ground plane.
        let climbing: Vec<Pose> =
            reference.iter().enumerate().map(|(i, p)| Translation3::new(0.0, 0.0, 0.1 * i as f64) * p).collect();
        assert!(drift_rates(&reference, &climbing, 10.0).iter().all(|&x| x < 1e-12));
    }
}
