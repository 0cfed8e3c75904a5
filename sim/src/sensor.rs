//! The VLP-16's physical parameters and the geometry of its organised
//! sweep (which ring looks where, which column fires when). Plain data: the
//! scene schema and the ray caster both read it.

use std::f64::consts::PI;

use serde::Serialize;

/// The sensor's physical parameters. Defaults follow the VLP-16 datasheet;
/// they are the same for every scene and agent unless a scene overrides them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LidarConfig {
    /// Beams: 16.
    pub rings: usize,
    /// Firings per revolution: 1800 (0.2 deg apart).
    pub columns: usize,
    /// Elevation of the top and bottom beams (deg).
    pub fov_up_deg: f64,
    /// Elevation of the bottom beam (deg).
    pub fov_down_deg: f64,
    /// Sweep period (s): 10 Hz.
    pub period: f64,
    /// Returns beyond this range are not reported (m).
    pub max_range: f64,
    /// Returns closer than this are not reported (the sensor's own blind zone).
    pub min_range: f64,
    /// Gaussian range noise (m). The datasheet's "+-3 cm typical accuracy",
    /// read as a 2-sigma bound: sigma = 1.5 cm.
    pub range_noise_sigma: f64,
    /// Probability that a return is lost (dark or specular surfaces, ...).
    pub dropout_probability: f64,
    /// Horizontal (along the scan) full-angle beam divergence (rad); 0 makes
    /// each beam a ray. The footprint is cast as two half-beams (`beam.rs`).
    pub beam_divergence: f64,
    /// Range at which a reference target (10% Lambertian reflectivity,
    /// normal incidence, filling the beam) is detected half the time (m);
    /// infinite detects every surface the beam meets (`beam.rs`).
    pub detection_range: f64,
    /// Sensor height above the ground, on the ego's rear axle (m).
    pub mount_height: f64,
}

impl Default for LidarConfig {
    fn default() -> Self {
        Self {
            rings: 16,
            columns: 1800,
            fov_up_deg: 15.0,
            fov_down_deg: -15.0,
            period: 0.1,
            max_range: 100.0,
            min_range: 1.0,
            range_noise_sigma: 0.015,
            dropout_probability: 0.01,
            beam_divergence: 3.0e-3,
            detection_range: 100.0,
            mount_height: 1.75,
        }
    }
}

impl LidarConfig {
    /// Elevation of ring `r` (rad); ring 0 is the top beam.
    pub fn elevation(&self, ring: usize) -> f64 {
        let step = (self.fov_up_deg - self.fov_down_deg) / (self.rings - 1) as f64;
        (self.fov_up_deg - step * ring as f64).to_radians()
    }

    /// Azimuth atan2(y, x) of column `c`'s centre in the sensor frame (rad):
    /// column 0 looks backwards from the left, 900 straight ahead, and
    /// columns 0..899 cover the left half (docs/DESIGN.md's range-image layout).
    pub fn azimuth(&self, column: usize) -> f64 {
        PI * (1.0 - (2 * column + 1) as f64 / self.columns as f64)
    }

    /// The column that sees azimuth `az` (rad), clamped to the image:
    /// c = floor(0.5 (phi / pi + 1) w) with phi = -az.
    pub fn column_of(&self, az: f64) -> usize {
        let c = (0.5 * (-az / PI + 1.0) * self.columns as f64).floor();
        c.clamp(0.0, (self.columns - 1) as f64) as usize
    }

    /// Firing time of column `c` after the sweep's start (s). The head spins
    /// clockwise seen from above, so column order is firing order.
    pub fn column_time(&self, column: usize) -> f64 {
        self.period * column as f64 / self.columns as f64
    }

    /// The sensor as an ideal ray caster: no noise, no dropouts, rays
    /// instead of beams, every surface detected. For geometric tests and
    /// studies.
    pub fn ideal(self) -> Self {
        Self {
            range_noise_sigma: 0.0,
            dropout_probability: 0.0,
            beam_divergence: 0.0,
            detection_range: f64::INFINITY,
            ..self
        }
    }

    /// Rays per sweep (rings x columns).
    pub fn rays(&self) -> usize {
        self.rings * self.columns
    }
}
