//! The per-pose data the charts need besides the JSON report (which keeps summaries
//! only): each pose's error before and after calibration, and the residuals by label.

use crate::calibrate::Calibration;
use crate::data::PoseSet;
use crate::model::Chain;
use crate::report::PoseErrors;
use nalgebra::Vector3;

/// One pose set's errors `p_model(q_i) − p_measured,i` (m) before (nominal model) and
/// after calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct SetErrors {
    /// The poses file.
    pub file: String,
    /// Errors of the nominal model, per pose (m).
    pub before: Vec<Vector3<f64>>,
    /// Errors of the calibrated model, per pose (m).
    pub after: Vec<Vector3<f64>>,
}

/// One compliance estimate to show (joint compliance, when the report has it): the
/// caller converts it to the unit it names.
#[derive(Debug, Clone, PartialEq)]
pub struct ComplianceRow {
    /// The joint.
    pub joint: String,
    /// The estimate, in `unit`.
    pub value: f64,
    /// Its standard error, in `unit`, when known.
    pub std_error: Option<f64>,
    /// The unit label, e.g. `mrad/(N·m)`.
    pub unit: String,
}

/// What [`super::calibration_html`] draws besides the report.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Evidence {
    /// The identification poses' errors.
    pub identify: Option<SetErrors>,
    /// The validation poses' errors.
    pub validate: Option<SetErrors>,
    /// Residuals after calibration on the identification poses, by label (one label
    /// per target when the poses measure several targets; else one for all poses).
    pub residuals: Vec<(String, Vec<Vector3<f64>>)>,
    /// Joint compliance estimates; the section is left out when empty.
    pub compliance: Vec<ComplianceRow>,
}

impl Evidence {
    /// The errors of the nominal and the calibrated model of `cal` on the poses given
    /// (at the joints as they stand under gravity when `cal` estimated compliance); the
    /// residuals take one label per target when the poses measure several, else
    /// `"all poses"`.
    pub fn new(
        chain: &Chain,
        cal: &Calibration,
        identify: Option<&PoseSet>,
        validate: Option<&PoseSet>,
    ) -> Evidence {
        let before = chain.kinematics(cal.nominal.as_slice());
        let after = chain.kinematics(cal.params.as_slice());
        let deflect = |params: &[f64], p: &PoseSet| match &cal.compliance {
            Some(m) => m.deflect_poses(chain, params, p),
            None => p.clone(),
        };
        let set = |p: &PoseSet| SetErrors {
            file: p.file.clone(),
            before: PoseErrors::of(&before, &deflect(cal.nominal.as_slice(), p)).measured,
            after: PoseErrors::of(&after, &deflect(cal.params.as_slice(), p)).measured,
        };
        let residuals = match identify {
            Some(p) if p.targets().len() > 1 => {
                let after = set(p).after;
                p.targets()
                    .iter()
                    .enumerate()
                    .map(|(k, name)| {
                        let rows = (0..p.len())
                            .filter(|&i| p.target_of(i) == k)
                            .map(|i| after[i])
                            .collect();
                        (format!("target {name}"), rows)
                    })
                    .collect()
            }
            Some(p) => vec![("all poses".to_string(), set(p).after)],
            None => Vec::new(),
        };
        Evidence {
            identify: identify.map(set),
            validate: validate.map(set),
            residuals,
            compliance: Vec::new(),
        }
    }
}

/// Error norms in millimetres.
pub(crate) fn norms_mm(v: &[Vector3<f64>]) -> Vec<f64> {
    v.iter().map(|e| e.norm() * 1e3).collect()
}
