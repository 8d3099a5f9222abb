//! `urdfcal study`: Monte Carlo over seeded trials, every method against the bound.

use crate::cmd::simulate::SimArgs;
use crate::common::{write_texts, CliError, CliResult, Files, RobotArgs, ToolArgs};
use crate::table::Table;
use serde_json::json;
use std::path::PathBuf;
use urdfcal::calibrate::compare::all_methods;
use urdfcal::calibrate::study::{run_trials, Trial};
use urdfcal::report::noise_floor_mean;
use urdfcal::sim::{self, Scenario, ScenarioKind};
use urdfcal::urdf::Urdf;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    tool: ToolArgs,
    #[command(flatten)]
    sim: SimArgs,
    /// Number of seeded trials (seeds seed, seed+1, ...), run in parallel. Default 100;
    /// with --effects-table 3 (per row of the table).
    #[arg(long, value_name = "N")]
    trials: Option<usize>,
    /// paper-experiment: the table of what each effect costs: the twin with every
    /// effect, with all but one, with one alone and with none (mean validation error
    /// against the truth over the --trials seeds of each row).
    #[arg(long)]
    effects_table: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Also write a self-contained HTML report (inline charts, no network): the
    /// verdict, the table and a box plot of each method's mean error over the trials.
    #[arg(long, value_name = "FILE.html")]
    html: Option<PathBuf>,
    /// Also write a Markdown summary (verdict and table) for issues and pull requests.
    #[arg(long, value_name = "FILE.md")]
    markdown: Option<PathBuf>,
}

mod twin;

/// `--html` and `--markdown` of a study (nothing when neither is given): the pages of
/// `trials` under `title` and `subtitle`, written as one atomic group.
fn write_pages(a: &Args, trials: &[Trial], title: &str, subtitle: &str, floor: f64) -> CliResult {
    write_md_html(
        a,
        || urdfcal::export::html::study_markdown(trials, &format!("{title}: {subtitle}"), floor),
        || {
            urdfcal::export::html::study_html(
                trials,
                &urdfcal::export::html::StudyPage {
                    title,
                    subtitle,
                    noise_floor_m: floor,
                },
            )
        },
    )
}

/// Writes the `--markdown` and `--html` pages that were asked for (each text made only
/// then) as one atomic group.
fn write_md_html(
    a: &Args,
    markdown: impl FnOnce() -> String,
    html: impl FnOnce() -> String,
) -> CliResult {
    let md = a.markdown.as_ref().map(|p| (p, markdown()));
    let html = a.html.as_ref().map(|p| (p, html()));
    let texts: Vec<_> = md.into_iter().chain(html).collect();
    write_texts(&texts)
}

/// `--urdf` is read, `--html` and `--markdown` are written: no overlap, and the report
/// folders are usable (the simulation and the twin study both).
fn check_files(a: &Args) -> CliResult {
    Files::new()
        .input("--urdf", a.robot.urdf.as_deref())
        .output("--html", a.html.as_deref())
        .output("--markdown", a.markdown.as_deref())
        .check()?;
    crate::cmd::demo_html::check_folder("--html", a.html.as_deref())?;
    crate::cmd::demo_html::check_folder("--markdown", a.markdown.as_deref())
}

/// The JSON `rows` of a study (the simulation study and the twin study): per row
/// `name`, the medians and 5/95 % quantiles of the mean errors, `failed`.
fn rows_json(rows: &[urdfcal::calibrate::study_rows::StudyRow]) -> Vec<serde_json::Value> {
    rows.iter()
        .map(|r| {
            json!({
                "name": r.name,
                "vs_measured_mean_m": {"median": r.meas.0, "p5": r.meas.1, "p95": r.meas.2},
                "vs_truth_mean_m": {"median": r.truth.0, "p5": r.truth.1, "p95": r.truth.2},
                "failed": r.failed,
            })
        })
        .collect()
}

pub fn run(a: Args) -> CliResult {
    let default = if a.effects_table { 3 } else { 100 };
    let trials = a.trials.unwrap_or(default);
    if trials == 0 {
        return Err(CliError::input("--trials must be at least 1, got 0"));
    }
    if a.sim.scenario == ScenarioKind::PaperExperiment {
        return twin::run(&a, trials);
    }
    if a.effects_table {
        return Err(CliError::with_hint(
            "--effects-table applies to --scenario paper-experiment only",
            "add --scenario paper-experiment (the twin's effects)",
        ));
    }
    let trials_n = trials;
    check_files(&a)?;
    let opts = a.sim.options()?;
    let sigma = opts.noise_m;
    let methods = all_methods(sigma);
    // Check the set-up once, with a clear error, before starting the trials.
    let _ = a.sim.run(&a.robot, &a.tool)?;
    let bar = crate::progress::bar(trials_n, "trials");
    let scenario = a.sim.scenario();
    let urdf = a.robot.load_urdf()?;
    let (base, tip) = a.robot.chain_ends(&urdf)?;
    let tool = a.tool.single()?;
    let (frame_xyz, frame_rpy) = a.sim.twin.tracker_frame(false);
    let robot = |seed: u64| {
        match scenario {
            Scenario::PaperTable3 => sim::paper_robot(&Urdf::baxter(), false),
            Scenario::PaperTable1 => sim::paper_robot(&Urdf::baxter(), true),
            Scenario::PaperExperiment => sim::twin::paper_experiment_robot(&Urdf::baxter()),
            Scenario::Random {
                sigma_pos_m,
                sigma_rot_rad,
            } => sim::random_robot(&urdf, &base, &tip, tool, sigma_pos_m, sigma_rot_rad, seed),
        }
        .map(|r| sim::twin::with_tracker_frame(r, &frame_xyz, &frame_rpy))
    };
    let trials = run_trials(robot, &opts, &methods, a.sim.seed, trials_n, || bar.inc(1))?;
    bar.finish_and_clear();
    all_failed(
        trials
            .iter()
            .flat_map(|t| t.methods.iter().map(|m| m.result.as_ref().err())),
        "--n-identify",
    )?;
    let rows = urdfcal::calibrate::study_rows::study_rows(&trials);
    // The pages' subtitle, and the first line of the printed table.
    let subtitle = format!(
        "{} trials of scenario {} (seeds {}..{}), {} + {} poses, noise {} mm per axis",
        trials_n,
        a.sim.scenario,
        a.sim.seed,
        a.sim.seed + trials_n as u64 - 1,
        opts.n_identify,
        opts.n_validate,
        a.sim.noise_mm
    );
    if a.html.is_some() || a.markdown.is_some() {
        let floor = noise_floor_mean(sigma);
        write_pages(&a, &trials, "urdfcal Monte Carlo study", &subtitle, floor)?;
    }
    if a.json {
        let out = json!({
            "scenario": a.sim.scenario.as_str(),
            "trials": trials_n,
            "seed": a.sim.seed,
            "noise_m": sigma,
            "noise_floor_mean_m": noise_floor_mean(sigma),
            "rows": rows_json(&rows),
        });
        println!("{}", serde_json::to_string_pretty(&out).expect("json"));
        return Ok(());
    }
    println!("{subtitle}");
    if a.sim.scenario == ScenarioKind::Random {
        println!(
            "random truth: σ = {} mm on translations and the tool, {} mrad on orientations",
            a.sim.sigma_pos_mm, a.sim.sigma_rot_mrad
        );
    }
    print!("{}", render(&rows, sigma));
    Ok(())
}

/// Every method failed in every trial (`errors`: one per method and trial, `None` for a
/// success): exit 2 with the first reason, and a hint naming `flag` (the count that is
/// most often too small).
pub fn all_failed<'a, E: std::fmt::Display + 'a>(
    mut errors: impl Iterator<Item = Option<&'a E>>,
    flag: &str,
) -> CliResult {
    let mut first = None;
    let all = errors.all(|e| {
        if first.is_none() {
            first = e.map(|e| e.to_string());
        }
        e.is_some()
    });
    match first {
        Some(e) if all => Err(CliError::with_hint(
            format!("every method failed; the first: {e}"),
            format!("change what the message names (e.g. a larger {flag})"),
        )),
        _ => Ok(()),
    }
}

/// One row of a study (the library's [`urdfcal::calibrate::study_rows`]).
pub use urdfcal::calibrate::study_rows::StudyRow as Row;

pub fn render(rows: &[Row], sigma: f64) -> String {
    render_with_floor(rows, noise_floor_mean(sigma))
}

/// [`render`] with the noise floor given (the twin's poses each have their σ).
pub fn render_with_floor(rows: &[Row], floor_m: f64) -> String {
    let mm = |x: f64| format!("{:.3}", x * 1e3);
    let mut t = Table::new([
        "validation mean error [mm]",
        "median",
        "5-95 %",
        "median vs truth",
        "5-95 % vs truth",
        "failed",
    ]);
    // A method that failed in every trial has no statistics: "failed", not NaN.
    let band = |b: (f64, f64, f64)| {
        if b.0.is_nan() {
            ("-".to_string(), "-".to_string())
        } else {
            (mm(b.0), format!("{}-{}", mm(b.1), mm(b.2)))
        }
    };
    let mut reasons = String::new();
    for r in rows {
        let (meas, meas_band) = band(r.meas);
        let (truth, truth_band) = band(r.truth);
        t.row([
            r.name.clone(),
            meas,
            meas_band,
            truth,
            truth_band,
            r.failed.to_string(),
        ]);
        if let Some(e) = &r.error {
            reasons.push_str(&format!(
                "{} failed ({} trials), e.g.: {e}\n",
                r.name, r.failed
            ));
        }
    }
    format!(
        "{}noise floor (perfect model vs measurements): {} mm\n{reasons}",
        t.render(),
        mm(floor_m)
    )
}
