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
        3
    }

    fn measured(&self, step: usize, mut z: DVectorViewMut<'_, f64>) {
        z.copy_from(&self.points.poses().measured[step]);
    }

    fn predict(
        &self,
        x: &DVector<f64>,
        step: usize,
        mut h: DVectorViewMut<'_, f64>,
        jac: DMatrixViewMut<'_, f64>,
    ) {
        let kept = self.problem.kept();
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
        }
        self.row_sigma
    }
}
