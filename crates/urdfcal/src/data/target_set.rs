//! The targets file of compensation ([`crate::compensate`]): where the arm should go.
//!
//! One row per target, of one of two kinds, told apart by the header:
//!
//! * **points**: columns `x,y,z` (metres, the tool point in the target frame), with
//!   optional `qx,qy,qz,qw` (all four or none: the tip link frame's orientation as a
//!   unit quaternion, Hamilton convention, `qw` the scalar part; a norm within
//!   [`QUATERNION_TOLERANCE`] of 1 is normalised, one farther off is refused);
//! * **joints**: the chain's joint columns (radians, metres for prismatic joints), as
//!   in a poses file without measurements (what `urdfcal plan` writes): a joint vector
//!   planned with the nominal model.
//!
//! A file with both joint columns and `x,y,z` is refused (which one is the target?).
//! An optional `target` column names the rows (else they are named by their line).
//! Column names, joint names and units go through [`ReadOptions`] as in poses files.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use super::extra::{QUATERNION, QUATERNION_TOLERANCE};
use super::poses::optional_column;
use super::table::{cell, check_metres, parse_number, Records};
use super::{DataError, PoseSet, ReadOptions};
use crate::show::fmt_num;

/// What the rows of a [`TargetSet`] are.
#[derive(Debug, Clone, PartialEq)]
pub enum TargetRows {
    /// Tool points, and tip orientations when the file has `qx,qy,qz,qw`.
    Points {
        /// One per row (m).
        positions: Vec<Vector3<f64>>,
        /// One per row, or empty.
        orientations: Vec<UnitQuaternion<f64>>,
    },
    /// Joint vectors planned with the nominal model.
    Joints(Box<PoseSet>),
}

/// A targets file, read.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetSet {
    /// The file name, for messages.
    pub file: String,
    /// The rows.
    pub rows: TargetRows,
    /// Each row's `target` cell, when the file has that column.
    pub names: Option<Vec<String>>,
    /// Each row's line in the file (1-based).
    pub lines: Vec<usize>,
    /// Header columns not used.
    pub ignored_columns: Vec<String>,
}

impl TargetSet {
    /// Number of targets.
    pub fn len(&self) -> usize {
        self.lines.len()
    }

    /// Whether there are none (never, for a file that was read).
    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }

    /// The name of row `i`: its `target` cell, else `line N`.
    pub fn name(&self, i: usize) -> String {
        match &self.names {
            Some(n) => n[i].clone(),
            None => format!("line {}", self.lines[i]),
        }
    }

    /// Reads a targets file (module docs) for a chain with `joint_names`.
    pub fn read_with<R: std::io::Read>(
        mut reader: R,
        file: &str,
        joint_names: &[&str],
        opts: &ReadOptions,
    ) -> Result<TargetSet, DataError> {
        let mut raw = Vec::new();
        reader.read_to_end(&mut raw).map_err(|e| DataError::Io {
            file: file.to_string(),
            message: e.to_string(),
        })?;
        Self::from_bytes(raw, file, joint_names, opts)
    }

    /// Reads a targets file from disk.
    pub fn from_path_with(
        path: &std::path::Path,
        joint_names: &[&str],
        opts: &ReadOptions,
    ) -> Result<TargetSet, DataError> {
        let file = path.display().to_string();
        let raw = std::fs::read(path).map_err(|e| DataError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        Self::from_bytes(raw, &file, joint_names, opts)
    }

    fn from_bytes(
        raw: Vec<u8>,
        file: &str,
        joint_names: &[&str],
        opts: &ReadOptions,
    ) -> Result<TargetSet, DataError> {
        let t = Records::from_bytes(raw.clone(), file)?;
        let xyz: Vec<Option<usize>> = ["x", "y", "z"]
            .iter()
            .map(|c| optional_column(&t, opts, c))
            .collect::<Result<_, _>>()?;
        let has_xyz = xyz.iter().any(Option::is_some);
        let has_joints = !opts.joint_map.is_empty()
            || !opts.couplings.is_empty()
            || joint_names.iter().any(|j| t.header.iter().any(|h| h == j));
        let name_col = optional_column(&t, opts, "target")?;
        match (has_xyz, has_joints) {
            (true, true) => Err(DataError::Invalid {
                file: file.into(),
                message: "the file has both joint columns and x,y,z: a target is either a \
                          joint vector (planned with the nominal model) or a point; keep \
                          only the joint columns or only x,y,z (and qx,qy,qz,qw)"
                    .into(),
            }),
            (false, false) => Err(DataError::MissingColumn {
                file: file.into(),
                column: "x".into(),
                hint: Some(format!(
                    "a targets file has x,y,z (the tool point in metres, optionally \
                     qx,qy,qz,qw) or the chain's joint columns ({})",
                    joint_names.join(", ")
                )),
            }),
            (false, true) => {
                let set = PoseSet::read_joints_with(&raw[..], file, joint_names, opts)?;
                let mut names = name_col.map(|_| Vec::with_capacity(set.len()));
                if let (Some(c), Some(n)) = (name_col, names.as_mut()) {
                    t.for_each(|line, rec| {
                        n.push(read_name(&t, c, line, rec)?);
                        Ok(())
                    })?;
                }
                let ignored_columns = set
                    .ignored_columns()
                    .iter()
                    .filter(|h| name_col.is_none_or(|c| t.header[c] != **h))
                    .cloned()
                    .collect();
                Ok(TargetSet {
                    file: file.into(),
                    names,
                    lines: set.lines().to_vec(),
                    ignored_columns,
                    rows: TargetRows::Joints(Box::new(set)),
                })
            }
            (true, false) => read_points(&t, xyz, name_col, opts),
        }
    }
}

fn read_name(
    t: &Records,
    c: usize,
    line: usize,
    rec: &csv::ByteRecord,
) -> Result<String, DataError> {
    let name = String::from_utf8_lossy(cell(rec, c)).into_owned();
    if name.is_empty() {
        return Err(DataError::BadCell {
            file: t.file.clone(),
            line,
            column: t.header[c].clone(),
            message: "empty target name".into(),
            hint: Some(
                "name every row, or leave the column out (rows are then named by their line)"
                    .into(),
            ),
        });
    }
    Ok(name)
}

fn read_points(
    t: &Records,
    xyz: Vec<Option<usize>>,
    name_col: Option<usize>,
    opts: &ReadOptions,
) -> Result<TargetSet, DataError> {
    let file = t.file.as_str();
    let missing = |k: usize, hint: &str| DataError::MissingColumn {
        file: file.into(),
        column: ["x", "y", "z"][k].into(),
        hint: Some(hint.into()),
    };
    let mut cols = [0; 3];
    for k in 0..3 {
        cols[k] =
            xyz[k].ok_or_else(|| missing(k, "x,y,z (the tool point in metres) go together"))?;
    }
    let q: Vec<Option<usize>> = QUATERNION
        .iter()
        .map(|c| optional_column(t, opts, c))
        .collect::<Result<_, _>>()?;
    let quat = if q.iter().all(Option::is_none) {
        None
    } else if let Some(k) = q.iter().position(Option::is_none) {
        return Err(DataError::MissingColumn {
            file: file.into(),
            column: QUATERNION[k].into(),
            hint: Some("qx,qy,qz,qw (the tip orientation) go together".into()),
        });
    } else {
        Some([0, 1, 2, 3].map(|k| q[k].unwrap_or_default()))
    };
    let mut used: Vec<usize> = cols.to_vec();
    used.extend(quat.iter().flatten());
    used.extend(name_col);
    let metres = opts.lengths.to_m();
    let mut positions = Vec::new();
    let mut orientations = Vec::new();
    let mut names = name_col.map(|_| Vec::new());
    let mut lines = Vec::new();
    let header = &t.header;
    t.for_each(|line, rec| {
        let mut p = Vector3::zeros();
        for k in 0..3 {
            p[k] = parse_number(file, line, &header[cols[k]], &rec[cols[k]])? * metres;
            check_metres(file, line, &header[cols[k]], p[k])?;
        }
        positions.push(p);
        if let Some(qc) = quat {
            let mut v = [0.0; 4];
            for k in 0..4 {
                v[k] = parse_number(file, line, &header[qc[k]], &rec[qc[k]])?;
            }
            let quat = Quaternion::new(v[3], v[0], v[1], v[2]);
            let norm = quat.norm();
            if (norm - 1.0).abs().is_nan() || (norm - 1.0).abs() > QUATERNION_TOLERANCE {
                return Err(DataError::BadCell {
                    file: file.into(),
                    line,
                    column: QUATERNION.join(","),
                    message: format!(
                        "the orientation quaternion has norm {}, not 1 (within {})",
                        fmt_num(norm),
                        fmt_num(QUATERNION_TOLERANCE)
                    ),
                    hint: Some("qx,qy,qz,qw must be a unit quaternion, qw the scalar part".into()),
                });
            }
            orientations.push(UnitQuaternion::from_quaternion(quat));
        }
        if let (Some(c), Some(n)) = (name_col, names.as_mut()) {
            n.push(read_name(t, c, line, rec)?);
        }
        lines.push(line);
        Ok(())
    })?;
    if lines.is_empty() {
        return Err(DataError::Invalid {
            file: file.into(),
            message: "no data rows after the header".into(),
        });
    }
    Ok(TargetSet {
        file: file.into(),
        rows: TargetRows::Points {
            positions,
            orientations,
        },
        names,
        lines,
        ignored_columns: header
            .iter()
            .enumerate()
            .filter(|(i, _)| !used.contains(i))
            .map(|(_, h)| h.clone())
            .collect(),
    })
}
