//! End-to-end tests of `urdfcal plan`: the targets file is one `fk --joints` reads,
//! the sweep schedule, and bad flags (exit 2, the flag named).

use assert_cmd::Command;
use predicates::str::contains;

fn urdfcal() -> Command {
    Command::cargo_bin("urdfcal").unwrap()
}

#[test]
fn plan_writes_targets_fk_reads() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("targets.csv");
    urdfcal()
        .args(["plan", "--tip", "left_wrist", "--tool", "0.003,0.004,0.162"])
        .args(["--poses", "12", "--candidates", "150", "--seed", "2"])
        .arg("--out")
        .arg(&out)
        .assert()
        .success()
        .stdout(contains("planned"))
        .stdout(contains("condition"))
        .stdout(contains("all candidates"));
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(text.lines().count(), 13, "{text}");
    assert!(text.starts_with("left_s0,left_s1,left_e0,left_e1,left_w0,left_w1,left_w2\n"));
    let fk = urdfcal()
        .args([
            "fk",
            "--tip",
            "left_wrist",
            "--tool",
            "0.003,0.004,0.162",
            "--joints",
        ])
        .arg(&out)
        .assert()
        .success();
    let stdout = String::from_utf8(fk.get_output().stdout.clone()).unwrap();
    assert_eq!(stdout.lines().count(), 13, "{stdout}");
}

#[test]
fn plan_sweeps_schedule() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweeps_plan.csv");
    urdfcal()
        .args(["plan", "--sweeps", "--sweep-points", "10", "--out"])
        .arg(&out)
        .assert()
        .success();
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with("joint,left_s0,"), "{text}");
    assert_eq!(text.lines().count(), 1 + 7 * 10);
}

#[test]
fn plan_bad_flags_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.csv");
    urdfcal()
        .args(["plan", "--poses", "5", "--box", "1,2,3", "--out"])
        .arg(&out)
        .assert()
        .code(2)
        .stderr(contains("--box"));
    urdfcal()
        .args(["plan", "--out"])
        .arg(&out)
        .assert()
        .code(2)
        .stderr(contains("--poses"));
    urdfcal()
        .args(["plan", "--poses", "5", "--limit-margin", "-1", "--out"])
        .arg(&out)
        .assert()
        .code(2)
        .stderr(contains("--limit-margin"));
    assert!(!out.exists());
}
