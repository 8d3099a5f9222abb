//! Every sweep of a sweeps file for a chain: one axis fit per sweep ([`fit_axis`]),
//! the targets of each joint combined ([`combine`], weighted by each fit's
//! covariance), and, for the screw-axis method, the joint frames' orientations
//! ([`orient`](super::orient)).

use super::combine::{combine, Agreement, AxisEstimate};
use super::error::AxisError;
use super::fit::{fit_axis, AxisFit, AxisFitOptions};
use super::orient::{orientations_from_axes, AxisCorrection, MeasuredAxis, OrientError};
use crate::data::SweepSet;
use crate::model::{Chain, Motion, Params};
use serde::{Deserialize, Serialize};

/// The fit of one sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepFit {
    /// The swept joint.
    pub joint: String,
    /// The reflector, when the file names several.
    pub target: Option<String>,
    /// The fit.
    pub fit: AxisFit,
}

/// One swept joint's measured axis: its targets combined.
#[derive(Debug, Clone, PartialEq)]
pub struct JointMeasurement {
    /// Index of the joint in the chain.
    pub joint: usize,
    /// Direction (measurement frame) with its covariance, targets combined.
    pub estimate: AxisEstimate,
    /// Agreement of the targets, when there were several.
    pub agreement: Option<Agreement>,
    /// The joint vector recorded during the sweep (the other joints do not move).
    pub q: Vec<f64>,
}

/// Every sweep's fit, each swept joint's combined axis (chain order), and the revolute
/// joints without a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepAxes {
    /// One fit per sweep, in file order.
    pub fits: Vec<SweepFit>,
    /// One measurement per swept joint, in chain order.
    pub joints: Vec<JointMeasurement>,
    /// Revolute joints without a sweep.
    pub unswept: Vec<String>,
}

/// The measured axis of one joint (several targets combined) and what it did to the
/// joint frame's orientation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointAxis {
    /// The joint.
    pub joint: String,
    /// Direction in the measurement frame.
    pub direction: [f64; 3],
    /// Agreement of the targets, when there were several.
    pub agreement: Option<Agreement>,
    /// The orientation correction.
    pub correction: AxisCorrection,
}

/// Errors of the axis stage on a sweeps file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// The file's joint columns are another chain's.
    #[error("{file}: the sweeps' joint columns are not the chain's joints")]
    OtherChain {
        /// The sweeps file.
        file: String,
    },
    /// One sweep could not be fitted.
    #[error("{file}: the sweep of joint '{joint}'{target}: {source}")]
    Fit {
        /// The sweeps file.
        file: String,
        /// The swept joint.
        joint: String,
        /// ` (target 'name')`, or empty.
        target: String,
        /// Why.
        source: AxisError,
    },
    /// The targets of one joint disagree.
    #[error("joint '{joint}': the sweeps of its targets disagree or cannot be combined: {source}")]
    Combine {
        /// The joint.
        joint: String,
        /// Why.
        source: AxisError,
    },
    /// The measured axes could not be turned into orientations.
    #[error(transparent)]
    Orient(#[from] OrientError),
}

/// Fits every sweep of `sweeps` and combines the targets of each joint (weighted by
/// each fit's covariance).
pub fn fit_sweeps(
    chain: &Chain,
    sweeps: &SweepSet,
    opts: &AxisFitOptions,
) -> Result<SweepAxes, SweepError> {
    if sweeps
        .joint_names
        .iter()
        .map(String::as_str)
        .ne(chain.joint_names())
    {
        return Err(SweepError::OtherChain {
            file: sweeps.file.clone(),
        });
    }
    let dof = chain.dof();
    let mut fits = Vec::with_capacity(sweeps.sweeps.len());
    for s in &sweeps.sweeps {
        let fit = fit_axis(&s.points, Some(&s.angles), opts).map_err(|e| SweepError::Fit {
            file: sweeps.file.clone(),
            joint: s.joint.clone(),
            target: s
                .target
                .as_ref()
                .map(|t| format!(" (target '{t}')"))
                .unwrap_or_default(),
            source: e,
        })?;
        fits.push(SweepFit {
            joint: s.joint.clone(),
            target: s.target.clone(),
            fit,
        });
    }
    let mut joints = Vec::new();
    for (j, cj) in chain.joints.iter().enumerate() {
        let mine: Vec<usize> = (0..fits.len())
            .filter(|&k| fits[k].joint == cj.name)
            .collect();
        let Some(&first) = mine.first() else { continue };
        let (estimate, agreement) = if mine.len() == 1 {
            (fits[first].fit.estimate(), None)
        } else {
            let est: Vec<_> = mine.iter().map(|&k| fits[k].fit.estimate()).collect();
            let c = combine(&est).map_err(|e| SweepError::Combine {
                joint: cj.name.clone(),
                source: e,
            })?;
            (c.axis, Some(c.agreement))
        };
        // The fits are in file order, one per sweep: `first` is this joint's first sweep.
        let sweep = &sweeps.sweeps[first];
        joints.push(JointMeasurement {
            joint: j,
            estimate,
            agreement,
            q: sweep.joints(0, dof).to_vec(),
        });
    }
    let unswept = chain
        .joints
        .iter()
        .filter(|cj| cj.motion == Motion::Revolute)
        .filter(|cj| !sweeps.sweeps.iter().any(|s| s.joint == cj.name))
        .map(|cj| cj.name.clone())
        .collect();
    Ok(SweepAxes {
        fits,
        joints,
        unswept,
    })
}

/// The screw-axis method: corrects the orientations in `params` by walking the chain
/// with the measured axes of `measured` ([`fit_sweeps`]).
pub fn orient_joints(
    chain: &Chain,
    params: &mut Params,
    measured: &SweepAxes,
) -> Result<Vec<JointAxis>, SweepError> {
    let axes: Vec<MeasuredAxis> = measured
        .joints
        .iter()
        .map(|m| MeasuredAxis {
            joint: m.joint,
            direction: m.estimate.direction,
            q: m.q.clone(),
        })
        .collect();
    let corrections = orientations_from_axes(chain, params, &axes)?;
    Ok(corrections
        .into_iter()
        .zip(&measured.joints)
        .map(|(correction, m)| JointAxis {
            joint: correction.joint.clone(),
            direction: [
                m.estimate.direction.x,
                m.estimate.direction.y,
                m.estimate.direction.z,
            ],
            agreement: m.agreement.clone(),
            correction,
        })
        .collect())
}

/// [`fit_sweeps`] then [`orient_joints`].
pub fn measure_axes(
    chain: &Chain,
    params: &mut Params,
    sweeps: &SweepSet,
    opts: &AxisFitOptions,
) -> Result<(SweepAxes, Vec<JointAxis>), SweepError> {
    let measured = fit_sweeps(chain, sweeps, opts)?;
    let axes = orient_joints(chain, params, &measured)?;
    Ok((measured, axes))
}
