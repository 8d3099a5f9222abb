//! urdfcal: kinematic calibration of serial robot arms described by ROS URDF files.
//!
//! Data flows through the modules in this order:
//!
//! 1. [`urdf`]: read a URDF (keeping the byte position of every element) and splice
//!    edited joint origins back into the original text.
//! 2. [`model`]: a serial chain from a base link to a tip link, its typed parameter
//!    vector ([`model::Params`]), forward kinematics, analytic Jacobians, and the patch
//!    back of a calibration into URDF origin edits ([`model::patch`]).
//! 3. [`params`]: the parameter registry (names, groups, units of every slot), the
//!    paper's scheme, the fix order and the identifiability analysis.
//! 4. [`data`]: measurement files (poses, sweeps) in and out.
//! 5. [`sim`]: simulated robots and measurements.
//! 6. [`axis`]: plane and circle fits of the screw-axis method, every sweep of a file,
//!    and the joint orientations they give.
//! 7. [`estimate`]: generic estimators (Kalman filter, least squares,
//!    Levenberg–Marquardt, EKF) on matrices and abstract problems.
//! 8. [`problem`]: the measurement models the estimators fit (residual blocks per
//!    measurement kind, the paper's linear position model).
//! 9. [`report`]: error statistics, the noise floor, information → covariance → bound.
//! 10. [`mod@calibrate`]: the top layer: one calibration (dispatch to the stages), every
//!     method on one data set, studies over simulations, the JSON report.
//! 11. [`plan`]: planning a campaign: the joint vectors that identify the parameters
//!     best (D-optimal, O4) and the axis method's sweep schedule.
//! 12. [`export`]: the result as text for people and robot descriptions: a Markdown
//!     summary, xacro properties, YAML.
//! 13. [`compensate`]: after a calibration, the joint commands that make the
//!     calibrated arm reach given targets (damped least-squares inverse kinematics).
//!
//! Beside them, [`plausible`] holds the plausibility limits on inputs (origins, joint
//! values, σ) and the warnings about a URDF read anyway (xacro, missing `<limit>`).
//!
//! Each stage imports only from the stages above it. A dependable SVD (nalgebra 0.34's
//! is not) and the spelling of option values are private helpers.
//!
//! Units are SI throughout (metres, radians).
//!
//! ```
//! use urdfcal::{calibrate, CalibrateOptions, Chain, Method};
//! use urdfcal::sim::{paper_robot, simulate, SimOptions};
//! use urdfcal::urdf::Urdf;
//!
//! // The paper's simulated Baxter, calibrated by least squares on 60 poses.
//! let robot = paper_robot(&Urdf::baxter(), false).unwrap();
//! let sim = simulate(robot, &SimOptions { n_identify: 60, ..SimOptions::default() }).unwrap();
//! let chain: &Chain = &sim.robot.chain;
//! let opts = CalibrateOptions { method: Method::Lsq, ..CalibrateOptions::default() };
//! let cal = calibrate(chain, &sim.robot.nominal_params, Some(&sim.identify), None, &opts).unwrap();
//! assert_eq!(cal.estimated.len(), 17);
//! let tool_error = (cal.params.tool() - sim.robot.true_params.tool()).norm();
//! assert!(tool_error < 5e-3, "{tool_error}");
//! ```

// Errors carry the context a user needs (file, line, joint, value); they are returned
// once per failed call, never in a hot loop, so their size does not matter.
#![allow(clippy::result_large_err)]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod axis;
pub mod calibrate;
pub mod compensate;
pub mod data;
pub mod estimate;
pub mod export;
mod linalg;
pub mod model;
mod names;
pub mod params;
pub mod plan;
pub mod plausible;
pub mod problem;
pub mod report;
pub mod robots;
pub mod show;
pub mod sim;
pub mod urdf;

pub use calibrate::{calibrate, CalibError, CalibrateOptions, Calibration, Method};
pub use data::{PoseSet, SweepSet};
pub use model::{Chain, Params};
pub use names::ParseNameError;
pub use urdf::Urdf;

/// Whose fault an error is: what the command line's exit code tells.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The input (files, options, data that cannot support the fit): the message says
    /// what to change.
    Input,
    /// A numerical failure inside urdfcal (a NaN in a Jacobian, a solver that broke):
    /// a bug to report.
    Internal,
}
