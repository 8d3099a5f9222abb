//! `urdfcal study --scenario paper-experiment`: the digital twin over seeds
//! ([`urdfcal::calibrate::twin_study`]), and `--effects-table`.

use super::{all_failed, render_with_floor, Args, Row};
use crate::common::{CliError, CliResult};
use crate::table::Table;
use serde_json::json;
use urdfcal::calibrate::study::{median_band, Trial};
use urdfcal::calibrate::twin_study::{
    ratio_to_full_bound, run_effects_table, run_twin_trials, twin_study_methods, TwinTrial,
};
use urdfcal::urdf::Urdf;

/// The method whose ratio to the full model's bound the study reports.
const LM_COMPLIANCE: &str = "lm (geometry + compliance)";

/// The columns of the effects table: (method name, column head).
const TABLE_COLUMNS: [(&str, &str); 6] = [
    ("axis + kf (paper kf settings, tls planes)", "axis+kf"),
    ("lsq (positions)", "lsq"),
    ("axis (tls planes, nominal positions)", "axis"),
    ("lm (geometry only)", "lm geometry"),
    (LM_COMPLIANCE, "lm + compliance"),
    ("", ""),
];

pub fn run(a: &Args, n: usize) -> CliResult {
    if a.effects_table {
        for (given, flag) in [
            (a.sim.twin.effects.is_some(), "--effects"),
            (a.sim.twin.without.is_some(), "--without"),
        ] {
            if given {
                return Err(CliError::with_hint(
                    format!("{flag} does not apply with --effects-table"),
                    "the table chooses the effects of each row itself; drop the flag",
                ));
            }
        }
    }
    super::check_files(a)?;
    let opts = a.sim.options()?;
    let twin = a.sim.twin.twin_options()?;
    // The twin's robot is the same for every seed (refuses --urdf, --tip, --tool).
    let robot = a.sim.robot(&a.robot, &a.tool, a.sim.seed)?;
    let urdf = Urdf::baxter();
    let methods = twin_study_methods(&urdf, &robot.chain, &twin, !a.effects_table)
        .map_err(|e| CliError::input(format!("the twin's compliance model: {e}")))?;
    let seeds = format!("seeds {}..{}", a.sim.seed, a.sim.seed + n as u64 - 1);
    if a.effects_table {
        return effects_table(a, n, &robot, &urdf, &opts, &twin, &methods, &seeds);
    }
    let bar = crate::progress::bar(n, "trials");
    let trials = run_twin_trials(
        || Ok(robot.clone()),
        &urdf,
        &opts,
        &twin,
        &methods,
        n,
        || bar.inc(1),
    )?;
    bar.finish_and_clear();
    let inner: Vec<Trial> = trials.iter().map(|t| t.trial.clone()).collect();
    all_failed(
        inner
            .iter()
            .flat_map(|t| t.methods.iter().map(|m| m.result.as_ref().err())),
        "--n-identify",
    )?;
    let mut rows = urdfcal::calibrate::study_rows::study_rows(&inner);
    rows.push(full_bound_row(&trials));
    let floor = median_band(&trials.iter().map(|t| t.noise_floor_m).collect::<Vec<_>>()).0;
    let ratios = ratio_to_full_bound(&trials, LM_COMPLIANCE);
    let ok: Vec<f64> = ratios.iter().flatten().copied().collect();
    let ratio_median = median_band(&ok).0;
    let ratio_max = ok.iter().copied().fold(f64::NAN, f64::max);
    let effects: Vec<&str> = twin.effects.iter().map(|e| e.as_str()).collect();
    let subtitle = format!(
        "{n} trials of scenario {} ({seeds}), {} + {} poses, effects {}",
        a.sim.scenario,
        opts.n_identify,
        opts.n_validate,
        if effects.is_empty() {
            "none".to_string()
        } else {
            effects.join(",")
        }
    );
    let ratio_line = format!(
        "{LM_COMPLIANCE} vs truth / full model's bound, per seed: median {}, max {} ({} of {n} seeds)",
        fmt_ratio(ratio_median),
        fmt_ratio(ratio_max),
        ok.len()
    );
    write_reports(a, &inner, &subtitle, &ratio_line, floor)?;
    if a.json {
        let out = json!({
            "scenario": a.sim.scenario.as_str(),
            "trials": n,
            "seed": a.sim.seed,
            "noise_m": serde_json::Value::Null,
            "noise_floor_mean_m": floor,
            "rows": super::rows_json(&rows),
            "twin": {
                "effects": effects,
                "sigma_m": trials.first().map(|t| t.sigma_m),
                "ratio_lm_compliance_to_full_bound": {
                    "median": ratio_median,
                    "max": ratio_max,
                    "per_seed": ratios,
                },
            },
        });
        println!("{}", serde_json::to_string_pretty(&out).expect("json"));
        return Ok(());
    }
    println!("{subtitle}");
    print!("{}", render_with_floor(&rows, floor));
    println!("{ratio_line}");
    Ok(())
}

fn fmt_ratio(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.3}")
    } else {
        "-".into()
    }
}

/// The row of the full model's bound over the trials.
fn full_bound_row(trials: &[TwinTrial]) -> Row {
    let of = |f: fn(&urdfcal::report::Bound) -> f64| {
        median_band(
            &trials
                .iter()
                .filter_map(|t| t.full_bound.as_ref().map(f))
                .collect::<Vec<_>>(),
        )
    };
    Row {
        name: "bound of the full model (+ compliance, joint noise)".into(),
        meas: of(|b| b.vs_measured_mean_m),
        truth: of(|b| b.vs_truth_mean_m),
        failed: 0,
        error: None,
    }
}

/// `--html` and `--markdown` of the twin's study (the study's pages; the ratio to the
/// full model's bound in the subtitle).
fn write_reports(
    a: &Args,
    trials: &[Trial],
    subtitle: &str,
    ratio_line: &str,
    floor: f64,
) -> CliResult {
    if a.html.is_none() && a.markdown.is_none() {
        return Ok(());
    }
    let subtitle = format!("{subtitle}; {ratio_line}");
    let title = "urdfcal Monte Carlo study of the digital twin";
    super::write_pages(a, trials, title, &subtitle, floor)
}

/// The mean over trials of a method's mean error against the truth (NaN when it failed
/// in every trial).
fn mean_truth(trials: &[TwinTrial], name: &str) -> f64 {
    let v: Vec<f64> = trials
        .iter()
        .filter_map(|t| {
            if name == "nominal" {
                return t.trial.before.vs_truth.map(|s| s.mean_m);
            }
            if name.is_empty() {
                return t.full_bound.map(|b| b.vs_truth_mean_m);
            }
            let m = t.trial.methods.iter().find(|m| m.name == name)?;
            m.result.as_ref().ok()?.1.vs_truth.map(|s| s.mean_m)
        })
        .collect();
    if v.is_empty() {
        f64::NAN
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

#[allow(clippy::too_many_arguments)]
fn effects_table(
    a: &Args,
    n: usize,
    robot: &urdfcal::sim::SimRobot,
    urdf: &Urdf,
    opts: &urdfcal::sim::SimOptions,
    twin: &urdfcal::sim::twin::TwinOptions,
    methods: &[urdfcal::calibrate::compare::MethodSpec],
    seeds: &str,
) -> CliResult {
    let n_rows = urdfcal::calibrate::twin_study::effect_configs().len();
    let bar = crate::progress::bar(n * n_rows, "trials");
    let rows = run_effects_table(
        || Ok(robot.clone()),
        urdf,
        opts,
        twin,
        methods,
        n,
        || bar.inc(1),
    )?;
    bar.finish_and_clear();
    let mut heads = vec!["effects", "nominal"];
    heads.extend(TABLE_COLUMNS.iter().map(|(name, head)| {
        if name.is_empty() {
            "full-model bound"
        } else {
            *head
        }
    }));
    let cols: Vec<&str> = std::iter::once("nominal")
        .chain(TABLE_COLUMNS.iter().map(|(name, _)| *name))
        .collect();
    // The figures, once: the terminal table, the JSON and the pages show these.
    let values: Vec<(String, Vec<f64>)> = rows
        .iter()
        .map(|(c, t)| {
            let v = cols.iter().map(|&name| mean_truth(t, name)).collect();
            (c.label.clone(), v)
        })
        .collect();
    let title = format!(
        "what each effect costs: mean validation error against the truth [mm], mean of {n} trials ({seeds}), {} + {} poses",
        opts.n_identify, opts.n_validate
    );
    let note = format!(
        "without tracker noise the points are exact: σ = 0, floored to {} µm (the bound is the joint-side noise's)",
        urdfcal::data::SIGMA_FLOOR_M * 1e6
    );
    write_effects_pages(a, &heads[1..], &values, &title, &note)?;
    if a.json {
        let out = json!({
            "scenario": a.sim.scenario.as_str(),
            "trials": n,
            "seed": a.sim.seed,
            "effects_table": rows.iter().zip(&values).map(|((c, _), (_, v))| json!({
                "label": c.label,
                "effects": c.effects.iter().map(|e| e.as_str()).collect::<Vec<_>>(),
                "vs_truth_mean_m": cols.iter().zip(v).map(|(&name, &v)| {
                    let key = if name.is_empty() { "bound of the full model" } else { name };
                    (key.to_string(), if v.is_finite() { json!(v) } else { serde_json::Value::Null })
                }).collect::<serde_json::Map<_, _>>(),
            })).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&out).expect("json"));
        return Ok(());
    }
    let mut table = Table::new(heads);
    for (label, v) in &values {
        let mut cells = vec![label.clone()];
        cells.extend(v.iter().map(|v| {
            if v.is_finite() {
                format!("{:.3}", v * 1e3)
            } else {
                "-".into()
            }
        }));
        table.row(cells);
    }
    println!("{title}");
    print!("{}", table.render());
    println!("{note}");
    Ok(())
}

/// `--html` and `--markdown` of `--effects-table` (nothing when neither is given): the
/// table's figures (`values`, m) under the terminal's heading and note, one atomic group.
fn write_effects_pages(
    a: &Args,
    columns: &[&str],
    values: &[(String, Vec<f64>)],
    subtitle: &str,
    note: &str,
) -> CliResult {
    use urdfcal::export::html::{effects_table_html, effects_table_markdown, EffectsTable};
    let t = EffectsTable {
        title: "urdfcal: what each effect of the digital twin costs",
        subtitle,
        columns,
        rows: values,
        note,
    };
    super::write_md_html(a, || effects_table_markdown(&t), || effects_table_html(&t))
}
