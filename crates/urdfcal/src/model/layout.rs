//! Layout of the full parameter vector.
//!
//! For a chain of `n` movable joints, joint `j` occupies the seven slots `7j..7j+7`:
//!
//! ```text
//! [tx, ty, tz, dphi_x, dphi_y, dphi_z, offset]
//! ```
//!
//! followed by the base frame at `7n..7n+6` (`[bx, by, bz, brx, bry, brz]`), the tool
//! point at `7n+6..7n+9` (`[x, y, z]`), the tool points of further targets (below), then
//! the non-geometric slots: the joint compliances `c_j` at `g..g+n` (rad/(N·m), see
//! [`super::compliance`]) and the payload mass at `g+n` (kg), where `g` =
//! [`Layout::geometric_len`] `= 7n + 9 + 3 · extra_tools`; `g + n + 1` slots in all. The
//! kinematics ignore the last `n + 1` slots (their columns of the kinematic Jacobians are
//! zero). Joint `j`'s frame is
//!
//! ```text
//! prev_from_parent_j · Trans(t_j) · R(rpy_nominal_j) · Exp(dphi_j) · Motion(axis_j, q_j + offset_j)
//! ```
//!
//! the base frame `world_from_base = Trans(b) · Exp(br)`, and the tool point is fixed in
//! the tip link frame.
//!
//! **Several targets** (a poses file with a `target` column, see
//! [`crate::model::targets`]): the first target's tool point is the tool slots above,
//! and each further target `k ≥ 1` has three more slots at the end,
//! `7n+9+3(k−1)..7n+9+3k` ([`Layout::extra_tool`]); `extra_tools` counts them.
//!
//! ```
//! use urdfcal::model::Layout;
//! let layout = Layout { n_joints: 7, extra_tools: 0 };
//! assert_eq!(layout.len(), 66);
//! assert_eq!(layout.geometric_len(), 58);
//! assert_eq!(layout.compliance(0), 58);
//! assert_eq!(layout.payload_mass(), 65);
//! let three_targets = Layout { n_joints: 7, extra_tools: 2 };
//! assert_eq!(three_targets.extra_tool(2), 61);
//! assert_eq!(three_targets.compliance(0), 64);
//! assert_eq!(layout.dphi(1), 10);
//! assert_eq!(layout.tool(), 55);
//! ```

/// Indices into the full parameter vector of a chain with `n_joints` movable joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// Number of movable joints of the chain.
    pub n_joints: usize,
    /// Tool points beyond the first (targets `1..`; 0 without a target column).
    pub extra_tools: usize,
}

/// Slots per movable joint: origin translation (3), orientation error (3), offset (1).
pub const SLOTS_PER_JOINT: usize = 7;

impl Layout {
    /// Number of slots: `7 n + 9 + 3 · extra_tools` geometric ones, then the `n`
    /// compliances and the payload mass.
    pub fn len(&self) -> usize {
        self.geometric_len() + self.n_joints + 1
    }

    /// Number of geometric slots (joints, base, tool points): `7 n + 9 + 3 · extra_tools`;
    /// the kinematics read only these.
    pub fn geometric_len(&self) -> usize {
        SLOTS_PER_JOINT * self.n_joints + 9 + 3 * self.extra_tools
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

    /// First of the three slots of target `k`'s tool point: [`Layout::tool`] for
    /// `k = 0`, else `7n + 9 + 3(k − 1)`.
    ///
    /// # Panics
    /// If `k > extra_tools`.
    pub fn extra_tool(&self, k: usize) -> usize {
        assert!(
            k <= self.extra_tools,
            "target {k} of {}",
            self.extra_tools + 1
        );
        if k == 0 {
            self.tool()
        } else {
            SLOTS_PER_JOINT * self.n_joints + 9 + 3 * (k - 1)
        }
    }
}
