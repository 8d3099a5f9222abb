//! The catalogue's cases of `urdfcal import`, and their files: the committed recordings
//! (`crates/urdfcal/tests/data/import`) and bad variants of them.

use super::{case, Case};
use std::path::Path;

/// The fixture folder of the import cases.
pub fn build() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../urdfcal/tests");
    for name in [
        "bag/bag_0.mcap",
        "tracker.csv",
        "tracker_mm.csv",
        "joint_states.csv",
    ] {
        let from = src.join("data/import").join(name);
        let to = d.join(Path::new(name).file_name().unwrap());
        std::fs::copy(&from, &to).unwrap();
    }
    let tracker = std::fs::read_to_string(d.join("tracker.csv")).unwrap();
    std::fs::write(
        d.join("tracker_when.csv"),
        tracker.replacen("time,", "when,", 1),
    )
    .unwrap();
    let bag = std::fs::read(d.join("bag_0.mcap")).unwrap();
    std::fs::write(d.join("trunc.mcap"), &bag[..bag.len() / 2]).unwrap();
    // The uncompressed MCAP of the fuzz corpus with the NUL of the first message's
    // first "left_s0" replaced: message 1 is malformed.
    let mut small = std::fs::read(src.join("fuzz_corpus/import/small.mcap")).unwrap();
    let at = small
        .windows(8)
        .position(|w| w == b"left_s0\0")
        .expect("a joint name in the corpus MCAP");
    small[at + 7] = 1;
    std::fs::write(d.join("badcdr.mcap"), small).unwrap();
    std::fs::write(d.join("old.db3"), b"SQLite format 3\0").unwrap();
    std::fs::write(
        d.join("poses.csv"),
        "left_s0,left_s1,left_e0,left_e1,left_w0,left_w1,left_w2,x,y,z\n0,0,0,0,0,0,0,1,0,0\n",
    )
    .unwrap();
    dir
}

pub fn import() -> Vec<Case> {
    let base = "import --joint-states bag_0.mcap --tracker tracker.csv --out p.csv";
    let c = |name, extra: &str, code, words: &[&'static str]| {
        case(name, &format!("{base} {extra}"), code, words)
    };
    vec![
        c(
            "the bag and the tracker",
            "",
            0,
            &[
                "wrote p.csv: 23 poses from 24 stationary windows",
                "window 6",
                "no pose",
            ],
        ),
        case(
            "a rostopic CSV",
            "import --joint-states joint_states.csv --tracker tracker.csv --out p.csv",
            0,
            &["4 poses from 4 stationary windows"],
        ),
        c("--dwell 0", "--dwell 0", 2, &["--dwell must be positive"]),
        c(
            "--max-joint-speed -1",
            "--max-joint-speed -1",
            2,
            &["--max-joint-speed must be positive"],
        ),
        c(
            "--max-joint-speed 1e308",
            "--max-joint-speed 1e308",
            2,
            &["--max-joint-speed", "1e308", "at most 10 rad/s"],
        ),
        c(
            "--time-offset inf",
            "--time-offset inf",
            2,
            &["--time-offset must be a finite number"],
        ),
        c(
            "--units cm",
            "--units cm",
            2,
            &["--units 'cm'", "expected 'm' or 'mm'"],
        ),
        c(
            "--dwell longer than every stop",
            "--dwell 100",
            2,
            &["no stationary window", "hint: lower --dwell"],
        ),
        c(
            "--joint-map to no chain joint",
            "--joint-map nosuch=j1",
            2,
            &["--joint-map 'nosuch=j1'", "no joint 'nosuch'"],
        ),
        c(
            "--topic that is not there",
            "--topic /nope",
            2,
            &[
                "bag_0.mcap: no topic '/nope'",
                "/robot/joint_states (sensor_msgs/msg/JointState)",
                "hint: choose the joint-state topic with --topic",
            ],
        ),
        case(
            "--out over --tracker",
            "import --joint-states bag_0.mcap --tracker tracker.csv --out tracker.csv",
            2,
            &["--out", "--tracker", "same file"],
        ),
        case(
            "a tracker without a time column",
            "import --joint-states bag_0.mcap --tracker tracker_when.csv --out p.csv",
            2,
            &[
                "tracker_when.csv: missing column 'time'",
                "hint:",
                "when,x,y,z",
            ],
        ),
        case(
            "a tracker in millimetres without --units mm",
            "import --joint-states bag_0.mcap --tracker tracker_mm.csv --out p.csv",
            2,
            &[
                "tracker_mm.csv",
                "'X [mm]' states millimetres",
                "--units mm",
            ],
        ),
        case(
            "a tracker on its own clock",
            "import --joint-states bag_0.mcap --tracker tracker_mm.csv --units mm --out p.csv",
            2,
            &[
                "nothing to import: none of the 597 samples",
                "--time-offset",
                "1766361590.463",
            ],
        ),
        case(
            "a poses file as joint states",
            "import --joint-states poses.csv --tracker tracker.csv --out p.csv",
            2,
            &["poses.csv: missing column '%time'", "rostopic echo -p"],
        ),
        case(
            "a truncated MCAP file",
            "import --joint-states trunc.mcap --tracker tracker.csv --out p.csv",
            2,
            &["trunc.mcap: not a readable MCAP file", "ros2 bag reindex"],
        ),
        case(
            "a malformed CDR message",
            "import --joint-states badcdr.mcap --tracker tracker.csv --out p.csv",
            2,
            &[
                "badcdr.mcap: message 1 of /robot/joint_states",
                "lacks its terminating NUL",
            ],
        ),
        case(
            "a sqlite bag",
            "import --joint-states old.db3 --tracker tracker.csv --out p.csv",
            2,
            &["old.db3: a sqlite3 (.db3) bag", "ros2 bag convert"],
        ),
        case(
            "a missing tracker file",
            "import --joint-states bag_0.mcap --tracker nofile.csv --out p.csv",
            2,
            &["nofile.csv"],
        ),
    ]
}
