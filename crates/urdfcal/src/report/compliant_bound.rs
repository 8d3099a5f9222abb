//! The estimation bound of a compliant model ([`crate::model::compliance`]): the
//! bound of [`super::information`] with the compliant position Jacobian (the
//! compliance and payload columns included) on both the identification and the
//! validation poses.

use super::information::{Bound, Information, BOUND_RANK_TOL};
use crate::data::PoseSet;
use crate::model::{Chain, ComplianceModel, Params};
use nalgebra::{DMatrix, Matrix3, Matrix3xX};

/// [`super::estimation_bound`] for the compliant model `model`.
pub fn compliant_estimation_bound(
    chain: &Chain,
    params: &Params,
    kept: &[usize],
    identify: &PoseSet,
    validate: &PoseSet,
    sigma_m: f64,
    model: &ComplianceModel,
) -> Option<Bound> {
    if identify.is_empty() || kept.is_empty() {
        return None;
    }
    let kin = chain.kinematics(params.as_slice());
    let n = kept.len();
    let mut jac = Matrix3xX::zeros(params.len());
    let mut js = DMatrix::<f64>::zeros(3, n);
    let mut select = |q: &[f64], w: f64, js: &mut DMatrix<f64>| {
        model.position_jacobian(&kin, params.as_slice(), q, &mut jac);
        for (c, &s) in kept.iter().enumerate() {
            for k in 0..3 {
                js[(k, c)] = jac[(k, s)] * w;
            }
        }
    };
    let mut info = DMatrix::<f64>::zeros(n, n);
    for i in 0..identify.len() {
        select(
            identify.joints(i),
            1.0 / identify.sigma_of(i, sigma_m),
            &mut js,
        );
        info.gemm_tr(1.0, &js, &js, 1.0);
    }
    let cov = Information::new(info).covariance(BOUND_RANK_TOL);
    Some(Bound::over_poses(validate, sigma_m, |i| {
        select(validate.joints(i), 1.0, &mut js);
        let sv = &js * &cov.matrix * js.transpose();
        Matrix3::from_fn(|r, c| sv[(r, c)])
    }))
}
