//! `urdfcal compensate`: the joint commands that make the calibrated arm reach the
//! targets (`urdfcal::compensate`), written as a commands CSV.

use crate::common::{note_ignored, write_one, CliError, CliResult, Files};
use crate::input::{at_flag, data_error, InputArgs};
use crate::table::Table;
use serde_json::json;
use std::path::PathBuf;
use urdfcal::compensate::{
    compensate, models_of_report, CompensateOptions, Compensation, TargetFrame,
};
use urdfcal::data::{TargetRows, TargetSet};

#[derive(clap::Args)]
pub struct Args {
    /// `--tool`: the controller's (nominal) tool point for joint targets, tip link
    /// frame, metres (default: the report's nominal tool point). The calibrated model
    /// uses the report's estimate.
    #[command(flatten)]
    arm: super::arm_args::ArmArgs,
    /// The `calibrate` report whose parameters (and compliances) make the calibrated
    /// model; --urdf must be the nominal URDF it was made for.
    #[arg(long, value_name = "R.json")]
    report: PathBuf,
    /// Targets CSV: x,y,z (metres; optional qx,qy,qz,qw: the tip orientation) or the
    /// chain's joint columns (joint vectors planned with the nominal model); an optional
    /// `target` column names the rows.
    #[arg(long, value_name = "T.csv")]
    targets: PathBuf,
    #[command(flatten)]
    input: InputArgs,
    /// The commands CSV: a `target` column and the URDF joint columns, one row per
    /// reached target.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// The frame of the targets: base (the chain's base link) or measurement (the
    /// calibration's measurement frame, with the report's base frame).
    #[arg(long, value_name = "FRAME", default_value = "base", value_parser = ["base", "measurement"])]
    frame: String,
    /// Largest remaining position error of a reached target, mm.
    #[arg(long, value_name = "MM", default_value_t = 0.01)]
    tolerance_mm: f64,
    /// Largest remaining orientation error of a reached target, mrad.
    #[arg(long, value_name = "MRAD", default_value_t = 0.01)]
    tolerance_mrad: f64,
    /// Joint targets: also keep the nominal tip orientation (default: the tool point).
    #[arg(long)]
    orientation: bool,
    /// Random starts of the nominal IK of a point target, besides the mid-range.
    #[arg(long, value_name = "N", default_value_t = 8)]
    seeds: usize,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Write the reached targets' commands although some are refused (still exit 3);
    /// use a report made for another URDF or chain (by its fingerprints) anyway.
    #[arg(long)]
    force: bool,
}

/// Largest --tolerance-mm / --tolerance-mrad accepted.
const MAX_TOLERANCE: f64 = 100.0;

/// Largest --seeds accepted.
const MAX_SEEDS: usize = 1000;

fn check_args(a: &Args) -> CliResult {
    for (flag, v, unit) in [
        ("--tolerance-mm", a.tolerance_mm, "mm"),
        ("--tolerance-mrad", a.tolerance_mrad, "mrad"),
    ] {
        if !(v.is_finite() && v > 0.0 && v <= MAX_TOLERANCE) {
            return Err(CliError::with_hint(
                format!("{flag} {v}: must be positive and at most {MAX_TOLERANCE} {unit}"),
                format!("e.g. {flag} 0.01"),
            ));
        }
    }
    if a.seeds > MAX_SEEDS {
        return Err(CliError::with_hint(
            format!("--seeds {}: at most {MAX_SEEDS}", a.seeds),
            "the default 8 finds the nominal solution of reachable points",
        ));
    }
    Ok(())
}

pub fn run(a: Args) -> CliResult {
    Files::new()
        .input("--urdf", a.arm.robot.urdf.as_deref())
        .input("--report", Some(&a.report))
        .input("--targets", Some(&a.targets))
        .output("--out", a.out.as_deref())
        .check()?;
    check_args(&a)?;
    let r = a.arm.robot.load()?;
    let nominal_tool = if a.arm.tool.is_given() {
        Some(a.arm.tool.single()?)
    } else {
        None
    };
    let report = crate::cmd::validate::read_report(&a.report)?;
    crate::cmd::validate::check_report_hinting(
        &report,
        &a.report,
        &r,
        a.force,
        "pass the nominal --urdf the report was made for (compensate starts from the \
         nominal model, not from the URDF calibrate wrote)",
    )?;
    let frame = match a.frame.as_str() {
        "measurement" => TargetFrame::Measurement,
        _ => TargetFrame::Base,
    };
    let (nominal, calibrated) = models_of_report(&report, &r.urdf, &r.chain, nominal_tool, frame)
        .map_err(|e| {
        CliError::with_hint(
            format!("{}: {e}", a.report.display()),
            "pass the nominal --urdf (and --base/--tip) the report was made for",
        )
    })?;
    if calibrated.compliance().is_some() {
        eprintln!(
            "note: applying the joint compliances of {} (the joints stand at q - C g(q))",
            a.report.display()
        );
    }
    let read = a.input.options(Some(&r.chain))?;
    let names = r.chain.joint_names();
    let targets = TargetSet::from_path_with(&a.targets, &names, &read)
        .map_err(|e| at_flag("--targets", data_error(e)))?;
    note_ignored(&targets.file, &targets.ignored_columns);
    if let TargetRows::Joints(set) = &targets.rows {
        crate::checks::joint_values(set, "--targets")?;
        let lim = set
            .check_limits(&r.chain)
            .map_err(|e| at_flag("--targets", data_error(e)))?;
        if !lim.is_empty() {
            eprintln!("warning: {lim} (these joint targets start from the limit)");
        }
    } else if a.orientation {
        return Err(CliError::with_hint(
            "--orientation applies to joint targets only",
            "give point targets their orientation with qx,qy,qz,qw columns",
        ));
    }
    let opts = CompensateOptions {
        tolerance_m: a.tolerance_mm * 1e-3,
        tolerance_rad: a.tolerance_mrad * 1e-3,
        seeds: a.seeds,
        joint_orientation: a.orientation,
        ..CompensateOptions::default()
    };
    let results = compensate(&nominal, &calibrated, &targets, &opts);
    let refused: Vec<usize> = (0..results.len())
        .filter(|&i| results[i].refused.is_some())
        .collect();
    let write = a.out.as_ref().filter(|_| refused.is_empty() || a.force);
    if let Some(out) = write {
        let bytes = commands_csv(&names, &targets, &results)?;
        write_one(out, &bytes)?;
    }
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&summary(
                &a,
                &names,
                &targets,
                &results,
                &opts,
                calibrated.compliance().is_some()
            ))
            .expect("json")
        );
    } else {
        print_table(&names, &targets, &results, &a);
        if let Some(out) = write {
            println!(
                "wrote {} ({} commands)",
                out.display(),
                results.len() - refused.len()
            );
        }
    }
    if refused.is_empty() {
        return Ok(());
    }
    let lines = refused
        .iter()
        .map(|&i| {
            format!(
                "  {} (line {}): {}",
                quoted(&targets.name(i)),
                targets.lines[i],
                results[i].refused.as_deref().unwrap_or_default()
            )
        })
        .collect();
    let what = match (&a.out, a.force) {
        (None, _) => String::new(),
        (Some(o), true) => format!(
            ": {} has the other {} (--force)",
            o.display(),
            results.len() - refused.len()
        ),
        (Some(o), false) => format!(
            ": {} not written (--force writes the reached targets' commands)",
            o.display()
        ),
    };
    Err(CliError::Refused {
        message: format!(
            "{} of {} targets of {} cannot be reached by the calibrated arm{what}",
            refused.len(),
            results.len(),
            targets.file
        ),
        lines,
    })
}

fn quoted(name: &str) -> String {
    if name.starts_with("line ") {
        format!("target at {name}")
    } else {
        format!("target '{name}'")
    }
}

/// The commands CSV: `target`, then the joint columns (17 significant digits).
fn commands_csv(
    names: &[&str],
    targets: &TargetSet,
    results: &[Compensation],
) -> CliResult<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["target"];
    header.extend(names);
    w.write_record(&header).map_err(anyhow::Error::from)?;
    for (i, r) in results.iter().enumerate() {
        if r.refused.is_some() {
            continue;
        }
        let mut rec = vec![targets.name(i)];
        rec.extend(r.solution.q.iter().map(|v| format!("{v:?}")));
        w.write_record(&rec).map_err(anyhow::Error::from)?;
    }
    w.into_inner().map_err(|e| anyhow::anyhow!("{e}").into())
}

fn summary(
    a: &Args,
    names: &[&str],
    targets: &TargetSet,
    results: &[Compensation],
    opts: &CompensateOptions,
    compliant: bool,
) -> serde_json::Value {
    let joints = |q: &[f64]| -> serde_json::Map<String, serde_json::Value> {
        names
            .iter()
            .zip(q)
            .map(|(n, v)| (n.to_string(), json!(v)))
            .collect()
    };
    let reached: Vec<&Compensation> = results.iter().filter(|r| r.refused.is_none()).collect();
    let max = |f: fn(&Compensation) -> f64| reached.iter().map(|r| f(r)).fold(0.0, f64::max);
    let kind = match targets.rows {
        TargetRows::Points { .. } => "points",
        TargetRows::Joints(_) => "joints",
    };
    json!({
        "targets_file": targets.file,
        "kind": kind,
        "frame": a.frame,
        "report": a.report.display().to_string(),
        "compliance": compliant,
        "tolerance_m": opts.tolerance_m,
        "tolerance_rad": opts.tolerance_rad,
        "n_targets": results.len(),
        "n_refused": results.len() - reached.len(),
        "max_position_error_m": max(|r| r.solution.position_error_m),
        "max_nominal_error_m": max(|r| r.nominal_error_m),
        "targets": results.iter().enumerate().map(|(i, r)| json!({
            "target": targets.name(i),
            "line": targets.lines[i],
            "position": r.goal.position.as_slice(),
            "orientation": r.goal.orientation.map(|q| [q.i, q.j, q.k, q.w]),
            "command": joints(&r.solution.q),
            "nominal_command": joints(&r.nominal_q),
            "nominal_error_m": r.nominal_error_m,
            "position_error_m": r.solution.position_error_m,
            "orientation_error_rad": r.solution.orientation_error_rad,
            "iterations": r.solution.iterations,
            "max_joint_change": r.max_joint_change(),
            "at_limit": r.solution.at_limit.iter().map(|&k| names[k]).collect::<Vec<_>>(),
            "refused": r.refused,
        })).collect::<Vec<_>>(),
    })
}

fn print_table(names: &[&str], targets: &TargetSet, results: &[Compensation], a: &Args) {
    let mut t = Table::new([
        "target",
        "line",
        "before [mm]",
        "after [mm]",
        "after [mrad]",
        "iterations",
        "max Δq [mrad]",
        "status",
    ]);
    for (i, r) in results.iter().enumerate() {
        let s = &r.solution;
        t.row([
            targets.name(i),
            targets.lines[i].to_string(),
            format!("{:.4}", r.nominal_error_m * 1e3),
            format!("{:.2e}", s.position_error_m * 1e3),
            s.orientation_error_rad
                .map_or("-".into(), |e| format!("{:.6}", e * 1e3)),
            s.iterations.to_string(),
            format!("{:.3}", r.max_joint_change() * 1e3),
            match &r.refused {
                None => "reached".to_string(),
                Some(_) if s.at_limit.is_empty() => "refused".to_string(),
                Some(_) => format!(
                    "refused (limit: {})",
                    s.at_limit
                        .iter()
                        .map(|&k| names[k])
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            },
        ]);
    }
    let reached: Vec<&Compensation> = results.iter().filter(|r| r.refused.is_none()).collect();
    println!(
        "{} targets of {} in the {} frame (tolerance {} mm, {} mrad):",
        results.len(),
        targets.file,
        a.frame,
        a.tolerance_mm,
        a.tolerance_mrad
    );
    print!("{}", t.render());
    if !reached.is_empty() {
        let max = reached
            .iter()
            .map(|r| r.solution.position_error_m)
            .fold(0.0, f64::max);
        let before = reached
            .iter()
            .map(|r| r.nominal_error_m)
            .fold(0.0, f64::max);
        println!(
            "{} reached: max position error {:.3e} mm (the nominal commands: {:.3} mm, by the calibrated model)",
            reached.len(),
            max * 1e3,
            before * 1e3
        );
    }
}
