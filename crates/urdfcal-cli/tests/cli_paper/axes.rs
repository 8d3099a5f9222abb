//! `urdfcal axes`: the screw-axis fits of a sweeps file.

use crate::fixture::Sim;
use crate::helpers::*;

#[test]
fn regression_planes_warn_for_vertical_planes() {
    let sim = Sim::new(&[]);
    let a = urdfcal()
        .args(["axes", "--plane-fit", "regression", "--sweeps"])
        .arg(sim.path("sweeps.csv"))
        .assert()
        .success();
    let err = stderr_of(&a);
    // Six of the seven planes are vertical at the zero pose (SPEC §3); s0's is not.
    for j in [
        "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2",
    ] {
        assert!(
            err.lines().any(|l| l.starts_with("warning: ")
                && l.contains(&format!("sweeps.csv: the sweep of '{j}': "))
                && l.contains("the sweep's plane is nearly vertical (its normal, the axis, is ")
                && l.contains(" deg from horizontal")
                && !l.contains("RegressionNearlyVertical")),
            "{j}: {err}"
        );
    }
    assert!(!err.contains("the sweep of 'left_s0'"), "{err}");
    // Total least squares (the default): no such warning.
    let a = urdfcal()
        .args(["axes", "--sweeps"])
        .arg(sim.path("sweeps.csv"))
        .assert()
        .success();
    assert!(!stderr_of(&a).contains("RegressionNearlyVertical"));
    // JSON carries the warnings too.
    let v = json_of(
        &urdfcal()
            .args(["axes", "--json", "--plane-fit", "regression", "--sweeps"])
            .arg(sim.path("sweeps.csv"))
            .assert()
            .success(),
    );
    let warned = v
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| {
            f["warnings"]
                .as_array()
                .unwrap()
                .iter()
                .any(|w| w["kind"] == "regression_nearly_vertical")
        })
        .count();
    assert_eq!(warned, 6, "{v}");
}

#[test]
fn calibrate_reports_the_warnings_too() {
    // Found by this test: `calibrate --plane-fit regression` kept the warnings in the
    // JSON report only, and the 189 mm result of the paper's pipeline came silently.
    let sim = Sim::new(&[]);
    let mut args = sim.robot();
    args.extend(
        [
            "--plane-fit",
            "regression",
            "--poses",
            &sim.s("identify.csv"),
            "--sweeps",
            &sim.s("sweeps.csv"),
        ]
        .map(String::from),
    );
    for json in [false, true] {
        let a = urdfcal()
            .arg("calibrate")
            .args(&args)
            .args(json.then_some("--json"))
            .arg("--out")
            .arg(sim.path("reg.urdf"))
            .assert()
            .success();
        let err = stderr_of(&a);
        let n = err
            .lines()
            .filter(|l| l.starts_with("warning: ") && l.contains("nearly vertical"))
            .count();
        assert_eq!(n, 6, "{err}");
        if json {
            // The report keeps the structured value: a kind and the numbers.
            let v: serde_json::Value = serde_json::from_slice(&a.get_output().stdout).unwrap();
            let vertical: Vec<&serde_json::Value> = v["sweeps"]
                .as_array()
                .unwrap()
                .iter()
                .flat_map(|s| s["warnings"].as_array().unwrap())
                .filter(|w| w["kind"] == "regression_nearly_vertical")
                .collect();
            assert_eq!(vertical.len(), 6, "{vertical:?}");
            for w in vertical {
                assert!(w["normal_z"].as_f64().unwrap().abs() < 0.1, "{w}");
                assert!(w["condition"].as_f64().unwrap() > 1.0, "{w}");
            }
        }
    }
}

#[test]
fn axes_with_the_urdf_give_the_rpy_of_calibrate() {
    // Table 1 truth, noise-free sweeps: `axes --urdf` and `calibrate --method axis`
    // agree on the rpy, and the axes are within 1e-9 of what the true model says (the
    // CSV keeps every digit).
    let sim = Sim::new(&["--scenario", "paper-table1", "--tracker-noise-mm", "0"]);
    let v = json_of(
        &urdfcal()
            .args(["axes", "--json", "--tip", "left_wrist", "--urdf"])
            .arg(sim.path("nominal.urdf"))
            .arg("--sweeps")
            .arg(sim.path("sweeps.csv"))
            .assert()
            .success(),
    );
    let out = sim.path("axis.urdf");
    let rep = sim.path("axis.json");
    let mut args = sim.robot();
    args.extend([
        "--method".into(),
        "axis".into(),
        "--sweeps".into(),
        sim.s("sweeps.csv"),
    ]);
    urdfcal()
        .arg("calibrate")
        .args(&args)
        .arg("--out")
        .arg(&out)
        .arg("--report")
        .arg(&rep)
        .assert()
        .success();
    let calibrated = text(&out);
    for f in v.as_array().unwrap() {
        let j = f["joint"].as_str().unwrap();
        let rpy = f64s(&f["rpy"]);
        let (_, written) = urdf_origin(&calibrated, j);
        assert!(
            max_abs_diff(&rpy, &written) < 1e-9,
            "{j}: {rpy:?} vs {written:?}"
        );
    }
}
