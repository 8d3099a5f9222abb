//! The JSON report of a calibration: every quantity in SI units.
//!
//! [`CalibrationReport`] serialises to the report `calibrate --report` writes and
//! deserialises from it (so `validate --report` and `apply --corrections` read typed
//! values, not keys). Fields a reader does not need may be missing from older files
//! only where marked `#[serde(default)]`.

use super::fingerprint::Fingerprints;
use super::frame::FrameCheck;
use super::model::GroupPriors;
use super::options::KfConfig;
use super::result::{Calibration, EkfSummary, LmSummary, WeakParam};
use super::select::ModelSelection;
use super::verdict::Usability;
use crate::axis::{AxisWarning, JointAxis};
use crate::data::PoseSet;
use crate::model::patch::origin_edits;
use crate::model::{Chain, Params};
use crate::params::{Group, Unit};
use crate::report::{estimation_bound, noise_floor_mean, Bound, ErrorSummary, PoseErrors};
use crate::urdf::write::{Corrections, OriginCorrection};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One parameter: nominal value, estimate and standard error (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParamEntry {
    /// Parameter name, e.g. `left_s0.origin.x` (see [`crate::params::Registry`]).
    pub name: String,
    /// Group the parameter belongs to.
    pub group: Group,
    /// Unit of `nominal`, `estimate` and `std_error`.
    pub unit: Unit,
    /// Value in the nominal model (m or rad).
    pub nominal: f64,
    /// Calibrated value (m or rad); the nominal value when the parameter was not estimated.
    pub estimate: f64,
    /// Standard error of the estimate (m or rad), when the method gives a covariance and
    /// the parameter was estimated.
    pub std_error: Option<f64>,
    /// Whether the parameter was estimated (else it kept its nominal value).
    pub estimated: bool,
}

/// Errors on one pose set before (nominal model) and after calibration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BeforeAfter {
    /// The poses file, as named in [`PoseSet::file`].
    pub file: String,
    /// Number of poses in the file.
    pub n_poses: usize,
    /// Position errors of the nominal model.
    pub before: ErrorSummary,
    /// Position errors of the calibrated model.
    pub after: ErrorSummary,
    /// The same per target, when the poses have a `target` column (several targets
    /// per pose); `n_poses` above then counts rows.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub per_target: Vec<crate::report::TargetBeforeAfter>,
    /// Orientation errors (radians), when the poses carry measured orientations.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub orientation: Option<crate::report::OrientationBeforeAfter>,
}

/// The tracker-to-base transform, when estimated: `world_from_base = Trans(xyz)·Exp(rotation_vector)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BaseFrame {
    /// Base origin `b` in the measurement (tracker) frame (m).
    pub xyz: [f64; 3],
    /// Base orientation `br` as a rotation vector (axis times angle, rad).
    pub rotation_vector: [f64; 3],
}

/// One sweep's fit, summarised.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepSummary {
    /// Name of the swept joint.
    pub joint: String,
    /// The reflector (target), when the file names several.
    pub target: Option<String>,
    /// Number of measured points.
    pub n_points: usize,
    /// Fitted axis direction in the measurement frame (unit vector), signed by the
    /// right-hand rule of increasing joint angle.
    pub direction: [f64; 3],
    /// Circle centre, a point on the axis, in the measurement frame (m).
    pub point_on_axis: [f64; 3],
    /// Circle radius (m).
    pub radius_m: f64,
    /// Max minus min signed distance of the points to the fitted plane (m).
    pub flatness_m: f64,
    /// RMS distance of the points to the fitted plane (m).
    pub fit_rms_m: f64,
    /// RMS of the in-plane circle residuals (m).
    pub circle_rms_m: f64,
    /// Angle swept about the fitted axis (rad).
    pub sweep_rad: f64,
    /// RMS angular error of the direction, `√trace(Cov)` (rad).
    pub direction_std_rad: f64,
    /// Warnings of the fit (empty when it is clean).
    pub warnings: Vec<AxisWarning>,
}

/// The filter's estimate of each estimated parameter after every pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KfHistory {
    /// Names of the estimated parameters: the order of the rows of `steps`.
    pub parameters: Vec<String>,
    /// `steps[k][i]`: parameter `i` after `k` poses (`k = 0`: the start).
    pub steps: Vec<Vec<f64>>,
}

/// A fixed parameter and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FixedEntry {
    /// Parameter name.
    pub name: String,
    /// Why it was fixed.
    pub reason: String,
}

/// What the identifiability analysis decided (methods `lm`, `ekf`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IdentSummary {
    /// Parameters the analysis considered (the selected groups), in registry order.
    pub candidates: Vec<String>,
    /// Kept by the analysis at nominal; those of `fixed_after_fit` were fixed later, the
    /// rest are the estimated parameters.
    pub kept: Vec<String>,
    /// In the order they were fixed (at nominal).
    pub fixed: Vec<FixedEntry>,
    /// Numerical rank of the scaled identification Jacobian of the candidates.
    pub rank: usize,
    /// Rank of the model's Jacobian over random joint vectors (what perfect data give).
    pub structural_rank: usize,
    /// `σ_max / σ_min` of the column-scaled kept columns (`None` if nothing is kept).
    pub condition_number: Option<f64>,
    /// Kept parameters whose standard error is strongly inflated by near-dependence.
    pub near_unidentifiable: Vec<String>,
    /// Parameters fixed after the fit because the data left them undetermined.
    pub fixed_after_fit: Vec<String>,
    /// Weakly determined parameters of the first solution (`lm`), fixed or kept
    /// ([`crate::calibrate::model`]).
    #[serde(default)]
    pub weak: Vec<WeakParam>,
    /// Set when the data reach a lower rank than the model allows: the warning (the
    /// parameters they cannot see are in `fixed`).
    #[serde(default)]
    pub unseen: Option<String>,
}

/// Everything `calibrate` reports.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CalibrationReport {
    /// Version of urdfcal that wrote the report.
    pub urdfcal_version: String,
    /// The method that ran (`axis`, `axis+kf`, `kf`, `lsq`, `lm`, `ekf`).
    pub method: String,
    /// Kalman filter settings, for the methods `kf` and `axis+kf`.
    pub kf: Option<KfConfig>,
    /// Pose measurement noise σ per coordinate (m) assumed by the calibration.
    pub sigma_m: f64,
    /// The a-posteriori σ: [`Calibration::residual_scale`] times the stated σ (the
    /// median of the poses' σ), metres.
    pub sigma_posterior_m: Option<f64>,
    /// `√(Σ ‖r_i/σ_i‖² / (3n − k))` on the identification poses.
    pub residual_scale: Option<f64>,
    /// Whether the standard errors, the bound and the noise floor trust the stated σ
    /// (`--sigma-fixed`); else they use the a-posteriori one.
    #[serde(default)]
    pub sigma_fixed: bool,
    /// Base link of the calibrated chain.
    pub base: String,
    /// Tip link of the calibrated chain.
    pub tip: String,
    /// The estimated tool point, metres, in the tip frame.
    pub tool: [f64; 3],
    /// Estimated base frame (`world_from_base`), when some base parameter was estimated.
    pub base_frame: Option<BaseFrame>,
    /// Every parameter of the chain, in registry order.
    pub parameters: Vec<ParamEntry>,
    /// The corrected joint origins (joint name -> absolute `xyz`, `rpy`): the
    /// `origins` key of the file `urdfcal apply --corrections` reads, so the report
    /// itself can be given to `apply`.
    pub origins: BTreeMap<String, OriginCorrection>,
    /// One entry per fitted sweep (axis methods, and `lm` when sweeps enter as priors).
    pub sweeps: Vec<SweepSummary>,
    /// Measured axis of each swept joint and the orientation correction it gave.
    pub axes: Vec<JointAxis>,
    /// Revolute joints without a sweep: they keep their nominal orientation.
    pub unswept: Vec<String>,
    /// The sweep groups that could not be used, with the reason (the others were used).
    #[serde(default)]
    pub skipped_sweeps: Vec<crate::axis::SkippedSweep>,
    /// Errors on the identification poses, when poses were given.
    pub identify: Option<BeforeAfter>,
    /// Errors on the validation poses, when given.
    pub validate: Option<BeforeAfter>,
    /// Mean error of a perfect model against the measurements, `2σ√(2/π)`.
    pub noise_floor_mean_m: f64,
    /// The estimation bound on the validation poses for the estimated parameters.
    pub bound: Option<Bound>,
    /// The filter's estimate after every pose (methods `kf`, `axis+kf`, `ekf`).
    pub kf_history: Option<KfHistory>,
    /// The identifiability analysis (methods `lm`, `ekf`).
    pub identifiability: Option<IdentSummary>,
    /// What the Levenberg–Marquardt fit did (method `lm`).
    pub lm: Option<LmSummary>,
    /// What the iterated EKF did (method `ekf`).
    pub ekf: Option<EkfSummary>,
    /// The test of [`crate::calibrate::verdict`]: whether the fit is usable, why not, the
    /// likely causes. `None` in reports of older versions.
    #[serde(default)]
    pub usability: Option<Usability>,
    /// The rigid registration of the nominal model to the identification poses
    /// ([`crate::calibrate::frame`]), when `calibrate` ran it.
    #[serde(default)]
    pub frame_check: Option<FrameCheck>,
    /// Fingerprints of the nominal URDF, the chain, the tool point and the URDF written
    /// ([`crate::calibrate::fingerprint`]), when the writer knew them.
    #[serde(default)]
    pub fingerprint: Option<Fingerprints>,
    /// The nominal URDF's file name as given (`<embedded baxter.urdf>` for the embedded
    /// one), when known.
    #[serde(default)]
    pub urdf_file: Option<String>,
    /// The file name the calibrated URDF was written to, when one was written.
    #[serde(default)]
    pub out_file: Option<String>,
    /// The priors when the fit is a maximum a posteriori estimate (`--prior`).
    #[serde(default)]
    pub priors: Option<GroupPriors>,
    /// The cross-validated model choice (`--select cv`).
    #[serde(default)]
    pub model_selection: Option<ModelSelection>,
    /// Joint compliances and payload, when the fit used the compliant model
    /// ([`crate::calibrate::compliance`]; also written as `compliance.json`).
    #[serde(default)]
    pub compliance: Option<super::compliance::ComplianceFile>,
}

impl CalibrationReport {
    /// Builds the report; `kf` is the filter configuration when a filter ran.
    pub fn new(
        chain: &Chain,
        cal: &Calibration,
        kf: Option<KfConfig>,
        sigma_m: f64,
        identify: Option<&PoseSet>,
        validate: Option<&PoseSet>,
    ) -> CalibrationReport {
        let reg = &cal.registry;
        let se = cal.std_errors();
        let parameters = reg
            .params
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let k = cal.estimated.iter().position(|&e| e == i);
                ParamEntry {
                    name: p.name.clone(),
                    group: p.group,
                    unit: p.unit,
                    nominal: cal.nominal[i],
                    estimate: cal.params[i],
                    std_error: k.and_then(|k| se.as_ref().map(|s| s[k])),
                    estimated: k.is_some(),
                }
            })
            .collect();
        let nominal_kin = chain.kinematics(cal.nominal.as_slice());
        let kin = chain.kinematics(cal.params.as_slice());
        // A compliant model is evaluated at the deflected joint values.
        let deflect = |params: &Params, p: &PoseSet| match &cal.compliance {
            Some(m) => m.deflect_poses(chain, params.as_slice(), p),
            None => p.clone(),
        };
        let before_after = |p: &PoseSet| BeforeAfter {
            file: p.file.clone(),
            n_poses: p.len(),
            before: PoseErrors::of(&nominal_kin, &deflect(&cal.nominal, p)).summary(),
            after: PoseErrors::of(&kin, &deflect(&cal.params, p)).summary(),
            per_target: crate::report::targets_before_after(&nominal_kin, &kin, p),
            orientation: crate::report::orientation_before_after(&nominal_kin, &kin, p),
        };
        // Everything below is linear in σ, so the a-posteriori σ scales it.
        let scale = cal.sigma_scale();
        let bound = match (identify, validate) {
            (Some(id), Some(v)) => match &cal.compliance {
                Some(m) => crate::report::compliant_estimation_bound(
                    chain,
                    &cal.params,
                    &cal.estimated,
                    id,
                    v,
                    sigma_m,
                    m,
                ),
                None => estimation_bound(chain, &cal.params, &cal.estimated, id, v, sigma_m),
            }
            .map(|b| Bound {
                vs_truth_mean_m: b.vs_truth_mean_m * scale,
                vs_measured_mean_m: b.vs_measured_mean_m * scale,
            }),
            _ => None,
        };
        // The noise floor of the poses the errors are shown on (the validation poses,
        // else the identification poses), each with its own σ.
        let floor_poses = validate.or(identify);
        let noise_floor =
            floor_poses
                .filter(|p| !p.is_empty())
                .map_or(noise_floor_mean(sigma_m), |p| {
                    (0..p.len())
                        .map(|i| noise_floor_mean(p.sigma_of(i, sigma_m)))
                        .sum::<f64>()
                        / p.len() as f64
                })
                * scale;
        let typical_sigma = identify.map_or(sigma_m, |p| {
            let mut s = p.sigmas(sigma_m);
            s.sort_by(|a, b| a.total_cmp(b));
            s.get(s.len() / 2).copied().unwrap_or(sigma_m)
        });
        let sweeps = cal
            .sweeps
            .iter()
            .map(|s| {
                let f = &s.fit;
                SweepSummary {
                    joint: s.joint.clone(),
                    target: s.target.clone(),
                    n_points: f.n_points,
                    direction: [f.direction.x, f.direction.y, f.direction.z],
                    point_on_axis: [f.point_on_axis.x, f.point_on_axis.y, f.point_on_axis.z],
                    radius_m: f.radius,
                    flatness_m: f.flatness,
                    fit_rms_m: f.fit_rms,
                    circle_rms_m: f.circle_rms,
                    sweep_rad: f.sweep,
                    direction_std_rad: f.covariance.trace().max(0.0).sqrt(),
                    warnings: f.warnings.clone(),
                }
            })
            .collect();
        let kf_history = cal.kf_history.as_ref().map(|h| KfHistory {
            parameters: cal
                .estimated
                .iter()
                .map(|&i| reg.params[i].name.clone())
                .collect(),
            steps: h
                .column_iter()
                .map(|c| c.iter().copied().collect())
                .collect(),
        });
        let name = |i: usize| reg.params[i].name.clone();
        let identifiability = cal.identifiability.as_ref().map(|sel| IdentSummary {
            candidates: sel.candidates.iter().map(|&i| name(i)).collect(),
            kept: sel.kept.iter().map(|&i| name(i)).collect(),
            fixed: sel
                .report
                .fixed
                .iter()
                .map(|f| FixedEntry {
                    name: f.name.clone(),
                    reason: f.message.clone(),
                })
                .collect(),
            rank: sel.report.rank,
            structural_rank: sel.structural_rank,
            condition_number: sel.report.condition_number,
            near_unidentifiable: sel
                .report
                .near_unidentifiable
                .iter()
                .map(|n| n.name.clone())
                .collect(),
            fixed_after_fit: match cal.lm.as_ref().and_then(|l| l.pass_fixed.clone()) {
                Some(fixed) => fixed,
                None => cal
                    .lm
                    .as_ref()
                    .and_then(|l| l.refit.as_ref())
                    .map(|r| r.fixed.iter().map(|&i| name(i)).collect::<Vec<_>>())
                    .unwrap_or_default(),
            },
            weak: cal.weak.clone(),
            unseen: sel.unseen.as_ref().map(|u| u.message()),
        });
        CalibrationReport {
            urdfcal_version: env!("CARGO_PKG_VERSION").to_string(),
            method: cal.method.as_str().to_string(),
            kf,
            sigma_m,
            sigma_posterior_m: cal.residual_scale.map(|s| s * typical_sigma),
            residual_scale: cal.residual_scale,
            sigma_fixed: cal.sigma_fixed,
            base: chain.base_link.clone(),
            tip: chain.tip_link.clone(),
            tool: cal.params.tool().into(),
            base_frame: cal.base_estimated().then(|| BaseFrame {
                xyz: cal.params.base_xyz().into(),
                rotation_vector: cal.params.base_rotation_vector().into(),
            }),
            parameters,
            origins: Corrections::from_edits(&origin_edits(chain, &cal.nominal, &cal.params))
                .origins,
            sweeps,
            axes: cal.axes.clone(),
            unswept: cal.unswept.clone(),
            skipped_sweeps: cal.skipped_sweeps.clone(),
            identify: identify.map(before_after),
            validate: validate.map(before_after),
            noise_floor_mean_m: noise_floor,
            bound,
            kf_history,
            identifiability,
            lm: cal.lm.clone(),
            ekf: cal.ekf.clone(),
            usability: Some(Usability::of(chain, cal, identify, validate, sigma_m, None)),
            frame_check: None,
            fingerprint: None,
            urdf_file: None,
            out_file: None,
            priors: cal.priors.clone(),
            model_selection: cal.model_selection.clone(),
            compliance: super::compliance::ComplianceFile::of(chain, cal),
        }
    }
}

impl CalibrationReport {
    /// The nominal parameters of `chain` with this report's tool point and, when it was
    /// estimated, its base frame: the model `validate --report` evaluates.
    pub fn frames_on(&self, chain: &Chain) -> Params {
        let mut p = chain.nominal_params(Vector3::from(self.tool));
        // Several targets: each tool point by its name (`tool.<target>.x`).
        let reg = crate::params::Registry::new(chain);
        for (i, param) in reg.params.iter().enumerate() {
            if param.group == Group::Tool {
                if let Some(e) = self.parameters.iter().find(|e| e.name == param.name) {
                    p[i] = e.estimate;
                }
            }
        }
        if let Some(b) = &self.base_frame {
            p.set_base(&Vector3::from(b.xyz), &Vector3::from(b.rotation_vector));
        }
        p
    }

    /// The calibrated parameters on the `chain` of the report's *nominal* URDF: every
    /// parameter of the chain the report lists (by name) at its estimate, over
    /// [`CalibrationReport::frames_on`]. (On the URDF `calibrate` wrote, whose origins
    /// hold the corrections already, [`CalibrationReport::frames_on`] is the model.)
    pub fn calibrated_on(&self, chain: &Chain) -> Params {
        let mut p = self.frames_on(chain);
        let reg = crate::params::Registry::new(chain);
        for (i, param) in reg.params.iter().enumerate() {
            if let Some(e) = self.parameters.iter().find(|e| e.name == param.name) {
                p[i] = e.estimate;
            }
        }
        p
    }
}
