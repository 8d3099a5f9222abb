//! `urdfcal validate`: position errors of a (calibrated) model on measured poses.

use crate::common::{write_all, CliError, CliResult, Files, Output, RobotArgs, ToolArgs};
use crate::input::{read_poses, InputArgs};
use crate::table::Table;
use nalgebra::Vector3;
use std::path::{Path, PathBuf};
use urdfcal::calibrate::report::CalibrationReport;
use urdfcal::report::{ErrorStats, PoseErrors};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    tool: ToolArgs,
    /// A `calibrate` report: its tool point (and base frame, when estimated) are used.
    #[arg(long, value_name = "R.json")]
    report: Option<PathBuf>,
    /// Poses CSV (joint columns, x,y,z in metres; x_true,y_true,z_true if known).
    #[arg(long, value_name = "P.csv")]
    poses: PathBuf,
    #[command(flatten)]
    input: InputArgs,
    /// Per-pose errors CSV (metres).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// Reads a `calibrate` report (a UTF-8 byte-order mark is skipped).
pub fn read_report(path: &Path) -> CliResult<CalibrationReport> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("{file}: cannot read: {e}")))?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    serde_json::from_str(text).map_err(|e| {
        CliError::with_hint(
            format!(
                "{file}:{}:{}: not a calibrate report: {e}",
                e.line(),
                e.column()
            ),
            "pass a report written by `urdfcal calibrate --report`",
        )
    })
}

pub fn run(a: Args) -> CliResult {
    Files::new()
        .input("--urdf", a.robot.urdf.as_deref())
        .input("--report", a.report.as_deref())
        .input("--poses", Some(&a.poses))
        .output("--out", a.out.as_deref())
        .check()?;
    let r = a.robot.load()?;
    let chain = &r.chain;
    let mut params = chain.nominal_params(a.tool.point());
    if let Some(rep) = &a.report {
        if a.tool.tool.is_some() {
            return Err(CliError::input(
                "give the tool point either with --tool or through --report, not both",
            ));
        }
        let report = read_report(rep)?;
        if (report.base.as_str(), report.tip.as_str()) != (chain.base_link(), chain.tip_link()) {
            return Err(CliError::with_hint(
                format!(
                    "{}: the report is for the chain {} -> {}, not {} -> {}",
                    rep.display(),
                    report.base,
                    report.tip,
                    chain.base_link(),
                    chain.tip_link()
                ),
                format!("pass --base {} --tip {}", report.base, report.tip),
            ));
        }
        params = report.frames_on(chain);
    }
    let read = a.input.options(Some(chain))?;
    let poses = read_poses(&a.poses, chain, &read)?;
    let kin = chain.kinematics(params.as_slice());
    let errs = PoseErrors::of(&kin, &poses);
    let sum = errs.summary();
    if let Some(out) = &a.out {
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut header = vec!["pose", "line", "ex", "ey", "ez", "error"];
        if errs.truth.is_some() {
            header.extend(["ex_true", "ey_true", "ez_true", "error_true"]);
        }
        w.write_record(&header).map_err(anyhow::Error::from)?;
        for i in 0..poses.len() {
            let e: &Vector3<f64> = &errs.measured[i];
            let mut rec = vec![i.to_string(), poses.lines()[i].to_string()];
            rec.extend([e.x, e.y, e.z, e.norm()].iter().map(|v| format!("{v:?}")));
            if let Some(t) = &errs.truth {
                let e = t[i];
                rec.extend([e.x, e.y, e.z, e.norm()].iter().map(|v| format!("{v:?}")));
            }
            w.write_record(&rec).map_err(anyhow::Error::from)?;
        }
        let bytes = w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?;
        write_all(&[Output {
            path: out,
            bytes: &bytes,
            in_place: false,
        }])?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&sum).expect("json"));
        return Ok(());
    }
    println!("{} poses of {}", poses.len(), poses.file());
    print!(
        "{}",
        stats_table(&[
            ("vs measurements", Some(sum.vs_measured)),
            ("vs truth", sum.vs_truth)
        ])
    );
    Ok(())
}

/// A table of error statistics in millimetres.
pub fn stats_table(rows: &[(&str, Option<ErrorStats>)]) -> String {
    let mut t = Table::new([
        "position error",
        "mean [mm]",
        "max [mm]",
        "std [mm]",
        "rms [mm]",
    ]);
    for (name, s) in rows {
        if let Some(s) = s {
            t.row([
                name.to_string(),
                format!("{:.3}", s.mean_m * 1e3),
                format!("{:.3}", s.max_m * 1e3),
                format!("{:.3}", s.std_m * 1e3),
                format!("{:.3}", s.rms_m * 1e3),
            ]);
        }
    }
    t.render()
}
