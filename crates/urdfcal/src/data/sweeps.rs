//! The sweeps file of the screw-axis method: one joint moves at a time while a tracker
//! measures one or more reflectors (targets) on the moving link.

use super::mapping::{JointSource, ReadOptions};
use super::poses::optional_column;
use super::table::{cell, check_metres, parse_number, Records};
use super::{DataError, MOVING_TOLERANCE};
use nalgebra::Point3;
use std::io::Write;

/// One sweep: one joint moving, one target measured, rows in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The joint that moves.
    pub joint: String,
    /// The reflector, when the file has a `target` column.
    pub target: Option<String>,
    /// Full recorded joint vectors, row-major in [`SweepSet::joint_names`] order.
    pub q: Vec<f64>,
    /// The moving joint's value at each point.
    pub angles: Vec<f64>,
    /// Measured points in the measurement (tracker) frame (metres).
    pub points: Vec<Point3<f64>>,
    /// File line of each point.
    pub lines: Vec<usize>,
}

impl Sweep {
    /// Number of measured points.
    pub fn len(&self) -> usize {
        self.points.len()
    }
    /// Whether the sweep has no point.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
    /// Joint vector of point `i`.
    pub fn joints(&self, i: usize, dof: usize) -> &[f64] {
        &self.q[i * dof..(i + 1) * dof]
    }

    /// `(first line, last line)` of the sweep's rows (`(0, 0)` when empty).
    pub fn line_range(&self) -> (usize, usize) {
        (
            self.lines.first().copied().unwrap_or(0),
            self.lines.last().copied().unwrap_or(0),
        )
    }

    /// Why the sweep cannot be fitted before any fit, in words: a joint other than the
    /// swept one (`names[moving]`, columns of `q` in `names` order) moving by more than
    /// [`MOVING_TOLERANCE`], or fewer than 3 distinct points (1 nm apart).
    pub fn unusable(&self, names: &[String]) -> Option<String> {
        let dof = names.len();
        let moving = names.iter().position(|n| *n == self.joint);
        if dof > 0 && !self.is_empty() {
            let first = self.joints(0, dof);
            for i in 1..self.len() {
                for (j, (&v, &f)) in self.joints(i, dof).iter().zip(first).enumerate() {
                    if Some(j) != moving && (v - f).abs() > MOVING_TOLERANCE {
                        return Some(format!(
                            "joint '{}' moved from {} (line {}) to {} (line {}): only the \
                             swept joint may move",
                            names[j],
                            super::limits::short(f),
                            self.lines[0],
                            super::limits::short(v),
                            self.lines[i]
                        ));
                    }
                }
            }
        }
        let mut distinct: Vec<&Point3<f64>> = Vec::new();
        for p in &self.points {
            if distinct.iter().all(|d| (*d - p).norm() > 1e-9) {
                distinct.push(p);
                if distinct.len() >= 3 {
                    return None;
                }
            }
        }
        Some(format!(
            "{} distinct point(s) among {}: a plane needs at least 3",
            distinct.len(),
            self.len()
        ))
    }
}

/// All sweeps of a file, grouped by (joint, target) in order of first appearance.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSet {
    /// File name used in messages.
    pub file: String,
    /// The joint columns, in the order of each sweep's joint vectors `q`.
    pub joint_names: Vec<String>,
    /// One per (joint, target), in order of first appearance.
    pub sweeps: Vec<Sweep>,
    /// Header columns that were not used.
    pub ignored_columns: Vec<String>,
}

impl SweepSet {
    /// Reads a sweeps file. With `joint_names` (from a URDF chain) those columns are the
    /// joint vector and other columns are ignored; without, every column other than
    /// `joint`, `target`, `x`, `y`, `z` is a joint.
    ///
    /// Rows are grouped by (joint, target); whether a group is usable (enough distinct
    /// points, only the swept joint moving, a long enough arc) is decided by the axis
    /// fit ([`crate::axis::fit_sweeps`]), which skips the unusable groups.
    pub fn read<R: std::io::Read>(
        reader: R,
        file: &str,
        joint_names: Option<&[&str]>,
    ) -> Result<SweepSet, DataError> {
        Self::read_with(reader, file, joint_names, &ReadOptions::default())
    }

    /// [`SweepSet::read`] with other column names, joint names, units or couplings
    /// ([`ReadOptions`]). The `joint` cells may name the URDF joint or the file column
    /// the joint map (or a coupling's first term) reads it from.
    pub fn read_with<R: std::io::Read>(
        reader: R,
        file: &str,
        joint_names: Option<&[&str]>,
        opts: &ReadOptions,
    ) -> Result<SweepSet, DataError> {
        Self::parse(Records::read(reader, file)?, joint_names, opts)
    }

    /// Reads a file from disk.
    pub fn from_path(
        path: &std::path::Path,
        joint_names: Option<&[&str]>,
    ) -> Result<SweepSet, DataError> {
        Self::from_path_with(path, joint_names, &ReadOptions::default())
    }

    /// Reads a file from disk with [`ReadOptions`].
    pub fn from_path_with(
        path: &std::path::Path,
        joint_names: Option<&[&str]>,
        opts: &ReadOptions,
    ) -> Result<SweepSet, DataError> {
        Self::parse(Records::from_path(path)?, joint_names, opts)
    }

    fn parse(
        t: Records,
        joint_names: Option<&[&str]>,
        opts: &ReadOptions,
    ) -> Result<SweepSet, DataError> {
        let file = t.file.clone();
        let file = file.as_str();
        let joint_col =
            optional_column(&t, opts, "joint")?.ok_or_else(|| DataError::MissingColumn {
                file: file.into(),
                column: "joint".into(),
                hint: Some("it names the joint that moves".into()),
            })?;
        let target_col = optional_column(&t, opts, "target")?;
        let xyz: Vec<usize> = ["x", "y", "z"]
            .iter()
            .map(|c| {
                optional_column(&t, opts, c)?.ok_or_else(|| DataError::MissingColumn {
                    file: file.into(),
                    column: c.to_string(),
                    hint: Some("x,y,z are the measured point in metres".into()),
                })
            })
            .collect::<Result<_, _>>()?;
        let mut reserved = vec![joint_col];
        reserved.extend(target_col);
        reserved.extend(&xyz);
        let names: Vec<String> = match joint_names {
            Some(n) => n.iter().map(|s| s.to_string()).collect(),
            None => {
                if let Some(c) = opts.couplings.first() {
                    return Err(DataError::Mapping {
                        file: file.into(),
                        option: "couple",
                        entry: c.to_string(),
                        message: "a coupling needs the chain's joints: give the URDF".into(),
                    });
                }
                t.header
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| !reserved.contains(i))
                    .map(|(_, h)| {
                        opts.joint_map
                            .iter()
                            .find(|(_, v)| v == h)
                            .map_or(h.clone(), |(k, _)| k.clone())
                    })
                    .collect()
            }
        };
        let name_refs: Vec<&str> = names.iter().map(String::as_str).collect();
        opts.check_joints(file, &name_refs)?;
        let joints: Vec<(Vec<(f64, usize)>, f64)> = name_refs
            .iter()
            .map(|&j| -> Result<_, DataError> {
                let terms = match opts.joint_source(j) {
                    JointSource::Sum(terms) => {
                        let entry = opts.joint_entry(j).map(|e| e.1).unwrap_or_default();
                        terms
                            .iter()
                            .map(|(s, c)| {
                                ReadOptions::find(file, &t.header, "couple", &entry, c)
                                    .map(|i| (*s, i))
                            })
                            .collect::<Result<_, _>>()?
                    }
                    JointSource::Column(c) => {
                        let i = match opts.joint_entry(j) {
                            Some((option, entry)) => {
                                ReadOptions::find(file, &t.header, option, &entry, c)?
                            }
                            None => t.header.iter().position(|h| h == c).ok_or_else(|| {
                                DataError::MissingColumn {
                                    file: file.into(),
                                    column: j.to_string(),
                                    hint: Some(
                                        "the header must name every joint; the recorded \
                                         joint vector is needed"
                                            .into(),
                                    ),
                                }
                            })?,
                        };
                        vec![(1.0, i)]
                    }
                };
                Ok((terms, opts.joint_scale(j)))
            })
            .collect::<Result<_, _>>()?;
        let used: Vec<usize> = joints
            .iter()
            .flat_map(|(t, _)| t.iter().map(|(_, c)| *c))
            .collect();
        let ignored_columns = t
            .header
            .iter()
            .enumerate()
            .filter(|(i, _)| !used.contains(i) && !reserved.contains(i))
            .map(|(_, h)| h.clone())
            .collect();
        let dof = names.len();
        let metres = opts.lengths.to_m();
        let mut sweeps: Vec<Sweep> = Vec::new();
        t.for_each(|line, rec| {
            let named = String::from_utf8_lossy(cell(rec, joint_col));
            let joint = opts.joint_named(&named, &names).to_string();
            let Some(jidx) = names.iter().position(|n| *n == joint) else {
                let near = crate::names::suggest(&joint, name_refs.iter().copied());
                return Err(DataError::BadCell {
                    file: file.into(),
                    line,
                    column: t.header[joint_col].clone(),
                    message: format!(
                        "'{joint}' is not a joint of the chain{} (joints: {})",
                        super::mapping::did_you_mean(&near),
                        names.join(", ")
                    ),
                    hint: None,
                });
            };
            let target = target_col.map(|c| String::from_utf8_lossy(cell(rec, c)).into_owned());
            let mut p = Point3::origin();
            for k in 0..3 {
                let c = xyz[k];
                p[k] = parse_number(file, line, &t.header[c], &rec[c])? * metres;
                check_metres(file, line, &t.header[c], p[k])?;
            }
            let k = match sweeps
                .iter()
                .position(|s| s.joint == joint && s.target == target)
            {
                Some(k) => k,
                None => {
                    sweeps.push(Sweep {
                        joint: joint.clone(),
                        target: target.clone(),
                        q: Vec::new(),
                        angles: Vec::new(),
                        points: Vec::new(),
                        lines: Vec::new(),
                    });
                    sweeps.len() - 1
                }
            };
            let s = &mut sweeps[k];
            for (terms, scale) in &joints {
                let mut v = 0.0;
                for &(sign, c) in terms {
                    v += sign * parse_number(file, line, &t.header[c], &rec[c])?;
                }
                s.q.push(v * scale);
            }
            s.angles.push(s.q[s.q.len() - dof + jidx]);
            s.points.push(p);
            s.lines.push(line);
            Ok(())
        })?;
        if sweeps.is_empty() {
            return Err(DataError::Invalid {
                file: file.into(),
                message: "no data rows after the header".into(),
            });
        }
        Ok(SweepSet {
            file: file.into(),
            joint_names: names,
            sweeps,
            ignored_columns,
        })
    }

    /// Number of joint columns (the length of each joint vector).
    pub fn dof(&self) -> usize {
        self.joint_names.len()
    }
}

/// Writes a sweeps file (`joint[, target], joint columns, x, y, z`), 17 significant digits.
pub fn write_sweeps<W: Write>(w: W, set: &SweepSet) -> std::io::Result<()> {
    let mut out = csv::Writer::from_writer(w);
    let with_target = set.sweeps.iter().any(|s| s.target.is_some());
    let mut header = vec!["joint".to_string()];
    if with_target {
        header.push("target".into());
    }
    header.extend(set.joint_names.iter().cloned());
    header.extend(["x", "y", "z"].iter().map(|s| s.to_string()));
    out.write_record(&header)?;
    let dof = set.dof();
    let mut rec: Vec<String> = Vec::with_capacity(header.len());
    for s in &set.sweeps {
        for i in 0..s.len() {
            rec.clear();
            rec.push(s.joint.clone());
            if with_target {
                rec.push(s.target.clone().unwrap_or_default());
            }
            rec.extend(s.joints(i, dof).iter().map(|v| format!("{v:?}")));
            rec.extend(s.points[i].iter().map(|v| format!("{v:?}")));
            out.write_record(&rec)?;
        }
    }
    out.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "joint,target,a,b,x,y,z,note\n\
        a,t1,0.0,0.5,1,0,0,n\n\
        a,t2,0.0,0.5,2,0,0,n\n\
        a,t1,0.1,0.5,0.995,0.0998,0,n\n\
        a,t2,0.1,0.5,1.99,0.1997,0,n\n\
        a,t1,0.2,0.5,0.980,0.1987,0,n\n\
        a,t2,0.2,0.5,1.96,0.3973,0,n\n";

    #[test]
    fn groups_by_joint_and_target() {
        let s = SweepSet::read(TEXT.as_bytes(), "s.csv", Some(&["a", "b"])).unwrap();
        assert_eq!(s.sweeps.len(), 2);
        assert_eq!(s.sweeps[0].target.as_deref(), Some("t1"));
        assert_eq!(s.sweeps[0].angles, vec![0.0, 0.1, 0.2]);
        assert_eq!(s.sweeps[1].lines, vec![3, 5, 7]);
        assert_eq!(s.ignored_columns, vec!["note".to_string()]);
        let mut buf = Vec::new();
        write_sweeps(&mut buf, &s).unwrap();
        let back = SweepSet::read(buf.as_slice(), "s.csv", Some(&["a", "b"])).unwrap();
        for (b, s) in back.sweeps.iter().zip(&s.sweeps) {
            assert_eq!((&b.q, &b.points, &b.angles), (&s.q, &s.points, &s.angles));
        }
    }

    #[test]
    fn without_urdf_every_other_column_is_a_joint() {
        let e = SweepSet::read(TEXT.as_bytes(), "s.csv", None).unwrap_err();
        assert!(e.to_string().contains("column 'note'"), "{e}");
        let text = TEXT.replace(",note", "").replace(",n\n", "\n");
        let s = SweepSet::read(text.as_bytes(), "s.csv", None).unwrap();
        assert_eq!(s.joint_names, vec!["a", "b"]);
    }

    #[test]
    fn another_joint_moving_makes_the_group_unusable() {
        let bad = TEXT.replace("a,t1,0.1,0.5,", "a,t1,0.1,0.6,");
        let s = SweepSet::read(bad.as_bytes(), "s.csv", Some(&["a", "b"])).unwrap();
        let m = s.sweeps[0].unusable(&s.joint_names).unwrap();
        assert!(m.contains("joint 'b' moved") && m.contains("line 4"), "{m}");
        assert_eq!(s.sweeps[1].unusable(&s.joint_names), None);
    }

    #[test]
    fn too_few_points_make_the_group_unusable() {
        let text = "joint,a,x,y,z\na,0,1,0,0\na,0.1,0.99,0.1,0\n";
        let s = SweepSet::read(text.as_bytes(), "s.csv", None).unwrap();
        let m = s.sweeps[0].unusable(&s.joint_names).unwrap();
        assert!(m.contains("2 distinct point(s)"), "{m}");
    }

    #[test]
    fn mapped_columns_units_and_joint_cells() {
        // Columns under other names, millimetres and degrees, the joint cell naming the
        // file's column: the same set as the SI file.
        let text = "joint,tg,j1,j2,px,py,pz\n\
            j1,t1,0,28.6478897565412,1000,0,0\n\
            j1,t1,5.72957795130823,28.6478897565412,995,99.8,0\n";
        let opts = ReadOptions {
            columns: ReadOptions::parse_columns("x=px,y=py,z=pz,target=tg").unwrap(),
            joint_map: ReadOptions::parse_joint_map("a=j1,b=j2").unwrap(),
            angles: super::super::AngleUnit::Deg,
            lengths: super::super::LengthUnit::Mm,
            ..Default::default()
        };
        let s = SweepSet::read_with(text.as_bytes(), "s.csv", Some(&["a", "b"]), &opts).unwrap();
        assert_eq!(s.sweeps[0].joint, "a");
        assert_eq!(s.sweeps[0].target.as_deref(), Some("t1"));
        assert!((s.sweeps[0].angles[1] - 0.1).abs() < 1e-14);
        assert!((s.sweeps[0].q[1] - 0.5).abs() < 1e-14);
        assert!((s.sweeps[0].points[1].y - 0.0998).abs() < 1e-15);
        let bad = ReadOptions {
            joint_map: ReadOptions::parse_joint_map("a=j11,b=j2").unwrap(),
            ..opts
        };
        let e = SweepSet::read_with(text.as_bytes(), "s.csv", Some(&["a", "b"]), &bad)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("joint_map 'a=j11'") && e.contains("did you mean 'j1'"),
            "{e}"
        );
    }

    #[test]
    fn unknown_joint_is_an_error() {
        let text = "joint,a,x,y,z\nq,0,1,0,0\n";
        let e = SweepSet::read(text.as_bytes(), "s.csv", None).unwrap_err();
        assert!(e.to_string().contains("'q' is not a joint"), "{e}");
    }
}
