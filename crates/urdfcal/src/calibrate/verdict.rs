//! Is a fit usable? The test after every calibration, and the likely causes when not.
//!
//! **The test.** A fit is *unusable* when its residuals are far above the noise:
//!
//! * the residual scale `s` ([`Calibration::residual_scale`]: the weighted RMS residual
//!   on the identification poses in units of the stated σ, ≈ 1 when model and σ are
//!   right) exceeds [`MAX_RESIDUAL_SCALE`] = 3, or
//! * with validation poses, their mean position error after calibration exceeds
//!   [`MAX_FLOOR_RATIO`] = 5 times the noise floor `2σ√(2/π)` of the *stated* σ (the
//!   file's `sigma` column, else the option), averaged over the validation poses.
//!
//! A robust fit (`--robust`: [`crate::estimate::lm::Loss`] other than none) is meant to
//! ignore outliers, so its residual scale is the robust one: the median of
//! `‖p_i − z_i‖ / σ_i` over the identification poses divided by [`CHI3_MEDIAN`] =
//! 1.5382, the median of `‖r‖` for a 3-D standard normal `r` (√ of the χ²₃ median
//! 2.3660), which is ≈ 1 when σ is right whatever a minority of outliers does.
//!
//! Both compare with the stated σ, but never with less than [`MIN_TEST_SIGMA_M`] =
//! 10 µm per axis: residuals of a few micrometres (the linearisation error of one EKF
//! pass, round-off) are below any arm's repeatability, so noise-free data (σ = 0,
//! weighted with [`crate::data::SIGMA_FLOOR_M`]) are tested against 10 µm. They
//! never compare with the a-posteriori σ (which would scale
//! with the residuals and never refuse). The method `axis` fits no poses (it corrects
//! orientations only and leaves the positions nominal by design: the first step of
//! `axis+kf`) and is not tested.
//!
//! **Likely causes**, in the order [`Usability::causes`] lists them: the wrong chain or
//! tool point; joint angles in degrees; positions in millimetres; the wrong σ; another
//! measurement frame (first when [`crate::calibrate::frame`] detected one and the base
//! frame was not estimated). A position-only method (`kf`, `lsq`, `axis+kf`) that fails
//! the test keeps the URDF's orientations, which are then probably wrong: its first
//! cause says so and names `--method lm`.

use super::frame::FrameCheck;
use super::options::Method;
use super::result::Calibration;
use crate::data::PoseSet;
use crate::estimate::lm::Loss;
use crate::model::Chain;
use crate::report::{noise_floor_mean, PoseErrors};
use serde::{Deserialize, Serialize};

/// Largest residual scale (residual RMS in units of the stated σ) of a usable fit.
pub const MAX_RESIDUAL_SCALE: f64 = 3.0;

/// The median of `‖r‖` for `r` a 3-D standard normal vector: `√(χ²₃ median)`.
pub const CHI3_MEDIAN: f64 = 1.538_172;

/// The smallest σ per axis (m) the test compares residuals with (module docs).
pub const MIN_TEST_SIGMA_M: f64 = 1e-5;

/// Largest ratio of the validation mean error to the stated noise floor of a usable fit.
pub const MAX_FLOOR_RATIO: f64 = 5.0;

/// The outcome of the test of the module docs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Usability {
    /// Whether the fit passed the test.
    pub usable: bool,
    /// The residual scale tested, when known (the robust one for a robust fit).
    pub residual_scale: Option<f64>,
    /// Whether that is the robust (median-based) scale of the module docs.
    #[serde(default)]
    pub robust_scale: bool,
    /// The validation mean error after calibration (m), with validation poses.
    pub validation_mean_m: Option<f64>,
    /// The noise floor of the stated σ on the validation poses (m).
    pub stated_noise_floor_m: Option<f64>,
    /// Why the fit is unusable (empty when usable), one sentence each.
    pub reasons: Vec<String>,
    /// The likely causes, most likely first (empty when usable).
    pub causes: Vec<String>,
    /// Set by the command line when `--force` wrote the outputs of an unusable fit.
    #[serde(default)]
    pub forced: bool,
}

/// Whether `method` keeps the URDF's orientations (estimates positions only).
pub fn position_only(method: Method) -> bool {
    matches!(method, Method::Kf | Method::Lsq | Method::AxisKf)
}

impl Usability {
    /// Tests `cal` (of `chain`, fitted to `identify`) against the stated σ (`sigma_m`
    /// where the poses carry none); `frame` is the registration check of the
    /// identification poses, if run.
    pub fn of(
        chain: &Chain,
        cal: &Calibration,
        identify: Option<&PoseSet>,
        validate: Option<&PoseSet>,
        sigma_m: f64,
        frame: Option<&FrameCheck>,
    ) -> Usability {
        let mut reasons = Vec::new();
        let tested = cal.method != Method::Axis;
        let robust = cal.lm.as_ref().is_some_and(|l| l.loss != Loss::None);
        let scale = match identify {
            Some(p) if robust => robust_scale(chain, cal, p, sigma_m),
            _ => cal.residual_scale,
        };
        // Below MIN_TEST_SIGMA_M the residuals are compared with it instead.
        let scale = match identify.filter(|p| !p.is_empty()) {
            Some(p) => {
                let sig = p.sigmas(sigma_m);
                let rms = (sig.iter().map(|s| s * s).sum::<f64>() / sig.len() as f64).sqrt();
                scale.map(|s| {
                    if rms < MIN_TEST_SIGMA_M {
                        s * rms / MIN_TEST_SIGMA_M
                    } else {
                        s
                    }
                })
            }
            None => scale,
        };
        if let Some(s) = scale.filter(|s| tested && (s.is_nan() || *s > MAX_RESIDUAL_SCALE)) {
            reasons.push(format!(
                "the residuals are {s:.1} times the stated σ on the identification poses \
                 (a usable fit has at most {MAX_RESIDUAL_SCALE})"
            ));
        }
        let (mut validation_mean_m, mut stated_noise_floor_m) = (None, None);
        if let Some(v) = validate.filter(|v| !v.is_empty() && v.measured().len() == v.len()) {
            let kin = chain.kinematics(cal.params.as_slice());
            let mean = PoseErrors::of(&kin, &cal.model_poses(chain, v))
                .summary()
                .vs_measured
                .mean_m;
            let floor = (0..v.len())
                .map(|i| noise_floor_mean(v.sigma_of(i, sigma_m).max(MIN_TEST_SIGMA_M)))
                .sum::<f64>()
                / v.len() as f64;
            if tested && (mean.is_nan() || mean > MAX_FLOOR_RATIO * floor) {
                reasons.push(format!(
                    "the validation mean error {:.3} mm is {:.1} times the noise floor of the \
                     stated σ ({:.3} mm; a usable fit has at most {MAX_FLOOR_RATIO} times)",
                    mean * 1e3,
                    mean / floor,
                    floor * 1e3
                ));
            }
            validation_mean_m = Some(mean);
            stated_noise_floor_m = Some(floor);
        }
        let usable = reasons.is_empty();
        let causes = if usable {
            vec![]
        } else {
            likely_causes(cal, frame)
        };
        Usability {
            usable,
            residual_scale: scale,
            robust_scale: robust && scale.is_some(),
            validation_mean_m,
            stated_noise_floor_m,
            reasons,
            causes,
            forced: false,
        }
    }
}

/// `median_i ‖p_i − z_i‖/σ_i / CHI3_MEDIAN` at the estimate (module docs).
fn robust_scale(chain: &Chain, cal: &Calibration, poses: &PoseSet, sigma_m: f64) -> Option<f64> {
    if poses.is_empty() || poses.measured().len() != poses.len() {
        return None;
    }
    let kin = chain.kinematics(cal.params.as_slice());
    let poses = &cal.model_poses(chain, poses);
    let mut u: Vec<f64> = (0..poses.len())
        .map(|i| {
            (kin.target_position(poses.joints(i), poses.target_of(i)) - poses.measured()[i]).norm()
                / poses.sigma_of(i, sigma_m)
        })
        .collect();
    u.sort_by(f64::total_cmp);
    let n = u.len();
    let median = if n % 2 == 1 {
        u[n / 2]
    } else {
        0.5 * (u[n / 2 - 1] + u[n / 2])
    };
    Some(median / CHI3_MEDIAN)
}

/// The likely causes of an unusable fit, most likely first (module docs).
fn likely_causes(cal: &Calibration, frame: Option<&FrameCheck>) -> Vec<String> {
    let mut causes = Vec::new();
    if position_only(cal.method) {
        causes.push(format!(
            "the URDF's orientations are probably wrong: '{}' estimates positions only and keeps \
             them; use --method lm (positions, orientations and the tool point)",
            cal.method.as_str()
        ));
    }
    let other_frame = format!(
        "the measurements are in another frame than the chain's base (a tracker, motion \
         capture): estimate the base frame with --method lm --params {},base",
        "positions,orientations,tool"
    );
    let frame_detected = frame.is_some_and(|f| f.another_frame) && !cal.base_estimated();
    if frame_detected {
        causes.push(format!(
            "{other_frame} (a rigid registration of the nominal model removes {:.0} % of the RMS error)",
            frame.map_or(0.0, |f| f.removed_fraction() * 100.0)
        ));
    }
    causes.extend([
        "the wrong chain or tool point: --base/--tip must be the links the measurements \
         start from and the measured point is fixed to, --tool the point in the tip frame (metres)"
            .to_string(),
        "joint angles in degrees (files are in radians)".to_string(),
        "positions in millimetres (files are in metres)".to_string(),
        "the wrong σ: the poses' sigma column or --sigma-mm understates the noise".to_string(),
    ]);
    if !frame_detected && !cal.base_estimated() {
        causes.push(other_frame);
    }
    causes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chi3_median_halves_the_chi_distribution() {
        // ∫₀^m √(2/π) r² e^{−r²/2} dr = ½ (Simpson's rule, 2000 intervals).
        let f = |r: f64| (2.0 / std::f64::consts::PI).sqrt() * r * r * (-r * r / 2.0).exp();
        let (n, m) = (2000, CHI3_MEDIAN);
        let h = m / n as f64;
        let mut s = f(0.0) + f(m);
        for k in 1..n {
            s += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        let p = s * h / 3.0;
        assert!((p - 0.5).abs() < 1e-6, "{p}");
    }
}
