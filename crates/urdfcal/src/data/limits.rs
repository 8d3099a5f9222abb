//! Joint values against the URDF: beyond the `<limit>` (a warning, returned as data)
//! or beyond what a revolute joint can be (an error: angles in degrees?).
//!
//! Rules, per joint of the chain and per row:
//! * a value below `lower - tol` or above `upper + tol` counts as beyond the limits,
//!   with `tol` = [`LIMIT_TOLERANCE_RAD`] (0.01 rad) for revolute joints and
//!   [`LIMIT_TOLERANCE_M`] (1 mm) for prismatic ones; continuous joints and joints
//!   without `<limit>` are not checked;
//! * a value of a revolute, non-continuous joint with
//!   `|q| > max(2π, |lower|, |upper|) + tol` ([`DEGREES_LIMIT_RAD`] = 2π) is an error:
//!   no such joint turns that far, and a file in degrees read as radians looks exactly
//!   like that.

use super::{DataError, PoseSet, SweepSet};
use crate::model::{Chain, Motion};

/// Tolerance beyond a revolute joint's URDF limits before a value counts (rad).
pub const LIMIT_TOLERANCE_RAD: f64 = 0.01;

/// Tolerance beyond a prismatic joint's URDF limits before a value counts (m).
pub const LIMIT_TOLERANCE_M: f64 = 0.001;

/// A revolute, non-continuous joint's value beyond ± this (or beyond its limits, if
/// wider) is an error (rad).
pub const DEGREES_LIMIT_RAD: f64 = 2.0 * std::f64::consts::PI;

/// The rows of one joint beyond its URDF limits.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitExcess {
    /// The URDF joint.
    pub joint: String,
    /// The URDF limits (rad, or m).
    pub lower: f64,
    /// Upper URDF limit (rad, or m).
    pub upper: f64,
    /// Number of rows beyond the limits by more than the tolerance.
    pub count: usize,
    /// The value farthest outside (rad, or m).
    pub worst: f64,
    /// The line of that value.
    pub worst_line: usize,
    /// Whether the joint is prismatic (values in metres).
    pub prismatic: bool,
}

/// What [`check_joint_values`] found beyond the URDF limits (empty when nothing).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointRangeReport {
    /// The file.
    pub file: String,
    /// Number of rows checked.
    pub rows: usize,
    /// One entry per joint with values beyond its limits, chain order.
    pub excess: Vec<LimitExcess>,
}

impl JointRangeReport {
    /// Whether every value is within the limits.
    pub fn is_empty(&self) -> bool {
        self.excess.is_empty()
    }
}

impl std::fmt::Display for JointRangeReport {
    /// `file: joint values beyond the URDF limits: joint_2 in 3 of 100 rows (worst
    /// 1.9 rad at line 7; limits -1.5..1.5 rad), ...`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let parts: Vec<String> = self
            .excess
            .iter()
            .map(|e| {
                let unit = if e.prismatic { "m" } else { "rad" };
                format!(
                    "{} in {} of {} rows (worst {} {unit} at line {}; limits {}..{} {unit})",
                    e.joint,
                    e.count,
                    self.rows,
                    short(e.worst),
                    e.worst_line,
                    short(e.lower),
                    short(e.upper)
                )
            })
            .collect();
        write!(
            f,
            "{}: joint values beyond the URDF limits (by more than {} rad or {} mm): {}",
            self.file,
            LIMIT_TOLERANCE_RAD,
            LIMIT_TOLERANCE_M * 1e3,
            parts.join("; ")
        )
    }
}

/// Checks the joint values `q` (row-major, columns `joint_names`, one line per row in
/// `lines`) of `file` against the limits of `chain` (module docs): an error for a
/// revolute value no joint takes, else the values beyond the limits.
pub fn check_joint_values(
    chain: &Chain,
    file: &str,
    joint_names: &[String],
    q: &[f64],
    lines: &[usize],
) -> Result<JointRangeReport, DataError> {
    let dof = joint_names.len();
    let mut report = JointRangeReport {
        file: file.to_string(),
        rows: lines.len(),
        excess: vec![],
    };
    if dof == 0 {
        return Ok(report);
    }
    for (j, name) in joint_names.iter().enumerate() {
        let Some(cj) = chain.joints.iter().find(|c| c.name == *name) else {
            continue;
        };
        if cj.continuous {
            continue;
        }
        let prismatic = cj.motion == Motion::Prismatic;
        let tol = if prismatic {
            LIMIT_TOLERANCE_M
        } else {
            LIMIT_TOLERANCE_RAD
        };
        let reach = cj.limit.map_or(DEGREES_LIMIT_RAD, |l| {
            DEGREES_LIMIT_RAD.max(l.lower.abs()).max(l.upper.abs())
        }) + tol;
        let mut ex: Option<LimitExcess> = None;
        for (row, line) in lines.iter().enumerate() {
            let v = q[row * dof + j];
            if !prismatic && v.abs() > reach {
                return Err(DataError::JointValue {
                    file: file.to_string(),
                    line: *line,
                    joint: name.clone(),
                    message: format!(
                        "{} rad is beyond ±{} rad ({} deg), more than a revolute joint turns",
                        short(v),
                        short(reach),
                        short(reach.to_degrees())
                    ),
                    hint: Some("angles in degrees? use --angles deg".into()),
                });
            }
            let Some(l) = cj.limit else { continue };
            let out = (l.lower - tol - v).max(v - l.upper - tol);
            if out > 0.0 {
                let e = ex.get_or_insert(LimitExcess {
                    joint: name.clone(),
                    lower: l.lower,
                    upper: l.upper,
                    count: 0,
                    worst: v,
                    worst_line: *line,
                    prismatic,
                });
                e.count += 1;
                let worst_out = (l.lower - e.worst).max(e.worst - l.upper);
                if out + tol > worst_out {
                    e.worst = v;
                    e.worst_line = *line;
                }
            }
        }
        report.excess.extend(ex);
    }
    Ok(report)
}

/// `v` with at most 6 significant digits (`1.70168`, `1e+308`), for messages.
pub(crate) fn short(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-4..1e6).contains(&a) {
        let e = format!("{v:.5e}");
        let (m, x) = e.split_once('e').unwrap_or((&e, "0"));
        let m = m.trim_end_matches('0').trim_end_matches('.');
        format!("{m}e{x}")
    } else {
        let s = format!(
            "{:.*}",
            (5 - a.log10().floor().max(-5.0) as i32).clamp(0, 9) as usize,
            v
        );
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}

impl PoseSet {
    /// [`check_joint_values`] on these poses.
    pub fn check_limits(&self, chain: &Chain) -> Result<JointRangeReport, DataError> {
        check_joint_values(chain, &self.file, &self.joint_names, &self.q, &self.lines)
    }
}

impl SweepSet {
    /// [`check_joint_values`] on every sweep's recorded joint vectors (one report for
    /// the file).
    pub fn check_limits(&self, chain: &Chain) -> Result<JointRangeReport, DataError> {
        let mut q = Vec::new();
        let mut lines = Vec::new();
        for s in &self.sweeps {
            q.extend_from_slice(&s.q);
            lines.extend_from_slice(&s.lines);
        }
        check_joint_values(chain, &self.file, &self.joint_names, &q, &lines)
    }
}

#[cfg(test)]
mod tests {
    use super::short;

    #[test]
    fn short_numbers_have_at_most_6_significant_digits() {
        for (v, want) in [
            (1.7016800000001, "1.70168"),
            (-2.2, "-2.2"),
            (1e308, "1e308"),
            (1e300, "1e300"),
            (2.5e-10, "2.5e-10"),
            (-1.23456789e-7, "-1.23457e-7"),
            (0.0, "0"),
            (123456.7, "123457"),
            (6.293185307179586, "6.29319"),
            (360.0, "360"),
        ] {
            assert_eq!(short(v), want, "{v}");
        }
    }
}
