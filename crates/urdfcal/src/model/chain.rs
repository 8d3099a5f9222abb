//! Serial chain extraction: the path from a base link to a tip link.
//!
//! Walking parent links up from the tip until the base gives the URDF joints of the
//! path. Movable joints (revolute, continuous, prismatic) become [`ChainJoint`]s; the
//! origins of fixed joints between two movable joints are multiplied into the next
//! movable joint's `prev_from_parent`, and those after the last movable joint into
//! [`Chain::last_from_tip`]. For movable joints `1..n` with child frames `F_j`:
//!
//! ```text
//! F_j = F_{j-1} · prev_from_parent_j · Origin_j · Motion_j(q_j),   F_0 = base link
//! base_from_tip = F_n · last_from_tip
//! ```
//!
//! Every link on the path is recorded in [`Chain::links`] with the movable joint it
//! hangs after and its constant transform from that joint's child link.

use nalgebra::{Isometry3, Rotation3, Unit, Vector3};

use super::error::{ChainError, ModelError};
use super::kinematics::Kinematics;
use super::layout::Layout;
use super::param_vector::Params;
use super::so3;
use crate::urdf::rpy::rpy_nearest;
use crate::urdf::{JointKind, Limit, Origin, Urdf};

/// A serial chain from `base_link` to `tip_link`.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// URDF link the chain starts from: the frame `F_0`, placed in the measurement frame
    /// by the base parameters.
    pub(crate) base_link: String,
    /// URDF link the chain ends at; the tool point is fixed in its frame.
    pub(crate) tip_link: String,
    /// Name of the URDF file the chain came from (for messages).
    pub(crate) file_name: String,
    /// Movable joints (revolute, continuous, prismatic) from base to tip.
    pub(crate) joints: Vec<ChainJoint>,
    /// Every link on the path base..=tip, in order, with where it hangs.
    pub(crate) links: Vec<ChainLink>,
    /// Constant transform from the last movable joint's child link (the base link if
    /// there is none) to the tip link (fixed joints after the last movable joint).
    /// Identity if none.
    pub(crate) last_from_tip: Isometry3<f64>,
    /// URDF joint names of fixed joints on the path (kept constant, never edited).
    pub(crate) fixed_joints: Vec<String>,
    /// Names of the targets (reflectors), each with its own tool point; empty for the
    /// single tool point ([`super::targets`]).
    pub(crate) targets: Vec<String>,
}

/// How a movable joint moves its child.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// Rotation about the axis (URDF revolute and continuous joints).
    Revolute,
    /// Translation along the axis.
    Prismatic,
}

/// A movable joint of a chain.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainJoint {
    /// URDF joint name.
    pub name: String,
    /// Index into `Urdf::joints`.
    pub urdf_index: usize,
    /// Rotation (revolute, continuous) or translation (prismatic).
    pub motion: Motion,
    /// A URDF `continuous` joint (revolute without limits).
    pub continuous: bool,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Nominal URDF origin (xyz, rpy) of this joint.
    pub origin: Origin,
    /// Fixed joints folded in before this joint: transform from the previous movable
    /// joint's child link (or the base link, for the first joint) to this joint's
    /// parent link. Identity if none.
    pub prev_from_parent: Isometry3<f64>,
    /// The URDF `<limit>`, if any (rad, or m for prismatic joints); for continuous joints
    /// its bounds mean nothing.
    pub limit: Option<Limit>,
}

/// A link on the path of a chain.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainLink {
    /// URDF link name.
    pub name: String,
    /// Index of the last movable joint before this link (None: before the first).
    pub after_joint: Option<usize>,
    /// Constant transform from that joint's child link (or the base link) to this link.
    pub anchor_from_link: Isometry3<f64>,
}

impl Chain {
    /// Extracts the chain `base -> tip` from `urdf`.
    ///
    /// Errors: unknown base or tip link (with close names), no path from base to tip
    /// (with the links reachable from the base), a floating or planar joint or a
    /// movable mimic joint on the path (a fixed joint's `<mimic>` is ignored), a loop of
    /// joints.
    pub fn new(urdf: &Urdf, base: &str, tip: &str) -> Result<Chain, ChainError> {
        let file = &urdf.file_name;
        for (role, link) in [("base", base), ("tip", tip)] {
            if urdf.link(link).is_none() {
                return Err(ChainError::UnknownLink {
                    file: file.clone(),
                    role,
                    link: link.to_string(),
                    suggestions: crate::names::suggest(
                        link,
                        urdf.links.iter().map(|l| l.name.as_str()),
                    ),
                });
            }
        }

        // URDF joint indices on the path, tip first.
        let mut path = Vec::new();
        let mut link = tip;
        while link != base {
            if path.len() > urdf.joints.len() {
                return Err(ChainError::Loop {
                    file: file.clone(),
                    link: tip.to_string(),
                });
            }
            match urdf.joints.iter().position(|j| j.child == link) {
                Some(i) => {
                    path.push(i);
                    link = &urdf.joints[i].parent;
                }
                None => return Err(no_path(urdf, base, tip)),
            }
        }
        path.reverse();

        for &i in &path {
            let j = &urdf.joints[i];
            let (line, col) = (j.loc.line, j.loc.col);
            if matches!(j.kind, JointKind::Floating | JointKind::Planar) {
                return Err(ChainError::UnsupportedJoint {
                    file: file.clone(),
                    line,
                    col,
                    joint: j.name.clone(),
                    kind: j.kind,
                    chain: format!("{base} -> {tip}"),
                });
            }
            // A fixed joint does not move: its <mimic> tag means nothing.
            if let Some(m) = j.mimic.as_ref().filter(|_| j.kind != JointKind::Fixed) {
                return Err(ChainError::MimicJoint {
                    file: file.clone(),
                    line,
                    col,
                    joint: j.name.clone(),
                    kind: j.kind,
                    mimicked: m.joint.clone(),
                    chain: format!("{base} -> {tip}"),
                });
            }
        }

        let mut joints = Vec::new();
        let mut fixed_joints = Vec::new();
        let mut links = vec![ChainLink {
            name: base.to_string(),
            after_joint: None,
            anchor_from_link: Isometry3::identity(),
        }];
        let mut acc = Isometry3::identity();
        for &i in &path {
            let j = &urdf.joints[i];
            if j.kind == JointKind::Fixed {
                acc *= j.origin.isometry();
                fixed_joints.push(j.name.clone());
            } else {
                joints.push(ChainJoint {
                    name: j.name.clone(),
                    urdf_index: i,
                    motion: if j.kind == JointKind::Prismatic {
                        Motion::Prismatic
                    } else {
                        Motion::Revolute
                    },
                    continuous: j.kind == JointKind::Continuous,
                    axis: j.axis,
                    origin: j.origin,
                    prev_from_parent: acc,
                    limit: j.limit,
                });
                acc = Isometry3::identity();
            }
            links.push(ChainLink {
                name: j.child.clone(),
                after_joint: joints.len().checked_sub(1),
                anchor_from_link: acc,
            });
        }
        Ok(Chain {
            base_link: base.to_string(),
            tip_link: tip.to_string(),
            file_name: file.clone(),
            joints,
            links,
            last_from_tip: acc,
            fixed_joints,
            targets: Vec::new(),
        })
    }

    /// The embedded Baxter's left arm, `base` -> `left_hand_link`.
    pub fn baxter_left_arm() -> Chain {
        Chain::new(
            &Urdf::baxter(),
            super::BAXTER_LEFT_BASE,
            super::BAXTER_LEFT_TIP,
        )
        .expect("embedded Baxter has the chain base -> left_hand_link")
    }

    /// URDF link the chain starts from (the frame `F_0`, placed in the measurement frame by the base parameters).
    pub fn base_link(&self) -> &str {
        &self.base_link
    }

    /// URDF link the chain ends at; the tool point is fixed in its frame.
    pub fn tip_link(&self) -> &str {
        &self.tip_link
    }

    /// Name of the URDF file the chain came from (for messages).
    pub fn file_name(&self) -> &str {
        &self.file_name
    }

    /// Movable joints (revolute, continuous, prismatic), base to tip.
    pub fn joints(&self) -> &[ChainJoint] {
        &self.joints
    }

    /// Every link on the path base..=tip, in order, with where it hangs.
    pub fn links(&self) -> &[ChainLink] {
        &self.links
    }

    /// Constant transform from the last movable joint's child link (the base link if there is none) to the tip link; identity if none.
    pub fn last_from_tip(&self) -> Isometry3<f64> {
        self.last_from_tip
    }

    /// URDF names of the fixed joints on the path (kept constant, never edited).
    pub fn fixed_joints(&self) -> &[String] {
        &self.fixed_joints
    }

    /// Number of movable joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Names of the movable joints, base to tip.
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// Index of a movable joint by name.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Index of a link of the chain (into [`Chain::links`]) by name.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Layout of the chain's full parameter vector (`7 n + 9` slots).
    pub fn layout(&self) -> Layout {
        Layout {
            n_joints: self.joints.len(),
            extra_tools: self.targets.len().saturating_sub(1),
        }
    }

    /// Full parameter vector at the nominal URDF with the given tool point (tip frame):
    /// origin translations = URDF xyz, orientation errors, offsets and base = 0.
    pub fn nominal_params(&self, tool: Vector3<f64>) -> Params {
        let mut p = Params::zeros(self.layout());
        for (j, joint) in self.joints.iter().enumerate() {
            p.set_origin(j, &joint.origin.xyz);
        }
        p.set_tool(&tool);
        p
    }

    /// Index in [`Chain::links`] of the child link of movable joint `j` (the link that
    /// hangs directly on it; every movable joint of a chain has one).
    ///
    /// # Panics
    /// If `j >= self.dof()`.
    pub fn child_link(&self, j: usize) -> usize {
        assert!(
            j < self.dof(),
            "joint {j} of a chain of {} joints",
            self.dof()
        );
        self.links
            .iter()
            .position(|l| l.after_joint == Some(j))
            .unwrap_or_else(|| {
                unreachable!("Chain::new records the child link of every movable joint")
            })
    }

    /// Index in [`Chain::links`] of the parent link of movable joint `j`: the link at
    /// which joint `j`'s origin is expressed (after the fixed joints folded before it).
    pub fn parent_link(&self, j: usize) -> usize {
        self.child_link(j) - 1
    }

    /// Precomputes everything that depends only on the parameters.
    ///
    /// # Panics
    /// If `params.len() != self.layout().len()`; see [`Chain::try_kinematics`].
    pub fn kinematics(&self, params: &[f64]) -> Kinematics {
        match self.try_kinematics(params) {
            Ok(k) => k,
            Err(e) => panic!("{e}"),
        }
    }

    /// [`Chain::kinematics`], with an error for a parameter vector of the wrong length.
    pub fn try_kinematics(&self, params: &[f64]) -> Result<Kinematics, ModelError> {
        let expected = self.layout().len();
        if params.len() != expected {
            return Err(ModelError::ParamCount {
                base: self.base_link.clone(),
                tip: self.tip_link.clone(),
                expected,
                got: params.len(),
            });
        }
        Ok(Kinematics::new(self, params))
    }

    /// Corrected URDF origin (xyz, rpy nearest the nominal rpy branch) of each movable
    /// joint for a parameter vector.
    ///
    /// Revolute: `xyz = t_j`, rotation `R(rpy_nominal)·Exp(dphi)·Rot(axis, offset)`.
    /// Prismatic: rotation `R(rpy_nominal)·Exp(dphi)`, and the offset is a translation
    /// along the axis: `xyz = t_j + R(rpy_nominal)·Exp(dphi)·axis·offset`.
    ///
    /// # Panics
    /// If `params.len() != self.layout().len()`.
    pub fn origins(&self, params: &[f64]) -> Vec<(String, Origin)> {
        let layout = self.layout();
        assert_eq!(
            params.len(),
            layout.len(),
            "parameter vector length for chain {} -> {}",
            self.base_link,
            self.tip_link
        );
        self.joints
            .iter()
            .enumerate()
            .map(|(j, joint)| {
                let t = Vector3::from_column_slice(&params[layout.origin_xyz(j)..][..3]);
                let dphi = Vector3::from_column_slice(&params[layout.dphi(j)..][..3]);
                let offset = params[layout.offset(j)];
                let rot = so3::rpy_matrix(&joint.origin.rpy) * so3::exp(&dphi);
                let (rot, xyz) = match joint.motion {
                    Motion::Revolute => (rot * so3::exp(&(joint.axis.into_inner() * offset)), t),
                    Motion::Prismatic => (rot, t + rot * joint.axis.into_inner() * offset),
                };
                let rpy = rpy_nearest(&Rotation3::from_matrix_unchecked(rot), &joint.origin.rpy);
                (joint.name.clone(), Origin { xyz, rpy })
            })
            .collect()
    }
}

/// The error for a tip that cannot be reached from the base.
fn no_path(urdf: &Urdf, base: &str, tip: &str) -> ChainError {
    let ancestors = |start: &str| {
        let mut out = vec![start.to_string()];
        let mut link = start.to_string();
        while let Some(j) = urdf.parent_joint(&link) {
            if out.len() > urdf.joints.len() + 1 || out.contains(&j.parent) {
                break;
            }
            out.push(j.parent.clone());
            link = j.parent.clone();
        }
        out
    };
    let above_base = ancestors(base);
    let above_tip = ancestors(tip);
    let relation = if above_base.iter().any(|l| l == tip) {
        format!("the tip '{tip}' is above the base '{base}': swap them")
    } else if let Some(common) = above_tip.iter().find(|l| above_base.contains(l)) {
        format!("the tip '{tip}' is on another branch than the base; both hang below '{common}'")
    } else {
        format!(
            "the tip '{tip}' and the base '{base}' are in different trees (roots '{}' and '{}')",
            above_tip.last().map(String::as_str).unwrap_or(tip),
            above_base.last().map(String::as_str).unwrap_or(base)
        )
    };
    // Descendants of the base, in URDF link order.
    let mut below = vec![base.to_string()];
    let mut grew = true;
    while grew {
        grew = false;
        for j in &urdf.joints {
            if below.contains(&j.parent) && !below.contains(&j.child) {
                below.push(j.child.clone());
                grew = true;
            }
        }
    }
    let reachable = urdf
        .links
        .iter()
        .filter(|l| l.name != base && below.contains(&l.name))
        .map(|l| l.name.clone())
        .collect();
    ChainError::NoPath {
        file: urdf.file_name.clone(),
        base: base.to_string(),
        tip: tip.to_string(),
        relation,
        reachable,
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn close_names_suggest_the_nearest() {
        let names = ["left_hand_link", "right_hand_link", "left_hand", "base"];
        let s = crate::names::suggest("left_hnd_link", names.iter().copied());
        assert_eq!(s[0], "left_hand_link");
    }
}
