//! From the GradCAM map to the planner's y_feat, as the reference code
//! does: traffic pixels masked (dilated), the half of the image (left or
//! right) with more activation kept, pixels with no return dropped, the
//! top-K pixels re-projected to 3D.

use sim::Class;

/// How the map becomes features.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SelectionConfig {
    /// Pixels kept (the reference code: 50).
    pub top_k: usize,
    /// Dilation of the traffic mask, rows x columns (the reference: 3 x 7).
    pub traffic_dilation: [usize; 2],
}

impl Default for SelectionConfig {
    fn default() -> Self {
        Self { top_k: 50, traffic_dilation: [3, 7] }
    }
}

/// The pixels chosen on one image.
#[derive(Clone, Debug, PartialEq)]
pub struct Selection {
    /// The left half (columns 0..w/2) won.
    pub left: bool,
    /// Pixel indices (row-major), strongest first.
    pub pixels: Vec<usize>,
    /// Sum of the masked activation on the left half.
    pub left_sum: f64,
    /// Sum of the masked activation on the right half.
    pub right_sum: f64,
}

/// A mask grown by a (2 dr + 1) x (2 dc + 1) box; columns wrap (full turn).
pub fn dilate(mask: &[bool], rows: usize, columns: usize, size: [usize; 2]) -> Vec<bool> {
    let (dr, dc) = (size[0] / 2, size[1] / 2);
    // Separable: along the width (wrapping), then along the height.
    let mut wide = vec![false; mask.len()];
    for r in 0..rows {
        for c in 0..columns {
            if mask[r * columns + c] {
                for k in 0..=2 * dc {
                    wide[r * columns + (c + columns + k - dc) % columns] = true;
                }
            }
        }
    }
    let mut out = vec![false; mask.len()];
    for r in 0..rows {
        for c in 0..columns {
            if wide[r * columns + c] {
                for rr in r.saturating_sub(dr)..(r + dr + 1).min(rows) {
                    out[rr * columns + c] = true;
                }
            }
        }
    }
    out
}

/// Chooses the feature pixels of a `rows` x `columns` map from the class
/// each pixel sees: `Class::None` where there is no return, `Class::Vehicle`
/// on moving traffic.
pub fn select(map: &[f32], classes: &[Class], rows: usize, columns: usize, config: &SelectionConfig) -> Selection {
    let traffic: Vec<bool> = classes.iter().map(|c| *c == Class::Vehicle).collect();
    let blocked = dilate(&traffic, rows, columns, config.traffic_dilation);
    let masked: Vec<f32> = (0..map.len()).map(|i| if blocked[i] { 0.0 } else { map[i] }).collect();
    let half = columns / 2;
    let (mut left_sum, mut right_sum) = (0.0, 0.0);
    for (i, v) in masked.iter().enumerate() {
        if i % columns < half {
            left_sum += *v as f64
        } else {
            right_sum += *v as f64
        }
    }
    let left = left_sum >= right_sum;
    let mut pixels: Vec<usize> = (0..masked.len())
        .filter(|&i| ((i % columns < half) == left) && classes[i] != Class::None && masked[i] > 0.0)
        .collect();
    // Strongest first; ties by index, so the choice never depends on sorting.
    pixels.sort_by(|&a, &b| masked[b].total_cmp(&masked[a]).then(a.cmp(&b)));
    pixels.truncate(config.top_k);
    Selection { left, pixels, left_sum, right_sum }
}
