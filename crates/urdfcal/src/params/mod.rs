//! The typed parameter registry: one named [`Param`] per slot of the full parameter
//! vector of a chain (layout in [`crate::model::layout`]).
//!
//! Names are `<joint>.origin.{x,y,z}` (origin translation, m), `<joint>.dphi.{x,y,z}`
//! (orientation error, rad), `<joint>.offset` (joint offset, rad or m), `base.{x,y,z}`
//! (m), `base.{rx,ry,rz}` (base rotation vector, rad) and `tool.{x,y,z}` (m; with
//! several targets, `tool.<target>.{x,y,z}` per target, [`crate::model::targets`]). Parameters
//! fall into the [`Group`]s `positions`, `orientations`, `offsets`, `base`, `tool`.
//! Two non-geometric groups follow (see [`crate::model::compliance`]): `compliance`, one
//! `<joint>.compliance` per movable joint (rad/(N·m), or m/N for a prismatic joint), and
//! `payload`, the single `payload.mass` (kg).
//!
//! ```
//! use urdfcal::model::Chain;
//! use urdfcal::params::{Group, Registry};
//! use urdfcal::urdf::Urdf;
//! let urdf = Urdf::parse(r#"<robot name="one">
//!   <link name="base"/> <link name="hand"/>
//!   <joint name="left_s0" type="revolute"><parent link="base"/><child link="hand"/>
//!     <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
//! </robot>"#, "one.urdf").unwrap();
//! let chain = Chain::new(&urdf, "base", "hand").unwrap();
//! let reg = Registry::new(&chain);
//! assert_eq!(reg.len(), 18);
//! assert_eq!(reg.index_of("left_s0.compliance"), Some(16));
//! assert_eq!(reg.index_of("payload.mass"), Some(17));
//! assert_eq!(reg.index_of("left_s0.dphi.z"), Some(5));
//! assert_eq!(reg.index_of("tool.x"), Some(13));
//! let groups: Vec<Group> = "offsets,tool".split(',').map(|s| s.parse().unwrap()).collect();
//! assert_eq!(reg.groups(&groups), vec![6, 13, 14, 15]);
//! ```

use std::fmt;
use std::str::FromStr;

use crate::model::{Chain, Layout, Motion};
use serde::{Deserialize, Serialize};

/// A family of parameters, selectable on the command line. Serialised as its spelling
/// (`"positions"`, ...).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Group {
    /// Origin translations `t_j` of the movable joints.
    Positions,
    /// Orientation errors `dphi_j`.
    Orientations,
    /// Joint offsets.
    Offsets,
    /// Base frame translation and rotation.
    Base,
    /// Tool point.
    Tool,
    /// Joint compliances (rad/(N·m)): the joint deflects by `c_j · g_j(q)` under gravity.
    Compliance,
    /// Payload mass (kg) at the payload point.
    Payload,
}

impl Group {
    /// The five geometric groups, in the order their slots first appear in the full
    /// vector.
    pub const ALL: [Group; 5] = [
        Group::Positions,
        Group::Orientations,
        Group::Offsets,
        Group::Base,
        Group::Tool,
    ];

    /// The non-geometric groups (after [`Group::ALL`] in the full vector): only the
    /// nonlinear methods estimate them, from the URDF's masses.
    pub const NON_GEOMETRIC: [Group; 2] = [Group::Compliance, Group::Payload];

    /// Whether the group is [`Group::Compliance`] or [`Group::Payload`].
    pub fn is_non_geometric(self) -> bool {
        Group::NON_GEOMETRIC.contains(&self)
    }

    /// The command-line spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Group::Positions => "positions",
            Group::Orientations => "orientations",
            Group::Offsets => "offsets",
            Group::Base => "base",
            Group::Tool => "tool",
            Group::Compliance => "compliance",
            Group::Payload => "payload",
        }
    }
}

impl fmt::Display for Group {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// An unknown parameter group name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown parameter group '{input}'; valid groups: positions, orientations, offsets, base, tool, compliance, payload"
)]
#[non_exhaustive]
pub struct ParseGroupError {
    /// The text that was given, as given.
    pub input: String,
}

impl FromStr for Group {
    type Err = ParseGroupError;
    /// Case-insensitive, surrounding blanks ignored.
    fn from_str(s: &str) -> Result<Group, ParseGroupError> {
        let t = s.trim().to_ascii_lowercase();
        Group::ALL
            .into_iter()
            .chain(Group::NON_GEOMETRIC)
            .find(|g| g.as_str() == t)
            .ok_or_else(|| ParseGroupError {
                input: s.to_string(),
            })
    }
}

/// What a slot of the full parameter vector means. `axis` is 0, 1, 2 for x, y, z.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ParamKind {
    /// Component of the origin translation `t_j` of a movable joint, in its parent link
    /// frame (m): the URDF `xyz`.
    OriginXyz {
        /// Index of the movable joint in [`Chain::joints`].
        joint: usize,
        /// Component: 0, 1, 2 for x, y, z.
        axis: usize,
    },
    /// Component of the orientation error `dphi_j`, a rotation vector applied after the
    /// nominal URDF `rpy` (rad).
    Dphi {
        /// Index of the movable joint in [`Chain::joints`].
        joint: usize,
        /// Component: 0, 1, 2 for x, y, z.
        axis: usize,
    },
    /// Joint offset `o_j`, added to the joint position (rad, or m for a prismatic joint).
    Offset {
        /// Index of the movable joint in [`Chain::joints`].
        joint: usize,
    },
    /// Component of the base translation `b` in the measurement frame (m).
    BaseXyz {
        /// Component: 0, 1, 2 for x, y, z.
        axis: usize,
    },
    /// Component of the base rotation vector `br` (rad).
    BaseRot {
        /// Component: 0, 1, 2 for x, y, z.
        axis: usize,
    },
    /// Component of the tool point in the tip link frame (m).
    Tool {
        /// Component: 0, 1, 2 for x, y, z.
        axis: usize,
    },
    /// Component of the tool point of target `target ≥ 1` (tip link frame, m) when the
    /// chain has several targets ([`crate::model::targets`]); target 0 is [`ParamKind::Tool`].
    TargetTool {
        /// Index of the target in [`Chain::targets`] (at least 1).
        target: usize,
        /// Component: 0, 1, 2 for x, y, z.
        axis: usize,
    },
    /// Compliance `c_j` of a movable joint (rad/(N·m), m/N for a prismatic joint).
    Compliance {
        /// Index of the movable joint in [`Chain::joints`].
        joint: usize,
    },
    /// Payload mass (kg).
    PayloadMass,
}

impl ParamKind {
    /// The movable joint the parameter belongs to, if any.
    pub fn joint(self) -> Option<usize> {
        match self {
            ParamKind::OriginXyz { joint, .. }
            | ParamKind::Dphi { joint, .. }
            | ParamKind::Offset { joint }
            | ParamKind::Compliance { joint } => Some(joint),
            _ => None,
        }
    }

    /// The group the parameter belongs to.
    pub fn group(self) -> Group {
        match self {
            ParamKind::OriginXyz { .. } => Group::Positions,
            ParamKind::Dphi { .. } => Group::Orientations,
            ParamKind::Offset { .. } => Group::Offsets,
            ParamKind::BaseXyz { .. } | ParamKind::BaseRot { .. } => Group::Base,
            ParamKind::Tool { .. } | ParamKind::TargetTool { .. } => Group::Tool,
            ParamKind::Compliance { .. } => Group::Compliance,
            ParamKind::PayloadMass => Group::Payload,
        }
    }
}

/// Unit of a parameter. Serialised as its SI symbol (`"m"`, `"rad"`, `"rad/(N m)"`,
/// `"m/N"`, `"kg"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Unit {
    /// Metres.
    #[serde(rename = "m")]
    Metre,
    /// Radians.
    #[serde(rename = "rad")]
    Radian,
    /// Compliance of a revolute joint, rad/(N·m).
    #[serde(rename = "rad/(N m)")]
    RadianPerNewtonMetre,
    /// Compliance of a prismatic joint, m/N.
    #[serde(rename = "m/N")]
    MetrePerNewton,
    /// Kilograms.
    #[serde(rename = "kg")]
    Kilogram,
}

impl Unit {
    /// SI symbol: `m`, `rad`, `rad/(N m)`, `m/N`, `kg`.
    pub fn symbol(self) -> &'static str {
        match self {
            Unit::Metre => "m",
            Unit::Radian => "rad",
            Unit::RadianPerNewtonMetre => "rad/(N m)",
            Unit::MetrePerNewton => "m/N",
            Unit::Kilogram => "kg",
        }
    }

    /// Whether the unit is a geometric one (m or rad).
    pub fn is_geometric(self) -> bool {
        matches!(self, Unit::Metre | Unit::Radian)
    }
}

/// One named parameter.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Param {
    /// What the slot means.
    pub kind: ParamKind,
    /// Name, e.g. `left_s0.origin.x`, `base.rz`, `tool.y` (module docs).
    pub name: String,
    /// Its group (`kind.group()`).
    pub group: Group,
    /// Unit of its value: metres or radians (compliance and payload: see [`Unit`]).
    pub unit: Unit,
}

/// All parameters of a chain; `params[i]` describes slot `i` of the full vector.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Registry {
    /// Slot layout of the chain's full parameter vector.
    pub layout: Layout,
    /// One entry per slot, in slot order.
    pub params: Vec<Param>,
}

const XYZ: [&str; 3] = ["x", "y", "z"];

impl Registry {
    /// The parameters of `chain`, in slot order.
    pub fn new(chain: &Chain) -> Registry {
        let layout = chain.layout();
        let mut params = Vec::with_capacity(layout.len());
        let mut push = |kind: ParamKind, name: String, unit: Unit| {
            params.push(Param {
                kind,
                name,
                group: kind.group(),
                unit,
            })
        };
        for (joint, j) in chain.joints.iter().enumerate() {
            for (axis, a) in XYZ.iter().enumerate() {
                push(
                    ParamKind::OriginXyz { joint, axis },
                    format!("{}.origin.{a}", j.name),
                    Unit::Metre,
                );
            }
            for (axis, a) in XYZ.iter().enumerate() {
                push(
                    ParamKind::Dphi { joint, axis },
                    format!("{}.dphi.{a}", j.name),
                    Unit::Radian,
                );
            }
            let unit = match j.motion {
                Motion::Revolute => Unit::Radian,
                Motion::Prismatic => Unit::Metre,
            };
            push(
                ParamKind::Offset { joint },
                format!("{}.offset", j.name),
                unit,
            );
        }
        for (axis, a) in XYZ.iter().enumerate() {
            push(
                ParamKind::BaseXyz { axis },
                format!("base.{a}"),
                Unit::Metre,
            );
        }
        for (axis, a) in XYZ.iter().enumerate() {
            push(
                ParamKind::BaseRot { axis },
                format!("base.r{a}"),
                Unit::Radian,
            );
        }
        // Without targets `tool.x`; with them `tool.<target>.x`, target 0 in the tool
        // slots and the others after them (model::targets).
        let tool_name = |k: usize, a: &str| match chain.targets().get(k) {
            Some(t) => format!("tool.{t}.{a}"),
            None => format!("tool.{a}"),
        };
        for (axis, a) in XYZ.iter().enumerate() {
            push(ParamKind::Tool { axis }, tool_name(0, a), Unit::Metre);
        }
        for target in 1..=layout.extra_tools {
            for (axis, a) in XYZ.iter().enumerate() {
                push(
                    ParamKind::TargetTool { target, axis },
                    tool_name(target, a),
                    Unit::Metre,
                );
            }
        }
        for (joint, j) in chain.joints.iter().enumerate() {
            let unit = match j.motion {
                Motion::Revolute => Unit::RadianPerNewtonMetre,
                Motion::Prismatic => Unit::MetrePerNewton,
            };
            push(
                ParamKind::Compliance { joint },
                format!("{}.compliance", j.name),
                unit,
            );
        }
        push(
            ParamKind::PayloadMass,
            "payload.mass".to_string(),
            Unit::Kilogram,
        );
        debug_assert_eq!(params.len(), layout.len());
        Registry { layout, params }
    }

    /// Number of slots: `8 n + 10` for `n` movable joints.
    pub fn len(&self) -> usize {
        self.params.len()
    }

    /// Whether there are no slots (never, for a registry built by [`Registry::new`]).
    pub fn is_empty(&self) -> bool {
        self.params.is_empty()
    }

    /// Slot of the parameter called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.params.iter().position(|p| p.name == name)
    }

    /// Slots of the parameters in any of `groups`, ascending.
    pub fn groups(&self, groups: &[Group]) -> Vec<usize> {
        self.params
            .iter()
            .enumerate()
            .filter(|(_, p)| groups.contains(&p.group))
            .map(|(i, _)| i)
            .collect()
    }

    /// Slot of a parameter kind (the inverse of `params[i].kind`).
    pub fn index_of_kind(&self, kind: ParamKind) -> usize {
        let l = &self.layout;
        match kind {
            ParamKind::OriginXyz { joint, axis } => l.origin_xyz(joint) + axis,
            ParamKind::Dphi { joint, axis } => l.dphi(joint) + axis,
            ParamKind::Offset { joint } => l.offset(joint),
            ParamKind::BaseXyz { axis } => l.base_xyz() + axis,
            ParamKind::BaseRot { axis } => l.base_rot() + axis,
            ParamKind::Tool { axis } => l.tool() + axis,
            ParamKind::TargetTool { target, axis } => l.extra_tool(target) + axis,
            ParamKind::Compliance { joint } => l.compliance(joint),
            ParamKind::PayloadMass => l.payload_mass(),
        }
    }

    /// Names of all parameters, in slot order.
    pub fn names(&self) -> Vec<&str> {
        self.params.iter().map(|p| p.name.as_str()).collect()
    }
}
pub mod fix;
pub mod identifiability;
pub mod scheme;
pub mod selection;

pub use crate::model::Params;
pub use fix::{fix_order, fix_priority};
pub use selection::{SelectError, Selection, Unseen};
