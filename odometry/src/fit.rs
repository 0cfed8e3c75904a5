//! Lines and planes through a handful of points, by principal components,
//! accepted only where the points clearly are a line or a plane.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// The mean, the eigenvalues (ascending) of the points' scatter about it,
/// and the eigenvector of eigenvalue `index` (only the one a fit uses is
/// computed).
fn principal(points: &[Vector3<f64>], index: usize) -> (Vector3<f64>, [f64; 3], Vector3<f64>) {
    let n = points.len() as f64;
    let mean = points.iter().sum::<Vector3<f64>>() / n;
    // The scatter's six distinct entries (the products are symmetric to the bit).
    let [mut xx, mut xy, mut xz, mut yy, mut yz, mut zz] = [0.0; 6];
    for p in points {
        let d = p - mean;
        (xx, xy, xz) = (xx + d.x * d.x, xy + d.x * d.y, xz + d.x * d.z);
        (yy, yz, zz) = (yy + d.y * d.y, yz + d.y * d.z, zz + d.z * d.z);
    }
    let cov = Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz) / n;
    let (val, vec) = match closed_form_eigenvalues(&cov) {
        Some(val) => (val, eigenvector(&cov, val[index])),
        None => {
            let (val, vec) = iterative_eigen3(&cov);
            (val, vec[index])
        }
    };
    (mean, val, vec)
}

/// Eigen-decomposition of a symmetric 3x3 matrix, eigenvalues ascending:
/// closed form (Smith 1961) with eigenvectors from cross products, several
/// times faster than the iterative solver it falls back to when two
/// eigenvalues (nearly) coincide.
pub fn symmetric_eigen3(a: &Matrix3<f64>) -> ([f64; 3], [Vector3<f64>; 3]) {
    match closed_form_eigenvalues(a) {
        Some(val) => (val, val.map(|l| eigenvector(a, l))),
        None => iterative_eigen3(a),
    }
}

fn iterative_eigen3(a: &Matrix3<f64>) -> ([f64; 3], [Vector3<f64>; 3]) {
    let eig = SymmetricEigen::new(*a);
    let mut order = [0, 1, 2];
    order.sort_by(|&x, &y| eig.eigenvalues[x].total_cmp(&eig.eigenvalues[y]));
    (order.map(|i| eig.eigenvalues[i]), order.map(|i| eig.eigenvectors.column(i).normalize()))
}

/// Smith's closed-form eigenvalues, ascending; `None` where two (nearly)
/// coincide and the cross products of `eigenvector` would lose accuracy.
fn closed_form_eigenvalues(a: &Matrix3<f64>) -> Option<[f64; 3]> {
    let p1 = a[(0, 1)].powi(2) + a[(0, 2)].powi(2) + a[(1, 2)].powi(2);
    let q = a.trace() / 3.0;
    let p2 = (a[(0, 0)] - q).powi(2) + (a[(1, 1)] - q).powi(2) + (a[(2, 2)] - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    if p < 1e-12 {
        return None;
    }
    let b = (a - Matrix3::identity() * q) / p;
    let r = (b.determinant() / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    let l3 = q + 2.0 * p * phi.cos();
    let l1 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
    let l2 = 3.0 * q - l1 - l3;
    ((l2 - l1).min(l3 - l2) >= 1e-6 * p).then_some([l1, l2, l3])
}

/// The unit eigenvector of the well-separated eigenvalue `l`: the longest
/// cross product of two rows of A - l I.
fn eigenvector(a: &Matrix3<f64>, l: f64) -> Vector3<f64> {
    let m = a - Matrix3::identity() * l;
    let (r0, r1, r2) = (m.row(0).transpose(), m.row(1).transpose(), m.row(2).transpose());
    let c = [r0.cross(&r1), r0.cross(&r2), r1.cross(&r2)];
    let best = c.iter().max_by(|x, y| x.norm_squared().total_cmp(&y.norm_squared())).unwrap();
    best.normalize()
}

/// The plane n . x + d = 0 (unit n) through `points`, if they span a plane
/// (variance of at least `min_spread2` m^2 along its second axis: a ring's
/// arc fits every plane that contains it) and all lie within `max_dev` of it.
pub fn fit_plane(points: &[Vector3<f64>], max_dev: f64, min_spread2: f64) -> Option<(Vector3<f64>, f64)> {
    let (mean, val, n) = principal(points, 0);
    if val[1] < min_spread2 {
        return None;
    }
    let d = -n.dot(&mean);
    points.iter().all(|p| (n.dot(p) + d).abs() < max_dev).then_some((n, d))
}

/// The level plane through points that lie along a nearly horizontal line,
/// such as the returns of one ring on the ground: of the planes containing
/// the line, the one whose normal is closest to vertical. `None` if the
/// points are not a line or the line is steeper than `max_slope` (rad).
pub fn fit_level_plane(points: &[Vector3<f64>], max_dev: f64, max_slope: f64) -> Option<(Vector3<f64>, f64)> {
    let (mean, u) = fit_line(points, 3.0)?;
    if u.z.abs() > max_slope.sin() {
        return None;
    }
    let n = (Vector3::z() - u * u.z).normalize();
    let d = -n.dot(&mean);
    points.iter().all(|p| (n.dot(p) + d).abs() < max_dev).then_some((n, d))
}

/// The line (a point on it, unit direction) through `points`, if the
/// largest variance exceeds `ratio` times the middle one.
pub fn fit_line(points: &[Vector3<f64>], ratio: f64) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let (mean, val, u) = principal(points, 2);
    (val[2] > ratio * val[1]).then_some((mean, u))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_eigen_matches_the_iterative_solver() {
        let m = Matrix3::new(2.0, 0.3, -0.1, 0.3, 1.0, 0.05, -0.1, 0.05, 0.2);
        let (val, vec) = symmetric_eigen3(&m);
        for i in 0..3 {
            assert!((m * vec[i] - vec[i] * val[i]).norm() < 1e-10, "{i}");
        }
        assert!(val[0] < val[1] && val[1] < val[2]);
        // Repeated eigenvalues take the fallback and still decompose.
        let d = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 3.0));
        let (val, vec) = symmetric_eigen3(&d);
        assert!((val[2] - 3.0).abs() < 1e-12 && vec[2].z.abs() > 0.999);
    }

    #[test]
    fn planes_lines_and_their_refusals() {
        let square = [
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::new(1.0, 0.0, 1.0),
            Vector3::new(0.0, 1.0, 1.0),
            Vector3::new(1.0, 1.0, 1.0),
        ];
        let (n, d) = fit_plane(&square, 0.05, 0.01).unwrap();
        assert!((n.z.abs() - 1.0).abs() < 1e-12 && (d + n.z).abs() < 1e-12);
        let row = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 0.01, 0.0), Vector3::new(2.0, 0.0, 0.0)];
        assert!(fit_plane(&row, 0.05, 0.01).is_none(), "collinear points are no plane");
        let (_, u) = fit_line(&row, 3.0).unwrap();
        assert!(u.x.abs() > 0.999);
        assert!(fit_line(&square, 3.0).is_none());
        // Road and sidewalk either side of a 15 cm curb.
        let step: Vec<Vector3<f64>> = [(0.0, 0.0), (0.4, 0.0), (0.6, 0.15), (1.0, 0.15)]
            .iter()
            .flat_map(|&(y, z)| [Vector3::new(0.0, y, z), Vector3::new(1.0, y, z)])
            .collect();
        assert!(fit_plane(&step, 0.05, 0.01).is_none(), "a curb is no plane at 5 cm");
    }
}
