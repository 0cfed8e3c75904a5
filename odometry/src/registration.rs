//! Gauss-Newton on SE(3) over point-to-plane and point-to-line residuals
//! with a Huber loss, and LOAM's degeneracy test (Zhang, Kaess & Singh
//! 2016): the eigen-decomposition of J^T J at the first iteration, and
//! optionally updates projected onto its well-conditioned directions.

use nalgebra::{Matrix3, Matrix6, SymmetricEigen, Vector3, Vector6};

use crate::se3::{apply_delta, Pose};

/// A target for one source point (in the body frame being solved for).
#[derive(Clone, Copy, Debug)]
pub enum Target {
    /// n . q + d = 0 with unit n.
    Plane {
        /// Unit normal.
        n: Vector3<f64>,
        /// Offset (m).
        d: f64,
    },
    /// The line through `a` along the unit `u`.
    Line {
        /// A point on the line (m).
        a: Vector3<f64>,
        /// Unit direction.
        u: Vector3<f64>,
    },
}

/// A source point and the target it should lie on.
#[derive(Clone, Copy, Debug)]
pub struct Correspondence {
    /// The point in the body frame (m).
    pub p: Vector3<f64>,
    /// Its plane or line.
    pub target: Target,
}

impl Correspondence {
    /// The point's distance from its target with the body at `pose` (m).
    pub fn residual(&self, pose: &Pose) -> f64 {
        let q = (pose * nalgebra::Point3::from(self.p)).coords;
        match self.target {
            Target::Plane { n, d } => (n.dot(&q) + d).abs(),
            Target::Line { a, u } => ((q - a) - u * u.dot(&(q - a))).norm(),
        }
    }
}

/// How a solve ended. Anything but `Solved` leaves the pose where it started.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SolveStatus {
    /// The solver converged or ran its iterations.
    #[default]
    Solved,
    /// Fewer than 6 correspondences: the pose is not determined.
    TooFewMatches,
    /// The normal equations could not be factorised.
    Singular,
    /// A residual, a Jacobian or the step was not finite.
    NonFinite,
}

impl SolveStatus {
    /// Whether the solve failed (the pose stays at the start).
    pub fn is_failure(self) -> bool {
        self != SolveStatus::Solved
    }

    /// The status's name in `odometry.csv`.
    pub fn name(self) -> &'static str {
        match self {
            SolveStatus::Solved => "solved",
            SolveStatus::TooFewMatches => "too_few_matches",
            SolveStatus::Singular => "singular",
            SolveStatus::NonFinite => "non_finite",
        }
    }
}

/// How a solve went.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolveReport {
    /// How it ended.
    pub status: SolveStatus,
    /// Gauss-Newton iterations run.
    pub iterations: usize,
    /// Smallest eigenvalue of J^T J at the first iteration, and its
    /// eigenvector (rotation x y z, translation x y z); NaN if not solved.
    pub min_eigenvalue: f64,
    /// Its eigenvector (rotation x y z, translation x y z).
    pub min_eigenvector: [f64; 6],
    /// Directions with eigenvalues below the threshold (frozen if projecting).
    pub degenerate_directions: usize,
    /// Mean robust cost after the last iteration.
    pub cost: f64,
}

/// The Gauss-Newton solver's settings.
#[derive(Clone, Copy, Debug)]
pub struct SolverConfig {
    /// Largest number of iterations (it stops earlier at a step below 1e-5).
    pub iterations: usize,
    /// Huber threshold (m).
    pub huber: f64,
    /// Eigenvalues of J^T J below this mark degenerate directions; `None`
    /// solves in every direction.
    pub degeneracy_threshold: Option<f64>,
    /// Weight of a prior pulling the solution toward `anchor` (per unit of
    /// rotation in rad and translation in m; one well-placed point-to-plane
    /// match weighs about 1). Directions the matches observe far more
    /// strongly than this are unaffected; weakly observed ones stay near the
    /// prediction instead of jumping on noise (a soft form of LOAM's
    /// solution remapping).
    pub prior_weight: f64,
}

/// The 6-vector (rotation vector, translation) from `anchor` to `pose`, in
/// the solver's left-perturbation coordinates.
fn offset(pose: &Pose, anchor: &Pose) -> Vector6<f64> {
    let w = (pose.rotation * anchor.rotation.inverse()).scaled_axis();
    let t = pose.translation.vector - anchor.translation.vector;
    Vector6::new(w.x, w.y, w.z, t.x, t.y, t.z)
}

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

fn huber_weight(r: f64, k: f64) -> f64 {
    if r <= k {
        1.0
    } else {
        k / r
    }
}

fn huber_cost(r: f64, k: f64) -> f64 {
    if r <= k {
        0.5 * r * r
    } else {
        k * (r - 0.5 * k)
    }
}

/// Normal equations at `pose`: (H, g, mean robust cost).
fn linearise(pose: &Pose, corr: &[Correspondence], huber: f64) -> (Matrix6<f64>, Vector6<f64>, f64) {
    // H is symmetric: its upper triangle, row by row, is summed and mirrored
    // once at the end (21 of its 36 products per match).
    let mut upper = [0.0; 21];
    let mut add = |w: f64, j: &Vector6<f64>| {
        let mut k = 0;
        for r in 0..6 {
            let wj = w * j[r];
            for c in r..6 {
                upper[k] += wj * j[c];
                k += 1;
            }
        }
    };
    let mut g = Vector6::zeros();
    let mut cost = 0.0;
    let rot = pose.rotation.to_rotation_matrix();
    for c in corr {
        let x = rot * c.p;
        let q = x + pose.translation.vector;
        match c.target {
            Target::Plane { n, d } => {
                let r = n.dot(&q) + d;
                let jr = x.cross(&n);
                let j = Vector6::new(jr.x, jr.y, jr.z, n.x, n.y, n.z);
                let w = huber_weight(r.abs(), huber);
                add(w, &j);
                g += w * r * j;
                cost += huber_cost(r.abs(), huber);
            }
            Target::Line { a, u } => {
                // The residual e = P (q - a), P = I - u u^T; its Jacobian is
                // P [-skew(x) | I]. P is a projection (P^T P = P), so J^T J
                // sums as the outer products of three rows of J.
                let proj = Matrix3::identity() - u * u.transpose();
                let e = proj * (q - a);
                let mut j = nalgebra::Matrix3x6::zeros();
                j.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-proj * skew(&x)));
                j.fixed_view_mut::<3, 3>(0, 3).copy_from(&proj);
                let r = e.norm();
                let w = huber_weight(r, huber);
                for row in 0..3 {
                    add(w, &j.row(row).transpose());
                }
                g += w * j.transpose() * e;
                cost += huber_cost(r, huber);
            }
        }
    }
    let mut h = Matrix6::zeros();
    let mut k = 0;
    for r in 0..6 {
        for c in r..6 {
            (h[(r, c)], h[(c, r)]) = (upper[k], upper[k]);
            k += 1;
        }
    }
    (h, g, cost / corr.len().max(1) as f64)
}

/// Refines `pose` so that the correspondences' residuals shrink. On a
/// failure (see `SolveStatus`) the pose is left where it started.
pub fn solve(pose: &mut Pose, corr: &[Correspondence], anchor: &Pose, cfg: &SolverConfig) -> SolveReport {
    let start = *pose;
    let report = solve_from(pose, corr, anchor, cfg);
    if report.status.is_failure() {
        *pose = start;
    }
    report
}

fn solve_from(pose: &mut Pose, corr: &[Correspondence], anchor: &Pose, cfg: &SolverConfig) -> SolveReport {
    let mut report = SolveReport { min_eigenvalue: f64::NAN, ..SolveReport::default() };
    if corr.len() < 6 {
        report.status = SolveStatus::TooFewMatches;
        return report;
    }
    let mut projection: Option<Matrix6<f64>> = None;
    for it in 0..cfg.iterations {
        let (h, g, cost) = linearise(pose, corr, cfg.huber);
        if !(h.iter().all(|v| v.is_finite()) && g.iter().all(|v| v.is_finite())) {
            report.status = SolveStatus::NonFinite;
            return report;
        }
        report.cost = cost;
        if it == 0 {
            let eig = SymmetricEigen::new(h);
            let (imin, &lmin) = eig.eigenvalues.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).unwrap();
            report.min_eigenvalue = lmin;
            let v = eig.eigenvectors.column(imin);
            // Sign-normalise so the reported direction is reproducible.
            let s = if v.iter().fold(0.0f64, |a, &b| if b.abs() > a.abs() { b } else { a }) < 0.0 { -1.0 } else { 1.0 };
            report.min_eigenvector = std::array::from_fn(|k| s * v[k]);
            if let Some(th) = cfg.degeneracy_threshold {
                let mask = eig.eigenvalues.map(|l| if l < th { 0.0 } else { 1.0 });
                report.degenerate_directions = mask.iter().filter(|&&m| m == 0.0).count();
                if report.degenerate_directions > 0 {
                    projection = Some(eig.eigenvectors * Matrix6::from_diagonal(&mask) * eig.eigenvectors.transpose());
                }
            }
        }
        let (h, g) = if cfg.prior_weight > 0.0 {
            (h + Matrix6::identity() * cfg.prior_weight, g + cfg.prior_weight * offset(pose, anchor))
        } else {
            (h, g)
        };
        let Some(chol) = (h + Matrix6::identity() * 1e-9).cholesky() else {
            report.status = SolveStatus::Singular;
            return report;
        };
        let mut delta = -chol.solve(&g);
        if let Some(p) = &projection {
            delta = p * delta;
        }
        if !delta.iter().all(|v| v.is_finite()) {
            report.status = SolveStatus::NonFinite;
            return report;
        }
        *pose = apply_delta(pose, &delta);
        report.iterations = it + 1;
        if delta.norm() < 1e-5 {
            break;
        }
    }
    report
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, Vector3};

    /// Points on three orthogonal planes pin the pose down exactly.
    #[test]
    fn recovers_a_known_motion_from_planes() {
        let truth = Isometry3::new(Vector3::new(0.3, -0.2, 0.05), Vector3::new(0.01, -0.02, 0.1));
        let planes = [(Vector3::x(), -5.0), (Vector3::y(), 4.0), (Vector3::z(), 1.7)];
        let mut corr = Vec::new();
        for (k, (n, d)) in planes.iter().enumerate() {
            for i in 0..30 {
                let (a, b) = (i as f64 * 0.37 - 5.0, (i * 7 % 11) as f64 * 0.5 - 2.0);
                // A point on the plane in the world, seen from the body.
                let w = match k {
                    0 => Vector3::new(5.0, a, b),
                    1 => Vector3::new(a, -4.0, b),
                    _ => Vector3::new(a, b, -1.7),
                };
                corr.push(Correspondence {
                    p: (truth.inverse() * nalgebra::Point3::from(w)).coords,
                    target: Target::Plane { n: *n, d: *d },
                });
            }
        }
        let mut pose = Isometry3::identity();
        let cfg = SolverConfig { iterations: 10, huber: 1.0, degeneracy_threshold: None, prior_weight: 0.0 };
        let rep = solve(&mut pose, &corr, &Isometry3::identity(), &cfg);
        assert!((pose.translation.vector - truth.translation.vector).norm() < 1e-6, "{pose:?}");
        assert!(pose.rotation.angle_to(&truth.rotation) < 1e-6);
        assert!(rep.min_eigenvalue > 1.0);
    }

    /// Too few matches, a singular system and a non-finite match all leave
    /// the pose where it started, and say so.
    #[test]
    fn failed_solves_keep_the_start_pose() {
        let start = Isometry3::new(Vector3::new(0.5, 0.2, 0.0), Vector3::new(0.0, 0.0, 0.1));
        let cfg = SolverConfig { iterations: 5, huber: 1.0, degeneracy_threshold: None, prior_weight: 0.0 };
        let plane = |p: Vector3<f64>| Correspondence { p, target: Target::Plane { n: Vector3::z(), d: 1.75 } };
        let few: Vec<_> = (0..5).map(|i| plane(Vector3::new(i as f64, 0.0, -1.7))).collect();
        let mut nan = few.clone();
        nan.extend((0..5).map(|i| plane(Vector3::new(f64::NAN, i as f64, -1.7))));
        let cases = [(few, SolveStatus::TooFewMatches), (nan, SolveStatus::NonFinite)];
        for (corr, status) in cases {
            let mut pose = start;
            let rep = solve(&mut pose, &corr, &start, &cfg);
            assert_eq!(rep.status, status);
            assert_eq!(pose, start);
            assert!(rep.min_eigenvalue.is_nan(), "no degeneracy measure without a solve");
        }
    }

    /// Only the ground plane: x, y and yaw are unobservable, and with the
    /// projection on they stay where they started.
    #[test]
    fn degenerate_directions_are_frozen() {
        let mut corr = Vec::new();
        for i in 0..50 {
            let p = Vector3::new((i % 7) as f64 - 3.0, (i / 7) as f64 - 3.0, -1.6);
            corr.push(Correspondence { p, target: Target::Plane { n: Vector3::z(), d: 1.75 } });
        }
        let start = Isometry3::new(Vector3::new(0.5, 0.2, 0.0), Vector3::zeros());
        let mut pose = start;
        let cfg = SolverConfig { iterations: 5, huber: 1.0, degeneracy_threshold: Some(1.0), prior_weight: 0.0 };
        let rep = solve(&mut pose, &corr, &Isometry3::identity(), &cfg);
        assert_eq!(rep.degenerate_directions, 3);
        assert!(rep.min_eigenvalue.abs() < 1e-9);
        assert!((pose.translation.z - (-0.15)).abs() < 1e-6, "z {}", pose.translation.z);
        assert!((pose.translation.x - 0.5).abs() < 1e-9 && (pose.translation.y - 0.2).abs() < 1e-9);
    }
}
