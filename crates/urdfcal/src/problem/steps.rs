//! The point measurements of a [`Problem`] as the steps of an extended Kalman filter:
//! `z_i = p(q_i; x) + v_i`, in file order.

use super::{PointMeasurements, Problem};
use crate::estimate::ekf::MeasurementModel;
use crate::estimate::lm::LeastSquaresProblem;
use nalgebra::{DMatrixViewMut, DVector, DVectorViewMut};

/// The poses of a [`Problem`] as EKF steps (its other measurement kinds are not used).
pub struct PoseSteps<'p, 'a> {
    /// The problem (for the parameters and the kinematics cache).
    pub problem: &'p Problem<'a>,
    /// The poses.
    pub points: &'p PointMeasurements<'a>,
    /// Give each pose its own σ (`R = σ_i² I`); else the filter's `R`.
    pub row_sigma: bool,
}

impl MeasurementModel for PoseSteps<'_, '_> {
    fn n_params(&self) -> usize {
        self.problem.n_params()
    }

    fn n_steps(&self) -> usize {
        self.points.poses().len()
    }

    fn rows(&self, _step: usize) -> usize {
        self.points.rows()
    }

    /// The measured point; with orientations, rows 3..6 are 0 and the prediction is
    /// the orientation residual `Log(R_mᵀ R_p)` ([`super::orientation`]).
    fn measured(&self, step: usize, mut z: DVectorViewMut<'_, f64>) {
        z.fill(0.0);
        z.rows_mut(0, 3)
            .copy_from(&self.points.poses().measured[step]);
    }

    fn predict(
        &self,
        x: &DVector<f64>,
        step: usize,
        mut h: DVectorViewMut<'_, f64>,
        jac: DMatrixViewMut<'_, f64>,
    ) {
        let kept = self.problem.kept();
        if self.points.rows() == 6 {
            let e = self.problem.with_kin(x.as_slice(), |kin, _| {
                self.points
                    .pose_residual(kin, step, 1.0, 1.0, Some((kept, jac)))
            });
            let z = &self.points.poses().measured[step];
            for k in 0..3 {
                h[k] = e[k] + z[k];
                h[k + 3] = e[k + 3];
            }
            return;
        }
        let p = self.problem.with_kin(x.as_slice(), |kin, full| {
            self.points
                .position_at(kin, full, step, 1.0, Some((kept, jac)))
        });
        for k in 0..3 {
            h[k] = p[k];
        }
    }

    fn row_sigma(&self, step: usize, sigma: &mut [f64]) -> bool {
        if self.row_sigma {
            sigma.fill(self.points.sigma()[step]);
            if let Some(s) = self.points.poses().sigma_rot_of(step) {
                sigma[3..].fill(s);
            }
        }
        self.row_sigma
    }
}
