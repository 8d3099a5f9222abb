//! The poses file: joint angles and the measured tool point, one row per pose.

use super::mapping::{JointSource, ReadOptions};
use super::table::{check_metres, parse_number, Records};
use super::DataError;
use crate::show::fmt_num;
use nalgebra::Vector3;
use std::io::Write;

/// Measured poses, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseSet {
    /// File name used in messages.
    pub(crate) file: String,
    /// The chain's joint names, in chain order (the column order of `q`).
    pub(crate) joint_names: Vec<String>,
    /// Joint values, row-major: pose `i` is `q[i * dof .. (i + 1) * dof]`.
    pub(crate) q: Vec<f64>,
    /// Measured tool point per pose (metres); empty when read without positions.
    pub(crate) measured: Vec<Vector3<f64>>,
    /// Per-pose measurement standard deviation (metres), from the `sigma` column.
    pub(crate) sigma: Option<Vec<f64>>,
    /// The noise-free position (`x_true,y_true,z_true`), when the file has it.
    pub(crate) truth: Option<Vec<Vector3<f64>>>,
    /// The file line of each pose (for messages).
    pub(crate) lines: Vec<usize>,
    /// Header columns that were not used.
    pub(crate) ignored_columns: Vec<String>,
    /// Targets and orientations per row, when the file has them ([`super::extra`]).
    pub(crate) extra: super::extra::PoseExtra,
}

const POSITION: [&str; 3] = ["x", "y", "z"];
const TRUTH: [&str; 3] = ["x_true", "y_true", "z_true"];

impl PoseSet {
    /// File name used in messages.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The chain's joint names, in chain order (the column order of [`PoseSet::q`]).
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    /// Joint values, row-major: pose `i` is `q[i * dof .. (i + 1) * dof]` (radians, or
    /// metres for prismatic joints); see [`PoseSet::joints`].
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// Measured tool point per pose (metres, measurement frame); empty when read
    /// without positions.
    pub fn measured(&self) -> &[Vector3<f64>] {
        &self.measured
    }

    /// Per-pose measurement standard deviation (metres), from the `sigma` column.
    pub fn sigma(&self) -> Option<&[f64]> {
        self.sigma.as_deref()
    }

    /// The noise-free position (`x_true,y_true,z_true`), when the file has it.
    pub fn truth(&self) -> Option<&[Vector3<f64>]> {
        self.truth.as_deref()
    }

    /// The file line of each pose (for messages).
    pub fn lines(&self) -> &[usize] {
        &self.lines
    }

    /// Header columns that were not used.
    pub fn ignored_columns(&self) -> &[String] {
        &self.ignored_columns
    }

    /// The measured points, to transform or corrupt them (one per pose).
    pub fn measured_mut(&mut self) -> &mut [Vector3<f64>] {
        &mut self.measured
    }

    /// Sets (or removes) the per-pose σ.
    ///
    /// # Panics
    /// If the number of σ is not the number of poses.
    pub fn set_sigma(&mut self, sigma: Option<Vec<f64>>) {
        if let Some(s) = &sigma {
            assert_eq!(s.len(), self.len(), "one sigma per pose");
        }
        self.sigma = sigma;
    }

    /// Number of poses.
    pub fn len(&self) -> usize {
        self.lines.len()
    }

    /// Whether there are no poses.
    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }

    /// Number of joints per pose (the length of each joint vector).
    pub fn dof(&self) -> usize {
        self.joint_names.len()
    }

    /// Joint vector of pose `i`.
    pub fn joints(&self, i: usize) -> &[f64] {
        let n = self.dof();
        &self.q[i * n..(i + 1) * n]
    }

    /// The measurement σ of every pose (metres, per axis): the file's `sigma` column,
    /// else `default` for every pose. The one place the default is applied.
    ///
    /// A σ of 0 (noise-free) is raised to [`super::SIGMA_FLOOR_M`] (1 µm), here and in
    /// [`PoseSet::sigma_of`], so that every weight `1/σ` is finite: poses that all say
    /// σ = 0 get equal weights.
    pub fn sigmas(&self, default: f64) -> Vec<f64> {
        match &self.sigma {
            Some(s) => s.iter().map(|&v| super::sigma_floored(v)).collect(),
            None => vec![super::sigma_floored(default); self.len()],
        }
    }

    /// The σ of pose `i` (the file's, else `default`), floored as in [`PoseSet::sigmas`].
    pub fn sigma_of(&self, i: usize, default: f64) -> f64 {
        super::sigma_floored(self.sigma.as_ref().map_or(default, |s| s[i]))
    }

    /// Joint vectors without measurements (`lines` count from 0).
    pub fn unmeasured(file: &str, joint_names: Vec<String>, q: Vec<f64>) -> PoseSet {
        let n = if joint_names.is_empty() {
            0
        } else {
            q.len() / joint_names.len()
        };
        PoseSet {
            file: file.to_string(),
            joint_names,
            q,
            measured: vec![Default::default(); n],
            sigma: None,
            truth: None,
            lines: (0..n).collect(),
            ignored_columns: vec![],
            extra: Default::default(),
        }
    }

    /// The poses `idx` (in that order), with their measurements, σ and lines.
    pub fn subset(&self, idx: &[usize]) -> PoseSet {
        let dof = self.dof();
        PoseSet {
            file: self.file.clone(),
            joint_names: self.joint_names.clone(),
            q: idx
                .iter()
                .flat_map(|&i| self.q[i * dof..(i + 1) * dof].iter().copied())
                .collect(),
            // A joints-only set (`read_joints`) has no measured points.
            measured: if self.measured.is_empty() {
                vec![]
            } else {
                idx.iter().map(|&i| self.measured[i]).collect()
            },
            sigma: self
                .sigma
                .as_ref()
                .map(|s| idx.iter().map(|&i| s[i]).collect()),
            truth: self
                .truth
                .as_ref()
                .map(|t| idx.iter().map(|&i| t[i]).collect()),
            lines: idx.iter().map(|&i| self.lines[i]).collect(),
            ignored_columns: vec![],
            extra: self.extra.subset(idx),
        }
    }

    /// Reads a poses file with measured positions (`x,y,z` required).
    pub fn read<R: std::io::Read>(
        reader: R,
        file: &str,
        joint_names: &[&str],
    ) -> Result<PoseSet, DataError> {
        Self::read_with(reader, file, joint_names, &ReadOptions::default())
    }

    /// [`PoseSet::read`] with other column names, joint names, units or couplings
    /// ([`ReadOptions`]); the values are converted to SI as they are read.
    pub fn read_with<R: std::io::Read>(
        reader: R,
        file: &str,
        joint_names: &[&str],
        opts: &ReadOptions,
    ) -> Result<PoseSet, DataError> {
        Self::parse(Records::read(reader, file)?, joint_names, opts, true)
    }

    /// Reads only joint values (for forward kinematics): `x,y,z` are not required and,
    /// if present, are ignored.
    pub fn read_joints<R: std::io::Read>(
        reader: R,
        file: &str,
        joint_names: &[&str],
    ) -> Result<PoseSet, DataError> {
        Self::read_joints_with(reader, file, joint_names, &ReadOptions::default())
    }

    /// [`PoseSet::read_joints`] with [`ReadOptions`].
    pub fn read_joints_with<R: std::io::Read>(
        reader: R,
        file: &str,
        joint_names: &[&str],
        opts: &ReadOptions,
    ) -> Result<PoseSet, DataError> {
        Self::parse(Records::read(reader, file)?, joint_names, opts, false)
    }

    /// Reads a file from disk.
    pub fn from_path(path: &std::path::Path, joint_names: &[&str]) -> Result<PoseSet, DataError> {
        Self::from_path_with(path, joint_names, &ReadOptions::default())
    }

    /// Reads a file from disk with [`ReadOptions`]. Memory: the file's bytes (one
    /// allocation of its size) while reading, then the flat arrays.
    pub fn from_path_with(
        path: &std::path::Path,
        joint_names: &[&str],
        opts: &ReadOptions,
    ) -> Result<PoseSet, DataError> {
        Self::parse(Records::from_path(path)?, joint_names, opts, true)
    }

    /// Reads the joint values of a file from disk with [`ReadOptions`]
    /// ([`PoseSet::read_joints`]).
    pub fn joints_from_path_with(
        path: &std::path::Path,
        joint_names: &[&str],
        opts: &ReadOptions,
    ) -> Result<PoseSet, DataError> {
        Self::parse(Records::from_path(path)?, joint_names, opts, false)
    }

    fn parse(
        t: Records,
        joint_names: &[&str],
        opts: &ReadOptions,
        with_positions: bool,
    ) -> Result<PoseSet, DataError> {
        let file = t.file.as_str();
        opts.check_joints(file, joint_names)?;
        let joints = joint_columns(&t, joint_names, opts)?;
        let mut used: Vec<usize> = joints
            .iter()
            .flat_map(|j| j.terms.iter().map(|(_, c)| *c))
            .collect();
        let mut pos_cols = None;
        let mut sigma_col = None;
        let mut truth_cols = None;
        let mut extra_cols = None;
        if with_positions {
            let cols: Vec<usize> = POSITION
                .iter()
                .map(|c| {
                    required_column(&t, opts, c, "x,y,z are the measured tool point in metres")
                })
                .collect::<Result<_, _>>()?;
            used.extend(&cols);
            pos_cols = Some(cols);
            sigma_col = optional_column(&t, opts, "sigma")?;
            used.extend(sigma_col);
            let tc: Vec<Option<usize>> = TRUTH
                .iter()
                .map(|c| optional_column(&t, opts, c))
                .collect::<Result<_, _>>()?;
            if tc.iter().any(Option::is_some) {
                let tc: Vec<usize> = TRUTH
                    .iter()
                    .map(|c| required_column(&t, opts, c, "x_true,y_true,z_true go together"))
                    .collect::<Result<_, _>>()?;
                used.extend(&tc);
                truth_cols = Some(tc);
            }
            let ec = super::extra::ExtraColumns::find(&t, |c| optional_column(&t, opts, c))?;
            used.extend(ec.used());
            extra_cols = Some(ec);
        }
        let ignored_columns = t
            .header
            .iter()
            .enumerate()
            .filter(|(i, _)| !used.contains(i))
            .map(|(_, h)| h.clone())
            .collect();

        let n = t.max_records();
        let metres = opts.lengths.to_m();
        let mut set = PoseSet {
            file: file.to_string(),
            joint_names: joint_names.iter().map(|s| s.to_string()).collect(),
            q: Vec::with_capacity(n * joint_names.len()),
            measured: Vec::with_capacity(if with_positions { n } else { 0 }),
            sigma: sigma_col.map(|_| Vec::with_capacity(n)),
            truth: truth_cols.as_ref().map(|_| Vec::with_capacity(n)),
            lines: Vec::with_capacity(n),
            ignored_columns,
            extra: Default::default(),
        };
        let header = &t.header;
        let number = |line: usize, rec: &csv::ByteRecord, col: usize| {
            parse_number(file, line, &header[col], &rec[col])
        };
        let vec3 = |line: usize, rec: &csv::ByteRecord, cols: &[usize]| {
            let mut v = Vector3::zeros();
            for k in 0..3 {
                v[k] = number(line, rec, cols[k])? * metres;
                check_metres(file, line, &header[cols[k]], v[k])?;
            }
            Ok::<_, DataError>(v)
        };
        t.for_each(|line, rec| {
            for j in &joints {
                let mut v = 0.0;
                for &(sign, c) in &j.terms {
                    v += sign * number(line, rec, c)?;
                }
                set.q.push(v * j.scale);
            }
            if let Some(cols) = &pos_cols {
                set.measured.push(vec3(line, rec, cols)?);
            }
            if let (Some(c), Some(s)) = (sigma_col, set.sigma.as_mut()) {
                let v = number(line, rec, c)? * metres;
                if v < 0.0 {
                    return Err(DataError::BadCell {
                        file: file.into(),
                        line,
                        column: header[c].clone(),
                        message: format!(
                            "sigma must be zero (noise-free) or positive (metres), got {}",
                            fmt_num(v)
                        ),
                        hint: None,
                    });
                }
                if v > 0.1 {
                    return Err(DataError::BadCell {
                        file: file.into(),
                        line,
                        column: header[c].clone(),
                        message: format!(
                            "sigma = {} m is implausibly large (more than 0.1 m): sigma is in metres",
                            fmt_num(v)
                        ),
                        hint: Some("1 mm is 0.001".into()),
                    });
                }
                s.push(v);
            }
            if let (Some(cols), Some(tr)) = (&truth_cols, set.truth.as_mut()) {
                tr.push(vec3(line, rec, cols)?);
            }
            if let Some(ec) = extra_cols.as_mut() {
                ec.read_row(&t, line, rec, &mut set.extra)?;
            }
            set.lines.push(line);
            Ok(())
        })?;
        if let Some(ec) = &extra_cols {
            ec.finish(&mut set)?;
        }
        if set.lines.is_empty() {
            return Err(DataError::Invalid {
                file: file.into(),
                message: "no data rows after the header".into(),
            });
        }
        Ok(set)
    }
}

/// One URDF joint's value: `scale · Σ sign · cell(column)`.
struct JointColumns {
    terms: Vec<(f64, usize)>,
    scale: f64,
}

/// The columns of every joint of `joint_names`, through the mapping.
fn joint_columns(
    t: &Records,
    joint_names: &[&str],
    opts: &ReadOptions,
) -> Result<Vec<JointColumns>, DataError> {
    joint_names
        .iter()
        .map(|&j| {
            let terms = match opts.joint_source(j) {
                JointSource::Sum(terms) => {
                    let entry = opts.joint_entry(j).map(|e| e.1).unwrap_or_default();
                    terms
                        .iter()
                        .map(|(s, c)| {
                            ReadOptions::find(&t.file, &t.header, "couple", &entry, c)
                                .map(|i| (*s, i))
                        })
                        .collect::<Result<_, _>>()?
                }
                JointSource::Column(c) => {
                    let i = match opts.joint_entry(j) {
                        Some((option, entry)) => {
                            ReadOptions::find(&t.file, &t.header, option, &entry, c)?
                        }
                        None => missing_joint(t, joint_names, j, opts)?,
                    };
                    vec![(1.0, i)]
                }
            };
            Ok(JointColumns {
                terms,
                scale: opts.joint_scale(j),
            })
        })
        .collect()
}

/// The column of joint `j` (read under its own name), or the missing-column error with
/// a joint map to try: the chain's joints that the file lacks paired, in order, with the
/// file's columns that are neither joints nor measured columns (`joint_1=j1,...`), or
/// else the closest header names.
fn missing_joint(
    t: &Records,
    joint_names: &[&str],
    j: &str,
    opts: &ReadOptions,
) -> Result<usize, DataError> {
    if let Some(i) = t.header.iter().position(|h| h == j) {
        return Ok(i);
    }
    let missing: Vec<&str> = joint_names
        .iter()
        .copied()
        .filter(|n| opts.joint_entry(n).is_none() && !t.header.iter().any(|h| h == n))
        .collect();
    let mapped: Vec<&str> = opts
        .columns
        .iter()
        .map(|(_, v)| v.as_str())
        .chain(opts.joint_map.iter().map(|(_, v)| v.as_str()))
        .chain(
            opts.couplings
                .iter()
                .flat_map(|c| c.terms.iter().map(|(_, t)| t.as_str())),
        )
        .collect();
    let spare: Vec<&str> = t
        .header
        .iter()
        .map(String::as_str)
        .filter(|h| {
            !joint_names.contains(h)
                && !super::mapping::MAPPABLE_COLUMNS.contains(h)
                && !mapped.contains(h)
        })
        .collect();
    let mut hint = format!(
        "the header must name every joint of the chain: {}",
        joint_names.join(", ")
    );
    if !spare.is_empty() {
        let pairs: Vec<String> = missing
            .iter()
            .zip(&spare)
            .map(|(m, s)| format!("{m}={s}"))
            .collect();
        hint.push_str(&format!(
            "; if the file's columns {} are the joints, map them (joint map, --joint-map \
             on the command line), e.g. {}",
            spare
                .iter()
                .take(10)
                .map(|s| format!("'{s}'"))
                .collect::<Vec<_>>()
                .join(", "),
            pairs.join(",")
        ));
    } else {
        let near = crate::names::suggest(j, t.header.iter().map(String::as_str));
        if let Some(n) = near.first() {
            hint.push_str(&format!(
                "; if the file's '{n}' is joint '{j}', map it (joint map {j}={n}, --joint-map \
                 on the command line)"
            ));
        }
    }
    Err(DataError::MissingColumn {
        file: t.file.clone(),
        column: j.to_string(),
        hint: Some(hint),
    })
}

/// The column of urdfcal column `name` (through `--columns`); missing: an error.
fn required_column(
    t: &Records,
    opts: &ReadOptions,
    name: &str,
    what: &str,
) -> Result<usize, DataError> {
    match optional_column(t, opts, name)? {
        Some(i) => Ok(i),
        None => Err(DataError::MissingColumn {
            file: t.file.clone(),
            column: name.to_string(),
            hint: Some(what.to_string()),
        }),
    }
}

/// The column of urdfcal column `name` (through `--columns`), if the file has it; a
/// mapped column that the file lacks is an error naming the mapping.
pub(super) fn optional_column(
    t: &Records,
    opts: &ReadOptions,
    name: &str,
) -> Result<Option<usize>, DataError> {
    let c = opts.column(name);
    match opts.column_entry(name) {
        Some(entry) => ReadOptions::find(&t.file, &t.header, "columns", &entry, c).map(Some),
        None => Ok(t.header.iter().position(|h| h == c)),
    }
}

/// Writes a poses file (`joint columns, x, y, z [, sigma] [, x_true, y_true, z_true]
/// [, target, pose] [, qx, qy, qz, qw, sigma_rot]`),
/// numbers with 17 significant digits so that a round trip is exact.
pub fn write_poses<W: Write>(w: W, set: &PoseSet) -> std::io::Result<()> {
    let mut out = csv::Writer::from_writer(w);
    let mut header: Vec<String> = set.joint_names.clone();
    header.extend(POSITION.iter().map(|s| s.to_string()));
    if set.sigma.is_some() {
        header.push("sigma".into());
    }
    if set.truth.is_some() {
        header.extend(TRUTH.iter().map(|s| s.to_string()));
    }
    let targets = !set.extra.target.is_empty();
    let orient = !set.extra.orientation.is_empty();
    if targets {
        header.extend(["target".to_string(), "pose".to_string()]);
    }
    if orient {
        header.extend(super::extra::QUATERNION.iter().map(|s| s.to_string()));
        header.push("sigma_rot".into());
    }
    out.write_record(&header)?;
    let mut rec: Vec<String> = Vec::with_capacity(header.len());
    for i in 0..set.len() {
        rec.clear();
        rec.extend(set.joints(i).iter().map(|v| format!("{v:?}")));
        rec.extend(set.measured[i].iter().map(|v| format!("{v:?}")));
        if let Some(s) = &set.sigma {
            rec.push(format!("{:?}", s[i]));
        }
        if let Some(t) = &set.truth {
            rec.extend(t[i].iter().map(|v| format!("{v:?}")));
        }
        if targets {
            rec.push(set.extra.target_names[set.extra.target[i]].clone());
            rec.push(set.pose_of(i).to_string());
        }
        if orient {
            let q = set.extra.orientation[i];
            rec.extend([q.i, q.j, q.k, q.w].iter().map(|v| format!("{v:?}")));
            rec.push(format!("{:?}", set.extra.sigma_rot[i]));
        }
        out.write_record(&rec)?;
    }
    out.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    const JOINTS: [&str; 2] = ["a", "b"];

    #[test]
    fn reads_any_column_order_and_reports_ignored() {
        let text = "stamp,b,x,y,z,a\n1,0.2,0.1,0.2,0.3,0.1\n2,0.4,1,2,3,0.3\n";
        let p = PoseSet::read(text.as_bytes(), "p.csv", &JOINTS).unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!(p.joints(0), &[0.1, 0.2]);
        assert_eq!(p.joints(1), &[0.3, 0.4]);
        assert_eq!(p.measured[1], Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(p.ignored_columns, vec!["stamp".to_string()]);
        assert_eq!(p.lines, vec![2, 3]);
    }

    #[test]
    fn missing_joint_column_names_it() {
        let e = PoseSet::read("a,x,y,z\n0,0,0,0\n".as_bytes(), "p.csv", &JOINTS).unwrap_err();
        let m = e.to_string();
        assert!(m.contains("p.csv") && m.contains("'b'"), "{m}");
    }

    #[test]
    fn nan_and_text_cells_name_line_and_column() {
        let e = PoseSet::read(
            "a,b,x,y,z\n0,0,0,0,0\n0,NaN,0,0,0\n".as_bytes(),
            "p.csv",
            &JOINTS,
        )
        .unwrap_err();
        assert!(e.to_string().starts_with("p.csv:3: column 'b'"), "{e}");
        let e =
            PoseSet::read("a,b,x,y,z\n0,0,zero,0,0\n".as_bytes(), "p.csv", &JOINTS).unwrap_err();
        assert!(e.to_string().contains("p.csv:2: column 'x': 'zero'"), "{e}");
    }

    #[test]
    fn millimetres_are_detected() {
        let e =
            PoseSet::read("a,b,x,y,z\n0,0,640,259,129\n".as_bytes(), "p.csv", &JOINTS).unwrap_err();
        assert!(e.to_string().contains("millimetres"), "{e}");
    }

    #[test]
    fn round_trip_is_exact() {
        let p = PoseSet {
            file: "p".into(),
            joint_names: vec!["a".into(), "b".into()],
            q: vec![0.1, std::f64::consts::PI, -1e-17, 2.0 / 3.0],
            measured: vec![
                Vector3::new(0.1, 0.2, 0.3),
                Vector3::new(1.0 / 3.0, 0.0, -0.5),
            ],
            sigma: Some(vec![0.001, 0.002]),
            truth: Some(vec![Vector3::new(0.1, 0.2, 0.3); 2]),
            lines: vec![2, 3],
            ignored_columns: vec![],
            extra: Default::default(),
        };
        let mut buf = Vec::new();
        write_poses(&mut buf, &p).unwrap();
        let back = PoseSet::read(buf.as_slice(), "p", &JOINTS).unwrap();
        assert_eq!(back, p);
    }

    #[test]
    fn joints_only_reader_ignores_positions() {
        let p = PoseSet::read_joints("a,b,x\n1,2,3\n".as_bytes(), "q.csv", &JOINTS).unwrap();
        assert_eq!(p.q, vec![1.0, 2.0]);
        assert!(p.measured.is_empty());
        assert_eq!(p.ignored_columns, vec!["x".to_string()]);
    }

    #[test]
    fn a_joints_only_subset_keeps_its_rows_without_points() {
        let p = PoseSet::read_joints("a,b\n1,2\n3,4\n5,6\n".as_bytes(), "q.csv", &JOINTS).unwrap();
        let s = p.subset(&[2, 0]);
        assert_eq!(s.q, vec![5.0, 6.0, 1.0, 2.0]);
        assert!(s.measured.is_empty());
        assert_eq!(s.lines, vec![p.lines[2], p.lines[0]]);
    }
}
