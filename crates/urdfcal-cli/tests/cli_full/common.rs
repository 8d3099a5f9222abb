//! What the full-identification tests share: a small simulation, `calibrate` runs and
//! report look-ups.

use crate::fixture::Sim;
use crate::helpers::*;
use serde_json::Value;

/// The paper's Table 1 truth (positions and orientations wrong), 60 + 60 poses.
pub const TABLE1: [&str; 6] = [
    "--scenario",
    "paper-table1",
    "--n-identify",
    "60",
    "--n-validate",
    "60",
];

/// The paper's Table 3 truth (positions wrong only), 60 + 60 poses.
pub const TABLE3: [&str; 4] = ["--n-identify", "60", "--n-validate", "60"];

/// `calibrate` on the simulated robot with poses `poses` (a file in the folder), the
/// held-out `validate` and extra `args`; writes `<tag>.urdf` and `<tag>.json`. Returns
/// the report and stdout. With `--force` among `args` the fit must be one `calibrate`
/// refuses (exit 3), written anyway.
pub fn calibrate(
    sim: &Sim,
    poses: &str,
    validate: Option<&str>,
    args: &[&str],
    tag: &str,
) -> (Value, String) {
    let mut cmd = urdfcal();
    cmd.arg("calibrate")
        .args(sim.robot())
        .arg("--poses")
        .arg(sim.path(poses));
    if let Some(v) = validate {
        cmd.arg("--validate").arg(sim.path(v));
    }
    let a = cmd
        .args(args)
        .arg("--out")
        .arg(sim.path(&format!("{tag}.urdf")))
        .arg("--report")
        .arg(sim.path(&format!("{tag}.json")))
        .assert();
    // A fit the caller knows to be unusable is written with --force and exits 3.
    let a = if args.contains(&"--force") {
        a.code(3)
            .stderr(predicates::str::contains("is not usable"))
            .stderr(predicates::str::contains("--force: wrote"))
    } else {
        a.success()
    };
    let rep = serde_json::from_str(&text(&sim.path(&format!("{tag}.json")))).unwrap();
    (rep, stdout_of(&a))
}

/// `calibrate` expected to fail; returns the assertion (exit code checked by the caller).
pub fn calibrate_fails(sim: &Sim, args: &[&str]) -> assert_cmd::assert::Assert {
    urdfcal()
        .arg("calibrate")
        .args(sim.robot())
        .args(args)
        .arg("--out")
        .arg(sim.path("failed.urdf"))
        .assert()
}

/// `report[set].after[vs][stat]` (metres).
pub fn after(rep: &Value, set: &str, vs: &str, stat: &str) -> f64 {
    rep[set]["after"][vs][stat]
        .as_f64()
        .unwrap_or_else(|| panic!("{set}.after.{vs}.{stat}"))
}

/// The entry of parameter `name` in the report.
pub fn param<'a>(rep: &'a Value, name: &str) -> &'a Value {
    rep["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == name)
        .unwrap_or_else(|| panic!("no parameter {name}"))
}

/// Names of the estimated parameters, in report order.
pub fn estimated(rep: &Value) -> Vec<String> {
    rep["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["estimated"] == true)
        .map(|p| p["name"].as_str().unwrap().to_string())
        .collect()
}

/// A JSON array of strings.
pub fn strings(v: &Value) -> Vec<String> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|s| s.as_str().expect("string").to_string())
        .collect()
}

/// `validate --urdf <tag>.urdf --report <tag>.json --poses <poses> --json`.
pub fn validate_json(sim: &Sim, tag: &str, poses: &str) -> Value {
    let a = urdfcal()
        .arg("validate")
        .arg("--urdf")
        .arg(sim.path(&format!("{tag}.urdf")))
        .args(["--tip", "left_wrist", "--json", "--report"])
        .arg(sim.path(&format!("{tag}.json")))
        .arg("--poses")
        .arg(sim.path(poses))
        .assert()
        .success();
    json_of(&a)
}

/// `validate`'s numbers equal the report's `validate.after` (the URDF holds 9
/// decimals: 0.5 nm per number).
pub fn assert_validate_reproduces(v: &Value, rep: &Value, what: &str) {
    for vs in ["vs_measured", "vs_truth"] {
        assert_eq!(v[vs]["n"], rep["validate"]["after"][vs]["n"], "{what}");
        for k in ["mean_m", "max_m", "std_m", "rms_m"] {
            let (x, y) = (v[vs][k].as_f64().unwrap(), after(rep, "validate", vs, k));
            assert!(
                (x - y).abs() < 2e-9,
                "{what} {vs}.{k}: validate {x} vs report {y}"
            );
        }
    }
}

/// The `<axis xyz>` of joint `name` in the URDF text (URDF default: 1 0 0).
pub fn urdf_axis(urdf_text: &str, name: &str) -> [f64; 3] {
    let lines: Vec<&str> = urdf_text.lines().collect();
    let open = format!("<joint name=\"{name}\"");
    let start = lines
        .iter()
        .position(|l| l.contains(&open))
        .unwrap_or_else(|| panic!("no joint {name}"));
    lines[start..]
        .iter()
        .take_while(|l| !l.contains("</joint>"))
        .find(|l| l.trim_start().starts_with("<axis"))
        .and_then(|l| attr(l, "xyz"))
        .map_or([1.0, 0.0, 0.0], |v| v.try_into().expect("three numbers"))
}

/// `Rz(yaw)·Ry(pitch)·Rx(roll)` (the URDF convention).
pub fn rpy_matrix(rpy: [f64; 3]) -> nalgebra::Matrix3<f64> {
    let [r, p, y] = rpy;
    let (sr, cr) = r.sin_cos();
    let (sp, cp) = p.sin_cos();
    let (sy, cy) = y.sin_cos();
    let rx = nalgebra::Matrix3::new(1.0, 0.0, 0.0, 0.0, cr, -sr, 0.0, sr, cr);
    let ry = nalgebra::Matrix3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp);
    let rz = nalgebra::Matrix3::new(cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0);
    rz * ry * rx
}

/// Writes the first `n` data rows of `src` (and its header) to `dst`, both in the folder.
pub fn head(sim: &Sim, src: &str, n: usize, dst: &str) {
    let r = crate::fixture::rows(&sim.path(src));
    crate::fixture::write_rows(&sim.path(dst), &r[..=n]);
}
