//! The estimation bound of the full model: geometry and joint compliance estimated from
//! points whose covariance includes the joint-side noise.
//!
//! The model predicts the tool point at the recorded joint vector `q` as
//! `p(θ, q − c ∘ g(q))`. Per pose `i` the columns of the Jacobian `A_i` are the
//! position Jacobian of the kept geometry parameters and, per compliance `c_j`,
//! `∂p/∂c_j = −(∂p/∂q_j) g_j(q)` (to first order at the truth; `∂p/∂q_j` is the
//! column of joint `j`'s offset). Joint-side noise `δq ~ N(0, diag(v))` (quantisation
//! `Δ²/12`, jitter `σ_j²`, backlash `b²/4` taken as noise of random sign) reaches the
//! point as `J_q δq`, so the measurement covariance is
//!
//! ```text
//! Σ_i = σ_i² I + J_q,i diag(v) J_q,iᵀ
//! I   = Σ_i A_iᵀ Σ_i⁻¹ A_i,     C = I⁺   (as in `information`, rank threshold BOUND_RANK_TOL)
//! ```
//!
//! On a validation pose the error of the best estimate against the true point (which
//! moved with the joint noise) is `N(0, A_v C A_vᵀ + J_q,v diag(v) J_q,vᵀ)`, against the
//! measurement `σ_v² I` more; the bound is the mean of the expected norms
//! ([`super::expected_norm`]). With `v = 0` and no compliance it equals
//! [`super::estimation_bound`].

use super::{Bound, Information, BOUND_RANK_TOL};
use crate::data::PoseSet;
use crate::model::{Chain, Params};
use nalgebra::{DMatrix, Matrix3, Matrix3xX};

/// The joint side of the full model.
#[derive(Debug, Clone, Copy)]
pub struct JointSide<'a> {
    /// Joint-side noise variance per chain joint (rad²).
    pub variance: &'a [f64],
    /// Whether the compliance `c_j` of each joint is estimated.
    pub compliance: &'a [bool],
}

/// Builds the 3 × (kept + compliant) Jacobian and the joint Jacobian at pose `q`.
#[allow(clippy::too_many_arguments)]
fn jacobians(
    kin: &crate::model::Kinematics,
    layout: crate::model::Layout,
    kept: &[usize],
    side: &JointSide<'_>,
    torques: &mut dyn FnMut(&[f64], &mut [f64]),
    q: &[f64],
    full: &mut Matrix3xX<f64>,
    g: &mut [f64],
) -> (DMatrix<f64>, Matrix3xX<f64>) {
    let dof = q.len();
    kin.position_jacobian(q, full);
    torques(q, g);
    let n_c = side.compliance.iter().filter(|&&b| b).count();
    let mut a = DMatrix::zeros(3, kept.len() + n_c);
    for (c, &s) in kept.iter().enumerate() {
        a.set_column(c, &full.column(s));
    }
    let mut jq = Matrix3xX::zeros(dof);
    for j in 0..dof {
        jq.set_column(j, &full.column(layout.offset(j)));
    }
    let mut c = kept.len();
    for (j, (&on, &gj)) in side.compliance.iter().zip(g.iter()).enumerate() {
        if on {
            a.set_column(c, &(-jq.column(j) * gj));
            c += 1;
        }
    }
    (a, jq)
}

fn joint_cov(jq: &Matrix3xX<f64>, v: &[f64]) -> Matrix3<f64> {
    let mut m = Matrix3::zeros();
    for (j, &vj) in v.iter().enumerate() {
        m += jq.column(j) * jq.column(j).transpose() * vj;
    }
    m
}

/// The full model's bound (module docs) of the geometry parameters `kept` and the
/// compliances of `side`, at `params` (normally the truth), `torques(q, out)` the
/// gravity torques at a recorded joint vector; σ per pose the file's, else `sigma_m`.
/// `None` without identification poses or parameters.
#[allow(clippy::too_many_arguments)]
pub fn full_model_bound(
    chain: &Chain,
    params: &Params,
    kept: &[usize],
    side: &JointSide<'_>,
    torques: &mut dyn FnMut(&[f64], &mut [f64]),
    identify: &PoseSet,
    validate: &PoseSet,
    sigma_m: f64,
) -> Option<Bound> {
    let n_c = side.compliance.iter().filter(|&&b| b).count();
    let n = kept.len() + n_c;
    if identify.is_empty() || n == 0 {
        return None;
    }
    let kin = chain.kinematics(params.as_slice());
    let layout = chain.layout();
    let mut full = Matrix3xX::zeros(params.len());
    let mut g = vec![0.0; chain.dof()];
    let mut info = DMatrix::<f64>::zeros(n, n);
    for i in 0..identify.len() {
        let q = identify.joints(i);
        let (a, jq) = jacobians(&kin, layout, kept, side, torques, q, &mut full, &mut g);
        let s = identify.sigma_of(i, sigma_m);
        let cov = Matrix3::identity() * s * s + joint_cov(&jq, side.variance);
        let inv = cov.try_inverse()?;
        let inv = DMatrix::from_fn(3, 3, |r, c| inv[(r, c)]);
        info += a.transpose() * inv * &a;
    }
    let c = Information::new(info).covariance(BOUND_RANK_TOL).matrix;
    Some(Bound::over_poses(validate, sigma_m, |i| {
        let q = validate.joints(i);
        let (a, jq) = jacobians(&kin, layout, kept, side, torques, q, &mut full, &mut g);
        let p = &a * &c * a.transpose();
        Matrix3::from_fn(|r, k| p[(r, k)]) + joint_cov(&jq, side.variance)
    }))
}
