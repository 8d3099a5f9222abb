//! Measured joint axes as prior rows of the nonlinear fit.
//!
//! A sweep of joint `j` (all other joints still at the sweep's joint vector `q`) gives
//! the axis direction `d` in the measurement frame with a covariance `C` (rank 2, in the
//! plane orthogonal to `d`, from the plane fit; several targets combined). The model's
//! direction is the world joint axis
//!
//! ```text
//! z_j(x) = R_j(x, q) · a_j,   R_j the world rotation of joint j's frame
//! ```
//!
//! which does not depend on `q_j`. With `B = [e1 e2]` a tangent basis at `d`
//! ([`crate::axis::tangent_basis`]) and `Bᵀ C B = L Lᵀ`, the prior contributes the two
//! whitened rows `r = L⁻¹ Bᵀ (z_j − d) = L⁻¹ Bᵀ z_j` (`Bᵀ d = 0`).
//!
//! The derivatives of `z_j` are [`AxisGeometry::world_axis`]'s (stated in
//! [`crate::model::axis_jacobian`]).

use super::{BlockJacobian, Measurements, ModelAt};
use crate::model::{AxisGeometry, Chain};
use nalgebra::{DVectorViewMut, Isometry3, Matrix2, Matrix2x3, Matrix3, Matrix3xX, Unit, Vector3};
use std::cell::RefCell;

/// One measured axis, ready to be a 2-row prior block.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisPrior {
    /// Joint index in the chain.
    pub joint: usize,
    /// Joint vector of the sweep (the swept joint's own value is irrelevant).
    pub q: Vec<f64>,
    /// Measured direction (measurement frame).
    pub direction: Unit<Vector3<f64>>,
    /// `L⁻¹ Bᵀ`: the whitening projection (2 x 3).
    pub(crate) whiten: Matrix2x3<f64>,
}

impl AxisPrior {
    /// A prior from a measured direction and its 3 x 3 covariance (rank 2, rad²);
    /// the tangent covariance's eigenvalues are floored at `min_std²`.
    pub fn new(
        joint: usize,
        q: Vec<f64>,
        direction: Unit<Vector3<f64>>,
        covariance: &Matrix3<f64>,
        min_std: f64,
    ) -> AxisPrior {
        let (e1, e2) = crate::axis::tangent_basis(&direction);
        let b = Matrix2x3::from_rows(&[e1.transpose(), e2.transpose()]);
        let ct: Matrix2<f64> = b * covariance * b.transpose();
        let ct = 0.5 * (ct + ct.transpose());
        // Floor the eigenvalues: noise-free fits give a zero covariance.
        let eig = ct.symmetric_eigen();
        let floor = min_std * min_std;
        let mut inv_sqrt = Matrix2::zeros();
        for k in 0..2 {
            let v = eig.eigenvalues[k].max(floor);
            let u = eig.eigenvectors.column(k);
            inv_sqrt += u * u.transpose() / v.sqrt();
        }
        // Any W with WᵀW = (Bᵀ C B)⁻¹ whitens; the symmetric inverse square root is one.
        AxisPrior {
            joint,
            q,
            direction,
            whiten: inv_sqrt * b,
        }
    }
}

thread_local! {
    static SCRATCH: RefCell<(Matrix3xX<f64>, Vec<Isometry3<f64>>)> =
        RefCell::new((Matrix3xX::zeros(0), Vec::new()));
}

/// Measured joint axes as a measurement kind: one 2-row block per prior.
#[derive(Debug, Clone)]
pub struct AxisPriors<'a> {
    priors: &'a [AxisPrior],
    geometry: AxisGeometry<'a>,
}

impl<'a> AxisPriors<'a> {
    /// The priors of `chain`.
    pub fn new(chain: &'a Chain, priors: &'a [AxisPrior]) -> AxisPriors<'a> {
        AxisPriors {
            priors,
            geometry: AxisGeometry::new(chain),
        }
    }

    /// The priors.
    pub fn priors(&self) -> &'a [AxisPrior] {
        self.priors
    }
}

impl Measurements for AxisPriors<'_> {
    fn kind(&self) -> &'static str {
        "axis priors"
    }

    fn n_blocks(&self) -> usize {
        self.priors.len()
    }

    fn block_rows(&self, _block: usize) -> usize {
        2
    }

    fn check(&self, chain: &Chain) -> Result<(), String> {
        let dof = chain.dof();
        match self
            .priors
            .iter()
            .find(|p| p.joint >= dof || p.q.len() != dof)
        {
            Some(p) => Err(format!(
                "an axis prior names joint {} with {} joint values; the chain has {dof} joints",
                p.joint,
                p.q.len()
            )),
            None => Ok(()),
        }
    }

    fn eval(
        &self,
        model: &ModelAt<'_>,
        block: usize,
        mut r: DVectorViewMut<'_, f64>,
        jac: Option<BlockJacobian<'_>>,
    ) {
        let prior = &self.priors[block];
        SCRATCH.with(|s| {
            let (full_jac, frames) = &mut *s.borrow_mut();
            let z = self.geometry.world_axis(
                model.kin,
                model.params,
                &prior.q,
                prior.joint,
                frames,
                jac.is_some().then_some(full_jac),
            );
            let rz = prior.whiten * z;
            r[0] = rz[0];
            r[1] = rz[1];
            if let Some(BlockJacobian { kept, mut jac }) = jac {
                for (c, &idx) in kept.iter().enumerate() {
                    let col = prior.whiten * full_jac.column(idx);
                    jac[(0, c)] = col[0];
                    jac[(1, c)] = col[1];
                }
            }
        })
    }
}
