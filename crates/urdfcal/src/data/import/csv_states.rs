//! Joint states from `rostopic echo -p /robot/joint_states` (ROS 1).
//!
//! Columns: `%time` (receive time, integer nanoseconds), `field.header.stamp` (integer
//! nanoseconds; optional), `field.name0..field.name<N-1>` (the joint names of each
//! message, any order, any other joints) and `field.position0..` (one per name).
//! Velocity, effort and other columns are not read, nor are the positions of joints
//! outside the chain (a gripper's `nan` is fine).

use super::{seconds_from_ns, ImportError, Mapped, NameMap, Samples};
use crate::data::mapping::ReadOptions;
use crate::data::table::{cell, parse_number, Records};
use crate::data::DataError;

/// The file's `name`/`position` column pairs, `%time` and `field.header.stamp`.
struct Columns {
    time: usize,
    stamp: Option<usize>,
    names: Vec<usize>,
    positions: Vec<usize>,
}

fn columns(t: &Records) -> Result<Columns, DataError> {
    // Header names to columns (a header of thousands of columns is looked up often).
    let index: std::collections::HashMap<&str, usize> = t
        .header
        .iter()
        .enumerate()
        .rev()
        .map(|(i, h)| (h.as_str(), i))
        .collect();
    let find = |h: &str| index.get(h).copied();
    let not_rostopic = |column: &str| DataError::MissingColumn {
        file: t.file.clone(),
        column: column.to_string(),
        hint: Some(
            "a joint-states CSV is the output of `rostopic echo -p /robot/joint_states` \
             (columns %time, field.name0.., field.position0..); or give a ROS 2 bag folder \
             or an .mcap file"
                .into(),
        ),
    };
    let time = find("%time").ok_or_else(|| not_rostopic("%time"))?;
    let mut names = Vec::new();
    let mut positions = Vec::new();
    while let Some(n) = find(&format!("field.name{}", names.len())) {
        let k = names.len();
        let p = find(&format!("field.position{k}")).ok_or_else(|| DataError::MissingColumn {
            file: t.file.clone(),
            column: format!("field.position{k}"),
            hint: Some(format!(
                "every field.nameK needs its field.positionK; the file has field.name0 to \
                 field.name{k}"
            )),
        })?;
        names.push(n);
        positions.push(p);
    }
    if names.is_empty() {
        return Err(not_rostopic("field.name0"));
    }
    Ok(Columns {
        time,
        stamp: find("field.header.stamp"),
        names,
        positions,
    })
}

/// An integer number of nanoseconds in cell `col`.
fn nanoseconds(
    t: &Records,
    line: usize,
    col: usize,
    rec: &csv::ByteRecord,
) -> Result<i128, DataError> {
    let c = cell(rec, col);
    std::str::from_utf8(c)
        .ok()
        .and_then(|s| s.parse::<i128>().ok())
        .filter(|v| v.abs() < 1i128 << 100)
        .ok_or_else(|| DataError::BadCell {
            file: t.file.clone(),
            line,
            column: t.header[col].clone(),
            message: format!(
                "{} is not an integer number of nanoseconds",
                crate::show::short_text(&String::from_utf8_lossy(c))
            ),
            hint: Some("rostopic echo -p writes times as integer nanoseconds".into()),
        })
}

pub(super) fn read(
    bytes: Vec<u8>,
    file: &str,
    joint_names: &[&str],
    opts: &ReadOptions,
) -> Result<super::JointStates, ImportError> {
    let t = Records::from_bytes(bytes, file)?;
    let cols = columns(&t)?;
    let map = NameMap::new(file, joint_names, opts)?;
    let mut s = Samples::new(file, joint_names);
    let mut err: Option<ImportError> = None;
    t.for_each(|line, rec| {
        s.messages += 1;
        let names: Vec<&str> = cols
            .names
            .iter()
            .map(|&c| std::str::from_utf8(cell(rec, c)).unwrap_or(""))
            .collect();
        let position = |k: usize| {
            let c = cols.positions[k];
            parse_number(file, line, &t.header[c], cell(rec, c))
        };
        match map.map(&names, position, &mut s.q)? {
            Mapped::All => {}
            Mapped::None => {
                s.skipped += 1;
                s.saw(&names);
                return Ok(());
            }
            Mapped::Missing(m) => {
                err = Some(missing_joints(format!("{file}:{line}"), file, &m, &names));
                return Err(DataError::Invalid {
                    file: file.into(),
                    message: String::new(),
                });
            }
        }
        let receive = nanoseconds(&t, line, cols.time, rec)?;
        s.receive.push(seconds_from_ns(receive));
        match cols.stamp {
            Some(c) => {
                let ns = nanoseconds(&t, line, c, rec)?;
                s.any_zero_stamp |= ns == 0;
                s.stamp.push(seconds_from_ns(ns));
            }
            None => {
                s.any_zero_stamp = true;
                s.stamp.push(0.0);
            }
        }
        Ok(())
    })
    .map_err(|e| err.take().unwrap_or(ImportError::Data(e)))?;
    s.finish(&map.sources())
}

/// A message that names some of the chain's joints but not `missing`.
pub(super) fn missing_joints(
    location: String,
    file: &str,
    missing: &[String],
    names: &[&str],
) -> ImportError {
    ImportError::Message {
        file: file.to_string(),
        location,
        message: format!(
            "the message names some of the chain's joints but not {} (it names {})",
            missing.join(", "),
            names.join(", ")
        ),
        hint: Some(
            "every message must carry every chain joint; map other names with --joint-map \
             urdf_joint=recorded_name"
                .into(),
        ),
    }
}
