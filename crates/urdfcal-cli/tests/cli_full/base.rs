//! Base frame registration end to end: the simulated poses moved into a tracker frame
//! 0.5 m and 0.3 rad away, `calibrate --params ...,base` recovers the transform, keeps
//! it out of the URDF, and `validate --report` uses it.

use crate::common::*;
use crate::fixture::{col, rows, Sim};
use crate::helpers::*;
use nalgebra::{Isometry3, Point3, Vector3};
use serde_json::Value;

/// `world_from_base` with world = the tracker: `Trans(t)·Exp(rotation vector)`.
fn tracker_from_base() -> Isometry3<f64> {
    Isometry3::new(
        Vector3::new(0.5, -0.2, 0.1),
        Vector3::new(1.0, 2.0, -2.0) / 3.0 * 0.3,
    )
}

/// `src` with its measured and true points moved into the tracker frame.
fn to_tracker(sim: &Sim, src: &str, dst: &str) {
    let t = tracker_from_base();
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
    crate::fixture::write_rows(&sim.path(dst), &r);
}

/// Position of the frame after joint s0 at q = 0 (`urdfcal fk`, tip left_upper_shoulder).
fn s0_frame_origin(sim: &Sim, urdf: &str) -> Vector3<f64> {
    std::fs::write(sim.path("q0.csv"), "left_s0\n0\n").unwrap();
    let a = urdfcal()
        .arg("fk")
        .arg("--urdf")
        .arg(sim.path(urdf))
        .args(["--tip", "left_upper_shoulder", "--joints"])
        .arg(sim.path("q0.csv"))
        .assert()
        .success();
    let out = stdout_of(&a);
    let v: Vec<f64> = out
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .take(3)
        .map(|s| s.parse().unwrap())
        .collect();
    Vector3::new(v[0], v[1], v[2])
}

fn vec3(v: &Value) -> Vector3<f64> {
    let f = f64s(v);
    Vector3::new(f[0], f[1], f[2])
}

#[test]
fn base_registration_recovers_the_tracker_frame_and_validate_uses_it() {
    // Table 3's truth: the positions are wrong, the orientations nominal.
    let sim = Sim::new(&TABLE3);
    to_tracker(&sim, "identify.csv", "identify_tracker.csv");
    to_tracker(&sim, "validate.csv", "validate_tracker.csv");
    let (rep, _) = calibrate(
        &sim,
        "identify_tracker.csv",
        Some("validate_tracker.csv"),
        &[
            "--method",
            "lm",
            "--params",
            "positions,orientations,tool,base",
        ],
        "base",
    );
    assert_eq!(rep["lm"]["converged"], true);
    let est = estimated(&rep);
    // The base frame takes the first joint's frame and the symmetries along and about
    // its axis, which s1's frame could take too: all of the tracker frame is in it.
    for n in [
        "base.x", "base.y", "base.z", "base.rx", "base.ry", "base.rz",
    ] {
        assert!(est.contains(&n.to_string()), "{n}: {est:?}");
    }
    assert!(!est.iter().any(|n| n.starts_with("left_s0.")), "{est:?}");
    for n in ["left_s1.origin.z", "left_s1.dphi.y"] {
        assert!(!est.contains(&n.to_string()), "{n}");
    }
    let se = |n: &str| param(&rep, n)["std_error"].as_f64().unwrap();
    let bf = &rep["base_frame"];
    let (xyz, rv) = (vec3(&bf["xyz"]), vec3(&bf["rotation_vector"]));
    let want = tracker_from_base();
    // The rotation is the tracker's (the truth's orientations are nominal).
    let rv_true = want.rotation.scaled_axis();
    for (k, n) in ["base.rx", "base.ry", "base.rz"].iter().enumerate() {
        let d = (rv[k] - rv_true[k]).abs();
        assert!(d < 5.0 * se(n) && d < 2e-3, "{n}: {rv} vs {rv_true}");
    }
    // The translation is the tracker's plus what the base absorbs of the robot's own
    // errors with s0's frame and s1's along-axis coordinate at nominal: s0's frame
    // origin (true − nominal, by `fk`) and s1's shift along s0's (vertical) axis.
    let d_s0 = s0_frame_origin(&sim, "actual.urdf") - s0_frame_origin(&sim, "nominal.urdf");
    let truth: Value = serde_json::from_str(&text(&sim.path("truth.json"))).unwrap();
    let dz1 = truth["parameters"]["left_s1.origin.z"].as_f64().unwrap()
        - param(&rep, "left_s1.origin.z")["nominal"].as_f64().unwrap();
    let xyz_want = want.translation.vector + want.rotation * (d_s0 + Vector3::z() * dz1);
    for (k, n) in ["base.x", "base.y", "base.z"].iter().enumerate() {
        let d = (xyz[k] - xyz_want[k]).abs();
        assert!(d < 5.0 * se(n), "{n}: {xyz} vs {xyz_want} (σ {})", se(n));
    }
    // Within a few mm of the tracker frame itself.
    assert!((xyz - want.translation.vector).norm() < 5e-3, "{xyz}");
    // None of it in the URDF: s0's origin as nominal, s1's height too.
    let (nominal, out) = (
        text(&sim.path("nominal.urdf")),
        text(&sim.path("base.urdf")),
    );
    assert_eq!(
        urdf_origin(&nominal, "left_s0"),
        urdf_origin(&out, "left_s0")
    );
    assert_eq!(
        urdf_origin(&nominal, "left_s1").0[2],
        urdf_origin(&out, "left_s1").0[2]
    );

    // `validate --report` applies the base frame: calibrate's numbers, at noise level.
    let v = validate_json(&sim, "base", "validate_tracker.csv");
    assert_validate_reproduces(&v, &rep, "base");
    let bound = rep["bound"]["vs_measured_mean_m"].as_f64().unwrap();
    let mean = v["vs_measured"]["mean_m"].as_f64().unwrap();
    // Measured: 1.710 mm (bound 1.743, noise floor 1.596); 0.72 mm vs truth.
    assert!(mean < 1.1 * bound && mean < 2e-3, "{mean} vs bound {bound}");
    assert!(v["vs_truth"]["mean_m"].as_f64().unwrap() < 1e-3);
    // The same URDF without the report's base frame is half a metre off.
    let a = urdfcal()
        .arg("validate")
        .arg("--urdf")
        .arg(sim.path("base.urdf"))
        .args(["--tip", "left_wrist", "--json", "--tool"])
        .arg(
            f64s(&rep["tool"])
                .iter()
                .map(|x| format!("{x:?}"))
                .collect::<Vec<_>>()
                .join(","),
        )
        .arg("--poses")
        .arg(sim.path("validate_tracker.csv"))
        .assert()
        .success();
    assert!(json_of(&a)["vs_measured"]["mean_m"].as_f64().unwrap() > 0.3);

    // Without the base, the 17 positions cannot follow a turned tracker frame.
    let (pt, _) = calibrate(
        &sim,
        "identify_tracker.csv",
        Some("validate_tracker.csv"),
        &["--method", "lm", "--params", "positions,tool", "--force"],
        "no-base-positions",
    );
    assert!(pt["base_frame"].is_null());
    let e = after(&pt, "validate", "vs_measured", "mean_m");
    assert!(e > 0.05, "{e}");
    // With the orientations, s0's and s1's frames can: the fit is as good, but the
    // tracker frame is then written into the URDF (s0's origin moves by ~0.5 m).
    let (po, _) = calibrate(
        &sim,
        "identify_tracker.csv",
        Some("validate_tracker.csv"),
        &["--method", "lm", "--params", "positions,orientations,tool"],
        "no-base",
    );
    let e = after(&po, "validate", "vs_measured", "mean_m");
    assert!((e - mean).abs() < 0.05 * mean, "{e} vs {mean}");
    let moved = urdf_origin(&text(&sim.path("no-base.urdf")), "left_s0").0;
    let nom = urdf_origin(&nominal, "left_s0").0;
    assert!(max_abs_diff(&moved, &nom) > 0.3, "{moved:?}");
}
