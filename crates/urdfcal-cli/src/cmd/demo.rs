//! `urdfcal demo`: the paper's simulation study on the embedded Baxter, with the
//! paper's method, the corrected method and the error bound side by side.

use crate::cmd::simulate::{write_simulation, SimArgs};
use crate::common::{CliError, CliResult, RobotArgs, ToolArgs};
use crate::table::Table;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use urdfcal::calibrate::compare::{all_methods, MethodId, MethodSpec};
use urdfcal::calibrate::fingerprint::Fingerprints;
use urdfcal::calibrate::report::CalibrationReport;
use urdfcal::calibrate::study::{run_trial, run_trials, Trial};
use urdfcal::model::patch::origin_edits;
use urdfcal::report::{noise_floor_mean, PoseErrors};
use urdfcal::sim::paper::{TABLE4_AFTER_MM, TABLE4_BEFORE_MM};
use urdfcal::sim::{self, ScenarioKind, Simulation};
use urdfcal::urdf::write::{patch, write_atomic};
use urdfcal_plot::{LineChart, Panel, PoseErrorChart, RefLine, Series, SmallMultiples};

#[derive(clap::Args)]
pub struct Args {
    /// Folder for every file the demo uses and writes.
    #[arg(long, value_name = "DIR", default_value = "urdfcal-demo")]
    out: PathBuf,
    /// Seed of the (first) trial.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Number of seeded trials (seeds seed, seed+1, ...): medians and 5-95 % bands.
    #[arg(long, default_value_t = 1)]
    trials: usize,
    /// Identification poses.
    #[arg(long, default_value_t = 150)]
    n_identify: usize,
    /// Validation poses.
    #[arg(long, default_value_t = 150)]
    n_validate: usize,
    /// Pose measurement noise σ per axis, millimetres.
    #[arg(long, default_value_t = 1.0)]
    noise_mm: f64,
    /// Also write a self-contained HTML report of the demo (inline charts, no network).
    #[arg(long, value_name = "FILE.html")]
    html: Option<PathBuf>,
    /// Also write a Markdown summary of the demo's comparison.
    #[arg(long, value_name = "FILE.md")]
    markdown: Option<PathBuf>,
}

pub fn run(a: Args) -> CliResult {
    if a.trials == 0 {
        return Err(CliError::input("--trials must be at least 1, got 0"));
    }
    crate::common::Files::new()
        .output("--html", a.html.as_deref())
        .output("--markdown", a.markdown.as_deref())
        .check()?;
    crate::cmd::demo_html::check_folder("--html", a.html.as_deref())?;
    crate::cmd::demo_html::check_folder("--markdown", a.markdown.as_deref())?;
    let sim_args = SimArgs {
        scenario: ScenarioKind::PaperTable3,
        n_identify: a.n_identify,
        n_validate: a.n_validate,
        noise_mm: a.noise_mm,
        tracker_noise_mm: 0.02,
        flex_noise_mm: 0.0,
        sigma_pos_mm: 0.0,
        sigma_rot_mrad: 0.0,
        seed: a.seed,
        twin: Default::default(),
    };
    let no_robot = RobotArgs {
        urdf: None,
        base: None,
        tip: None,
    };
    let s = sim_args.run(&no_robot, &ToolArgs { tool: vec![] })?;
    let sigma = a.noise_mm * 1e-3;
    let methods = all_methods(sigma);
    let trial = run_trial(&s, &methods, a.seed, sigma);
    // Nothing is written when no method can run on these options.
    crate::cmd::study::all_failed(
        trial.methods.iter().map(|m| m.result.as_ref().err()),
        "--n-identify",
    )?;
    write_simulation(&a.out, &s, &sim_args, None)?;
    let commands = write_method_files(&a.out, &s, &methods, &trial)?;
    println!(
        "The paper's simulation study (Table 3 truth, Baxter left arm base -> {}), seed {}:\n\
         {} identification + {} validation poses, noise {} mm per axis, sweeps with 0.02 mm tracker noise.\n",
        sim::paper::TIP,
        a.seed,
        s.identify.len(),
        s.validate.len(),
        a.noise_mm
    );
    print!("{}", single_table(&trial, sigma));
    let mut study = None;
    if a.trials > 1 {
        let bar = crate::progress::bar(a.trials, "trials");
        let trials = run_trials(
            |_| sim::paper_robot(&urdfcal::urdf::Urdf::baxter(), false),
            &sim_args.options()?,
            &methods,
            a.seed,
            a.trials,
            || bar.inc(1),
        )?;
        bar.finish_and_clear();
        println!();
        print!(
            "{}",
            crate::cmd::study::render(&urdfcal::calibrate::study_rows::study_rows(&trials), sigma)
        );
        study = Some(trials);
    }
    crate::cmd::demo_html::write(
        &s,
        &trial,
        study.as_deref(),
        sigma,
        a.html.as_deref(),
        a.markdown.as_deref(),
    )?;
    println!(
        "\nfiles in {} (re-derive any number with the commands in commands.sh):",
        a.out.display()
    );
    print!("{commands}");
    Ok(())
}

fn mm(x: f64) -> String {
    format!("{:.3}", x * 1e3)
}

/// A table like the paper's Table 4, for one trial.
fn single_table(t: &Trial, sigma: f64) -> String {
    let mut tab = Table::new([
        "validation error [mm]",
        "mean",
        "max",
        "std",
        "mean vs truth",
        "max vs truth",
    ]);
    let row = |tab: &mut Table, name: &str, s: &urdfcal::report::ErrorSummary| {
        let tr = s.vs_truth;
        tab.row([
            name.to_string(),
            mm(s.vs_measured.mean_m),
            mm(s.vs_measured.max_m),
            mm(s.vs_measured.std_m),
            tr.map(|x| mm(x.mean_m)).unwrap_or_default(),
            tr.map(|x| mm(x.max_m)).unwrap_or_default(),
        ]);
    };
    row(&mut tab, "nominal (before)", &t.before);
    let mut failures = String::new();
    for m in &t.methods {
        match &m.result {
            Ok((_, s)) => row(&mut tab, &m.name, s),
            Err(e) => {
                tab.row([m.name.clone(), "failed".to_string()]);
                let _ = writeln!(failures, "{} failed: {e}", m.name);
            }
        }
    }
    tab.row([
        "paper Table 4, before".to_string(),
        format!("{:.3}", TABLE4_BEFORE_MM[0]),
        format!("{:.3}", TABLE4_BEFORE_MM[1]),
        format!("{:.3}", TABLE4_BEFORE_MM[2]),
    ]);
    tab.row([
        "paper Table 4, after".to_string(),
        format!("{:.3}", TABLE4_AFTER_MM[0]),
        format!("{:.3}", TABLE4_AFTER_MM[1]),
        format!("{:.3}", TABLE4_AFTER_MM[2]),
    ]);
    tab.row([
        "noise floor 2σ√(2/π)".to_string(),
        mm(noise_floor_mean(sigma)),
        "".into(),
        "".into(),
        "0.000".into(),
    ]);
    if let Some(b) = t.nonlinear_bound {
        tab.row([
            match t.nonlinear_bound_params {
                Some(k) => format!("estimation bound, lm's {k} parameters"),
                None => "estimation bound, lm's parameters".to_string(),
            },
            mm(b.vs_measured_mean_m),
            "".into(),
            "".into(),
            mm(b.vs_truth_mean_m),
        ]);
    }
    if let Some(b) = t.bound {
        tab.row([
            format!("estimation bound, {} positions", t.bound_params),
            mm(b.vs_measured_mean_m),
            "".into(),
            "".into(),
            mm(b.vs_truth_mean_m),
        ]);
    }
    tab.render() + &failures
}

/// A file-name slug of a method name.
fn slug(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect();
    while s.contains("--") {
        s = s.replace("--", "-");
    }
    s.trim_matches('-').to_string()
}

/// For each method: the calibrated URDF, its report, and the command that re-derives
/// it; plus the plots. Returns the commands.
fn write_method_files(
    dir: &Path,
    s: &Simulation,
    methods: &[MethodSpec],
    trial: &Trial,
) -> CliResult<String> {
    let chain = &s.robot.chain;
    let w = |name: &str, bytes: &[u8]| -> CliResult {
        write_atomic(&dir.join(name), bytes).map_err(|e| {
            CliError::input(format!("{}: cannot write: {e}", dir.join(name).display()))
        })
    };
    let d = dir.display();
    let common = format!(
        "--urdf {d}/nominal.urdf {} --poses {d}/identify.csv --validate {d}/validate.csv",
        sim::paper::chain_flags()
    );
    let mut cmds =
        String::from("#!/bin/sh\n# Re-derive each method's numbers of `urdfcal demo`.\nset -e\n");
    let mut pose_chart = PoseErrorChart::new("Validation error per pose (cf. the paper's Fig. 6)")
        .labels("validation pose", "position error vs measurement [mm]");
    let before = PoseErrors::of(
        &chain.kinematics(s.robot.nominal_params.as_slice()),
        &s.validate,
    );
    pose_chart = pose_chart.series(
        "nominal",
        &before
            .measured
            .iter()
            .map(|e| e.norm() * 1e3)
            .collect::<Vec<_>>(),
    );
    for (m, o) in methods.iter().zip(&trial.methods) {
        let Ok((cal, _)) = &o.result else { continue };
        let name = slug(&m.name);
        let text = patch(
            &s.robot.nominal,
            &origin_edits(chain, &cal.nominal, &cal.params),
        )?;
        w(&format!("{name}.urdf"), text.as_bytes())?;
        let kf = cal.method.uses_kf().then_some(m.opts.kf);
        let mut rep = CalibrationReport::new(
            chain,
            cal,
            kf,
            m.opts.sigma_m,
            Some(&s.identify),
            Some(&s.validate),
        );
        rep.urdf_file = Some(format!("{d}/nominal.urdf"));
        rep.out_file = Some(format!("{d}/{name}.urdf"));
        rep.fingerprint = Some(Fingerprints::new(
            s.robot.nominal.source(),
            chain,
            &s.robot.nominal_params.tool(),
            Some(&text),
        ));
        // `calibrate` refuses an unusable fit (exit 3) unless --force.
        let unusable = rep.usability.as_ref().is_some_and(|u| !u.usable);
        w(
            &format!("{name}.json"),
            serde_json::to_string_pretty(&rep).expect("json").as_bytes(),
        )?;
        let mut flags = format!("--method {}", cal.method.as_str());
        if kf.is_some() {
            flags.push_str(&format!(" --kf-preset {}", m.opts.kf.preset));
        }
        if m.opts.axis.plane_method != urdfcal::axis::PlaneMethod::default() {
            flags.push_str(&format!(" --plane-fit {}", m.opts.axis.plane_method));
        }
        if m.uses_sweeps() {
            flags.push_str(&format!(" --sweeps {d}/sweeps.csv"));
        }
        let mut note = String::new();
        if unusable {
            flags.push_str(" --force");
            note = "# the next fit is not usable: calibrate exits 3 and writes only with --force\n"
                .into();
        }
        let status = if unusable { " || [ $? -eq 3 ]" } else { "" };
        let _ = writeln!(
            cmds,
            "{note}# {}\nurdfcal calibrate {common} {flags} --out {d}/{name}.urdf --report {d}/{name}.json{status}\n\
             urdfcal validate --urdf {d}/{name}.urdf --tip {} --report {d}/{name}.json --poses {d}/validate.csv",
            m.name,
            sim::paper::TIP
        );
        if matches!(m.id, Some(MethodId::KfPaper | MethodId::Lsq)) {
            let after = PoseErrors::of(&chain.kinematics(cal.params.as_slice()), &s.validate);
            pose_chart = pose_chart.series(
                &m.name,
                &after
                    .measured
                    .iter()
                    .map(|e| e.norm() * 1e3)
                    .collect::<Vec<_>>(),
            );
        }
        if m.id == Some(MethodId::KfPaper) {
            w("kf_history.svg", kf_history_svg(s, cal, &m.name).as_bytes())?;
        }
    }
    let pose_chart = pose_chart
        .noise_floor(noise_floor_mean(s.identify.sigma_of(0, 1e-3)) * 1e3)
        .means(true);
    w("errors.svg", pose_chart.to_svg().as_bytes())?;
    w("commands.sh", cmds.as_bytes())?;
    Ok("  nominal.urdf actual.urdf truth.json identify.csv validate.csv sweeps.csv\n  \
        <method>.urdf and <method>.json for each method; errors.svg (Fig. 6), kf_history.svg (Fig. 5); commands.sh\n"
        .to_string())
}

/// The filter's estimate of each parameter over the poses, with the truth dashed
/// (the paper's Fig. 5).
fn kf_history_svg(s: &Simulation, cal: &urdfcal::calibrate::Calibration, name: &str) -> String {
    let reg = &cal.registry;
    let Some(h) = &cal.kf_history else {
        return String::new();
    };
    let panels: Vec<Panel> = cal
        .estimated
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let v: Vec<f64> = h.row(k).iter().map(|x| x * 1e3).collect();
            LineChart::new(reg.params[i].name.clone())
                .x_label("pose")
                .y_label("mm")
                .series(Series::from_values("estimate", &v, 0.0))
                .reference(RefLine::new(s.robot.true_params[i] * 1e3, "true").in_legend(true))
        })
        .collect();
    SmallMultiples::new(
        format!("Parameter estimates over the filter's steps: {name} (cf. the paper's Fig. 5)"),
        panels,
    )
    .columns(4)
    .to_svg()
}
