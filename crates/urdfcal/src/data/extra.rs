//! The optional columns of a poses file beyond one point per pose: several targets per
//! pose and measured orientations.
//!
//! **Targets.** A `target` column names the reflector of each row; several rows with
//! the same joint values, one per target, are one pose. The target names are numbered
//! in order of first appearance ([`PoseSet::targets`]). Which rows form one pose: with
//! a `pose` column, the rows with the same label (they must repeat the same joint
//! values, to [`SAME_POSE_TOLERANCE`]); without one, a run of consecutive rows with the
//! same joint values (rows whose joints differ from the previous row's by less than
//! [`MOVING_TOLERANCE`](super::MOVING_TOLERANCE) but not at all are refused as
//! inconsistent). A target may be missing at some poses, but not appear twice in one.
//!
//! **Orientations.** Columns `qx,qy,qz,qw` (all four or none) are the measured
//! orientation of the tip link frame in the measurement (base) frame as a unit
//! quaternion (Hamilton convention, `qw` the scalar part), with `sigma_rot` its
//! standard deviation in radians (per rotation axis, required with the quaternion).
//! A quaternion whose norm is within [`QUATERNION_TOLERANCE`] of 1 is normalised; one
//! farther off is refused, naming the line. `sigma_rot` must lie in
//! `[0, `[`MAX_SIGMA_ROT`]`]`; 0 (noise-free) is raised to [`SIGMA_ROT_FLOOR`].

use super::table::{cell, parse_number, Records};
use super::{DataError, PoseSet};
use crate::show::fmt_num;
use nalgebra::{Quaternion, UnitQuaternion};

/// Rows of one pose (same `pose` label) whose joint values differ by more than this
/// (radians or metres) are refused.
pub const SAME_POSE_TOLERANCE: f64 = 1e-9;

/// How far a quaternion's norm may be from 1 and still be normalised.
pub const QUATERNION_TOLERANCE: f64 = 1e-3;

/// The largest plausible `sigma_rot` (radians).
pub const MAX_SIGMA_ROT: f64 = 0.5;

/// The smallest `sigma_rot` used for weighting (radians): 0 is raised to it (1 µrad).
pub const SIGMA_ROT_FLOOR: f64 = 1e-6;

/// The quaternion columns.
pub(crate) const QUATERNION: [&str; 4] = ["qx", "qy", "qz", "qw"];

/// Targets and orientations of the rows of a [`PoseSet`] (all empty when the file has
/// neither).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PoseExtra {
    /// Target names, in order of first appearance; empty without a `target` column.
    pub(crate) target_names: Vec<String>,
    /// Target index of each row (empty without a `target` column).
    pub(crate) target: Vec<usize>,
    /// Pose index of each row (empty without a `target` column).
    pub(crate) pose: Vec<usize>,
    /// Measured tip orientation of each row (empty without quaternion columns).
    pub(crate) orientation: Vec<UnitQuaternion<f64>>,
    /// `sigma_rot` of each row, radians (as read; empty without quaternion columns).
    pub(crate) sigma_rot: Vec<f64>,
}

impl PoseExtra {
    /// The rows `idx`, in that order.
    pub(crate) fn subset(&self, idx: &[usize]) -> PoseExtra {
        let pick = |v: &Vec<usize>| {
            if v.is_empty() {
                vec![]
            } else {
                idx.iter().map(|&i| v[i]).collect()
            }
        };
        PoseExtra {
            target_names: self.target_names.clone(),
            target: pick(&self.target),
            pose: pick(&self.pose),
            orientation: if self.orientation.is_empty() {
                vec![]
            } else {
                idx.iter().map(|&i| self.orientation[i]).collect()
            },
            sigma_rot: if self.sigma_rot.is_empty() {
                vec![]
            } else {
                idx.iter().map(|&i| self.sigma_rot[i]).collect()
            },
        }
    }
}

/// The header columns of the optional data, found once.
pub(super) struct ExtraColumns {
    target: Option<usize>,
    pose: Option<usize>,
    quat: Option<[usize; 4]>,
    sigma_rot: Option<usize>,
    labels: Vec<String>,
    target_header: String,
}

impl ExtraColumns {
    /// Finds the columns (`optional` looks a urdfcal column name up through the
    /// mapping); errors for an incomplete quaternion, or a quaternion without
    /// `sigma_rot`.
    pub(super) fn find(
        t: &Records,
        optional: impl Fn(&str) -> Result<Option<usize>, DataError>,
    ) -> Result<ExtraColumns, DataError> {
        let target = optional("target")?;
        let pose = optional("pose")?;
        let q: Vec<Option<usize>> = QUATERNION
            .iter()
            .map(|c| optional(c))
            .collect::<Result<_, _>>()?;
        let quat = if q.iter().all(Option::is_none) {
            None
        } else if let Some(k) = q.iter().position(Option::is_none) {
            return Err(DataError::MissingColumn {
                file: t.file.clone(),
                column: QUATERNION[k].into(),
                hint: Some("qx,qy,qz,qw (the measured tip orientation) go together".into()),
            });
        } else {
            Some([0, 1, 2, 3].map(|k| q[k].unwrap_or_default()))
        };
        let sigma_rot = optional("sigma_rot")?;
        if quat.is_some() && sigma_rot.is_none() {
            return Err(DataError::MissingColumn {
                file: t.file.clone(),
                column: "sigma_rot".into(),
                hint: Some(
                    "the standard deviation of the measured orientation in radians goes with \
                     qx,qy,qz,qw, e.g. 0.001"
                        .into(),
                ),
            });
        }
        if pose.is_some() && target.is_none() {
            return Err(DataError::MissingColumn {
                file: t.file.clone(),
                column: "target".into(),
                hint: Some("a pose column groups the rows of several targets".into()),
            });
        }
        Ok(ExtraColumns {
            target,
            pose,
            quat,
            sigma_rot: sigma_rot.filter(|_| quat.is_some()),
            labels: Vec::new(),
            target_header: target.map(|c| t.header[c].clone()).unwrap_or_default(),
        })
    }

    /// The columns used.
    pub(super) fn used(&self) -> Vec<usize> {
        let mut u: Vec<usize> = [self.target, self.pose, self.sigma_rot]
            .into_iter()
            .flatten()
            .collect();
        u.extend(self.quat.iter().flatten());
        u
    }

    /// Reads one row's cells into `extra`.
    pub(super) fn read_row(
        &mut self,
        t: &Records,
        line: usize,
        rec: &csv::ByteRecord,
        extra: &mut PoseExtra,
    ) -> Result<(), DataError> {
        let file = t.file.as_str();
        let bad = |col: &str, message: String, hint: Option<&str>| DataError::BadCell {
            file: file.into(),
            line,
            column: col.into(),
            message,
            hint: hint.map(str::to_string),
        };
        if let Some(c) = self.target {
            let name = String::from_utf8_lossy(cell(rec, c)).into_owned();
            if name.is_empty() {
                return Err(bad(&t.header[c], "empty target name".into(), None));
            }
            let k = match extra.target_names.iter().position(|n| *n == name) {
                Some(k) => k,
                None => {
                    extra.target_names.push(name);
                    extra.target_names.len() - 1
                }
            };
            extra.target.push(k);
            if let Some(p) = self.pose {
                self.labels
                    .push(String::from_utf8_lossy(cell(rec, p)).into_owned());
            }
        }
        if let (Some(cols), Some(sc)) = (self.quat, self.sigma_rot) {
            let mut v = [0.0; 4];
            for k in 0..4 {
                v[k] = parse_number(file, line, &t.header[cols[k]], &rec[cols[k]])?;
            }
            let q = Quaternion::new(v[3], v[0], v[1], v[2]);
            let norm = q.norm();
            if (norm - 1.0).abs() > QUATERNION_TOLERANCE {
                return Err(bad(
                    &QUATERNION.join(","),
                    format!(
                        "the orientation quaternion has norm {}, not 1 (within {})",
                        fmt_num(norm),
                        fmt_num(QUATERNION_TOLERANCE)
                    ),
                    Some("qx,qy,qz,qw must be a unit quaternion, qw the scalar part"),
                ));
            }
            extra.orientation.push(UnitQuaternion::from_quaternion(q));
            let s = parse_number(file, line, &t.header[sc], &rec[sc])?;
            if !(0.0..=MAX_SIGMA_ROT).contains(&s) {
                return Err(bad(
                    &t.header[sc],
                    format!(
                        "sigma_rot must be between 0 (noise-free) and {} rad, got {}",
                        fmt_num(MAX_SIGMA_ROT),
                        fmt_num(s)
                    ),
                    Some("sigma_rot is in radians: 1 mrad is 0.001"),
                ));
            }
            extra.sigma_rot.push(s);
        }
        Ok(())
    }

    /// Groups the rows into poses once all are read (see the module docs), checking
    /// that the rows of a pose agree and that no target appears twice in one.
    pub(super) fn finish(&self, set: &mut PoseSet) -> Result<(), DataError> {
        if self.target.is_none() {
            return Ok(());
        }
        let n = set.len();
        let dof = set.dof();
        let file = set.file.clone();
        // (first row, targets seen) per pose.
        let mut first: Vec<(usize, Vec<usize>)> = Vec::new();
        let mut pose = Vec::with_capacity(n);
        let mut by_label: Vec<(&str, usize)> = Vec::new();
        for i in 0..n {
            let q = set.joints(i);
            let line = set.lines[i];
            let p = match self.pose {
                Some(_) => {
                    let label = self.labels[i].as_str();
                    match by_label.iter().find(|(l, _)| *l == label) {
                        Some(&(_, p)) => {
                            let r = first[p].0;
                            let q0 = set.joints(r);
                            if let Some(j) =
                                (0..dof).find(|&j| (q[j] - q0[j]).abs() > SAME_POSE_TOLERANCE)
                            {
                                return Err(DataError::BadCell {
                                    file,
                                    line,
                                    column: set.joint_names[j].clone(),
                                    message: format!(
                                        "pose '{label}' has {} here but {} at line {}: the rows \
                                         of one pose must repeat its joint values",
                                        fmt_num(q[j]),
                                        fmt_num(q0[j]),
                                        set.lines[r]
                                    ),
                                    hint: None,
                                });
                            }
                            p
                        }
                        None => {
                            by_label.push((label, first.len()));
                            first.push((i, vec![]));
                            first.len() - 1
                        }
                    }
                }
                None => {
                    let same = i > 0 && {
                        let q0 = set.joints(i - 1);
                        let d = (0..dof).map(|j| (q[j] - q0[j]).abs()).fold(0.0, f64::max);
                        if d > 0.0 && d < super::MOVING_TOLERANCE {
                            let j = (0..dof).find(|&j| q[j] != q0[j]).unwrap_or_default();
                            return Err(DataError::BadCell {
                                file,
                                line,
                                column: set.joint_names[j].clone(),
                                message: format!(
                                    "{} differs from line {}'s {} by only {}: the rows of one \
                                     pose must repeat its joint values exactly",
                                    fmt_num(q[j]),
                                    set.lines[i - 1],
                                    fmt_num(q0[j]),
                                    fmt_num(d)
                                ),
                                hint: Some(
                                    "copy the joint values to every target's row, or label \
                                     the rows with a pose column"
                                        .into(),
                                ),
                            });
                        }
                        d == 0.0
                    };
                    if !same {
                        first.push((i, vec![]));
                    }
                    first.len() - 1
                }
            };
            let k = set.extra.target[i];
            if first[p].1.contains(&k) {
                return Err(DataError::BadCell {
                    file,
                    line,
                    column: self.target_header.clone(),
                    message: format!(
                        "target '{}' is measured twice at the pose of line {}",
                        set.extra.target_names[k], set.lines[first[p].0]
                    ),
                    hint: Some("one row per target and pose".into()),
                });
            }
            first[p].1.push(k);
            pose.push(p);
        }
        set.extra.pose = pose;
        Ok(())
    }
}

impl PoseSet {
    /// The target names in order of first appearance (empty without a `target` column).
    pub fn targets(&self) -> &[String] {
        &self.extra.target_names
    }

    /// Target index of row `i` (0 without a `target` column).
    pub fn target_of(&self, i: usize) -> usize {
        self.extra.target.get(i).copied().unwrap_or(0)
    }

    /// Pose index of row `i` (rows of one pose share it; `i` without targets).
    pub fn pose_of(&self, i: usize) -> usize {
        self.extra.pose.get(i).copied().unwrap_or(i)
    }

    /// Number of distinct poses (rows without targets).
    pub fn n_poses(&self) -> usize {
        if self.extra.pose.is_empty() {
            self.len()
        } else {
            self.extra.pose.iter().max().map_or(0, |m| m + 1)
        }
    }

    /// The measured tip orientations (base frame), one per row, when the file has them.
    pub fn orientations(&self) -> Option<&[UnitQuaternion<f64>]> {
        (!self.extra.orientation.is_empty()).then_some(self.extra.orientation.as_slice())
    }

    /// `sigma_rot` of row `i` (radians), 0 raised to [`SIGMA_ROT_FLOOR`]; `None`
    /// without orientations.
    pub fn sigma_rot_of(&self, i: usize) -> Option<f64> {
        self.extra.sigma_rot.get(i).map(|&s| {
            if s < SIGMA_ROT_FLOOR {
                SIGMA_ROT_FLOOR
            } else {
                s
            }
        })
    }

    /// Targets and orientations of the rows.
    pub fn extra(&self) -> &PoseExtra {
        &self.extra
    }

    /// Sets the targets and orientations (e.g. of simulated rows).
    ///
    /// # Panics
    /// If a non-empty per-row vector does not hold one entry per row.
    pub fn set_extra(&mut self, extra: PoseExtra) {
        let n = self.len();
        for len in [
            extra.target.len(),
            extra.pose.len(),
            extra.orientation.len(),
            extra.sigma_rot.len(),
        ] {
            assert!(len == 0 || len == n, "one entry per row");
        }
        self.extra = extra;
    }

    /// The measured points, as a vector (to replace them all).
    pub(crate) fn measured_mut_vec(&mut self) -> &mut Vec<nalgebra::Vector3<f64>> {
        &mut self.measured
    }

    /// Sets the noise-free positions (one per row).
    pub(crate) fn set_truth(&mut self, truth: Option<Vec<nalgebra::Vector3<f64>>>) {
        self.truth = truth;
    }

    /// Sets the file lines of the rows.
    pub(crate) fn set_lines(&mut self, lines: Vec<usize>) {
        self.lines = lines;
    }

    /// The measured orientations, to corrupt them (one per row; empty without).
    pub fn orientations_mut(&mut self) -> &mut [UnitQuaternion<f64>] {
        &mut self.extra.orientation
    }
}

impl PoseSet {
    /// These joint vectors (one row each) measured as `data` is: a row per target of
    /// `data` at each, and a (placeholder, identity) orientation with `data`'s median
    /// `sigma_rot` when `data` has orientations. For Jacobians over random poses (the
    /// structural rank of the identifiability analysis).
    pub fn measured_like(&self, data: &PoseSet) -> PoseSet {
        let t = data.targets().len();
        let orient = data.orientations().is_some();
        if t == 0 && !orient {
            return self.clone();
        }
        let rows: Vec<usize> = (0..self.len())
            .flat_map(|i| std::iter::repeat_n(i, t.max(1)))
            .collect();
        let mut out = self.subset(&rows);
        let mut s: Vec<f64> = data.extra.sigma_rot.clone();
        s.sort_by(f64::total_cmp);
        let s_rot = s.get(s.len() / 2).copied().unwrap_or(0.0);
        out.set_extra(PoseExtra {
            target_names: data.targets().to_vec(),
            target: (0..rows.len())
                .map(|r| r % t.max(1))
                .filter(|_| t > 0)
                .collect(),
            pose: rows.iter().copied().filter(|_| t > 0).collect(),
            orientation: vec![UnitQuaternion::identity(); if orient { rows.len() } else { 0 }],
            sigma_rot: vec![s_rot; if orient { rows.len() } else { 0 }],
        });
        out
    }
}

impl PoseSet {
    /// Renumbers the targets to the order of `names` (a chain's targets, e.g. those of
    /// the identification file), so that target `k` means `names[k]`; errors naming
    /// the first target of this file that `names` lacks, or when this file has no
    /// `target` column but `names` is not empty.
    pub fn align_targets(&mut self, names: &[String]) -> Result<(), String> {
        if self.extra.target_names.is_empty() {
            if names.is_empty() {
                return Ok(());
            }
            return Err(format!(
                "{}: no target column, but the calibration has targets {}",
                self.file,
                names.join(", ")
            ));
        }
        if names.is_empty() {
            return Err(format!(
                "{} has a target column ({}), but the calibration has one tool point (no \
                 target column)",
                self.file,
                self.extra.target_names.join(", ")
            ));
        }
        let map: Vec<usize> = self
            .extra
            .target_names
            .iter()
            .map(|t| {
                names.iter().position(|n| n == t).ok_or_else(|| {
                    format!(
                        "{}: target '{t}' is not among the calibrated targets ({})",
                        self.file,
                        names.join(", ")
                    )
                })
            })
            .collect::<Result<_, _>>()?;
        for k in &mut self.extra.target {
            *k = map[*k];
        }
        self.extra.target_names = names.to_vec();
        Ok(())
    }
}

impl PoseExtra {
    /// Targets and orientations from per-row vectors (each empty or one per row);
    /// `target_names[target[i]]` names row `i`'s target.
    pub fn new(
        target_names: Vec<String>,
        target: Vec<usize>,
        pose: Vec<usize>,
        orientation: Vec<UnitQuaternion<f64>>,
        sigma_rot: Vec<f64>,
    ) -> PoseExtra {
        PoseExtra {
            target_names,
            target,
            pose,
            orientation,
            sigma_rot,
        }
    }
}
