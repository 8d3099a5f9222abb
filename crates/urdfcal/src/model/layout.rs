//! Layout of the full parameter vector.
//!
//! For a chain of `n` movable joints, joint `j` occupies the seven slots `7j..7j+7`:
//!
//! ```text
//! [tx, ty, tz, dphi_x, dphi_y, dphi_z, offset]
//! ```
//!
//! followed by the base frame at `7n..7n+6` (`[bx, by, bz, brx, bry, brz]`), the tool
//! point at `7n+6..7n+9` (`[x, y, z]`), then the non-geometric slots: the joint
//! compliances `c_j` at `7n+9..8n+9` (rad/(N·m), see [`super::compliance`]) and the
//! payload mass at `8n+9` (kg), `8n + 10` slots in all. The kinematics ignore the last
//! `n + 1` slots (their columns of the kinematic Jacobians are zero). Joint `j`'s frame is
//!
//! ```text
//! prev_from_parent_j · Trans(t_j) · R(rpy_nominal_j) · Exp(dphi_j) · Motion(axis_j, q_j + offset_j)
//! ```
//!
//! the base frame `world_from_base = Trans(b) · Exp(br)`, and the tool point is fixed in
//! the tip link frame.
//!
//! ```
//! use urdfcal::model::Layout;
//! let layout = Layout { n_joints: 7 };
//! assert_eq!(layout.len(), 66);
//! assert_eq!(layout.geometric_len(), 58);
//! assert_eq!(layout.compliance(0), 58);
//! assert_eq!(layout.payload_mass(), 65);
//! assert_eq!(layout.dphi(1), 10);
//! assert_eq!(layout.tool(), 55);
//! ```

/// Indices into the full parameter vector of a chain with `n_joints` movable joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// Number of movable joints of the chain.
    pub n_joints: usize,
}

/// Slots per movable joint: origin translation (3), orientation error (3), offset (1).
pub const SLOTS_PER_JOINT: usize = 7;

impl Layout {
    /// Number of slots: `8 n + 10` (geometry, then compliances and payload mass).
    pub fn len(&self) -> usize {
        self.geometric_len() + self.n_joints + 1
    }

    /// Number of geometric slots (joints, base, tool): `7 n + 9`; the kinematics read
    /// only these.
    pub fn geometric_len(&self) -> usize {
        SLOTS_PER_JOINT * self.n_joints + 9
    }

    /// The compliance slot of `joint` (rad/(N·m)).
    pub fn compliance(&self, joint: usize) -> usize {
        self.geometric_len() + joint
    }

    /// The payload-mass slot (kg).
    pub fn payload_mass(&self) -> usize {
        self.geometric_len() + self.n_joints
    }

    /// Never true (the base and tool slots are always there); for clippy's sake.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// First of the three origin-translation slots of `joint`.
    pub fn origin_xyz(&self, joint: usize) -> usize {
        SLOTS_PER_JOINT * joint
    }

    /// First of the three orientation-error slots (`dphi`) of `joint`.
    pub fn dphi(&self, joint: usize) -> usize {
        SLOTS_PER_JOINT * joint + 3
    }

    /// The joint-offset slot of `joint`.
    pub fn offset(&self, joint: usize) -> usize {
        SLOTS_PER_JOINT * joint + 6
    }

    /// First of the three base-translation slots.
    pub fn base_xyz(&self) -> usize {
        SLOTS_PER_JOINT * self.n_joints
    }

    /// First of the three base-rotation slots (a rotation vector).
    pub fn base_rot(&self) -> usize {
        SLOTS_PER_JOINT * self.n_joints + 3
    }

    /// First of the three tool-point slots.
    pub fn tool(&self) -> usize {
        SLOTS_PER_JOINT * self.n_joints + 6
    }
}
