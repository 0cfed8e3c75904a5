//! The lateral offsets an agent may be told to hold.

use anyhow::{bail, Result};
use sim::Scene;

/// Refuses a lateral offset `d` (m) at which the ego would not fit on the
/// carriageway of `scene` (`--offsets` of `dataset` and `study`).
pub fn check_lateral_offset(scene: &Scene, d: f64) -> Result<()> {
    let half = scene.road.width / 2.0 - sim::VehicleParams::default().width / 2.0;
    if !d.is_finite() || d.abs() >= half {
        bail!(
            "--offsets: {d} m puts the ego off the road of {} ({}: carriageway half-width {:.2} m less half the car)",
            scene.name,
            scene.file.display(),
            half
        );
    }
    Ok(())
}
