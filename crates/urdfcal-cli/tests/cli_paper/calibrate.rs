//! `calibrate` outputs (URDF, JSON report), `validate` reproducing them, and `apply`
//! reading a report.

use crate::fixture::Sim;
use crate::helpers::*;
use serde_json::Value;

/// Runs `calibrate` with `method` (and the sweeps when it needs them), writing
/// `<tag>.urdf` and `<tag>.json`; returns the report.
fn calibrate(sim: &Sim, method: &str, tag: &str) -> Value {
    let mut args = sim.robot();
    args.extend(
        [
            "--method",
            method,
            "--poses",
            &sim.s("identify.csv"),
            "--validate",
            &sim.s("validate.csv"),
        ]
        .map(String::from),
    );
    if method.starts_with("axis") {
        args.extend(["--sweeps".to_string(), sim.s("sweeps.csv")]);
    }
    urdfcal()
        .arg("calibrate")
        .args(&args)
        .arg("--out")
        .arg(sim.path(&format!("{tag}.urdf")))
        .arg("--report")
        .arg(sim.path(&format!("{tag}.json")))
        .assert()
        .success();
    serde_json::from_str(&text(&sim.path(&format!("{tag}.json")))).unwrap()
}

const STATS: [&str; 4] = ["mean_m", "max_m", "std_m", "rms_m"];

#[test]
fn validate_reproduces_the_after_numbers() {
    let sim = Sim::new(&[]);
    for (method, tag) in [("lm", "lm"), ("axis+kf", "axis-kf")] {
        let rep = calibrate(&sim, method, tag);
        let a = urdfcal()
            .arg("validate")
            .arg("--urdf")
            .arg(sim.path(&format!("{tag}.urdf")))
            .args(["--tip", "left_wrist", "--json", "--report"])
            .arg(sim.path(&format!("{tag}.json")))
            .arg("--poses")
            .arg(sim.path("validate.csv"))
            .assert()
            .success();
        let v = json_of(&a);
        let after = &rep["validate"]["after"];
        for vs in ["vs_measured", "vs_truth"] {
            assert_eq!(v[vs]["n"], 150);
            assert_eq!(after[vs]["n"], 150);
            for k in STATS {
                let (x, y) = (v[vs][k].as_f64().unwrap(), after[vs][k].as_f64().unwrap());
                // The URDF holds 9 decimals (0.5 nm, 0.5 nrad per number); measured
                // differences up to 1.1e-9 m (the max of lsq's errors).
                assert!(
                    (x - y).abs() < 2e-9,
                    "{method} {vs} {k}: validate {x} vs report {y}"
                );
            }
        }
        // The numbers are the calibrated model's, not the nominal one's.
        let before = rep["validate"]["before"]["vs_measured"]["mean_m"]
            .as_f64()
            .unwrap();
        assert!(before > 5e-3 && after["vs_measured"]["mean_m"].as_f64().unwrap() < 2e-3);
        // The report of another chain (here the tip left_hand_link) is refused.
        let a = urdfcal()
            .arg("validate")
            .arg("--urdf")
            .arg(sim.path(&format!("{tag}.urdf")))
            .args(["--tip", "left_hand_link"])
            .arg("--report")
            .arg(sim.path(&format!("{tag}.json")))
            .arg("--poses")
            .arg(sim.path("validate.csv"))
            .assert()
            .code(2);
        let err = stderr_of(&a);
        assert!(
            err.contains("base -> left_wrist, not base -> left_hand_link")
                && err.contains("hint: pass --base base --tip left_wrist"),
            "{err}"
        );
    }
}

#[test]
fn calibrated_urdf_differs_only_in_origin_lines() {
    let sim = Sim::new(&["--scenario", "paper-table1"]);
    for (method, tag, changed) in [
        ("lm", "lm", 7),
        ("axis+kf", "axis-kf", 7),
        ("axis", "axis", 7),
    ] {
        calibrate(&sim, method, tag);
        let nominal = text(&sim.path("nominal.urdf"));
        let out = text(&sim.path(&format!("{tag}.urdf")));
        let (a, b): (Vec<&str>, Vec<&str>) = (nominal.lines().collect(), out.lines().collect());
        assert_eq!(a.len(), b.len(), "{method}: same number of lines");
        let diff: Vec<usize> = (0..a.len()).filter(|&i| a[i] != b[i]).collect();
        assert_eq!(diff.len(), changed, "{method}: {diff:?}");
        for &i in &diff {
            assert!(
                a[i].trim_start().starts_with("<origin")
                    && b[i].trim_start().starts_with("<origin"),
                "{method}: line {}: {}",
                i + 1,
                b[i]
            );
            // The line belongs to one of the chain's joints.
            let joint = a[..i].iter().rev().find(|l| l.contains("<joint ")).unwrap();
            assert!(
                BAXTER_LEFT
                    .iter()
                    .any(|j| joint.contains(&format!("\"{j}\""))),
                "{joint}"
            );
        }
        assert!(out.ends_with('\n') == nominal.ends_with('\n'));
    }
}

#[test]
fn the_report_has_every_key() {
    let sim = Sim::new(&[]);
    for (method, tag) in [("kf", "kf"), ("lsq", "lsq"), ("axis+kf", "axis-kf")] {
        let rep = calibrate(&sim, method, tag);
        assert_eq!(rep["method"], method);
        let params = rep["parameters"].as_array().unwrap();
        let estimated: Vec<&Value> = params.iter().filter(|p| p["estimated"] == true).collect();
        assert_eq!(estimated.len(), 17, "{method}");
        for p in params {
            for k in ["name", "nominal", "estimate", "std_error"] {
                assert!(p.get(k).is_some(), "{method}: {p}");
            }
        }
        // Statistical filter and least squares: standard errors of the estimated ones.
        assert!(estimated
            .iter()
            .all(|p| p["std_error"].as_f64().unwrap() > 0.0));
        let tool = f64s(&rep["tool"]);
        let tz = params.iter().find(|p| p["name"] == "tool.z").unwrap();
        assert_eq!(tool[2], tz["estimate"].as_f64().unwrap());
        assert!((tool[2] - 0.1586).abs() < 5e-3, "{tool:?}");
        // `origins` maps joint -> {xyz, rpy} (the format `apply` reads).
        let origins = rep["origins"].as_object().unwrap();
        assert!(!origins.is_empty());
        for (j, o) in origins {
            assert!(BAXTER_LEFT.contains(&j.as_str()), "{j}");
            assert_eq!(f64s(&o["xyz"]).len(), 3);
            assert_eq!(f64s(&o["rpy"]).len(), 3);
        }
        for set in ["identify", "validate"] {
            for ba in ["before", "after"] {
                for vs in ["vs_measured", "vs_truth"] {
                    let s = &rep[set][ba][vs];
                    for k in STATS {
                        let x = s[k]
                            .as_f64()
                            .unwrap_or_else(|| panic!("{method} {set}.{ba}.{vs}.{k}"));
                        assert!(x > 0.0 && x < 0.05, "metres: {set}.{ba}.{vs}.{k} = {x}");
                    }
                }
            }
        }
        let h = &rep["kf_history"];
        if method == "lsq" {
            assert!(h.is_null());
        } else {
            assert_eq!(h["parameters"].as_array().unwrap().len(), 17);
            let steps = h["steps"].as_array().unwrap();
            assert_eq!(steps.len(), 151, "start + one step per pose");
            assert!(steps.iter().all(|s| s.as_array().unwrap().len() == 17));
            // The last step is the estimate.
            let names: Vec<&str> = h["parameters"]
                .as_array()
                .unwrap()
                .iter()
                .map(|n| n.as_str().unwrap())
                .collect();
            let last = f64s(&steps[150]);
            for (n, x) in names.iter().zip(&last) {
                let p = params.iter().find(|p| p["name"] == *n).unwrap();
                assert_eq!(p["estimate"].as_f64().unwrap(), *x, "{n}");
            }
            let first = f64s(&steps[0]);
            for (n, x) in names.iter().zip(&first) {
                let p = params.iter().find(|p| p["name"] == *n).unwrap();
                assert_eq!(p["nominal"].as_f64().unwrap(), *x, "{n}");
            }
        }
    }
}

#[test]
fn apply_reproduces_the_calibrated_urdf_from_the_report() {
    let sim = Sim::new(&["--scenario", "paper-table1"]);
    for (method, tag) in [("lm", "lm"), ("axis+kf", "axis-kf")] {
        calibrate(&sim, method, tag);
        let out = sim.path(&format!("{tag}.applied.urdf"));
        urdfcal()
            .arg("apply")
            .arg("--urdf")
            .arg(sim.path("nominal.urdf"))
            .arg("--corrections")
            .arg(sim.path(&format!("{tag}.json")))
            .arg("--out")
            .arg(&out)
            .assert()
            .success();
        assert!(
            read(&out) == read(&sim.path(&format!("{tag}.urdf"))),
            "{method}: byte for byte"
        );
    }
    // A corrections file proper still rejects unknown keys (typos), and a report's
    // `origins` is checked like a corrections file.
    let bad = sim.path("bad.json");
    std::fs::write(&bad, r#"{"origin": {"left_s0": {"xyz": [0, 0, 0]}}}"#).unwrap();
    urdfcal()
        .arg("apply")
        .arg("--corrections")
        .arg(&bad)
        .arg("--out")
        .arg(sim.path("x.urdf"))
        .assert()
        .code(2)
        .stderr(predicates::str::contains("unknown field `origin`"));
    std::fs::write(
        &bad,
        r#"{"method": "lsq", "origins": {"left_s0": {"xyz": [0, 0]}}}"#,
    )
    .unwrap();
    urdfcal()
        .arg("apply")
        .arg("--corrections")
        .arg(&bad)
        .arg("--out")
        .arg(sim.path("x.urdf"))
        .assert()
        .code(2)
        .stderr(predicates::str::contains("key 'origins'"));
}
