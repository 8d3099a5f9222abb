//! Plausibility limits and warnings about what would otherwise pass unnoticed.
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
use urdfcal::show::fmt_num;
use urdfcal::urdf::{JointKind, Urdf};

/// Largest plausible coordinate of a URDF origin, the tool point or a correction, m.
pub const MAX_COORD_M: f64 = 100.0;
/// Largest plausible joint value (rad, or m for prismatic joints).
pub const MAX_JOINT_VALUE: f64 = 1e4;
/// Largest plausible noise or σ, millimetres (1 m).
pub const MAX_SIGMA_MM: f64 = 1000.0;
/// Largest plausible orientation σ, milliradians (1 rad).
pub const MAX_SIGMA_MRAD: f64 = 1000.0;

/// Refuses a URDF with a joint origin beyond [`MAX_COORD_M`]; warns about `xacro:`
/// elements and revolute joints without `<limit>`.
pub fn urdf(urdf: &Urdf) -> CliResult {
    for j in &urdf.joints {
        if let Some(v) = j.origin.xyz.iter().find(|v| v.abs() > MAX_COORD_M) {
            return Err(CliError::with_hint(
                format!(
                    "{}:{}:{}: joint '{}': origin coordinate {} m is beyond the plausibility \
                     limit of {} m",
                    urdf.file_name,
                    j.loc.line(),
                    j.loc.col(),
                    j.name,
                    fmt_num(*v),
                    fmt_num(MAX_COORD_M)
                ),
                "URDF origins are in metres: fix the <origin xyz=...> of that joint",
            ));
        }
        if let Some(v) = j.origin.rpy.iter().find(|v| v.abs() > MAX_JOINT_VALUE) {
            return Err(CliError::with_hint(
                format!(
                    "{}:{}:{}: joint '{}': origin angle {} rad is beyond the plausibility \
                     limit of {} rad",
                    urdf.file_name,
                    j.loc.line(),
                    j.loc.col(),
                    j.name,
                    fmt_num(*v),
                    fmt_num(MAX_JOINT_VALUE)
                ),
                "URDF rpy angles are in radians: fix the <origin rpy=...> of that joint",
            ));
        }
    }
    // A command may load its URDF twice (study): warn once per process.
    static WARNED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    if WARNED.swap(true, std::sync::atomic::Ordering::Relaxed) {
        return Ok(());
    }
    warn_xacro(urdf);
    for j in &urdf.joints {
        if j.kind == JointKind::Revolute && j.limit.is_none() {
            eprintln!(
                "warning: {}:{}:{}: revolute joint '{}' has no <limit>: its range is unknown \
                 (random and simulated poses use [-pi, pi]); add <limit lower=... upper=.../> \
                 or make it type=\"continuous\"",
                urdf.file_name,
                j.loc.line(),
                j.loc.col(),
                j.name
            );
        }
    }
    Ok(())
}

/// Warns once about `xacro:` elements (left unexpanded: macros, properties and
/// includes are ignored), with the command that expands the file.
fn warn_xacro(urdf: &Urdf) {
    let text = urdf.source();
    let count = text.matches("<xacro:").count();
    let Some(first) = text.find("<xacro:") else {
        return;
    };
    let line = text[..first].matches('\n').count() + 1;
    let tag: String = text[first + 1..]
        .chars()
        .take_while(|c| !c.is_whitespace() && *c != '>' && *c != '/')
        .collect();
    let stem = urdf
        .file_name
        .strip_suffix(".xacro")
        .unwrap_or(&urdf.file_name)
        .to_string();
    let out = match stem.strip_suffix(".urdf") {
        Some(s) => format!("{s}.expanded.urdf"),
        None => format!("{stem}.expanded.urdf"),
    };
    eprintln!(
        "warning: {}:{line}: {count} xacro element(s) (first <{tag}>) are not expanded and \
         are ignored; expand the file first: xacro {} > {out}",
        urdf.file_name, urdf.file_name
    );
}

/// Refuses a `--tool` coordinate beyond [`MAX_COORD_M`].
pub fn tool(point: &[f64; 3]) -> CliResult {
    if let Some(v) = point.iter().find(|v| v.abs() > MAX_COORD_M) {
        return Err(CliError::with_hint(
            format!(
                "--tool: coordinate {} m is beyond the plausibility limit of {} m",
                fmt_num(*v),
                fmt_num(MAX_COORD_M)
            ),
            "--tool is in metres, in the tip link frame (e.g. --tool 0,0,0.1)",
        ));
    }
    Ok(())
}

/// Refuses a joint value beyond ±[`MAX_JOINT_VALUE`] in a poses file (given by `flag`).
pub fn joint_values(poses: &PoseSet, flag: &str) -> CliResult {
    for i in 0..poses.len() {
        let q = poses.joints(i);
        if let Some(k) = q.iter().position(|v| v.abs() > MAX_JOINT_VALUE) {
            return Err(joint_value_error(
                poses.file(),
                poses.lines().get(i).copied().unwrap_or(0),
                &poses.joint_names()[k],
                q[k],
                flag,
            ));
        }
    }
    Ok(())
}

/// [`joint_values`] for a sweeps file.
pub fn sweep_joint_values(sweeps: &SweepSet, flag: &str) -> CliResult {
    let dof = sweeps.dof();
    for s in &sweeps.sweeps {
        for i in 0..s.len() {
            let q = s.joints(i, dof);
            if let Some(k) = q.iter().position(|v| v.abs() > MAX_JOINT_VALUE) {
                return Err(joint_value_error(
                    &sweeps.file,
                    s.lines.get(i).copied().unwrap_or(0),
                    &sweeps.joint_names[k],
                    q[k],
                    flag,
                ));
            }
        }
    }
    Ok(())
}

fn joint_value_error(file: &str, line: usize, joint: &str, v: f64, flag: &str) -> CliError {
    CliError::with_hint(
        format!(
            "{file}:{line}: column '{joint}': joint value {} is beyond the plausibility limit \
             of ±{} (rad, or m for prismatic joints)",
            fmt_num(v),
            fmt_num(MAX_JOINT_VALUE)
        ),
        format!("the file given with {flag} must hold joint values in radians (metres)"),
    )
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
