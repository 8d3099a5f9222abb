//! The summary table of a study ([`super::study`]): one [`StudyRow`] per model over the
//! trials (`urdfcal study`'s table and `rows` in its `--json`, the Python `study`'s
//! `rows`).
//!
//! Rows, in order:
//! 1. `nominal (before)`: the nominal model;
//! 2. one per method, in the trials' order (the first trial's names): over the trials
//!    where it ran, `failed` counting the others, `error` the first failure's message;
//! 3. `estimation bound (lm's K parameters)` when some trial has the bound of the first
//!    `lm` method's parameters (`K-L` when the trials' counts differ);
//! 4. `estimation bound (paper's N positions)`: the bound for the paper's position
//!    parameters.
//!
//! Each figure is the [`median_band`] (median, 5 % and 95 % by linear interpolation) of
//! the per-trial mean validation error (m), against the measurements and against the
//! truth; a band over no trial (a method that failed in all) is NaN.

use super::study::{median_band, Trial};
use crate::report::Bound;

/// One row of a study's summary (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct StudyRow {
    /// The model: `nominal (before)`, a method's name or a bound's label.
    pub name: String,
    /// Median, 5 % and 95 % over the trials of the mean validation error against the
    /// measurements (m).
    pub meas: (f64, f64, f64),
    /// The same against the truth (m; NaN where no trial knows it).
    pub truth: (f64, f64, f64),
    /// Trials in which the method failed (0 for the nominal model and the bounds).
    pub failed: usize,
    /// The first failed trial's reason, when the method failed in some trial.
    pub error: Option<String>,
}

fn band_of(values: impl Iterator<Item = f64>) -> (f64, f64, f64) {
    median_band(&values.collect::<Vec<_>>())
}

/// A bound's row over the trials (`bound` picks it from a trial).
fn bound_row(name: String, trials: &[Trial], bound: fn(&Trial) -> Option<Bound>) -> StudyRow {
    StudyRow {
        name,
        meas: band_of(
            trials
                .iter()
                .filter_map(|t| bound(t).map(|b| b.vs_measured_mean_m)),
        ),
        truth: band_of(
            trials
                .iter()
                .filter_map(|t| bound(t).map(|b| b.vs_truth_mean_m)),
        ),
        failed: 0,
        error: None,
    }
}

/// The summary rows of `trials` (module docs); none without trials.
pub fn study_rows(trials: &[Trial]) -> Vec<StudyRow> {
    let Some(first) = trials.first() else {
        return Vec::new();
    };
    let mut rows = vec![StudyRow {
        name: "nominal (before)".into(),
        meas: band_of(trials.iter().map(|t| t.before.vs_measured.mean_m)),
        truth: band_of(
            trials
                .iter()
                .filter_map(|t| t.before.vs_truth.map(|s| s.mean_m)),
        ),
        failed: 0,
        error: None,
    }];
    for (k, m) in first.methods.iter().enumerate() {
        let ok: Vec<_> = trials
            .iter()
            .filter_map(|t| t.methods.get(k)?.result.as_ref().ok())
            .collect();
        rows.push(StudyRow {
            name: m.name.clone(),
            meas: band_of(ok.iter().map(|(_, s)| s.vs_measured.mean_m)),
            truth: band_of(ok.iter().filter_map(|(_, s)| s.vs_truth.map(|x| x.mean_m))),
            failed: trials.len() - ok.len(),
            error: trials
                .iter()
                .find_map(|t| t.methods.get(k)?.result.as_ref().err())
                .map(|e| e.to_string()),
        });
    }
    if trials.iter().any(|t| t.nonlinear_bound.is_some()) {
        rows.push(bound_row(lm_bound_label(trials), trials, |t| {
            t.nonlinear_bound
        }));
    }
    rows.push(bound_row(
        format!(
            "estimation bound (paper's {} positions)",
            first.bound_params
        ),
        trials,
        |t| t.bound,
    ));
    rows
}

/// The label of lm's bound with its parameter count (a range when the trials differ,
/// e.g. where the solution check fixed a parameter in some of them).
fn lm_bound_label(trials: &[Trial]) -> String {
    let ks: Vec<usize> = trials
        .iter()
        .filter_map(|t| t.nonlinear_bound_params)
        .collect();
    match (ks.iter().min(), ks.iter().max()) {
        (Some(a), Some(b)) if a == b => format!("estimation bound (lm's {a} parameters)"),
        (Some(a), Some(b)) => format!("estimation bound (lm's {a}-{b} parameters)"),
        _ => "estimation bound (lm's parameters)".into(),
    }
}
