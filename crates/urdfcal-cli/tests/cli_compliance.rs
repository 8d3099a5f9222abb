//! End-to-end tests of joint compliance: `calibrate --params ...,compliance` on data
//! simulated here the independent way (rigid forward kinematics of the embedded Baxter
//! at `q − C τ(q)`, `τ` from `model::gravity`, itself checked against Pinocchio), the
//! `compliance.json` it writes next to the URDF, and `validate` / `fk` applying it.

#[path = "cli_core/helpers.rs"]
#[allow(dead_code)]
mod helpers;

use helpers::*;
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;
use std::path::Path;
use urdfcal::model::gravity::{gravity_torques, Payload};
use urdfcal::model::Chain;
use urdfcal::sim::{joint_ranges, uniform_joints};
use urdfcal::urdf::Urdf;

const TIP: &str = "left_hand_link";
const TOOL: &str = "0.02,0,0.1";
/// rad/(N·m) per left-arm joint; s0 is vertical (no torque), w2 nearly torque-free.
const C: [f64; 7] = [0.0, 1.2e-3, 1.0e-3, 1.5e-3, 2.0e-3, 4.0e-3, 0.0];

/// Poses CSV of the compliant Baxter (nominal geometry, compliances `C`, `payload` kg
/// at the tool point).
fn write_poses(path: &Path, n: usize, seed: u64, payload: f64) {
    let urdf = Urdf::baxter();
    let chain = Chain::new(&urdf, "base", TIP).unwrap();
    let params = chain.nominal_params(Vector3::new(0.02, 0.0, 0.1));
    let kin = chain.kinematics(params.as_slice());
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let ranges = joint_ranges(&chain);
    let mut csv = format!("{},x,y,z\n", chain.joint_names().join(","));
    let mut q = Vec::new();
    for _ in 0..n {
        uniform_joints(&ranges, &mut rng, &mut q);
        let _: f64 = rng.random();
        let tau = gravity_torques(
            &urdf,
            &chain,
            params.as_slice(),
            &q,
            Vector3::new(0.0, 0.0, -9.81),
            Some(Payload {
                mass: payload,
                point: None,
            }),
        )
        .unwrap();
        let qd: Vec<f64> = (0..7).map(|i| q[i] - C[i] * tau[i]).collect();
        let p = kin.tool_position(&qd);
        let row: Vec<String> = q.iter().map(|v| v.to_string()).collect();
        csv.push_str(&format!("{},{},{},{}\n", row.join(","), p.x, p.y, p.z));
    }
    std::fs::write(path, csv).unwrap();
}

fn json(p: &Path) -> Value {
    serde_json::from_str(&text(p)).unwrap()
}

#[test]
fn calibrate_writes_compliance_json_and_validate_fk_apply_it() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write_poses(&d.join("identify.csv"), 60, 1, 0.0);
    write_poses(&d.join("validate.csv"), 30, 2, 0.0);
    let a = urdfcal()
        .current_dir(d)
        .args([
            "calibrate",
            "--tip",
            TIP,
            "--tool",
            TOOL,
            "--poses",
            "identify.csv",
        ])
        .args([
            "--params",
            "positions,orientations,tool,compliance",
            "--sigma-mm",
            "0.01",
        ])
        .args([
            "--out", "cal.urdf", "--report", "r.json", "--html", "r.html",
        ])
        .assert()
        .success();
    let out = stdout_of(&a);
    println!("{out}");
    // The HTML report has the compliance table, with every joint of the report.
    let html = text(&d.join("r.html"));
    assert!(html.contains("Joint compliance") && html.contains("stiffness [N·m/rad]"));
    for j in json(&d.join("r.json"))["compliance"]["joints"]
        .as_array()
        .unwrap()
    {
        assert!(html.contains(j["joint"].as_str().unwrap()));
    }
    assert!(
        out.contains("joint compliance") && out.contains("stiffness"),
        "{out}"
    );
    assert!(out.contains("fixed: no gravity torque"), "{out}");
    // The compliances go into compliance.json and the report, never the URDF.
    assert!(!text(&d.join("cal.urdf")).contains("compliance"));
    let c = json(&d.join("compliance.json"));
    assert_eq!(c["format"], "urdfcal-compliance/1");
    let r = json(&d.join("r.json"));
    assert_eq!(r["compliance"], c);
    let joints = c["joints"].as_array().unwrap();
    let mut worst: f64 = 0.0;
    for (j, e) in joints.iter().enumerate() {
        if e["estimated"].as_bool().unwrap() {
            worst = worst.max((e["compliance"].as_f64().unwrap() - C[j]).abs());
        }
    }
    println!("CLI recovery: worst compliance error {worst:.2e} rad/(N m)");
    assert!(worst < 1e-9, "{worst}");
    assert!(!joints[0]["estimated"].as_bool().unwrap());
    assert!(joints[0]["fixed_reason"]
        .as_str()
        .unwrap()
        .contains("no gravity torque"));
    let k1 = joints[1]["stiffness"].as_f64().unwrap();
    assert!((k1 - 1.0 / C[1]).abs() < 1e-3, "{k1}");
    assert!(joints[1]["stiffness_std_error"].as_f64().is_some());

    // validate: with the report its compliances apply by themselves; with
    // --compliance the same; without them the rigid model misses by the sag.
    let mean = |args: &[&str]| -> f64 {
        let a = urdfcal()
            .current_dir(d)
            .args([
                "validate",
                "--urdf",
                "cal.urdf",
                "--tip",
                TIP,
                "--poses",
                "validate.csv",
                "--json",
            ])
            .args(args)
            .assert()
            .success();
        let v: Value = serde_json::from_str(&stdout_of(&a)).unwrap();
        v["vs_measured"]["mean_m"].as_f64().unwrap()
    };
    let with_report = mean(&["--report", "r.json"]);
    let with_file = mean(&["--tool", TOOL, "--compliance", "compliance.json"]);
    let rigid = mean(&["--tool", TOOL]);
    println!("validate mean error: report {with_report:.2e} m, compliance.json {with_file:.2e} m, rigid {rigid:.2e} m");
    assert!(with_report < 1e-9 && with_file < 1e-9);
    assert!(rigid > 1e-4);

    // fk --compliance: the deflected tool point = the measured one.
    let a = urdfcal()
        .current_dir(d)
        .args([
            "fk",
            "--urdf",
            "cal.urdf",
            "--tip",
            TIP,
            "--tool",
            TOOL,
            "--joints",
            "validate.csv",
        ])
        .args(["--compliance", "compliance.json"])
        .assert()
        .success();
    let fk = stdout_of(&a);
    let measured = text(&d.join("validate.csv"));
    let mut worst: f64 = 0.0;
    for (row, m) in fk.lines().skip(1).zip(measured.lines().skip(1)) {
        let p: Vec<f64> = row.split(',').take(3).map(|v| v.parse().unwrap()).collect();
        let z: Vec<f64> = m.split(',').skip(7).map(|v| v.parse().unwrap()).collect();
        for k in 0..3 {
            worst = worst.max((p[k] - z[k]).abs());
        }
    }
    println!("fk --compliance vs measured: {worst:.2e} m");
    assert!(worst < 1e-9);
}

#[test]
fn calibrate_estimates_a_payload() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write_poses(&d.join("identify.csv"), 80, 3, 2.0);
    urdfcal()
        .current_dir(d)
        .args([
            "calibrate",
            "--tip",
            TIP,
            "--tool",
            TOOL,
            "--poses",
            "identify.csv",
        ])
        .args(["--params", "positions,orientations,tool,compliance,payload"])
        .args(["--payload", "0.5", "--sigma-mm", "0.01"])
        .args(["--out", "cal.urdf", "--compliance-out", "c.json"])
        .assert()
        .success();
    let c = json(&d.join("c.json"));
    let m = c["payload"]["mass_kg"].as_f64().unwrap();
    println!("CLI payload estimate {m} kg (truth 2)");
    assert!(c["payload"]["estimated"].as_bool().unwrap());
    assert!((m - 2.0).abs() < 1e-6, "{m}");
    assert!(!d.join("compliance.json").exists());
}
