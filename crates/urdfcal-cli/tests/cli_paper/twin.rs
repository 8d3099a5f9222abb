//! `simulate --scenario paper-experiment` and `compare --truth` on the twin.

use super::helpers::*;
use super::twin_setup::*;

/// The twin with 60 + 30 poses (and the flags `extra`) in `dir`.
fn twin(dir: &std::path::Path, extra: &[&str]) {
    simulate_twin_into(
        dir,
        &[&["--n-identify", "60", "--n-validate", "30"], extra].concat(),
    );
}

/// `compare --truth truth.json --json` on the twin in `d` (with `--sweeps` of the
/// file `sweeps` in `d`, if given): its JSON.
fn compare_with_truth(d: &std::path::Path, sweeps: Option<&str>) -> serde_json::Value {
    let mut c = on_twin("compare", d);
    if let Some(s) = sweeps {
        c.arg("--sweeps").arg(d.join(s));
    }
    let a = c
        .arg("--truth")
        .arg(d.join("truth.json"))
        .arg("--json")
        .assert()
        .success();
    json_of(&a)
}

#[test]
fn the_twin_writes_its_effects_and_compare_prints_the_papers_figures() {
    let t = tempfile::tempdir().unwrap();
    twin(t.path(), &[]);
    let truth: serde_json::Value =
        serde_json::from_str(&text(&t.path().join("truth.json"))).unwrap();
    assert_eq!(truth["scenario"], "paper-experiment");
    let tw = &truth["twin"];
    assert_eq!(tw["effects"].as_array().unwrap().len(), 5);
    let c = tw["compliance_rad_per_nm"]["left_s1"].as_f64().unwrap();
    let k = tw["stiffness_nm_per_rad"]["left_s1"].as_f64().unwrap();
    assert!((c * k - 1.0).abs() < 1e-12 && k > 100.0);
    // The tracker frame's base parameters are in the truth, as `base` would find them.
    assert!(truth["parameters"]["base.x"].as_f64().unwrap().abs() > 1e-4);
    // The poses carry the tracker's σ (10 + 5 L) µm.
    let head = text(&t.path().join("identify.csv"));
    assert!(head.lines().next().unwrap().contains(",sigma,"));
    let d = t.path();
    let j = compare_with_truth(d, Some("sweeps.csv"));
    assert_eq!(j["twin"], true);
    let b = &j["bound_full_model"];
    assert!(b["vs_truth_mean_m"].as_f64().unwrap() > 1e-4, "{b}");
    let methods = j["methods"].as_array().unwrap();
    let paper: Vec<f64> = methods
        .iter()
        .filter_map(|m| m["paper_mean_m"].as_f64())
        .collect();
    let want = [0.0142141, 0.006256, 0.0134335, 0.0184623];
    assert_eq!(paper.len(), want.len());
    for (p, w) in paper.iter().zip(want) {
        assert!((p - w).abs() < 1e-12, "{paper:?}");
    }
    assert!(methods.iter().any(|m| m["name"] == "lm (geometry only)"));
}

#[test]
fn with_every_effect_off_the_twin_has_no_sigma_and_exact_points() {
    let t = tempfile::tempdir().unwrap();
    twin(
        t.path(),
        &["--effects", "none", "--tracker-frame", "0,0,0,0,0,0"],
    );
    let csv = text(&t.path().join("identify.csv"));
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert!(!header.contains(&"sigma"));
    let ix = |n: &str| header.iter().position(|h| *h == n).unwrap();
    for line in csv.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        for a in ["x", "y", "z"] {
            assert!((v[ix(a)] - v[ix(&format!("{a}_true"))]).abs() < 1e-12);
        }
    }
}

/// Issue 9's goal on the twin (150 + 150 poses, seed 0): with the joint compliances
/// identified, the validation error against the truth is within 20 % of the full
/// model's bound; the geometry-only fit stays far above it.
#[test]
fn with_compliance_identified_lm_and_ekf_reach_the_full_models_bound() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    simulate_twin_into(d, &["--seed", "0"]);
    let j = compare_with_truth(d, None);
    let bound = j["bound_full_model"]["vs_truth_mean_m"].as_f64().unwrap();
    let vs_truth = |name: &str| {
        j["methods"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["name"] == name)
            .unwrap_or_else(|| panic!("no row {name}: {j}"))["vs_truth"]["mean_m"]
            .as_f64()
            .unwrap_or_else(|| panic!("{name} has no error against the truth: {j}"))
    };
    let geometry = vs_truth("lm (geometry only)");
    eprintln!("bound of the full model {bound:e} m, geometry only {geometry:e} m");
    for name in ["lm (geometry + compliance)", "ekf (geometry + compliance)"] {
        let e = vs_truth(name);
        eprintln!("{name}: {e:e} m ({:.3} of the bound)", e / bound);
        assert!(
            e <= 1.2 * bound,
            "{name}: {e} m against the bound {bound} m"
        );
    }
    assert!(geometry > 3.0 * bound, "{geometry} {bound}");
}
