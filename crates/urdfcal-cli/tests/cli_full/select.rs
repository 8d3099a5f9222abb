//! `calibrate` model selection: `--keep-weak`, `--fix`, `--free`, `--prior`,
//! `--select cv[:K]`, as printed and in the JSON report, and their errors.

use crate::common::*;
use crate::fixture::Sim;
use predicates::str::contains;
use serde_json::Value;

fn names(v: &Value) -> Vec<String> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap().to_string())
        .collect()
}

#[test]
fn weak_parameters_are_fixed_and_listed_unless_kept() {
    let sim = Sim::new(&TABLE1);
    head(&sim, "identify.csv", 11, "eleven.csv");
    let (rep, out) = calibrate(&sim, "eleven.csv", None, &["--method", "lm"], "weak");
    let weak = rep["identifiability"]["weak"].as_array().unwrap();
    assert!(!weak.is_empty(), "{out}");
    for w in weak {
        let name = w["name"].as_str().unwrap();
        assert!(w["fixed"].as_bool().unwrap());
        assert!(w["std_error"].as_f64().unwrap() > w["threshold"].as_f64().unwrap());
        assert!(!param(&rep, name)["estimated"].as_bool().unwrap(), "{name}");
        assert!(
            out.contains(&format!("  fixed {name}: std error ")),
            "{out}"
        );
    }
    assert!(out.contains("weakly determined parameters (standard error > 0.5 × 10 mm / 20 mrad)"));
    assert!(out.contains("(--keep-weak to estimate them)"));
    let (kept, out) = calibrate(
        &sim,
        "eleven.csv",
        None,
        &["--method", "lm", "--keep-weak"],
        "kept",
    );
    for w in kept["identifiability"]["weak"].as_array().unwrap() {
        let name = w["name"].as_str().unwrap();
        assert!(!w["fixed"].as_bool().unwrap());
        assert!(param(&kept, name)["estimated"].as_bool().unwrap(), "{name}");
        assert!(out.contains(&format!("  kept {name}: std error ")), "{out}");
    }
}

#[test]
fn fix_and_free_change_the_candidates() {
    let sim = Sim::new(&TABLE1);
    let (rep, _) = calibrate(
        &sim,
        "identify.csv",
        None,
        &[
            "--method",
            "lm",
            "--fix",
            "left_w2.dphi.*,tool.z",
            "--free",
            "base.x",
        ],
        "fixfree",
    );
    let c = names(&rep["identifiability"]["candidates"]);
    assert!(c
        .iter()
        .all(|n| !n.starts_with("left_w2.dphi.") && n != "tool.z"));
    assert!(c.contains(&"base.x".to_string()) && !c.contains(&"base.y".to_string()));
    assert!(c.contains(&"left_w2.origin.y".to_string()));
}

#[test]
fn unknown_names_and_bad_specs_are_refused_naming_the_flag() {
    let sim = Sim::new(&TABLE1);
    let poses = sim.s("identify.csv");
    calibrate_fails(
        &sim,
        &[
            "--method",
            "lm",
            "--poses",
            &poses,
            "--fix",
            "left_w9.dphi.*",
        ],
    )
    .code(2)
    .stderr(contains(
        "--fix left_w9.dphi.*: no parameter of the chain matches",
    ))
    .stderr(contains("hint: did you mean"));
    calibrate_fails(
        &sim,
        &["--method", "lm", "--poses", &poses, "--free", "tool.w"],
    )
    .code(2)
    .stderr(contains("--free tool.w"))
    .stderr(contains("tool.x"));
    calibrate_fails(
        &sim,
        &[
            "--method",
            "lm",
            "--poses",
            &poses,
            "--prior",
            "positions=5",
        ],
    )
    .code(2)
    .stderr(contains("--prior: 'positions=5': the value needs a unit"))
    .stderr(contains("hint: e.g. --prior positions=5mm"));
    calibrate_fails(
        &sim,
        &[
            "--method",
            "lm",
            "--poses",
            &poses,
            "--prior",
            "orientations=5mm",
        ],
    )
    .code(2)
    .stderr(contains("the orientations parameters are angles"));
    calibrate_fails(
        &sim,
        &["--method", "lm", "--poses", &poses, "--select", "loo"],
    )
    .code(2)
    .stderr(contains("--select: 'loo': expected cv or cv:K"));
}

#[test]
fn priors_make_a_map_estimate_reported_as_such() {
    let sim = Sim::new(&TABLE1);
    let (rep, out) = calibrate(
        &sim,
        "identify.csv",
        None,
        &[
            "--method",
            "lm",
            "--prior",
            "positions=5mm,orientations=10mrad,tool=5mm",
        ],
        "map",
    );
    let p = rep["priors"]["entries"].as_array().unwrap();
    assert_eq!(p.len(), 3);
    assert_eq!(p[0]["group"], "positions");
    assert!((p[0]["sigma"].as_f64().unwrap() - 5e-3).abs() < 1e-15);
    assert!(out.contains(
        "maximum a posteriori with priors positions 5 mm, orientations 10 mrad, tool 5 mm"
    ));
    // The priors make every candidate identifiable: nothing fixed at nominal.
    assert!(rep["identifiability"]["fixed"]
        .as_array()
        .unwrap()
        .is_empty());
    // Without --prior there is no such key's value.
    let (plain, out) = calibrate(&sim, "identify.csv", None, &["--method", "lm"], "ml");
    assert!(plain["priors"].is_null());
    assert!(!out.contains("maximum a posteriori"));
}

#[test]
fn select_cv_scores_the_family_and_fits_the_choice() {
    let sim = Sim::new(&TABLE1);
    let (rep, out) = calibrate(
        &sim,
        "identify.csv",
        Some("validate.csv"),
        &["--method", "lm", "--select", "cv:3"],
        "cv",
    );
    let ms = &rep["model_selection"];
    assert_eq!(ms["folds"], 3);
    let cands = ms["candidates"].as_array().unwrap();
    assert_eq!(cands.len(), 6);
    assert_eq!(cands[0]["name"], "tool (weak fixed)");
    let chosen = ms["chosen"].as_u64().unwrap() as usize;
    let best = cands
        .iter()
        .map(|c| c["cv_rms_m"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert_eq!(cands[chosen]["cv_rms_m"].as_f64().unwrap(), best);
    // On the Table 1 truth the orientations are wrong: the chosen model has them.
    let name = cands[chosen]["name"].as_str().unwrap();
    assert!(name.contains("orientations"), "{name}");
    assert!(out.contains("model selection: 3-fold cross-validation (seed 0)"));
    assert!(out.contains(&format!("chosen: {name} (then fitted on all poses)")));
    // The final fit is the chosen model's.
    let n_est = rep["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["estimated"].as_bool().unwrap())
        .count();
    assert!(n_est >= 29, "{n_est}");
}
