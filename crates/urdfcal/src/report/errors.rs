//! Position errors of a model on a set of poses.

use super::ErrorStats;
use crate::data::PoseSet;
use crate::model::Kinematics;
use nalgebra::Vector3;
use serde::Serialize;

/// Per-pose errors `p_model(q) − p_measured` (and against the truth when known).
#[derive(Debug, Clone, PartialEq)]
pub struct PoseErrors {
    /// `p_model(q_i) − p_measured,i` per pose, in the measurement frame (m).
    pub measured: Vec<Vector3<f64>>,
    /// `p_model(q_i) − p_true,i` per pose (m), when the poses carry the noise-free
    /// positions (simulated data).
    pub truth: Option<Vec<Vector3<f64>>>,
}

/// Summary statistics against the measurements and, when known, the truth.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct ErrorSummary {
    /// Statistics of the errors against the measured positions.
    pub vs_measured: ErrorStats,
    /// Statistics of the errors against the noise-free positions, when known.
    pub vs_truth: Option<ErrorStats>,
}

impl PoseErrors {
    /// Errors of the model `kin` on `poses`.
    pub fn of(kin: &Kinematics, poses: &PoseSet) -> PoseErrors {
        let mut model = vec![Vector3::zeros(); poses.len()];
        if poses.targets().is_empty() {
            kin.tool_positions(&poses.q, &mut model);
        } else {
            for (i, m) in model.iter_mut().enumerate() {
                *m = kin.target_position(poses.joints(i), poses.target_of(i));
            }
        }
        let measured = model
            .iter()
            .zip(&poses.measured)
            .map(|(m, z)| m - z)
            .collect();
        let truth = poses
            .truth
            .as_ref()
            .map(|t| model.iter().zip(t).map(|(m, z)| m - z).collect());
        PoseErrors { measured, truth }
    }

    /// Statistics of the error norms.
    pub fn summary(&self) -> ErrorSummary {
        ErrorSummary {
            vs_measured: ErrorStats::of_vectors(&self.measured),
            vs_truth: self.truth.as_ref().map(ErrorStats::of_vectors),
        }
    }
}
