//! The road's vertical profile: a constant grade per piece, the grades
//! joined by vertical curves, level beyond the road's ends.
//!
//! A vertical curve changes the grade linearly with s (a parabola in
//! height, as road design lays them out) over `VERTICAL_CURVE`, centred on
//! the join and never longer than either piece it joins.

/// Length of the vertical curve between two grades (m): the order of
/// AASHTO's crest curves at urban speeds (about 20 m for a 3% change at
/// 50 km/h).
pub const VERTICAL_CURVE: f64 = 20.0;
/// Spacing of the stored heights (m).
const STEP: f64 = 0.5;
/// Integration sub-steps per stored height.
const SUBSTEPS: usize = 8;

/// Heights of the centreline above the start's, along s.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Profile {
    /// (start s, length, grade) of each piece.
    pieces: Vec<(f64, f64, f64)>,
    /// Height at s = k STEP (m); empty when the road is level.
    heights: Vec<f64>,
}

impl Profile {
    /// The profile of pieces given as (length m, grade dh/ds).
    pub fn new(pieces: &[(f64, f64)]) -> Profile {
        let mut s = 0.0;
        let pieces: Vec<(f64, f64, f64)> = pieces
            .iter()
            .map(|&(length, grade)| {
                s += length;
                (s - length, length, grade)
            })
            .collect();
        let mut profile = Profile { pieces, heights: Vec::new() };
        if profile.pieces.iter().all(|p| p.2 == 0.0) {
            return profile;
        }
        let n = (s / STEP).ceil() as usize;
        let mut heights = Vec::with_capacity(n + 1);
        let mut h = 0.0;
        heights.push(h);
        for k in 0..n {
            // Midpoint rule on the piecewise-linear grade.
            let dt = STEP / SUBSTEPS as f64;
            for j in 0..SUBSTEPS {
                h += profile.grade(k as f64 * STEP + (j as f64 + 0.5) * dt) * dt;
            }
            heights.push(h);
        }
        profile.heights = heights;
        profile
    }

    /// Whether every piece is level.
    pub fn is_level(&self) -> bool {
        self.heights.is_empty()
    }

    /// The grade dh/ds at s: the piece's own, or on a vertical curve
    /// between two; 0 beyond the road's ends.
    pub fn grade(&self, s: f64) -> f64 {
        let Some(i) = self.pieces.iter().rposition(|p| p.0 <= s) else { return 0.0 };
        let (start, length, grade) = self.pieces[i];
        if s > start + length {
            return 0.0;
        }
        // The curve into this piece, or out of it into the next.
        let ramp = |a: &(f64, f64, f64), b: &(f64, f64, f64), join: f64| {
            let half = VERTICAL_CURVE.min(a.1).min(b.1) / 2.0;
            let u = ((s - (join - half)) / (2.0 * half)).clamp(0.0, 1.0);
            a.2 + (b.2 - a.2) * u
        };
        if i > 0 && s < start + VERTICAL_CURVE / 2.0 {
            return ramp(&self.pieces[i - 1], &self.pieces[i], start);
        }
        if let Some(next) = self.pieces.get(i + 1) {
            if s > next.0 - VERTICAL_CURVE / 2.0 {
                return ramp(&self.pieces[i], next, next.0);
            }
        }
        grade
    }

    /// Height of the centreline at s above its start (m), linear between the
    /// stored heights; level beyond the ends.
    pub fn height(&self, s: f64) -> f64 {
        let Some(&last) = self.heights.last() else { return 0.0 };
        let x = s / STEP;
        if x <= 0.0 {
            return 0.0;
        }
        let k = x.floor() as usize;
        if k + 1 >= self.heights.len() {
            return last;
        }
        self.heights[k] + (self.heights[k + 1] - self.heights[k]) * (x - k as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_level_road_is_zero_everywhere() {
        let p = Profile::new(&[(100.0, 0.0), (50.0, 0.0)]);
        assert!(p.is_level());
        assert_eq!(p.height(70.0), 0.0);
        assert_eq!(p.grade(70.0), 0.0);
    }

    #[test]
    fn grades_accumulate_and_vertical_curves_join_them() {
        // 100 m at +3%, then 100 m at -2%.
        let p = Profile::new(&[(100.0, 0.03), (100.0, -0.02)]);
        assert!((p.grade(50.0) - 0.03).abs() < 1e-12);
        assert!((p.grade(150.0) + 0.02).abs() < 1e-12);
        // Halfway through the curve the grade is the mean of the two.
        assert!((p.grade(100.0) - 0.005).abs() < 1e-9);
        // Away from the curve the height is the grade times the distance.
        assert!((p.height(80.0) - 2.4).abs() < 1e-6, "{}", p.height(80.0));
        // The curve is symmetric, so it costs nothing at its far end: 3 - 2 = 1 m.
        assert!((p.height(200.0) - 1.0).abs() < 1e-6, "{}", p.height(200.0));
        // The crest's height: 2.7 m at its start, then 10 m of a parabola.
        let crest = 2.7 + 10.0 * 0.03 - 0.5 * 0.05 / 20.0 * 100.0;
        assert!((p.height(100.0) - crest).abs() < 1e-4, "{} vs {crest}", p.height(100.0));
        // Level beyond the ends.
        assert_eq!(p.height(-5.0), 0.0);
        assert_eq!(p.height(250.0), p.height(200.0));
        assert_eq!(p.grade(250.0), 0.0);
    }
}
