//! Bad joint-state files: each error names the file, the message or line, and what is
//! wrong, with a hint where the fix is known.

use super::fixtures::{chain_names, data};
use std::collections::BTreeMap;
use urdfcal::data::import::cdr::{encode_joint_state, JointStateMsg};
use urdfcal::data::import::{ImportError, JointStates};
use urdfcal::data::ReadOptions;

const JS: &str = "sensor_msgs/msg/JointState";

/// An MCAP file with `(topic, schema, encoding, payloads)` channels, one message per
/// payload at 0.1 s steps.
fn mcap_file(channels: &[(&str, &str, &str, Vec<Vec<u8>>)]) -> Vec<u8> {
    let mut w = mcap::Writer::new(std::io::Cursor::new(Vec::new())).unwrap();
    for (topic, schema, encoding, payloads) in channels {
        let s = w.add_schema(schema, "ros2msg", b"").unwrap();
        let c = w.add_channel(s, topic, encoding, &BTreeMap::new()).unwrap();
        for (k, p) in payloads.iter().enumerate() {
            let t = 1_000_000_000 + k as u64 * 100_000_000;
            let h = mcap::records::MessageHeader {
                channel_id: c,
                sequence: k as u32,
                log_time: t,
                publish_time: t,
            };
            w.write_to_known_channel(&h, p).unwrap();
        }
    }
    w.finish().unwrap();
    w.into_inner().into_inner()
}

fn joint_state(names: &[&str], k: usize) -> Vec<u8> {
    let m = JointStateMsg {
        sec: 1,
        nanosec: k as u32 * 100_000_000,
        frame_id: String::new(),
        name: names.iter().map(|s| s.to_string()).collect(),
        position: (0..names.len()).map(|i| 0.01 * i as f64).collect(),
        velocity: vec![],
        effort: vec![],
    };
    encode_joint_state(&m)
}

fn read(bytes: &[u8], topic: Option<&str>) -> Result<JointStates, ImportError> {
    JointStates::read_mcap(
        bytes,
        "bad.mcap",
        &chain_names(),
        &ReadOptions::default(),
        topic,
    )
}

fn arm(k: usize) -> Vec<u8> {
    joint_state(&chain_names(), k)
}

#[test]
fn a_malformed_cdr_message_is_named() {
    let mut bad = arm(3);
    bad.truncate(bad.len() - 20);
    let bytes = mcap_file(&[(
        "/joint_states",
        JS,
        "cdr",
        vec![arm(0), arm(1), arm(2), bad],
    )]);
    let e = read(&bytes, None).unwrap_err().to_string();
    assert!(
        e.starts_with("bad.mcap: message 4 of /joint_states (log time 1.3 s)"),
        "{e}"
    );
    assert!(
        e.contains("not a CDR sensor_msgs/msg/JointState") && e.contains("position"),
        "{e}"
    );
}

#[test]
fn a_message_with_only_some_chain_joints_is_named() {
    let part = joint_state(&["left_s0", "left_s1", "head_pan"], 1);
    let bytes = mcap_file(&[("/joint_states", JS, "cdr", vec![arm(0), part])]);
    let e = read(&bytes, None).unwrap_err().to_string();
    assert!(e.starts_with("bad.mcap: message 2 of /joint_states"), "{e}");
    assert!(
        e.contains("but not left_e0, left_e1") && e.contains("head_pan"),
        "{e}"
    );
    // Fewer positions than names.
    let mut m = JointStateMsg {
        sec: 1,
        nanosec: 0,
        frame_id: String::new(),
        name: chain_names().iter().map(|s| s.to_string()).collect(),
        position: vec![0.0; 3],
        velocity: vec![],
        effort: vec![],
    };
    let short = encode_joint_state(&m);
    let e = read(&mcap_file(&[("/js", JS, "cdr", vec![short])]), None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("7 names but 3 positions: no position for 'left_e1'"),
        "{e}"
    );
    m.position = vec![f64::NAN; 7];
    let nan = encode_joint_state(&m);
    let e = read(&mcap_file(&[("/js", JS, "cdr", vec![nan])]), None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("the position of 'left_s0' is NaN"), "{e}");
}

#[test]
fn topics_are_chosen_or_listed() {
    let chatter = (
        "/chatter",
        "std_msgs/msg/String",
        "cdr",
        vec![vec![0, 1, 0, 0, 1, 0, 0, 0, 0]],
    );
    let e = read(&mcap_file(std::slice::from_ref(&chatter)), None).unwrap_err();
    let ImportError::Bag { message, hint, .. } = &e else {
        panic!("{e}")
    };
    assert!(
        message.contains("no sensor_msgs/msg/JointState topic")
            && message.contains("/chatter (std_msgs/msg/String)"),
        "{e}"
    );
    assert!(hint.as_deref().unwrap().contains("ros2 bag record"), "{e}");
    let two = mcap_file(&[
        ("/a/joint_states", JS, "cdr", vec![arm(0)]),
        ("/b/joint_states", JS, "cdr", vec![arm(0), arm(1)]),
        chatter,
    ]);
    let e = read(&two, None).unwrap_err();
    let ImportError::Bag { message, hint, .. } = &e else {
        panic!("{e}")
    };
    assert!(message.contains("/a/joint_states, /b/joint_states"), "{e}");
    assert!(hint.as_deref().unwrap().contains("--topic"), "{e}");
    assert_eq!(read(&two, Some("/b/joint_states")).unwrap().len(), 2);
    let e = read(&two, Some("/chatter")).unwrap_err().to_string();
    assert!(e.contains("carries std_msgs/msg/String"), "{e}");
    let e = read(&two, Some("/c")).unwrap_err().to_string();
    assert!(e.contains("no topic '/c'"), "{e}");
    // ROS 1 messages in MCAP.
    let ros1 = mcap_file(&[("/js", JS, "ros1", vec![arm(0)])]);
    assert!(read(&ros1, None)
        .unwrap_err()
        .to_string()
        .contains("not 'cdr'"));
}

#[test]
fn other_joint_names_need_a_joint_map() {
    let names = ["j1", "j2", "j3", "j4", "j5", "j6", "j7", "gripper"];
    let bytes = mcap_file(&[(
        "/js",
        JS,
        "cdr",
        vec![joint_state(&names, 0), joint_state(&names, 1)],
    )]);
    let e = read(&bytes, None).unwrap_err();
    let ImportError::Bag { message, hint, .. } = &e else {
        panic!("{e}")
    };
    assert!(
        message.contains("none of its 2 joint-state messages") && message.contains("j1, j2"),
        "{e}"
    );
    assert!(hint.as_deref().unwrap().contains("--joint-map"), "{e}");
    let map: Vec<String> = chain_names()
        .iter()
        .zip(&names)
        .map(|(a, b)| format!("{a}={b}"))
        .collect();
    let o = ReadOptions {
        joint_map: ReadOptions::parse_joint_map(&map.join(",")).unwrap(),
        ..Default::default()
    };
    let js = JointStates::read_mcap(&bytes, "m.mcap", &chain_names(), &o, None).unwrap();
    assert_eq!(js.joints(1), &[0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06]);
    // A zero stamp somewhere: the log times are used.
    let zero = JointStateMsg {
        sec: 0,
        nanosec: 0,
        frame_id: String::new(),
        name: chain_names().iter().map(|s| s.to_string()).collect(),
        position: vec![0.0; 7],
        velocity: vec![],
        effort: vec![],
    };
    let z = encode_joint_state(&zero);
    let js = read(&mcap_file(&[("/js", JS, "cdr", vec![arm(0), z])]), None).unwrap();
    assert!(js.receive_times);
    assert_eq!(js.t, vec![1.0, 1.1]);
}

#[test]
fn not_mcap_and_sqlite_bags_are_refused() {
    let whole = std::fs::read(data("bag/bag_0.mcap")).unwrap();
    let e = read(&whole[..3000], None).unwrap_err().to_string();
    assert!(e.starts_with("bad.mcap: not a readable MCAP file"), "{e}");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("metadata.yaml"),
        "rosbag2_bagfile_information:\n  storage_identifier: sqlite3\n  relative_file_paths:\n    - b_0.db3\n",
    )
    .unwrap();
    std::fs::write(dir.path().join("b_0.db3"), b"SQLite format 3\0").unwrap();
    for p in [dir.path().to_path_buf(), dir.path().join("b_0.db3")] {
        let e = JointStates::from_path(&p, &chain_names(), &Default::default(), None).unwrap_err();
        let ImportError::Bag { message, hint, .. } = &e else {
            panic!("{e}")
        };
        assert!(message.contains("sqlite3"), "{e}");
        assert!(hint.as_deref().unwrap().contains("ros2 bag convert"), "{e}");
    }
    let empty = tempfile::tempdir().unwrap();
    let e = JointStates::from_path(empty.path(), &chain_names(), &Default::default(), None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("metadata.yaml"), "{e}");
}

#[test]
fn bad_rostopic_csv_cells_and_files_are_named() {
    let names = chain_names();
    let mut head = vec!["%time".to_string(), "field.header.stamp".to_string()];
    head.extend((0..7).map(|k| format!("field.name{k}")));
    head.extend((0..7).map(|k| format!("field.position{k}")));
    let row = |t: u64, pos3: &str| {
        let mut r = vec![t.to_string(), t.to_string()];
        r.extend(names.iter().rev().map(|s| s.to_string()));
        r.extend((0..7).map(|k| {
            if k == 3 {
                pos3.to_string()
            } else {
                "0.5".into()
            }
        }));
        r.join(",")
    };
    let text = format!(
        "{}\n{}\n{}\n{}\n",
        head.join(","),
        row(1_000_000_000, "0.1"),
        row(1_100_000_000, "0.1"),
        row(1_200_000_000, "oops")
    );
    let read = |t: &str| {
        JointStates::read_csv(t.as_bytes().to_vec(), "js.csv", &names, &Default::default())
    };
    let e = read(&text).unwrap_err().to_string();
    assert!(
        e.starts_with("js.csv:4: column 'field.position3': 'oops' is not a number"),
        "{e}"
    );
    // Reversed names: position 3 is joint left_e1.
    let good = read(&text.replace("oops", "0.2")).unwrap();
    assert_eq!(good.joints(2)[3], 0.2);
    assert_eq!(good.t, vec![1.0, 1.1, 1.2]);
    let e = read(
        &text
            .replace("oops", "0.2")
            .replace("1200000000,1200000000", "1.2,1.2"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("js.csv:4: column '%time'") && e.contains("nanoseconds"),
        "{e}"
    );
    let e = read("left_s0,x,y,z\n0,0,0,0\n").unwrap_err().to_string();
    assert!(
        e.contains("missing column '%time'") && e.contains("rostopic echo -p"),
        "{e}"
    );
    let e = read("%time,field.name0\n1,left_s0\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing column 'field.position0'"), "{e}");
}
