//! Serial chains, forward kinematics and analytic Jacobians.
//!
//! A [`Chain`] is the path from a base link to a tip link of a [`Urdf`](crate::urdf::Urdf)
//! (see [`chain`]). Its kinematics are parameterised by the full parameter vector of
//! [`layout`]: per movable joint `j` the origin translation `t_j`, a small rotation
//! `dphi_j` applied after the nominal URDF rpy, and a joint offset `o_j`; then the base
//! frame (`Trans(b)·Exp(br)`, world = measurement frame) and the tool point (tip frame):
//!
//! ```text
//! F_j = F_{j-1} · prev_from_parent_j · Trans(t_j) · R(rpy_j) · Exp(dphi_j) · Motion(a_j, q_j + o_j)
//! tool_world = Trans(b)·Exp(br) · F_{n-1} · last_from_tip · tool
//! ```
//!
//! [`Chain::kinematics`] precomputes a [`Kinematics`] for one parameter vector; it
//! evaluates forward kinematics ([`kinematics`]) and Jacobians ([`jacobian`]) for many
//! joint vectors without allocating. [`gravity`] gives the joint torques that hold the
//! chain against gravity, from the URDF's `<inertial>` masses, and [`compliance`] the
//! joints' deflection under those torques. [`hint`] chooses a chain's default ends and
//! says how to choose them when a chain cannot be built.
//!
//! ```
//! use nalgebra::Vector3;
//! use urdfcal::model::Chain;
//! use urdfcal::urdf::Urdf;
//! // A planar two-link arm: joints about z, links of 1 m along x.
//! let urdf = Urdf::parse(r#"<robot name="planar">
//!   <link name="base"/> <link name="l1"/> <link name="l2"/>
//!   <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/>
//!     <axis xyz="0 0 1"/></joint>
//!   <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
//!     <origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint>
//! </robot>"#, "planar.urdf").unwrap();
//! let chain = Chain::new(&urdf, "base", "l2").unwrap();
//! let params = chain.nominal_params(Vector3::new(1.0, 0.0, 0.0));
//! let k = chain.kinematics(params.as_slice());
//! let p = k.tool_position(&[std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2]);
//! assert!((p - Vector3::new(1.0, 1.0, 0.0)).norm() < 1e-15);
//! ```

pub mod axis_jacobian;
pub mod chain;
pub mod compliance;
pub mod error;
pub mod gravity;
pub mod hint;
pub mod jacobian;
pub mod kinematics;
pub mod layout;
pub mod param_vector;
pub mod patch;
pub(crate) mod rebase;
pub mod so3;
pub mod targets;
pub(crate) mod trig;

pub use axis_jacobian::AxisGeometry;
pub use chain::{Chain, ChainJoint, ChainLink, Motion};
pub use compliance::ComplianceModel;
pub use error::{ChainError, ModelError};
pub use gravity::{GravityError, GravityTorques, MassModel, Payload};
pub use kinematics::Kinematics;
pub use layout::Layout;
pub use param_vector::{Params, ParamsLengthError};

/// Base link of the default chain (the embedded Baxter's left arm).
pub const BAXTER_LEFT_BASE: &str = "base";
/// Tip link of the default chain (the embedded Baxter's left arm).
pub const BAXTER_LEFT_TIP: &str = "left_hand_link";

impl Default for Chain {
    /// The embedded Baxter's left arm, `base` -> `left_hand_link`.
    fn default() -> Chain {
        Chain::baxter_left_arm()
    }
}
