//! The world direction of a joint axis and its Jacobian with respect to the full
//! parameter vector (the model of a measured axis, see `problem::axis_prior`).
//!
//! The model's direction of joint `j`'s axis is
//!
//! ```text
//! z_j(x) = R_j(x, q) · a_j,   R_j the world rotation of joint j's frame
//! ```
//!
//! which does not depend on `q_j`. A change of a parameter is a small world rotation
//! `δθ` of the frames after it, and `∂z_j = δθ × z_j`; for joints `i ≤ j` with `R_i` the
//! world rotation of joint `i`'s frame before its motion, `Rm_i = R_i · Motion(a_i,
//! q_i + o_i)` after it and `z_i = Rm_i a_i`:
//!
//! ```text
//! dphi_i (i ≤ j)        ∂z_j = (R_i Jr(dphi_i) e_k) × z_j
//! offset_i (i < j)      ∂z_j = z_i × z_j   (revolute; 0 for prismatic)
//! base rotation br      ∂z_j = (Jl(br) e_k) × z_j
//! translations, tool    0
//! ```
//!
//! The world frames `Rm_i` come from [`Kinematics::world_from_links`] (each joint's
//! child link, [`Chain::child_link`], hangs directly on it).

use super::chain::{Chain, Motion};
use super::kinematics::Kinematics;
use super::so3;
use nalgebra::{Isometry3, Matrix3xX, Vector3};

/// The world directions of a chain's joint axes, with their Jacobians.
#[derive(Debug, Clone)]
pub struct AxisGeometry<'a> {
    chain: &'a Chain,
    children: Vec<usize>,
}

impl<'a> AxisGeometry<'a> {
    /// The geometry of `chain` (its joints' child links, looked up once).
    pub fn new(chain: &'a Chain) -> AxisGeometry<'a> {
        let children = (0..chain.dof()).map(|j| chain.child_link(j)).collect();
        AxisGeometry { chain, children }
    }

    /// World direction of `joint`'s axis at the joint vector `q` for the full parameter
    /// vector `params` (`kin` built from it); when `jac` is given, its derivative w.r.t.
    /// the full parameter vector (3 x n, overwritten). `frames` is scratch.
    pub fn world_axis(
        &self,
        kin: &Kinematics,
        params: &[f64],
        q: &[f64],
        joint: usize,
        frames: &mut Vec<Isometry3<f64>>,
        jac: Option<&mut Matrix3xX<f64>>,
    ) -> Vector3<f64> {
        let (chain, children) = (self.chain, &self.children);
        kin.world_from_links(q, frames);
        let layout = chain.layout();
        let rot = |i: usize| {
            frames[children[i]]
                .rotation
                .to_rotation_matrix()
                .into_inner()
        };
        let zj = rot(joint) * chain.joints[joint].axis.into_inner();
        let Some(jac) = jac else {
            return zj;
        };
        if jac.ncols() != layout.len() {
            *jac = Matrix3xX::zeros(layout.len());
        }
        jac.fill(0.0);
        for i in 0..=joint {
            let cj = &chain.joints[i];
            let after = rot(i);
            let a = cj.axis.into_inner();
            let (before, zi) = match cj.motion {
                Motion::Revolute => {
                    let theta = q[i] + params[layout.offset(i)];
                    (after * so3::exp(&(a * -theta)), after * a)
                }
                Motion::Prismatic => (after, after * a),
            };
            let dphi = Vector3::from_column_slice(&params[layout.dphi(i)..][..3]);
            let w = before * so3::right_jacobian(&dphi);
            for k in 0..3 {
                jac.set_column(layout.dphi(i) + k, &w.column(k).cross(&zj));
            }
            if i < joint && cj.motion == Motion::Revolute {
                jac.set_column(layout.offset(i), &zi.cross(&zj));
            }
        }
        let br = Vector3::from_column_slice(&params[layout.base_rot()..][..3]);
        let jl = so3::left_jacobian(&br);
        for k in 0..3 {
            jac.set_column(layout.base_rot() + k, &jl.column(k).cross(&zj));
        }
        zj
    }
}
