//! `urdfcal compare`: every method of `urdfcal::calibrate::compare::all_methods` on the same
//! data, the noise floor and both bounds, as a table and as JSON.

use crate::common::*;
use crate::fixture::Sim;
use crate::helpers::*;
use serde_json::Value;
use urdfcal::calibrate::compare::all_methods;
use urdfcal::calibrate::Method;

/// The method names `compare` runs, with or without sweeps.
fn method_names(with_sweeps: bool) -> Vec<String> {
    all_methods(1e-3)
        .into_iter()
        .filter(|m| {
            let sweeps = m.opts.method.needs_sweeps()
                || (m.opts.method == Method::Lm && m.opts.nonlinear.use_sweeps);
            with_sweeps || !sweeps
        })
        .map(|m| m.name)
        .collect()
}

fn compare(sim: &Sim, sweeps: bool, json: bool) -> assert_cmd::assert::Assert {
    let mut c = urdfcal();
    c.arg("compare")
        .args(sim.robot())
        .arg("--poses")
        .arg(sim.path("identify.csv"))
        .arg("--validate")
        .arg(sim.path("validate.csv"));
    if sweeps {
        c.arg("--sweeps").arg(sim.path("sweeps.csv"));
    }
    if json {
        c.arg("--json");
    }
    c.assert().success()
}

/// The printed row that starts with `name` (followed by two spaces): its numbers.
fn row(table: &str, name: &str) -> Vec<f64> {
    let line = table
        .lines()
        .find(|l| l.starts_with(&format!("{name}  ")))
        .unwrap_or_else(|| panic!("no row '{name}' in\n{table}"));
    line[name.len()..]
        .split_whitespace()
        .map(|s| s.parse().unwrap_or_else(|_| panic!("{line}")))
        .collect()
}

fn mean(v: &Value) -> f64 {
    v["mean_m"].as_f64().unwrap()
}

#[test]
fn compare_runs_every_method_with_the_noise_floor_and_both_bounds() {
    let sim = Sim::new(&TABLE1);
    let methods = method_names(true);
    assert!(methods.len() >= 9, "{methods:?}");
    let table = stdout_of(&compare(&sim, true, false));
    let js = json_of(&compare(&sim, true, true));

    // JSON: the nominal model, then each method by name, none failed.
    let rows = js["methods"].as_array().unwrap();
    let names: Vec<&str> = rows.iter().map(|m| m["name"].as_str().unwrap()).collect();
    assert_eq!(names[0], "nominal model");
    assert_eq!(names[1..], methods);
    for m in rows {
        assert!(m["error"].is_null(), "{m}");
        assert!(
            mean(&m["vs_measured"]) > 1e-3 && mean(&m["vs_truth"]) > 1e-4,
            "{m}"
        );
        // The table prints the same numbers (mm, 3 decimals): mean, max, std, vs truth.
        let r = row(&table, m["name"].as_str().unwrap());
        let want = [
            mean(&m["vs_measured"]),
            m["vs_measured"]["max_m"].as_f64().unwrap(),
            m["vs_measured"]["std_m"].as_f64().unwrap(),
            mean(&m["vs_truth"]),
        ];
        for (got, w) in r.iter().zip(want) {
            assert!((got - w * 1e3).abs() <= 5e-4 + 1e-9, "{m}: {r:?}");
        }
    }
    // The noise floor 2σ√(2/π) at σ = 1 mm, and both bounds.
    let floor = 2e-3 * (2.0 / std::f64::consts::PI).sqrt();
    assert!((js["noise_floor_mean_m"].as_f64().unwrap() - floor).abs() < 1e-15);
    assert_eq!(row(&table, "noise floor 2σ√(2/π)"), [1.596]);
    // The labels carry the real counts.
    assert_eq!(js["bound_parameters"], 17);
    let k = js["bound_lm_parameter_count"].as_u64().unwrap();
    assert!(k > 17, "{k}");
    for (key, label) in [
        ("bound", "estimation bound (17 paper positions)".to_string()),
        (
            "bound_lm_parameters",
            format!("estimation bound (lm's {k} parameters)"),
        ),
    ] {
        let b = &js[key];
        let (m, t) = (
            b["vs_measured_mean_m"].as_f64().unwrap(),
            b["vs_truth_mean_m"].as_f64().unwrap(),
        );
        assert!(m > floor && t > 0.0 && t < m, "{key}: {b}");
        let r = row(&table, &label);
        assert!((r[0] - m * 1e3).abs() <= 5e-4 + 1e-9 && (r[1] - t * 1e3).abs() <= 5e-4 + 1e-9);
    }

    // `compare`'s lm is `calibrate --method lm` (without the sweeps), bound included
    // (with the stated σ: `compare` on simulated data does not rescale it).
    let (rep, _) = calibrate(
        &sim,
        "identify.csv",
        Some("validate.csv"),
        &["--method", "lm", "--sigma-fixed"],
        "lm",
    );
    let lm = rows.iter().find(|m| m["name"] == "lm").unwrap();
    for vs in ["vs_measured", "vs_truth"] {
        let (a, b) = (mean(&lm[vs]), after(&rep, "validate", vs, "mean_m"));
        assert!((a - b).abs() < 1e-12, "{vs}: {a} vs {b}");
        let key = format!("{vs}_mean_m");
        let (a, b) = (
            js["bound_lm_parameters"][&key].as_f64().unwrap(),
            rep["bound"][&key].as_f64().unwrap(),
        );
        assert!((a - b).abs() < 1e-12, "bound {vs}: {a} vs {b}");
    }
}

#[test]
fn compare_without_sweeps_skips_the_methods_that_use_them_and_says_so() {
    let sim = Sim::new(&TABLE1);
    let a = compare(&sim, false, false);
    let (table, err) = (stdout_of(&a), stderr_of(&a));
    let kept = method_names(false);
    let skipped: Vec<String> = method_names(true)
        .into_iter()
        .filter(|n| !kept.contains(n))
        .collect();
    assert!(
        skipped.iter().any(|n| n.starts_with("axis+kf")),
        "{skipped:?}"
    );
    assert!(skipped.contains(&"lm + sweeps".to_string()), "{skipped:?}");
    for n in &kept {
        row(&table, n);
    }
    for n in &skipped {
        assert!(!table.contains(n.as_str()), "{n} in\n{table}");
        assert!(err.contains(n.as_str()), "{err}");
    }
    assert!(err.contains("note: no --sweeps"), "{err}");
}

#[test]
fn compare_where_every_method_fails_exits_2() {
    // Three identification poses: too few for every method.
    let sim = Sim::new(&["--n-identify", "3", "--n-validate", "10"]);
    let a = urdfcal()
        .arg("compare")
        .args(sim.robot())
        .arg("--poses")
        .arg(sim.path("identify.csv"))
        .arg("--validate")
        .arg(sim.path("validate.csv"))
        .assert()
        .code(2);
    let err = stderr_of(&a);
    assert!(err.contains("every method failed"), "{err}");
    assert!(err.contains("poses"), "{err}");
}

#[test]
fn negative_numbers_reach_the_options_own_checks() {
    // `--noise-mm -1` as two words: the option's check answers, not clap's
    // "unexpected argument '-1'".
    let a = urdfcal()
        .args(["demo", "--noise-mm", "-1", "--out"])
        .arg(tempfile::tempdir().unwrap().path().join("d"))
        .assert()
        .code(2);
    let err = stderr_of(&a);
    assert!(
        err.contains("--noise-mm must be a non-negative number, got -1"),
        "{err}"
    );
    let a = urdfcal()
        .args([
            "compare",
            "--sigma-mm",
            "-0.5",
            "--poses",
            "p.csv",
            "--validate",
            "v.csv",
        ])
        .assert()
        .code(2);
    assert!(
        !stderr_of(&a).contains("unexpected argument"),
        "{}",
        stderr_of(&a)
    );
}
