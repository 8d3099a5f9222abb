//! Which estimation options apply to which `--method`: an option given to a method that
//! does not use it is an error (exit 2), not silently ignored.
//!
//! | options                                   | methods                 |
//! |-------------------------------------------|-------------------------|
//! | `--kf-preset`, `--kf-p0`, `--kf-q`, `--kf-r` | kf, axis+kf          |
//! | `--params`                                | lm, ekf                 |
//! | `--robust`, `--max-iterations`, `--no-axis-priors` | lm             |
//! | `--ekf-preset`, `--ekf-passes`            | ekf                     |
//! | `--plane-fit`                             | axis, axis+kf, lm       |
//! | `--gravity`, `--payload`                  | lm, ekf                 |
//!
//! An option counts as given when its value differs from the default (clap does not
//! say whether a default was typed out).
//!
//! Poses with several targets per pose (a `target` column) or measured orientations
//! (`qx,qy,qz,qw`) need lm or ekf: the linear methods (kf, lsq, axis+kf) fit one point
//! per pose ([`check_measurements`]).

use super::calibrate::EstimateArgs;
use crate::common::{CliError, CliResult};
use urdfcal::axis::PlaneMethod;
use urdfcal::calibrate::{EkfPreset, KfPreset, Method};

impl EstimateArgs {
    /// Refuses the first given option that `method` does not use, naming the methods
    /// that do.
    pub fn check_applies(&self, method: Method) -> CliResult {
        use Method::*;
        let m = &self.model;
        let given: [(&str, bool, &[Method]); 17] = [
            (
                "--kf-preset",
                self.kf_preset != KfPreset::Statistical,
                &[Kf, AxisKf],
            ),
            ("--kf-p0", self.kf_p0.is_some(), &[Kf, AxisKf]),
            ("--kf-q", self.kf_q.is_some(), &[Kf, AxisKf]),
            ("--kf-r", self.kf_r.is_some(), &[Kf, AxisKf]),
            ("--params", self.params.is_some(), &[Lm, Ekf]),
            ("--robust", self.robust.is_some(), &[Lm]),
            ("--max-iterations", self.max_iterations != 100, &[Lm]),
            ("--no-axis-priors", self.no_axis_priors, &[Lm]),
            (
                "--ekf-preset",
                self.ekf_preset != EkfPreset::Statistical,
                &[Ekf],
            ),
            ("--ekf-passes", self.ekf_passes != 1, &[Ekf]),
            ("--keep-weak", m.keep_weak, &[Lm]),
            ("--fix", m.fix.is_some(), &[Lm, Ekf]),
            ("--free", m.free.is_some(), &[Lm, Ekf]),
            ("--prior", m.prior.is_some(), &[Lm, Ekf]),
            ("--select", m.select.is_some(), &[Lm, Ekf]),
            ("--gravity", self.compliance.gravity.is_some(), &[Lm, Ekf]),
            ("--payload", self.compliance.payload.is_some(), &[Lm, Ekf]),
        ];
        let plane = (
            "--plane-fit",
            self.plane_fit != PlaneMethod::TotalLeastSquares,
            &[Axis, AxisKf, Lm][..],
        );
        for (flag, is_given, methods) in given.into_iter().chain([plane]) {
            if is_given && !methods.contains(&method) {
                let names: Vec<&str> = methods.iter().map(|m| m.as_str()).collect();
                return Err(CliError::with_hint(
                    format!(
                        "{flag} does not apply to --method {}: it is used by {} only",
                        method.as_str(),
                        names.join(", ")
                    ),
                    format!(
                        "drop {flag}, or choose --method {}",
                        names.join(" or --method ")
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// Refuses poses with targets or orientations for a method that fits one point per
/// pose (kf, lsq, axis+kf), naming lm.
pub fn check_measurements(method: Method, poses: &urdfcal::data::PoseSet) -> CliResult {
    let what = if !poses.targets().is_empty() {
        "several targets per pose (a target column)"
    } else if poses.orientations().is_some() {
        "measured orientations (qx,qy,qz,qw)"
    } else {
        return Ok(());
    };
    if matches!(method, Method::Lm | Method::Ekf) || !method.needs_poses() {
        return Ok(());
    }
    Err(CliError::with_hint(
        format!(
            "{}: --method {} fits one point per pose with the linear position model; the file has {what}",
            poses.file(),
            method.as_str()
        ),
        "use --method lm (or ekf)",
    ))
}
