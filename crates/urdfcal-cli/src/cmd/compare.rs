//! `urdfcal compare`: every method on the same data, a table like the paper's Table 6.

use crate::common::{write_all, CliError, CliResult, Files, Output};
use crate::input::{read_poses, read_sweeps, warn_skipped, AxisArgs, InputArgs};
use crate::table::Table;
use serde_json::json;
use std::path::PathBuf;
use urdfcal::calibrate::compare::{all_methods, compare_with_progress, CompareData};
use urdfcal::report::{noise_floor_mean, ErrorStats};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    arm: super::arm_args::ArmArgs,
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
    #[command(flatten)]
    input: InputArgs,
    #[command(flatten)]
    axis: AxisArgs,
    /// The truth.json of `urdfcal simulate`: the bounds are evaluated at its true
    /// parameters; for the twin (`--scenario paper-experiment`) the paper's Table 6 rows
    /// are run and printed next to the paper's figures, with the full model's bound.
    #[arg(long, value_name = "truth.json")]
    truth: Option<PathBuf>,
    /// A `calibrate` report: a row for that prior calibration on the validation poses
    /// (with its joint compliances, when it has them), next to the methods. On the URDF
    /// it was made for every estimate applies, on the URDF calibrate wrote its tool
    /// point and base frame (as `validate --report`).
    #[arg(long, value_name = "R.json")]
    report: Option<PathBuf>,
    /// Use a --report made for another URDF or chain (by its fingerprints) anyway.
    #[arg(long)]
    force: bool,
    /// (for the --report row, or the nominal model's without --report; default: the
    /// --report's compliances, when it has them)
    #[command(flatten)]
    compliance: crate::cmd::compliance::ApplyComplianceArgs,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Also write a Markdown summary (verdict, table, failures) for issues and pull
    /// requests.
    #[arg(long, value_name = "FILE.md")]
    markdown: Option<PathBuf>,
    /// Also write a self-contained HTML report (inline charts, no network): the
    /// verdict, the table, the error per method and per pose, the filter history, the
    /// plane fits and the best method's parameters.
    #[arg(long, value_name = "FILE.html")]
    html: Option<PathBuf>,
}

pub fn run(a: Args) -> CliResult {
    Files::new()
        .input("--urdf", a.arm.robot.urdf.as_deref())
        .input("--poses", Some(&a.poses))
        .input("--validate", Some(&a.validate))
        .input("--sweeps", a.sweeps.as_deref())
        .input("--truth", a.truth.as_deref())
        .input("--report", a.report.as_deref())
        .input("--compliance", a.compliance.compliance.as_deref())
        .output("--markdown", a.markdown.as_deref())
        .output("--html", a.html.as_deref())
        .check()?;
    let r = a.arm.robot.load()?;
    let chain = &r.chain;
    let read = a.input.options(Some(chain))?;
    let poses = read_poses(&a.poses, "--poses", chain, &read)?;
    let mut validate = read_poses(&a.validate, "--validate", chain, &read)?;
    // Several targets per pose: one tool point each (crate::targets); the methods
    // that fit one point per pose report that they cannot.
    let (targeted, nominal) = crate::targets::targeted(
        chain,
        &a.arm.tool,
        Some(&poses),
        &mut [("--validate", &mut validate)],
    )?;
    let chain = &targeted;
    let sweeps = a
        .sweeps
        .as_ref()
        .map(|p| read_sweeps(p, "--sweeps", Some(chain), &read))
        .transpose()?;
    let sigma = urdfcal::data::sigma_floored(crate::checks::sigma_mm("--sigma-mm", a.sigma_mm)?);
    let truth = a
        .truth
        .as_ref()
        .map(|p| super::twin_truth::read(p, chain))
        .transpose()?;
    let prior = prior_row(&a, &r, chain, &nominal, &validate)?;
    let twin = truth.as_ref().and_then(|t| t.twin.as_ref());
    // On the twin: the paper's Table 6 rows (and their figures), then urdfcal's.
    // ... with the joint compliances of the URDF's masses under the default gravity.
    let twin_compliance = twin
        .map(|_| {
            urdfcal::model::ComplianceModel::new(
                &r.urdf,
                chain,
                nalgebra::Vector3::from(super::compliance::DEFAULT_GRAVITY),
                None,
            )
            .map_err(|e| CliError::input(format!("the twin's compliance model: {e}")))
        })
        .transpose()?;
    let twin_methods =
        twin.map(|_| urdfcal::calibrate::twin::twin_methods(sigma, twin_compliance.as_ref()));
    let mut methods = match &twin_methods {
        Some(t) => t.iter().map(|m| m.spec.clone()).collect(),
        None => all_methods(sigma),
    };
    let paper_of = |name: &str| -> Option<f64> {
        if name == "nominal model" {
            return twin.and(urdfcal::calibrate::twin::table6("nominal model").map(|r| r.mean_mm));
        }
        twin_methods
            .as_ref()?
            .iter()
            .find(|m| m.spec.name == name)?
            .paper
            .map(|r| r.mean_mm)
    };
    for m in &mut methods {
        a.axis.apply(&mut m.opts.axis)?;
    }
    let bar = crate::progress::bar(methods.len(), "methods");
    let c = compare_with_progress(
        chain,
        &nominal,
        &CompareData {
            identify: &poses,
            validate: &validate,
            sweeps: sweeps.as_ref(),
            truth: truth.as_ref().map(|t| &t.params),
            sigma_m: sigma,
        },
        &methods,
        &|done, _| bar.set_position(done as u64),
    );
    bar.finish_and_clear();
    // The sweep groups skipped by the axis fit (the same for every method that fits
    // them): once.
    if let (Some(s), Some(cal)) = (
        &sweeps,
        c.methods
            .iter()
            .filter_map(|m| m.result.as_ref().ok())
            .find(|(cal, _)| !cal.skipped_sweeps.is_empty()),
    ) {
        warn_skipped(&cal.0.skipped_sweeps, &s.file);
    }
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
    if let Some((name, s)) = &prior {
        rows.push((name.clone(), Ok(s.vs_measured), s.vs_truth));
    }
    let (bound, lm_bound) = (c.bound, c.nonlinear_bound);
    let full_bound = match (&truth, twin) {
        (Some(t), Some(tw)) => urdfcal::calibrate::twin_study::twin_full_bound(
            &r.urdf,
            &r.chain,
            &t.params,
            &tw.variance,
            &tw.compliance,
            tw.gravity,
            &c,
            &poses,
            &validate,
            sigma,
        )
        .map_err(|e| CliError::input(format!("the full model's bound: {e}")))?,
        _ => None,
    };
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
    // The summaries are written when some method produced a result (else exit 2,
    // nothing written).
    if c.methods.iter().any(|m| m.result.is_ok()) {
        let input = urdfcal::export::CompareSummaryInput {
            identify_file: poses.file(),
            n_identify: poses.len(),
            validate_file: validate.file(),
            n_validate: validate.len(),
            noise_floor_m: floor,
            // The prior calibration's row, as in the terminal table and the JSON.
            prior: prior.as_ref().map(|(name, e)| (name.as_str(), *e)),
        };
        let md = a
            .markdown
            .as_ref()
            .map(|p| (p, urdfcal::export::comparison_markdown(&c, &input)));
        let html = a.html.as_ref().map(|p| {
            let subtitle = format!(
                "URDF {}, chain {} -> {}; σ {} mm per axis where the poses have no sigma column",
                r.urdf.file_name,
                chain.base_link(),
                chain.tip_link(),
                sigma * 1e3
            );
            let page = urdfcal::export::html::ComparisonPage {
                title: "urdfcal comparison of methods",
                subtitle: &subtitle,
                comparison: &c,
                summary: input,
                chain,
                nominal: &nominal,
                validate: &validate,
                truth: None,
                trials: None,
                reference_rows: &[],
            };
            (p, urdfcal::export::html::comparison_html(&page))
        });
        let outputs: Vec<Output> = md
            .iter()
            .chain(&html)
            .map(|(p, text)| Output {
                path: p,
                bytes: text.as_bytes(),
                in_place: false,
            })
            .collect();
        write_all(&outputs)?;
    }
    if a.json {
        let out = json!({
            "identify": poses.file(), "validate": validate.file(),
            "noise_floor_mean_m": floor,
            "bound_parameters": c.bound_params,
            "bound_lm_parameter_count": c.nonlinear_bound_params,
            "bound": bound,
            "bound_lm_parameters": lm_bound,
            "bound_full_model": full_bound,
            "twin": twin.is_some(),
            "prior_calibration": prior.as_ref().map(|(name, s)| json!({
                "name": name,
                "report": a.report.as_ref().map(|p| p.display().to_string()),
                "compliance": a.compliance.compliance.as_ref().map(|p| p.display().to_string()),
                "vs_measured": s.vs_measured,
                "vs_truth": s.vs_truth,
            })),
            "methods": rows.iter().map(|(n, s, t)| json!({
                "name": n,
                "vs_measured": s.as_ref().ok(),
                "vs_truth": t,
                "error": s.as_ref().err(),
                "paper_mean_m": paper_of(n).map(|x| x * 1e-3),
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
        if twin.is_some() {
            "paper (Table 6)"
        } else {
            ""
        },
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
                paper_of(n).map(|x| format!("{x:.3}")).unwrap_or_default(),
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
        (
            "bound of the full model (+ compliance, joint noise)".to_string(),
            full_bound,
        ),
    ] {
        let Some(b) = b else { continue };
        t.row([
            label.to_string(),
            mm(b.vs_measured_mean_m),
            "".into(),
            "".into(),
            mm(b.vs_truth_mean_m),
            "".into(),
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

/// The row of a prior calibration (`--report`, `--compliance`) on the validation poses:
/// its label and errors (against the truth where the poses have it); `None` without
/// either flag. The model is `validate --report`'s ([`super::validate::report_model`],
/// [`super::compliance::deflect`]).
fn prior_row(
    a: &Args,
    r: &crate::common::Robot,
    chain: &urdfcal::model::Chain,
    nominal: &urdfcal::model::Params,
    validate: &urdfcal::data::PoseSet,
) -> CliResult<Option<(String, urdfcal::report::ErrorSummary)>> {
    if a.report.is_none() && a.compliance.compliance.is_none() {
        return Ok(None);
    }
    let (mut params, report_compliance) = match &a.report {
        Some(p) => super::validate::report_model(p, r, chain, a.force)?,
        None => (nominal.clone(), None),
    };
    let poses = super::compliance::deflect(
        &a.compliance,
        report_compliance.as_ref().zip(a.report.as_deref()),
        &r.urdf,
        chain,
        &mut params,
        validate.clone(),
    )?;
    let s = urdfcal::report::PoseErrors::of(&chain.kinematics(params.as_slice()), &poses).summary();
    let file = |p: &std::path::Path| {
        p.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| p.display().to_string())
    };
    let mut name = match &a.report {
        Some(p) => format!("prior calibration ({})", file(p)),
        None => "nominal model".to_string(),
    };
    if let Some(c) = &a.compliance.compliance {
        name.push_str(&format!(" + compliance ({})", file(c)));
    } else if report_compliance.is_some() {
        name.push_str(" + its compliance");
    }
    Ok(Some((name, s)))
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
