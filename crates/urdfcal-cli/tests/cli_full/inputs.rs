//! Inputs as they come: files with columns `j1..j7`, `x1,y1,z1`, `s`, in degrees and
//! millimetres, a Fanuc-style coupled joint, bad mappings, joint values beyond the URDF
//! limits, a file in degrees read as radians, and sweep groups skipped with a warning.
//! Each mapped file is made here from the simulated SI file, and the results are
//! compared with the SI file's.

use crate::common::*;
use crate::fixture::{col, rows, write_rows, Sim};
use crate::helpers::*;
use serde_json::Value;
use std::path::Path;

const JOINTS: [&str; 7] = [
    "left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2",
];

/// `--joint-map left_s0=j1,...,left_w2=j7` (without the coupled joint, if any).
fn joint_map(skip: Option<&str>) -> String {
    JOINTS
        .iter()
        .enumerate()
        .filter(|(_, j)| Some(**j) != skip)
        .map(|(k, j)| format!("{j}=j{}", k + 1))
        .collect::<Vec<_>>()
        .join(",")
}

/// `src` (SI, simulated) rewritten as a field file: joints `j1..j7` in degrees (with
/// `coupled`, `j3` holds left_e0 − left_s1, as a Fanuc controller reports J3), the
/// positions as `x1,y1,z1`, σ as `s`, truth as `xt,yt,zt`, all in millimetres, columns
/// in another order.
fn field_file(src: &Path, dst: &Path, coupled: bool) {
    let r = rows(src);
    let num = |row: &[String], name: &str| -> f64 { row[col(&r, name)].parse().unwrap() };
    let mut out = vec![vec![
        "x1", "y1", "z1", "s", "j7", "j6", "j5", "j4", "j3", "j2", "j1", "xt", "yt", "zt",
    ]
    .into_iter()
    .map(String::from)
    .collect::<Vec<_>>()];
    for row in &r[1..] {
        let mut cells = Vec::new();
        for c in ["x", "y", "z", "sigma"] {
            cells.push(format!("{:?}", num(row, c) * 1e3));
        }
        for j in JOINTS.iter().rev() {
            let mut v = num(row, j);
            if coupled && *j == "left_e0" {
                v -= num(row, "left_s1");
            }
            cells.push(format!("{:?}", v.to_degrees()));
        }
        for c in ["x_true", "y_true", "z_true"] {
            cells.push(format!("{:?}", num(row, c) * 1e3));
        }
        out.push(cells);
    }
    write_rows(dst, &out);
}

const FIELD_COLUMNS: &str = "x=x1,y=y1,z=z1,sigma=s,x_true=xt,y_true=yt,z_true=zt";

fn estimates(rep: &Value) -> Vec<(String, f64)> {
    rep["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            (
                p["name"].as_str().unwrap().to_string(),
                p["estimate"].as_f64().unwrap(),
            )
        })
        .collect()
}

fn assert_same_estimates(a: &Value, b: &Value) {
    let (ea, eb) = (estimates(a), estimates(b));
    assert_eq!(ea.len(), eb.len());
    let mut worst: f64 = 0.0;
    for ((na, va), (nb, vb)) in ea.iter().zip(&eb) {
        assert_eq!(na, nb);
        worst = worst.max((va - vb).abs());
    }
    println!("largest difference of the estimates: {worst:.3e} (m or rad)");
    assert!(worst < 1e-9, "{worst:e}");
    let (ma, mb) = (
        after(a, "identify", "vs_measured", "mean_m"),
        after(b, "identify", "vs_measured", "mean_m"),
    );
    assert!((ma - mb).abs() < 1e-9, "{ma} vs {mb}");
}

#[test]
fn millimetres_degrees_and_other_names_calibrate_as_the_si_file() {
    let sim = Sim::new(&TABLE3);
    field_file(&sim.path("identify.csv"), &sim.path("field.csv"), false);
    field_file(&sim.path("validate.csv"), &sim.path("field_v.csv"), false);
    let (si, _) = calibrate(
        &sim,
        "identify.csv",
        Some("validate.csv"),
        &["--method", "lm"],
        "si",
    );
    let map = joint_map(None);
    let (field, _) = calibrate(
        &sim,
        "field.csv",
        Some("field_v.csv"),
        &[
            "--method",
            "lm",
            "--columns",
            FIELD_COLUMNS,
            "--joint-map",
            &map,
            "--angles",
            "deg",
            "--units",
            "mm",
        ],
        "field",
    );
    assert_same_estimates(&si, &field);
    // The truth columns were read too (mapped, in millimetres).
    let (a, b) = (
        after(&si, "validate", "vs_truth", "mean_m"),
        after(&field, "validate", "vs_truth", "mean_m"),
    );
    assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    // validate and fk take the same options.
    let v = |poses: &str, extra: &[&str]| {
        json_of(
            &urdfcal()
                .arg("validate")
                .args(sim.robot())
                .arg("--poses")
                .arg(sim.path(poses))
                .args(extra)
                .arg("--json")
                .assert()
                .success(),
        )
    };
    let vs = v("validate.csv", &[]);
    let vf = v(
        "field_v.csv",
        &[
            "--columns",
            FIELD_COLUMNS,
            "--joint-map",
            &map,
            "--angles",
            "deg",
            "--units",
            "mm",
        ],
    );
    let d = (vs["vs_measured"]["mean_m"].as_f64().unwrap()
        - vf["vs_measured"]["mean_m"].as_f64().unwrap())
    .abs();
    assert!(d < 1e-9, "{vs} vs {vf}");
}

/// `fk` of a joints file with extra arguments: the output numbers.
fn fk(sim: &Sim, joints: &str, extra: &[&str]) -> Vec<f64> {
    let a = urdfcal()
        .arg("fk")
        .args(sim.robot())
        .arg("--joints")
        .arg(sim.path(joints))
        .args(extra)
        .assert()
        .success();
    stdout_of(&a)
        .lines()
        .skip(1)
        .flat_map(|l| {
            l.split(',')
                .map(|c| c.parse::<f64>().unwrap())
                .collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn a_fanuc_style_coupling_round_trips() {
    let sim = Sim::new(&TABLE3);
    field_file(&sim.path("identify.csv"), &sim.path("fanuc.csv"), true);
    let map = joint_map(Some("left_e0"));
    let args = [
        "--columns",
        FIELD_COLUMNS,
        "--joint-map",
        &map,
        "--couple",
        "left_e0=j3+j2",
        "--angles",
        "deg",
        "--units",
        "mm",
    ];
    // Forward kinematics of the coupled file equal those of the SI file.
    let (a, b) = (fk(&sim, "identify.csv", &[]), fk(&sim, "fanuc.csv", &args));
    assert_eq!(a.len(), b.len());
    let worst = max_abs_diff(&a, &b);
    assert!(worst < 1e-12, "{worst:e}");
    // Without the coupling the same columns give other positions (the test can fail).
    let plain = joint_map(None);
    let c = fk(
        &sim,
        "fanuc.csv",
        &["--joint-map", &plain, "--angles", "deg"],
    );
    assert!(max_abs_diff(&a, &c) > 1e-3);
    // And calibrate recovers the SI file's estimates.
    let (si, _) = calibrate(&sim, "identify.csv", None, &["--method", "lm"], "si");
    let mut cal_args = vec!["--method", "lm"];
    cal_args.extend(args);
    let (fan, _) = calibrate(&sim, "fanuc.csv", None, &cal_args, "fanuc");
    assert_same_estimates(&si, &fan);
}

#[test]
fn a_bad_mapping_is_a_clear_error() {
    let sim = Sim::new(&["--n-identify", "20", "--n-validate", "5"]);
    field_file(&sim.path("identify.csv"), &sim.path("field.csv"), false);
    let before = read(&sim.path("field.csv"));
    let map = joint_map(None);
    let run = |extra: &[&str]| {
        let mut args = vec!["--poses".to_string(), sim.s("field.csv")];
        args.extend(extra.iter().map(|s| s.to_string()));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let a = calibrate_fails(&sim, &args).code(2);
        stderr_of(&a)
    };
    // A column the file lacks: the file, the flag, the entry and the closest column.
    let bad_col = map.replace("=j7", "=j77");
    let e = run(&["--columns", FIELD_COLUMNS, "--joint-map", &bad_col]);
    assert!(
        e.contains("field.csv: --joint-map 'left_w2=j77': the file has no column 'j77'")
            && e.contains("did you mean 'j7'"),
        "{e}"
    );
    // A joint the URDF lacks.
    let bad_joint = map.replace("left_w2=", "left_w3=");
    let e = run(&["--columns", FIELD_COLUMNS, "--joint-map", &bad_joint]);
    assert!(
        e.contains("--joint-map 'left_w3=j7': the chain has no joint 'left_w3'")
            && e.contains("'left_w2'"),
        "{e}"
    );
    // No joint map at all: the hint proposes one.
    let e = run(&["--columns", FIELD_COLUMNS]);
    assert!(
        e.contains("missing column 'left_s0'") && e.contains("hint:") && e.contains("left_s0=j7"),
        "{e}"
    );
    // A measured column under a wrong name, and the syntax of each flag.
    let e = run(&["--columns", "x=x2,y=y1,z=z1", "--joint-map", &map]);
    assert!(
        e.contains("--columns 'x=x2': the file has no column 'x2'") && e.contains("'x1'"),
        "{e}"
    );
    let e = run(&["--columns", "q=x1"]);
    assert!(
        e.contains("--columns 'q=x1'") && e.contains("hint: e.g. --columns"),
        "{e}"
    );
    let e = run(&["--couple", "left_e0"]);
    assert!(
        e.contains("--couple 'left_e0'") && e.contains("hint: e.g. --couple"),
        "{e}"
    );
    let e = run(&["--angles", "grad"]);
    assert!(e.contains("--angles 'grad'"), "{e}");
    let e = run(&["--units", "cm"]);
    assert!(e.contains("--units 'cm'"), "{e}");
    assert_eq!(read(&sim.path("field.csv")), before);
    assert!(!sim.path("failed.urdf").exists());
}

#[test]
fn joint_values_beyond_the_limits_are_counted_in_a_warning() {
    let sim = Sim::new(&["--n-identify", "20", "--n-validate", "5"]);
    let mut r = rows(&sim.path("identify.csv"));
    let c = col(&r, "left_s0");
    // Baxter's left_s0 limits are ±1.70168 rad: three rows beyond (by 0.2 rad, by 0.02
    // rad and the worst by 0.5 rad), one within the 0.01 rad tolerance.
    for (row, v) in [(2, "1.9"), (5, "-1.72168"), (7, "-2.2"), (9, "1.706")] {
        r[row][c] = v.into();
    }
    write_rows(&sim.path("lim.csv"), &r);
    let a = urdfcal()
        .arg("validate")
        .args(sim.robot())
        .arg("--poses")
        .arg(sim.path("lim.csv"))
        .assert()
        .success();
    let e = stderr_of(&a);
    assert!(
        e.contains("warning: ")
            && e.contains("joint values beyond the URDF limits")
            && e.contains("left_s0 in 3 of 20 rows")
            && e.contains("worst -2.2")
            && e.contains("line 8"),
        "{e}"
    );
    // The SI file itself: no warning.
    let a = urdfcal()
        .arg("validate")
        .args(sim.robot())
        .arg("--poses")
        .arg(sim.path("identify.csv"))
        .assert()
        .success();
    assert!(!stderr_of(&a).contains("beyond the URDF limits"));
}

#[test]
fn a_file_in_degrees_read_as_radians_gets_the_hint() {
    let sim = Sim::new(&["--n-identify", "20", "--n-validate", "5"]);
    field_file(&sim.path("identify.csv"), &sim.path("field.csv"), false);
    let map = joint_map(None);
    let a = calibrate_fails(
        &sim,
        &[
            "--poses",
            &sim.s("field.csv"),
            "--columns",
            FIELD_COLUMNS,
            "--joint-map",
            &map,
            "--units",
            "mm",
        ],
    )
    .code(2);
    let e = stderr_of(&a);
    assert!(
        e.contains("field.csv:")
            && e.contains("more than a revolute joint turns")
            && e.contains("\nhint: angles in degrees? use --angles deg"),
        "{e}"
    );
    assert!(!sim.path("failed.urdf").exists());
}

#[test]
fn sweep_groups_that_cannot_be_used_are_skipped_and_the_rest_used() {
    let sim = Sim::new(&["--n-identify", "40", "--n-validate", "5"]);
    let r = rows(&sim.path("sweeps.csv"));
    // The sweep of left_w2 cut to 3 points (its first, middle and last): the noise
    // cannot be estimated.
    let mut k = 0;
    let cut: Vec<Vec<String>> = r
        .iter()
        .filter(|row| {
            if row[0] != "left_w2" {
                return true;
            }
            k += 1;
            [1, 30, 60].contains(&k)
        })
        .cloned()
        .collect();
    write_rows(&sim.path("cut.csv"), &cut);
    let axes = |extra: &[&str]| {
        urdfcal()
            .args(["axes", "--sweeps"])
            .arg(sim.path("cut.csv"))
            .args(extra)
            .assert()
            .success()
    };
    let a = axes(&[]);
    let (out, err) = (stdout_of(&a), stderr_of(&a));
    assert!(
        err.contains("warning: ")
            && err.contains("the sweep of 'left_w2' (lines 362..364, 3 points) is skipped")
            && err.contains("--axis-sigma-mm")
            && err.contains("the other sweeps are used"),
        "{err}"
    );
    assert!(
        out.contains("left_w1") && !out.contains("left_w2 "),
        "{out}"
    );
    // With the noise stated, the 3-point group is used.
    let a = axes(&["--axis-sigma-mm", "0.01"]);
    assert!(stdout_of(&a).contains("left_w2"), "{}", stdout_of(&a));
    assert!(!stderr_of(&a).contains("skipped"));
    // calibrate: the group is skipped, the rest used, the joint keeps its orientation.
    let (rep, _) = calibrate(
        &sim,
        "identify.csv",
        None,
        &["--method", "axis+kf", "--sweeps", &sim.s("cut.csv")],
        "cut",
    );
    assert_eq!(strings(&rep["unswept"]), vec!["left_w2".to_string()]);
    assert_eq!(rep["sweeps"].as_array().unwrap().len(), 6);
    let skipped = rep["skipped_sweeps"].as_array().unwrap();
    assert_eq!(skipped.len(), 1);
    assert_eq!(skipped[0]["joint"], "left_w2");
    assert_eq!(skipped[0]["n_points"], 3);
    let bad = urdfcal()
        .args(["axes", "--sweeps"])
        .arg(sim.path("cut.csv"))
        .args(["--axis-sigma-mm", "-1"])
        .assert()
        .code(2);
    assert!(stderr_of(&bad).contains("--axis-sigma-mm must be positive"));
}
