//! Tracker samples: a CSV with a time column and the measured point.
//!
//! Header names are compared in lower case, without blanks, with a unit in brackets
//! (`x [mm]`, `time (s)`) and a `field.` prefix removed. Accepted:
//!
//! * time, seconds: `time`, `t`, `timestamp`, `stamp`, `time_s`, `seconds`, `secs`;
//!   integer nanoseconds: `%time`, `header.stamp` (a `rostopic echo -p` of a
//!   `geometry_msgs/PointStamped`; `header.stamp` is preferred when both are there);
//! * the point: `x`, `pos_x`, `position.x`, `point.x`, `pose.position.x`, `p.x`, `px`
//!   (and the same for `y`, `z`).
//!
//! Coordinates are metres, or millimetres with [`LengthUnit::Mm`]; a header that
//! states millimetres (`x [mm]`, `x_mm`) while metres are expected is refused with the
//! hint to say so, and so are coordinates beyond the plausible metres. Other columns
//! are ignored (listed in [`TrackerSamples::ignored_columns`]). Samples are sorted by
//! time.

use super::ImportError;
use crate::data::table::{cell, check_metres, parse_number, Records};
use crate::data::{DataError, LengthUnit};
use nalgebra::Vector3;

/// Tracker samples sorted by time.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackerSamples {
    /// The file, for messages.
    pub file: String,
    /// Times (seconds, the tracker's clock), non-decreasing.
    pub t: Vec<f64>,
    /// Measured points (metres).
    pub p: Vec<Vector3<f64>>,
    /// The file line of each sample.
    pub lines: Vec<usize>,
    /// Header columns not read.
    pub ignored_columns: Vec<String>,
}

const TIME_S: [&str; 7] = [
    "time",
    "t",
    "timestamp",
    "stamp",
    "time_s",
    "seconds",
    "secs",
];
const TIME_NS: [&str; 2] = ["header.stamp", "%time"];
const POINT: [&str; 7] = [
    "{}",
    "pos_{}",
    "position.{}",
    "point.{}",
    "pose.position.{}",
    "p.{}",
    "p{}",
];

/// A header name as compared: lower case, no blanks, no `[unit]`/`(unit)`, no `field.`.
fn normalised(h: &str) -> (String, Option<String>) {
    let mut name = String::new();
    let mut unit = String::new();
    let mut depth = 0;
    for c in h.chars() {
        match c {
            '[' | '(' => depth += 1,
            ']' | ')' => depth -= 1,
            c if c.is_whitespace() => {}
            c if depth > 0 => unit.push(c.to_ascii_lowercase()),
            c => name.push(c.to_ascii_lowercase()),
        }
    }
    let name = name
        .strip_prefix("field.")
        .map(str::to_string)
        .unwrap_or(name);
    for suffix in ["_mm", "_m"] {
        if let Some(n) = name.strip_suffix(suffix) {
            if POINT
                .iter()
                .any(|p| ["x", "y", "z"].iter().any(|a| p.replace("{}", a) == n))
            {
                return (n.to_string(), Some(suffix[1..].to_string()));
            }
        }
    }
    (name, (!unit.is_empty()).then_some(unit))
}

impl TrackerSamples {
    /// Reads a tracker CSV file from disk.
    pub fn from_path(
        path: &std::path::Path,
        lengths: LengthUnit,
    ) -> Result<TrackerSamples, ImportError> {
        Ok(Self::parse(Records::from_path(path)?, lengths)?)
    }

    /// Reads a tracker CSV from `reader`; `file` names it in messages.
    pub fn read<R: std::io::Read>(
        reader: R,
        file: &str,
        lengths: LengthUnit,
    ) -> Result<TrackerSamples, ImportError> {
        Ok(Self::parse(Records::read(reader, file)?, lengths)?)
    }

    fn parse(t: Records, lengths: LengthUnit) -> Result<TrackerSamples, DataError> {
        let file = t.file.clone();
        let norm: Vec<(String, Option<String>)> = t.header.iter().map(|h| normalised(h)).collect();
        let find = |names: &[String]| -> Result<Option<usize>, DataError> {
            let hits: Vec<usize> = (0..norm.len())
                .filter(|&i| names.contains(&norm[i].0))
                .collect();
            match hits.as_slice() {
                [] => Ok(None),
                [i] => Ok(Some(*i)),
                [a, b, ..] => Err(DataError::Invalid {
                    file: file.clone(),
                    message: format!(
                        "columns '{}' and '{}' are both read as '{}': keep one",
                        t.header[*a], t.header[*b], names[0]
                    ),
                }),
            }
        };
        let owned = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let (time, ns) = match find(&owned(&TIME_NS[..1]))?.or(find(&owned(&TIME_NS[1..]))?) {
            Some(i) => (i, true),
            None => match find(&owned(&TIME_S))? {
                Some(i) => (i, false),
                None => {
                    return Err(DataError::MissingColumn {
                        file,
                        column: "time".into(),
                        hint: Some(format!(
                            "the tracker file needs a time column in seconds named one of {} \
                             (or %time / field.header.stamp in nanoseconds); the header is: {}",
                            TIME_S.join(", "),
                            t.header.join(",")
                        )),
                    })
                }
            },
        };
        let mut axes = [0usize; 3];
        for (k, a) in ["x", "y", "z"].iter().enumerate() {
            let names: Vec<String> = POINT.iter().map(|p| p.replace("{}", a)).collect();
            axes[k] = find(&names)?.ok_or_else(|| DataError::MissingColumn {
                file: file.clone(),
                column: a.to_string(),
                hint: Some(format!(
                    "the tracker file needs the measured point as columns named x,y,z \
                     (or {}, ...); the header is: {}",
                    names[1..4].join(", "),
                    t.header.join(",")
                )),
            })?;
            if let Some(u) = &norm[axes[k]].1 {
                let says_mm = u == "mm" || u == "millimetres" || u == "millimeters";
                let says_m = u == "m" || u == "metres" || u == "meters";
                if says_mm && lengths == LengthUnit::M {
                    return Err(DataError::Invalid {
                        file: file.clone(),
                        message: format!(
                            "column '{}' states millimetres but metres are expected \
                             (hint: --units mm)",
                            t.header[axes[k]]
                        ),
                    });
                }
                if says_m && lengths == LengthUnit::Mm {
                    return Err(DataError::Invalid {
                        file: file.clone(),
                        message: format!(
                            "column '{}' states metres but --units mm was given",
                            t.header[axes[k]]
                        ),
                    });
                }
            }
        }
        let used = [time, axes[0], axes[1], axes[2]];
        let ignored_columns = (0..t.header.len())
            .filter(|i| !used.contains(i))
            .map(|i| t.header[i].clone())
            .collect();
        let scale = lengths.to_m();
        let mut rows: Vec<(f64, Vector3<f64>, usize)> = Vec::new();
        t.for_each(|line, rec| {
            let tv = if ns {
                let c = cell(rec, time);
                let v = std::str::from_utf8(c)
                    .ok()
                    .and_then(|s| s.parse::<i128>().ok())
                    .filter(|v| v.abs() < 1i128 << 100)
                    .ok_or_else(|| DataError::BadCell {
                        file: file.clone(),
                        line,
                        column: t.header[time].clone(),
                        message: format!(
                            "{} is not an integer number of nanoseconds",
                            crate::show::short_text(&String::from_utf8_lossy(c))
                        ),
                        hint: None,
                    })?;
                super::seconds_from_ns(v)
            } else {
                parse_number(&file, line, &t.header[time], cell(rec, time))?
            };
            let mut p = Vector3::zeros();
            for k in 0..3 {
                let c = axes[k];
                p[k] = parse_number(&file, line, &t.header[c], cell(rec, c))? * scale;
                check_metres(&file, line, &t.header[c], p[k])?;
            }
            rows.push((tv, p, line));
            Ok(())
        })?;
        if rows.is_empty() {
            return Err(DataError::Invalid {
                file,
                message: "no data rows after the header".into(),
            });
        }
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok(TrackerSamples {
            file,
            t: rows.iter().map(|r| r.0).collect(),
            p: rows.iter().map(|r| r.1).collect(),
            lines: rows.iter().map(|r| r.2).collect(),
            ignored_columns,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_spellings_are_accepted() {
        for (text, unit) in [
            ("time,x,y,z\n1.5,0.1,0.2,0.3\n", LengthUnit::M),
            (
                "Time [s], X [mm], Y [mm], Z [mm]\n1.5,100,200,300\n",
                LengthUnit::Mm,
            ),
            (
                "timestamp,pos_x,pos_y,pos_z,quality\n1.5,0.1,0.2,0.3,9\n",
                LengthUnit::M,
            ),
            ("t,x_mm,y_mm,z_mm\n1.5,100,200,300\n", LengthUnit::Mm),
            (
                "%time,field.header.seq,field.header.stamp,field.header.frame_id,field.point.x,\
                 field.point.y,field.point.z\n9,1,1500000000,tracker,0.1,0.2,0.3\n",
                LengthUnit::M,
            ),
        ] {
            let s = TrackerSamples::read(text.as_bytes(), "t.csv", unit).unwrap();
            assert_eq!(s.t, vec![1.5], "{text}");
            assert!(
                (s.p[0] - Vector3::new(0.1, 0.2, 0.3)).norm() < 1e-15,
                "{text}"
            );
        }
    }

    #[test]
    fn bad_headers_and_units_are_refused_with_a_hint() {
        let e = TrackerSamples::read("when,x,y,z\n1,0,0,0\n".as_bytes(), "t.csv", LengthUnit::M)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("t.csv") && e.contains("time") && e.contains("when,x,y,z"),
            "{e}"
        );
        let e = TrackerSamples::read("t,x [mm],y,z\n1,0,0,0\n".as_bytes(), "t.csv", LengthUnit::M)
            .unwrap_err()
            .to_string();
        assert!(e.contains("--units mm"), "{e}");
        let e = TrackerSamples::read("t,x,y,z\n1,640,0,0\n".as_bytes(), "t.csv", LengthUnit::M)
            .unwrap_err()
            .to_string();
        assert!(e.contains("t.csv:2") && e.contains("millimetres"), "{e}");
        let e = TrackerSamples::read("t,x,X,y,z\n1,0,0,0,0\n".as_bytes(), "t.csv", LengthUnit::M)
            .unwrap_err()
            .to_string();
        assert!(e.contains("both read as 'x'"), "{e}");
    }
}
