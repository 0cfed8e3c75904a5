//! The road's centreline (straight pieces and arcs) and its Frenet frame:
//! s = arc length along the centreline, d = signed lateral offset, left
//! positive. (s, d) <-> (x, y) both ways. Its vertical profile (grades)
//! is `profile.rs`.

use std::f64::consts::PI;

use crate::profile::Profile;

/// One piece of centreline, in the order driven.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Piece {
    /// A straight piece.
    Straight {
        /// Length (m).
        length: f64,
    },
    /// Constant curvature; `curvature > 0` turns left. Length in metres.
    Arc {
        /// Signed curvature (1/m).
        curvature: f64,
        /// Arc length (m).
        length: f64,
    },
}

impl Piece {
    /// Length along the centreline (m).
    pub fn length(&self) -> f64 {
        match *self {
            Piece::Straight { length } | Piece::Arc { length, .. } => length,
        }
    }
    /// Signed curvature (1/m); 0 on a straight.
    pub fn curvature(&self) -> f64 {
        match *self {
            Piece::Straight { .. } => 0.0,
            Piece::Arc { curvature, .. } => curvature,
        }
    }
}

/// A point on the centreline: position, heading (rad) and curvature (1/m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CenterPoint {
    /// Position (m).
    pub x: f64,
    /// Position (m).
    pub y: f64,
    /// Heading (rad, from +x).
    pub heading: f64,
    /// Signed curvature (1/m).
    pub curvature: f64,
}

/// Cross-section and centreline of a road, starting at the origin heading +x.
#[derive(Clone, Debug)]
pub struct Road {
    pieces: Vec<Piece>,
    /// s at the start of each piece, and the pose there.
    starts: Vec<(f64, CenterPoint)>,
    length: f64,
    /// Carriageway width between the curbs (m).
    pub width: f64,
    /// Lanes across the carriageway; lane 0 is the rightmost.
    pub lanes: u32,
    /// Height of the curbs above the carriageway (m).
    pub curb_height: f64,
    /// Width of the raised sidewalk beyond each curb (m).
    pub sidewalk_width: f64,
    /// Heights of the centreline along s.
    profile: Profile,
}

fn left_normal(heading: f64) -> (f64, f64) {
    (-heading.sin(), heading.cos())
}

/// Wraps an angle into (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    let mut a = a % (2.0 * PI);
    if a > PI {
        a -= 2.0 * PI;
    } else if a <= -PI {
        a += 2.0 * PI;
    }
    a
}

/// Centreline pose at `sl` metres into `piece`, which starts at `p0`.
fn advance(p0: &CenterPoint, piece: &Piece, sl: f64) -> CenterPoint {
    let k = piece.curvature();
    let (nx, ny) = left_normal(p0.heading);
    if k.abs() < 1e-12 {
        CenterPoint {
            x: p0.x + sl * p0.heading.cos(),
            y: p0.y + sl * p0.heading.sin(),
            heading: p0.heading,
            curvature: 0.0,
        }
    } else {
        let (cx, cy) = (p0.x + nx / k, p0.y + ny / k);
        let heading = p0.heading + k * sl;
        let (mx, my) = left_normal(heading);
        CenterPoint { x: cx - mx / k, y: cy - my / k, heading, curvature: k }
    }
}

impl Road {
    /// A road of `pieces` with this cross-section (widths and heights in m).
    pub fn new(pieces: Vec<Piece>, width: f64, lanes: u32, curb_height: f64, sidewalk_width: f64) -> Self {
        let mut starts = Vec::with_capacity(pieces.len());
        let mut p = CenterPoint { x: 0.0, y: 0.0, heading: 0.0, curvature: 0.0 };
        let mut s = 0.0;
        for piece in &pieces {
            starts.push((s, CenterPoint { curvature: piece.curvature(), ..p }));
            p = advance(&p, piece, piece.length());
            s += piece.length();
        }
        Self { pieces, starts, length: s, width, lanes, curb_height, sidewalk_width, profile: Profile::default() }
    }

    /// The road with a grade (dh/ds) per piece, in the pieces' order.
    pub fn with_grades(mut self, grades: &[f64]) -> Self {
        let pieces: Vec<(f64, f64)> = self.pieces.iter().zip(grades).map(|(p, &g)| (p.length(), g)).collect();
        self.profile = Profile::new(&pieces);
        self
    }

    /// Height of the centreline at s above the road's start (m): its
    /// vertical profile; the crown and roughness come on top (`Ground`).
    pub fn height(&self, s: f64) -> f64 {
        self.profile.height(s)
    }

    /// The road's vertical profile.
    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// Length of the centreline (m).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Lateral offset of lane `i`'s centre; lane 0 is the rightmost.
    pub fn lane_center(&self, lane: u32) -> f64 {
        -self.width / 2.0 + (lane as f64 + 0.5) * self.width / self.lanes as f64
    }

    /// Lateral offsets (m) of a lane's right and left edges.
    pub fn lane_bounds(&self, lane: u32) -> (f64, f64) {
        let w = self.width / self.lanes.max(1) as f64;
        let lo = -self.width / 2.0 + lane as f64 * w;
        (lo, lo + w)
    }

    /// The lane a lateral offset lies in (clamped to the carriageway).
    pub fn lane_of(&self, d: f64) -> u32 {
        let w = self.width / self.lanes.max(1) as f64;
        ((d + self.width / 2.0) / w).floor().clamp(0.0, self.lanes.saturating_sub(1) as f64) as u32
    }

    fn piece_index(&self, s: f64) -> usize {
        match self.starts.binary_search_by(|(s0, _)| s0.total_cmp(&s)) {
            Ok(i) => i,
            Err(0) => 0,
            Err(i) => i - 1,
        }
    }

    /// Centreline pose at arc length `s`; beyond either end the end pieces
    /// are extended (straight continuation or the same arc).
    pub fn center(&self, s: f64) -> CenterPoint {
        let i = self.piece_index(s);
        let (s0, p0) = &self.starts[i];
        advance(p0, &self.pieces[i], s - s0)
    }

    /// Frenet -> world.
    pub fn to_xy(&self, s: f64, d: f64) -> (f64, f64) {
        let c = self.center(s);
        let (nx, ny) = left_normal(c.heading);
        (c.x + d * nx, c.y + d * ny)
    }

    /// World -> Frenet: the nearest centreline point over all pieces.
    pub fn to_frenet(&self, x: f64, y: f64) -> (f64, f64) {
        let mut best = (f64::INFINITY, 0.0, 0.0);
        let last = self.pieces.len() - 1;
        for (i, piece) in self.pieces.iter().enumerate() {
            let (s0, p0) = &self.starts[i];
            // The first and last pieces extend beyond the road's ends.
            let lo = if i == 0 { f64::NEG_INFINITY } else { 0.0 };
            let hi = if i == last { f64::INFINITY } else { piece.length() };
            let sl = match *piece {
                Piece::Straight { .. } => ((x - p0.x) * p0.heading.cos() + (y - p0.y) * p0.heading.sin()).clamp(lo, hi),
                Piece::Arc { curvature: k, length } => {
                    let (nx, ny) = left_normal(p0.heading);
                    let (wx, wy) = (x - (p0.x + nx / k), y - (p0.y + ny / k));
                    // Heading whose radius vector points at (x, y).
                    let theta = if k > 0.0 { wx.atan2(-wy) } else { (-wx).atan2(wy) };
                    let dtheta = wrap_angle(theta - p0.heading - k * length / 2.0) + k * length / 2.0;
                    (dtheta / k).clamp(lo, hi)
                }
            };
            let c = advance(p0, piece, sl);
            let (nx, ny) = left_normal(c.heading);
            let (ex, ey) = (x - c.x, y - c.y);
            let d = ex * nx + ey * ny;
            let along = ex * c.heading.cos() + ey * c.heading.sin();
            let dist2 = d * d + along * along;
            if dist2 < best.0 - 1e-12 {
                best = (dist2, s0 + sl, d);
            }
        }
        (best.1, best.2)
    }

    /// Samples (s, centre pose) every `step` metres over [s0, s1], ends included.
    pub fn sample(&self, s0: f64, s1: f64, step: f64) -> Vec<(f64, CenterPoint)> {
        let n = ((s1 - s0) / step).ceil().max(1.0) as usize;
        (0..=n)
            .map(|i| {
                let s = s0 + (s1 - s0) * i as f64 / n as f64;
                (s, self.center(s))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curvy() -> Road {
        Road::new(
            vec![
                Piece::Straight { length: 30.0 },
                Piece::Arc { curvature: 1.0 / 25.0, length: 25.0 * PI / 2.0 },
                Piece::Straight { length: 20.0 },
                Piece::Arc { curvature: -1.0 / 40.0, length: 40.0 * PI / 3.0 },
                Piece::Straight { length: 30.0 },
            ],
            7.0,
            2,
            0.15,
            3.0,
        )
    }

    #[test]
    fn frenet_round_trip_on_straights_and_arcs() {
        let road = curvy();
        let mut worst: f64 = 0.0;
        let mut s = 0.0;
        while s < road.length() {
            for d in [-9.0, -3.5, 0.0, 1.2, 6.0, 9.5] {
                let (x, y) = road.to_xy(s, d);
                let (s2, d2) = road.to_frenet(x, y);
                worst = worst.max((s2 - s).abs()).max((d2 - d).abs());
            }
            s += 0.73;
        }
        assert!(worst < 1e-6, "worst round-trip error {worst}");
    }

    #[test]
    fn arc_geometry_is_a_quarter_circle() {
        let road = curvy();
        let c = road.center(30.0 + 25.0 * PI / 2.0);
        assert!((c.x - 55.0).abs() < 1e-9 && (c.y - 25.0).abs() < 1e-9, "{c:?}");
        assert!((c.heading - PI / 2.0).abs() < 1e-12);
        // Left of a left turn is the inside: d > 0 is closer to the centre.
        let (x, y) = road.to_xy(30.0 + 25.0 * PI / 4.0, 5.0);
        let r = ((x - 30.0).powi(2) + (y - 25.0).powi(2)).sqrt();
        assert!((r - 20.0).abs() < 1e-9);
    }

    #[test]
    fn lanes_are_right_to_left() {
        let road = curvy();
        assert_eq!(road.lane_center(0), -1.75);
        assert_eq!(road.lane_center(1), 1.75);
    }
}
