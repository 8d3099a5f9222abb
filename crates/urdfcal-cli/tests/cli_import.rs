//! End-to-end tests of `urdfcal import` on the committed recordings
//! (`crates/urdfcal/tests/data/import`, made by `scripts/make_import_fixtures.py`): the
//! poses file it writes is the schedule's, `calibrate --poses` reads it and calibrates,
//! and the notes name the windows without tracker samples and the samples outside.

use assert_cmd::Command;
use predicates::str::contains;
use std::path::{Path, PathBuf};

fn urdfcal() -> Command {
    Command::cargo_bin("urdfcal").unwrap()
}

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../urdfcal/tests/data/import")
        .join(name)
}

/// `urdfcal import --joint-states JOINT_STATES --tracker TRACKER --out OUT` (`tracker`
/// a fixture's name).
fn import(joint_states: &Path, tracker: &str, out: &Path) -> Command {
    let mut c = urdfcal();
    c.arg("import")
        .arg("--joint-states")
        .arg(joint_states)
        .arg("--tracker")
        .arg(data(tracker))
        .arg("--out")
        .arg(out);
    c
}

/// `(joint values, x, y, z, sigma)` of every row of a poses file.
fn poses(p: &Path) -> Vec<(Vec<f64>, [f64; 3], f64)> {
    let text = std::fs::read_to_string(p).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        head,
        [
            "left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2", "x", "y",
            "z", "sigma"
        ]
    );
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
            (v[..7].to_vec(), [v[7], v[8], v[9]], v[10])
        })
        .collect()
}

/// `(pose, joint values, truth)` of the schedule's windows that have tracker samples.
fn schedule() -> Vec<(usize, Vec<f64>, [f64; 3])> {
    let text = std::fs::read_to_string(data("expected.csv")).unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|c| c.parse::<f64>().unwrap())
                .collect::<Vec<_>>()
        })
        .filter(|v| v[3] > 0.0)
        .map(|v| (v[0] as usize, v[4..11].to_vec(), [v[11], v[12], v[13]]))
        .collect()
}

#[test]
fn import_of_the_bag_is_the_schedule_and_calibrates() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("imported.csv");
    import(&data("bag"), "tracker_mm.csv", &out)
        .args(["--units", "mm", "--time-offset", "1766361590"])
        .assert()
        .success()
        .stderr(contains("602 joint-state samples"))
        .stderr(contains("(/robot/joint_states)"))
        .stderr(contains(
            "60 of 662 messages name none of the chain's joints",
        ))
        .stderr(contains(
            "window 6 (+13 to +14.4 s) has 0 tracker sample(s), fewer than 2: no pose",
        ))
        .stderr(contains("5 before the first joint state, 6 after the last"))
        .stderr(contains("23 poses from 24 stationary windows"));
    let got = poses(&out);
    let want = schedule();
    assert_eq!(got.len(), want.len());
    for ((q, p, sigma), (pose, wq, truth)) in got.iter().zip(&want) {
        for (a, b) in q.iter().zip(wq) {
            assert!((a - b).abs() < 1e-12, "pose {pose}");
        }
        for k in 0..3 {
            assert!((p[k] - truth[k]).abs() < 1e-9, "pose {pose}");
        }
        assert!(*sigma < 1e-9);
    }
    // The result calibrates: the recorded robot is the nominal one, so the fit finds it.
    let report = dir.path().join("r.json");
    urdfcal()
        .args(["calibrate", "--method", "lm", "--poses"])
        .arg(&out)
        .arg("--report")
        .arg(&report)
        .arg("--out")
        .arg(dir.path().join("cal.urdf"))
        .assert()
        .success();
    let r: serde_json::Value = serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
    // The nominal model (urdfcal's FK) meets the imported points (numpy's FK of the
    // schedule) to the 1e-7 mm the tracker file is written to.
    let rms = r["frame_check"]["rms_nominal_m"].as_f64().unwrap();
    assert!(rms < 1e-9, "{rms}");
    assert!(r["sigma_posterior_m"].as_f64().unwrap() < 1e-9);
}

#[test]
fn import_of_the_rostopic_csv_gives_the_first_poses() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.csv");
    import(&data("joint_states.csv"), "tracker.csv", &out)
        .assert()
        .success()
        .stderr(contains("4 poses from 4 stationary windows"));
    let got = poses(&out);
    for ((q, _, sigma), (_, wq, _)) in got.iter().zip(&schedule()) {
        for (a, b) in q.iter().zip(wq) {
            assert!((a - b).abs() < 1e-12);
        }
        // 0.05 mm noise over 14 to 19 samples.
        assert!(*sigma > 5e-6 && *sigma < 3e-5, "{sigma}");
    }
}

#[test]
fn import_refusals_name_the_cause() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.csv");
    // No offset: nothing falls in a window.
    import(&data("bag"), "tracker_mm.csv", &out)
        .args(["--units", "mm"])
        .assert()
        .code(2)
        .stderr(contains("nothing to import: none of the 597 samples"))
        .stderr(contains(
            "hint: the tracker's times must be on the joint states' clock: --time-offset",
        ));
    // A dwell longer than every stop.
    import(&data("bag"), "tracker.csv", &out)
        .args(["--dwell", "5"])
        .assert()
        .code(2)
        .stderr(contains("no stationary window: the longest time"))
        .stderr(contains("hint: lower --dwell"));
    // A sqlite bag.
    let bag = dir.path().join("old_bag");
    std::fs::create_dir(&bag).unwrap();
    std::fs::write(bag.join("metadata.yaml"), "storage_identifier: sqlite3\n").unwrap();
    import(&bag, "tracker.csv", &out)
        .assert()
        .code(2)
        .stderr(contains("sqlite3"))
        .stderr(contains("hint: convert it: `ros2 bag convert"));
    assert!(!out.exists());
}
