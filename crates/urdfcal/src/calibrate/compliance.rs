//! Joint compliance in a calibration: which fits use the compliant model, the words
//! for a compliance the data cannot see, and where the result goes.
//!
//! **Use.** The compliant measurement model ([`crate::model::compliance`]) is used when
//! a candidate parameter is in the group `compliance` or `payload`, or the start vector
//! has a compliance other than 0; it needs
//! [`crate::calibrate::NonlinearOptions::compliance`] (the URDF's masses, gravity, the
//! payload point). Only `lm` and `ekf` estimate these groups.
//!
//! **Identifiability.** A compliance whose column is zero (its joint carries no
//! gravity torque in any pose: an axis parallel to gravity, as Baxter's `s0`) is fixed
//! with [`crate::model::compliance::no_torque_reason`] as its reason.
//!
//! **Where it goes.** Never into the URDF (URDF has no element for it): into the
//! report's `compliance` key and a [`ComplianceFile`] (`compliance.json`), which
//! `fk`, `validate` and `compare` read back ([`ComplianceFile::apply`]).

use serde::{Deserialize, Serialize};

use super::error::CalibError;
use super::options::NonlinearOptions;
use super::result::Calibration;
use crate::model::compliance::{any_compliance, no_torque_reason};
use crate::model::{Chain, ComplianceModel, Params};
use crate::params::identifiability::FixReason;
use crate::params::{Group, ParamKind, Registry, Selection, Unit};

/// The `format` of a [`ComplianceFile`].
pub const COMPLIANCE_FORMAT: &str = "urdfcal-compliance/1";

/// Largest payload mass [`ComplianceFile::apply`] accepts (kg).
pub const MAX_PAYLOAD_KG: f64 = 1000.0;

/// Largest payload-point coordinate [`ComplianceFile::apply`] accepts (m).
pub const MAX_POINT_M: f64 = 100.0;

/// Largest gravity [`ComplianceFile::apply`] accepts (m/s²).
pub const MAX_GRAVITY: f64 = 100.0;

/// The compliance model of a fit over `candidates` from `nominal`, if it needs one.
pub(super) fn model_in_use<'a>(
    chain: &Chain,
    registry: &Registry,
    nominal: &Params,
    candidates: &[usize],
    nl: &'a NonlinearOptions,
) -> Result<Option<&'a ComplianceModel>, CalibError> {
    let wanted = candidates
        .iter()
        .any(|&i| registry.params[i].group.is_non_geometric())
        || any_compliance(chain.layout(), nominal.as_slice());
    if !wanted {
        return Ok(None);
    }
    match &nl.compliance {
        Some(m) => Ok(Some(m)),
        None => Err(CalibError::Invalid(
            "the compliance and payload parameters need the robot's masses, gravity and \
             payload point (NonlinearOptions::compliance)"
                .into(),
        )),
    }
}

/// Compliance at which the payload mass is analysed when the start has none
/// (rad/(N·m)): the payload acts only through the compliances, so at `c = 0` its column
/// is zero.
pub const PAYLOAD_ANALYSIS_COMPLIANCE: f64 = 1e-3;

/// The point of the identifiability analysis: `nominal`, except that with the payload
/// mass a candidate, candidate compliances that are 0 there are set to
/// [`PAYLOAD_ANALYSIS_COMPLIANCE`].
pub(super) fn analysis_point(chain: &Chain, nominal: &Params, candidates: &[usize]) -> Params {
    let layout = chain.layout();
    let mut p = nominal.clone();
    if candidates.contains(&layout.payload_mass()) {
        for j in 0..chain.dof() {
            let s = layout.compliance(j);
            if candidates.contains(&s) && p[s] == 0.0 {
                p[s] = PAYLOAD_ANALYSIS_COMPLIANCE;
            }
        }
    }
    p
}

/// The refusal of the non-geometric groups by a method other than `lm`, `ekf`.
pub(super) fn refuse_linear(method: &str, groups: &[Group]) -> Result<(), CalibError> {
    if let Some(g) = groups.iter().find(|g| g.is_non_geometric()) {
        return Err(CalibError::Invalid(format!(
            "the {g} group is estimated by the nonlinear methods only (--method lm or \
             --method ekf), not by {method}: the linear model of kf/lsq has no gravity"
        )));
    }
    Ok(())
}

/// The selection with the reason of every fixed zero-column compliance in words.
pub(super) fn explain_fixed(chain: &Chain, mut selection: Selection) -> Selection {
    let registry = Registry::new(chain);
    for f in &mut selection.report.fixed {
        let is_compliance = registry
            .index_of(&f.name)
            .is_some_and(|i| matches!(registry.params[i].kind, ParamKind::Compliance { .. }));
        if is_compliance && f.reason == FixReason::ZeroColumn {
            f.message = no_torque_reason(&f.name);
        }
    }
    selection
}

/// One joint's compliance in a report or `compliance.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointCompliance {
    /// Movable joint name.
    pub joint: String,
    /// Unit of `compliance`: `rad/(N m)` (revolute) or `m/N` (prismatic).
    pub unit: Unit,
    /// Compliance `c` (SI): the joint stands at `q − c τ(q)`.
    pub compliance: f64,
    /// Its standard error, when estimated with a covariance.
    pub std_error: Option<f64>,
    /// Stiffness `1/c` (N·m/rad or N/m); `None` when `c ≤ 0` (rigid, or the data
    /// contradict a spring).
    pub stiffness: Option<f64>,
    /// Standard error of the stiffness, `σ_c / c²` (first order).
    pub stiffness_std_error: Option<f64>,
    /// Whether it was estimated.
    pub estimated: bool,
    /// Why it was not estimated although selected (e.g. no gravity torque).
    #[serde(default)]
    pub fixed_reason: Option<String>,
}

/// The payload of a report or `compliance.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PayloadEntry {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Position in the tip frame (m); `None`: the tool point.
    pub point: Option<[f64; 3]>,
    /// Standard error of the mass (kg), when estimated.
    pub std_error_kg: Option<f64>,
    /// Whether the mass was estimated.
    pub estimated: bool,
}

/// Joint compliances of a chain: the report's `compliance` key and the file
/// `compliance.json` written next to the calibrated URDF.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComplianceFile {
    /// [`COMPLIANCE_FORMAT`].
    pub format: String,
    /// Base link of the chain.
    pub base: String,
    /// Tip link of the chain.
    pub tip: String,
    /// Gravity in the base link frame, m/s².
    pub gravity: [f64; 3],
    /// The payload.
    pub payload: PayloadEntry,
    /// One entry per movable joint, in chain order.
    pub joints: Vec<JointCompliance>,
}

impl ComplianceFile {
    /// The compliances of a calibration that used the compliant model (`None` if it
    /// did not).
    pub fn of(chain: &Chain, cal: &Calibration) -> Option<ComplianceFile> {
        let model = cal.compliance.as_ref()?;
        let layout = chain.layout();
        let se = cal.std_errors();
        let se_of = |slot: usize| {
            let k = cal.estimated.iter().position(|&e| e == slot)?;
            se.as_ref().map(|s| s[k])
        };
        let fixed_reason = |name: &str| {
            cal.identifiability.as_ref().and_then(|sel| {
                sel.report
                    .fixed
                    .iter()
                    .find(|f| f.name == name)
                    .map(|f| f.message.clone())
            })
        };
        let joints = chain
            .joints()
            .iter()
            .enumerate()
            .map(|(j, cj)| {
                let slot = layout.compliance(j);
                let p = &cal.registry.params[slot];
                let c = cal.params[slot];
                let std_error = se_of(slot);
                JointCompliance {
                    joint: cj.name.clone(),
                    unit: p.unit,
                    compliance: c,
                    std_error,
                    stiffness: (c > 0.0).then(|| 1.0 / c),
                    stiffness_std_error: std_error.filter(|_| c > 0.0).map(|s| s / (c * c)),
                    estimated: cal.estimated.contains(&slot),
                    fixed_reason: fixed_reason(&p.name),
                }
            })
            .collect();
        let m = layout.payload_mass();
        Some(ComplianceFile {
            format: COMPLIANCE_FORMAT.to_string(),
            base: chain.base_link().to_string(),
            tip: chain.tip_link().to_string(),
            gravity: model.gravity().into(),
            payload: PayloadEntry {
                mass_kg: cal.params[m],
                point: model.payload_point().map(Into::into),
                std_error_kg: se_of(m),
                estimated: cal.estimated.contains(&m),
            },
            joints,
        })
    }

    /// Checks the file fits `chain` (format, ends, joints, plausible values: |c| < 1,
    /// payload within [`MAX_PAYLOAD_KG`] and [`MAX_POINT_M`], gravity within
    /// [`MAX_GRAVITY`]) and writes
    /// its compliances and payload mass into `params`. The message names what does
    /// not fit.
    pub fn apply(&self, chain: &Chain, params: &mut Params) -> Result<(), String> {
        if self.format != COMPLIANCE_FORMAT {
            return Err(format!(
                "format '{}' is not '{COMPLIANCE_FORMAT}'",
                self.format
            ));
        }
        if (self.base.as_str(), self.tip.as_str()) != (chain.base_link(), chain.tip_link()) {
            return Err(format!(
                "the compliances are for the chain {} -> {}, not {} -> {}",
                self.base,
                self.tip,
                chain.base_link(),
                chain.tip_link()
            ));
        }
        let layout = chain.layout();
        for jc in &self.joints {
            let Some(j) = chain.joint_index(&jc.joint) else {
                return Err(format!(
                    "joint '{}' is not a movable joint of the chain {} -> {}",
                    jc.joint,
                    chain.base_link(),
                    chain.tip_link()
                ));
            };
            if !(jc.compliance.is_finite() && jc.compliance.abs() < 1.0) {
                return Err(format!(
                    "joint '{}': compliance {} is not a plausible value (|c| < 1 rad/(N m))",
                    jc.joint, jc.compliance
                ));
            }
            params[layout.compliance(j)] = jc.compliance;
        }
        let m = self.payload.mass_kg;
        if !(m.is_finite() && (0.0..=MAX_PAYLOAD_KG).contains(&m)) {
            return Err(format!(
                "payload mass {m} kg: must be finite, >= 0 and at most {MAX_PAYLOAD_KG} kg"
            ));
        }
        if let Some(p) = self.payload.point {
            if !p.iter().all(|x| x.is_finite() && x.abs() <= MAX_POINT_M) {
                return Err(format!(
                    "payload point {p:?}: each coordinate must be finite and within {MAX_POINT_M} m"
                ));
            }
        }
        let g = self.gravity_vector();
        if !(g.iter().all(|x| x.is_finite()) && g.norm() > 0.0 && g.norm() <= MAX_GRAVITY) {
            return Err(format!(
                "gravity {:?} m/s²: not a plausible gravity (|g| in (0, {MAX_GRAVITY}])",
                self.gravity
            ));
        }
        params[layout.payload_mass()] = m;
        Ok(())
    }

    /// Gravity as a vector (base link frame).
    pub fn gravity_vector(&self) -> nalgebra::Vector3<f64> {
        nalgebra::Vector3::from(self.gravity)
    }

    /// The payload point as a vector (`None`: the tool point).
    pub fn payload_point(&self) -> Option<nalgebra::Vector3<f64>> {
        self.payload.point.map(nalgebra::Vector3::from)
    }
}

impl Calibration {
    /// The poses as the calibrated model sees them: with the compliant model, every
    /// joint vector deflected at the estimate (`q − C τ(q)`); else a copy. Evaluating
    /// the rigid kinematics of `params` on them gives the model's positions.
    pub fn model_poses(&self, chain: &Chain, poses: &crate::data::PoseSet) -> crate::data::PoseSet {
        match &self.compliance {
            Some(m) => m.deflect_poses(chain, self.params.as_slice(), poses),
            None => poses.clone(),
        }
    }
}
