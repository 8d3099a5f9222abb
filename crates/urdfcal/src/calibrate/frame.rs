//! Are the measurements in another frame than the robot's base? A rigid registration of
//! the nominal model's predictions to the measured points answers it.
//!
//! **Registration** (weighted Kabsch, closed form; Umeyama without the scale). With the
//! nominal predictions `p_i` (the tool point at the recorded joint vector, in the
//! nominal base frame), the measured points `z_i` and weights `w_i = 1/σ_i²`, the rigid
//! transform `(R, t)` minimising `Σ w_i ‖R p_i + t − z_i‖²` is: the weighted centroids
//! `p̄`, `z̄`; `H = Σ w_i (p_i − p̄)(z_i − z̄)ᵀ = U S Vᵀ`;
//! `R = V diag(1, 1, det(V Uᵀ)) Uᵀ` (a rotation, never a reflection); `t = z̄ − R p̄`.
//! It needs at least three poses whose predictions are not collinear.
//!
//! **The rule** ([`FrameCheck::another_frame`]). Let `e₀` be the RMS of `‖p_i − z_i‖`
//! and `e₁` the RMS after the registration. The measurements are taken to be in another
//! frame when the registration removes most of the error, `e₁ ≤ REGISTERED_FRACTION · e₀`
//! ([`REGISTERED_FRACTION`] = 0.25: at least three quarters of the RMS error is a rigid
//! motion), and that error is far above the noise, `e₀ ≥ NOISE_MULTIPLE · σ√3`
//! ([`NOISE_MULTIPLE`] = 10, σ the median stated σ per axis, so `σ√3` is the RMS length
//! of the noise). Geometric errors of a URDF leave most of their effect after a rigid
//! registration (the simulated paper robot keeps 97 % of its RMS error with positions
//! wrong, 73 % with orientations wrong too); in a tracker frame 2 m and 30° away 0.7 %
//! remains, 2.7 % at 0.5 m and 0.3 rad (`tests/nonlinear/nonlinear_frame.rs`).
//!
//! The registration starts the base frame of the fit only through the decision: the
//! nonlinear fit estimates the base frame itself ([`crate::params::Group::Base`]).
//! [`base_frame_decision`] is that decision (shared by the CLI and the Python bindings).

use crate::calibrate::{CalibrateOptions, Method};
use crate::data::PoseSet;
use crate::linalg::svd;
use crate::model::{Chain, Params};
use crate::params::Group;
use nalgebra::{DMatrix, Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// At most this fraction of the RMS error may remain after the registration for the
/// measurements to count as being in another frame.
pub const REGISTERED_FRACTION: f64 = 0.25;

/// The RMS error before the registration must be at least this many times the noise's
/// RMS length `σ√3`.
pub const NOISE_MULTIPLE: f64 = 10.0;

/// What the registration of the nominal predictions to the measurements found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameCheck {
    /// RMS of `‖p_i − z_i‖` at the nominal parameters (m).
    pub rms_nominal_m: f64,
    /// RMS after the best rigid transform of the predictions (m).
    pub rms_registered_m: f64,
    /// The median stated σ per axis (m) the rule compares with.
    pub sigma_m: f64,
    /// The registration's translation (m): the base origin in the measurement frame
    /// when the nominal model has no base transform.
    pub translation_m: [f64; 3],
    /// The registration's rotation vector (axis times angle, rad).
    pub rotation_vector: [f64; 3],
    /// The rule of the module docs: the measurements look like another frame.
    pub another_frame: bool,
}

impl FrameCheck {
    /// The registration as `measurement_from_nominal_base`.
    pub fn transform(&self) -> Isometry3<f64> {
        Isometry3::new(
            Vector3::from(self.translation_m),
            Vector3::from(self.rotation_vector),
        )
    }

    /// The fraction of the RMS error the registration removed (0..1).
    pub fn removed_fraction(&self) -> f64 {
        if self.rms_nominal_m > 0.0 {
            1.0 - self.rms_registered_m / self.rms_nominal_m
        } else {
            0.0
        }
    }
}

/// The weighted rigid transform `T` minimising `Σ w_i ‖T p_i − z_i‖²` (module docs).
/// `None` with fewer than three points, non-positive total weight or collinear `p`.
pub fn register(p: &[Vector3<f64>], z: &[Vector3<f64>], w: &[f64]) -> Option<Isometry3<f64>> {
    let n = p.len();
    if n < 3 || z.len() != n || w.len() != n {
        return None;
    }
    let sw: f64 = w.iter().sum();
    if !(sw.is_finite() && sw > 0.0) {
        return None;
    }
    let pc = p.iter().zip(w).map(|(p, w)| p * *w).sum::<Vector3<f64>>() / sw;
    let zc = z.iter().zip(w).map(|(z, w)| z * *w).sum::<Vector3<f64>>() / sw;
    let mut h = Matrix3::zeros();
    for i in 0..n {
        h += w[i] * (p[i] - pc) * (z[i] - zc).transpose();
    }
    let d = svd(&DMatrix::from_iterator(3, 3, h.iter().copied()));
    let s = &d.singular_values;
    // Collinear (or coincident) predictions leave a rotation about their line free.
    if s[0].is_nan() || s[0] <= 0.0 || s[1] <= 1e-12 * s[0] {
        return None;
    }
    let u = Matrix3::from_iterator(d.u.iter().copied());
    let v = Matrix3::from_iterator(d.v.iter().copied());
    let sign = (v * u.transpose()).determinant().signum();
    let r = v * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, sign)) * u.transpose();
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    let t = zc - rot * pc;
    Some(Isometry3::from_parts(Translation3::from(t), rot))
}

/// Registers the predictions of `params` (usually the nominal ones) to the measured
/// points of `poses` (σ per pose from the file, else `sigma_m`) and applies the rule of
/// the module docs. `None` when the poses carry no positions or the registration is
/// undetermined (fewer than three poses, collinear predictions).
pub fn check_frame(
    chain: &Chain,
    params: &Params,
    poses: &PoseSet,
    sigma_m: f64,
) -> Option<FrameCheck> {
    let n = poses.len();
    if poses.measured().len() != n || n < 3 {
        return None;
    }
    let kin = chain.kinematics(params.as_slice());
    let p: Vec<Vector3<f64>> = (0..n)
        .map(|i| kin.target_position(poses.joints(i), poses.target_of(i)))
        .collect();
    let z = poses.measured();
    let sig = poses.sigmas(sigma_m);
    if sig.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
        return None;
    }
    let w: Vec<f64> = sig.iter().map(|s| 1.0 / (s * s)).collect();
    let t = register(&p, z, &w)?;
    let rms = |f: &dyn Fn(usize) -> f64| ((0..n).map(f).sum::<f64>() / n as f64).sqrt();
    let rms_nominal_m = rms(&|i| (p[i] - z[i]).norm_squared());
    let rms_registered_m =
        rms(&|i| (t * nalgebra::Point3::from(p[i]) - nalgebra::Point3::from(z[i])).norm_squared());
    let mut sorted = sig.clone();
    sorted.sort_by(f64::total_cmp);
    let sigma = sorted[n / 2];
    let another_frame = rms_registered_m <= REGISTERED_FRACTION * rms_nominal_m
        && rms_nominal_m >= NOISE_MULTIPLE * sigma * 3f64.sqrt();
    Some(FrameCheck {
        rms_nominal_m,
        rms_registered_m,
        sigma_m: sigma,
        translation_m: t.translation.vector.into(),
        rotation_vector: t.rotation.scaled_axis().into(),
        another_frame,
    })
}

/// What [`base_frame_decision`] did about measurements in another frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseFrameDecision {
    /// The method estimates the base frame already (group `base` is selected).
    AlreadyEstimated,
    /// The group `base` was added: the fit estimates the base frame (it goes into the
    /// report, not the URDF).
    Added,
    /// The parameters were given without `base`: the URDF absorbs that frame.
    NotSelected,
    /// The method cannot estimate a base frame (only `lm` and `ekf` can).
    CannotEstimate,
}

/// The decision for measurements that look like another frame (`f.another_frame`),
/// with the sentence that says why: `lm` and `ekf` estimate the base frame (group
/// [`Group::Base`] is added to `opts.nonlinear.groups` unless the parameters were
/// given, `params_given`); the other methods cannot. The sentence names the base link
/// of `chain` and the figures of `f` against the rule's [`REGISTERED_FRACTION`] and
/// [`NOISE_MULTIPLE`]; the caller words what follows it.
pub fn base_frame_decision(
    f: &FrameCheck,
    opts: &mut CalibrateOptions,
    params_given: bool,
    chain: &Chain,
) -> (BaseFrameDecision, String) {
    let what = format!(
        "the measurements look like they are in another frame than the base link '{}': a rigid \
         registration of the nominal model removes {:.1} % of the RMS error ({:.3} mm -> {:.3} mm; \
         the rule: at most {:.0} % left, from at least {} times the noise)",
        chain.base_link(),
        f.removed_fraction() * 100.0,
        f.rms_nominal_m * 1e3,
        f.rms_registered_m * 1e3,
        REGISTERED_FRACTION * 100.0,
        NOISE_MULTIPLE
    );
    let groups = &mut opts.nonlinear.groups;
    let decision = match opts.method {
        Method::Lm | Method::Ekf if groups.contains(&Group::Base) => {
            BaseFrameDecision::AlreadyEstimated
        }
        Method::Lm | Method::Ekf if !params_given => {
            groups.push(Group::Base);
            BaseFrameDecision::Added
        }
        Method::Lm | Method::Ekf => BaseFrameDecision::NotSelected,
        _ => BaseFrameDecision::CannotEstimate,
    };
    (decision, what)
}
