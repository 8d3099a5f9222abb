//! One calibration, from measurements to a corrected parameter vector: the top layer.
//!
//! [`calibrate`] dispatches to the stages: the axis fits ([`crate::axis`]), the
//! measurement models ([`crate::problem`]), the identifiability analysis
//! ([`crate::params::selection`], driven by [`identify`]) and the estimators
//! ([`crate::estimate`]). [`compare`] runs every method on one data set (with or
//! without the truth), [`study`] over seeded simulations ([`study_rows`] its summary
//! table), and [`report`] assembles the JSON report of a calibration.
//!
//! Methods (the paper's §2 and its Table 6):
//!
//! * [`Method::Axis`]: the screw-axis method alone: each swept joint's axis from a
//!   plane fit, converted to the joint frame's orientation by walking the chain
//!   ([`crate::axis::orient`]); positions stay nominal.
//! * [`Method::Kf`]: the linear Kalman filter on the paper's identifiable position
//!   parameters ([`crate::params::scheme`]: the origin coordinates not along their joint
//!   axis, and the tool point), orientations nominal.
//! * [`Method::AxisKf`]: the paper's two-step method: orientations from the axes, then
//!   the filter on positions.
//! * [`Method::Lsq`]: least squares (QR) on the same linear model.
//! * [`Method::Lm`]: full nonlinear identification by Levenberg–Marquardt over the
//!   selected parameter groups ([`NonlinearOptions::groups`]), after an identifiability
//!   analysis; sweeps, when given, enter as axis-direction priors ([`nonlinear`]).
//! * [`Method::Ekf`]: an extended Kalman filter over the same parameters.
//!
//! After a fit, [`verdict`] tests whether it is usable (its residuals against the
//! stated noise), [`frame`] whether the measurements are in another frame than the
//! base, and [`fingerprint`] names the URDF, chain and tool a report was made for.
//!
//! The filter's settings are a [`KfConfig`]: the statistically right default (`Q = 0`,
//! `R = σ²I`, vague `P0`: the filter equals least squares and `P` is the estimate's
//! covariance), the paper's (`P0 = Q = 1e-4 I`, `R = 1e-2 I`, SI units) or the unit mix
//! that reproduces the paper's Table 4 (`P0 = Q = 1e-4 m²`, `R = 1e-2 mm²`).

pub mod compare;
pub mod compliance;
mod error;
pub mod fingerprint;
pub mod frame;
pub mod identify;
mod linear;
pub mod model;
pub mod nonlinear;
mod options;
mod relin;
pub mod report;
mod result;
mod run;
pub mod select;
pub mod study;
pub mod study_rows;
pub mod twin;
pub mod twin_study;
pub mod verdict;

pub use crate::axis::{JointAxis, SweepFit};
pub use crate::params::Selection;
pub use error::CalibError;
pub use identify::{axis_priors, identifiability};
pub use model::{CvOptions, GroupPrior, GroupPriors, WeakRule};
pub use options::{
    CalibrateOptions, EkfConfig, EkfPreset, KfConfig, KfPreset, Method, NonlinearOptions,
};
pub use result::{Calibration, DownweightedPose, EkfSummary, LmLeg, LmSummary, Refit, WeakParam};
pub use run::calibrate;
pub use select::{CvCandidate, ModelSelection};
