//! The sweeps file of the screw-axis method: one joint moves at a time while a tracker
//! measures one or more reflectors (targets) on the moving link.

use super::table::{check_metres, Table};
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

const RESERVED: [&str; 5] = ["joint", "target", "x", "y", "z"];

impl SweepSet {
    /// Reads a sweeps file. With `joint_names` (from a URDF chain) those columns are the
    /// joint vector and other columns are ignored; without, every column other than
    /// `joint`, `target`, `x`, `y`, `z` is a joint.
    pub fn read<R: std::io::Read>(
        reader: R,
        file: &str,
        joint_names: Option<&[&str]>,
    ) -> Result<SweepSet, DataError> {
        let t = Table::read(reader, file)?;
        let joint_col = t.require("joint", Some("it names the joint that moves".into()))?;
        let target_col = t.column("target");
        let xyz: Vec<usize> = ["x", "y", "z"]
            .iter()
            .map(|c| t.require(c, Some("x,y,z are the measured point in metres".into())))
            .collect::<Result<_, _>>()?;
        let names: Vec<String> = match joint_names {
            Some(n) => n.iter().map(|s| s.to_string()).collect(),
            None => t
                .header
                .iter()
                .filter(|h| !RESERVED.contains(&h.as_str()))
                .cloned()
                .collect(),
        };
        let hint =
            Some("the header must name every joint; the recorded joint vector is needed".into());
        let cols: Vec<usize> = names
            .iter()
            .map(|n| t.require(n, hint.clone()))
            .collect::<Result<_, _>>()?;
        let ignored_columns = t
            .header
            .iter()
            .enumerate()
            .filter(|(i, h)| !cols.contains(i) && !RESERVED.contains(&h.as_str()))
            .map(|(_, h)| h.clone())
            .collect();
        let dof = names.len();
        let mut sweeps: Vec<Sweep> = Vec::new();
        for row in 0..t.rows.len() {
            let line = t.line(row);
            let joint = t.text(row, joint_col).to_string();
            let Some(jidx) = names.iter().position(|n| *n == joint) else {
                return Err(DataError::BadCell {
                    file: file.into(),
                    line,
                    column: "joint".into(),
                    message: format!(
                        "'{joint}' is not a joint of the chain (joints: {})",
                        names.join(", ")
                    ),
                    hint: None,
                });
            };
            let target = target_col.map(|c| t.text(row, c).to_string());
            let mut p = Point3::origin();
            for k in 0..3 {
                p[k] = t.number(row, xyz[k])?;
                check_metres(file, line, &t.header[xyz[k]], p[k])?;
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
            for (j, &c) in cols.iter().enumerate() {
                let v = t.number(row, c)?;
                if j != jidx && !s.lines.is_empty() {
                    let first = s.q[j];
                    if (v - first).abs() > MOVING_TOLERANCE {
                        return Err(DataError::BadCell {
                            file: file.into(),
                            line,
                            column: names[j].clone(),
                            message: format!(
                                "joint '{}' moved from {} (line {}) to {} during the \
                                 sweep of '{joint}': only the swept joint may move",
                                names[j],
                                crate::show::fmt_num(first),
                                s.lines[0],
                                crate::show::fmt_num(v)
                            ),
                            hint: None,
                        });
                    }
                }
                s.q.push(v);
            }
            s.angles.push(s.q[s.q.len() - dof + jidx]);
            s.points.push(p);
            s.lines.push(line);
        }
        if sweeps.is_empty() {
            return Err(DataError::Invalid {
                file: file.into(),
                message: "no data rows after the header".into(),
            });
        }
        for s in &sweeps {
            let mut distinct: Vec<&Point3<f64>> = Vec::new();
            for p in &s.points {
                if distinct.iter().all(|d| (*d - p).norm() > 1e-9) {
                    distinct.push(p);
                }
            }
            if distinct.len() < 3 {
                return Err(DataError::Invalid {
                    file: file.into(),
                    message: format!(
                        "the sweep of '{}'{} has {} distinct point(s) (lines {}..{}): \
                         a plane needs at least 3",
                        s.joint,
                        s.target
                            .as_ref()
                            .map(|t| format!(" (target '{t}')"))
                            .unwrap_or_default(),
                        distinct.len(),
                        s.lines[0],
                        s.lines[s.lines.len() - 1]
                    ),
                });
            }
        }
        Ok(SweepSet {
            file: file.into(),
            joint_names: names,
            sweeps,
            ignored_columns,
        })
    }

    /// Reads a file from disk.
    pub fn from_path(
        path: &std::path::Path,
        joint_names: Option<&[&str]>,
    ) -> Result<SweepSet, DataError> {
        let file = path.display().to_string();
        let f = std::fs::File::open(path).map_err(|e| DataError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        Self::read(std::io::BufReader::new(f), &file, joint_names)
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
    fn another_joint_moving_is_an_error() {
        let bad = TEXT.replace("a,t1,0.1,0.5,", "a,t1,0.1,0.6,");
        let e = SweepSet::read(bad.as_bytes(), "s.csv", Some(&["a", "b"])).unwrap_err();
        let m = e.to_string();
        assert!(
            m.starts_with("s.csv:4: column 'b'") && m.contains("moved"),
            "{m}"
        );
    }

    #[test]
    fn too_few_points_is_an_error() {
        let text = "joint,a,x,y,z\na,0,1,0,0\na,0.1,0.99,0.1,0\n";
        let e = SweepSet::read(text.as_bytes(), "s.csv", None).unwrap_err();
        assert!(e.to_string().contains("2 distinct point(s)"), "{e}");
    }

    #[test]
    fn unknown_joint_is_an_error() {
        let text = "joint,a,x,y,z\nq,0,1,0,0\n";
        let e = SweepSet::read(text.as_bytes(), "s.csv", None).unwrap_err();
        assert!(e.to_string().contains("'q' is not a joint"), "{e}");
    }
}
