//! From measured joint axes to the joint frames' orientations (SPEC §3).
//!
//! Walk the chain from the base. For joint `i` with a measured axis `m_w` (world frame,
//! from a sweep with the joint vector `q` recorded):
//!
//! 1. with the orientations already corrected for joints `< i`, compute the rotation
//!    `R_wp` of joint `i`'s parent link at `q` and express the axis in it:
//!    `m_p = R_wpᵀ m_w`;
//! 2. the current joint-frame rotation is `C = R(rpy_nominal)·Exp(dφ_i)` and its axis
//!    in the parent frame is `n_p = C a_i`;
//! 3. rotate the frame by the minimal rotation `R_min` taking `n_p` onto `m_p` (no
//!    component about the axis: the angle about the axis is kept from nominal), so
//!    `C' = R_min C` and `dφ_i' = Log(R(rpy_nominal)ᵀ C')`.
//!
//! Noise-free, this reproduces the true axis of every joint exactly; converted to rpy
//! (nearest the nominal branch) it round-trips. Positions do not affect directions, so
//! the nominal translations may be used.

use crate::model::{Chain, Params};
use nalgebra::{Isometry3, Rotation3, Unit, Vector3};
use serde::{Deserialize, Serialize};

/// One measured axis: the joint (index in the chain), its direction in the world frame
/// and the joint vector at which it was measured.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredAxis {
    /// Index of the movable joint in [`Chain::joints`].
    pub joint: usize,
    /// Measured axis direction in the world (measurement) frame, signed by the
    /// right-hand rule of increasing joint angle.
    pub direction: Unit<Vector3<f64>>,
    /// Joint vector of the sweep (rad, or m for prismatic joints; one value per movable
    /// joint); only the joints before `joint` matter (they orient its parent link).
    pub q: Vec<f64>,
}

/// What the conversion did for one joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisCorrection {
    /// Name of the corrected joint.
    pub joint: String,
    /// Angle between the model's axis before correction and the measured one, radians.
    pub angle_rad: f64,
    /// The new orientation error `dφ` of the joint frame.
    pub dphi: [f64; 3],
    /// The measured axis in the joint's parent link frame.
    pub axis_in_parent: [f64; 3],
}

/// A measured axis pointing away from the model's by more than this (radians, 90°) is
/// refused: the sweep's angle order or the axis sign is then wrong. Anything below is
/// accepted, however poor (the paper's regression plane fit gives errors of hundreds
/// of milliradians on vertical planes, and reproducing it must stay possible).
pub const MAX_AXIS_ANGLE_RAD: f64 = std::f64::consts::FRAC_PI_2;

/// Errors of the conversion.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OrientError {
    /// The measured axis is more than [`MAX_AXIS_ANGLE_RAD`] from the model's axis.
    #[error(
        "joint '{joint}': the measured axis is {angle_deg:.1} deg from the model's axis \
         (more than {max_deg:.1} deg); if it is near 180 deg the sweep's angles decrease \
         along the file or the URDF axis points the other way"
    )]
    TooFar {
        /// Name of the joint.
        joint: String,
        /// Angle between the measured and the model's axis (degrees).
        angle_deg: f64,
        /// The limit, [`MAX_AXIS_ANGLE_RAD`] in degrees.
        max_deg: f64,
    },
    /// Two measured axes are for the same joint.
    #[error("joint '{joint}' is measured twice")]
    Duplicate {
        /// Name of the joint.
        joint: String,
    },
    /// A measured axis's joint index is not in the chain, or its joint vector has the
    /// wrong length.
    #[error("measured axis for joint index {joint}: the chain has {dof} joints, and the joint vector must have {dof} values")]
    BadIndex {
        /// The joint index given.
        joint: usize,
        /// Number of movable joints of the chain.
        dof: usize,
    },
}

/// Updates the orientation errors `dφ` of the measured joints in `params` (a full
/// parameter vector of `chain`), walking from the base. Joints without a measurement
/// keep their orientation.
pub fn orientations_from_axes(
    chain: &Chain,
    params: &mut Params,
    measured: &[MeasuredAxis],
) -> Result<Vec<AxisCorrection>, OrientError> {
    let dof = chain.dof();
    for (k, m) in measured.iter().enumerate() {
        if m.joint >= dof || m.q.len() != dof {
            return Err(OrientError::BadIndex {
                joint: m.joint,
                dof,
            });
        }
        if measured[..k].iter().any(|o| o.joint == m.joint) {
            return Err(OrientError::Duplicate {
                joint: chain.joints[m.joint].name.clone(),
            });
        }
    }
    let mut order: Vec<&MeasuredAxis> = measured.iter().collect();
    order.sort_by_key(|m| m.joint);
    let mut frames: Vec<Isometry3<f64>> = Vec::new();
    let mut out = Vec::with_capacity(order.len());
    for m in order {
        let j = m.joint;
        let cj = &chain.joints[j];
        let kin = chain.kinematics(params.as_slice());
        kin.world_from_links(&m.q, &mut frames);
        let parent = chain.parent_link(j);
        let r_wp = frames[parent].rotation.to_rotation_matrix();
        let m_p = r_wp.inverse() * m.direction.into_inner();
        let r_nom = crate::urdf::rpy::rotation_from_rpy(&cj.origin.rpy);
        let dphi = params.dphi(j);
        let c = r_nom * Rotation3::new(dphi);
        let n_p = c * cj.axis.into_inner();
        let angle = n_p.angle(&m_p);
        if angle > MAX_AXIS_ANGLE_RAD {
            return Err(OrientError::TooFar {
                joint: cj.name.clone(),
                angle_deg: angle.to_degrees(),
                max_deg: MAX_AXIS_ANGLE_RAD.to_degrees(),
            });
        }
        let r_min = Rotation3::rotation_between(&n_p, &m_p).unwrap_or_else(Rotation3::identity);
        let c_new = r_min * c;
        let dphi_new = (r_nom.inverse() * c_new).scaled_axis();
        params.set_dphi(j, &dphi_new);
        out.push(AxisCorrection {
            joint: cj.name.clone(),
            angle_rad: angle,
            dphi: [dphi_new.x, dphi_new.y, dphi_new.z],
            axis_in_parent: [m_p.x, m_p.y, m_p.z],
        });
    }
    Ok(out)
}
