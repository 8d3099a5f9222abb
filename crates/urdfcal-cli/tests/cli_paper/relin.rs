//! One `calibrate` on the noise-free twin (every effect off, tracker frame at identity)
//! is exact: the fit is re-linearised at the folded estimate (`lm.passes` in the report)
//! and the validation error against the truth (the `x_true` columns) is below 1e-9 m.

use super::helpers::*;
use super::twin_setup::*;

#[test]
fn one_calibrate_recovers_the_noise_free_twin_with_large_orientation_errors() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    simulate_twin_into(d, &["--effects", "none", "--tracker-frame", "0,0,0,0,0,0"]);
    for params in [
        "positions,orientations,offsets,tool",
        "positions,orientations,offsets,tool,base",
    ] {
        let report = d.join("report.json");
        let a = on_twin("calibrate", d)
            .args(["--params", params, "--sigma-mm", "0", "--force", "--out"])
            .arg(d.join("cal.urdf"))
            .arg("--report")
            .arg(&report)
            .assert()
            .success();
        let out = String::from_utf8_lossy(&a.get_output().stdout).to_string();
        let r: serde_json::Value = serde_json::from_str(&text(&report)).unwrap();
        let lm = &r["lm"];
        let passes = lm["passes"].as_u64().unwrap();
        assert!((3..=6).contains(&passes), "{params}: {lm}");
        assert!(
            out.contains(&format!("{passes} linearisation passes")),
            "{out}"
        );
        let changes = lm["pass_changes"].as_array().unwrap();
        assert_eq!(changes.len() as u64, passes - 1);
        assert!(changes.last().unwrap().as_f64().unwrap() < 1e-12, "{lm}");
        // Before the re-linearisation one fit stopped at 0.034 mm (mean) here.
        let v = &r["validate"]["after"]["vs_truth"];
        let max = v["max_m"].as_f64().unwrap();
        println!("{params}: {passes} passes, validation vs truth max {max:.3e} m");
        assert!(max < 1e-9, "{params}: {v}");
    }
}
