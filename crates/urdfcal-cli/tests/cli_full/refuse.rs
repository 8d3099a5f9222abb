//! Fits `calibrate` must not call good (exit 3, nothing written without `--force`),
//! input it refuses outright (exit 2), `validate --report` refusing a report of
//! another URDF, and the measurement frame: poses in a tracker frame 2 m and 30° away
//! from the base, where the default fit estimates the base frame and keeps it out of
//! the URDF. Every case checks the exit code, the message, what was (not) written and
//! that the inputs are byte for byte what they were.

use crate::common::*;
use crate::fixture::{col, rows, write_rows, Sim};
use crate::helpers::*;
use nalgebra::{Isometry3, Point3, Vector3};
use predicates::str::contains;
use std::collections::BTreeMap;
use std::path::PathBuf;
use urdfcal::calibrate::fingerprint::fingerprint;

/// The bytes of every file in the simulation folder, to compare after a run.
fn snapshot(sim: &Sim) -> BTreeMap<PathBuf, Vec<u8>> {
    std::fs::read_dir(sim.dir.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .map(|p| (p.clone(), read(&p)))
        .collect()
}

/// `calibrate` with the simulated robot's arguments replaced by `robot` where given,
/// `--out out.urdf --report out.json`; the files present before are unchanged after and
/// no new file appears unless `writes`.
fn refused(sim: &Sim, args: &[&str], code: i32, writes: bool) -> String {
    // An old output stays as it was when nothing is written.
    std::fs::write(sim.path("out.urdf"), "old urdf").unwrap();
    std::fs::write(sim.path("out.json"), "old report").unwrap();
    let before = snapshot(sim);
    let a = urdfcal()
        .arg("calibrate")
        .args(args)
        .arg("--out")
        .arg(sim.path("out.urdf"))
        .arg("--report")
        .arg(sim.path("out.json"))
        .assert()
        .code(code);
    let after = snapshot(sim);
    for (p, bytes) in &before {
        let outputs = [sim.path("out.urdf"), sim.path("out.json")];
        if writes && outputs.contains(p) {
            assert_ne!(&after[p], bytes, "{} not written", p.display());
        } else {
            assert_eq!(&after[p], bytes, "{} changed", p.display());
        }
    }
    assert_eq!(
        after.keys().collect::<Vec<_>>(),
        before.keys().collect::<Vec<_>>(),
        "new files"
    );
    stderr_of(&a)
}

fn poses_args(sim: &Sim, poses: &str) -> Vec<String> {
    let mut v = sim.robot();
    v.extend([
        "--poses".into(),
        sim.s(poses),
        "--validate".into(),
        sim.s("validate.csv"),
    ]);
    v
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

/// `identify.csv` with `f` applied to each joint column's values, as `name`.
fn edited(sim: &Sim, name: &str, columns: &[&str], f: impl Fn(f64) -> f64) -> String {
    let mut r = rows(&sim.path("identify.csv"));
    let cols: Vec<usize> = columns.iter().map(|c| col(&r, c)).collect();
    for row in r.iter_mut().skip(1) {
        for &c in &cols {
            row[c] = format!("{:?}", f(row[c].parse().unwrap()));
        }
    }
    write_rows(&sim.path(name), &r);
    name.to_string()
}

const JOINTS: [&str; 7] = [
    "left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2",
];

fn assert_causes_in_order(err: &str) {
    let order = [
        "wrong chain or tool",
        "degrees",
        "millimetres",
        "wrong σ",
        "another frame",
    ];
    let at: Vec<usize> = order
        .iter()
        .map(|w| {
            err.find(w)
                .unwrap_or_else(|| panic!("'{w}' missing:\n{err}"))
        })
        .collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]), "{err}");
    assert!(err.contains("likely causes"), "{err}");
}

#[test]
fn a_chain_that_ends_or_starts_at_the_wrong_link_is_refused() {
    let sim = Sim::new(&TABLE3);
    for (base, tip, ignored) in [
        ("base", "left_lower_elbow", "left_w0, left_w1, left_w2"),
        ("left_upper_shoulder", "left_wrist", "left_s0"),
    ] {
        let mut args = poses_args(&sim, "identify.csv");
        args.extend(["--base".into(), base.into()]);
        let k = args.iter().position(|a| a == "--tip").unwrap();
        args[k + 1] = tip.into();
        let err = refused(&sim, &strs(&args), 3, false);
        assert!(
            err.contains(&format!("ignoring column(s) {ignored}")),
            "{err}"
        );
        assert!(err.contains("error: the fit (lm) is not usable"), "{err}");
        assert!(err.contains("times the stated σ"), "{err}");
        assert!(err.contains("nothing was written"), "{err}");
        assert_causes_in_order(&err);
    }
}

#[test]
fn joint_angles_in_degrees_are_refused() {
    let sim = Sim::new(&TABLE3);
    let f = edited(&sim, "deg.csv", &JOINTS, f64::to_degrees);
    let args = poses_args(&sim, &f);
    // Exit 3 from the fit's test; a check of the joint values against the URDF limits
    // may refuse them as input first (exit 2): either way the message says degrees.
    urdfcal_code_in(&sim, &strs(&args), &[2, 3], "degrees");
}

/// `calibrate` with `args` exits with one of `codes`, says `word`, writes nothing and
/// leaves every file as it was.
fn urdfcal_code_in(sim: &Sim, args: &[&str], codes: &[i32], word: &str) -> String {
    let before = snapshot(sim);
    let out = urdfcal()
        .arg("calibrate")
        .args(args)
        .arg("--out")
        .arg(sim.path("out.urdf"))
        .output()
        .unwrap();
    assert_eq!(snapshot(sim), before, "files changed");
    assert!(!sim.path("out.urdf").exists());
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    let code = out.status.code().unwrap();
    assert!(codes.contains(&code), "exit {code}: {err}");
    assert!(err.contains(word), "{err}");
    err
}

#[test]
fn positions_in_millimetres_are_refused() {
    let sim = Sim::new(&TABLE3);
    let mut r = rows(&sim.path("identify.csv"));
    let cols: Vec<usize> = ["x", "y", "z"].iter().map(|c| col(&r, c)).collect();
    for row in r.iter_mut().skip(1) {
        for &c in &cols {
            row[c] = format!("{:?}", row[c].parse::<f64>().unwrap() * 1e3);
        }
    }
    write_rows(&sim.path("mm.csv"), &r);
    let args = poses_args(&sim, "mm.csv");
    let err = refused(&sim, &strs(&args), 2, false);
    assert!(err.contains("millimetres"), "{err}");
    assert!(err.contains("hint: divide by 1000"), "{err}");
}

#[test]
fn a_chain_without_a_movable_joint_is_refused() {
    let sim = Sim::new(&TABLE3);
    let mut args = poses_args(&sim, "identify.csv");
    args.extend(["--base".into(), "left_wrist".into()]);
    let k = args.iter().position(|a| a == "--tip").unwrap();
    args[k + 1] = "left_hand_link".into();
    let err = refused(&sim, &strs(&args), 2, false);
    assert!(
        err.contains("the chain left_wrist -> left_hand_link has no movable joint"),
        "{err}"
    );
    assert!(err.contains("hint: choose --base and --tip"), "{err}");
}

#[test]
fn a_position_only_method_on_wrong_orientations_names_lm() {
    let sim = Sim::new(&TABLE1);
    for m in ["kf", "lsq"] {
        let mut args = poses_args(&sim, "identify.csv");
        args.extend(["--method".into(), m.into()]);
        let err = refused(&sim, &strs(&args), 3, false);
        assert!(
            err.contains(&format!("error: the fit ({m}) is not usable")),
            "{err}"
        );
        let first = err
            .lines()
            .find(|l| l.trim_start().starts_with("1. "))
            .unwrap_or_else(|| panic!("{err}"));
        assert!(first.contains("orientations are probably wrong"), "{first}");
        assert!(first.contains("--method lm"), "{first}");
        assert_causes_in_order(&err);
    }
    // The same data with the default method are usable.
    calibrate(&sim, "identify.csv", Some("validate.csv"), &[], "lm");
}

#[test]
fn an_understated_sigma_is_refused_and_force_writes_anyway() {
    let sim = Sim::new(&TABLE3);
    // Measured with σ = 1 mm, stated 0.1 mm: the residuals are ~10 σ.
    let mut r = rows(&sim.path("identify.csv"));
    let c = col(&r, "sigma");
    for row in r.iter_mut().skip(1) {
        row[c] = "0.0001".into();
    }
    write_rows(&sim.path("sigma.csv"), &r);
    let args = poses_args(&sim, "sigma.csv");
    let err = refused(&sim, &strs(&args), 3, false);
    assert!(err.contains("wrong σ"), "{err}");
    // --force: both files written, still exit 3, and said so.
    let mut forced = args.clone();
    forced.push("--force".into());
    let err = refused(&sim, &strs(&forced), 3, true);
    assert!(err.contains("--force: wrote"), "{err}");
    assert!(err.contains("exit code 3"), "{err}");
    let rep: serde_json::Value = serde_json::from_str(&text(&sim.path("out.json"))).unwrap();
    assert_eq!(rep["usability"]["usable"], false);
    assert_eq!(rep["usability"]["forced"], true);
    let s = rep["usability"]["residual_scale"].as_f64().unwrap();
    assert!(s > 5.0 && s < 15.0, "{s}");
    // The report's fingerprints name the files.
    let fp = &rep["fingerprint"];
    assert_eq!(
        fp["calibrated_urdf"],
        fingerprint(&read(&sim.path("out.urdf")))
    );
    assert_eq!(
        fp["nominal_urdf"],
        fingerprint(&read(&sim.path("nominal.urdf")))
    );
    assert_ne!(fp["calibrated_urdf"], fp["nominal_urdf"]);
    assert_eq!(rep["urdf_file"], sim.s("nominal.urdf"));
    assert_eq!(rep["out_file"], sim.s("out.urdf"));
}

#[test]
fn validate_refuses_a_report_of_another_urdf_or_chain_unless_forced() {
    let sim = Sim::new(&TABLE3);
    let (rep, _) = calibrate(&sim, "identify.csv", Some("validate.csv"), &[], "cal");
    for k in ["nominal_urdf", "chain", "tool", "calibrated_urdf"] {
        let f = rep["fingerprint"][k].as_str().unwrap();
        assert!(f.starts_with("fnv1a64:") && f.len() == 24, "{k}: {f}");
    }
    let validate = |urdf: &str, extra: &[&str]| {
        urdfcal()
            .arg("validate")
            .arg("--urdf")
            .arg(sim.path(urdf))
            .args(["--tip", "left_wrist", "--report"])
            .arg(sim.path("cal.json"))
            .arg("--poses")
            .arg(sim.path("validate.csv"))
            .args(extra)
            .assert()
    };
    // The calibrated URDF and the nominal one are the report's.
    validate("cal.urdf", &[]).success();
    validate("nominal.urdf", &[]).success();
    // Another URDF (the simulated truth) is not, even with the same chain.
    let before = snapshot(&sim);
    validate("actual.urdf", &[])
        .code(2)
        .stderr(contains(
            "is neither the URDF the report was made for nor the one it wrote",
        ))
        .stderr(contains("hint: "))
        .stderr(contains("--force"));
    validate("actual.urdf", &["--force"])
        .success()
        .stderr(contains("--force: used anyway"));
    // A report of another chain (its joints differ): the stored chain fingerprint.
    let mut other = rep.clone();
    other["fingerprint"]["chain"] = "fnv1a64:0000000000000000".into();
    std::fs::write(sim.path("other.json"), other.to_string()).unwrap();
    urdfcal()
        .arg("validate")
        .arg("--urdf")
        .arg(sim.path("cal.urdf"))
        .args(["--tip", "left_wrist", "--report"])
        .arg(sim.path("other.json"))
        .arg("--poses")
        .arg(sim.path("validate.csv"))
        .assert()
        .code(2)
        .stderr(contains("other joints"));
    std::fs::remove_file(sim.path("other.json")).unwrap();
    // An old report without fingerprints is still read, with a note.
    let mut old = rep.clone();
    for k in [
        "fingerprint",
        "usability",
        "frame_check",
        "urdf_file",
        "out_file",
    ] {
        old.as_object_mut().unwrap().remove(k);
    }
    std::fs::write(sim.path("old.json"), old.to_string()).unwrap();
    urdfcal()
        .arg("validate")
        .arg("--urdf")
        .arg(sim.path("actual.urdf"))
        .args(["--tip", "left_wrist", "--report"])
        .arg(sim.path("old.json"))
        .arg("--poses")
        .arg(sim.path("validate.csv"))
        .assert()
        .success()
        .stderr(contains("carries no fingerprints"));
    std::fs::remove_file(sim.path("old.json")).unwrap();
    assert_eq!(snapshot(&sim), before);
}

/// The tracker 2 m from the base, turned 30° about a tilted axis.
fn tracker() -> Isometry3<f64> {
    Isometry3::new(
        Vector3::new(1.2, -1.5, 0.4).normalize() * 2.0,
        Vector3::new(0.3, 0.2, 1.0).normalize() * 30f64.to_radians(),
    )
}

/// `src` with its measured and true points moved into the tracker frame.
fn to_tracker(sim: &Sim, src: &str, dst: &str) {
    let t = tracker();
    let mut r = rows(&sim.path(src));
    for names in [["x", "y", "z"], ["x_true", "y_true", "z_true"]] {
        let c = names.map(|n| col(&r, n));
        for row in r.iter_mut().skip(1) {
            let p: Vec<f64> = c.iter().map(|&k| row[k].parse().unwrap()).collect();
            let q = t * Point3::new(p[0], p[1], p[2]);
            for (k, &ci) in c.iter().enumerate() {
                row[ci] = format!("{:?}", q[k]);
            }
        }
    }
    write_rows(&sim.path(dst), &r);
}

fn tracker_fit(noise_mm: &str) -> (Sim, serde_json::Value, String) {
    let mut args = TABLE1.to_vec();
    args.extend(["--noise-mm", noise_mm, "--tracker-noise-mm", "0"]);
    let sim = Sim::new(&args);
    to_tracker(&sim, "identify.csv", "id_tracker.csv");
    to_tracker(&sim, "validate.csv", "val_tracker.csv");
    let before = snapshot(&sim);
    let a = urdfcal()
        .arg("calibrate")
        .args(sim.robot())
        .arg("--poses")
        .arg(sim.path("id_tracker.csv"))
        .arg("--validate")
        .arg(sim.path("val_tracker.csv"))
        .arg("--out")
        .arg(sim.path("t.urdf"))
        .arg("--report")
        .arg(sim.path("t.json"))
        .assert()
        .success();
    let err = stderr_of(&a);
    for (p, b) in before {
        assert_eq!(read(&p), b, "{} changed", p.display());
    }
    let rep = serde_json::from_str(&text(&sim.path("t.json"))).unwrap();
    (sim, rep, err)
}

fn check_tracker_frame(sim: &Sim, rep: &serde_json::Value, err: &str, tol_m: f64) {
    assert!(
        err.contains("another frame than the base link 'base'"),
        "{err}"
    );
    assert!(err.contains("estimating the base frame too"), "{err}");
    assert_eq!(rep["method"], "lm");
    assert_eq!(rep["frame_check"]["another_frame"], true);
    let est = estimated(rep);
    for n in [
        "base.x", "base.y", "base.z", "base.rx", "base.ry", "base.rz",
    ] {
        assert!(est.contains(&n.to_string()), "{n}: {est:?}");
    }
    assert!(!est.iter().any(|n| n.starts_with("left_s0.")), "{est:?}");
    // The base estimate is the tracker frame (plus what it absorbs of s0's frame
    // error, a few mm and mrad of Table 1).
    let bf = &rep["base_frame"];
    let xyz = f64s(&bf["xyz"]);
    let rv = f64s(&bf["rotation_vector"]);
    let got = Isometry3::new(
        Vector3::new(xyz[0], xyz[1], xyz[2]),
        Vector3::new(rv[0], rv[1], rv[2]),
    );
    let t = tracker();
    assert!((got.translation.vector - t.translation.vector).norm() < 0.02);
    assert!((got.rotation.inverse() * t.rotation).angle() < 0.02);
    // The URDF does not absorb the tracker frame: s0's origin is the nominal one.
    let (nominal, out) = (text(&sim.path("nominal.urdf")), text(&sim.path("t.urdf")));
    assert_eq!(
        urdf_origin(&nominal, "left_s0"),
        urdf_origin(&out, "left_s0")
    );
    let s1 = (
        urdf_origin(&nominal, "left_s1").0,
        urdf_origin(&out, "left_s1").0,
    );
    assert!(max_abs_diff(&s1.0, &s1.1) < 0.02, "{s1:?}");
    // The geometry: predictions against the truth (in the tracker frame).
    // (Noise-free: the largest error; noisy: the mean.)
    let stat = if tol_m < 1e-6 { "max_m" } else { "mean_m" };
    let e = after(rep, "identify", "vs_truth", stat);
    eprintln!("identify vs truth {stat} {e:e}");
    assert!(e < tol_m, "identify vs truth {stat} {e}");
    let e = after(rep, "validate", "vs_truth", "mean_m");
    eprintln!("validate vs truth mean {e:e}");
    assert!(e < tol_m, "validate vs truth mean {e}");
    // validate --report with the written URDF applies the base frame.
    let a = urdfcal()
        .arg("validate")
        .arg("--urdf")
        .arg(sim.path("t.urdf"))
        .args(["--tip", "left_wrist", "--json", "--report"])
        .arg(sim.path("t.json"))
        .arg("--poses")
        .arg(sim.path("val_tracker.csv"))
        .assert()
        .success();
    let v = json_of(&a);
    let m = v["vs_truth"]["mean_m"].as_f64().unwrap();
    // The URDF's numbers carry 9 decimals.
    assert!(m < tol_m.max(1e-8), "{m}");
}

#[test]
fn a_tracker_frame_2m_and_30_degrees_away_goes_into_the_base_estimate_noise_free() {
    let (sim, rep, err) = tracker_fit("0");
    check_tracker_frame(&sim, &rep, &err, 1e-9);
}

#[test]
fn a_tracker_frame_2m_and_30_degrees_away_goes_into_the_base_estimate_noisy() {
    let (sim, rep, err) = tracker_fit("1");
    check_tracker_frame(&sim, &rep, &err, 1e-3);
    let s = rep["usability"]["residual_scale"].as_f64().unwrap();
    assert!((s - 1.0).abs() < 0.2, "{s}");
    let m = after(&rep, "validate", "vs_measured", "mean_m");
    eprintln!("residual scale {s}, validate vs measured mean {m:e}");
    assert!(m < 1.8e-3, "{m}");
}

#[test]
fn a_tracker_frame_without_the_base_group_is_named() {
    let sim = Sim::new(&TABLE3);
    to_tracker(&sim, "identify.csv", "id_tracker.csv");
    let run = |extra: &[&str]| {
        let mut args = sim.robot();
        args.extend(["--poses".into(), sim.s("id_tracker.csv")]);
        args.extend(extra.iter().map(|s| s.to_string()));
        args
    };
    // --params without base: the fit absorbs the frame into the URDF, with a warning.
    let args = run(&["--params", "positions,orientations,tool"]);
    let err = refused(&sim, &strs(&args), 0, true);
    assert!(err.contains("warning: the measurements look like they are in another frame"));
    assert!(err.contains("hint: add base to --params"), "{err}");
    // A position-only method cannot follow it: refused, the frame named first.
    let args = run(&["--method", "kf"]);
    let err = refused(&sim, &strs(&args), 3, false);
    assert!(err.contains("hint: use --method lm"), "{err}");
    let first = err
        .lines()
        .find(|l| l.trim_start().starts_with("1. "))
        .unwrap();
    assert!(first.contains("orientations are probably wrong"), "{first}");
    let second = err
        .lines()
        .find(|l| l.trim_start().starts_with("2. "))
        .unwrap();
    assert!(second.contains("another frame"), "{second}");
    assert!(
        second.contains("registration of the nominal model removes"),
        "{second}"
    );
}
