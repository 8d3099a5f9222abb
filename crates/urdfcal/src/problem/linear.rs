//! The paper's linear position model (eq. 9): with every orientation fixed, the tool
//! position is affine in the joint-origin translations and the tool point,
//! `p(q) = H(q) x + d(q)`.
//!
//! `H(q)` is exactly the position Jacobian's columns for the chosen parameters (they do
//! not depend on those parameters), and `d(q) = p(q; x₀) − H(q) x₀` for any `x₀`.

use crate::data::PoseSet;
use crate::estimate::{EstimateError, LinearSystem};
use crate::model::{Chain, Params};
use nalgebra::{DMatrix, DVector, Matrix3xX};

/// Stacks `z_k = H_k x + d_k + v_k` over the poses, for the parameters `selected`
/// (full-vector indices, all translations or the tool point) around `params`.
/// With `row_sigma = Some(σ)` the system carries per-row sigmas (the poses file's
/// `sigma` column, else `σ`: [`PoseSet::sigmas`]), which a Kalman filter then uses
/// instead of its `R`.
pub fn linear_system(
    chain: &Chain,
    params: &Params,
    selected: &[usize],
    poses: &PoseSet,
    row_sigma: Option<f64>,
) -> Result<LinearSystem, EstimateError> {
    let n = poses.len();
    let kin = chain.kinematics(params.as_slice());
    let mut jac = Matrix3xX::zeros(params.len());
    let mut h = DMatrix::zeros(3 * n, selected.len());
    let mut d = DVector::zeros(3 * n);
    let mut z = DVector::zeros(3 * n);
    let mut sig = DVector::zeros(3 * n);
    let x0: DVector<f64> = params.select(selected);
    let sigma = poses.sigmas(row_sigma.unwrap_or(1.0));
    for i in 0..n {
        let p = kin.position_jacobian(poses.joints(i), &mut jac);
        for (c, &s) in selected.iter().enumerate() {
            for r in 0..3 {
                h[(3 * i + r, c)] = jac[(r, s)];
            }
        }
        let hx = h.rows(3 * i, 3) * &x0;
        let s = sigma[i];
        for r in 0..3 {
            d[3 * i + r] = p[r] - hx[r];
            z[3 * i + r] = poses.measured[i][r];
            sig[3 * i + r] = s;
        }
    }
    let sys = LinearSystem::uniform(h, d, z, 3)?;
    match row_sigma {
        Some(_) => sys.with_row_sigma(sig),
        None => Ok(sys),
    }
}
