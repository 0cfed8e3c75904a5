//! Lines and planes through a handful of points, by principal components,
//! accepted only where the points clearly are a line or a plane.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// Eigenvalues (ascending) and eigenvectors of the points' scatter about
/// their mean.
fn principal(points: &[Vector3<f64>]) -> (Vector3<f64>, [f64; 3], [Vector3<f64>; 3]) {
    let n = points.len() as f64;
    let mean = points.iter().sum::<Vector3<f64>>() / n;
    let cov = points.iter().map(|p| (p - mean) * (p - mean).transpose()).sum::<Matrix3<f64>>() / n;
    let eig = SymmetricEigen::new(cov);
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    (mean, order.map(|i| eig.eigenvalues[i]), order.map(|i| eig.eigenvectors.column(i).normalize()))
}

/// The plane n . x + d = 0 (unit n) through `points`, if they span a plane
/// (variance of at least `min_spread2` m^2 along its second axis: a ring's
/// arc fits every plane that contains it) and all lie within `max_dev` of it.
pub fn fit_plane(points: &[Vector3<f64>], max_dev: f64, min_spread2: f64) -> Option<(Vector3<f64>, f64)> {
    let (mean, val, vec) = principal(points);
    if val[1] < min_spread2 {
        return None;
    }
    let n = vec[0];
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
    let (mean, val, vec) = principal(points);
    (val[2] > ratio * val[1]).then_some((mean, vec[2]))
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let step = [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.15),
            Vector3::new(1.0, 1.0, 0.15),
        ];
        assert!(fit_plane(&step, 0.05, 0.01).is_none(), "a curb is no plane at 5 cm");
    }
}
