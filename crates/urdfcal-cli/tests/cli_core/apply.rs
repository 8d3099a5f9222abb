//! `urdfcal apply`: minimal text edits, byte-identical no-ops, in-place with backup.

use super::helpers::*;
use predicates::prelude::*;
use predicates::str::contains;
use std::path::Path;

fn run_apply(urdf: Option<&Path>, corrections: &Path, out: &Path) -> assert_cmd::assert::Assert {
    let mut c = urdfcal();
    c.arg("apply");
    if let Some(u) = urdf {
        c.arg("--urdf").arg(u);
    }
    c.arg("--corrections")
        .arg(corrections)
        .arg("--out")
        .arg(out)
        .assert()
}

/// Line numbers (0-based) where two texts differ; panics if the line counts differ.
fn differing_lines(a: &str, b: &str) -> Vec<usize> {
    let (la, lb): (Vec<&str>, Vec<&str>) = (a.lines().collect(), b.lines().collect());
    assert_eq!(la.len(), lb.len(), "same number of lines");
    (0..la.len()).filter(|&i| la[i] != lb[i]).collect()
}

#[test]
fn apply_baxter_changes_only_the_edited_origins() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let src = copy_into(d, &baxter_urdf(), "baxter.urdf");
    let original = text(&src);
    let c = d.join("c.json");
    std::fs::write(
        &c,
        r#"{"origins": {
            "left_e1": {"xyz": [0.0691, 0.001, 0.2624]},
            "left_w0": {"rpy": [1.5, 0.01, 1.57]},
            "right_s0": {"xyz": [0.0557, -0.0001, 0.011], "rpy": [0.001, -0.002, 0.003]}
        }}"#,
    )
    .unwrap();
    let out = d.join("out.urdf");
    run_apply(Some(&src), &c, &out)
        .success()
        .stderr(contains("3 joint origin(s)"));
    assert_eq!(text(&src), original, "input untouched");
    assert_eq!(
        files_in(d),
        ["baxter.urdf", "c.json", "out.urdf"],
        "no temp files left"
    );

    let new = text(&out);
    let lines: Vec<&str> = original.lines().collect();
    let new_lines: Vec<&str> = new.lines().collect();
    let mut expected: Vec<usize> = ["left_e1", "left_w0", "right_s0"]
        .iter()
        .map(|j| origin_line(&lines, j).unwrap())
        .collect();
    expected.sort_unstable();
    assert_eq!(differing_lines(&original, &new), expected);

    let (xyz0, rpy0) = urdf_origin(&original, "left_e1");
    let (xyz, rpy) = urdf_origin(&new, "left_e1");
    assert_eq!((xyz, rpy), ([0.0691, 0.001, 0.2624], rpy0));
    assert_ne!(xyz, xyz0);
    let (xyz0, _) = urdf_origin(&original, "left_w0");
    assert_eq!(urdf_origin(&new, "left_w0"), (xyz0, [1.5, 0.01, 1.57]));
    // Unchanged attribute keeps its original token.
    let i = origin_line(&lines, "left_w0").unwrap();
    let xyz_token = |l: &str| l[l.find("xyz=").unwrap()..].to_string();
    assert_eq!(xyz_token(new_lines[i]), xyz_token(lines[i]));
    assert_eq!(
        urdf_origin(&new, "right_s0"),
        ([0.0557, -0.0001, 0.011], [0.001, -0.002, 0.003])
    );

    // Read back through the CLI: the corrected origin is what the model now uses.
    let a = urdfcal()
        .args(["info", "--json", "--tip", "left_hand_link", "--urdf"])
        .arg(&out)
        .assert()
        .success();
    let v = json_of(&a);
    let e1 = v["joints"]
        .as_array()
        .unwrap()
        .iter()
        .find(|j| j["name"] == "left_e1")
        .unwrap();
    assert_eq!(f64s(&e1["xyz"]), [0.0691, 0.001, 0.2624]);
}

#[test]
fn apply_empty_corrections_is_byte_identical() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let baxter = copy_into(d, &baxter_urdf(), "baxter.urdf");
    let robot = copy_into(d, &data("test_robot.urdf"), "robot.urdf");
    for (k, body) in ["{}", r#"{"origins": {}}"#].iter().enumerate() {
        let c = d.join(format!("c{k}.json"));
        std::fs::write(&c, body).unwrap();
        for src in [&baxter, &robot] {
            let out = d.join(format!("out{k}.urdf"));
            run_apply(Some(src), &c, &out).success();
            assert_eq!(read(&out), read(src), "{body} on {}", src.display());
        }
        // The embedded Baxter is robots/baxter.urdf.
        let out = d.join(format!("embedded{k}.urdf"));
        run_apply(None, &c, &out).success();
        assert_eq!(read(&out), read(&baxter_urdf()));
    }
    // Corrections equal to the current values change nothing either.
    let c = d.join("same.json");
    std::fs::write(
        &c,
        r#"{"origins": {"j1": {"xyz": [0.02, -0.015, 0.21], "rpy": [0.3, 0.2, -0.4]}}}"#,
    )
    .unwrap();
    let out = d.join("same.urdf");
    run_apply(Some(&robot), &c, &out).success();
    assert_eq!(read(&out), read(&robot));
}

#[test]
fn apply_test_robot() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let src = copy_into(d, &data("test_robot.urdf"), "robot.urdf");
    let original = text(&src);
    let lines: Vec<&str> = original.lines().collect();

    // Joints with an origin: only their origin lines change.
    let c = d.join("c.json");
    std::fs::write(
        &c,
        r#"{"origins": {"j5": {"rpy": [0.41, -1.5, -0.69]}, "f2b": {"xyz": [0.3, 0.02, -0.05]}}}"#,
    )
    .unwrap();
    let out = d.join("out.urdf");
    run_apply(Some(&src), &c, &out).success();
    let new = text(&out);
    let mut expected = vec![
        origin_line(&lines, "j5").unwrap(),
        origin_line(&lines, "f2b").unwrap(),
    ];
    expected.sort_unstable();
    assert_eq!(differing_lines(&original, &new), expected);
    assert_eq!(
        urdf_origin(&new, "j5"),
        ([0.015, 0.0, 0.16], [0.41, -1.5, -0.69])
    );
    // f2b had xyz only; its new xyz is written and no rpy appears (still zero).
    let i = origin_line(&lines, "f2b").unwrap();
    let new_lines: Vec<&str> = new.lines().collect();
    assert_eq!(attr(new_lines[i], "xyz"), Some(vec![0.3, 0.02, -0.05]));
    assert_eq!(attr(new_lines[i], "rpy"), None);

    // j2 has no <origin>: one is inserted, and the model reads it back.
    let c2 = d.join("c2.json");
    std::fs::write(
        &c2,
        r#"{"origins": {"j2": {"xyz": [0.001, 0.002, 0.003]}}}"#,
    )
    .unwrap();
    let out2 = d.join("out2.urdf");
    run_apply(Some(&src), &c2, &out2).success();
    let new2 = text(&out2);
    assert_eq!(new2.lines().count(), original.lines().count() + 1);
    assert_eq!(urdf_origin(&new2, "j2").0, [0.001, 0.002, 0.003]);
    let a = urdfcal()
        .args(["info", "--json", "--tip", "tool_link", "--urdf"])
        .arg(&out2)
        .assert()
        .success();
    let v = json_of(&a);
    assert_eq!(f64s(&v["joints"][1]["xyz"]), [0.001, 0.002, 0.003]);
    assert_eq!(f64s(&v["joints"][1]["rpy"]), [0.0; 3]);
}

#[test]
fn apply_bad_corrections() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let src = copy_into(d, &baxter_urdf(), "baxter.urdf");
    let out = d.join("out.urdf");
    let write = |name: &str, body: &str| {
        let p = d.join(name);
        std::fs::write(&p, body).unwrap();
        p
    };

    // Unknown joint: named, with the closest name.
    let c = write(
        "unknown.json",
        r#"{"origins": {"left_e9": {"xyz": [0, 0, 0]}}}"#,
    );
    run_apply(Some(&src), &c, &out)
        .code(2)
        .stderr(contains("no joint named 'left_e9'").and(contains("left_e0")));

    // Malformed JSON: line:col, and a hint with the expected shape.
    let c = write(
        "bad.json",
        "{\"origins\": {\n  \"left_e1\": {\"xyz\": [0, 0,]}}}",
    );
    let a = run_apply(Some(&src), &c, &out).code(2);
    let err = stderr_of(&a);
    assert!(err.contains("bad.json:2:"), "{err}");
    assert!(!err.contains("at line 2"), "position said once: {err}");
    assert!(err.contains("hint: expected {\"origins\""), "{err}");

    // Well-formed JSON of the wrong shape.
    for (name, body, what) in [
        ("key.json", "{\"origin\": {}}", "unknown field"),
        (
            "len.json",
            "{\"origins\": {\"left_e1\": {\"xyz\": [0, 1]}}}",
            "1:",
        ),
        (
            "kind.json",
            "{\"origins\": {\"left_e1\": {\"rpy\": \"0 0 0\"}}}",
            "1:",
        ),
        (
            "inner.json",
            "{\"origins\": {\"left_e1\": {\"xzy\": [0, 0, 0]}}}",
            "xzy",
        ),
    ] {
        let c = write(name, body);
        let a = run_apply(Some(&src), &c, &out).code(2);
        let err = stderr_of(&a);
        assert!(err.contains(&format!("{name}:1:")), "{name}: {err}");
        assert!(err.contains(what) && err.contains("hint:"), "{name}: {err}");
    }
    // Missing corrections file, missing URDF.
    let good = write("good.json", "{}");
    run_apply(Some(&src), &d.join("none.json"), &out)
        .code(2)
        .stderr(contains("none.json"));
    run_apply(Some(&d.join("none.urdf")), &good, &out)
        .code(2)
        .stderr(contains("none.urdf"));
    assert!(!out.exists(), "no output after a failure");
}

#[test]
fn apply_in_place() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let src = copy_into(d, &baxter_urdf(), "baxter.urdf");
    let original = read(&src);
    let c = d.join("c.json");
    std::fs::write(&c, r#"{"origins": {"left_s1": {"xyz": [0.07, 0, 0.27]}}}"#).unwrap();

    // --out equal to the input without --in-place: refused, input untouched, no .bak.
    let a = run_apply(Some(&src), &c, &src).code(2);
    let err = stderr_of(&a);
    assert!(err.contains("--out and --urdf name the same file"), "{err}");
    assert!(
        err.contains("hint: refusing to overwrite") && err.contains("--in-place"),
        "{err}"
    );
    assert_eq!(read(&src), original);
    assert_eq!(files_in(d), ["baxter.urdf", "c.json"]);

    // The expected result, written elsewhere.
    let elsewhere = d.join("expected.urdf");
    run_apply(Some(&src), &c, &elsewhere).success();

    // With --in-place (the output spelt differently from the input).
    let sub = d.join("sub");
    std::fs::create_dir(&sub).unwrap();
    urdfcal()
        .args(["apply", "--in-place", "--urdf"])
        .arg(&src)
        .arg("--corrections")
        .arg(&c)
        .arg("--out")
        .arg(sub.join("../baxter.urdf"))
        .assert()
        .success();
    assert_eq!(
        read(&d.join("baxter.urdf.bak")),
        original,
        "backup is the original"
    );
    assert_eq!(read(&src), read(&elsewhere), "in place = written elsewhere");
    assert_ne!(read(&src), original);
    assert_eq!(
        files_in(d),
        [
            "baxter.urdf",
            "baxter.urdf.bak",
            "c.json",
            "expected.urdf",
            "sub"
        ]
    );
}
