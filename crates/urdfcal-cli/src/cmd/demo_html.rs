//! `demo --html` and `demo --markdown`: the demo's trial as a comparison of methods
//! ([`urdfcal::export::html::comparison_html`], [`urdfcal::export::comparison_markdown`]),
//! with the truth of the simulation, the paper's Table 4 and, with `--trials`, the study.

use crate::common::{write_texts, CliResult};
use std::path::Path;
use urdfcal::calibrate::compare::Comparison;
use urdfcal::calibrate::study::Trial;
use urdfcal::export::html::{comparison_html, ComparisonPage};
use urdfcal::export::{comparison_markdown, CompareSummaryInput};
use urdfcal::report::noise_floor_mean;
use urdfcal::sim::paper::{TABLE4_AFTER_MM, TABLE4_BEFORE_MM};
use urdfcal::sim::{self, Simulation};

/// Writes the files asked for (`sigma_m`: the pose noise where the poses carry none) (none when both are `None`), together or neither.
pub fn write(
    s: &Simulation,
    trial: &Trial,
    trials: Option<&[Trial]>,
    sigma_m: f64,
    html: Option<&Path>,
    markdown: Option<&Path>,
) -> CliResult {
    if html.is_none() && markdown.is_none() {
        return Ok(());
    }
    let c = Comparison {
        before: trial.before,
        methods: trial.methods.clone(),
        skipped: Vec::new(),
        bound: trial.bound,
        bound_params: trial.bound_params,
        nonlinear_bound: trial.nonlinear_bound,
        nonlinear_bound_params: trial.nonlinear_bound_params,
    };
    let v = &s.validate;
    let floor = if v.is_empty() {
        noise_floor_mean(s.identify.sigma_of(0, sigma_m))
    } else {
        (0..v.len())
            .map(|i| noise_floor_mean(v.sigma_of(i, sigma_m)))
            .sum::<f64>()
            / v.len() as f64
    };
    let input = CompareSummaryInput {
        identify_file: "identify.csv",
        n_identify: s.identify.len(),
        validate_file: "validate.csv",
        n_validate: v.len(),
        noise_floor_m: floor,
        prior: None,
    };
    let mut texts: Vec<(&Path, String)> = Vec::new();
    if let Some(p) = markdown {
        texts.push((p, comparison_markdown(&c, &input)));
    }
    if let Some(p) = html {
        let subtitle = format!(
            "The paper's simulation study on the embedded Baxter (Table 3 truth, left arm base -> {}), seed {}: {} identification + {} validation poses",
            sim::paper::TIP,
            trial.seed,
            s.identify.len(),
            v.len()
        );
        let mm = |a: [f64; 3]| a.map(|x| x * 1e-3);
        let reference = [
            ("paper Table 4, before", mm(TABLE4_BEFORE_MM)),
            ("paper Table 4, after", mm(TABLE4_AFTER_MM)),
        ];
        let page = ComparisonPage {
            title: "urdfcal demo: the paper's simulation study",
            subtitle: &subtitle,
            comparison: &c,
            summary: input,
            chain: &s.robot.chain,
            nominal: &s.robot.nominal_params,
            validate: v,
            truth: Some(&s.robot.true_params),
            trials,
            reference_rows: &reference,
        };
        texts.push((p, comparison_html(&page)));
    }
    write_texts(&texts)
}

/// Refuses, before a long run, an output whose folder does not exist (the write at the
/// end would fail after the run, and `demo` would have written its folder already).
pub fn check_folder(flag: &str, path: Option<&Path>) -> CliResult {
    let Some(p) = path else { return Ok(()) };
    let dir = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if dir.is_dir() {
        return Ok(());
    }
    Err(crate::common::CliError::with_hint(
        format!(
            "{}: cannot write: the folder {} does not exist",
            p.display(),
            dir.display()
        ),
        format!("create the folder first, or give {flag} a file in an existing folder"),
    ))
}
