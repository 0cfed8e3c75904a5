//! Any point cloud to the 16 x 1800 range image of paper eq. 2 and 3, with
//! docs/DESIGN.md's layout: row 0 is the top beam (+15 deg); column
//! c = floor(0.5 (phi / pi + 1) w) with phi = -atan2(y, x), so column 900
//! looks straight ahead and columns 0..899 are the left half.

use std::f64::consts::PI;

/// The VLP-16 image: 16 rings by 1800 columns (0.2 deg).
pub const ROWS: usize = 16;
/// Columns of the range image.
pub const COLUMNS: usize = 1800;

/// A range image: metres, 0 where there is no return.
#[derive(Clone, Debug, PartialEq)]
pub struct RangeImage {
    /// Rows (beams).
    pub rows: usize,
    /// Columns.
    pub columns: usize,
    /// Elevation of the top row (deg).
    pub fov_up_deg: f64,
    /// Elevation of the bottom row (deg).
    pub fov_down_deg: f64,
    /// Range per pixel, row-major (m; 0 = no return).
    pub range: Vec<f32>,
}

impl RangeImage {
    /// The VLP-16 layout: 16 x 1800 over +15 .. -15 deg.
    pub fn vlp16() -> RangeImage {
        RangeImage {
            rows: ROWS,
            columns: COLUMNS,
            fov_up_deg: 15.0,
            fov_down_deg: -15.0,
            range: vec![0.0; ROWS * COLUMNS],
        }
    }

    /// Elevation between neighbouring rows (deg).
    pub fn row_step(&self) -> f64 {
        (self.fov_up_deg - self.fov_down_deg) / (self.rows - 1) as f64
    }

    /// The image mirrored left to right (column c -> columns - 1 - c): what
    /// the sensor sees of the world mirrored about its forward axis.
    pub fn mirrored(pixels: &[f32], columns: usize) -> Vec<f32> {
        pixels.chunks(columns).flat_map(|row| row.iter().rev().copied()).collect()
    }

    /// (row, column) of a point in the sensor frame, clamped to the image.
    pub fn pixel_of(&self, p: [f64; 3]) -> (usize, usize) {
        let [x, y, z] = p;
        let elevation = z.atan2(x.hypot(y)).to_degrees();
        let row = ((self.fov_up_deg - elevation) / self.row_step()).round().clamp(0.0, (self.rows - 1) as f64) as usize;
        let phi = -y.atan2(x);
        let col = (0.5 * (phi / PI + 1.0) * self.columns as f64).floor().clamp(0.0, (self.columns - 1) as f64) as usize;
        (row, col)
    }

    /// The point (sensor frame) a pixel's centre sees at range `r`: the
    /// inverse of `pixel_of`, to the pixel's resolution.
    pub fn point_of(&self, row: usize, column: usize, r: f64) -> [f64; 3] {
        point_at(self.elevation(row).sin_cos(), self.azimuth(column).sin_cos(), r)
    }

    /// `point_of` for many pixels: the sines and cosines of every row's
    /// elevation and every column's azimuth, computed once.
    pub fn directions(&self) -> PixelDirections {
        PixelDirections {
            columns: self.columns,
            rows: (0..self.rows).map(|r| self.elevation(r).sin_cos()).collect(),
            azimuths: (0..self.columns).map(|c| self.azimuth(c).sin_cos()).collect(),
        }
    }

    /// Elevation of a row's centre (rad).
    fn elevation(&self, row: usize) -> f64 {
        (self.fov_up_deg - row as f64 * self.row_step()).to_radians()
    }

    /// phi = -atan2(y, x) of a column's centre (rad).
    fn azimuth(&self, column: usize) -> f64 {
        ((column as f64 + 0.5) / self.columns as f64 * 2.0 - 1.0) * PI
    }

    /// Projects points (sensor frame); where several land on one pixel the
    /// nearest wins.
    pub fn project(self, points: impl IntoIterator<Item = [f64; 3]>) -> RangeImage {
        self.project_labelled(points.into_iter().map(|p| (p, ()))).0
    }

    /// The same, carrying a label per point: each pixel gets the nearest
    /// point's (default where there is none).
    pub fn project_labelled<L: Copy + Default>(
        self,
        points: impl IntoIterator<Item = ([f64; 3], L)>,
    ) -> (RangeImage, Vec<L>) {
        let geometry = RangeImage { range: Vec::new(), ..self };
        self.place_labelled(points.into_iter().map(move |(p, label)| {
            let (row, col) = geometry.pixel_of(p);
            (row * geometry.columns + col, p, label)
        }))
    }

    /// `project_labelled` for points whose pixels are known (index row x
    /// columns plus column), as an organised sweep in this image's layout
    /// has them: the same image, without a projection's trigonometry per
    /// point.
    pub fn place_labelled<L: Copy + Default>(
        mut self,
        points: impl IntoIterator<Item = (usize, [f64; 3], L)>,
    ) -> (RangeImage, Vec<L>) {
        let mut labels = vec![L::default(); self.range.len()];
        for (i, p, label) in points {
            let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() as f32;
            if !(r > 0.0 && r.is_finite()) {
                continue;
            }
            if self.range[i] == 0.0 || r < self.range[i] {
                self.range[i] = r;
                labels[i] = label;
            }
        }
        (self, labels)
    }

    /// The VLP-16 image whose `normalized(r_max)` is `input`: ranges to
    /// r_max (beyond it the input is 0, as where there is no return).
    pub fn vlp16_from_normalized(input: &[f32], r_max: f32) -> RangeImage {
        let range = input.iter().map(|&v| if v > 0.0 { (1.0 - v) * r_max } else { 0.0 }).collect();
        RangeImage { range, ..Self::vlp16() }
    }

    /// The network's input (paper eq. 3): 1 - r / r_max where there is a
    /// return (clamped at 0 beyond r_max), 0 where there is none.
    pub fn normalized(&self, r_max: f32) -> Vec<f32> {
        self.range.iter().map(|&r| if r > 0.0 { (1.0 - r / r_max).max(0.0) } else { 0.0 }).collect()
    }
}

/// The sines and cosines behind `RangeImage::point_of`, per row and column.
#[derive(Clone, Debug)]
pub struct PixelDirections {
    columns: usize,
    /// Per row: sin and cos of its elevation.
    rows: Vec<(f64, f64)>,
    /// Per column: sin and cos of phi.
    azimuths: Vec<(f64, f64)>,
}

impl PixelDirections {
    /// `RangeImage::point_of(row, column, r)`, to the bit.
    pub fn point(&self, row: usize, column: usize, r: f64) -> [f64; 3] {
        point_at(self.rows[row], self.azimuths[column], r)
    }

    /// The point of pixel `i` (row-major) at range `r`.
    pub fn point_of_pixel(&self, i: usize, r: f64) -> [f64; 3] {
        self.point(i / self.columns, i % self.columns, r)
    }
}

/// The point at range `r` along elevation e and azimuth phi, from their
/// (sin, cos).
fn point_at((sin_e, cos_e): (f64, f64), (sin_phi, cos_phi): (f64, f64), r: f64) -> [f64; 3] {
    [r * cos_e * cos_phi, -r * cos_e * sin_phi, r * sin_e]
}
