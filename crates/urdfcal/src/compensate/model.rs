//! The two models compensation works between: the nominal one (what the controller
//! knows) and the calibrated one (the report's parameters on the nominal chain, with
//! its joint compliances when the fit estimated them).
//!
//! **Calibrated model.** Every parameter of the report (`parameters[].estimate`, by
//! name) is written into the full parameter vector of the nominal chain; the report
//! must have been made for this chain and this URDF: each geometric parameter's
//! `nominal` in the report must equal this URDF's value (to
//! [`NOMINAL_TOLERANCE`]), so passing the calibrated URDF instead of the nominal one
//! is refused, naming the first parameter that differs. Compliances: the report's
//! `compliance` key gives gravity and the payload point, the masses come from the
//! URDF ([`ComplianceModel::new`]).
//!
//! **Frames.** [`TargetFrame::Base`] (the default of the command line): targets are
//! in the chain's base link frame, the frame a controller works in; the base frame of
//! both models is set to the identity (an estimated base frame is where the tracker
//! stood, not part of the arm). [`TargetFrame::Measurement`]: targets are in the
//! measurement (tracker) frame of the calibration; the report's base frame is kept, in
//! the nominal model too (the frame is where the arm stands, not an error of it).
//!
//! **Standing pose.** With compliances `C` the joints stand at
//! `q_s = q − C τ(q)` ([`crate::model::compliance`]); the tool point is
//! `FK(q_s)` and the tip orientation `R(q_s)`. Its Jacobian with respect to the
//! command `q` is `J(q_s) (I − C ∂τ/∂q)`, with `J` the geometric Jacobian
//! ([`Kinematics::joint_jacobian`]) and `∂τ/∂q_j` the offset column of
//! [`ComplianceModel::torque_jacobian`].

use nalgebra::{DMatrix, Isometry3, Matrix6xX, Point3, Vector3};

use crate::calibrate::report::CalibrationReport;
use crate::model::compliance::any_compliance;
use crate::model::{Chain, ComplianceModel, Kinematics, Params};
use crate::params::{Group, Registry};
use crate::urdf::Urdf;

/// How far (SI) the report's nominal value of a geometric parameter may be from this
/// URDF's before the report is refused as made for another URDF.
pub const NOMINAL_TOLERANCE: f64 = 1e-9;

/// The frame targets are given in (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TargetFrame {
    /// The chain's base link frame (both models' base frames set to the identity).
    #[default]
    Base,
    /// The calibration's measurement frame (the report's base frame kept).
    Measurement,
}

/// A chain, its full parameter vector and, optionally, its joint compliances.
#[derive(Debug, Clone)]
pub struct ArmModel {
    chain: Chain,
    params: Params,
    kin: Kinematics,
    compliance: Option<ComplianceModel>,
}

/// What [`ArmModel::pose`] gives: the standing joint values, the tip frame and the
/// tool point.
#[derive(Debug, Clone)]
pub struct Stance {
    /// The joint values the joints stand at (`q − C τ(q)`; `q` when rigid).
    pub standing: Vec<f64>,
    /// World from tip link frame at the standing values.
    pub tip: Isometry3<f64>,
    /// The tool point in the world.
    pub tool: Vector3<f64>,
}

impl ArmModel {
    /// The rigid model of `params` on `chain`.
    pub fn rigid(chain: &Chain, params: Params) -> ArmModel {
        ArmModel::new(chain, params, None)
    }

    /// The model of `params` on `chain` with `compliance` (used only when a
    /// compliance slot of `params` is not 0).
    pub fn new(chain: &Chain, params: Params, compliance: Option<ComplianceModel>) -> ArmModel {
        let compliance = compliance.filter(|_| any_compliance(chain.layout(), params.as_slice()));
        ArmModel {
            kin: chain.kinematics(params.as_slice()),
            chain: chain.clone(),
            params,
            compliance,
        }
    }

    /// The chain.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// The full parameter vector.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The compliance model, when the model is compliant.
    pub fn compliance(&self) -> Option<&ComplianceModel> {
        self.compliance.as_ref()
    }

    /// The same model with the base frame set to the identity.
    pub fn without_base(&self) -> ArmModel {
        let mut p = self.params.clone();
        p.set_base(&Vector3::zeros(), &Vector3::zeros());
        ArmModel::new(&self.chain, p, self.compliance.clone())
    }

    /// The stance at command `q`.
    pub fn pose(&self, q: &[f64]) -> Stance {
        let mut standing = Vec::with_capacity(q.len());
        match &self.compliance {
            Some(m) => m.deflected(&self.kin, self.params.as_slice(), q, &mut standing),
            None => standing.extend_from_slice(q),
        }
        let tip = self.kin.world_from_tip(&standing);
        let tool = (tip * Point3::from(self.params.tool())).coords;
        Stance {
            standing,
            tip,
            tool,
        }
    }

    /// The stance at command `q` and its Jacobian with respect to `q` into `jac`
    /// (6 × dof, resized if needed): rows 0..3 the tool point, rows 3..6 the tip
    /// frame's small world rotation (module docs).
    pub fn jacobian(&self, q: &[f64], jac: &mut Matrix6xX<f64>) -> Stance {
        let s = self.pose(q);
        self.kin.joint_jacobian(&s.standing, jac);
        if let Some(m) = &self.compliance {
            let layout = self.kin.layout();
            let n = q.len();
            let mut tau = Vec::new();
            let mut dtau = DMatrix::zeros(0, 0);
            m.torque_jacobian(&self.kin, self.params.as_slice(), q, &mut tau, &mut dtau);
            // D = I − C ∂τ/∂q
            let mut d = DMatrix::<f64>::identity(n, n);
            for i in 0..n {
                let c = self.params[layout.compliance(i)];
                for j in 0..n {
                    d[(i, j)] -= c * dtau[(i, layout.offset(j))];
                }
            }
            let jd = &*jac * d;
            jac.copy_from(&jd);
        }
        s
    }
}

/// The report's nominal and calibrated models on `chain` of `urdf` (module docs).
/// `nominal_tool` replaces the report's nominal tool point in the nominal model
/// (the controller's tool; the calibrated model keeps the report's estimate). The
/// message names what does not fit.
pub fn models_of_report(
    report: &CalibrationReport,
    urdf: &Urdf,
    chain: &Chain,
    nominal_tool: Option<Vector3<f64>>,
    frame: TargetFrame,
) -> Result<(ArmModel, ArmModel), String> {
    if (report.base.as_str(), report.tip.as_str()) != (chain.base_link(), chain.tip_link()) {
        return Err(format!(
            "the report is for the chain {} -> {}, not {} -> {}",
            report.base,
            report.tip,
            chain.base_link(),
            chain.tip_link()
        ));
    }
    let reg = Registry::new(chain);
    let here = chain.nominal_params(Vector3::from(report.tool));
    let mut nominal = here.clone();
    let mut calibrated = here.clone();
    for e in &report.parameters {
        let Some(i) = reg.index_of(&e.name) else {
            return Err(format!(
                "parameter '{}' of the report is not a parameter of the chain {} -> {} \
                 (a report with several targets? compensation uses one tool point)",
                e.name,
                chain.base_link(),
                chain.tip_link()
            ));
        };
        if !(e.nominal.is_finite() && e.estimate.is_finite()) {
            return Err(format!("parameter '{}': not a finite value", e.name));
        }
        let geometric = !matches!(
            reg.params[i].group,
            Group::Tool | Group::Base | Group::Compliance | Group::Payload
        );
        if geometric && (e.nominal - here[i]).abs() > NOMINAL_TOLERANCE {
            return Err(format!(
                "parameter '{}': the report's nominal value is {} but this URDF's ({}) is {}: \
                 the report was made for another URDF (pass the nominal URDF the report \
                 was made for, not the calibrated one)",
                e.name, e.nominal, urdf.file_name, here[i]
            ));
        }
        nominal[i] = e.nominal;
        calibrated[i] = e.estimate;
    }
    if let Some(t) = nominal_tool {
        nominal.set_tool(&t);
    }
    if let Some(b) = &report.base_frame {
        calibrated.set_base(&Vector3::from(b.xyz), &Vector3::from(b.rotation_vector));
        // In the measurement frame the controller's model stands where the arm stands.
        nominal.set_base(&Vector3::from(b.xyz), &Vector3::from(b.rotation_vector));
    }
    let compliance = match &report.compliance {
        Some(c) => {
            c.apply(chain, &mut calibrated)?;
            Some(
                ComplianceModel::new(urdf, chain, c.gravity_vector(), c.payload_point())
                    .map_err(|e| e.to_string())?,
            )
        }
        None => None,
    };
    // The controller's model is rigid: no compliances, no payload.
    let layout = chain.layout();
    for j in 0..chain.dof() {
        nominal[layout.compliance(j)] = 0.0;
    }
    nominal[layout.payload_mass()] = 0.0;
    let nominal = ArmModel::rigid(chain, nominal);
    let calibrated = ArmModel::new(chain, calibrated, compliance);
    Ok(match frame {
        TargetFrame::Base => (nominal.without_base(), calibrated.without_base()),
        TargetFrame::Measurement => (nominal, calibrated),
    })
}
