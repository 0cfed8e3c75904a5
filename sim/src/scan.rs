//! One organised sweep as the sensor delivers it: ranges, points in the
//! sensor frame at their firing times, each point's class, and the true
//! sensor pose per column (for evaluation and deskew studies only).

use crate::shapes::Class;
use crate::vehicle::Pose3;

/// Ground-truth sensor pose when one column fired.
pub type SensorPose = Pose3;

/// One organised sweep, row-major: index = ring * columns + column.
#[derive(Clone, Debug, PartialEq)]
pub struct Scan {
    /// Sweep number in the episode; 0 is the sweep taken standing at the start.
    pub frame: u64,
    /// Simulation time at the sweep's start (s).
    pub stamp: f64,
    /// Rows of the sweep (beams).
    pub rings: usize,
    /// Columns of the sweep (firings per revolution).
    pub columns: usize,
    /// Sweep period (s).
    pub period: f64,
    /// Elevation of the top and the bottom ring (deg), the rings equally
    /// spaced between: with `rings` and `columns`, the sweep's layout.
    pub fov_deg: [f64; 2],
    /// Measured range (m); 0 where there is no return.
    pub range: Vec<f32>,
    /// Point in the sensor frame at its column's firing time (m); zero
    /// where there is no return.
    pub points: Vec<[f32; 3]>,
    /// Semantic class of what each ray hit (`Class::None` where nothing).
    pub class: Vec<Class>,
    /// Firing time of each column after `stamp` (s).
    pub column_time: Vec<f32>,
    /// Ground-truth sensor pose at each column's firing time.
    pub column_pose: Vec<SensorPose>,
}

impl Scan {
    /// Row-major index of (ring, column).
    pub fn index(&self, ring: usize, column: usize) -> usize {
        ring * self.columns + column
    }
    /// Ring of index `i`.
    pub fn ring_of(&self, i: usize) -> usize {
        i / self.columns
    }
    /// Column of index `i`.
    pub fn column_of(&self, i: usize) -> usize {
        i % self.columns
    }
    /// Whether ray `i` returned.
    pub fn has_return(&self, i: usize) -> bool {
        self.range[i] > 0.0
    }
    /// Number of rays that returned.
    pub fn returns(&self) -> usize {
        self.range.iter().filter(|r| **r > 0.0).count()
    }
    /// A point in world coordinates, through its column's ground-truth pose.
    pub fn world_point(&self, i: usize) -> [f64; 3] {
        self.column_pose[self.column_of(i)].to_world(self.points[i].map(f64::from))
    }
}
