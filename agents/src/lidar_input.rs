//! The one boundary between the simulator's `Scan` (glam, f32) and the
//! odometry's `Sweep` (nalgebra, f64).

use odometry::Sweep;
use sim::Scan;

/// The scan as the odometry reads it: rings of returns in firing order,
/// each point in the sensor frame at its firing time with its sweep fraction.
pub fn sweep_of(scan: &Scan) -> Sweep {
    Sweep::from_organised(scan.rings, scan.columns, |r, c| {
        let i = scan.index(r, c);
        scan.has_return(i).then(|| (scan.points[i].map(f64::from), scan.column_time[c] as f64 / scan.period))
    })
}
