//! One measured point per pose: the tool point `p(q_i; x)` against the measured `z_i`.
//!
//! Block `i` has the 3 rows `r_i = (p(q_i; x) − z_i) / σ_i` with Jacobian
//! [`Kinematics::position_jacobian`]`/ σ_i` (kept columns). The position always comes
//! from [`Kinematics::tool_position`], so residuals are bit-for-bit the same with and
//! without the Jacobian (the solver compares costs from both kinds of pass).
//!
//! With a `target` column, row `i`'s point is target `k_i`'s
//! ([`Kinematics::target_position`], its own tool slots). With measured orientations
//! the block has 6 rows: the position's 3 and the orientation residual of
//! [`super::orientation`] over `sigma_rot`.

//!
//! With a [`ComplianceModel`] ([`PointMeasurements::with_compliance`]) the position is
//! the compliant one, `p(q_i − C τ(q_i; x); x)`, and the Jacobian
//! [`ComplianceModel::position_jacobian`]'s (see [`crate::model::compliance`]).

use super::{BlockJacobian, Measurements, ModelAt};
use crate::data::PoseSet;
use crate::model::{Chain, ComplianceModel, Kinematics};
use nalgebra::{DMatrixViewMut, DVectorViewMut, Matrix3xX, Matrix6xX};
use std::cell::RefCell;

thread_local! {
    static JAC: RefCell<Matrix3xX<f64>> = RefCell::new(Matrix3xX::zeros(0));
    static JAC6: RefCell<Matrix6xX<f64>> = RefCell::new(Matrix6xX::zeros(0));
}

/// The measured tool points of a pose set, each with its σ (metres, per axis).
#[derive(Debug, Clone)]
pub struct PointMeasurements<'a> {
    poses: &'a PoseSet,
    sigma: Vec<f64>,
    weight: f64,
    compliance: Option<&'a ComplianceModel>,
}

impl<'a> PointMeasurements<'a> {
    /// `sigma`: one standard deviation per pose (metres, > 0; see
    /// [`PoseSet::sigmas`]).
    pub fn new(poses: &'a PoseSet, sigma: Vec<f64>) -> PointMeasurements<'a> {
        PointMeasurements {
            poses,
            sigma,
            weight: 1.0,
            compliance: None,
        }
    }

    /// The same with the joints deflecting under gravity ([`crate::model::compliance`]).
    pub fn with_compliance(mut self, model: Option<&'a ComplianceModel>) -> PointMeasurements<'a> {
        self.compliance = model;
        self
    }

    /// The compliance model, if any.
    pub fn compliance(&self) -> Option<&'a ComplianceModel> {
        self.compliance
    }

    /// [`PointMeasurements::position`] at the full parameter vector `params` (`kin` its
    /// kinematics): the compliant position when there is a compliance model.
    pub fn position_at(
        &self,
        kin: &Kinematics,
        params: &[f64],
        i: usize,
        scale: f64,
        jac: Option<(&[usize], DMatrixViewMut<'_, f64>)>,
    ) -> [f64; 3] {
        let Some(model) = self.compliance else {
            return self.position(kin, i, scale, jac);
        };
        let q = self.poses.joints(i);
        let Some((kept, mut j)) = jac else {
            return model.tool_position(kin, params, q).into();
        };
        JAC.with(|s| {
            let s = &mut *s.borrow_mut();
            let p = model.position_jacobian(kin, params, q, s);
            for (c, &idx) in kept.iter().enumerate() {
                for k in 0..3 {
                    j[(k, c)] = s[(k, idx)] * scale;
                }
            }
            p.into()
        })
    }

    /// The same, standing in the information matrix for `weight` times as many poses
    /// (an evenly spaced subset of a large set).
    pub fn weighted(mut self, weight: f64) -> PointMeasurements<'a> {
        self.weight = weight;
        self
    }

    /// The poses.
    pub fn poses(&self) -> &'a PoseSet {
        self.poses
    }

    /// σ per pose.
    pub fn sigma(&self) -> &[f64] {
        &self.sigma
    }

    /// Model position of pose `i`, and `∂p/∂x` (kept columns, each entry times
    /// `scale`) into `jac`.
    pub fn position(
        &self,
        kin: &Kinematics,
        i: usize,
        scale: f64,
        jac: Option<(&[usize], DMatrixViewMut<'_, f64>)>,
    ) -> [f64; 3] {
        let q = self.poses.joints(i);
        let target = self.poses.target_of(i);
        if let Some((kept, mut j)) = jac {
            JAC.with(|s| {
                let s = &mut *s.borrow_mut();
                kin.target_jacobian(q, target, s);
                for (c, &idx) in kept.iter().enumerate() {
                    for k in 0..3 {
                        j[(k, c)] = s[(k, idx)] * scale;
                    }
                }
            });
        }
        kin.target_position(q, target).into()
    }

    /// Rows per block: 3, or 6 with measured orientations.
    pub fn rows(&self) -> usize {
        if self.poses.orientations().is_some() {
            6
        } else {
            3
        }
    }

    /// The 6-D residual of pose `i` (unwhitened: position minus measured, then the
    /// orientation residual `Log(R_mᵀ R_p)`), and its Jacobian (kept columns, position
    /// rows times `scale`, orientation rows times `scale_rot`) into `jac`.
    pub fn pose_residual(
        &self,
        kin: &Kinematics,
        i: usize,
        scale: f64,
        scale_rot: f64,
        jac: Option<(&[usize], DMatrixViewMut<'_, f64>)>,
    ) -> [f64; 6] {
        let q = self.poses.joints(i);
        let target = self.poses.target_of(i);
        let meas = self.poses.extra.orientation[i]
            .to_rotation_matrix()
            .into_inner();
        let (p, e) = JAC6.with(|s| {
            let s = &mut *s.borrow_mut();
            let (p, r) = kin.target_pose_jacobian(q, target, s);
            let (e, a) = super::orientation::rotation_residual(&meas, &r);
            if let Some((kept, mut j)) = jac {
                for (c, &idx) in kept.iter().enumerate() {
                    let dth = nalgebra::Vector3::new(s[(3, idx)], s[(4, idx)], s[(5, idx)]);
                    let de = a * dth;
                    for k in 0..3 {
                        j[(k, c)] = s[(k, idx)] * scale;
                        j[(k + 3, c)] = de[k] * scale_rot;
                    }
                }
            }
            (p, e)
        });
        // `p` is Kinematics::target_position's, as in the 3-row blocks.
        let z = &self.poses.measured[i];
        [p.x - z.x, p.y - z.y, p.z - z.z, e.x, e.y, e.z]
    }
}

impl Measurements for PointMeasurements<'_> {
    fn kind(&self) -> &'static str {
        "poses"
    }

    fn n_blocks(&self) -> usize {
        self.poses.len()
    }

    fn block_rows(&self, _block: usize) -> usize {
        self.rows()
    }

    fn check(&self, chain: &Chain) -> Result<(), String> {
        let dof = chain.dof();
        let p = self.poses;
        if p.dof() != dof
            || p.q.len() != p.len() * dof
            || p.measured.len() != p.len()
            || self.sigma.len() != p.len()
        {
            return Err(format!(
                "{}: the poses do not fit the chain's {dof} joints (or lack positions or sigmas)",
                p.file
            ));
        }
        if self.compliance.is_some() && (chain.targets().len() > 1 || p.orientations().is_some()) {
            return Err(format!(
                "{}: joint compliance is modelled for one measured point per pose; several targets or measured orientations with the compliance group are not supported yet",
                p.file
            ));
        }
        if p.targets() != chain.targets() {
            return Err(format!(
                "{}: the poses' targets ({}) are not the chain's ({})",
                p.file,
                p.targets().join(", "),
                chain.targets().join(", ")
            ));
        }
        Ok(())
    }

    fn eval(
        &self,
        model: &ModelAt<'_>,
        block: usize,
        mut r: DVectorViewMut<'_, f64>,
        jac: Option<BlockJacobian<'_>>,
    ) {
        let w = 1.0 / self.sigma[block];
        if let Some(s_rot) = self.poses.sigma_rot_of(block) {
            let wr = 1.0 / s_rot;
            let e = self.pose_residual(model.kin, block, w, wr, jac.map(|j| (j.kept, j.jac)));
            for k in 0..3 {
                r[k] = e[k] * w;
                r[k + 3] = e[k + 3] * wr;
            }
            return;
        }
        let p = self.position_at(
            model.kin,
            model.params,
            block,
            w,
            jac.map(|j| (j.kept, j.jac)),
        );
        let z = &self.poses.measured[block];
        for k in 0..3 {
            r[k] = (p[k] - z[k]) * w;
        }
    }

    fn weight(&self) -> f64 {
        self.weight
    }
}
