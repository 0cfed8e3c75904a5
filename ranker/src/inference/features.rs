//! From the explanation map to the planner's y_feat. The reference code's
//! way (`SelectionConfig::reference`): traffic pixels masked (dilated), the
//! half of the image (left or right) with more activation kept, pixels with
//! no return dropped, the top-K pixels re-projected to 3D. drbench's
//! default also drops pixels near the road surface by their height above
//! the local ground (`ground.rs`), keeps only the forward sector that the
//! drift label looks at, and changes side only past a hysteresis margin.

use sim::Class;

/// How the map becomes features.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SelectionConfig {
    /// Pixels kept (the reference code: 50).
    pub top_k: usize,
    /// Dilation of the traffic mask, rows x columns (the reference: 3 x 7).
    pub traffic_dilation: [usize; 2],
    /// Pixels lower than this above the local ground (m) are not features:
    /// road, curbs (0.15 m) and sidewalks give a lateral target nothing to
    /// steer by. None keeps them (the reference code).
    pub min_height_m: Option<f64>,
    /// Only pixels within this azimuth of straight ahead (deg) count, in the
    /// side sums too: the label is the drift over the stretch ahead. 180
    /// keeps the whole turn (the reference code).
    pub forward_half_angle_deg: f64,
    /// The side last chosen is kept until the other side's sum exceeds its
    /// own by this factor, so that near-equal sides do not swap the target
    /// from frame to frame. 1 swaps at every crossing (the reference code).
    pub side_hysteresis: f64,
}

impl Default for SelectionConfig {
    /// drbench's: 0.3 m, the forward half (+-90 deg), a 25% margin.
    fn default() -> Self {
        Self { min_height_m: Some(0.3), forward_half_angle_deg: 90.0, side_hysteresis: 1.25, ..Self::reference() }
    }
}

impl SelectionConfig {
    /// The reference code's selection (REFERENCE.md).
    pub fn reference() -> Self {
        Self {
            top_k: 50,
            traffic_dilation: [3, 7],
            min_height_m: None,
            forward_half_angle_deg: 180.0,
            side_hysteresis: 1.0,
        }
    }

    /// Whether column `c` of `columns` (column c looks at azimuth
    /// 180 - 360 (c + 0.5) / columns deg) lies in the forward sector.
    fn forward(&self, c: usize, columns: usize) -> bool {
        let azimuth = 180.0 - 360.0 * (c as f64 + 0.5) / columns as f64;
        azimuth.abs() <= self.forward_half_angle_deg
    }
}

/// The pixels chosen on one image.
#[derive(Clone, Debug, PartialEq)]
pub struct Selection {
    /// The left half (columns 0..w/2) won.
    pub left: bool,
    /// Pixel indices (row-major), strongest first.
    pub pixels: Vec<usize>,
    /// Every pixel of the chosen side that could have been chosen (a return,
    /// no traffic, high enough, in the sector), in index order.
    pub candidates: Vec<usize>,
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

/// The traffic mask of the simulator's classes: the pixels that see a
/// `Class::Vehicle` (what `ours` masks, as the paper's code).
pub fn vehicle_pixels(classes: &[Class]) -> Vec<bool> {
    classes.iter().map(|c| *c == Class::Vehicle).collect()
}

/// What is known of each pixel of an image besides its map value.
#[derive(Clone, Copy, Debug)]
pub struct PixelFacts<'a> {
    /// Columns of the image.
    pub columns: usize,
    /// The class each pixel sees (`Class::None` where there is no return;
    /// only that is used).
    pub classes: &'a [Class],
    /// The pixels on moving traffic, to be masked (`TrafficMask`).
    pub traffic: &'a [bool],
    /// Height above the local ground (m; `ground::heights_above_ground`).
    pub heights: &'a [f32],
}

/// Chooses the feature pixels of a map; `previous_left` is the side chosen
/// last frame, if any (for the hysteresis).
pub fn select(map: &[f32], facts: PixelFacts, config: &SelectionConfig, previous_left: Option<bool>) -> Selection {
    let PixelFacts { columns, classes, heights, traffic } = facts;
    let rows = map.len() / columns;
    let blocked = dilate(traffic, rows, columns, config.traffic_dilation);
    // An unknown (NaN) height is low: no point to judge.
    let low = |i: usize| config.min_height_m.is_some_and(|h| heights[i].is_nan() || (heights[i] as f64) < h);
    let forward: Vec<bool> = (0..columns).map(|c| config.forward(c, columns)).collect();
    // Pixels with no return count in the side sums, as in the reference
    // code (unless the height filter drops them), but are never chosen:
    // they have no point.
    let counted = |i: usize| !blocked[i] && !low(i) && forward[i % columns];
    let masked: Vec<f32> = (0..map.len()).map(|i| if counted(i) { map[i] } else { 0.0 }).collect();
    let half = columns / 2;
    let (mut left_sum, mut right_sum) = (0.0, 0.0);
    for (i, v) in masked.iter().enumerate() {
        if i % columns < half {
            left_sum += *v as f64
        } else {
            right_sum += *v as f64
        }
    }
    let left = match previous_left {
        Some(true) => right_sum <= config.side_hysteresis * left_sum,
        Some(false) => left_sum > config.side_hysteresis * right_sum,
        None => left_sum >= right_sum,
    };
    let candidates: Vec<usize> = (0..masked.len())
        .filter(|&i| ((i % columns < half) == left) && classes[i] != Class::None && counted(i))
        .collect();
    let mut pixels: Vec<usize> = candidates.iter().copied().filter(|&i| masked[i] > 0.0).collect();
    // Strongest first; ties by index, so the choice never depends on
    // sorting. The order is total, so the top K are one set: found first,
    // then only they are sorted.
    let stronger = |a: &usize, b: &usize| masked[*b].total_cmp(&masked[*a]).then(a.cmp(b));
    if pixels.len() > config.top_k {
        pixels.select_nth_unstable_by(config.top_k, stronger);
        pixels.truncate(config.top_k);
    }
    pixels.sort_by(stronger);
    Selection { left, pixels, candidates, left_sum, right_sum }
}
