//! `urdfcal compensate` end to end: the README's campaign (plan, simulate standing in
//! for the recording, calibrate, validate, compensate) on noise-free data with the
//! commands checked on the TRUE arm (truth.json); the compliant arm checked with
//! `model::gravity`'s torques; refusals by name (exit 3, nothing written without
//! `--force`) and the calibrated URDF refused in place of the nominal one.

#[path = "cli_core/helpers.rs"]
#[allow(dead_code)]
mod helpers;

use helpers::*;
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;
use std::path::Path;
use urdfcal::compensate::ArmModel;
use urdfcal::model::gravity::gravity_torques;
use urdfcal::model::{Chain, Params};
use urdfcal::params::Registry;
use urdfcal::sim::{joint_ranges, uniform_joints};
use urdfcal::urdf::Urdf;

fn json(p: &Path) -> Value {
    serde_json::from_str(&text(p)).unwrap()
}

/// Rows of a CSV as (header, rows of cells).
fn csv_rows(p: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let t = text(p);
    let mut lines = t.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (header, rows)
}

/// The joint vectors of a joints CSV whose columns are `names` (others skipped).
fn joint_rows(p: &Path, names: &[&str]) -> Vec<Vec<f64>> {
    let (header, rows) = csv_rows(p);
    let cols: Vec<usize> = names
        .iter()
        .map(|n| header.iter().position(|h| h == n).unwrap())
        .collect();
    rows.iter()
        .map(|r| cols.iter().map(|&c| r[c].parse().unwrap()).collect())
        .collect()
}

/// The true parameters of a `simulate` truth.json on `chain` (with its base frame).
fn true_params(truth: &Value, chain: &Chain) -> Params {
    let reg = Registry::new(chain);
    let mut p = chain.nominal_params(Vector3::zeros());
    for (name, v) in truth["parameters"].as_object().unwrap() {
        p[reg.index_of(name).unwrap()] = v.as_f64().unwrap();
    }
    p
}

/// The true model of a `simulate` truth.json on `chain`, base frame dropped.
fn true_model(truth: &Value, chain: &Chain) -> ArmModel {
    ArmModel::rigid(chain, true_params(truth, chain)).without_base()
}

/// `simulate` into `d` (its flags `simulate`), then `calibrate` (lm) its identification
/// poses on the chain to `left_wrist` with the tool 0,0,0.16: `cal.urdf` and `r.json`.
fn simulate_and_calibrate(d: &Path, simulate: &[&str]) {
    urdfcal()
        .current_dir(d)
        .args(["simulate", "--out", "."])
        .args(simulate)
        .assert()
        .success();
    urdfcal()
        .current_dir(d)
        .args(["calibrate", "--urdf", "nominal.urdf", "--tip", "left_wrist"])
        .args(["--tool", "0,0,0.16", "--poses", "identify.csv"])
        .args(["--method", "lm", "--out", "cal.urdf", "--report", "r.json"])
        .assert()
        .success();
}

/// `compensate` in `d` with the report `r.json` of [`simulate_and_calibrate`] on its
/// nominal URDF, the targets `targets`.
fn compensate_nominal(d: &Path, targets: &str) -> assert_cmd::Command {
    let mut c = urdfcal();
    c.current_dir(d)
        .args([
            "compensate",
            "--urdf",
            "nominal.urdf",
            "--tip",
            "left_wrist",
        ])
        .args(["--report", "r.json", "--targets", targets]);
    c
}

/// The campaign of the README's "Compensation" section, as it is written there.
const CAMPAIGN: &[&str] = &[
    "simulate --out sim --noise-mm 0 --tracker-noise-mm 0",
    "plan --urdf sim/nominal.urdf --tip left_wrist --tool 0,0,0.1 --poses 12 --candidates 200 --out job.csv",
    "calibrate --urdf sim/nominal.urdf --tip left_wrist --tool 0,0,0.1 --poses sim/identify.csv --validate sim/validate.csv --method lm --out calibrated.urdf --report report.json",
    "validate --urdf calibrated.urdf --tip left_wrist --report report.json --poses sim/validate.csv",
    "compensate --urdf sim/nominal.urdf --tip left_wrist --report report.json --targets job.csv --out commands.csv",
    "compensate --urdf sim/nominal.urdf --tip left_wrist --report report.json --targets points.csv --out point_commands.csv --json",
];

#[test]
fn readme_campaign_compensates_the_true_arm_within_0_01_mm() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md"))
            .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Point targets: three points in front of the arm (base frame, metres), named.
    std::fs::write(
        d.join("points.csv"),
        "target,x,y,z\npick,0.55,0.45,0.20\nplace,0.60,0.15,0.10\nabove,0.45,0.35,0.45\n",
    )
    .unwrap();
    for (k, line) in CAMPAIGN.iter().enumerate() {
        assert!(
            readme.contains(&format!("urdfcal {line}")),
            "the README's campaign lacks `urdfcal {line}`"
        );
        let a = urdfcal()
            .current_dir(d)
            .args(line.split_whitespace())
            .assert()
            .success();
        if k >= 4 {
            let out = stdout_of(&a);
            println!("{out}");
            assert!(
                out.contains(["12 reached", "\"n_refused\": 0"][k - 4]),
                "{out}"
            );
        }
    }
    let urdf = Urdf::from_file(&d.join("sim/nominal.urdf")).unwrap();
    let chain = Chain::new(&urdf, "base", "left_wrist").unwrap();
    let names = chain.joint_names();
    let truth = true_model(&json(&d.join("sim/truth.json")), &chain);
    let nominal = ArmModel::rigid(&chain, chain.nominal_params(Vector3::new(0.0, 0.0, 0.1)));
    // Joint targets: the intended point is the nominal FK of the planned vector.
    let job = joint_rows(&d.join("job.csv"), &names);
    let cmds = joint_rows(&d.join("commands.csv"), &names);
    assert_eq!(job.len(), cmds.len());
    let (mut worst, mut before): (f64, f64) = (0.0, 0.0);
    for (q, c) in job.iter().zip(&cmds) {
        let target = nominal.pose(q).tool;
        worst = worst.max((truth.pose(c).tool - target).norm());
        before = before.max((truth.pose(q).tool - target).norm());
    }
    // Point targets.
    let pts = [[0.55, 0.45, 0.20], [0.60, 0.15, 0.10], [0.45, 0.35, 0.45]];
    let (header, rows) = csv_rows(&d.join("point_commands.csv"));
    assert_eq!(header[0], "target");
    let pc = joint_rows(&d.join("point_commands.csv"), &names);
    let mut worst_pts: f64 = 0.0;
    for (k, p) in pts.iter().enumerate() {
        assert_eq!(rows[k][0], ["pick", "place", "above"][k]);
        worst_pts = worst_pts.max((truth.pose(&pc[k]).tool - Vector3::from(*p)).norm());
    }
    println!(
        "true arm: joint targets max {:.3e} mm (nominal commands {:.3} mm), point targets max {:.3e} mm",
        worst * 1e3,
        before * 1e3,
        worst_pts * 1e3
    );
    assert!(worst < 1e-5 && worst_pts < 1e-5, "{worst} {worst_pts}");
    assert!(
        worst < 1e-8 && worst_pts < 1e-8,
        "noise-free: {worst} {worst_pts}"
    );
    assert!(before > 1e-2, "the nominal commands should miss: {before}");
}

/// rad/(N·m) per left-arm joint (as in cli_compliance.rs).
const C: [f64; 7] = [0.0, 1.2e-3, 1.0e-3, 1.5e-3, 2.0e-3, 4.0e-3, 0.0];

#[test]
fn compliant_arm_is_compensated_with_its_sag() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let urdf = Urdf::baxter();
    let chain = Chain::new(&urdf, "base", "left_hand_link").unwrap();
    // The true arm: the nominal geometry with a tool point, joints sagging by C τ(q).
    let params: Params = chain.nominal_params(Vector3::new(0.02, 0.0, 0.1));
    let kin = chain.kinematics(params.as_slice());
    let stand = |q: &[f64]| {
        let tau = gravity_torques(
            &urdf,
            &chain,
            params.as_slice(),
            q,
            Vector3::new(0.0, 0.0, -9.81),
            None,
        )
        .unwrap();
        let qd: Vec<f64> = (0..7).map(|i| q[i] - C[i] * tau[i]).collect();
        kin.tool_position(&qd)
    };
    let names = chain.joint_names();
    let ranges = joint_ranges(&chain);
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let mut q = Vec::new();
    let mut poses = format!("{},x,y,z\n", names.join(","));
    for _ in 0..60 {
        uniform_joints(&ranges, &mut rng, &mut q);
        let _: f64 = rng.random();
        let p = stand(&q);
        let row: Vec<String> = q.iter().map(|v| format!("{v:?}")).collect();
        poses.push_str(&format!(
            "{},{:?},{:?},{:?}\n",
            row.join(","),
            p.x,
            p.y,
            p.z
        ));
    }
    std::fs::write(d.join("identify.csv"), poses).unwrap();
    // Joint targets in the middle of the ranges.
    let mut job = format!("target,{}\n", names.join(","));
    let mut planned = Vec::new();
    for k in 0..10 {
        let inner: Vec<(f64, f64)> = ranges
            .iter()
            .map(|&(lo, hi)| (lo + 0.15 * (hi - lo), hi - 0.15 * (hi - lo)))
            .collect();
        uniform_joints(&inner, &mut rng, &mut q);
        let row: Vec<String> = q.iter().map(|v| format!("{v:?}")).collect();
        job.push_str(&format!("t{k},{}\n", row.join(",")));
        planned.push(q.clone());
    }
    std::fs::write(d.join("job.csv"), job).unwrap();
    urdfcal()
        .current_dir(d)
        .args([
            "calibrate",
            "--tool",
            "0.02,0,0.1",
            "--poses",
            "identify.csv",
        ])
        .args(["--params", "positions,orientations,tool,compliance"])
        .args([
            "--sigma-mm",
            "0.01",
            "--out",
            "cal.urdf",
            "--report",
            "r.json",
        ])
        .assert()
        .success();
    let a = urdfcal()
        .current_dir(d)
        .args(["compensate", "--report", "r.json", "--targets", "job.csv"])
        .args(["--tool", "0.02,0,0.1", "--out", "commands.csv", "--json"])
        .assert()
        .success();
    assert!(stderr_of(&a).contains("applying the joint compliances of r.json"));
    let summary = json_of(&a);
    assert_eq!(summary["compliance"], true);
    assert_eq!(summary["n_refused"], 0);
    let cmds = joint_rows(&d.join("commands.csv"), &names);
    let nominal = chain.kinematics(params.as_slice());
    let (mut worst, mut before): (f64, f64) = (0.0, 0.0);
    for (q, c) in planned.iter().zip(&cmds) {
        let target = nominal.tool_position(q);
        worst = worst.max((stand(c) - target).norm());
        before = before.max((stand(q) - target).norm());
    }
    println!(
        "compliant true arm: max {:.3e} mm compensated, {:.3} mm sag at the planned commands",
        worst * 1e3,
        before * 1e3
    );
    assert!(worst < 1e-5, "{worst}");
    assert!(before > 1e-3, "{before}");
}

#[test]
fn unreachable_targets_are_refused_by_name_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    simulate_and_calibrate(d, &["--n-identify", "40", "--n-validate", "5"]);
    std::fs::write(
        d.join("t.csv"),
        "target,x,y,z\nnear,0.55,0.45,0.20\nfar,3,0,0\n",
    )
    .unwrap();
    let a = compensate_nominal(d, "t.csv")
        .args(["--out", "c.csv"])
        .assert()
        .code(3);
    let err = stderr_of(&a);
    assert!(
        err.contains("1 of 2 targets of t.csv cannot be reached")
            && err.contains("target 'far' (line 3)")
            && err.contains("c.csv not written"),
        "{err}"
    );
    assert!(!d.join("c.csv").exists());
    // --force writes the reached one, still exit 3.
    compensate_nominal(d, "t.csv")
        .args(["--out", "c.csv", "--force"])
        .assert()
        .code(3);
    let (_, rows) = csv_rows(&d.join("c.csv"));
    assert_eq!(rows.len(), 1);
    assert_eq!(rows[0][0], "near");
    // The calibrated URDF in place of the nominal one: refused, naming a parameter.
    let a = urdfcal()
        .current_dir(d)
        .args(["compensate", "--urdf", "cal.urdf", "--tip", "left_wrist"])
        .args(["--report", "r.json", "--targets", "t.csv"])
        .assert()
        .code(2);
    let err = stderr_of(&a);
    assert!(
        err.contains("the report's nominal value is") && err.contains("not the calibrated one"),
        "{err}"
    );
}

#[test]
fn measurement_frame_targets_keep_the_reports_base_frame() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    simulate_and_calibrate(
        d,
        &[
            ["--noise-mm", "0"],
            ["--tracker-noise-mm", "0"],
            ["--n-identify", "80"],
            ["--n-validate", "5"],
            ["--tracker-frame", "1.5,0.4,-0.2,0.05,-0.02,0.6"],
        ]
        .concat(),
    );
    assert!(json(&d.join("r.json"))["base_frame"].is_object());
    // The true points of validate.csv, in the tracker frame, as point targets.
    let (header, rows) = csv_rows(&d.join("validate.csv"));
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    let (cx, cy, cz) = (col("x_true"), col("y_true"), col("z_true"));
    let mut t = String::from("x,y,z\n");
    let mut pts = Vec::new();
    for r in &rows {
        let p: Vec<f64> = [cx, cy, cz]
            .iter()
            .map(|&c| r[c].parse().unwrap())
            .collect();
        t.push_str(&format!("{:?},{:?},{:?}\n", p[0], p[1], p[2]));
        pts.push(Vector3::new(p[0], p[1], p[2]));
    }
    std::fs::write(d.join("t.csv"), t).unwrap();
    compensate_nominal(d, "t.csv")
        .args(["--frame", "measurement", "--out", "c.csv"])
        .assert()
        .success();
    let urdf = Urdf::from_file(&d.join("nominal.urdf")).unwrap();
    let chain = Chain::new(&urdf, "base", "left_wrist").unwrap();
    let p = true_params(&json(&d.join("truth.json")), &chain);
    assert!(
        p.base_xyz().norm() > 1.0,
        "the tracker frame is in the truth"
    );
    let true_arm = ArmModel::rigid(&chain, p);
    let cmds = joint_rows(&d.join("c.csv"), &chain.joint_names());
    let worst = cmds
        .iter()
        .zip(&pts)
        .map(|(c, t)| (true_arm.pose(c).tool - t).norm())
        .fold(0.0, f64::max);
    println!(
        "measurement frame: true arm max error {:.3e} mm",
        worst * 1e3
    );
    assert!(worst < 1e-8, "{worst}");
    // The same points taken in the base frame are other points: far from these.
    let a = compensate_nominal(d, "t.csv").arg("--json").assert();
    let out = String::from_utf8_lossy(&a.get_output().stdout).into_owned();
    if let Ok(v) = serde_json::from_str::<Value>(&out) {
        for (k, tj) in v["targets"].as_array().unwrap().iter().enumerate() {
            if tj["refused"].is_null() {
                let q: Vec<f64> = chain
                    .joint_names()
                    .iter()
                    .map(|n| tj["command"][n].as_f64().unwrap())
                    .collect();
                assert!((true_arm.pose(&q).tool - pts[k]).norm() > 0.1);
            }
        }
    }
}
