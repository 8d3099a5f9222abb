//! From the information of the data to the estimation bound: one API.
//!
//! 1. **Information.** With whitened residuals `r_b = W_b (h_b(x) − z_b)` the Fisher
//!    information of the estimated parameters is `I = Σ_b J_bᵀ J_b` (`J_b = ∂r_b/∂x`):
//!    [`Information::of_problem`] for any [`Problem`], [`Information::of_points`] for
//!    measured points alone (`I = Σ_i J_iᵀ J_i / σ_i²`).
//! 2. **Covariance.** `C = I⁺`, the pseudo-inverse by the SVD of the column-scaled
//!    `D I D` (`D = diag(1/√I_kk)`, so the threshold is invariant to units), eigenvalues
//!    `≤ rank_tol² · max` dropped: [`Information::covariance`], with its rank. For full
//!    rank this is `I⁻¹`, the Cramér–Rao bound of an unbiased estimator; a direction the
//!    data do not see gets no variance instead of making the bound undefined.
//!    [`Information::std_errors`] gives `√diag` of the pseudo-inverse of a subset of the
//!    parameters, infinite for a parameter with a share in a null direction.
//! 3. **Bound on poses.** At a validation pose with Jacobian `J_v` the predicted
//!    position error is `N(0, J_v C J_vᵀ)`: its expected norm ([`expected_norm`]),
//!    averaged over the validation poses, is the bound against the truth; with the
//!    measurement noise `σ² I` added, the bound against the measurements
//!    ([`Covariance::bound`]).

use super::expected_norm;
use crate::data::PoseSet;
use crate::linalg::svd;
use crate::model::{Chain, Params};
use crate::problem::{PointMeasurements, Problem};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix3xX};
use serde::{Deserialize, Serialize};

/// The relative rank threshold the bound uses (on singular values; `1e-16` on the
/// information's eigenvalues).
pub const BOUND_RANK_TOL: f64 = 1e-8;

/// The bound, metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bound {
    /// Mean over the validation poses of `E‖e‖` against the noise-free truth.
    pub vs_truth_mean_m: f64,
    /// The same against noisy measurements (σ² I added per pose).
    pub vs_measured_mean_m: f64,
}

impl Bound {
    /// The means over the poses of `validate` of `E‖e‖` ([`expected_norm`]) with the
    /// predicted position covariance `sv(i)` of pose `i` (against the truth) and with
    /// `sv(i) + σ_i² I` (against the measurements; σ per pose: the file's, else
    /// `sigma_m`). Both 0 without poses.
    pub(crate) fn over_poses(
        validate: &PoseSet,
        sigma_m: f64,
        mut sv: impl FnMut(usize) -> Matrix3<f64>,
    ) -> Bound {
        let (mut t, mut m) = (0.0, 0.0);
        for i in 0..validate.len() {
            let sv = sv(i);
            let s = validate.sigma_of(i, sigma_m);
            t += expected_norm(&sv);
            m += expected_norm(&(sv + Matrix3::identity() * s * s));
        }
        let k = validate.len().max(1) as f64;
        Bound {
            vs_truth_mean_m: t / k,
            vs_measured_mean_m: m / k,
        }
    }
}

/// The Fisher information of the estimated parameters (σ = 1 units: whitened rows).
#[derive(Debug, Clone, PartialEq)]
pub struct Information {
    matrix: DMatrix<f64>,
}

/// A covariance with the rank of the information it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Covariance {
    /// The covariance (the pseudo-inverse of the information).
    pub matrix: DMatrix<f64>,
    /// Rank of the information (equal to the dimension when every parameter is seen).
    pub rank: usize,
}

impl Information {
    /// From a symmetric positive semi-definite matrix.
    pub fn new(matrix: DMatrix<f64>) -> Information {
        Information { matrix }
    }

    /// `Σ_b w_b J_bᵀJ_b` of every block of `problem` at `x` (its kept parameters).
    pub fn of_problem(problem: &Problem<'_>, x: &DVector<f64>) -> Information {
        Information {
            matrix: problem.information(x),
        }
    }

    /// `Σ_i J_iᵀJ_i / σ_i²` of the measured points of `poses` for the parameters
    /// `kept` at `params` (σ per pose: the file's, else `sigma_m`).
    pub fn of_points(
        chain: &Chain,
        params: &Params,
        kept: &[usize],
        poses: &PoseSet,
        sigma_m: f64,
    ) -> Information {
        let kin = chain.kinematics(params.as_slice());
        let points = PointMeasurements::new(poses, poses.sigmas(sigma_m));
        let n = kept.len();
        let mut matrix = DMatrix::<f64>::zeros(n, n);
        let rows = points.rows();
        let mut js = DMatrix::<f64>::zeros(rows, n);
        for i in 0..poses.len() {
            let w = 1.0 / points.sigma()[i];
            let view = js.view_mut((0, 0), (rows, n));
            match poses.sigma_rot_of(i) {
                // Measured orientations: the 6-D rows (problem::orientation).
                Some(s_rot) => {
                    points.pose_residual(&kin, i, w, 1.0 / s_rot, Some((kept, view)));
                }
                None => {
                    points.position(&kin, i, w, Some((kept, view)));
                }
            }
            matrix.gemm_tr(1.0, &js, &js, 1.0);
        }
        Information { matrix }
    }

    /// The matrix.
    pub fn matrix(&self) -> &DMatrix<f64> {
        &self.matrix
    }

    /// `I⁺` by the column-scaled SVD (see the module docs), with its rank.
    pub fn covariance(&self, rank_tol: f64) -> Covariance {
        let info = &self.matrix;
        let k = info.nrows();
        let d = scale(info);
        let scaled = DMatrix::from_fn(k, k, |r, c| info[(r, c)] * d[r] * d[c]);
        let dec = svd(&scaled);
        let smax = dec.singular_values.iter().copied().fold(0.0, f64::max);
        let mut inv = DMatrix::zeros(k, k);
        let mut rank = 0;
        for (s_idx, s) in dec.singular_values.iter().enumerate() {
            if *s > rank_tol * rank_tol * smax {
                let v = dec.v.column(s_idx);
                inv += v * v.transpose() / *s;
                rank += 1;
            }
        }
        Covariance {
            matrix: DMatrix::from_fn(k, k, |r, c| inv[(r, c)] * d[r] * d[c]),
            rank,
        }
    }

    /// Standard errors `√diag (I_SS)⁺` of the parameters at positions `set` (rows of
    /// the information) when only they are estimated; infinite for a parameter with a
    /// share in a direction the data do not see.
    pub fn std_errors(&self, set: &[usize], rank_tol: f64) -> Vec<f64> {
        let info = &self.matrix;
        let k = set.len();
        let sub = DMatrix::from_fn(k, k, |r, c| info[(set[r], set[c])]);
        let d = scale(&sub);
        let scaled = DMatrix::from_fn(k, k, |r, c| sub[(r, c)] * d[r] * d[c]);
        let dec = svd(&scaled);
        let smax = dec.singular_values.iter().copied().fold(0.0, f64::max);
        (0..k)
            .map(|i| {
                if d[i] == 0.0 {
                    return f64::INFINITY;
                }
                // (info)⁺ = D V Σ⁺ Vᵀ D (symmetric positive semi-definite: U = V).
                let mut v = 0.0;
                for (s_idx, s) in dec.singular_values.iter().enumerate() {
                    if *s > rank_tol * rank_tol * smax {
                        v += dec.v[(i, s_idx)].powi(2) / s;
                    } else if dec.v[(i, s_idx)].abs() > 1e-6 {
                        // A null direction: no information at all along it.
                        return f64::INFINITY;
                    }
                }
                v.sqrt() * d[i]
            })
            .collect()
    }
}

/// `1/√I_kk` (0 for a parameter without information).
fn scale(info: &DMatrix<f64>) -> Vec<f64> {
    (0..info.nrows())
        .map(|i| {
            let v = info[(i, i)];
            if v > 0.0 {
                1.0 / v.sqrt()
            } else {
                0.0
            }
        })
        .collect()
}

impl Covariance {
    /// Whether every parameter is determined (rank = dimension).
    pub fn is_full_rank(&self) -> bool {
        self.rank == self.matrix.nrows()
    }

    /// Standard errors `√diag C`.
    pub fn std_errors(&self) -> DVector<f64> {
        self.matrix.diagonal().map(|v| v.max(0.0).sqrt())
    }

    /// The covariance (of the parameters `kept` at `params`) propagated to the poses of
    /// `validate`: the mean expected error norm against the truth and, with σ² I added
    /// (σ per pose: the file's, else `sigma_m`), against the measurements.
    pub fn bound(
        &self,
        chain: &Chain,
        params: &Params,
        kept: &[usize],
        validate: &PoseSet,
        sigma_m: f64,
    ) -> Bound {
        let kin = chain.kinematics(params.as_slice());
        let n = kept.len();
        let mut jac = Matrix3xX::zeros(params.len());
        let mut js = Matrix3xX::<f64>::zeros(n);
        Bound::over_poses(validate, sigma_m, |i| {
            kin.target_jacobian(validate.joints(i), validate.target_of(i), &mut jac);
            for (c, &s) in kept.iter().enumerate() {
                js.set_column(c, &jac.column(s));
            }
            &js * &self.matrix * js.transpose()
        })
    }
}

/// The estimation bound of the parameters `kept` at `params` (normally the truth)
/// from the measured points of `identify`, on the poses of `validate`: the three steps
/// of the module docs with [`BOUND_RANK_TOL`]. `None` without poses or parameters.
pub fn estimation_bound(
    chain: &Chain,
    params: &Params,
    kept: &[usize],
    identify: &PoseSet,
    validate: &PoseSet,
    sigma_m: f64,
) -> Option<Bound> {
    if identify.is_empty() || kept.is_empty() {
        return None;
    }
    let cov =
        Information::of_points(chain, params, kept, identify, sigma_m).covariance(BOUND_RANK_TOL);
    Some(cov.bound(chain, params, kept, validate, sigma_m))
}
