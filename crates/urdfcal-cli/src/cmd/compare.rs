//! `urdfcal compare`: every method on the same data, a table like the paper's Table 6.

use crate::common::{note_ignored, CliError, CliResult, RobotArgs, ToolArgs};
use crate::table::Table;
use serde_json::json;
use std::path::PathBuf;
use urdfcal::calibrate::compare::{all_methods, compare, CompareData};
use urdfcal::data::{PoseSet, SweepSet};
use urdfcal::report::{noise_floor_mean, ErrorStats};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    tool: ToolArgs,
    /// Identification poses CSV.
    #[arg(long, value_name = "P.csv")]
    poses: PathBuf,
    /// Held-out poses CSV.
    #[arg(long, value_name = "V.csv")]
    validate: PathBuf,
    /// Sweeps CSV (enables the axis methods).
    #[arg(long, value_name = "S.csv")]
    sweeps: Option<PathBuf>,
    /// Measurement σ per axis in millimetres, when the poses file has no sigma column.
    #[arg(long, default_value_t = 1.0)]
    sigma_mm: f64,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> CliResult {
    let r = a.robot.load()?;
    let chain = &r.chain;
    let names = chain.joint_names();
    let poses = PoseSet::from_path(&a.poses, &names)?;
    note_ignored(poses.file(), poses.ignored_columns());
    let validate = PoseSet::from_path(&a.validate, &names)?;
    let sweeps = a
        .sweeps
        .as_ref()
        .map(|p| SweepSet::from_path(p, Some(&names)))
        .transpose()?;
    crate::checks::joint_values(&poses, "--poses")?;
    crate::checks::joint_values(&validate, "--validate")?;
    if let Some(s) = &sweeps {
        crate::checks::sweep_joint_values(s, "--sweeps")?;
    }
    let sigma = urdfcal::data::sigma_floored(crate::checks::sigma_mm("--sigma-mm", a.sigma_mm)?);
    let nominal = chain.nominal_params(a.tool.point());
    let c = compare(
        chain,
        &nominal,
        &CompareData {
            identify: &poses,
            validate: &validate,
            sweeps: sweeps.as_ref(),
            truth: None,
            sigma_m: sigma,
        },
        &all_methods(sigma),
    );
    let mut rows: Vec<(String, Result<ErrorStats, String>, Option<ErrorStats>)> = vec![(
        "nominal model".into(),
        Ok(c.before.vs_measured),
        c.before.vs_truth,
    )];
    for m in &c.methods {
        rows.push(match &m.result {
            Ok((_, s)) => (m.name.clone(), Ok(s.vs_measured), s.vs_truth),
            Err(e) => (m.name.clone(), Err(e.to_string()), None),
        });
    }
    let (bound, lm_bound) = (c.bound, c.nonlinear_bound);
    // The noise floor of the validation poses, each with its σ (the file's, else
    // --sigma-mm).
    let floor = if validate.is_empty() {
        noise_floor_mean(sigma)
    } else {
        (0..validate.len())
            .map(|i| noise_floor_mean(validate.sigma_of(i, sigma)))
            .sum::<f64>()
            / validate.len() as f64
    };
    if !c.skipped.is_empty() {
        eprintln!(
            "note: no --sweeps: the methods that use them were skipped ({})",
            c.skipped.join(", ")
        );
    }
    if a.json {
        let out = json!({
            "identify": poses.file(), "validate": validate.file(),
            "noise_floor_mean_m": floor,
            "bound_parameters": c.bound_params,
            "bound_lm_parameter_count": c.nonlinear_bound_params,
            "bound": bound,
            "bound_lm_parameters": lm_bound,
            "methods": rows.iter().map(|(n, s, t)| json!({
                "name": n,
                "vs_measured": s.as_ref().ok(),
                "vs_truth": t,
                "error": s.as_ref().err(),
            })).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&out).expect("json"));
        return all_failed(&c);
    }
    let mm = |x: f64| format!("{:.3}", x * 1e3);
    let mut t = Table::new([
        "validation error [mm]",
        "mean",
        "max",
        "std",
        "mean vs truth",
    ]);
    let mut failures = Vec::new();
    for (n, s, tr) in &rows {
        match s {
            Ok(s) => t.row([
                n.clone(),
                mm(s.mean_m),
                mm(s.max_m),
                mm(s.std_m),
                tr.map(|x| mm(x.mean_m)).unwrap_or_default(),
            ]),
            Err(e) => {
                t.row([n.clone(), "failed".to_string()]);
                failures.push(format!("{n}: {e}"));
            }
        }
    }
    t.row(["noise floor 2σ√(2/π)".to_string(), mm(floor)]);
    let lm_label = match c.nonlinear_bound_params {
        Some(k) => format!("estimation bound (lm's {k} parameters)"),
        None => "estimation bound (lm's parameters)".to_string(),
    };
    for (label, b) in [
        (lm_label, lm_bound),
        (
            format!("estimation bound ({} paper positions)", c.bound_params),
            bound,
        ),
    ] {
        let Some(b) = b else { continue };
        t.row([
            label.to_string(),
            mm(b.vs_measured_mean_m),
            "".into(),
            "".into(),
            mm(b.vs_truth_mean_m),
        ]);
    }
    println!(
        "{} identification poses ({}), {} validation poses ({})",
        poses.len(),
        poses.file(),
        validate.len(),
        validate.file()
    );
    print!("{}", t.render());
    for f in failures {
        eprintln!("note: {f}");
    }
    all_failed(&c)
}

/// A comparison in which no method produced a result is a failure (exit 2), with the
/// first method's reason.
fn all_failed(c: &urdfcal::calibrate::compare::Comparison) -> CliResult {
    let first = c.methods.iter().find_map(|m| m.result.as_ref().err());
    match first {
        Some(e) if c.methods.iter().all(|m| m.result.is_err()) => Err(CliError::with_hint(
            format!("every method failed on these data; the first: {e}"),
            "the notes above give each method's reason",
        )),
        _ => Ok(()),
    }
}
