//! Re-basing a chain at an estimate: the nominal joint rotations moved to the estimate,
//! so that a fit can be linearised there ([`crate::calibrate::nonlinear`]'s
//! re-linearisation).
//!
//! Joint `j`'s origin rotation is `R(rpy_j)·Exp(dphi_j)` ([`super::layout`]). Re-based at
//! the parameters `x`, joint `j` has the nominal rotation
//!
//! ```text
//! R(rpy'_j) = R(rpy_j) · Exp(dphi_j(x))      (rpy' on the branch nearest rpy_j)
//! ```
//!
//! and `dphi'_j = 0`; a joint with `dphi_j = 0` keeps its rpy exactly. Every other slot
//! (origin translations, offsets, base, tool points, compliances, payload) enters the
//! kinematics additively or as an absolute value and keeps its value. The re-based chain
//! and parameters give the same kinematics (to rounding: the rpy round trip).
//!
//! **Back** to the user's coordinates: `dphi_j = Log(R(rpy_j)ᵀ · R(rpy'_j) · Exp(dphi'_j))`,
//! whose derivative in `dphi'_j` is `Jr(dphi_j)⁻¹ · Jr(dphi'_j)` (from
//! `R(rpy_j)·Exp(dphi_j + δ) = R(rpy_j)·Exp(dphi_j)·Exp(Jr(dphi_j)·δ)` to first order;
//! [`super::so3`]).

use nalgebra::{Matrix3, Rotation3};

use super::chain::Chain;
use super::param_vector::Params;
use super::so3;
use crate::urdf::rpy::rpy_nearest;

/// The chain and parameters re-based at `params` (see the module docs): the same
/// kinematics, every orientation error 0.
///
/// # Panics
/// If `params` is not of `chain`'s layout.
pub(crate) fn rebase(chain: &Chain, params: &Params) -> (Chain, Params) {
    assert_eq!(
        params.layout(),
        chain.layout(),
        "parameters of another chain"
    );
    let mut rebased = chain.clone();
    let mut p = params.clone();
    for (j, joint) in rebased.joints.iter_mut().enumerate() {
        let dphi = params.dphi(j);
        if dphi == nalgebra::Vector3::zeros() {
            continue;
        }
        let rot = so3::rpy_matrix(&joint.origin.rpy) * so3::exp(&dphi);
        joint.origin.rpy = rpy_nearest(&Rotation3::from_matrix_unchecked(rot), &joint.origin.rpy);
        p.set_dphi(j, &nalgebra::Vector3::zeros());
    }
    (rebased, p)
}

/// The parameters `params` of the re-based chain `rebased` in the coordinates of the
/// user's chain `user` (the orientation errors relative to the user's nominal rpy).
pub(crate) fn to_user(user: &Chain, rebased: &Chain, params: &Params) -> Params {
    let mut p = params.clone();
    for (j, (u, r)) in user.joints.iter().zip(&rebased.joints).enumerate() {
        if u.origin.rpy == r.origin.rpy {
            continue;
        }
        let rot = so3::rpy_matrix(&u.origin.rpy).transpose()
            * so3::rpy_matrix(&r.origin.rpy)
            * so3::exp(&params.dphi(j));
        p.set_dphi(j, &so3::log(&rot));
    }
    p
}

/// `∂ dphi_j / ∂ dphi'_j = Jr(dphi_j)⁻¹ · Jr(dphi'_j)` for joint `j`: `user` the
/// parameters in the user's coordinates, `rebased` the same in the re-based ones.
pub(crate) fn dphi_jacobian(user: &Params, rebased: &Params, j: usize) -> Matrix3<f64> {
    let inv = so3::right_jacobian(&user.dphi(j))
        .try_inverse()
        .unwrap_or_else(Matrix3::identity);
    inv * so3::right_jacobian(&rebased.dphi(j))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn perturbed() -> (Chain, Params) {
        let chain = Chain::baxter_left_arm();
        let mut p = chain.nominal_params(Vector3::new(0.01, -0.02, 0.15));
        for j in 0..chain.dof() {
            let s = j as f64;
            p.set_dphi(
                j,
                &Vector3::new(0.03 - 0.01 * s, 0.02 * s.sin(), -0.025 + 0.004 * s),
            );
            let t = p.origin(j) + Vector3::new(1e-3 * s, -2e-3, 5e-4 * s);
            p.set_origin(j, &t);
            let o = p.layout().offset(j);
            p[o] = 0.01 * (s - 3.0);
        }
        p.set_dphi(2, &Vector3::zeros());
        p.set_base(&Vector3::new(0.4, -0.1, 0.2), &Vector3::new(0.1, -0.2, 0.3));
        (chain, p)
    }

    #[test]
    fn the_rebased_chain_has_the_same_kinematics_and_maps_back() {
        let (chain, p) = perturbed();
        let (rc, rp) = rebase(&chain, &p);
        assert_eq!(rc.joints[2].origin.rpy, chain.joints[2].origin.rpy);
        let (a, b) = (chain.kinematics(p.as_slice()), rc.kinematics(rp.as_slice()));
        let q = [0.3, -0.7, 1.1, 0.9, -0.4, 1.3, -2.0];
        let d = a.tool_position(&q) - b.tool_position(&q);
        assert!(d.norm() < 1e-14, "{d}");
        for j in 0..chain.dof() {
            assert_eq!(rp.dphi(j), Vector3::zeros());
        }
        let back = to_user(&chain, &rc, &rp);
        assert!((&back - &p).amax() < 1e-14, "{}", (&back - &p).amax());
        // A step in the re-based coordinates, mapped back, against the composition
        // computed directly (rotation matrices, no logarithm of ours).
        let mut step = rp.clone();
        step.set_dphi(4, &Vector3::new(1e-3, -2e-3, 0.5e-3));
        let u = to_user(&chain, &rc, &step);
        let direct = *Rotation3::new(p.dphi(4)).matrix() * *Rotation3::new(step.dphi(4)).matrix();
        let ours = *Rotation3::new(u.dphi(4)).matrix();
        assert!((direct - ours).norm() < 1e-14);
    }

    #[test]
    fn the_dphi_jacobian_matches_finite_differences() {
        let (chain, p) = perturbed();
        let (rc, mut rp) = rebase(&chain, &p);
        rp.set_dphi(1, &Vector3::new(2e-3, -1e-3, 4e-3));
        let u = to_user(&chain, &rc, &rp);
        let jac = dphi_jacobian(&u, &rp, 1);
        let h = 1e-7;
        for k in 0..3 {
            let (mut plus, mut minus) = (rp.clone(), rp.clone());
            let mut d = rp.dphi(1);
            d[k] += h;
            plus.set_dphi(1, &d);
            d[k] -= 2.0 * h;
            minus.set_dphi(1, &d);
            let num = (to_user(&chain, &rc, &plus).dphi(1) - to_user(&chain, &rc, &minus).dphi(1))
                / (2.0 * h);
            assert!(
                (num - jac.column(k)).norm() < 1e-8,
                "{num} vs {}",
                jac.column(k)
            );
        }
    }
}
