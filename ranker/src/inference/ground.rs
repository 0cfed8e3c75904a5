//! Height above the local ground of each pixel of a range image, from the
//! image's own geometry (no semantic class): the ground segmentation of
//! Bogoslavskyi and Stachniss (2016, "Fast range image-based segmentation
//! of sparse 3D laser scans"), column by column.
//!
//! Up each column from the lowest beam, a return is ground while the slope
//! from the last ground return to it stays below `MAX_GROUND_SLOPE_DEG` and
//! it lies near the ground continued from there (`MAX_GRADE_CHANGE`).
//! The first return of a column is judged against the plane of the lowest
//! beam's ground returns (mostly road: the image alone says where the ground
//! is, whatever the sensor's mounting, the grade or the body's pitch). A
//! ground pixel's height is 0; any other's is its height above the ground
//! continued from the last ground return below it in its column, at the
//! slope of the ground there (between the column's last two ground returns),
//! or above that plane if its column has none.

use nalgebra::{Matrix3, Vector3};

use crate::inference::range_image::{PixelDirections, RangeImage};

/// Steepest slope between neighbouring ground returns: 10 deg, as
/// Bogoslavskyi and Stachniss's default. Roads are graded by at most
/// about 6 deg (10%), and the body pitches by a degree or two.
pub const MAX_GROUND_SLOPE_DEG: f64 = 10.0;
/// How much the grade may change between two ground returns of a column,
/// per metre between them: 2% a metre, twice a road crown's cross-slope
/// turning over. Without it, the foot of a wall 30 m off, 3 m beyond the
/// last ground return, passes the slope test as ground.
pub const MAX_GRADE_CHANGE: f64 = 0.02;
/// How far from the lowest beam's ground plane (m) a column's first return
/// may lie and still be ground: above the road's roughness and crown over
/// a lane, below a curb face's top (0.15 m) plus a little.
pub const PLANE_BAND_M: f64 = 0.15;

/// Each pixel's height (m) above the local ground, row-major; NaN where
/// the image has no return (range 0).
pub fn heights_above_ground(image: &RangeImage) -> Vec<f32> {
    let max_slope = MAX_GROUND_SLOPE_DEG.to_radians().tan();
    let mut height = vec![f32::NAN; image.range.len()];
    let directions = image.directions();
    let point = |r: usize, c: usize| return_point(image, &directions, r, c);
    let Some(plane) = lowest_ground_plane(image, &point) else {
        return height;
    };
    for c in 0..image.columns {
        // The last ground return (horizontal range, z; sensor frame) and the
        // ground's slope there along the column, dz / d(range).
        let mut ground: Option<(f64, f64, f64)> = None;
        // Rows run top to bottom, so up the column is from the last row.
        for r in (0..image.rows).rev() {
            let i = r * image.columns + c;
            let Some([x, y, z]) = point(r, c) else {
                continue;
            };
            // Not `hypot`: libm's was a tenth of the perception's time, and
            // a return's coordinates are far from overflow.
            let rho = (x * x + y * y).sqrt();
            let (is_ground, above, slope) = match ground {
                Some((ground_rho, ground_z, slope)) => {
                    let (run, rise) = (rho - ground_rho, z - ground_z);
                    let above = z - (ground_z + slope * run);
                    let on_slope = rise.abs() <= max_slope * run;
                    let continues = above.abs() <= PLANE_BAND_M + MAX_GRADE_CHANGE * run;
                    (run > 0.0 && on_slope && continues, above, rise / run)
                }
                None => {
                    let above_plane = z - plane.at(x, y);
                    (above_plane.abs() <= PLANE_BAND_M, above_plane, plane.slope_along(x, y))
                }
            };
            height[i] = if is_ground {
                ground = Some((rho, z, slope));
                0.0
            } else {
                above as f32
            };
        }
    }
    height
}

/// z = a + b x + c y, sensor frame (m).
#[derive(Clone, Copy, Debug)]
struct Plane([f64; 3]);

impl Plane {
    fn at(&self, x: f64, y: f64) -> f64 {
        self.0[0] + self.0[1] * x + self.0[2] * y
    }

    /// The plane's slope at (x, y) going away from the sensor, dz / d(range).
    fn slope_along(&self, x: f64, y: f64) -> f64 {
        (self.0[1] * x + self.0[2] * y) / x.hypot(y).max(1e-9)
    }
}

/// The plane through the ground returns of the lowest row that has
/// returns, by a deterministic RANSAC: planes through three of its returns
/// a third of the turn apart, at `CANDIDATES` rotations; the one with the
/// most returns within `PLANE_BAND_M` wins and is refined by least squares
/// on those. Most of a lowest beam's returns are road, and the rest (a
/// wall's or a car's foot) lie off any plane through road. None if the
/// image has no return, or its lowest row's returns span no plane.
fn lowest_ground_plane(image: &RangeImage, point: &impl Fn(usize, usize) -> Option<[f64; 3]>) -> Option<Plane> {
    const CANDIDATES: usize = 60;
    let points: Vec<[f64; 3]> = (0..image.rows)
        .rev()
        .map(|r| (0..image.columns).filter_map(|c| point(r, c)).collect::<Vec<_>>())
        .find(|p| !p.is_empty())?;
    let n = points.len();
    let inliers = |plane: Plane| points.iter().filter(move |p| (p[2] - plane.at(p[0], p[1])).abs() <= PLANE_BAND_M);
    let best = (0..CANDIDATES)
        .map(|k| k * n / (3 * CANDIDATES))
        .filter_map(|i| fit_plane([&points[i], &points[(i + n / 3) % n], &points[(i + 2 * n / 3) % n]].into_iter()))
        .max_by_key(|&plane| inliers(plane).count())?;
    fit_plane(inliers(best)).or(Some(best))
}

/// Least-squares z = a + b x + c y; None if the points do not span a plane.
fn fit_plane<'a>(points: impl Iterator<Item = &'a [f64; 3]>) -> Option<Plane> {
    let (mut normal, mut rhs) = (Matrix3::zeros(), Vector3::zeros());
    for p in points {
        let row = Vector3::new(1.0, p[0], p[1]);
        normal += row * row.transpose();
        rhs += row * p[2];
    }
    let solution = normal.cholesky()?.solve(&rhs);
    solution.iter().all(|v| v.is_finite()).then(|| Plane([solution[0], solution[1], solution[2]]))
}

/// The point (sensor frame, m) of pixel (`r`, `c`)'s return, if it has one.
fn return_point(image: &RangeImage, directions: &PixelDirections, r: usize, c: usize) -> Option<[f64; 3]> {
    let range = image.range[r * image.columns + c] as f64;
    (range > 0.0).then(|| directions.point(r, c, range))
}
