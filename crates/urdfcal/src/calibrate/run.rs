//! One calibration: checks the inputs fit the chain and dispatches to the method.

use super::error::CalibError;
use super::linear;
use super::nonlinear;
use super::options::{CalibrateOptions, Method};
use super::result::Calibration;
use super::select::cross_validate;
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
    out.sigma_fixed = opts.sigma_fixed;
    if !matches!(method, Method::Lm | Method::Ekf) {
        super::compliance::refuse_linear(method.as_str(), &opts.nonlinear.groups)?;
    }
    if matches!(method, Method::Lm | Method::Ekf) {
        let p = need_poses()?;
        if let Some(cv) = &opts.nonlinear.select {
            let ms = cross_validate(chain, nominal, p, sweeps, opts, cv)?;
            let chosen = CalibrateOptions {
                nonlinear: ms.apply(&opts.nonlinear),
                ..opts.clone()
            };
            nonlinear::run(chain, p, sweeps, &chosen, &mut out)?;
            out.model_selection = Some(ms);
        } else {
            nonlinear::run(chain, p, sweeps, opts, &mut out)?;
        }
        out.residual_scale = residual_scale(chain, &out, p, opts.sigma_m);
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
        if !p.targets().is_empty() || p.orientations().is_some() {
            return Err(CalibError::Invalid(format!(
                "{}: method '{}' fits one point per pose with the linear position model; several targets per pose or measured orientations need method lm (or ekf)",
                p.file,
                method.as_str()
            )));
        }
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
        out.residual_scale = residual_scale(chain, &out, p, opts.sigma_m);
    }
    Ok(out)
}

/// `√(Σ_i ‖(p_i − z_i)/σ_i‖² / (3n − k))` at the estimate (see
/// [`Calibration::residual_scale`]); with measured orientations each pose adds
/// `‖Log(R_mᵀR_p)/σ_rot‖²` and 3 rows.
fn residual_scale(chain: &Chain, cal: &Calibration, poses: &PoseSet, sigma_m: f64) -> Option<f64> {
    let rows = if poses.orientations().is_some() { 6 } else { 3 };
    let dof = (rows * poses.len()).checked_sub(cal.estimated.len())?;
    if dof == 0 || poses.measured().len() != poses.len() {
        return None;
    }
    let kin = chain.kinematics(cal.params.as_slice());
    let deflected = cal
        .compliance
        .as_ref()
        .map(|m| m.deflect_poses(chain, cal.params.as_slice(), poses));
    let poses = deflected.as_ref().unwrap_or(poses);
    let chi2: f64 = (0..poses.len())
        .map(|i| {
            let r = kin.target_position(poses.joints(i), poses.target_of(i)) - poses.measured()[i];
            (r / poses.sigma_of(i, sigma_m)).norm_squared()
                + crate::report::orientation_chi2(&kin, poses, i)
        })
        .sum();
    Some((chi2 / dof as f64).sqrt())
}
