//! Per-target statistics and the orientation part of a 6-D fit.
//!
//! With several targets per pose ([`crate::model::targets`]) the position errors of
//! [`PoseErrors`] are split by target: [`per_target`] gives each target's statistics
//! (against the measurements and, when known, the truth) next to those over all rows.
//! With measured orientations, [`orientation_errors`] gives the angle
//! `|Log(R_mᵀ R_p)|` per row (radians) and [`orientation_chi2`] its whitened square.

use super::{ErrorStats, ErrorSummary, PoseErrors};
use crate::data::PoseSet;
use crate::model::Kinematics;
use crate::problem::orientation::rotation_residual;
use serde::{Deserialize, Serialize};

/// The statistics of one target's rows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TargetSummary {
    /// The target's name.
    pub target: String,
    /// Rows (poses at which it was measured).
    pub rows: usize,
    /// Its errors.
    #[serde(flatten)]
    pub summary: ErrorSummary,
}

/// The errors of `errors` (rows of `poses`) split by target; empty without targets.
pub fn per_target(poses: &PoseSet, errors: &PoseErrors) -> Vec<TargetSummary> {
    poses
        .targets()
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let rows: Vec<usize> = (0..poses.len())
                .filter(|&i| poses.target_of(i) == k)
                .collect();
            let pick = |v: &Vec<nalgebra::Vector3<f64>>| rows.iter().map(|&i| v[i]).collect();
            let sub = PoseErrors {
                measured: pick(&errors.measured),
                truth: errors.truth.as_ref().map(pick),
            };
            TargetSummary {
                target: name.clone(),
                rows: rows.len(),
                summary: sub.summary(),
            }
        })
        .collect()
}

/// `|Log(R_mᵀ R_p)|` per row (radians), when `poses` carry orientations.
pub fn orientation_errors(kin: &Kinematics, poses: &PoseSet) -> Option<Vec<f64>> {
    let meas = poses.orientations()?;
    Some(
        (0..poses.len())
            .map(|i| {
                let r = kin
                    .world_from_tip_matrix(poses.joints(i))
                    .rotation
                    .into_inner();
                rotation_residual(&meas[i].to_rotation_matrix().into_inner(), &r)
                    .0
                    .norm()
            })
            .collect(),
    )
}

/// Statistics of the orientation errors (radians), when `poses` carry orientations.
pub fn orientation_stats(kin: &Kinematics, poses: &PoseSet) -> Option<ErrorStats> {
    orientation_errors(kin, poses).map(|e| ErrorStats::of_norms(&e))
}

/// `‖Log(R_mᵀ R_p)‖² / sigma_rot²` of row `i`; 0 without orientations.
pub fn orientation_chi2(kin: &Kinematics, poses: &PoseSet, i: usize) -> f64 {
    match (poses.orientations(), poses.sigma_rot_of(i)) {
        (Some(meas), Some(s)) => {
            let r = kin
                .world_from_tip_matrix(poses.joints(i))
                .rotation
                .into_inner();
            let e = rotation_residual(&meas[i].to_rotation_matrix().into_inner(), &r).0;
            e.norm_squared() / (s * s)
        }
        _ => 0.0,
    }
}

/// One target's errors before and after a calibration (a report's
/// `identify.per_target` / `validate.per_target`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TargetBeforeAfter {
    /// The target's name.
    pub target: String,
    /// Rows of the target.
    pub rows: usize,
    /// Errors of the nominal model.
    pub before: ErrorSummary,
    /// Errors of the calibrated model.
    pub after: ErrorSummary,
}

/// Orientation errors `|Log(R_mᵀ R_p)|` over the rows (radians).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrientationStats {
    /// Rows.
    pub n: usize,
    /// Mean angle (rad).
    pub mean_rad: f64,
    /// Largest angle (rad).
    pub max_rad: f64,
    /// Root mean square angle (rad).
    pub rms_rad: f64,
}

/// Orientation errors before and after a calibration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrientationBeforeAfter {
    /// Of the nominal model.
    pub before: OrientationStats,
    /// Of the calibrated model.
    pub after: OrientationStats,
}

fn orientation_summary(kin: &Kinematics, poses: &PoseSet) -> Option<OrientationStats> {
    let s = orientation_stats(kin, poses)?;
    Some(OrientationStats {
        n: s.n,
        mean_rad: s.mean_m,
        max_rad: s.max_m,
        rms_rad: s.rms_m,
    })
}

/// Per-target errors of `poses` under the models `before` and `after` (empty without
/// targets).
pub fn targets_before_after(
    before: &Kinematics,
    after: &Kinematics,
    poses: &PoseSet,
) -> Vec<TargetBeforeAfter> {
    let b = per_target(poses, &PoseErrors::of(before, poses));
    let a = per_target(poses, &PoseErrors::of(after, poses));
    b.into_iter()
        .zip(a)
        .map(|(b, a)| TargetBeforeAfter {
            target: b.target,
            rows: b.rows,
            before: b.summary,
            after: a.summary,
        })
        .collect()
}

/// Orientation errors of `poses` under `before` and `after`, when they carry orientations.
pub fn orientation_before_after(
    before: &Kinematics,
    after: &Kinematics,
    poses: &PoseSet,
) -> Option<OrientationBeforeAfter> {
    Some(OrientationBeforeAfter {
        before: orientation_summary(before, poses)?,
        after: orientation_summary(after, poses)?,
    })
}
