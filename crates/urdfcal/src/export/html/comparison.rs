//! The HTML report of a comparison of methods (`compare --html`, `demo --html`), and
//! of a Monte Carlo study (`study --html`).

use super::calibration::sweeps_section;
use super::evidence::norms_mm;
use super::page::{milli, Page, Tone};
use crate::calibrate::compare::{Comparison, MethodId};
use crate::calibrate::report::CalibrationReport;
use crate::calibrate::study::{median_band, Trial};
use crate::data::PoseSet;
use crate::export::markdown::{comparison_verdict_line, CompareSummaryInput};
use crate::model::{Chain, Params};
use crate::report::{ErrorStats, PoseErrors};
use urdfcal_plot::{BoxChart, LineChart, PoseErrorChart, RefLine, Series, SmallMultiples};

/// What [`comparison_html`] needs.
#[derive(Debug, Clone, Copy)]
pub struct ComparisonPage<'a> {
    /// The page's heading.
    pub title: &'a str,
    /// The line under it (data, set-up).
    pub subtitle: &'a str,
    /// The comparison.
    pub comparison: &'a Comparison,
    /// File names, pose counts and the validation poses' noise floor.
    pub summary: CompareSummaryInput<'a>,
    /// The chain the methods calibrated.
    pub chain: &'a Chain,
    /// The nominal parameters.
    pub nominal: &'a Params,
    /// The validation poses (per-pose errors are computed on them).
    pub validate: &'a PoseSet,
    /// The true parameters (simulations): the filter's chart shows them dashed.
    pub truth: Option<&'a Params>,
    /// Several seeded trials (`demo --trials`): a study section.
    pub trials: Option<&'a [Trial]>,
    /// Extra table rows for the error table (label, mean, max, std in metres), e.g. a
    /// published table's figures; NaN cells show `-`.
    pub reference_rows: &'a [(&'a str, [f64; 3])],
}

fn stat_cells(e: &ErrorStats) -> Vec<String> {
    vec![milli(e.mean_m), milli(e.max_m), milli(e.std_m)]
}

/// The HTML report of a comparison (module docs).
pub fn comparison_html(pg: &ComparisonPage<'_>) -> String {
    let c = pg.comparison;
    let mut p = Page::new(pg.title, pg.subtitle);
    let ok: Vec<_> = c
        .methods
        .iter()
        .filter_map(|m| m.result.as_ref().ok().map(|r| (m, r)))
        .collect();
    let failed = c.methods.len() - ok.len();
    let tone = if ok.is_empty() {
        Tone::Bad
    } else if failed > 0 || !c.skipped.is_empty() {
        Tone::Warn
    } else {
        Tone::Ok
    };
    let line = comparison_verdict_line(c, &pg.summary);
    p.verdict(tone, "Verdict:", &line);
    let best = ok
        .iter()
        .filter(|(_, (_, e))| e.vs_measured.mean_m.is_finite())
        .min_by(|a, b| {
            a.1 .1
                .vs_measured
                .mean_m
                .total_cmp(&b.1 .1.vs_measured.mean_m)
        });
    let mut kpis = vec![(
        format!("{} mm", milli(c.before.vs_measured.mean_m)),
        "nominal model, mean validation error".to_string(),
    )];
    if let Some((m, (_, e))) = best {
        kpis.push((
            format!("{} mm", milli(e.vs_measured.mean_m)),
            format!("best: {}", m.name),
        ));
    }
    kpis.push((
        format!("{} mm", milli(pg.summary.noise_floor_m)),
        "noise floor 2σ√(2/π)".into(),
    ));
    p.kpis(&kpis);

    p.open("methods", "Validation position error per method");
    p.para(&format!(
        "Identification: {} ({} poses); validation: {} ({} poses). Errors in mm against the measurements (and against the truth where it is known).",
        pg.summary.identify_file, pg.summary.n_identify, pg.summary.validate_file, pg.summary.n_validate
    ));
    let truth_cell =
        |e: Option<ErrorStats>| e.map(|t| milli(t.mean_m)).unwrap_or_else(|| "-".into());
    let mut rows = vec![[
        vec!["nominal model (before)".to_string()],
        stat_cells(&c.before.vs_measured),
        vec![truth_cell(c.before.vs_truth)],
    ]
    .concat()];
    let best_name = best.map(|(m, _)| m.name.clone());
    for m in &c.methods {
        rows.push(match &m.result {
            Ok((_, e)) => {
                let name = if Some(&m.name) == best_name.as_ref() {
                    format!("\u{1}best\u{1}{} (best)", m.name)
                } else {
                    m.name.clone()
                };
                [
                    vec![name],
                    stat_cells(&e.vs_measured),
                    vec![truth_cell(e.vs_truth)],
                ]
                .concat()
            }
            Err(_) => vec![
                format!("\u{1}fixed\u{1}{}", m.name),
                "failed".into(),
                "-".into(),
                "-".into(),
                "-".into(),
            ],
        });
    }
    // A prior calibration (`compare --report`): after the methods, as in the terminal.
    if let Some((name, e)) = &pg.summary.prior {
        rows.push(
            [
                vec![name.to_string()],
                stat_cells(&e.vs_measured),
                vec![truth_cell(e.vs_truth)],
            ]
            .concat(),
        );
    }
    rows.push(vec![
        "noise floor 2σ√(2/π)".into(),
        milli(pg.summary.noise_floor_m),
        "".into(),
        "".into(),
        "0.000".into(),
    ]);
    for (label, b) in [
        (
            format!(
                "estimation bound (lm's {} parameters)",
                c.nonlinear_bound_params.unwrap_or(0)
            ),
            c.nonlinear_bound,
        ),
        (
            format!(
                "estimation bound (the paper's {} positions)",
                c.bound_params
            ),
            c.bound,
        ),
    ] {
        if let Some(b) = b {
            rows.push(vec![
                label,
                milli(b.vs_measured_mean_m),
                "".into(),
                "".into(),
                milli(b.vs_truth_mean_m),
            ]);
        }
    }
    for (label, v) in pg.reference_rows {
        rows.push(vec![
            label.to_string(),
            milli(v[0]),
            milli(v[1]),
            milli(v[2]),
            "".into(),
        ]);
    }
    p.table(
        &[
            "model",
            "mean [mm]",
            "max [mm]",
            "std [mm]",
            "mean vs truth [mm]",
        ],
        1,
        &rows,
    );
    let failures: Vec<String> = c
        .methods
        .iter()
        .filter_map(|m| m.result.as_ref().err().map(|e| format!("{}: {e}", m.name)))
        .chain(
            c.skipped
                .iter()
                .map(|n| format!("{n}: skipped (it needs sweeps)")),
        )
        .collect();
    p.warnings(&failures);

    // Per-pose errors of the nominal model and of each method on the validation poses.
    let kin = |params: &Params| pg.chain.kinematics(params.as_slice());
    let nominal_err = norms_mm(&PoseErrors::of(&kin(pg.nominal), pg.validate).measured);
    let per_method: Vec<(String, Option<MethodId>, Vec<f64>)> = ok
        .iter()
        .map(|(m, (cal, _))| {
            (
                m.name.clone(),
                m.id,
                norms_mm(&PoseErrors::of(&kin(&cal.params), pg.validate).measured),
            )
        })
        .collect();
    // The y axis ends at the nominal model's largest error: a method worse than the
    // uncalibrated model runs off the top (the table has its figures).
    let top = nominal_err
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max);
    let off: Vec<&str> = per_method
        .iter()
        .filter(|(_, _, e)| e.iter().any(|x| *x > top))
        .map(|(n, _, _)| n.as_str())
        .collect();
    let mut dist = BoxChart::new("Validation error per method")
        .y_label("position error [mm]")
        .size(1100.0, 420.0);
    if top > 0.0 {
        let t = urdfcal_plot::loose_ticks(0.0, top, 6);
        dist = dist.y_range(urdfcal_plot::AxisRange::Fixed(0.0, t.hi));
    }
    dist.push("nominal", "", &nominal_err);
    for (name, _, e) in &per_method {
        dist.push(name, "", e);
    }
    p.figure(
        &dist.to_svg(),
        &format!(
            "Distribution of the validation poses' position errors (cf. the paper's Table 6). Box: quartiles; whiskers: 5–95 %; diamond: mean; circles: min and max. The axis ends above the nominal model's largest error{}.",
            if off.is_empty() {
                String::new()
            } else {
                format!("; beyond it (see the table): {}", off.join(", "))
            }
        ),
    );
    // The paper's Fig. 6: the nominal model, the paper's filter and least squares; plus
    // the best method when it is another.
    let mut shown: Vec<&(String, Option<MethodId>, Vec<f64>)> = per_method
        .iter()
        .filter(|(_, id, _)| matches!(id, Some(MethodId::KfPaper | MethodId::Lsq)))
        .collect();
    if let Some(b) = per_method
        .iter()
        .find(|(n, _, _)| Some(n) == best_name.as_ref())
    {
        if !shown.iter().any(|s| s.0 == b.0) {
            shown.push(b);
        }
    }
    let mut pose = PoseErrorChart::new("Validation error per pose")
        .labels("validation pose", "position error vs measurement [mm]")
        .series("nominal", &nominal_err)
        .size(1100.0, 380.0);
    for (name, _, e) in shown {
        pose = pose.series(name, e);
    }
    p.figure(
        &pose
            .noise_floor(pg.summary.noise_floor_m * 1e3)
            .means(true)
            .to_svg(),
        "Position error of every validation pose (cf. the paper's Fig. 6/7); dashed: the means and the noise floor.",
    );
    p.close();

    // The filter's history (Fig. 5): the paper's filter if it ran, else the first
    // method with a history.
    let kf = ok
        .iter()
        .find(|(m, (cal, _))| m.id == Some(MethodId::KfPaper) && cal.kf_history.is_some())
        .or_else(|| ok.iter().find(|(_, (cal, _))| cal.kf_history.is_some()));
    if let Some((m, (cal, _))) = kf {
        let h = cal.kf_history.as_ref().expect("checked");
        p.open("filter", "The filter's estimates over its steps");
        let panels: Vec<LineChart> = cal
            .estimated
            .iter()
            .enumerate()
            .map(|(k, &i)| {
                let prm = &cal.registry.params[i];
                let (unit, f) = super::page::unit_display(prm.unit);
                let v: Vec<f64> = h.row(k).iter().map(|x| x * f).collect();
                let mut c = LineChart::new(prm.name.clone())
                    .x_label("pose")
                    .y_label(unit)
                    .series(Series::from_values("estimate", &v, 0.0));
                c = match pg.truth {
                    Some(t) => c.reference(RefLine::new(t[i] * f, "true").in_legend(true)),
                    None => {
                        c.reference(RefLine::new(cal.nominal[i] * 1e3, "nominal").in_legend(true))
                    }
                };
                c
            })
            .collect();
        p.figure(
            &SmallMultiples::new(
                format!(
                    "Parameter estimates after each pose: {} (cf. the paper's Fig. 5)",
                    m.name
                ),
                panels,
            )
            .columns(4)
            .to_svg(),
            if pg.truth.is_some() {
                "Dashed: the true value of the simulation."
            } else {
                "Dashed: the nominal value."
            },
        );
        p.close();
    }
    // The sweeps' plane fits (Table 2), from the first method that fitted them.
    // (The corrected pipeline's total least squares when it ran.)
    let with_sweeps = ok
        .iter()
        .find(|(m, (cal, _))| m.id == Some(MethodId::AxisKfTls) && !cal.sweeps.is_empty())
        .or_else(|| ok.iter().find(|(_, (cal, _))| !cal.sweeps.is_empty()));
    // The sweep summaries and parameter entries are the JSON report's (its σ and
    // verdict are not shown here, so σ is only a placeholder).
    if let Some((m, (cal, _))) = with_sweeps {
        let rep = CalibrationReport::new(pg.chain, cal, None, pg.summary.noise_floor_m, None, None);
        sweeps_section(&mut p, &rep.sweeps, Some(&m.name));
    }
    // The best method's changed parameters.
    if let Some((m, (cal, _))) = best {
        let rep = CalibrationReport::new(pg.chain, cal, None, pg.summary.noise_floor_m, None, None);
        p.open(
            "parameters",
            &format!("Parameters of the best method, {}", m.name),
        );
        let rows: Vec<Vec<String>> = rep
            .parameters
            .iter()
            .filter(|e| e.estimated)
            .map(|e| {
                let (unit, f) = super::page::unit_display(e.unit);
                vec![
                    e.name.clone(),
                    unit.into(),
                    super::page::scaled(e.nominal, f),
                    super::page::scaled(e.estimate, f),
                    super::page::scaled(e.estimate - e.nominal, f),
                    e.std_error
                        .map(|s| super::page::scaled(s, f))
                        .unwrap_or_else(|| "-".into()),
                ]
            })
            .collect();
        p.para(&format!(
            "{} of {} parameters estimated; the others keep their nominal values.",
            rows.len(),
            rep.parameters.len()
        ));
        p.table(&crate::export::PARAMETER_COLUMNS, 2, &rows);
        p.close();
    }
    if let Some(t) = pg.trials.filter(|t| t.len() > 1) {
        super::study::trials_section(&mut p, t, pg.summary.noise_floor_m);
    }
    p.finish(
        pg.title,
        &format!(
            "Written by urdfcal {}. The JSON outputs are SI (m, rad); this page shows mm and mrad.",
            env!("CARGO_PKG_VERSION")
        ),
    )
}

/// Median and 5–95 % band cells.
pub(crate) fn band_cells(b: (f64, f64, f64)) -> [String; 2] {
    if b.0.is_nan() {
        ["-".into(), "-".into()]
    } else {
        [milli(b.0), format!("{}–{}", milli(b.1), milli(b.2))]
    }
}

/// The per-trial mean validation errors of the nominal model and of each method.
pub(crate) fn per_trial(trials: &[Trial]) -> Vec<(String, Vec<f64>, Vec<f64>, usize)> {
    let mut out = vec![(
        "nominal".to_string(),
        trials.iter().map(|t| t.before.vs_measured.mean_m).collect(),
        trials
            .iter()
            .filter_map(|t| t.before.vs_truth.map(|s| s.mean_m))
            .collect(),
        0,
    )];
    let Some(first) = trials.first() else {
        return out;
    };
    for (k, m) in first.methods.iter().enumerate() {
        let ok: Vec<_> = trials
            .iter()
            .filter_map(|t| t.methods.get(k).and_then(|m| m.result.as_ref().ok()))
            .collect();
        out.push((
            m.name.clone(),
            ok.iter().map(|(_, s)| s.vs_measured.mean_m).collect(),
            ok.iter()
                .filter_map(|(_, s)| s.vs_truth.map(|x| x.mean_m))
                .collect(),
            trials.len() - ok.len(),
        ));
    }
    out
}

pub(crate) fn bound_band(trials: &[Trial]) -> Option<(f64, f64, f64)> {
    let v: Vec<f64> = trials
        .iter()
        .filter_map(|t| t.bound.map(|b| b.vs_measured_mean_m))
        .collect();
    (!v.is_empty()).then(|| median_band(&v))
}
