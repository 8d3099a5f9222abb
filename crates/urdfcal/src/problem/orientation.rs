//! The orientation residual of a 6-D measurement (a pose with `qx,qy,qz,qw`).
//!
//! With `R_m` the measured and `R_p(x)` the model's orientation of the tip link frame
//! in the measurement frame, the residual is the rotation vector
//!
//! ```text
//! e(x) = Log(R_mᵀ · R_p(x))        (radians; whitened: e / sigma_rot)
//! ```
//!
//! zero when the orientations agree. The model's rotation changes as
//! `R_p <- Exp(δθ) · R_p` for a small world rotation `δθ` (rows 3..6 of
//! [`crate::model::Kinematics::pose_jacobian`]), so
//! `R_mᵀ Exp(δθ) R_p = R_mᵀ R_p · Exp(R_pᵀ δθ)` and, with `Log(E · Exp(v)) = e +
//! Jr⁻¹(e) v` to first order,
//!
//! ```text
//! ∂e/∂x = Jr⁻¹(e) · R_pᵀ · ∂θ/∂x,
//! Jr⁻¹(φ) = I + ½[φ]× + (1/θ² − (1 + cos θ) / (2 θ sin θ)) [φ]×²,   θ = |φ|
//! ```
//!
//! (the second-order coefficient by its Taylor series `1/12 + θ²/720` near 0).

use crate::model::so3;
use nalgebra::{Matrix3, Vector3};

/// `Jr⁻¹(φ)`, the inverse of the right Jacobian of SO(3).
pub fn right_jacobian_inv(phi: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = phi.norm_squared();
    let c = if t2 < 1e-6 {
        1.0 / 12.0 + t2 / 720.0
    } else {
        let t = t2.sqrt();
        1.0 / t2 - (1.0 + t.cos()) / (2.0 * t * t.sin())
    };
    let k = so3::skew(phi);
    Matrix3::identity() + k * 0.5 + k * k * c
}

/// The residual `e = Log(R_mᵀ R_p)` and the matrix `Jr⁻¹(e) R_pᵀ` that maps a small
/// world rotation of the model's frame to the change of `e`.
pub fn rotation_residual(
    r_meas: &Matrix3<f64>,
    r_pred: &Matrix3<f64>,
) -> (Vector3<f64>, Matrix3<f64>) {
    let e = so3::log(&(r_meas.transpose() * r_pred));
    (e, right_jacobian_inv(&e) * r_pred.transpose())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_right_jacobian_inverts_the_right_jacobian() {
        for phi in [
            Vector3::new(0.3, -0.2, 0.5),
            Vector3::new(1e-4, 2e-4, -1e-4),
            Vector3::new(2.0, 1.0, -0.5),
        ] {
            let p = right_jacobian_inv(&phi) * so3::right_jacobian(&phi);
            assert!((p - Matrix3::identity()).norm() < 1e-12, "{phi}: {p}");
        }
    }

    #[test]
    fn residual_jacobian_matches_finite_differences() {
        let rm = so3::exp(&Vector3::new(0.2, -0.4, 0.9));
        let rp = so3::exp(&Vector3::new(0.5, 0.1, 0.7));
        let (e, a) = rotation_residual(&rm, &rp);
        let h = 1e-6;
        for k in 0..3 {
            let d = Vector3::ith(k, h);
            let (ep, _) = rotation_residual(&rm, &(so3::exp(&d) * rp));
            let (em, _) = rotation_residual(&rm, &(so3::exp(&-d) * rp));
            let num = (ep - em) / (2.0 * h);
            assert!(
                (num - a.column(k)).norm() < 1e-8,
                "{num} vs {}",
                a.column(k)
            );
        }
        assert!((so3::exp(&e) - rm.transpose() * rp).norm() < 1e-14);
    }
}
