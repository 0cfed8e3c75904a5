//! The input: one organised sweep, rings of points in firing order, each with
//! its time within the sweep. Points the sensor marks as no-return are left
//! out of their ring.

use nalgebra::Vector3;

/// One lidar return as a driver gives it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepPoint {
    /// In the sensor frame at the point's firing time (m).
    pub p: Vector3<f64>,
    /// Fraction of the sweep elapsed when the point was fired, in [0, 1].
    pub time: f64,
    /// Column in the organised sweep, for callers that map features back.
    pub column: u32,
}

/// One revolution of a multi-beam lidar, organised by ring.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sweep {
    /// One entry per ring (beam), top beam first, points in firing order.
    pub rings: Vec<Vec<SweepPoint>>,
}

impl Sweep {
    /// Builds a sweep from an organised `rings x columns` grid; `point`
    /// gives the point and its sweep-time fraction, or `None` for no return.
    pub fn from_organised(
        rings: usize,
        columns: usize,
        mut point: impl FnMut(usize, usize) -> Option<([f64; 3], f64)>,
    ) -> Sweep {
        let rings = (0..rings)
            .map(|r| {
                (0..columns)
                    .filter_map(|c| {
                        point(r, c).map(|(p, time)| SweepPoint { p: Vector3::from(p), time, column: c as u32 })
                    })
                    .collect()
            })
            .collect();
        Sweep { rings }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.rings.iter().map(Vec::len).sum()
    }

    /// Whether there are no points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
