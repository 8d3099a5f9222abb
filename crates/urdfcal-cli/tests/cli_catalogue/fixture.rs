//! The catalogue's files: a simulated data set of the paper's Baxter arm (nominal.urdf,
//! identify.csv, validate.csv, sweeps.csv, truth.json, r.json: a `calibrate` report)
//! and hand-made bad inputs derived from it.

use super::helpers::urdfcal;

const JOINTS: &str = "left_s0,left_s1,left_e0,left_e1,left_w0,left_w1,left_w2";

/// `text` with cell `col` of data row `row` (1 = the first after the header) replaced.
fn replace_cell(text: &str, row: usize, col: usize, value: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut cells: Vec<String> = lines[row].split(',').map(str::to_string).collect();
    cells[col] = value.to_string();
    lines[row] = cells.join(",");
    lines.join("\n") + "\n"
}

/// `text` (a poses file) with a column `name` of `value` appended.
fn add_column(text: &str, name: &str, value: &str) -> String {
    let mut out = String::new();
    for (i, l) in text.lines().enumerate() {
        out.push_str(l);
        out.push(',');
        out.push_str(if i == 0 { name } else { value });
        out.push('\n');
    }
    out
}

/// A small URDF: `a -> b -> c -> d` with two revolute joints and a fixed one between,
/// and `extra` spliced in before `</robot>`.
fn small_urdf(fixed_extra: &str, j1_limit: bool, head: &str) -> String {
    let limit = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;
    format!(
        r#"<?xml version="1.0"?>
<robot name="m" xmlns:xacro="http://www.ros.org/wiki/xacro">
  {head}
  <link name="a"/><link name="b"/><link name="c"/><link name="d"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>{}</joint>
  <joint name="f" type="fixed"><parent link="b"/><child link="c"/><origin xyz="0 0 0.1"/>{fixed_extra}</joint>
  <joint name="j2" type="revolute"><parent link="c"/><child link="d"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>{limit}</joint>
</robot>
"#,
        if j1_limit { limit } else { "" }
    )
}

/// Builds the fixture folder; `big` adds the large files (a 1 MB cell, 20,000 ignored
/// columns).
pub fn build(big: bool) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    urdfcal()
        .current_dir(d)
        .args(["simulate", "--out", "."])
        .args(["--n-identify", "30", "--n-validate", "10"])
        .assert()
        .success();
    urdfcal()
        .current_dir(d)
        .arg("calibrate")
        .args(super::R.split_whitespace())
        .args(["--poses", "identify.csv", "--method", "lm"])
        .args(["--report", "r.json", "--out", "first.urdf"])
        .assert()
        .success();
    std::fs::remove_file(d.join("first.urdf")).unwrap();
    std::fs::remove_file(d.join("actual.urdf")).unwrap();
    let read = |n: &str| std::fs::read_to_string(d.join(n)).unwrap();
    let write = |n: &str, t: &str| std::fs::write(d.join(n), t).unwrap();
    let identify = read("identify.csv");

    // Poses: 150 copies of one pose (rank 3); sigma 0; a joint value of 1e308; a long
    // cell; a header only.
    let mut lines = identify.lines();
    let header = lines.next().unwrap();
    let first = lines.next().unwrap();
    let mut same = format!("{header}\n");
    for _ in 0..150 {
        same.push_str(first);
        same.push('\n');
    }
    write("same.csv", &same);
    let strip_sigma = |t: &str| -> String {
        // simulate writes sigma as the 11th column (index 10) when the noise is not 0.
        t.lines()
            .map(|l| {
                let mut c: Vec<&str> = l.split(',').collect();
                c.remove(10);
                c.join(",")
            })
            .collect::<Vec<_>>()
            .join("\n")
            + "\n"
    };
    assert!(header.split(',').nth(10) == Some("sigma"), "{header}");
    // sigma 0 on noise-free data (a second simulation, without noise: it writes no
    // sigma column), and sigma 0 claimed for noisy data (a wrong σ).
    urdfcal()
        .current_dir(d)
        .args(["simulate", "--out", "nf", "--noise-mm", "0"])
        .args(["--n-identify", "30", "--n-validate", "10"])
        .assert()
        .success();
    let nf_identify = read("nf/identify.csv");
    let nf_validate = read("nf/validate.csv");
    std::fs::remove_dir_all(d.join("nf")).unwrap();
    write("sig0.csv", &add_column(&nf_identify, "sigma", "0"));
    write("vsig0.csv", &add_column(&nf_validate, "sigma", "0"));
    write(
        "sig0noisy.csv",
        &add_column(&strip_sigma(&identify), "sigma", "0"),
    );
    write("bigq.csv", &replace_cell(&identify, 3, 1, "1e308"));
    // A measured x in millimetres (row 2) and a joint value in degrees (row 3).
    write("xmm.csv", &replace_cell(&identify, 2, 7, "812.5"));
    write("qdeg.csv", &replace_cell(&identify, 3, 1, "75.0"));
    write("negsig.csv", &replace_cell(&identify, 2, 10, "-0.001"));
    let sweeps = read("sweeps.csv");
    write("bigsweep.csv", &replace_cell(&sweeps, 2, 1, "12345.6"));
    write(
        "joints.csv",
        &format!("{JOINTS}\n0,0,0,0,0,0,0\n0.1,0.2,0.3,0.4,0.5,0.6,0.7\n"),
    );
    write("bigjoints.csv", &format!("{JOINTS}\n0,0,0,0,0,0,1e5\n"));
    write("nan.csv", &format!("{JOINTS}\n0,0,NaN,0,0,0,0\n"));
    write(
        "dupcol.csv",
        &format!("{JOINTS},left_e0\n0,0,0,0,0,0,0,0\n"),
    );
    write("nocol.csv", "left_s0,left_s1\n0,0\n");
    if big {
        write(
            "longcell.csv",
            &format!("{JOINTS}\n0,0,0,{},0,0,0\n", "a".repeat(1_000_000)),
        );
        let extra: Vec<String> = (0..20_000).map(|k| format!("extra_column_{k}")).collect();
        let zeros = vec!["0"; 20_000].join(",");
        write(
            "manycols.csv",
            &format!("{JOINTS},{}\n0,0,0,0,0,0,0,{zeros}\n", extra.join(",")),
        );
    }

    // URDFs.
    let nominal = read("nominal.urdf");
    let far = nominal.replacen("xyz=\"0.069", "xyz=\"1e15", 1);
    assert_ne!(far, nominal, "an origin to move");
    write("far.urdf", &far);
    write(
        "macros.urdf",
        r#"<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="m">
  <xacro:macro name="arm" params="prefix"><link name="${prefix}base"/></xacro:macro>
</robot>
"#,
    );
    write(
        "xacro.urdf",
        &small_urdf(
            r#"<mimic joint="j1"/>"#,
            false,
            r#"<xacro:property name="l" value="0.3"/>"#,
        ),
    );
    write("plain.urdf", &small_urdf("", true, ""));
    let plain = small_urdf("", true, "");
    write("broken.urdf", &plain[..plain.len() / 2]);
    write(
        "zeroaxis.urdf",
        &plain.replacen("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 0\"/>", 1),
    );
    write(
        "dupjoint.urdf",
        &plain.replacen("name=\"j2\"", "name=\"j1\"", 1),
    );
    write(
        "floating.urdf",
        &small_urdf("", true, "")
            .replace(
                "<link name=\"a\"/>",
                "<link name=\"world\"/><link name=\"a\"/>",
            )
            .replace(
                "  <joint name=\"j1\"",
                "  <joint name=\"fl\" type=\"floating\"><parent link=\"world\"/><child link=\"a\"/></joint>\n  <joint name=\"j1\"",
            ),
    );

    // Corrections and reports.
    write(
        "c_far.json",
        r#"{"origins": {"left_s1": {"xyz": [1e308, 0, 0]}}}"#,
    );
    write(
        "c_rpy.json",
        r#"{"origins": {"left_s1": {"rpy": [0, 1e300, 0]}}}"#,
    );
    write(
        "c_four.json",
        r#"{"origins": {"left_s1": {"xyz": [0.07, 0, 0.27, 4]}}}"#,
    );
    write(
        "c_trunc.json",
        r#"{"origins": {"left_s1": {"xyz": [0.07, 0, "#,
    );
    write(
        "c_dup.json",
        r#"{"origins": {"left_s1": {"xyz": [0.07, 0, 0.27]}, "left_s1": {"xyz": [1, 0, 0]}}}"#,
    );
    write(
        "c_bom.json",
        "\u{feff}{\"origins\": {\"left_s1\": {\"xyz\": [0.07, 0, 0.27]}}}",
    );
    let report = read("r.json");
    write("r_trunc.json", &report[..report.len() / 2]);
    write("r_bom.json", &format!("\u{feff}{report}"));
    let dup = report.replacen("{", "{\n  \"method\": \"kf\",", 1);
    write("r_dup.json", &dup);
    targets(d);
    dir
}

/// Several targets per pose and 6-D poses (issue 10): simulated files and bad ones.
fn targets(d: &std::path::Path) {
    let read = |n: &str| std::fs::read_to_string(d.join(n)).unwrap();
    let write = |n: &str, t: &str| std::fs::write(d.join(n), t).unwrap();
    for (dir, extra) in [
        (
            "tg",
            &[
                "--targets",
                "A=0.003,0.004,0.162,B=0.05,0,0.15",
                "--missing-every",
                "3",
            ][..],
        ),
        ("six", &["--orientations", "1"][..]),
    ] {
        urdfcal()
            .current_dir(d)
            .args([
                "simulate",
                "--out",
                dir,
                "--n-identify",
                "30",
                "--n-validate",
                "10",
            ])
            .args(extra)
            .assert()
            .success();
    }
    write("tgt_identify.csv", &read("tg/identify.csv"));
    write("tgt_validate.csv", &read("tg/validate.csv"));
    write("six_identify.csv", &read("six/identify.csv"));
    write("six_validate.csv", &read("six/validate.csv"));
    let tg = read("tg/identify.csv");
    let lines: Vec<&str> = tg.lines().collect();
    let header = lines[0];
    let ncol = header.split(',').count();
    // Rows 2 and 3 are one pose (two targets; pose 0 lacks a target): change a joint
    // value of row 3 by 1e-7 (inconsistent), or give it row 2's target (twice at one
    // pose); row 4 is another pose.
    let cells = |i: usize| -> Vec<String> { lines[i].split(',').map(str::to_string).collect() };
    let (r1, mut r2) = (cells(2), cells(3));
    assert_eq!(r1[..7], r2[..7], "rows 2 and 3 are one pose");
    let v: f64 = r2[3].parse().unwrap();
    r2[3] = format!("{:?}", v + 1e-7);
    write(
        "tgt_near.csv",
        &format!("{header}\n{}\n{}\n", lines[2], r2.join(",")),
    );
    let mut r2 = cells(3);
    r2[ncol - 2] = r1[ncol - 2].clone();
    write(
        "tgt_twice.csv",
        &format!("{header}\n{}\n{}\n", lines[2], r2.join(",")),
    );
    // A pose column with different joint values under one label.
    let mut r3 = cells(4);
    r3[ncol - 1] = r1[ncol - 1].clone();
    write(
        "tgt_pose.csv",
        &format!("{header}\n{}\n{}\n", lines[2], r3.join(",")),
    );
    let six = read("six/identify.csv");
    let l6: Vec<&str> = six.lines().collect();
    let h6 = l6[0];
    let n6 = h6.split(',').count();
    let mut q = l6[1].split(',').map(str::to_string).collect::<Vec<_>>();
    q[n6 - 2] = "0.5".into(); // qw: the norm is no longer 1
    write("q_bad.csv", &format!("{h6}\n{}\n{}\n", q.join(","), l6[2]));
    let mut q = l6[2].split(',').map(str::to_string).collect::<Vec<_>>();
    q[n6 - 1] = "2".into(); // sigma_rot of 2 rad
    write(
        "srot_big.csv",
        &format!("{h6}\n{}\n{}\n", l6[1], q.join(",")),
    );
    // The folders' names are parts of the files' (the cases copy files by name).
    for dir in ["tg", "six"] {
        std::fs::remove_dir_all(d.join(dir)).unwrap();
    }
}
