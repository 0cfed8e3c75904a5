//! Rigid motions: constant-velocity interpolation and the small-angle
//! updates of the solver. Poses are `Isometry3<f64>`.

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3, Vector6};

/// A rigid transform in 3D (m, rad).
pub type Pose = Isometry3<f64>;

/// The SE(3) left Jacobian V(w): t = V(w) rho for the twist (w, rho).
fn left_jacobian(w: &Vector3<f64>) -> Matrix3<f64> {
    let theta = w.norm();
    let k = w.cross_matrix();
    if theta < 1e-9 {
        return Matrix3::identity() + 0.5 * k;
    }
    let t2 = theta * theta;
    Matrix3::identity() + (1.0 - theta.cos()) / t2 * k + (theta - theta.sin()) / (t2 * theta) * k * k
}

/// A motion's logarithm (rotation vector w, translation part rho), to take
/// fractions of it.
#[derive(Clone, Copy, Debug)]
pub struct Twist {
    w: Vector3<f64>,
    rho: Vector3<f64>,
}

impl Twist {
    /// The twist whose exponential is `t`.
    pub fn of(t: &Pose) -> Twist {
        let w = t.rotation.scaled_axis();
        let rho = left_jacobian(&w).try_inverse().unwrap_or_else(Matrix3::identity) * t.translation.vector;
        Twist { w, rho }
    }

    /// `exp(s log T)`: the pose after the fraction `s` of the motion at
    /// constant (screw) velocity.
    pub fn scaled(&self, s: f64) -> Pose {
        let ws = self.w * s;
        Isometry3::from_parts(
            Translation3::from(left_jacobian(&ws) * (self.rho * s)),
            UnitQuaternion::from_scaled_axis(ws),
        )
    }
}

/// Applies a solver step `delta = (rotation vector, translation)` on the left
/// of the rotation and added to the translation.
pub fn apply_delta(t: &Pose, delta: &Vector6<f64>) -> Pose {
    let w = Vector3::new(delta[0], delta[1], delta[2]);
    let v = Vector3::new(delta[3], delta[4], delta[5]);
    let mut rot = UnitQuaternion::from_scaled_axis(w) * t.rotation;
    rot.renormalize_fast();
    Isometry3::from_parts(Translation3::from(t.translation.vector + v), rot)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_a_motion_twice_is_the_motion() {
        let t = Isometry3::new(Vector3::new(1.0, 0.2, 0.0), Vector3::new(0.0, 0.0, 0.3));
        let h = Twist::of(&t).scaled(0.5);
        let r = (h * h).rotation.angle_to(&t.rotation);
        assert!(r < 1e-12);
        assert!(((h * h).translation.vector - t.translation.vector).norm() < 1e-12);
        assert!((Twist::of(&t).scaled(1.0).translation.vector - t.translation.vector).norm() < 1e-12);
    }
}
