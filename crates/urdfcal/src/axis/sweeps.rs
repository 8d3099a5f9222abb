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

/// A sweep group that could not be used, and why (in words, with units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SkippedSweep {
    /// The swept joint.
    pub joint: String,
    /// The reflector, when the file names several.
    pub target: Option<String>,
    /// First and last line of the group's rows.
    pub lines: (usize, usize),
    /// Number of points.
    pub n_points: usize,
    /// Why the group was skipped.
    pub reason: String,
}

impl std::fmt::Display for SkippedSweep {
    /// `the sweep of 'j' (target 't', lines 2..9, 3 points) is skipped: reason`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the sweep of '{}' (", self.joint)?;
        if let Some(t) = &self.target {
            write!(f, "target '{t}', ")?;
        }
        write!(
            f,
            "lines {}..{}, {} points) is skipped: {}",
            self.lines.0, self.lines.1, self.n_points, self.reason
        )
    }
}

/// Every sweep's fit, each swept joint's combined axis (chain order), and the revolute
/// joints without a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepAxes {
    /// One fit per usable sweep, in file order.
    pub fits: Vec<SweepFit>,
    /// The sweep groups that could not be used (skipped, the others used).
    pub skipped: Vec<SkippedSweep>,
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
    /// No sweep group of the file can be used.
    #[error("{file}: no usable sweep: {}", list_skipped(.skipped))]
    NoUsableSweep {
        /// The sweeps file.
        file: String,
        /// Every group, with the reason it was skipped.
        skipped: Vec<SkippedSweep>,
    },
    /// The measured axes could not be turned into orientations.
    #[error(transparent)]
    Orient(#[from] OrientError),
}

/// What [`fit_each_sweep`] returns: each usable sweep's index in
/// [`SweepSet::sweeps`] with its fit, and the skipped groups.
pub type EachSweep = (Vec<(usize, AxisFit)>, Vec<SkippedSweep>);

fn list_skipped(skipped: &[SkippedSweep]) -> String {
    let shown: Vec<String> = skipped.iter().take(10).map(|s| s.to_string()).collect();
    let more = skipped.len().saturating_sub(10);
    if more > 0 {
        format!("{}; and {more} more", shown.join("; "))
    } else {
        shown.join("; ")
    }
}

/// Fits every sweep group of `sweeps` on its own, without a chain: a group that cannot
/// be used (another joint moving, fewer than 3 distinct points
/// ([`crate::data::Sweep::unusable`]), or any fit error but an invalid option: too few
/// points to estimate the noise, too short an arc, collinear points, ...) is skipped
/// with the reason and the rest is fitted. Returns the fits with the index of their
/// sweep, and the skipped groups. Errors: an invalid option; no usable group at all.
pub fn fit_each_sweep(sweeps: &SweepSet, opts: &AxisFitOptions) -> Result<EachSweep, SweepError> {
    let mut fits = Vec::with_capacity(sweeps.sweeps.len());
    let mut skipped = Vec::new();
    for (k, s) in sweeps.sweeps.iter().enumerate() {
        let reason = match s.unusable(&sweeps.joint_names) {
            Some(r) => r,
            None => match fit_axis(&s.points, Some(&s.angles), opts) {
                Ok(fit) => {
                    fits.push((k, fit));
                    continue;
                }
                Err(e @ AxisError::InvalidOption { .. }) => {
                    return Err(SweepError::Fit {
                        file: sweeps.file.clone(),
                        joint: s.joint.clone(),
                        target: s
                            .target
                            .as_ref()
                            .map(|t| format!(" (target '{t}')"))
                            .unwrap_or_default(),
                        source: e,
                    })
                }
                Err(e) => e.to_string(),
            },
        };
        skipped.push(SkippedSweep {
            joint: s.joint.clone(),
            target: s.target.clone(),
            lines: s.line_range(),
            n_points: s.len(),
            reason,
        });
    }
    if fits.is_empty() {
        return Err(SweepError::NoUsableSweep {
            file: sweeps.file.clone(),
            skipped,
        });
    }
    Ok((fits, skipped))
}

/// Fits every sweep of `sweeps` ([`fit_each_sweep`]: unusable groups are skipped and
/// listed in [`SweepAxes::skipped`]) and combines the targets of each joint (weighted
/// by each fit's covariance).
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
    let (fitted, skipped) = fit_each_sweep(sweeps, opts)?;
    let index: Vec<usize> = fitted.iter().map(|(k, _)| *k).collect();
    let fits: Vec<SweepFit> = fitted
        .into_iter()
        .map(|(k, fit)| SweepFit {
            joint: sweeps.sweeps[k].joint.clone(),
            target: sweeps.sweeps[k].target.clone(),
            fit,
        })
        .collect();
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
        // The fits are in file order: `first` is this joint's first usable sweep.
        let sweep = &sweeps.sweeps[index[first]];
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
        .filter(|cj| !fits.iter().any(|s| s.joint == cj.name))
        .map(|cj| cj.name.clone())
        .collect();
    Ok(SweepAxes {
        fits,
        skipped,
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
