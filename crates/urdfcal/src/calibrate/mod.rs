//! One calibration, from measurements to a corrected parameter vector: the top layer.
//!
//! [`calibrate`] dispatches to the stages: the axis fits ([`crate::axis`]), the
//! measurement models ([`crate::problem`]), the identifiability analysis
//! ([`crate::params::selection`], driven by [`identify`]) and the estimators
//! ([`crate::estimate`]). [`compare`] runs every method on one data set (with or
//! without the truth), [`study`] over seeded simulations, and [`report`] assembles the
//! JSON report of a calibration.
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
//! The filter's settings are a [`KfConfig`]: the statistically right default (`Q = 0`,
//! `R = σ²I`, vague `P0`: the filter equals least squares and `P` is the estimate's
//! covariance), the paper's (`P0 = Q = 1e-4 I`, `R = 1e-2 I`, SI units) or the unit mix
//! that reproduces the paper's Table 4 (`P0 = Q = 1e-4 m²`, `R = 1e-2 mm²`).

pub mod compare;
mod error;
pub mod identify;
mod linear;
pub mod nonlinear;
mod options;
pub mod report;
mod result;
pub mod study;

pub use crate::axis::{JointAxis, SweepFit};
pub use crate::params::Selection;
pub use error::CalibError;
pub use identify::{axis_priors, identifiability};
pub use options::{
    CalibrateOptions, EkfConfig, EkfPreset, KfConfig, KfPreset, Method, NonlinearOptions,
};
pub use result::{Calibration, DownweightedPose, EkfSummary, LmLeg, LmSummary, Refit};

use crate::data::{PoseSet, SweepSet};
use crate::model::{Chain, Params};
use crate::params::Registry;

/// Calibrates `chain` starting from the full parameter vector `nominal`.
pub fn calibrate(
    chain: &Chain,
    nominal: &Params,
    poses: Option<&PoseSet>,
    sweeps: Option<&SweepSet>,
    opts: &CalibrateOptions,
) -> Result<Calibration, CalibError> {
    let method = opts.method;
    if nominal.layout() != chain.layout() {
        return Err(CalibError::Invalid(format!(
            "the parameter vector is for {} movable joints, the chain {} -> {} has {}",
            nominal.layout().n_joints,
            chain.base_link,
            chain.tip_link,
            chain.dof()
        )));
    }
    let mut out = Calibration::at_nominal(method, Registry::new(chain), nominal);
    let need_poses = || {
        poses.ok_or(CalibError::Missing {
            method: method.as_str(),
            what: "poses (--poses)",
        })
    };
    if matches!(method, Method::Lm | Method::Ekf) {
        nonlinear::run(chain, need_poses()?, sweeps, opts, &mut out)?;
        return Ok(out);
    }
    if method.needs_sweeps() {
        let s = sweeps.ok_or(CalibError::Missing {
            method: method.as_str(),
            what: "sweeps (--sweeps)",
        })?;
        linear::axes(chain, s, opts, &mut out)?;
    }
    if method.needs_poses() {
        let p = need_poses()?;
        if p.joint_names
            .iter()
            .map(String::as_str)
            .ne(chain.joint_names())
        {
            return Err(CalibError::Invalid(format!(
                "{}: the poses' joint columns are not the chain's joints",
                p.file
            )));
        }
        linear::positions(chain, p, opts, &mut out)?;
    }
    Ok(out)
}
