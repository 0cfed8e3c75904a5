//! A lidar beam is not a ray: what one firing reports when its footprint
//! meets one surface, two (a silhouette), or a surface too dark, too
//! oblique or too far to be seen.
//!
//! The footprint (`LidarConfig::beam_divergence` wide along the scan) is cast
//! as two half-beams, each carrying half the pulse's energy, aimed at the
//! centres of its two halves. Each half that meets a surface makes an echo
//! whose power follows the lidar equation for a Lambertian target,
//! P = share x reflectivity x cos(incidence) / range^2. The two echoes are
//! then reported the way a single-return sensor does (VLP-16 default mode,
//! "strongest"): closer together than the pulse separates (`MERGE_SEPARATION`)
//! they are one echo at the power-weighted mean range (a *mixed pixel*,
//! between foreground and background); farther apart, the stronger is
//! reported. The reported echo is detected with a probability that falls
//! with its power: thin far poles (half a footprint), dark asphalt at grazing
//! incidence and distant targets drop out first.

use crate::shapes::Class;

/// Reflectivity at which `LidarConfig::detection_range` is quoted.
pub const REFERENCE_REFLECTIVITY: f32 = 0.1;
/// Exponent k of the detection curve p = 1 / (1 + (R_eq / R_50)^k): the
/// detection rate falls from 90% to 10% between 0.76 and 1.32 R_50.
pub const DETECTION_SHARPNESS: i32 = 8;
/// Echoes closer than this along the beam merge into one (m): the VLS-128
/// manual's smallest separation at which two returns are told apart.
pub const MERGE_SEPARATION: f32 = 1.0;

/// Diffuse reflectivity of each class at the VLP-16's 905 nm, and the mean
/// cosine of incidence for foliage (leaves of every orientation: 1/2).
/// Typical values from spectral libraries (ECOSTRESS, USGS splib07):
/// asphalt 0.08-0.15, concrete 0.25-0.4, bark 0.3-0.4, green leaves
/// 0.45-0.55 (the near-infrared plateau); painted metal and car paint vary
/// widely and take the middle, 0.3 (traffic, parked cars, fences and
/// railings, bins and bollards); retro-reflective sign sheeting is
/// brighter than any diffuse surface, here 0.8.
pub fn reflectivity(class: Class) -> f32 {
    match class {
        Class::None => 0.0,
        Class::Ground => 0.1,
        Class::Trunk => 0.35,
        Class::Canopy | Class::Hedge => 0.45 * 0.5,
        Class::Sign => 0.8,
        Class::Sidewalk
        | Class::Pole
        | Class::Wall
        | Class::Building
        | Class::Platform
        | Class::Vehicle
        | Class::ParkedCar
        | Class::Fence
        | Class::Furniture => 0.3,
    }
}

/// What one half-beam brought back.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Echo {
    /// Range along the beam (m).
    pub range: f32,
    /// What it hit.
    pub class: Class,
    /// Received power, in units of a reference target filling the beam at 1 m.
    pub power: f32,
}

impl Echo {
    /// The echo of a share of the beam's energy from a surface at `range`
    /// met at `cos_incidence` (1 for foliage, whose orientation is in its
    /// reflectivity).
    pub fn new(range: f32, class: Class, cos_incidence: f32, share: f32) -> Echo {
        let power = share * reflectivity(class) * cos_incidence.abs() / (REFERENCE_REFLECTIVITY * range * range);
        Echo { range, class, power }
    }
}

/// What the sensor reports from the echoes of a beam's halves: one merged
/// echo (a mixed pixel) when they are closer than `MERGE_SEPARATION`, else
/// the stronger.
pub fn report(a: Option<Echo>, b: Option<Echo>) -> Option<Echo> {
    match (a, b) {
        (Some(a), Some(b)) if (a.range - b.range).abs() < MERGE_SEPARATION => {
            let power = a.power + b.power;
            Some(Echo {
                range: (a.power * a.range + b.power * b.range) / power,
                class: if a.power >= b.power { a.class } else { b.class },
                power,
            })
        }
        (Some(a), Some(b)) => Some(if a.power >= b.power { a } else { b }),
        (a, b) => a.or(b),
    }
}

/// Probability that an echo of this power is detected, for a sensor that
/// sees the reference target half the time at `detection_range` (m): the
/// echo's equivalent range R_eq = 1 / sqrt(power) (the reference target's
/// range with the same power) on the curve 1 / (1 + (R_eq / R_50)^k).
pub fn detection_probability(power: f32, detection_range: f64) -> f64 {
    if detection_range.is_infinite() {
        return 1.0;
    }
    if power <= 0.0 {
        return 0.0;
    }
    // (R_eq / R_50)^k = (R_50^2 power)^(-k/2).
    let x = (detection_range * detection_range * power as f64).powi(-DETECTION_SHARPNESS / 2);
    1.0 / (1.0 + x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_target_is_seen_half_the_time_at_the_detection_range() {
        let at = |range: f32| detection_probability(Echo::new(range, Class::Ground, 1.0, 1.0).power, 100.0);
        assert!((at(100.0) - 0.5).abs() < 1e-6);
        // Monotone in range: near certain close by, rare far out.
        let p: Vec<f64> = (1..=30).map(|k| at(k as f32 * 5.0)).collect();
        assert!(p.windows(2).all(|w| w[1] < w[0]), "{p:?}");
        assert!(p[0] > 0.999 && p[29] < 0.05, "{} {}", p[0], p[29]);
        assert_eq!(detection_probability(1e-9, f64::INFINITY), 1.0);
    }

    #[test]
    fn grazing_asphalt_drops_out_before_a_wall_at_the_same_range() {
        // The ground 25 m out from 1.75 m up is met 86 degrees off its normal.
        let cos = (1.75f32 / 25.0).atan().sin();
        let ground = detection_probability(Echo::new(25.0, Class::Ground, cos, 1.0).power, 100.0);
        let wall = detection_probability(Echo::new(25.0, Class::Wall, 1.0, 1.0).power, 100.0);
        assert!(ground < 0.7 && wall > 0.999, "ground {ground}, wall {wall}");
        // Half a footprint on a pole is half the power: seen less far.
        let half = detection_probability(Echo::new(90.0, Class::Pole, 1.0, 0.5).power, 100.0);
        let full = detection_probability(Echo::new(90.0, Class::Pole, 1.0, 1.0).power, 100.0);
        assert!(half < full);
    }

    #[test]
    fn close_echoes_mix_far_ones_give_the_stronger() {
        let near = Echo::new(10.0, Class::Pole, 1.0, 0.5);
        let behind = Echo::new(10.6, Class::Wall, 1.0, 0.5);
        let mixed = report(Some(near), Some(behind)).unwrap();
        // Between the two, nearer the stronger (the nearer, here).
        assert!(mixed.range > 10.0 && mixed.range < 10.3, "{}", mixed.range);
        assert_eq!(mixed.class, Class::Pole);
        assert!((mixed.power - near.power - behind.power).abs() < 1e-9);
        let far = Echo::new(30.0, Class::Wall, 1.0, 0.5);
        assert_eq!(report(Some(far), Some(near)), Some(near));
        assert_eq!(report(None, Some(far)), Some(far));
        assert_eq!(report(None, None), None);
    }
}
