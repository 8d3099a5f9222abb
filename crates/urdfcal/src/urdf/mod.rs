//! Reading a URDF and patching corrected joint origins back into its text.
//!
//! A URDF joint moves its child frame relative to its parent frame by
//!
//! ```text
//! parent_from_child(q) = Trans(xyz) · Rz(yaw) · Ry(pitch) · Rx(roll) · Motion(axis, q)
//! ```
//!
//! where `Motion` is a rotation about `axis` (revolute, continuous), a translation along
//! it (prismatic), or the identity (fixed). Defaults: `xyz = rpy = 0`, `axis = (1, 0, 0)`.
//!
//! [`Urdf::parse`] keeps the original text and the byte range of every joint's `origin`
//! attributes, so that [`mod@write`] can change exactly those bytes and nothing else.

mod parse;
pub mod rpy;
pub mod write;

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use std::ops::Range;

pub use write::{format_number, patch, write_atomic, Corrections, OriginCorrection, OriginEdit};

/// A parsed URDF: the links and joints, and the text they came from.
#[derive(Debug, Clone)]
pub struct Urdf {
    /// The `name` attribute of `<robot>`.
    pub name: String,
    /// Name shown in error messages (a path, or `<embedded baxter.urdf>`).
    pub file_name: String,
    /// The original text, byte for byte.
    pub(crate) source: String,
    /// Links in file order.
    pub links: Vec<Link>,
    /// Joints in file order.
    pub joints: Vec<Joint>,
}

/// A `<link>`. Only what kinematics and gravity need is kept.
#[derive(Debug, Clone)]
pub struct Link {
    /// The `name` attribute (unique in the file).
    pub name: String,
    /// Mass properties, if the link has an `<inertial>`.
    pub inertial: Option<Inertial>,
    /// Position of the element in the source.
    pub loc: Loc,
}

/// A link's `<inertial>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Inertial {
    /// Pose of the centre-of-mass (inertia) frame in the link frame (default identity).
    pub origin: Origin,
    /// kg
    pub mass: f64,
    /// `[ixx, ixy, ixz, iyy, iyz, izz]`, kg·m².
    pub inertia: [f64; 6],
}

/// Type of a joint: its `type` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis, within `<limit>` bounds (radians).
    Revolute,
    /// Rotation about the axis without bounds.
    Continuous,
    /// Translation along the axis (metres), within `<limit>` bounds.
    Prismatic,
    /// No motion: the child link is rigidly attached.
    Fixed,
    /// Six degrees of freedom; not supported in a calibrated chain.
    Floating,
    /// Motion in the plane normal to the axis; not supported in a calibrated chain.
    Planar,
}

impl JointKind {
    /// The URDF spelling (`"revolute"`, ...).
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
            JointKind::Fixed => "fixed",
            JointKind::Floating => "floating",
            JointKind::Planar => "planar",
        }
    }
    /// Revolute, continuous or prismatic: one degree of freedom.
    pub fn is_movable(self) -> bool {
        matches!(
            self,
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic
        )
    }
}

/// A `<joint>`.
#[derive(Debug, Clone)]
pub struct Joint {
    /// The `name` attribute (unique in the file).
    pub name: String,
    /// The `type` attribute.
    pub kind: JointKind,
    /// Name of the parent link.
    pub parent: String,
    /// Name of the child link; its frame is the joint frame moved by the joint position.
    pub child: String,
    /// Pose of the joint frame (at `q = 0`) in the parent link frame.
    pub origin: Origin,
    /// Normalised joint axis in the joint frame (default `(1, 0, 0)`).
    pub axis: Unit<Vector3<f64>>,
    /// The `<limit>` element, if any (see [`Joint::bounds`]).
    pub limit: Option<Limit>,
    /// The `<mimic>` element, if any.
    pub mimic: Option<Mimic>,
    /// Position of the `<joint>` element in the source.
    pub loc: Loc,
    /// Where the `origin` element and its attribute values are in the source.
    pub origin_loc: OriginLoc,
}

impl Joint {
    /// `(lower, upper)` of a revolute or prismatic joint that has a `<limit>`; `None`
    /// for continuous joints (unbounded), joints without `<limit>`, and joints that do
    /// not move.
    pub fn bounds(&self) -> Option<(f64, f64)> {
        match self.kind {
            JointKind::Revolute | JointKind::Prismatic => self.limit.map(|l| (l.lower, l.upper)),
            _ => None,
        }
    }
}

/// A `<limit>`: radians (or metres for prismatic joints), N·m (N), rad/s (m/s).
/// Absent attributes read as 0. For continuous joints `lower` and `upper` are kept as
/// written but mean nothing: use [`Joint::bounds`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    /// Lower position bound (rad, or m for prismatic joints).
    pub lower: f64,
    /// Upper position bound (rad, or m for prismatic joints).
    pub upper: f64,
    /// Maximum effort (N·m, or N for prismatic joints).
    pub effort: f64,
    /// Maximum speed (rad/s, or m/s for prismatic joints).
    pub velocity: f64,
}

/// A `<mimic>`: `q = multiplier · q_joint + offset`.
#[derive(Debug, Clone, PartialEq)]
pub struct Mimic {
    /// Name of the joint this one follows.
    pub joint: String,
    /// Gain on the followed joint's position (default 1).
    pub multiplier: f64,
    /// Added position (rad, or m; default 0).
    pub offset: f64,
}

/// An `<origin>`: translation (metres) and fixed-axis roll, pitch, yaw (radians).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Origin {
    /// Translation in the parent frame (m): the `xyz` attribute.
    pub xyz: Vector3<f64>,
    /// Fixed-axis roll, pitch, yaw (rad): the `rpy` attribute.
    pub rpy: Vector3<f64>,
}

impl Origin {
    /// `Trans(xyz) · Rz(yaw) · Ry(pitch) · Rx(roll)` (the rotation of
    /// [`rpy::rotation_from_rpy`], the one owner of the URDF convention).
    pub fn isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(self.xyz),
            UnitQuaternion::from_rotation_matrix(&rpy::rotation_from_rpy(&self.rpy)),
        )
    }
}

/// Line and column (1-based) and byte range of an element in the source.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Loc {
    /// Line (1-based) of the element's start.
    pub(crate) line: u32,
    /// Column (1-based, in characters) of the element's start.
    pub(crate) col: u32,
    /// Byte range of the whole element in [`Urdf::source`].
    pub(crate) bytes: Range<usize>,
}

impl Loc {
    /// A position without a byte range (for a URDF built in memory, see
    /// [`Urdf::in_memory`]).
    pub fn at(line: u32, col: u32) -> Loc {
        Loc {
            line,
            col,
            bytes: 0..0,
        }
    }

    /// Line (1-based) of the element's start.
    pub fn line(&self) -> u32 {
        self.line
    }

    /// Column (1-based, in characters) of the element's start.
    pub fn col(&self) -> u32 {
        self.col
    }

    /// Byte range of the whole element in [`Urdf::source`].
    pub fn bytes(&self) -> Range<usize> {
        self.bytes.clone()
    }
}

/// Byte positions needed to patch a joint's origin in place.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct OriginLoc {
    /// The `<origin .../>` element, if the joint has one.
    pub(crate) element: Option<Range<usize>>,
    /// The value (between the quotes) of its `xyz` attribute, if present.
    pub(crate) xyz_value: Option<Range<usize>>,
    /// The value (between the quotes) of its `rpy` attribute, if present.
    pub(crate) rpy_value: Option<Range<usize>>,
    /// Byte offset just after the origin's tag name (`<origin|`), where a missing
    /// attribute is inserted.
    pub(crate) after_tag_name: Option<usize>,
    /// Byte offset of the start of the joint's first child element, where a missing
    /// `<origin/>` is inserted (or, for an empty `<joint/>`, its end).
    pub(crate) first_child: Option<usize>,
}

impl OriginLoc {
    /// The `<origin .../>` element, if the joint has one.
    pub fn element(&self) -> Option<Range<usize>> {
        self.element.clone()
    }

    /// The value (between the quotes) of its `xyz` attribute, if present.
    pub fn xyz_value(&self) -> Option<Range<usize>> {
        self.xyz_value.clone()
    }

    /// The value (between the quotes) of its `rpy` attribute, if present.
    pub fn rpy_value(&self) -> Option<Range<usize>> {
        self.rpy_value.clone()
    }

    /// Byte offset just after the origin's tag name (`<origin|`).
    pub fn after_tag_name(&self) -> Option<usize> {
        self.after_tag_name
    }

    /// Byte offset of the start of the joint's first child element (or, for an empty
    /// `<joint/>`, its end).
    pub fn first_child(&self) -> Option<usize> {
        self.first_child
    }
}

impl Urdf {
    /// A URDF built in memory, without source text (to state a robot by hand, e.g. as
    /// an independent check of the parser). It has no byte positions, so
    /// [`write::patch`] refuses it.
    pub fn in_memory(name: &str, file_name: &str, links: Vec<Link>, joints: Vec<Joint>) -> Urdf {
        Urdf {
            name: name.to_string(),
            file_name: file_name.to_string(),
            source: String::new(),
            links,
            joints,
        }
    }

    /// The text the URDF was parsed from (byte for byte; every [`Loc`] points into it).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Parses URDF text. `file_name` is used in error messages only.
    pub fn parse(text: &str, file_name: &str) -> Result<Urdf, UrdfError> {
        parse::parse(text, file_name)
    }

    /// Reads and parses a file.
    pub fn from_file(path: &std::path::Path) -> Result<Urdf, UrdfError> {
        let text = std::fs::read_to_string(path).map_err(|e| UrdfError::Io {
            file: path.display().to_string(),
            message: e.to_string(),
        })?;
        Urdf::parse(&text, &path.display().to_string())
    }

    /// The embedded kinematics-only Baxter (both arms).
    pub fn baxter() -> Urdf {
        Urdf::parse(crate::robots::BAXTER_URDF, crate::robots::BAXTER_NAME)
            .expect("embedded Baxter URDF parses")
    }

    /// The link named `name`, if any.
    pub fn link(&self, name: &str) -> Option<&Link> {
        self.links.iter().find(|l| l.name == name)
    }

    /// The joint named `name`, if any.
    pub fn joint(&self, name: &str) -> Option<&Joint> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// The joint whose child is `link`, if any.
    pub fn parent_joint(&self, link: &str) -> Option<&Joint> {
        self.joints.iter().find(|j| j.child == link)
    }

    /// The joints whose parent is `link`, in file order.
    pub fn child_joints<'a>(&'a self, link: &'a str) -> impl Iterator<Item = &'a Joint> + 'a {
        self.joints.iter().filter(move |j| j.parent == link)
    }

    /// Links in the subtree of `link` (without `link`), depth first in file order.
    pub fn descendants(&self, link: &str) -> Vec<String> {
        let mut out = Vec::new();
        self.walk(link, &mut |l, _| out.push(l.to_string()));
        out
    }

    /// Leaf links in the subtree of `link` (`link` itself when it has no child), depth
    /// first in file order.
    pub fn leaves_below(&self, link: &str) -> Vec<String> {
        if self.child_joints(link).next().is_none() {
            return vec![link.to_string()];
        }
        let mut out = Vec::new();
        self.walk(link, &mut |l, _| {
            if self.child_joints(l).next().is_none() {
                out.push(l.to_string())
            }
        });
        out
    }

    /// Visits every link below `link` depth first in file order, with its depth
    /// (children of `link` at 1); a link met twice (a cycle) is not entered again.
    pub fn walk<'a>(&'a self, link: &'a str, visit: &mut dyn FnMut(&'a str, usize)) {
        let mut seen: Vec<&'a str> = vec![link];
        let mut stack: Vec<(&'a str, usize)> = self
            .child_joints(link)
            .map(|j| (j.child.as_str(), 1))
            .collect();
        stack.reverse();
        while let Some((l, depth)) = stack.pop() {
            if seen.contains(&l) {
                continue;
            }
            seen.push(l);
            visit(l, depth);
            let mut children: Vec<(&'a str, usize)> = self
                .child_joints(l)
                .map(|j| (j.child.as_str(), depth + 1))
                .collect();
            children.reverse();
            stack.extend(children);
        }
    }

    /// Links that are nobody's child.
    pub fn root_links(&self) -> Vec<&str> {
        self.links
            .iter()
            .filter(|l| self.parent_joint(&l.name).is_none())
            .map(|l| l.name.as_str())
            .collect()
    }
}

/// Everything that can be wrong with a URDF. Messages name the file, line and column,
/// the element, and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum UrdfError {
    /// The file cannot be read.
    #[error("{file}: {message}")]
    Io {
        /// The path that was read.
        file: String,
        /// The operating system's error.
        message: String,
    },
    /// The text is not well-formed XML (position of the first error).
    #[error("{file}:{line}:{col}: {message}")]
    Xml {
        /// Name of the file (see [`Urdf::file_name`]).
        file: String,
        /// Line (1-based) of the error.
        line: u32,
        /// Column (1-based) of the error.
        col: u32,
        /// What the XML parser reports.
        message: String,
    },
    /// Anything wrong with an element: `element` is e.g. `joint 'left_s0'`.
    #[error("{file}:{line}:{col}: {element}: {message}")]
    Invalid {
        /// Name of the file (see [`Urdf::file_name`]).
        file: String,
        /// Line (1-based) of the offending element or attribute.
        line: u32,
        /// Column (1-based, in characters) of the offending element or attribute.
        col: u32,
        /// Which element, e.g. `joint 'left_s0'` or `link 'torso'`.
        element: String,
        /// What is wrong and, where useful, what was expected.
        message: String,
    },
    /// An origin edit or correction names a joint the URDF does not have.
    #[error(
        "{file}: no joint named '{joint}'{}",
        suggestion.as_ref().map(|s| format!(" (did you mean '{s}'?)")).unwrap_or_default()
    )]
    UnknownJoint {
        /// Name of the URDF file (see [`Urdf::file_name`]).
        file: String,
        /// The joint name that was asked for.
        joint: String,
        /// The most similar joint name, if one is close.
        suggestion: Option<String>,
    },
}
