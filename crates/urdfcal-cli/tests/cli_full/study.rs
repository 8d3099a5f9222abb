//! `urdfcal study`: seeded trials of every method in each scenario, as JSON; bad
//! arguments exit 2.

use crate::helpers::*;
use predicates::str::contains;
use serde_json::Value;
use urdfcal::calibrate::compare::all_methods;

fn study(args: &[&str]) -> Value {
    let a = urdfcal()
        .arg("study")
        .args([
            "--trials",
            "4",
            "--json",
            "--n-identify",
            "30",
            "--n-validate",
            "30",
        ])
        .args(args)
        .assert()
        .success();
    json_of(&a)
}

/// Checks the rows: the nominal model, every method, the bounds, each with a band.
fn check_rows(js: &Value, what: &str, positions: usize) {
    assert_eq!(js["trials"], 4, "{what}");
    let rows = js["rows"].as_array().unwrap();
    let names: Vec<&str> = rows.iter().map(|r| r["name"].as_str().unwrap()).collect();
    let mut want = vec!["nominal (before)".to_string()];
    want.extend(all_methods(1e-3).into_iter().map(|m| m.name));
    want.push("estimation bound (lm's K parameters)".into());
    want.push(format!("estimation bound (paper's {positions} positions)"));
    // lm's bound carries its parameter count (a range when the trials differ).
    let lm_row = names.len() - 2;
    let count = names[lm_row]
        .strip_prefix("estimation bound (lm's ")
        .and_then(|r| r.strip_suffix(" parameters)"))
        .unwrap_or_else(|| panic!("{what}: {}", names[lm_row]));
    assert!(
        count
            .split('-')
            .all(|k| k.parse::<usize>().is_ok_and(|k| k > positions)),
        "{what}: {count}"
    );
    let mut names: Vec<String> = names.iter().map(|n| n.to_string()).collect();
    names[lm_row] = "estimation bound (lm's K parameters)".into();
    assert_eq!(names, want, "{what}");
    for r in rows {
        for key in ["vs_measured_mean_m", "vs_truth_mean_m"] {
            let b = &r[key];
            let [p5, med, p95] = ["p5", "median", "p95"]
                .map(|k| b[k].as_f64().unwrap_or_else(|| panic!("{what}: {r}")));
            assert!(0.0 < p5 && p5 <= med && med <= p95, "{what}: {r}");
        }
        let failed = r["failed"].as_u64().unwrap();
        assert!(failed <= 4, "{what}: {r}");
        if !r["name"].as_str().unwrap().starts_with("axis+kf (paper") {
            // Only the paper's regression planes may refuse the data.
            assert_eq!(failed, 0, "{what}: {r}");
        }
    }
}

fn median_truth(js: &Value, name: &str) -> f64 {
    js["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == name)
        .unwrap()["vs_truth_mean_m"]["median"]
        .as_f64()
        .unwrap()
}

#[test]
fn study_lists_every_method_in_each_scenario() {
    let t3 = study(&[]);
    check_rows(&t3, "paper-table3", 17);
    assert_eq!(t3["scenario"], "paper-table3", "the flag's spelling");
    let t1 = study(&["--scenario", "paper-table1"]);
    check_rows(&t1, "paper-table1", 17);
    // Table 1's orientations: the position-only methods are stuck, lm is not.
    assert!(median_truth(&t1, "lsq") > 5e-3);
    assert!(median_truth(&t1, "lm") < 1.5e-3);
    let robot = data("test_robot.urdf");
    let rnd = study(&[
        "--scenario",
        "random",
        "--urdf",
        robot.to_str().unwrap(),
        "--tip",
        "tool_link",
    ]);
    // The label counts the test robot's own identifiable positions.
    let chain = urdfcal::Chain::new(
        &urdfcal::Urdf::from_file(&robot).unwrap(),
        "base_link",
        "tool_link",
    )
    .unwrap();
    let n = urdfcal::params::scheme::paper_scheme(&chain)
        .identifiable
        .len();
    assert_ne!(n, 17);
    check_rows(&rnd, "random", n);
    assert!(median_truth(&rnd, "lm") < median_truth(&rnd, "nominal (before)") / 3.0);
}

#[test]
fn study_refuses_bad_arguments() {
    urdfcal()
        .args(["study", "--trials", "0"])
        .assert()
        .code(2)
        .stderr(contains("--trials must be at least 1"));
    let robot = data("test_robot.urdf");
    urdfcal()
        .args([
            "study",
            "--trials",
            "2",
            "--scenario",
            "paper-table1",
            "--urdf",
        ])
        .arg(&robot)
        .assert()
        .code(2)
        .stderr(contains("the paper scenarios use the embedded Baxter"))
        .stderr(contains("hint: use --scenario random"));
}
