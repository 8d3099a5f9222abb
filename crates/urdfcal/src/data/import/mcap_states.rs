//! Joint states from MCAP: one file, or a ROS 2 bag folder.
//!
//! The topic read is the one given, else the only topic whose schema is
//! `sensor_msgs/msg/JointState` (several: an error listing them). Its messages must be
//! CDR-encoded ([`super::cdr`]); a malformed one is an error naming its file, its
//! number on the topic (1-based) and its log time. A bag folder's `metadata.yaml` names
//! the storage (`mcap`; `sqlite3` is refused with the `ros2 bag convert` hint) and the
//! files (`relative_file_paths`), read in that order; without that list, every `.mcap`
//! file of the folder in name order. The whole file is read into memory.

use super::cdr::decode_joint_state;
use super::csv_states::missing_joints;
use super::{seconds_from_ns, ImportError, JointStates, Mapped, NameMap, Samples};
use crate::data::mapping::ReadOptions;
use crate::data::DataError;
use std::path::Path;

/// The schema name of the messages read.
pub(crate) const JOINT_STATE_SCHEMA: &str = "sensor_msgs/msg/JointState";

pub(super) fn sqlite_refusal(file: &str) -> ImportError {
    ImportError::Bag {
        file: file.to_string(),
        message: "a sqlite3 (.db3) bag: urdfcal reads MCAP bags".into(),
        hint: Some(
            "convert it: `ros2 bag convert -i BAG -o out.yaml` with out.yaml holding \
             `output_bags: [{uri: BAG_mcap, storage_id: mcap}]`, then import BAG_mcap"
                .into(),
        ),
    }
}

/// The messages of `topic` (or the only joint-state topic) of the MCAP `bytes`,
/// appended to `s`.
pub(super) fn read_into(
    s: &mut Samples,
    map: &NameMap,
    bytes: &[u8],
    file: &str,
    topic: Option<&str>,
) -> Result<(), ImportError> {
    let bad = |message: String, hint: Option<&str>| ImportError::Bag {
        file: file.to_string(),
        message,
        hint: hint.map(str::to_string),
    };
    let not_mcap = |e: mcap::McapError| {
        bad(
            format!("not a readable MCAP file: {e}"),
            Some(
                "a truncated recording can be repaired with `ros2 bag reindex`; \
                 or export the joint states with `rostopic echo -p` as CSV",
            ),
        )
    };
    // The mcap crate can panic on a malformed file (0.26: an uncompressed chunk whose
    // record is longer than the chunk underflows a subtraction, found by the fuzzer):
    // such a panic is an error of the file here, not a crash.
    let read = std::panic::catch_unwind(|| scan(bytes, topic));
    let (channels, messages) = match read {
        Ok(r) => r.map_err(not_mcap)?,
        Err(_) => {
            return Err(bad(
                "not a readable MCAP file: a malformed record (the MCAP reader failed on it)"
                    .into(),
                Some("a damaged recording can be repaired with `ros2 bag reindex`"),
            ))
        }
    };
    let listed = || {
        if channels.is_empty() {
            "it has no messages".to_string()
        } else {
            let l: Vec<String> = channels
                .iter()
                .map(|(t, s, _)| format!("{t} ({})", if s.is_empty() { "no schema" } else { s }))
                .collect();
            format!("its topics: {}", l.join(", "))
        }
    };
    let chosen = match topic {
        Some(t) => {
            let Some((_, schema, _)) = channels.iter().find(|(c, _, _)| c == t) else {
                return Err(bad(
                    format!("no topic '{t}'; {}", listed()),
                    Some("choose the joint-state topic with --topic"),
                ));
            };
            if schema != JOINT_STATE_SCHEMA {
                return Err(bad(
                    format!("topic '{t}' carries {schema}, not {JOINT_STATE_SCHEMA}"),
                    Some("choose the joint-state topic with --topic"),
                ));
            }
            t.to_string()
        }
        None => {
            let js: Vec<&String> = channels
                .iter()
                .filter(|(_, s, _)| s == JOINT_STATE_SCHEMA)
                .map(|(t, _, _)| t)
                .collect();
            match js.as_slice() {
                [t] => t.to_string(),
                [] => {
                    return Err(bad(
                        format!("no {JOINT_STATE_SCHEMA} topic; {}", listed()),
                        Some(
                            "record the joint states: `ros2 bag record /joint_states` (ROS 1: \
                             `rostopic echo -p /robot/joint_states > js.csv`)",
                        ),
                    ))
                }
                several => {
                    let names: Vec<&str> = several.iter().map(|s| s.as_str()).collect();
                    return Err(bad(
                        format!("several {JOINT_STATE_SCHEMA} topics: {}", names.join(", ")),
                        Some("choose one with --topic"),
                    ));
                }
            }
        }
    };
    if let Some((_, _, enc)) = channels.iter().find(|(t, _, _)| *t == chosen) {
        if enc != "cdr" {
            return Err(bad(
                format!("topic '{chosen}' is encoded as '{enc}', not 'cdr' (ROS 2)"),
                Some("export ROS 1 joint states with `rostopic echo -p` as CSV"),
            ));
        }
    }
    s.topic = Some(chosen.clone());
    for (k, (_, log_time, data)) in messages.iter().filter(|m| m.0 == chosen).enumerate() {
        s.messages += 1;
        let location = || {
            format!(
                "{file}: message {} of {chosen} (log time {} s)",
                k + 1,
                super::fmt_seconds(seconds_from_ns(*log_time as i128))
            )
        };
        let m = decode_joint_state(data).map_err(|message| ImportError::Message {
            file: file.to_string(),
            location: location(),
            message: format!("not a CDR {JOINT_STATE_SCHEMA}: {message}"),
            hint: None,
        })?;
        let names: Vec<&str> = m.name.iter().map(String::as_str).collect();
        let position = |i: usize| {
            m.position
                .get(i)
                .copied()
                .filter(|v| v.is_finite())
                .ok_or_else(|| ImportError::Message {
                    file: file.to_string(),
                    location: location(),
                    message: match m.position.get(i) {
                        Some(v) => format!("the position of '{}' is {v}", names[i]),
                        None => format!(
                            "{} names but {} positions: no position for '{}'",
                            names.len(),
                            m.position.len(),
                            names[i]
                        ),
                    },
                    hint: None,
                })
        };
        match map.map(&names, position, &mut s.q)? {
            Mapped::All => {}
            Mapped::None => {
                s.skipped += 1;
                s.saw(&names);
                continue;
            }
            Mapped::Missing(missing) => {
                return Err(missing_joints(location(), file, &missing, &names))
            }
        }
        s.any_zero_stamp |= m.stamp_is_zero();
        s.stamp.push(m.stamp());
        s.receive.push(seconds_from_ns(*log_time as i128));
    }
    Ok(())
}

/// `(topic, schema name, message encoding)` of every channel, and `(topic, log time,
/// data)` of the messages of the joint-state channels (or of `topic`).
type Scanned = (Vec<(String, String, String)>, Vec<(String, u64, Vec<u8>)>);

fn scan(bytes: &[u8], topic: Option<&str>) -> Result<Scanned, mcap::McapError> {
    let mut channels: Vec<(String, String, String)> = Vec::new();
    let mut messages: Vec<(String, u64, Vec<u8>)> = Vec::new();
    for m in mcap::MessageStream::new(bytes)? {
        let m = m?;
        let ch = &m.channel;
        let schema = ch.schema.as_ref().map_or(String::new(), |s| s.name.clone());
        if !channels.iter().any(|(t, _, _)| *t == ch.topic) {
            channels.push((
                ch.topic.clone(),
                schema.clone(),
                ch.message_encoding.clone(),
            ));
        }
        let wanted = match topic {
            Some(t) => ch.topic == t,
            None => schema == JOINT_STATE_SCHEMA,
        };
        if wanted {
            messages.push((ch.topic.clone(), m.log_time, m.data.into_owned()));
        }
    }
    Ok((channels, messages))
}

/// Reads a ROS 2 bag folder (see the module docs).
pub(super) fn read_bag_folder(
    dir: &Path,
    joint_names: &[&str],
    opts: &ReadOptions,
    topic: Option<&str>,
) -> Result<JointStates, ImportError> {
    let folder = dir.display().to_string();
    let meta_path = dir.join("metadata.yaml");
    let meta = std::fs::read_to_string(&meta_path).map_err(|e| ImportError::Bag {
        file: folder.clone(),
        message: format!("cannot read its metadata.yaml: {e}"),
        hint: Some(
            "a ROS 2 bag folder holds metadata.yaml and the .mcap files; or give one .mcap file"
                .into(),
        ),
    })?;
    let (storage, listed) = parse_metadata(&meta);
    let db3 = listed.iter().any(|f| f.ends_with(".db3"));
    if storage.as_deref() == Some("sqlite3") || db3 {
        return Err(sqlite_refusal(&folder));
    }
    let files: Vec<String> = if listed.is_empty() {
        let mut found: Vec<String> = std::fs::read_dir(dir)
            .map_err(|e| DataError::Io {
                file: folder.clone(),
                message: e.to_string(),
            })?
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".mcap"))
            .collect();
        found.sort();
        found
    } else {
        listed
    };
    if files.is_empty() {
        return Err(ImportError::Bag {
            file: folder,
            message: "no .mcap file in the bag".into(),
            hint: None,
        });
    }
    if let Some(f) = files.iter().find(|f| !f.ends_with(".mcap")) {
        return Err(ImportError::Bag {
            file: folder,
            message: format!("'{f}' is not an .mcap file (a compressed bag?)"),
            hint: Some(
                "decompress or convert the bag to plain MCAP with `ros2 bag convert`".into(),
            ),
        });
    }
    let map = NameMap::new(&folder, joint_names, opts)?;
    let mut s = Samples::new(&folder, joint_names);
    for f in &files {
        let path = dir.join(f);
        let file = path.display().to_string();
        let bytes = std::fs::read(&path).map_err(|e| DataError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        read_into(&mut s, &map, &bytes, &file, topic)?;
    }
    s.finish(&map.sources())
}

/// `storage_identifier` and `relative_file_paths` of a bag's `metadata.yaml` (read
/// line by line: the file as `ros2 bag` writes it).
pub(super) fn parse_metadata(text: &str) -> (Option<String>, Vec<String>) {
    let unquote = |s: &str| s.trim().trim_matches(|c| c == '"' || c == '\'').to_string();
    let mut storage = None;
    let mut files = Vec::new();
    let mut in_list: Option<usize> = None;
    for line in text.lines() {
        let indent = line.len() - line.trim_start().len();
        let l = line.trim();
        if let Some(i) = in_list {
            if let Some(item) = l.strip_prefix("- ") {
                if indent >= i {
                    files.push(unquote(item));
                    continue;
                }
            }
            in_list = None;
        }
        if let Some(v) = l.strip_prefix("storage_identifier:") {
            storage = Some(unquote(v));
        } else if let Some(v) = l.strip_prefix("relative_file_paths:") {
            let v = v.trim();
            if let Some(inner) = v.strip_prefix('[').and_then(|v| v.strip_suffix(']')) {
                files.extend(inner.split(',').map(unquote).filter(|s| !s.is_empty()));
            } else {
                in_list = Some(indent);
            }
        }
    }
    (storage, files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metadata_lists_storage_and_files() {
        let text = "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n  \
                    relative_file_paths:\n    - bag_0.mcap\n    - bag_1.mcap\n  duration:\n    \
                    nanoseconds: 10\n";
        let (s, f) = parse_metadata(text);
        assert_eq!(s.as_deref(), Some("mcap"));
        assert_eq!(f, ["bag_0.mcap", "bag_1.mcap"]);
        let (s, f) = parse_metadata("storage_identifier: sqlite3\nrelative_file_paths: [a.db3]\n");
        assert_eq!(s.as_deref(), Some("sqlite3"));
        assert_eq!(f, ["a.db3"]);
    }
}
