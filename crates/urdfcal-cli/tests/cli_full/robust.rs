//! `calibrate --method lm --robust`: five poses 30 mm off are found, named by their
//! file line (also in a file with CRLF line ends), and the estimate is better for it.

use crate::common::*;
use crate::fixture::{col, rows, Sim};
use crate::helpers::*;
use predicates::str::contains;
use serde_json::Value;

/// Data rows (0-based) corrupted by +30 mm in x, and their file lines (the header is
/// line 1).
const BAD_ROWS: [usize; 5] = [2, 9, 16, 29, 43];

fn bad_lines() -> Vec<u64> {
    BAD_ROWS.iter().map(|&r| r as u64 + 2).collect()
}

/// The identification poses with `BAD_ROWS` moved by +30 mm in x, written with `eol`.
fn corrupted(sim: &Sim, name: &str, eol: &str) -> String {
    let mut r = rows(&sim.path("identify.csv"));
    let x = col(&r, "x");
    for &i in &BAD_ROWS {
        let v: f64 = r[i + 1][x].parse().unwrap();
        r[i + 1][x] = format!("{:?}", v + 0.03);
    }
    let text: String = r.iter().map(|row| row.join(",") + eol).collect();
    std::fs::write(sim.path(name), text).unwrap();
    name.to_string()
}

/// The `lm.downweighted` entries with a weight below `w`: their lines.
fn lines_below(rep: &Value, w: f64) -> Vec<u64> {
    rep["lm"]["downweighted"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|d| d["weight"].as_f64().unwrap() < w)
        .map(|d| d["line"].as_u64().unwrap())
        .collect()
}

#[test]
fn robust_losses_name_the_bad_lines_and_beat_plain_least_squares() {
    let sim = Sim::new(&TABLE1);
    let lf = corrupted(&sim, "bad.csv", "\n");
    let crlf = corrupted(&sim, "bad-crlf.csv", "\r\n");
    let (plain, _) = calibrate(
        &sim,
        &lf,
        Some("validate.csv"),
        // Five poses 30σ off: plain least squares is refused (exit 3), written with
        // --force; the robust fits below pass on their median-based residual scale.
        &["--method", "lm", "--force"],
        "plain",
    );
    assert!(plain["lm"]["downweighted"].as_array().unwrap().is_empty());
    assert_eq!(plain["lm"]["loss"], "None");
    let plain_truth = after(&plain, "validate", "vs_truth", "mean_m");
    for (file, loss, tag) in [(&crlf, "huber:2", "huber"), (&lf, "cauchy:2", "cauchy")] {
        let (rep, out) = calibrate(
            &sim,
            file,
            Some("validate.csv"),
            &["--method", "lm", "--robust", loss],
            tag,
        );
        let lm = &rep["lm"];
        assert_eq!(lm["converged"], true, "{lm}");
        // The five bad poses (≈ 30σ off) have the smallest weights, and only they.
        assert_eq!(lines_below(&rep, 0.2), bad_lines(), "{loss}: {lm}");
        for d in lm["downweighted"].as_array().unwrap() {
            let line = d["line"].as_u64().unwrap();
            assert_eq!(d["pose"].as_u64().unwrap() + 2, line);
            let s = d["residual_sigmas"].as_f64().unwrap();
            if bad_lines().contains(&line) {
                assert!(s > 20.0 && s < 40.0, "{loss}: line {line}: {s}σ");
                assert!(out.contains(&format!("line {line} (")), "{out}");
            } else {
                // Good poses just past the threshold of 2σ.
                assert!(s > 2.0 && s < 5.0, "{loss}: line {line}: {s}σ");
            }
        }
        assert!(out.contains("down-weighted poses: "), "{out}");
        let e = after(&rep, "validate", "vs_truth", "mean_m");
        // Measured: 4.8 mm without, 0.92 (huber) and 0.69 mm (cauchy) with the loss.
        assert!(e < 0.5 * plain_truth, "{loss}: {e} vs {plain_truth}");
        assert!(e < 1.2e-3, "{loss}: {e}");
    }
    // The line numbers are the file's in a CRLF file elsewhere too.
    urdfcal()
        .arg("validate")
        .args(sim.robot())
        .arg("--poses")
        .arg(sim.path(&crlf))
        .arg("--out")
        .arg(sim.path("errors.csv"))
        .assert()
        .success();
    let e = rows(&sim.path("errors.csv"));
    assert_eq!(e[0][..2], ["pose", "line"]);
    assert_eq!(e[1][..2], ["0", "2"]);
    assert_eq!(e[60][..2], ["59", "61"]);
}

#[test]
fn bad_robust_losses_are_refused() {
    let sim = Sim::new(&TABLE1);
    let poses = sim.s("identify.csv");
    for (bad, says) in [
        ("huber", "expected huber:K or cauchy:K"),
        ("huber:-1", "K must be a positive number"),
        ("huber:0", "K must be a positive number"),
        ("cauchy:nan", "K must be a positive number"),
        ("huber:x", "K must be a positive number"),
        ("tukey:2", "unknown loss"),
    ] {
        calibrate_fails(
            &sim,
            &["--method", "lm", "--poses", &poses, "--robust", bad],
        )
        .code(2)
        .stderr(contains(format!(
            "error: --robust '{}",
            bad.split(':').next().unwrap()
        )))
        .stderr(contains(says));
    }
    assert!(!sim.path("failed.urdf").exists());
}
