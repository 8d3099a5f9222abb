//! `study --scenario paper-experiment` (over seeds, `--effects-table`) and
//! `compare --report/--compliance` (a prior calibration's row).

use super::helpers::*;
use serde_json::Value;
use std::path::Path;

const TWIN: [&str; 6] = [
    "--urdf",
    "nominal.urdf",
    "--tip",
    "left_wrist",
    "--tool",
    "0,0,0.1586",
];

fn row<'a>(j: &'a Value, name: &str) -> &'a Value {
    j["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == name)
        .unwrap_or_else(|| panic!("no row {name}: {j}"))
}

fn method<'a>(j: &'a Value, name: &str) -> &'a Value {
    j["methods"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"].as_str().unwrap().starts_with(name))
        .unwrap_or_else(|| panic!("no method {name}: {j}"))
}

fn simulate_twin(d: &Path, seed: &str, extra: &[&str]) {
    let counts = ["--n-identify", "60", "--n-validate", "30", "--seed", seed];
    super::twin_setup::simulate_twin_into(d, &[&counts[..], extra].concat());
}

fn compare_twin(d: &Path, extra: &[&str]) -> Value {
    let a = urdfcal()
        .current_dir(d)
        .arg("compare")
        .args(TWIN)
        .args(["--poses", "identify.csv", "--validate", "validate.csv"])
        .args(["--sweeps", "sweeps.csv", "--truth", "truth.json", "--json"])
        .args(extra)
        .assert()
        .success();
    json_of(&a)
}

#[test]
fn the_twins_study_keeps_lm_with_compliance_within_20_percent_of_the_full_bound() {
    let a = urdfcal()
        .args(["study", "--scenario", "paper-experiment", "--trials", "3"])
        .args(["--n-identify", "60", "--n-validate", "30", "--json"])
        .assert()
        .success();
    let j = json_of(&a);
    assert_eq!(j["trials"], 3);
    assert!(j["noise_m"].is_null());
    let per_seed: Vec<f64> = j["twin"]["ratio_lm_compliance_to_full_bound"]["per_seed"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    println!("lm + compliance / full bound per seed: {per_seed:?}");
    assert_eq!(per_seed.len(), 3);
    for r in &per_seed {
        assert!((0.8..=1.2).contains(r), "{per_seed:?}");
    }
    let bound = row(&j, "bound of the full model (+ compliance, joint noise)");
    let b = bound["vs_truth_mean_m"]["median"].as_f64().unwrap();
    let geo = row(&j, "lm (geometry only)")["vs_truth_mean_m"]["median"]
        .as_f64()
        .unwrap();
    assert!(geo > 3.0 * b, "geometry only {geo} against the bound {b}");
    for name in [
        "nominal (before)",
        "axis + kf (paper kf settings, tls planes)",
        "lsq (positions)",
        "ekf (geometry + compliance)",
    ] {
        assert_eq!(row(&j, name)["failed"], 0);
    }
    // The study's seed 1 is what simulate + compare --truth give with that seed (the
    // files written and read back, the full bound computed by compare).
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    simulate_twin(d, "1", &[]);
    let c = compare_twin(d, &[]);
    let lm = method(&c, "lm (geometry + compliance)")["vs_truth"]["mean_m"]
        .as_f64()
        .unwrap();
    let fb = c["bound_full_model"]["vs_truth_mean_m"].as_f64().unwrap();
    assert!(
        (lm / fb - per_seed[1]).abs() < 1e-6 * per_seed[1],
        "compare {lm} / {fb} against the study's {}",
        per_seed[1]
    );
}

#[test]
fn the_effects_table_has_every_row_and_matches_the_study_of_one_configuration() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let a = urdfcal()
        .current_dir(d)
        .args(["study", "--scenario", "paper-experiment", "--effects-table"])
        .args(["--trials", "1", "--n-identify", "40", "--n-validate", "20"])
        .args(["--json", "--html", "e.html", "--markdown", "e.md"])
        .assert()
        .success();
    let j = json_of(&a);
    let rows = j["effects_table"].as_array().unwrap();
    let labels: Vec<&str> = rows.iter().map(|r| r["label"].as_str().unwrap()).collect();
    assert_eq!(labels.len(), 12, "{labels:?}");
    assert_eq!(labels[0], "all");
    assert_eq!(labels[1], "all but compliance");
    assert_eq!(labels[6], "compliance alone");
    assert_eq!(labels[11], "none");
    effects_pages_are_the_json(&text(&d.join("e.html")), &text(&d.join("e.md")), rows);
    let get = |label: &str, col: &str| -> f64 {
        rows.iter().find(|r| r["label"] == label).unwrap()["vs_truth_mean_m"][col]
            .as_f64()
            .unwrap_or_else(|| panic!("{label} {col}: {j}"))
    };
    // Compliance alone: identifying it brings lm from the sag down to a twentieth.
    let geo = get("compliance alone", "lm (geometry only)");
    let with = get("compliance alone", "lm (geometry + compliance)");
    println!("compliance alone: lm geometry {geo} m, with compliance {with} m");
    assert!(geo > 1e-3 && with < geo / 20.0, "{geo} {with}");
    // Without tracker noise the bound is the joint-side noise's (σ floored, not 1 mm).
    let b = get("all but tracker-noise", "bound of the full model");
    assert!(b > 1e-4 && b < 2e-3, "{b}");
    assert!(get("none", "bound of the full model") < 1e-5);
    // One row against `study --effects` of the same configuration.
    let s = urdfcal()
        .args([
            "study",
            "--scenario",
            "paper-experiment",
            "--effects",
            "backlash",
        ])
        .args(["--trials", "1", "--n-identify", "40", "--n-validate", "20"])
        .arg("--json")
        .assert()
        .success();
    let s = json_of(&s);
    for (col, name) in [
        ("lsq (positions)", "lsq (positions)"),
        (
            "bound of the full model",
            "bound of the full model (+ compliance, joint noise)",
        ),
    ] {
        let x = row(&s, name)["vs_truth_mean_m"]["median"].as_f64().unwrap();
        let y = get("backlash alone", col);
        assert!((x - y).abs() < 1e-12, "{col}: {x} {y}");
    }
}

/// A `calibrate` report on the twin's files (`params` the groups), in `d`.
fn calibrate(d: &Path, params: &str, report: &str) {
    let out = urdfcal()
        .current_dir(d)
        .arg("calibrate")
        .args(TWIN)
        .args(["--poses", "identify.csv", "--params", params])
        .args(["--out", &format!("{report}.urdf"), "--report"])
        .arg(format!("{report}.json"))
        // The residuals are above the tracker's σ (the geometry-only fit keeps the sag,
        // the compliant one the twin's small model limits): the verdict refuses them
        // (exit 3), --force writes the report.
        .arg("--force")
        .output()
        .unwrap();
    assert!(
        matches!(out.status.code(), Some(0 | 3)),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(d.join(format!("{report}.json")).exists());
}

fn validate_mean(d: &Path, urdf: &str, report: &str, extra: &[&str]) -> (f64, f64) {
    let a = urdfcal()
        .current_dir(d)
        .args(["validate", "--urdf", urdf, "--tip", "left_wrist"])
        .args(["--report", report, "--poses", "validate.csv", "--json"])
        .args(extra)
        .assert()
        .success();
    let v = json_of(&a);
    (
        v["vs_measured"]["mean_m"].as_f64().unwrap(),
        v["vs_truth"]["mean_m"].as_f64().unwrap(),
    )
}

#[test]
fn compare_reports_a_prior_calibration_as_validate_does() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    // Compliance and tracker noise only: the compliant fit then has little left.
    simulate_twin(d, "0", &["--without", "backlash,jitter,quantisation"]);
    calibrate(
        d,
        "positions,orientations,offsets,base,tool,compliance",
        "rc",
    );
    calibrate(d, "positions,orientations,offsets,base,tool", "rg");
    let inputs: Vec<Vec<u8>> = ["rc.json", "identify.csv", "validate.csv"]
        .iter()
        .map(|n| read(&d.join(n)))
        .collect();
    // With its compliances (applied by default).
    let pages = [
        ["--report", "rc.json"],
        ["--html", "c.html"],
        ["--markdown", "c.md"],
    ];
    let c = compare_twin(d, &pages.concat());
    let p = &c["prior_calibration"];
    let label = "prior calibration (rc.json) + its compliance";
    assert_eq!(p["name"], label);
    // The pages show the row as the terminal does, with the JSON's figures.
    let html = text(&d.join("c.html"));
    let md = text(&d.join("c.md"));
    let h = assert_cells_are_the_json(&html_row(&html, label), p, "HTML");
    let mk = assert_cells_are_the_json(&markdown_row(&md, label), p, "Markdown");
    println!("prior row [mm]: HTML {h:?}, Markdown {mk:?}");
    let row = method(&c, "prior calibration (rc.json)");
    let (m, tr) = (
        row["vs_measured"]["mean_m"].as_f64().unwrap(),
        row["vs_truth"]["mean_m"].as_f64().unwrap(),
    );
    let (vm, vt) = validate_mean(d, "nominal.urdf", "rc.json", &[]);
    assert!(
        (m - vm).abs() < 1e-12 && (tr - vt).abs() < 1e-12,
        "{m} {vm} {tr} {vt}"
    );
    // On the URDF calibrate wrote, with the report's tool and base: the same model.
    let (wm, _) = validate_mean(d, "rc.urdf", "rc.json", &[]);
    assert!((m - wm).abs() < 1e-9, "{m} {wm}");
    // The row is the compliant fit's: near lm with compliance, far below geometry only.
    let lm = method(&c, "lm (geometry + compliance)")["vs_truth"]["mean_m"]
        .as_f64()
        .unwrap();
    let geo = method(&c, "lm (geometry only)")["vs_truth"]["mean_m"]
        .as_f64()
        .unwrap();
    println!("prior {tr} m, lm + compliance {lm} m, lm geometry {geo} m");
    assert!(tr < 1.5 * lm && tr < geo / 2.0, "{tr} {lm} {geo}");
    // The same report without its compliances: the sag is back.
    let text = std::fs::read_to_string(d.join("rc.json")).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v.as_object_mut().unwrap().remove("compliance");
    std::fs::write(d.join("rn.json"), serde_json::to_string(&v).unwrap()).unwrap();
    let n = compare_twin(d, &["--report", "rn.json"]);
    let nt = method(&n, "prior calibration (rn.json)")["vs_truth"]["mean_m"]
        .as_f64()
        .unwrap();
    assert!(nt > 3.0 * tr, "without compliance {nt}, with {tr}");
    // ... and given back with --compliance (the report itself holds them).
    let b = compare_twin(d, &["--report", "rn.json", "--compliance", "rc.json"]);
    let bt = method(&b, "prior calibration (rn.json)")["vs_truth"]["mean_m"]
        .as_f64()
        .unwrap();
    assert!((bt - tr).abs() < 1e-12, "{bt} {tr}");
    // A geometry-only report: the same validate figures, and no compliance applied.
    let g = compare_twin(d, &["--report", "rg.json"]);
    let gt = method(&g, "prior calibration (rg.json)")["vs_truth"]["mean_m"]
        .as_f64()
        .unwrap();
    let (_, gv) = validate_mean(d, "nominal.urdf", "rg.json", &[]);
    assert!((gt - gv).abs() < 1e-12 && gt > 3.0 * tr, "{gt} {gv} {tr}");
    for (n, before) in ["rc.json", "identify.csv", "validate.csv"]
        .iter()
        .zip(&inputs)
    {
        assert_eq!(&read(&d.join(n)), before, "{n} changed");
    }
}

/// The `--effects-table` pages: every row of the JSON, each cell its figure (mm, three
/// decimals; `-` for null), the columns in the terminal's order.
fn effects_pages_are_the_json(html: &str, md: &str, rows: &[Value]) {
    const KEYS: [&str; 7] = [
        "nominal",
        "axis + kf (paper kf settings, tls planes)",
        "lsq (positions)",
        "axis (tls planes, nominal positions)",
        "lm (geometry only)",
        "lm (geometry + compliance)",
        "bound of the full model",
    ];
    let heads = "| effects | nominal | axis+kf | lsq | axis | lm geometry | lm + compliance | full-model bound |";
    assert!(md.lines().any(|l| l == heads), "{md}");
    assert!(html.contains("<th>effects</th><th class=\"n\">nominal</th>"));
    let lower = html.to_lowercase();
    for bad in ["http", "src=", "href=", "<script", "<link", "<img"] {
        assert!(!lower.contains(bad), "the effects page contains {bad}");
    }
    let mut cells = 0;
    for r in rows {
        let label = r["label"].as_str().unwrap();
        for (what, page) in [
            ("HTML", html_row(html, label)),
            ("Markdown", markdown_row(md, label)),
        ] {
            assert_eq!(page.len(), KEYS.len(), "{what} {label}: {page:?}");
            for (cell, key) in page.iter().zip(KEYS) {
                let want = r["vs_truth_mean_m"][key].as_f64();
                cell_is(cell, want, &format!("{what} {label} {key}"));
                cells += 1;
            }
        }
    }
    assert_eq!(cells, 2 * 12 * KEYS.len());
    println!(
        "effects pages: {cells} cells equal the JSON's; all: {:?}",
        html_row(html, "all")
    );
}
