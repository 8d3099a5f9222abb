//! `urdfcal study`: Monte Carlo over seeded trials, every method against the bound.

use crate::cmd::simulate::SimArgs;
use crate::common::{CliError, CliResult, RobotArgs, ToolArgs};
use crate::table::Table;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;
use urdfcal::calibrate::compare::all_methods;
use urdfcal::calibrate::study::{median_band, run_trials, Trial};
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
    /// Number of seeded trials (seeds seed, seed+1, ...), run in parallel.
    #[arg(long, default_value_t = 100)]
    trials: usize,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> CliResult {
    if a.trials == 0 {
        return Err(CliError::input("--trials must be at least 1, got 0"));
    }
    let opts = a.sim.options()?;
    let sigma = opts.noise_m;
    let methods = all_methods(sigma);
    // Check the set-up once, with a clear error, before starting the trials.
    let _ = a.sim.run(&a.robot, &a.tool)?;
    let bar = ProgressBar::new(a.trials as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} trials {elapsed} (eta {eta})")
            .expect("template"),
    );
    if a.json {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let scenario = a.sim.scenario();
    let urdf = a.robot.load_urdf()?;
    let (base, tip) = a.robot.chain_ends(&urdf)?;
    let tool = a.tool.point();
    let robot = |seed: u64| match scenario {
        Scenario::PaperTable3 => sim::paper_robot(&Urdf::baxter(), false),
        Scenario::PaperTable1 => sim::paper_robot(&Urdf::baxter(), true),
        Scenario::Random {
            sigma_pos_m,
            sigma_rot_rad,
        } => sim::random_robot(&urdf, &base, &tip, tool, sigma_pos_m, sigma_rot_rad, seed),
    };
    let trials = run_trials(robot, &opts, &methods, a.sim.seed, a.trials, || bar.inc(1))?;
    bar.finish_and_clear();
    let rows = summarise(&trials);
    if a.json {
        let out = json!({
            "scenario": a.sim.scenario.as_str(),
            "trials": a.trials,
            "seed": a.sim.seed,
            "noise_m": sigma,
            "noise_floor_mean_m": noise_floor_mean(sigma),
            "rows": rows.iter().map(|r| json!({
                "name": r.name,
                "vs_measured_mean_m": {"median": r.meas.0, "p5": r.meas.1, "p95": r.meas.2},
                "vs_truth_mean_m": {"median": r.truth.0, "p5": r.truth.1, "p95": r.truth.2},
                "failed": r.failed,
            })).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&out).expect("json"));
        return Ok(());
    }
    println!(
        "{} trials of scenario {} (seeds {}..{}), {} + {} poses, noise {} mm per axis",
        a.trials,
        a.sim.scenario,
        a.sim.seed,
        a.sim.seed + a.trials as u64 - 1,
        opts.n_identify,
        opts.n_validate,
        a.sim.noise_mm
    );
    if a.sim.scenario == ScenarioKind::Random {
        println!(
            "random truth: σ = {} mm on translations and the tool, {} mrad on orientations",
            a.sim.sigma_pos_mm, a.sim.sigma_rot_mrad
        );
    }
    print!("{}", render(&rows, sigma));
    Ok(())
}

/// One row of a study: median and 5–95 % band of the validation mean error.
pub struct Row {
    pub name: String,
    pub meas: (f64, f64, f64),
    pub truth: (f64, f64, f64),
    pub failed: usize,
}

pub fn summarise(trials: &[Trial]) -> Vec<Row> {
    let n = trials.len();
    let mut rows = vec![Row {
        name: "nominal (before)".into(),
        meas: median_band(
            &trials
                .iter()
                .map(|t| t.before.vs_measured.mean_m)
                .collect::<Vec<_>>(),
        ),
        truth: median_band(
            &trials
                .iter()
                .filter_map(|t| t.before.vs_truth.map(|s| s.mean_m))
                .collect::<Vec<_>>(),
        ),
        failed: 0,
    }];
    for (k, m) in trials[0].methods.iter().enumerate() {
        let ok: Vec<_> = trials
            .iter()
            .filter_map(|t| t.methods[k].result.as_ref().ok())
            .collect();
        rows.push(Row {
            name: m.name.clone(),
            meas: median_band(
                &ok.iter()
                    .map(|(_, s)| s.vs_measured.mean_m)
                    .collect::<Vec<_>>(),
            ),
            truth: median_band(
                &ok.iter()
                    .filter_map(|(_, s)| s.vs_truth.map(|x| x.mean_m))
                    .collect::<Vec<_>>(),
            ),
            failed: n - ok.len(),
        });
    }
    if trials.iter().any(|t| t.nonlinear_bound.is_some()) {
        rows.push(Row {
            name: lm_bound_label(trials),
            meas: median_band(
                &trials
                    .iter()
                    .filter_map(|t| t.nonlinear_bound.map(|b| b.vs_measured_mean_m))
                    .collect::<Vec<_>>(),
            ),
            truth: median_band(
                &trials
                    .iter()
                    .filter_map(|t| t.nonlinear_bound.map(|b| b.vs_truth_mean_m))
                    .collect::<Vec<_>>(),
            ),
            failed: 0,
        });
    }
    rows.push(Row {
        name: format!(
            "estimation bound (paper's {} positions)",
            trials[0].bound_params
        ),
        meas: median_band(
            &trials
                .iter()
                .filter_map(|t| t.bound.map(|b| b.vs_measured_mean_m))
                .collect::<Vec<_>>(),
        ),
        truth: median_band(
            &trials
                .iter()
                .filter_map(|t| t.bound.map(|b| b.vs_truth_mean_m))
                .collect::<Vec<_>>(),
        ),
        failed: 0,
    });
    rows
}

pub fn render(rows: &[Row], sigma: f64) -> String {
    let mm = |x: f64| format!("{:.3}", x * 1e3);
    let mut t = Table::new([
        "validation mean error [mm]",
        "median",
        "5-95 %",
        "median vs truth",
        "5-95 % vs truth",
        "failed",
    ]);
    for r in rows {
        t.row([
            r.name.clone(),
            mm(r.meas.0),
            format!("{}-{}", mm(r.meas.1), mm(r.meas.2)),
            mm(r.truth.0),
            format!("{}-{}", mm(r.truth.1), mm(r.truth.2)),
            r.failed.to_string(),
        ]);
    }
    format!(
        "{}noise floor (perfect model vs measurements): {} mm\n",
        t.render(),
        mm(noise_floor_mean(sigma))
    )
}

/// The label of lm's bound with its parameter count (a range when the trials differ,
/// e.g. where the solution check fixed a parameter in some of them).
fn lm_bound_label(trials: &[Trial]) -> String {
    let ks: Vec<usize> = trials
        .iter()
        .filter_map(|t| t.nonlinear_bound_params)
        .collect();
    match (ks.iter().min(), ks.iter().max()) {
        (Some(a), Some(b)) if a == b => format!("estimation bound (lm's {a} parameters)"),
        (Some(a), Some(b)) => format!("estimation bound (lm's {a}-{b} parameters)"),
        _ => "estimation bound (lm's parameters)".into(),
    }
}
