//! `urdfcal validate`: position errors of a (calibrated) model on measured poses.

use crate::common::{write_one, CliError, CliResult, Files, Robot};
use crate::input::{read_poses, InputArgs};
use crate::table::Table;
use nalgebra::Vector3;
use std::path::{Path, PathBuf};
use urdfcal::calibrate::fingerprint::chain_fingerprint;
use urdfcal::calibrate::report::CalibrationReport;
use urdfcal::report::{ErrorStats, PoseErrors};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    arm: super::arm_args::ArmArgs,
    /// A `calibrate` report: on the URDF calibrate wrote its tool point (and base frame,
    /// when estimated) are used; on the URDF it was made for, every estimate.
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
    /// Use a --report made for another URDF or chain (by its fingerprints) anyway.
    #[arg(long)]
    force: bool,
    /// (default: the --report's compliances, when it has them)
    #[command(flatten)]
    compliance: crate::cmd::compliance::ApplyComplianceArgs,
}

/// Reads a `calibrate` report (a UTF-8 byte-order mark is skipped).
pub fn read_report(path: &Path) -> CliResult<CalibrationReport> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("{file}: cannot read: {e}")))?;
    let hint = "pass a report written by `urdfcal calibrate --report`";
    // Syntax, truncation and duplicate keys first; then the typed read, with its line.
    crate::json::parse(&file, &text, hint)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    serde_json::from_str(text).map_err(|e| {
        CliError::with_hint(
            format!(
                "{file}:{}:{}: not a calibrate report: {e}",
                e.line(),
                e.column()
            ),
            hint,
        )
    })
}

pub fn run(a: Args) -> CliResult {
    Files::new()
        .input("--urdf", a.arm.robot.urdf.as_deref())
        .input("--report", a.report.as_deref())
        .input("--compliance", a.compliance.compliance.as_deref())
        .input("--poses", Some(&a.poses))
        .output("--out", a.out.as_deref())
        .check()?;
    let r = a.arm.robot.load()?;
    let read = a.input.options(Some(&r.chain))?;
    let poses = read_poses(&a.poses, "--poses", &r.chain, &read)?;
    // Several targets per pose: one tool point each (crate::targets).
    let (targeted, mut params) = if a.report.is_some() {
        let chain = r.chain.with_targets(poses.targets());
        let p = chain.nominal_params_targets(&vec![Vector3::zeros(); poses.targets().len().max(1)]);
        (chain, p)
    } else {
        crate::targets::targeted(&r.chain, &a.arm.tool, Some(&poses), &mut [])?
    };
    let chain = &targeted;
    let mut report_compliance = None;
    if let Some(rep) = &a.report {
        if a.arm.tool.is_given() {
            return Err(CliError::input(
                "give the tool point either with --tool or through --report, not both",
            ));
        }
        let (p, c) = report_model(rep, &r, chain, a.force)?;
        params = p;
        report_compliance = c;
    }
    let poses = crate::cmd::compliance::deflect(
        &a.compliance,
        report_compliance.as_ref().zip(a.report.as_deref()),
        &r.urdf,
        chain,
        &mut params,
        poses,
    )?;
    let kin = chain.kinematics(params.as_slice());
    let errs = PoseErrors::of(&kin, &poses);
    let sum = errs.summary();
    if let Some(out) = &a.out {
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut header = vec!["pose", "line", "ex", "ey", "ez", "error"];
        if errs.truth.is_some() {
            header.extend(["ex_true", "ey_true", "ez_true", "error_true"]);
        }
        let with_targets = !poses.targets().is_empty();
        if with_targets {
            header.push("target");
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
            if with_targets {
                rec.push(poses.targets()[poses.target_of(i)].clone());
            }
            w.write_record(&rec).map_err(anyhow::Error::from)?;
        }
        let bytes = w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?;
        write_one(out, &bytes)?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&sum).expect("json"));
        return Ok(());
    }
    if poses.targets().is_empty() {
        println!("{} poses of {}", poses.len(), poses.file());
    } else {
        println!(
            "{} rows ({} poses, targets {}) of {}",
            poses.len(),
            poses.n_poses(),
            poses.targets().join(", "),
            poses.file()
        );
    }
    print!(
        "{}",
        stats_table(&[
            ("vs measurements", Some(sum.vs_measured)),
            ("vs truth", sum.vs_truth)
        ])
    );
    crate::targets::print_per_target(&kin, &poses, &errs);
    Ok(())
}

/// The model of the report at `path` on `chain` (of robot `r`), checked against `r`
/// ([`check_report`]; `force` as `--force`), and the report's compliances: on the URDF
/// the report was made for (its nominal, by the fingerprint) every estimate applies
/// ([`CalibrationReport::calibrated_on`]); on the URDF `calibrate` wrote (or without
/// fingerprints) its tool point and base frame ([`CalibrationReport::frames_on`]).
pub fn report_model(
    path: &Path,
    r: &Robot,
    chain: &urdfcal::model::Chain,
    force: bool,
) -> CliResult<(
    urdfcal::model::Params,
    Option<urdfcal::calibrate::compliance::ComplianceFile>,
)> {
    let report = read_report(path)?;
    check_report(&report, path, r, force)?;
    let f = urdfcal::calibrate::fingerprint::fingerprint(r.urdf.source().as_bytes());
    let on_nominal = report
        .fingerprint
        .as_ref()
        .is_some_and(|p| p.nominal_urdf == f && p.calibrated_urdf.as_deref() != Some(&f));
    let params = if on_nominal {
        report.calibrated_on(chain)
    } else {
        report.frames_on(chain)
    };
    Ok((params, report.compliance.clone()))
}

/// A report made for another chain or URDF than `r` is refused (exit 2) unless `force`:
/// the chain by its ends and, when the report carries fingerprints
/// ([`urdfcal::calibrate::fingerprint`]), by its joints; the URDF must be the report's
/// nominal or calibrated one. A report without fingerprints (older versions) is checked
/// by its chain's ends only, with a note.
pub fn check_report(report: &CalibrationReport, path: &Path, r: &Robot, force: bool) -> CliResult {
    check_report_hinting(
        report,
        path,
        r,
        force,
        "pass the --urdf the report was made for, or the one calibrate wrote",
    )
}

/// [`check_report`] with `urdf_hint` as the hint for a URDF whose fingerprint the report
/// does not know (a command that takes only one of the two URDFs says which).
pub fn check_report_hinting(
    report: &CalibrationReport,
    path: &Path,
    r: &Robot,
    force: bool,
    urdf_hint: &str,
) -> CliResult {
    let chain = &r.chain;
    let file = path.display();
    let mut problems = Vec::new();
    let mut hints = Vec::new();
    if (report.base.as_str(), report.tip.as_str()) != (chain.base_link(), chain.tip_link()) {
        problems.push(format!(
            "the report is for the chain {} -> {}, not {} -> {}",
            report.base,
            report.tip,
            chain.base_link(),
            chain.tip_link()
        ));
        hints.push(format!("pass --base {} --tip {}", report.base, report.tip));
    }
    match &report.fingerprint {
        Some(f) => {
            if problems.is_empty() && f.chain != chain_fingerprint(chain) {
                problems.push(format!(
                    "the report's chain {} -> {} has other joints than this one's ({})",
                    report.base,
                    report.tip,
                    chain.joint_names().join(", ")
                ));
            }
            if !f.matches_urdf(r.urdf.source()) {
                let made_for = match (&report.urdf_file, &report.out_file) {
                    (Some(n), Some(o)) => format!(" (it was made for {n} and wrote {o})"),
                    (Some(n), None) => format!(" (it was made for {n})"),
                    _ => String::new(),
                };
                problems.push(format!(
                    "{} is neither the URDF the report was made for nor the one it wrote \
                     (their fingerprints differ){made_for}",
                    r.urdf.file_name
                ));
                hints.push(urdf_hint.into());
            }
        }
        None => eprintln!(
            "note: {file}: the report carries no fingerprints (an older urdfcal): \
             it is not checked against this URDF"
        ),
    }
    if problems.is_empty() {
        return Ok(());
    }
    if force {
        eprintln!(
            "warning: {file}: {} (--force: used anyway)",
            problems.join("; ")
        );
        return Ok(());
    }
    hints.push("--force uses the report anyway".into());
    Err(CliError::with_hint(
        format!("{file}: {}", problems.join("; ")),
        hints.join("; or "),
    ))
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
