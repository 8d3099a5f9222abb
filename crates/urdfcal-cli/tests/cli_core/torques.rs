//! `urdfcal torques` against Pinocchio's generalized gravity
//! (`crates/urdfcal/tests/data/golden_gravity.json`), its flags and its errors.

use super::helpers::*;
use predicates::prelude::*;
use predicates::str::contains;
use serde_json::Value;
use std::path::Path;

fn golden_case(k: usize) -> Value {
    let g: Value = serde_json::from_str(&text(&data("golden_gravity.json"))).unwrap();
    g["cases"][k].clone()
}

fn names(case: &Value) -> Vec<String> {
    case["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j.as_str().unwrap().to_string())
        .collect()
}

/// The case's joint vectors, columns reversed and a text column second.
fn write_joints(path: &Path, case: &Value) {
    let names = names(case);
    let mut header: Vec<String> = names.iter().rev().cloned().collect();
    header.insert(1, "comment".into());
    let mut s = header.join(",") + "\n";
    for (i, sample) in case["samples"].as_array().unwrap().iter().enumerate() {
        let mut row: Vec<String> = f64s(&sample["q"])
            .iter()
            .rev()
            .map(|v| format!("{v:?}"))
            .collect();
        row.insert(1, format!("sample {i}"));
        s += &(row.join(",") + "\n");
    }
    std::fs::write(path, s).unwrap();
}

/// Largest difference of the output CSV from the golden torques, after checking the
/// header (the chain's joints in chain order) and the row count.
fn check_against(out: &str, case: &Value) -> f64 {
    let mut lines = out.lines();
    assert_eq!(lines.next().unwrap(), names(case).join(","));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let samples = case["samples"].as_array().unwrap();
    assert_eq!(rows.len(), samples.len());
    rows.iter()
        .zip(samples)
        .map(|(r, s)| max_abs_diff(r, &f64s(&s["tau"])))
        .fold(0.0, f64::max)
}

#[test]
fn baxter_torques_match_pinocchio_on_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let case = golden_case(0);
    let q = dir.path().join("q.csv");
    write_joints(&q, &case);
    let a = urdfcal()
        .args(["torques", "--joints"])
        .arg(&q)
        .assert()
        .success();
    let d = check_against(&stdout_of(&a), &case);
    assert!(d < 1e-9, "{d:e}");
    // The gripper's finger joints hang on the hand: held at 0, and said so.
    assert!(stderr_of(&a).contains("held at 0: l_gripper_l_finger_joint (prismatic)"));
}

#[test]
fn gravity_and_payload_flags_match_pinocchio() {
    let dir = tempfile::tempdir().unwrap();
    let case = golden_case(4);
    assert_eq!(f64s(&case["gravity"]), [-2.0, 3.0, -8.5]);
    assert_eq!(f64s(&case["payload"]["point"]), [0.03, 0.05, 0.12]);
    let q = dir.path().join("q.csv");
    write_joints(&q, &case);
    let out = dir.path().join("t.csv");
    let a = urdfcal()
        .args(["torques", "--tip", "tool_link", "--gravity", "-2,3,-8.5"])
        .args(["--payload", "0.9@0.03,0.05,0.12", "--urdf"])
        .arg(data("gravity_robot.urdf"))
        .arg("--joints")
        .arg(&q)
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    assert_eq!(stdout_of(&a), "");
    let err = stderr_of(&a);
    assert!(err.contains("count as massless: link2, link2a"), "{err}");
    assert!(
        err.contains("held at 0: side_j (revolute), finger_joint (prismatic)"),
        "{err}"
    );
    assert!(
        err.contains("prismatic joints' columns are forces (N)"),
        "{err}"
    );
    let d = check_against(&text(&out), &case);
    assert!(d < 1e-9, "{d:e}");
    // The same payload given at the tool point.
    let b = urdfcal()
        .args(["torques", "--tip", "tool_link", "--gravity", "-2,3,-8.5"])
        .args(["--payload", "0.9", "--tool", "0.03,0.05,0.12", "--urdf"])
        .arg(data("gravity_robot.urdf"))
        .arg("--joints")
        .arg(&q)
        .assert()
        .success();
    assert!(check_against(&stdout_of(&b), &case) < 1e-9);
    // Without the payload and with another gravity: different torques (the flags act).
    let c = urdfcal()
        .args(["torques", "--tip", "tool_link", "--urdf"])
        .arg(data("gravity_robot.urdf"))
        .arg("--joints")
        .arg(&q)
        .assert()
        .success();
    assert!(check_against(&stdout_of(&c), &case) > 1e-2);
    let plain = golden_case(3);
    assert!(plain["payload"].is_null());
    write_joints(&q, &plain);
    let c = urdfcal()
        .args(["torques", "--tip", "tool_link", "--urdf"])
        .arg(data("gravity_robot.urdf"))
        .arg("--joints")
        .arg(&q)
        .assert()
        .success();
    assert!(check_against(&stdout_of(&c), &plain) < 1e-9);
}

#[test]
fn bad_payload_and_gravity_name_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let q = dir.path().join("q.csv");
    write_joints(&q, &golden_case(0));
    for (flag, value, says) in [
        ("--payload", "2@x", "the point after '@'"),
        ("--payload", "-1", "not a mass in kg"),
        ("--payload", "heavy", "expected KG or KG@X,Y,Z"),
        ("--payload", "1@0,0,nan", "not a finite number"),
        ("--gravity", "0,-9.81", "three numbers"),
    ] {
        urdfcal()
            .args(["torques", flag, value, "--joints"])
            .arg(&q)
            .assert()
            .code(2)
            .stderr(contains(flag).and(contains(says)));
    }
    // The output never replaces the input.
    urdfcal()
        .args(["torques", "--joints"])
        .arg(&q)
        .arg("--out")
        .arg(&q)
        .assert()
        .code(2)
        .stderr(contains("--out"));
}

#[test]
fn links_without_inertial_warn_that_they_are_massless() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("bare.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="bare"><link name="a"/><link name="b"/>
<joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/></joint>
</robot>"#,
    )
    .unwrap();
    let q = dir.path().join("q.csv");
    std::fs::write(&q, "j\n0.5\n").unwrap();
    let a = urdfcal()
        .args(["torques", "--urdf"])
        .arg(&urdf)
        .arg("--joints")
        .arg(&q)
        .assert()
        .success()
        .stderr(contains(
            "1 link(s) carried by the chain's joints have no <inertial> and count as massless: b",
        ))
        .stderr(contains("every torque is 0"));
    assert_eq!(stdout_of(&a), "j\n0.0\n");
    // With a payload the warning about zero torques goes, and the torque is m g l cos.
    let a = urdfcal()
        .args(["torques", "--payload", "2@1,0,0", "--urdf"])
        .arg(&urdf)
        .arg("--joints")
        .arg(&q)
        .assert()
        .success();
    assert!(!stderr_of(&a).contains("every torque is 0"));
    let t: f64 = stdout_of(&a).lines().nth(1).unwrap().parse().unwrap();
    // Axis +y, mass at +x rotated by 0.5 about y: motor holds with −m g cos(0.5).
    assert!((t + 2.0 * 9.81 * f64::cos(0.5)).abs() < 1e-12, "{t}");
}
