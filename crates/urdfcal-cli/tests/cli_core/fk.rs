//! `urdfcal fk` against the Pinocchio golden frames, and its errors.

use super::helpers::*;
use predicates::prelude::*;
use predicates::str::contains;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn golden(file: &str) -> Value {
    serde_json::from_str(&text(&data(file))).expect("golden JSON")
}

/// The golden chain `base -> tip` and its joint names.
fn golden_chain<'a>(g: &'a Value, tip: &str) -> (&'a Value, Vec<String>) {
    let chain = g["chains"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["tip"] == tip)
        .unwrap_or_else(|| panic!("no golden chain to {tip}"));
    let names = chain["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j.as_str().unwrap().to_string())
        .collect();
    (chain, names)
}

/// Writes the golden samples' joint vectors as CSV: joint columns in the order
/// `perm` (indices into `names`) with a text column `comment` inserted second, and
/// (full-precision) numbers written with `{:?}` so that they round-trip.
fn write_joints_csv(path: &Path, chain: &Value, names: &[String], perm: &[usize]) {
    let mut header: Vec<String> = perm.iter().map(|&k| names[k].clone()).collect();
    header.insert(1, "comment".into());
    let mut s = header.join(",") + "\n";
    for (i, sample) in chain["samples"].as_array().unwrap().iter().enumerate() {
        let q = f64s(&sample["q"]);
        let mut row: Vec<String> = perm.iter().map(|&k| format!("{:?}", q[k])).collect();
        row.insert(1, format!("sample {i}"));
        s += &(row.join(",") + "\n");
    }
    std::fs::write(path, s).unwrap();
}

/// Rows of an fk output CSV, after checking its header.
fn parse_fk(out: &str) -> Vec<[f64; 7]> {
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("x,y,z,qx,qy,qz,qw"));
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|c| c.parse().expect("number")).collect();
            v.try_into().expect("7 columns")
        })
        .collect()
}

/// Rotation matrix of a Hamilton quaternion (x, y, z, w), row-major.
fn quat_to_matrix(q: &[f64]) -> [[f64; 3]; 3] {
    let (x, y, z, w) = (q[0], q[1], q[2], q[3]);
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - z * w),
            2.0 * (x * z + y * w),
        ],
        [
            2.0 * (x * y + z * w),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - x * w),
        ],
        [
            2.0 * (x * z - y * w),
            2.0 * (y * z + x * w),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// Golden `root_from_link` of `link` in sample `i`: (translation, row-major rotation).
fn golden_frame(chain: &Value, i: usize, link: &str) -> ([f64; 3], [[f64; 3]; 3]) {
    let f = &chain["samples"][i]["frames"][link];
    let t: [f64; 3] = f64s(&f["translation"]).try_into().unwrap();
    let rows = f["rotation"].as_array().unwrap();
    let mut r = [[0.0; 3]; 3];
    for (k, row) in rows.iter().enumerate() {
        r[k] = f64s(row).try_into().unwrap();
    }
    (t, r)
}

/// Worst position and rotation errors of fk rows against the golden frame of `link`
/// with tool point `tool` (position = t + R·tool). Also checks |q| = 1 and w >= 0.
fn compare_fk(rows: &[[f64; 7]], chain: &Value, link: &str, tool: [f64; 3]) -> (f64, f64) {
    let n = chain["samples"].as_array().unwrap().len();
    assert_eq!(rows.len(), n, "one output row per input row");
    let (mut dp, mut dr) = (0.0f64, 0.0f64);
    for (i, row) in rows.iter().enumerate() {
        let (t, r) = golden_frame(chain, i, link);
        let expected: Vec<f64> = (0..3)
            .map(|a| t[a] + (0..3).map(|b| r[a][b] * tool[b]).sum::<f64>())
            .collect();
        dp = dp.max(max_abs_diff(&row[..3], &expected));
        let q = &row[3..];
        let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-14, "row {i}: |q| = {norm}");
        assert!(q[3] >= 0.0, "row {i}: w = {} < 0", q[3]);
        let m = quat_to_matrix(q);
        dr = dr.max(max_abs_diff(&m.concat(), &r.concat()));
    }
    eprintln!("fk to {link}, tool {tool:?} vs Pinocchio: position {dp:.1e} m, rotation {dr:.1e}");
    (dp, dr)
}

fn run_fk(extra: &[&str], joints: &Path) -> (Vec<[f64; 7]>, String) {
    let a = urdfcal()
        .arg("fk")
        .args(extra)
        .arg("--joints")
        .arg(joints)
        .assert()
        .success();
    (parse_fk(&stdout_of(&a)), stderr_of(&a))
}

#[test]
fn fk_matches_pinocchio_baxter_left_hand() {
    let g = golden("golden_fk_baxter.json");
    let (chain, names) = golden_chain(&g, "left_hand_link");
    assert_eq!(names, BAXTER_LEFT);
    let dir = tempfile::tempdir().unwrap();
    let q = dir.path().join("q.csv");
    write_joints_csv(&q, chain, &names, &[4, 2, 6, 0, 5, 1, 3]);

    let (rows, err) = run_fk(&[], &q);
    let (dp, dr) = compare_fk(&rows, chain, "left_hand_link", [0.0; 3]);
    assert!(dp < 1e-12, "position error {dp:e} m");
    assert!(dr < 1e-12, "rotation error {dr:e}");
    // The extra column is reported once.
    assert_eq!(err.matches("ignoring column").count(), 1, "{err}");
    assert!(err.contains("comment"), "{err}");

    // --out writes the same bytes as stdout.
    let out = dir.path().join("out.csv");
    let a = urdfcal()
        .args(["fk", "--joints"])
        .arg(&q)
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    assert!(a.get_output().stdout.is_empty());
    assert_eq!(parse_fk(&text(&out)), rows);
}

#[test]
fn fk_tool_point() {
    let g = golden("golden_fk_baxter.json");
    let (chain, names) = golden_chain(&g, "left_hand_link");
    let dir = tempfile::tempdir().unwrap();
    let q = dir.path().join("q.csv");
    write_joints_csv(&q, chain, &names, &[6, 5, 4, 3, 2, 1, 0]);

    let tool = [0.01, -0.02, 0.15];
    let (rows, _) = run_fk(&["--tool", "0.01,-0.02,0.15"], &q);
    let (dp, dr) = compare_fk(&rows, chain, "left_hand_link", tool);
    assert!(dp < 1e-12, "position error {dp:e} m");
    assert!(dr < 1e-12, "rotation error {dr:e}");
    // The tool point moves the position, not the tip frame's orientation.
    let (plain, _) = run_fk(&[], &q);
    assert!(rows.iter().zip(&plain).all(|(a, b)| a[3..] == b[3..]));
    assert!(rows.iter().zip(&plain).all(|(a, b)| a[..3] != b[..3]));

    // Another tip on the same joints: the wrist with the paper's reflector offset.
    let (rows, _) = run_fk(&["--tip", "left_wrist", "--tool", "0.003,0.004,0.162"], &q);
    let (dp, dr) = compare_fk(&rows, chain, "left_wrist", [0.003, 0.004, 0.162]);
    assert!(dp < 1e-12, "left_wrist position error {dp:e} m");
    assert!(dr < 1e-12, "left_wrist rotation error {dr:e}");
}

#[test]
fn fk_matches_pinocchio_right_arm_and_gripper() {
    let g = golden("golden_fk_baxter.json");
    let dir = tempfile::tempdir().unwrap();
    for tip in ["right_hand_link", "left_gripper"] {
        let (chain, names) = golden_chain(&g, tip);
        let q = dir.path().join(format!("{tip}.csv"));
        write_joints_csv(&q, chain, &names, &[1, 0, 3, 2, 5, 4, 6]);
        let (rows, _) = run_fk(&["--tip", tip], &q);
        let (dp, dr) = compare_fk(&rows, chain, tip, [0.0; 3]);
        assert!(dp < 1e-12 && dr < 1e-12, "{tip}: {dp:e} m, {dr:e}");
    }
}

#[test]
fn fk_matches_pinocchio_test_robot() {
    // Prismatic and continuous joints, tilted unnormalised axes, fixed joints between.
    let g = golden("golden_fk_test_robot.json");
    let (chain, names) = golden_chain(&g, "tool_link");
    let dir = tempfile::tempdir().unwrap();
    let q = dir.path().join("q.csv");
    write_joints_csv(&q, chain, &names, &[5, 3, 1, 0, 2, 4]);
    let urdf = data("test_robot.urdf");
    let u = urdf.to_str().unwrap();
    let (rows, _) = run_fk(&["--urdf", u, "--tip", "tool_link"], &q);
    let (dp, dr) = compare_fk(&rows, chain, "tool_link", [0.0; 3]);
    assert!(dp < 1e-12, "position error {dp:e} m");
    assert!(dr < 1e-12, "rotation error {dr:e}");
    let tool = [-0.02, 0.05, 0.1];
    let (rows, _) = run_fk(
        &[
            "--urdf",
            u,
            "--tip",
            "tool_link",
            "--tool",
            "-0.02,0.05,0.1",
        ],
        &q,
    );
    let (dp, dr) = compare_fk(&rows, chain, "tool_link", tool);
    assert!(dp < 1e-12 && dr < 1e-12, "with tool: {dp:e} m, {dr:e}");
}

/// A small joints file for the error cases: header `header`, then `rows`.
fn joints_file(dir: &Path, name: &str, header: &str, rows: &[&str]) -> PathBuf {
    let p = dir.join(name);
    let mut s = format!("{header}\n");
    for r in rows {
        s += r;
        s.push('\n');
    }
    std::fs::write(&p, s).unwrap();
    p
}

#[test]
fn fk_bad_joint_files() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let header = "left_s0,left_s1,left_e0,left_e1,left_w0,left_w1,left_w2";
    let zeros = "0,0,0,0,0,0,0";

    // A chain joint missing from the header: named, and the hint lists the joints.
    let p = joints_file(
        d,
        "missing.csv",
        "left_s0,left_s1,left_e0,left_e1,left_w0,left_w2",
        &["0,0,0,0,0,0"],
    );
    let a = urdfcal().args(["fk", "--joints"]).arg(&p).assert().code(2);
    let err = stderr_of(&a);
    assert!(err.contains("missing column 'left_w1'"), "{err}");
    assert!(
        err.contains("hint: the header must name every joint"),
        "{err}"
    );
    assert!(a.get_output().stdout.is_empty());

    // NaN cell: line and column named.
    let p = joints_file(d, "nan.csv", header, &[zeros, "0,0.1,NaN,0,0,0,0"]);
    urdfcal()
        .args(["fk", "--joints"])
        .arg(&p)
        .assert()
        .code(2)
        .stderr(contains("nan.csv:3: column 'left_e0'").and(contains("NaN")));
    // Not a number, empty cell, infinity.
    for (cell, what) in [("abc", "not a number"), ("", "empty"), ("inf", "finite")] {
        let row = format!("0,0,0,0,{cell},0,0");
        let p = joints_file(d, "cell.csv", header, &[zeros, zeros, &row]);
        urdfcal()
            .args(["fk", "--joints"])
            .arg(&p)
            .assert()
            .code(2)
            .stderr(contains("cell.csv:4: column 'left_w0'").and(contains(what)));
    }
    // No data rows; a short row.
    let p = joints_file(d, "empty.csv", header, &[]);
    urdfcal()
        .args(["fk", "--joints"])
        .arg(&p)
        .assert()
        .code(2)
        .stderr(contains("empty.csv").and(contains("no data rows")));
    let p = joints_file(d, "short.csv", header, &[zeros, "0,0,0"]);
    urdfcal()
        .args(["fk", "--joints"])
        .arg(&p)
        .assert()
        .code(2)
        .stderr(contains("short.csv:3"));
    // Missing file.
    urdfcal()
        .args(["fk", "--joints"])
        .arg(d.join("nope.csv"))
        .assert()
        .code(2)
        .stderr(contains("nope.csv"));
}

#[test]
fn fk_out_refuses_the_input() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let p = joints_file(
        d,
        "q.csv",
        "left_s0,left_s1,left_e0,left_e1,left_w0,left_w1,left_w2",
        &["0,0,0,0,0,0,0"],
    );
    let before = read(&p);
    let sub = d.join("sub");
    std::fs::create_dir(&sub).unwrap();
    // The same file, spelt directly and through `..`.
    for out in [p.clone(), sub.join("../q.csv")] {
        let a = urdfcal()
            .args(["fk", "--joints"])
            .arg(&p)
            .arg("--out")
            .arg(&out)
            .assert()
            .code(2);
        let err = stderr_of(&a);
        assert!(
            err.contains("--out and --joints name the same file"),
            "{err}"
        );
        assert!(
            err.contains("hint:") && !err.contains("--in-place"),
            "{err}"
        );
        assert_eq!(read(&p), before, "input untouched");
    }
    // An output in a folder that does not exist.
    urdfcal()
        .args(["fk", "--joints"])
        .arg(&p)
        .arg("--out")
        .arg(d.join("no/such/dir/out.csv"))
        .assert()
        .code(2)
        .stderr(contains("cannot write"));
    assert_eq!(files_in(d), ["q.csv", "sub"], "nothing else written");
}

#[cfg(target_os = "linux")]
#[test]
fn fk_stdout_write_failure_is_reported() {
    // /dev/full: every write fails with ENOSPC.
    let dir = tempfile::tempdir().unwrap();
    let p = joints_file(
        dir.path(),
        "q.csv",
        "left_s0,left_s1,left_e0,left_e1,left_w0,left_w1,left_w2",
        &["0,0,0,0,0,0,0"],
    );
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = std::process::Command::new(assert_cmd::cargo::cargo_bin!("urdfcal"))
        .args(["fk", "--joints"])
        .arg(&p)
        .stdout(full)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("standard output: cannot write"), "{err}");
    assert!(!err.contains("bug"), "{err}");
}
