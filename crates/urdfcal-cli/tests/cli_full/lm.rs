//! `calibrate --method lm|ekf` on the paper's Table 1 truth: the identifiability
//! analysis as printed and reported, the fit, `--params`, too few poses, the EKF
//! presets, and `apply` / `validate` re-deriving the outputs from the report.

use crate::common::*;
use crate::fixture::Sim;
use crate::helpers::*;
use predicates::str::contains;
use std::collections::BTreeSet;

/// Names after `  fixed ` in the printed identifiability section, with the reason.
fn printed_fixed(stdout: &str) -> Vec<(String, String)> {
    stdout
        .lines()
        .filter_map(|l| l.strip_prefix("  fixed "))
        .map(|l| {
            let (n, why) = l.split_once(": ").expect("name: reason");
            (n.to_string(), why.to_string())
        })
        .collect()
}

/// The numbers of the printed line `identifiability: N candidate parameters, rank R
/// (the model allows S), E estimated, F fixed at nominal; ...`.
fn printed_counts(stdout: &str) -> [usize; 5] {
    let line = stdout
        .lines()
        .find(|l| l.starts_with("identifiability: "))
        .expect("identifiability line");
    let nums: Vec<usize> = line
        .split(|c: char| !c.is_ascii_digit())
        .filter(|s| !s.is_empty())
        .take(5)
        .map(|s| s.parse().unwrap())
        .collect();
    nums.try_into().unwrap()
}

#[test]
fn lm_on_table1_fixes_what_the_data_do_not_see_and_beats_the_position_only_methods() {
    let sim = Sim::new(&TABLE1);
    let (rep, out) = calibrate(
        &sim,
        "identify.csv",
        Some("validate.csv"),
        &["--method", "lm"],
        "lm",
    );
    let fixed = printed_fixed(&out);
    let names: Vec<&str> = fixed.iter().map(|(n, _)| n.as_str()).collect();
    // The along-axis origin coordinate of each joint, from the URDF text: the largest
    // component of R(rpy)·axis (the joint's axis in its parent frame).
    let urdf = text(&sim.path("nominal.urdf"));
    let along: Vec<String> = BAXTER_LEFT
        .iter()
        .map(|j| {
            let (_, rpy) = urdf_origin(&urdf, j);
            let a = rpy_matrix(rpy) * nalgebra::Vector3::from(urdf_axis(&urdf, j));
            let k = a.iamax();
            format!("{j}.origin.{}", ["x", "y", "z"][k])
        })
        .collect();
    assert_eq!(names[..7], along, "{out}");
    // Then each joint's rotation about its own axis (Baxter's axes are all z).
    let about: Vec<String> = BAXTER_LEFT.iter().map(|j| format!("{j}.dphi.z")).collect();
    assert_eq!(names[7..14], about, "{out}");
    // And w2's tilt after the fit: the true tool point is on w2's axis.
    assert_eq!(names[14..], ["left_w2.dphi.x", "left_w2.dphi.y"], "{out}");
    for (_, why) in &fixed[14..] {
        assert!(
            why.contains("not determined by the data at the solution"),
            "{why}"
        );
    }
    for (_, why) in &fixed[..14] {
        assert!(why.starts_with("in the span of "), "{why}");
    }

    // The report says the same.
    let id = &rep["identifiability"];
    let candidates = strings(&id["candidates"]);
    let kept = strings(&id["kept"]);
    let fixed_before: Vec<String> = id["fixed"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap().to_string())
        .collect();
    let after_fit = strings(&id["fixed_after_fit"]);
    assert_eq!(fixed_before, names[..14]);
    assert_eq!(after_fit, ["left_w2.dphi.x", "left_w2.dphi.y"]);
    // Candidates: the default groups' parameters (7 joints × 6 + the tool point).
    let in_groups: Vec<String> = rep["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| ["positions", "orientations", "tool"].contains(&p["group"].as_str().unwrap()))
        .map(|p| p["name"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(candidates.len(), 45);
    assert_eq!(
        candidates.iter().collect::<BTreeSet<_>>(),
        in_groups.iter().collect::<BTreeSet<_>>()
    );
    // kept and fixed partition the candidates; the estimate is kept minus what the
    // solution check fixed.
    let k: BTreeSet<&String> = kept.iter().collect();
    let f: BTreeSet<&String> = fixed_before.iter().collect();
    assert!(k.is_disjoint(&f));
    assert_eq!(k.union(&f).count(), candidates.len());
    let est: Vec<String> = kept
        .iter()
        .filter(|n| !after_fit.contains(n))
        .cloned()
        .collect();
    assert_eq!(estimated(&rep), est);
    assert_eq!(id["rank"], kept.len());
    assert_eq!(id["structural_rank"], 45 - 14);
    // The printed summary counts: the estimated and the fixed add up to the candidates.
    let [n_cand, rank, structural, n_est, n_fixed] = printed_counts(&out);
    assert_eq!((n_cand, rank, structural), (45, 31, 31), "{out}");
    assert_eq!((n_est, n_fixed), (29, 16), "{out}");

    // The fit.
    let lm = &rep["lm"];
    assert_eq!(lm["converged"], true, "{lm}");
    let term = lm["termination"].as_str().unwrap();
    assert!(
        out.contains(&format!("levenberg-marquardt: {term} after")),
        "{out}"
    );
    assert!(lm["cost"].as_f64().unwrap() < 0.01 * lm["initial_cost"].as_f64().unwrap());
    // Residuals in units of σ: the scale is ≈ 1 when σ (1 mm) is right (151 degrees of
    // freedom: its standard deviation is ≈ 0.06).
    let scale = lm["residual_scale"].as_f64().unwrap();
    assert!((scale - 1.0).abs() < 0.2, "{scale}");
    // Standard errors of exactly the estimated parameters.
    for p in rep["parameters"].as_array().unwrap() {
        let se = p["std_error"].as_f64();
        if p["estimated"] == true {
            let se = se.unwrap_or_else(|| panic!("{p}"));
            // Metres or radians: between 10 µm (µrad) and 5 mm (mrad) on 60 poses.
            assert!(se > 1e-5 && se < 5e-3, "{p}");
        } else {
            assert!(se.is_none(), "{p}");
        }
    }

    // Far better than the position-only methods on the same data.
    let lm_truth = after(&rep, "validate", "vs_truth", "mean_m");
    assert!(lm_truth < 1e-3, "{lm_truth}");
    for m in ["kf", "lsq"] {
        let (r, _) = calibrate(
            &sim,
            "identify.csv",
            Some("validate.csv"),
            &["--method", m],
            m,
        );
        let e = after(&r, "validate", "vs_truth", "mean_m");
        assert!(e > 5e-3, "{m}: {e}");
        assert!(lm_truth < e / 10.0, "lm {lm_truth} vs {m} {e}");
        assert!(r["identifiability"].is_null() && r["lm"].is_null());
    }
}

#[test]
fn params_groups_are_checked_and_select_what_is_estimated() {
    let sim = Sim::new(&TABLE1);
    let poses = sim.s("identify.csv");
    for bad in ["positions,bogus", "positions,,tool", "tool,base,everything"] {
        calibrate_fails(
            &sim,
            &["--method", "lm", "--poses", &poses, "--params", bad],
        )
        .code(2)
        .stderr(contains("--params: unknown parameter group"))
        .stderr(contains(
            "valid groups: positions, orientations, offsets, base, tool",
        ))
        .stderr(contains("hint: "));
    }
    assert!(!sim.path("failed.urdf").exists());
    let (rep, _) = calibrate(
        &sim,
        "identify.csv",
        None,
        &["--method", "lm", "--params", "positions,tool"],
        "pt",
    );
    for p in rep["parameters"].as_array().unwrap() {
        if p["estimated"] == true {
            let g = p["group"].as_str().unwrap();
            assert!(g == "positions" || g == "tool", "{p}");
        }
    }
    // Exactly the paper's 17 identifiable positions (as `urdfcal params` lists them).
    let a = urdfcal()
        .arg("params")
        .args(sim.robot())
        .arg("--json")
        .assert()
        .success();
    let paper = strings(&json_of(&a)["identifiable"]);
    assert_eq!(paper.len(), 17);
    assert_eq!(
        estimated(&rep).iter().collect::<BTreeSet<_>>(),
        paper.iter().collect::<BTreeSet<_>>()
    );
    assert_eq!(strings(&rep["identifiability"]["candidates"]).len(), 24);
}

#[test]
fn too_few_poses_say_how_many_are_needed() {
    let sim = Sim::new(&TABLE1);
    head(&sim, "identify.csv", 5, "five.csv");
    head(&sim, "identify.csv", 6, "six.csv");
    let five = sim.s("five.csv");
    // Default groups: 45 candidates, 31 independent combinations (45 − 7 along-axis
    // coordinates − 7 turns about the axes), 3 equations per pose: 11 poses.
    for method in ["lm", "ekf"] {
        calibrate_fails(&sim, &["--method", method, "--poses", &five])
            .code(2)
            .stderr(contains("five.csv: 5 poses (15 equations)"))
            .stderr(contains("31 independent combinations"))
            .stderr(contains("at least 11"));
    }
    // The 17 positions: 6 poses.
    calibrate_fails(
        &sim,
        &[
            "--method",
            "lm",
            "--params",
            "positions,tool",
            "--poses",
            &five,
        ],
    )
    .code(2)
    .stderr(contains("at least 6"));
    calibrate(
        &sim,
        "six.csv",
        None,
        &["--method", "lm", "--params", "positions,tool"],
        "six",
    );
}

#[test]
fn ekf_reports_its_filter_and_the_paper_preset_is_worse() {
    let sim = Sim::new(&TABLE1);
    let run = |preset: &str, passes: &str| {
        calibrate(
            &sim,
            "identify.csv",
            Some("validate.csv"),
            &[
                "--method",
                "ekf",
                "--ekf-preset",
                preset,
                "--ekf-passes",
                passes,
            ],
            &format!("ekf-{preset}-{passes}"),
        )
        .0
    };
    let stat = run("statistical", "1");
    let paper = run("paper", "1");
    for (rep, preset) in [(&stat, "statistical"), (&paper, "paper")] {
        assert_eq!(rep["method"], "ekf");
        assert!(rep["lm"].is_null());
        let e = &rep["ekf"];
        assert_eq!(e["config"]["preset"], preset, "{e}");
        assert_eq!(e["config"]["passes"], 1);
        assert_eq!(e["pass_changes"].as_array().unwrap().len(), 1);
        assert!(e["nis_mean"].as_f64().unwrap() > 0.0);
        assert!(!rep["identifiability"].is_null());
        // Standard errors only where P is a covariance (the statistical filter).
        for n in estimated(rep) {
            let se = &param(rep, &n)["std_error"];
            assert_eq!(se.is_f64(), preset == "statistical", "{preset} {n}: {se}");
        }
    }
    let (s, p) = (
        after(&stat, "validate", "vs_truth", "mean_m"),
        after(&paper, "validate", "vs_truth", "mean_m"),
    );
    // Measured: 0.71 mm (statistical), 3.03 mm (paper's P0 = Q = 1e-4 I, R = 1e-2 I).
    assert!(s < 1e-3, "{s}");
    assert!(p > 2.0 * s, "paper {p} vs statistical {s}");
    // Re-linearising: one change per pass; the estimate stays as good.
    let two = run("statistical", "2");
    assert_eq!(two["ekf"]["pass_changes"].as_array().unwrap().len(), 2);
    assert!(after(&two, "validate", "vs_truth", "mean_m") < 1e-3);
    calibrate_fails(
        &sim,
        &[
            "--method",
            "ekf",
            "--poses",
            &sim.s("identify.csv"),
            "--ekf-passes",
            "0",
        ],
    )
    .code(2)
    .stderr(contains("--ekf-passes"));
}

#[test]
fn apply_and_validate_rederive_the_lm_outputs_from_the_report() {
    let sim = Sim::new(&TABLE1);
    // The default groups, and joint offsets (written as a turn of the joint's origin
    // about its axis).
    for (tag, params) in [
        ("lm", "positions,orientations,tool"),
        ("lm-offsets", "positions,offsets,tool"),
    ] {
        let (rep, _) = calibrate(
            &sim,
            "identify.csv",
            Some("validate.csv"),
            &["--method", "lm", "--params", params],
            tag,
        );
        let applied = sim.path(&format!("{tag}.applied.urdf"));
        urdfcal()
            .arg("apply")
            .arg("--urdf")
            .arg(sim.path("nominal.urdf"))
            .arg("--corrections")
            .arg(sim.path(&format!("{tag}.json")))
            .arg("--out")
            .arg(&applied)
            .assert()
            .success();
        assert!(
            read(&applied) == read(&sim.path(&format!("{tag}.urdf"))),
            "{tag}: apply gives calibrate's URDF byte for byte"
        );
        let v = validate_json(&sim, tag, "validate.csv");
        assert_validate_reproduces(&v, &rep, tag);
        if tag == "lm-offsets" {
            let offsets: Vec<String> = estimated(&rep)
                .into_iter()
                .filter(|n| n.ends_with(".offset"))
                .collect();
            assert!(offsets.len() >= 4, "{offsets:?}");
            // An estimated offset turns that joint's origin: its rpy changed.
            let (nominal, out) = (
                text(&sim.path("nominal.urdf")),
                text(&sim.path(&format!("{tag}.urdf"))),
            );
            for n in &offsets {
                let j = n.trim_end_matches(".offset");
                let change = param(&rep, n)["estimate"].as_f64().unwrap();
                assert!(change.abs() > 1e-3, "{n}: {change}");
                assert_ne!(urdf_origin(&nominal, j).1, urdf_origin(&out, j).1, "{j}");
            }
        }
    }
}
