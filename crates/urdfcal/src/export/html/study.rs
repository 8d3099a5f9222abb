//! The HTML report of a Monte Carlo study (`study --html`): every method's validation
//! mean error over seeded trials, median and 5–95 % band, against the noise floor and
//! the bound.

use super::comparison::{band_cells, bound_band, per_trial};
use super::page::{milli, Page, Tone};
use crate::calibrate::study::{median_band, Trial};
use urdfcal_plot::BoxChart;

/// What [`study_html`] shows besides the trials.
#[derive(Debug, Clone, Copy)]
pub struct StudyPage<'a> {
    /// The page's heading.
    pub title: &'a str,
    /// The line under it (scenario, poses, noise, seeds).
    pub subtitle: &'a str,
    /// The noise floor of the validation poses (m).
    pub noise_floor_m: f64,
}

/// The verdict of a study in one line: the best method's median mean validation error
/// and its 5–95 % band against the nominal model's, the noise floor and the bound of the
/// paper's positions, and the failed fits; `false` when every method failed in every
/// trial, or some fit failed.
pub fn study_verdict_line(trials: &[Trial], noise_floor_m: f64) -> (String, bool, bool) {
    let rows = per_trial(trials);
    let best = rows
        .iter()
        .skip(1)
        .map(|(n, v, _, f)| (n, median_band(v), *f))
        .filter(|(_, b, _)| b.0.is_finite())
        .min_by(|a, b| a.1 .0.total_cmp(&b.1 .0));
    let failures: usize = rows.iter().map(|r| r.3).sum();
    let bound = bound_band(trials);
    let nominal = median_band(&rows[0].1);
    let line = match &best {
        Some((n, b, _)) => format!(
            "best: {n} with a median {} mm mean validation error over {} trials (5–95 %: {}–{} mm), {} mm for the nominal model; noise floor {} mm{}; {}.",
            milli(b.0),
            trials.len(),
            milli(b.1),
            milli(b.2),
            milli(nominal.0),
            milli(noise_floor_m),
            bound
                .map(|b| format!("; the paper's positions' bound {} mm", milli(b.0)))
                .unwrap_or_default(),
            if failures == 0 {
                "no failures".to_string()
            } else {
                format!("warnings: {failures} failed fits over all methods and trials")
            }
        ),
        None => "every method failed in every trial.".into(),
    };
    (line, best.is_some(), failures == 0)
}

/// The HTML report of a study (module docs).
pub fn study_html(trials: &[Trial], pg: &StudyPage<'_>) -> String {
    let mut p = Page::new(pg.title, pg.subtitle);
    let (line, some, clean) = study_verdict_line(trials, pg.noise_floor_m);
    let tone = match (some, clean) {
        (false, _) => Tone::Bad,
        (true, true) => Tone::Ok,
        _ => Tone::Warn,
    };
    p.verdict(tone, "Verdict:", &line);
    trials_section(&mut p, trials, pg.noise_floor_m);
    p.finish(
        pg.title,
        &format!(
            "Written by urdfcal {}. Every trial is seeded; `urdfcal study --json` gives the same figures in SI units.",
            env!("CARGO_PKG_VERSION")
        ),
    )
}

/// The table and the box plot of a set of trials.
pub(crate) fn trials_section(p: &mut Page, trials: &[Trial], noise_floor_m: f64) {
    p.open(
        "study",
        &format!("Mean validation error over {} seeded trials", trials.len()),
    );
    let rows = per_trial(trials);
    let mut table = Vec::new();
    for (name, meas, truth, failed) in &rows {
        let [m, mb] = band_cells(median_band(meas));
        let [t, tb] = band_cells(median_band(truth));
        let label = if meas.is_empty() {
            format!("\u{1}fixed\u{1}{name}")
        } else {
            name.clone()
        };
        table.push(vec![label, m, mb, t, tb, failed.to_string()]);
    }
    if let Some(b) = bound_band(trials) {
        let truth: Vec<f64> = trials
            .iter()
            .filter_map(|t| t.bound.map(|b| b.vs_truth_mean_m))
            .collect();
        let [m, mb] = band_cells(b);
        let [t, tb] = band_cells(median_band(&truth));
        table.push(vec![
            format!(
                "estimation bound (the paper's {} positions)",
                trials[0].bound_params
            ),
            m,
            mb,
            t,
            tb,
            "".into(),
        ]);
    }
    table.push(vec![
        "noise floor 2σ√(2/π)".into(),
        milli(noise_floor_m),
        "".into(),
        "0.000".into(),
        "".into(),
        "".into(),
    ]);
    p.table(
        &[
            "model",
            "median [mm]",
            "5–95 % [mm]",
            "median vs truth [mm]",
            "5–95 % vs truth [mm]",
            "failed trials",
        ],
        1,
        &table,
    );
    let mut chart = BoxChart::new("Mean validation error per trial")
        .y_label("mean position error [mm]")
        .size(1100.0, 420.0);
    // The axis ends at the nominal model's largest mean error: a method worse than the
    // uncalibrated model runs off the top (the table has its figures).
    let top = rows[0]
        .1
        .iter()
        .chain(&rows[0].2)
        .copied()
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max)
        * 1e3;
    let off: Vec<&str> = rows
        .iter()
        .skip(1)
        .filter(|r| r.1.iter().chain(&r.2).any(|x| x * 1e3 > top))
        .map(|r| r.0.as_str())
        .collect();
    if top > 0.0 {
        let t = urdfcal_plot::loose_ticks(0.0, top, 6);
        chart = chart.y_range(urdfcal_plot::AxisRange::Fixed(0.0, t.hi));
    }
    for (name, meas, truth, _) in &rows {
        let mm: Vec<f64> = meas.iter().map(|x| x * 1e3).collect();
        chart.push(name, "vs measurements", &mm);
        if !truth.is_empty() {
            let t: Vec<f64> = truth.iter().map(|x| x * 1e3).collect();
            chart.push(name, "vs truth", &t);
        }
    }
    p.figure(
        &chart.to_svg(),
        &format!(
            "One sample per trial: each trial's mean error on its validation poses. Box: quartiles; whiskers: 5–95 %; diamond: mean; circles: min and max. The axis ends above the nominal model's largest mean error{}.",
            if off.is_empty() {
                String::new()
            } else {
                format!("; beyond it (see the table): {}", off.join(", "))
            }
        ),
    );
    p.close();
}

/// A Markdown summary of a study for issues and pull requests: the verdict
/// ([`study_verdict_line`]) and the table of [`study_html`] (median and 5–95 % band of
/// each method's mean validation error, mm). Table cells escape `|`.
pub fn study_markdown(trials: &[Trial], title: &str, noise_floor_m: f64) -> String {
    use std::fmt::Write as _;
    let cell = |s: &str| s.replace('|', "\\|").replace(['\n', '\r'], " ");
    let mut s = format!("## {}\n\n", cell(title));
    let (line, _, _) = study_verdict_line(trials, noise_floor_m);
    let _ = writeln!(s, "**Verdict:** {line}\n");
    s.push_str("| model | median [mm] | 5–95 % [mm] | median vs truth [mm] | 5–95 % vs truth [mm] | failed trials |\n");
    s.push_str("| --- | ---: | ---: | ---: | ---: | ---: |\n");
    for (name, meas, truth, failed) in per_trial(trials) {
        let [m, mb] = band_cells(median_band(&meas));
        let [t, tb] = band_cells(median_band(&truth));
        let _ = writeln!(
            s,
            "| {} | {m} | {mb} | {t} | {tb} | {failed} |",
            cell(&name)
        );
    }
    let _ = writeln!(
        s,
        "\nNoise floor (a perfect model against the measurements): {} mm.",
        milli(noise_floor_m)
    );
    s
}
