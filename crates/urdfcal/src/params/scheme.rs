//! The paper's parameter extraction (§2): which position parameters a chain identifies.
//!
//! Every joint frame's origin may slide along its own joint axis without changing any
//! end-point position: `(t_i + δ·R_i a_i, t_{i+1} − δ·F_iᵀ a_i)` give the same forward
//! kinematics (`R_i = R(rpy_i)` the joint frame's rotation, `a_i` its axis, `F_i` the
//! fixed joints folded between joint `i`'s child link and joint `i+1`'s parent link; for
//! the last joint the tool point absorbs the slide). So one coordinate of each joint's
//! origin is fixed: the one along the joint axis expressed in the parent frame,
//! `R_i a_i`. When that direction is not a coordinate axis, the coordinate with the
//! largest component is fixed (still a valid choice whenever that component is
//! non-zero, which the largest always is).
//!
//! A prismatic joint does not rotate, so its child frame has the orientation of its
//! joint frame at every `q`: its origin `t_i` and the next joint's origin `t_{i+1}` (or
//! the tool point, for the last joint) are redundant in all three directions,
//! `(t_i + v, t_{i+1} − F_iᵀ R_iᵀ v)` give the same end point for every `v`. The whole
//! origin of a prismatic joint is fixed (a slide along its axis is then the joint
//! offset, which the scheme does not estimate). Fixing one coordinate per joint
//! leaves the slides triangular: joint `i`'s fixed coordinate is moved only by its own
//! slide and by the compensation of joint `i − 1`'s, so walking from the base every
//! slide is pinned, and the identifiable columns have full rank.
//!
//! The paper counts 2 orientation parameters per joint frame (after its eq. 2
//! constraints) and 3 position parameters per frame plus the tool point; for Baxter's
//! left arm with a tool point: 14 + 24 = 38, of which 24 − 7 = 17 positions are
//! identifiable (Table 3).

use crate::model::{Chain, Motion};
use serde::Serialize;

/// One row of the scheme: a joint and its origin coordinate along the joint axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SchemeRow {
    /// URDF name of the movable joint.
    pub joint: String,
    /// The joint axis in the parent frame, `R(rpy) · axis`.
    pub axis_in_parent: [f64; 3],
    /// The origin coordinate along the joint axis, fixed at its nominal value: 0 = x,
    /// 1 = y, 2 = z (for a prismatic joint all three are fixed).
    pub fixed: usize,
    /// Whether `axis_in_parent` is a coordinate axis (to 1e-9); if not, the largest
    /// component was chosen.
    pub aligned: bool,
    /// A prismatic joint: its whole origin is fixed (see the module docs).
    pub prismatic: bool,
    /// Full-vector indices of this joint's identifiable origin coordinates: two for a
    /// revolute joint, none for a prismatic one.
    pub free: Vec<usize>,
}

/// The paper's scheme for a chain.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PaperScheme {
    /// One row per movable joint of the chain, base to tip.
    pub rows: Vec<SchemeRow>,
    /// 2 per joint frame.
    pub n_orientation: usize,
    /// 3 per joint frame plus 3 for the tool point.
    pub n_position: usize,
    /// Full-vector indices of the identifiable position parameters (origin
    /// coordinates not along their axis, then the tool point), ascending.
    pub identifiable: Vec<usize>,
    /// Full-vector indices of the fixed coordinates (along-axis ones, and the whole
    /// origin of prismatic joints), ascending.
    pub fixed: Vec<usize>,
}

const AXES: [char; 3] = ['x', 'y', 'z'];

/// `'x'`, `'y'` or `'z'`.
pub fn axis_name(k: usize) -> char {
    AXES[k]
}

/// The paper's parameter extraction for `chain`.
pub fn paper_scheme(chain: &Chain) -> PaperScheme {
    let layout = chain.layout();
    let mut rows = Vec::with_capacity(chain.dof());
    let mut identifiable = Vec::new();
    let mut fixed = Vec::new();
    for (j, cj) in chain.joints.iter().enumerate() {
        let v = crate::urdf::rpy::rotation_from_rpy(&cj.origin.rpy) * cj.axis.into_inner();
        let (k, big) = v
            .iter()
            .enumerate()
            .map(|(k, c)| (k, c.abs()))
            .fold((0, -1.0), |best, x| if x.1 > best.1 { x } else { best });
        let base = layout.origin_xyz(j);
        let prismatic = cj.motion == Motion::Prismatic;
        let free: Vec<usize> = (0..3)
            .filter(|&c| c != k && !prismatic)
            .map(|c| base + c)
            .collect();
        identifiable.extend(&free);
        fixed.extend((0..3).map(|c| base + c).filter(|i| !free.contains(i)));
        rows.push(SchemeRow {
            joint: cj.name.clone(),
            axis_in_parent: [v.x, v.y, v.z],
            fixed: k,
            aligned: (big - 1.0).abs() < 1e-9,
            prismatic,
            free,
        });
    }
    identifiable.extend(layout.tool()..layout.tool() + 3);
    PaperScheme {
        n_orientation: 2 * chain.dof(),
        n_position: 3 * chain.dof() + 3,
        rows,
        identifiable,
        fixed,
    }
}
