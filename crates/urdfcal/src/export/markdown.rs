//! A Markdown summary of a calibration (or a comparison) for issues and pull requests.
//!
//! [`calibration_markdown`] writes, from a [`CalibrationReport`]:
//!
//! 1. the verdict in one line: usable or not ([`CalibrationReport::usability`], the test
//!    of [`crate::calibrate::verdict`]), the mean position error before and after on the
//!    validation poses (else the identification poses) against the noise floor
//!    `2σ√(2/π)` and the estimation bound, and every warning (why the fit is not
//!    usable, data that cannot see some parameters, a fit that did not converge,
//!    poorly determined parameters, axis-fit warnings, skipped sweeps, another
//!    measurement frame);
//! 2. the error table: each pose set (identification, validation) against the
//!    measurements (and the truth when known), mean / max / std before and after, mm;
//! 3. the changed parameters: name, nominal, estimate, change and standard error, in mm
//!    for lengths and mrad for angles (the report itself is SI).
//!
//! [`comparison_markdown`] writes the same kind of summary for every method of a
//! [`Comparison`]. Table cells escape `|` as `\|`.

use crate::calibrate::compare::Comparison;
use crate::calibrate::report::CalibrationReport;
use crate::params::Unit;
use crate::report::{Bound, ErrorStats, ErrorSummary};
use std::fmt::Write as _;

/// What [`comparison_markdown`] needs besides the [`Comparison`].
#[derive(Debug, Clone, Copy)]
pub struct CompareSummaryInput<'a> {
    /// The identification poses file.
    pub identify_file: &'a str,
    /// Number of identification poses.
    pub n_identify: usize,
    /// The validation poses file.
    pub validate_file: &'a str,
    /// Number of validation poses.
    pub n_validate: usize,
    /// The noise floor of the validation poses (m).
    pub noise_floor_m: f64,
    /// A prior calibration on the validation poses (`compare --report`, `--compliance`):
    /// its label and errors, a row after the methods (never the best: it was not fitted
    /// to these data).
    pub prior: Option<(&'a str, ErrorSummary)>,
}

fn mm(x: f64) -> String {
    if x.is_finite() {
        format!("{:.3}", x * 1e3)
    } else {
        "-".into()
    }
}

/// A table cell: `|` escaped, line breaks as spaces.
fn cell(s: &str) -> String {
    s.replace('\\', "\\\\")
        .replace('|', "\\|")
        .replace(['\n', '\r'], " ")
}

fn table(out: &mut String, header: &[&str], right_from: usize, rows: &[Vec<String>]) {
    let _ = writeln!(out, "| {} |", header.join(" | "));
    let align: Vec<&str> = (0..header.len())
        .map(|k| if k >= right_from { "---:" } else { "---" })
        .collect();
    let _ = writeln!(out, "| {} |", align.join(" | "));
    for r in rows {
        let cells: Vec<String> = r.iter().map(|c| cell(c)).collect();
        let _ = writeln!(out, "| {} |", cells.join(" | "));
    }
}

fn bound_text(b: Option<Bound>) -> String {
    b.map(|b| {
        format!(
            "; estimation bound {} mm vs measurements ({} mm vs truth)",
            mm(b.vs_measured_mean_m),
            mm(b.vs_truth_mean_m)
        )
    })
    .unwrap_or_default()
}

/// The warnings of a report, one sentence each (module docs).
pub fn warnings(r: &CalibrationReport) -> Vec<String> {
    let mut w = Vec::new();
    if let Some(u) = &r.usability {
        w.extend(u.reasons.iter().cloned());
        if u.forced {
            w.push("written with --force although not usable".into());
        }
    }
    if let Some(id) = &r.identifiability {
        if let Some(u) = &id.unseen {
            w.push(u.clone());
        }
        if !id.near_unidentifiable.is_empty() {
            w.push(format!(
                "poorly determined (kept): {}",
                id.near_unidentifiable.join(", ")
            ));
        }
    }
    if let Some(lm) = r.lm.as_ref().filter(|l| !l.converged) {
        w.push(format!(
            "Levenberg–Marquardt did not converge ({:?} after {} iterations)",
            lm.termination, lm.iterations
        ));
    }
    for s in &r.sweeps {
        for a in &s.warnings {
            w.push(format!("sweep of '{}': {a}", s.joint));
        }
    }
    if !r.skipped_sweeps.is_empty() {
        w.push(format!(
            "{} sweep group(s) skipped: {}",
            r.skipped_sweeps.len(),
            r.skipped_sweeps
                .iter()
                .map(|s| s.joint.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    if r.frame_check.as_ref().is_some_and(|f| f.another_frame) && r.base_frame.is_none() {
        w.push("the measurements look like another frame than the base link, and the base frame was not estimated".into());
    }
    w
}

/// The verdict line of [`calibration_markdown`] (without Markdown emphasis).
pub fn verdict_line(r: &CalibrationReport) -> String {
    let verdict = match &r.usability {
        Some(u) if u.usable => "usable".to_string(),
        Some(_) => "NOT usable".to_string(),
        None => "not tested".to_string(),
    };
    let accuracy = match r.validate.as_ref().or(r.identify.as_ref()) {
        Some(ba) => format!(
            "mean position error on {} ({} {} poses) {} mm before, {} mm after; noise floor {} mm{}",
            ba.file,
            ba.n_poses,
            if r.validate.is_some() {
                "validation"
            } else {
                "identification"
            },
            mm(ba.before.vs_measured.mean_m),
            mm(ba.after.vs_measured.mean_m),
            mm(r.noise_floor_mean_m),
            bound_text(r.bound)
        ),
        None => "no poses to measure the accuracy on".into(),
    };
    let w = warnings(r);
    let warn = if w.is_empty() {
        "no warnings".to_string()
    } else {
        format!("warnings: {}", w.join("; "))
    };
    format!("{verdict}: {accuracy}; {warn}.")
}

fn unit_scale(u: Unit) -> &'static str {
    match u {
        Unit::Metre => "mm",
        Unit::Radian => "mrad",
        Unit::RadianPerNewtonMetre => "mrad/(N m)",
        Unit::MetrePerNewton => "mm/N",
        Unit::Kilogram => "g",
    }
}

/// The Markdown summary of a calibration report (module docs).
pub fn calibration_markdown(r: &CalibrationReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "## urdfcal calibration: method {} on {} -> {}\n",
        cell(&r.method),
        r.base,
        r.tip
    );
    let _ = writeln!(s, "**Verdict:** {}\n", verdict_line(r));
    let _ = writeln!(s, "### Position error [mm]\n");
    let mut rows = Vec::new();
    for (set, ba) in [("identify", &r.identify), ("validate", &r.validate)] {
        let Some(ba) = ba else { continue };
        let mut row = |vs: &str, b: Option<ErrorStats>, a: Option<ErrorStats>| {
            if let (Some(b), Some(a)) = (b, a) {
                rows.push(vec![
                    format!("{set}: {} ({})", ba.file, ba.n_poses),
                    vs.to_string(),
                    mm(b.mean_m),
                    mm(b.max_m),
                    mm(b.std_m),
                    mm(a.mean_m),
                    mm(a.max_m),
                    mm(a.std_m),
                ]);
            }
        };
        row(
            "measured",
            Some(ba.before.vs_measured),
            Some(ba.after.vs_measured),
        );
        row("truth", ba.before.vs_truth, ba.after.vs_truth);
    }
    if rows.is_empty() {
        s.push_str("No poses: no position errors.\n");
    } else {
        table(&mut s, &super::POSITION_ERROR_COLUMNS, 2, &rows);
        let _ = writeln!(
            s,
            "\nNoise floor (a perfect model against the measurements): {} mm{}.",
            mm(r.noise_floor_mean_m),
            bound_text(r.bound)
        );
    }
    let changed: Vec<_> = r
        .parameters
        .iter()
        .filter(|p| p.estimated && p.estimate != p.nominal)
        .collect();
    let n_estimated = r.parameters.iter().filter(|p| p.estimated).count();
    let _ = writeln!(s, "\n### Changed parameters\n");
    if changed.is_empty() {
        s.push_str("No parameter changed.\n");
    } else {
        let rows: Vec<Vec<String>> = changed
            .iter()
            .map(|p| {
                let k = |x: f64| format!("{:.3}", x * 1e3);
                vec![
                    p.name.clone(),
                    unit_scale(p.unit).to_string(),
                    k(p.nominal),
                    k(p.estimate),
                    k(p.estimate - p.nominal),
                    p.std_error.map(k).unwrap_or_else(|| "-".into()),
                ]
            })
            .collect();
        table(&mut s, &super::PARAMETER_COLUMNS, 2, &rows);
    }
    let _ = writeln!(
        s,
        "\n{} of {} parameters estimated, {} changed; {} joint origin(s) corrected{}.",
        n_estimated,
        r.parameters.len(),
        changed.len(),
        r.origins.len(),
        r.out_file
            .as_deref()
            .map(|f| format!(" in {f}"))
            .unwrap_or_default()
    );
    s
}

/// The verdict line of [`comparison_markdown`] (without Markdown emphasis): the best
/// method's validation mean error against the nominal model's, the noise floor and the
/// bounds, and the failed or skipped methods.
pub fn comparison_verdict_line(c: &Comparison, input: &CompareSummaryInput<'_>) -> String {
    let best = c
        .methods
        .iter()
        .filter_map(|m| m.result.as_ref().ok().map(|(_, e)| (m, e)))
        .filter(|(_, e)| e.vs_measured.mean_m.is_finite())
        .min_by(|a, b| a.1.vs_measured.mean_m.total_cmp(&b.1.vs_measured.mean_m));
    let failed: Vec<_> = c
        .methods
        .iter()
        .filter_map(|m| m.result.as_ref().err().map(|e| (m.name.as_str(), e)))
        .collect();
    let mut warn = Vec::new();
    if !failed.is_empty() {
        warn.push(format!(
            "failed: {}",
            failed
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    if !c.skipped.is_empty() {
        warn.push(format!("skipped (no sweeps): {}", c.skipped.join(", ")));
    }
    let lm_bound = c.nonlinear_bound.map(|b| {
        format!(
            "; lm's bound {} mm ({} parameters)",
            mm(b.vs_measured_mean_m),
            c.nonlinear_bound_params.unwrap_or(0)
        )
    });
    let verdict = match best {
        Some((m, e)) => format!(
            "best: {} with {} mm mean validation error ({} {} poses), {} mm for the nominal model; noise floor {} mm{}{}",
            m.name,
            mm(e.vs_measured.mean_m),
            input.n_validate,
            input.validate_file,
            mm(c.before.vs_measured.mean_m),
            mm(input.noise_floor_m),
            lm_bound.unwrap_or_default(),
            c.bound
                .map(|b| format!(
                    "; the paper's positions' bound {} mm ({} parameters)",
                    mm(b.vs_measured_mean_m),
                    c.bound_params
                ))
                .unwrap_or_default()
        ),
        None => "every method failed".into(),
    };
    let warn = if warn.is_empty() {
        "no warnings".into()
    } else {
        format!("warnings: {}", warn.join("; "))
    };
    format!("{verdict}; {warn}.")
}

/// The Markdown summary of a comparison: the verdict line (the best method's validation
/// mean error against the nominal model's, the noise floor and the bounds), the table of
/// every method (mean / max / std on the validation poses, mm; then the prior
/// calibration's row, when there is one) and the failures.
pub fn comparison_markdown(c: &Comparison, input: &CompareSummaryInput<'_>) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "## urdfcal comparison of {} methods\n", c.methods.len());
    let failed: Vec<_> = c
        .methods
        .iter()
        .filter_map(|m| m.result.as_ref().err().map(|e| (m.name.as_str(), e)))
        .collect();
    let _ = writeln!(s, "**Verdict:** {}\n", comparison_verdict_line(c, input));
    let _ = writeln!(
        s,
        "Identification: {} ({} poses); validation: {} ({} poses).\n",
        input.identify_file, input.n_identify, input.validate_file, input.n_validate
    );
    let _ = writeln!(s, "### Validation position error [mm]\n");
    let stat = |e: &ErrorStats| vec![mm(e.mean_m), mm(e.max_m), mm(e.std_m)];
    let truth = |e: Option<ErrorStats>| e.map(|t| mm(t.mean_m)).unwrap_or_else(|| "-".into());
    let mut rows = vec![[
        vec!["nominal model".to_string()],
        stat(&c.before.vs_measured),
        vec![truth(c.before.vs_truth)],
    ]
    .concat()];
    for m in &c.methods {
        rows.push(match &m.result {
            Ok((_, e)) => [
                vec![m.name.clone()],
                stat(&e.vs_measured),
                vec![truth(e.vs_truth)],
            ]
            .concat(),
            Err(_) => vec![
                m.name.clone(),
                "failed".into(),
                "-".into(),
                "-".into(),
                "-".into(),
            ],
        });
    }
    if let Some((name, e)) = &input.prior {
        rows.push(
            [
                vec![name.to_string()],
                stat(&e.vs_measured),
                vec![truth(e.vs_truth)],
            ]
            .concat(),
        );
    }
    table(
        &mut s,
        &["method", "mean", "max", "std", "mean vs truth"],
        1,
        &rows,
    );
    let _ = writeln!(
        s,
        "\nNoise floor (a perfect model against the measurements): {} mm.",
        mm(input.noise_floor_m)
    );
    if !failed.is_empty() {
        s.push_str("\n### Failures\n\n");
        for (n, e) in failed {
            let _ = writeln!(s, "- {n}: {}", cell(&e.to_string()));
        }
    }
    s
}
