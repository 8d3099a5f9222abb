//! Plausibility limits and warnings about what would otherwise pass unnoticed: the
//! library's [`urdfcal::plausible`] checks, printed, plus the limits on flags.
//!
//! Limits (exit 2, the limit in the message; README "Plausibility limits"):
//! * a URDF joint origin coordinate, a `--tool` coordinate or a corrections `xyz`
//!   beyond [`MAX_COORD_M`] (100 m);
//! * a joint value in a poses or sweeps file, or a corrections `rpy` angle, beyond
//!   ±[`MAX_JOINT_VALUE`] (1e4 rad, or m for prismatic joints);
//! * a noise or σ flag beyond [`MAX_SIGMA_MM`] (1 m), or negative (0 is noise-free);
//!   `--sigma-rot-mrad` beyond [`MAX_SIGMA_MRAD`] (1 rad);
//!
//! Warnings (stderr, the run goes on): `xacro:` elements in a URDF (they are not
//! expanded), a revolute joint without `<limit>`.

use crate::common::{CliError, CliResult};
use urdfcal::data::{PoseSet, SweepSet};
use urdfcal::plausible::{self, Finding, JointValue};
pub use urdfcal::plausible::{MAX_COORD_M, MAX_JOINT_VALUE, MAX_SIGMA_MM, MAX_SIGMA_MRAD};
use urdfcal::show::fmt_num;
use urdfcal::urdf::Urdf;

impl From<Finding> for CliError {
    fn from(f: Finding) -> CliError {
        CliError::Input {
            message: f.message,
            hint: f.hint,
        }
    }
}

/// Refuses a URDF with a joint origin beyond [`MAX_COORD_M`]; warns about `xacro:`
/// elements and revolute joints without `<limit>` ([`plausible::urdf_warnings`]).
pub fn urdf(urdf: &Urdf) -> CliResult {
    plausible::urdf_origins(urdf)?;
    // A command may load its URDF twice (study): warn once per process.
    static WARNED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    if WARNED.swap(true, std::sync::atomic::Ordering::Relaxed) {
        return Ok(());
    }
    for w in plausible::urdf_warnings(urdf) {
        eprintln!("warning: {}", w.message);
    }
    Ok(())
}

/// Refuses a `--tool` coordinate beyond [`MAX_COORD_M`].
pub fn tool(point: &[f64; 3]) -> CliResult {
    if let Some(v) = plausible::beyond_coord(point) {
        return Err(CliError::with_hint(
            format!(
                "--tool: coordinate {} m is beyond the plausibility limit of {} m",
                fmt_num(v),
                fmt_num(MAX_COORD_M)
            ),
            "--tool is in metres, in the tip link frame (e.g. --tool 0,0,0.1)",
        ));
    }
    Ok(())
}

/// The finding of a joint value beyond the limit in the file given with `flag`.
fn joint_value_error(e: JointValue, flag: &str) -> CliError {
    e.finding(&format!("the file given with {flag}")).into()
}

/// Refuses a joint value beyond ±[`MAX_JOINT_VALUE`] in a poses file (given by `flag`).
pub fn joint_values(poses: &PoseSet, flag: &str) -> CliResult {
    plausible::pose_joint_values(poses).map_err(|e| joint_value_error(e, flag))
}

/// [`joint_values`] for a sweeps file.
pub fn sweep_joint_values(sweeps: &SweepSet, flag: &str) -> CliResult {
    plausible::sweep_joint_values(sweeps).map_err(|e| joint_value_error(e, flag))
}

/// A noise or σ flag in millimetres: 0 (noise-free) up to [`MAX_SIGMA_MM`]; returns
/// metres.
pub fn sigma_mm(flag: &str, mm: f64) -> CliResult<f64> {
    if !(mm.is_finite() && mm >= 0.0) {
        return Err(CliError::with_hint(
            format!(
                "{flag} must be a non-negative number, got {} (0 means noise-free)",
                fmt_num(mm)
            ),
            format!("give {flag} in millimetres, e.g. {flag} 1"),
        ));
    }
    if mm > MAX_SIGMA_MM {
        return Err(CliError::with_hint(
            format!(
                "{flag} {} mm is beyond the plausibility limit of {} mm (1 m)",
                fmt_num(mm),
                fmt_num(MAX_SIGMA_MM)
            ),
            format!("{flag} is in millimetres, e.g. {flag} 1 for 1 mm"),
        ));
    }
    Ok(mm * 1e-3)
}

/// An orientation σ flag in milliradians: 0 up to [`MAX_SIGMA_MRAD`]; returns radians.
pub fn sigma_mrad(flag: &str, mrad: f64) -> CliResult<f64> {
    if !(mrad.is_finite() && (0.0..=MAX_SIGMA_MRAD).contains(&mrad)) {
        return Err(CliError::with_hint(
            format!(
                "{flag} must be a number from 0 to {} mrad (1 rad), got {}",
                fmt_num(MAX_SIGMA_MRAD),
                fmt_num(mrad)
            ),
            format!("{flag} is in milliradians, e.g. {flag} 5"),
        ));
    }
    Ok(mrad * 1e-3)
}
