//! `urdfcal calibrate`: identify the robot's geometry from measurements and write the
//! corrected URDF and a JSON report.

use crate::cmd::export::DescriptionArgs;
use crate::common::{choices, write_all, CliError, CliResult, Files, Output, RobotArgs, ToolArgs};
use crate::input::{read_poses, read_sweeps, warn_skipped, AxisArgs, InputArgs};
use crate::table::Table;
use std::path::PathBuf;
use urdfcal::axis::PlaneMethod;
use urdfcal::calibrate::fingerprint::Fingerprints;
use urdfcal::calibrate::frame::{base_frame_decision, check_frame, BaseFrameDecision, FrameCheck};
use urdfcal::calibrate::report::CalibrationReport;
use urdfcal::calibrate::verdict::Usability;
use urdfcal::calibrate::{
    calibrate, CalibrateOptions, Calibration, EkfPreset, KfConfig, KfPreset, Method,
};
use urdfcal::estimate::lm::Loss;
use urdfcal::model::patch::origin_edits;
use urdfcal::model::Chain;
use urdfcal::params::Unit;
use urdfcal::urdf::write::patch;

/// The parameter groups `lm` and `ekf` estimate without `--params`.
pub const DEFAULT_GROUPS: &str = "positions,orientations,tool";

/// Estimation options shared by `calibrate`, `demo` and `compare`.
#[derive(clap::Args, Debug, Clone)]
pub struct EstimateArgs {
    /// Kalman filter settings.
    #[arg(long, default_value = "statistical", value_parser = choices(&KfPreset::ALL, KfPreset::as_str, KfPreset::description))]
    pub kf_preset: KfPreset,
    /// Override the filter's initial covariance P0 (isotropic, SI units: m²).
    #[arg(long, value_name = "M2")]
    pub kf_p0: Option<f64>,
    /// Override the filter's random-walk covariance Q (isotropic, m²).
    #[arg(long, value_name = "M2")]
    pub kf_q: Option<f64>,
    /// Override the filter's measurement covariance R (isotropic, m²).
    #[arg(long, value_name = "M2")]
    pub kf_r: Option<f64>,
    /// Measurement σ per axis in millimetres, when the poses file has no sigma column.
    #[arg(long, default_value_t = 1.0)]
    pub sigma_mm: f64,
    /// Trust the stated σ (the poses' sigma column, or --sigma-mm) for the standard
    /// errors, the bound and the noise floor. By default they use the a-posteriori σ:
    /// the residuals' scale times the stated σ.
    #[arg(long)]
    pub sigma_fixed: bool,
    /// Plane fit of the axis method.
    #[arg(long, default_value = "tls", value_parser = choices(&PlaneMethod::ALL, PlaneMethod::as_str, PlaneMethod::description))]
    pub plane_fit: PlaneMethod,
    /// lm, ekf: parameter groups to estimate (positions, orientations, offsets, base,
    /// tool, compliance, payload). Default: positions,orientations,tool; `calibrate` adds
    /// base when the measurements look like another frame than the base link.
    /// `compliance`: each joint's deflection under gravity (from the URDF's masses).
    #[arg(long, value_name = "GROUPS")]
    pub params: Option<String>,
    /// lm: robust loss on each pose's residual in σ, `huber:K` or `cauchy:K` (e.g. huber:2).
    #[arg(long, value_name = "LOSS")]
    pub robust: Option<String>,
    /// lm: most iterations.
    #[arg(long, default_value_t = 100)]
    pub max_iterations: usize,
    /// lm: ignore --sweeps (by default the measured axes enter as priors).
    #[arg(long)]
    pub no_axis_priors: bool,
    /// ekf: settings (statistical: Q = 0, R = σ²I, prior 5 mm / 10 mrad; paper: P0 = Q = 1e-4 I, R = 1e-2 I).
    #[arg(long, default_value = "statistical", value_parser = choices(&EkfPreset::ALL, EkfPreset::as_str, EkfPreset::description))]
    pub ekf_preset: EkfPreset,
    /// ekf: passes over the poses (1 = the plain EKF; more re-linearise).
    #[arg(long, default_value_t = 1)]
    pub ekf_passes: usize,
    /// lm, ekf: model selection (--keep-weak, --fix, --free, --prior, --select).
    #[command(flatten)]
    pub model: Box<crate::cmd::model_print::ModelArgs>,
    /// lm, ekf: gravity and payload of the compliance model.
    #[command(flatten)]
    pub compliance: Box<crate::cmd::compliance::ComplianceArgs>,
}

impl EstimateArgs {
    pub fn options(&self, method: Method) -> CliResult<CalibrateOptions> {
        self.check_applies(method)?;
        let sigma_m =
            urdfcal::data::sigma_floored(crate::checks::sigma_mm("--sigma-mm", self.sigma_mm)?);
        for (name, v) in [
            ("--kf-p0", self.kf_p0),
            ("--kf-q", self.kf_q),
            ("--kf-r", self.kf_r),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(CliError::input(format!(
                        "{name} must be a non-negative number (m²), got {}",
                        urdfcal::show::fmt_num(v)
                    )));
                }
                if name == "--kf-r" && v == 0.0 {
                    return Err(CliError::with_hint(
                        "--kf-r must be positive (m²), got 0: the filter needs a measurement \
                         covariance R > 0",
                        "--kf-r is the filter's R in m² (1e-6 for 1 mm per axis); leave --kf-r \
                         out to use R = σ² from the poses' sigma column or --sigma-mm",
                    ));
                }
            }
        }
        let mut opts = CalibrateOptions {
            method,
            kf: KfConfig {
                preset: self.kf_preset,
                p0: self.kf_p0,
                q: self.kf_q,
                r: self.kf_r,
            },
            sigma_m,
            sigma_fixed: self.sigma_fixed,
            ..CalibrateOptions::default()
        };
        opts.axis.plane_method = self.plane_fit;
        let groups: Result<Vec<urdfcal::params::Group>, _> = self
            .params
            .as_deref()
            .unwrap_or(DEFAULT_GROUPS)
            .split(',')
            .map(|g| g.trim().parse())
            .collect();
        let nl = &mut opts.nonlinear;
        nl.groups = groups.map_err(|e| {
            CliError::with_hint(
                format!("--params: {e}"),
                "e.g. --params positions,orientations,tool",
            )
        })?;
        if let Some(r) = &self.robust {
            nl.loss = r
                .parse::<Loss>()
                .map_err(|e| CliError::input(format!("--robust {e}")))?;
        }
        if self.max_iterations == 0 || self.ekf_passes == 0 {
            return Err(CliError::input(
                "--max-iterations and --ekf-passes must be at least 1",
            ));
        }
        nl.max_iterations = self.max_iterations;
        nl.use_sweeps = !self.no_axis_priors;
        nl.ekf.passes = self.ekf_passes;
        nl.ekf.preset = self.ekf_preset;
        crate::cmd::model_print::apply_model_args(&self.model, nl)?;
        Ok(opts)
    }
}

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    tool: ToolArgs,
    /// Poses CSV (joint columns in radians, x,y,z in metres; other names and units
    /// with --columns, --joint-map, --couple, --angles, --units).
    #[arg(long, value_name = "P.csv")]
    poses: Option<PathBuf>,
    /// Sweeps CSV of the axis method.
    #[arg(long, value_name = "S.csv")]
    sweeps: Option<PathBuf>,
    /// Method. Default: lm over positions, orientations and the tool point (and the base
    /// frame when the measurements look like another frame), with --sweeps as axis
    /// priors. The paper's two-step method is axis+kf.
    #[arg(long, value_parser = choices(&Method::ALL, Method::as_str, Method::description))]
    method: Option<Method>,
    #[command(flatten)]
    est: EstimateArgs,
    #[command(flatten)]
    input: InputArgs,
    #[command(flatten)]
    axis: AxisArgs,
    /// Held-out poses to report the accuracy on.
    #[arg(long, value_name = "V.csv")]
    validate: Option<PathBuf>,
    /// The calibrated URDF (the input patched: only changed origins differ).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Allow --out to be the input URDF (through a symbolic link: its target); the
    /// original is kept as FILE.bak, or FILE.bak.1, FILE.bak.2, ... if that exists.
    #[arg(long)]
    in_place: bool,
    /// JSON report (SI units).
    #[arg(long, value_name = "R.json")]
    report: Option<PathBuf>,
    /// Print the JSON report on stdout instead of tables.
    #[arg(long)]
    json: bool,
    /// Also write a Markdown summary for issues and pull requests: the verdict in one
    /// line, the error table and the changed parameters (mm, mrad).
    #[arg(long, value_name = "FILE.md")]
    markdown: Option<PathBuf>,
    /// Also write a self-contained HTML report (inline charts, no network): the verdict,
    /// errors before/after per pose, residuals, parameters, identifiability, filter
    /// history and sweeps.
    #[arg(long, value_name = "FILE.html")]
    html: Option<PathBuf>,
    #[command(flatten)]
    forms: Box<DescriptionArgs>,
    /// Write the URDF and the report of a fit that is not usable (its residuals far
    /// above the noise); the exit code is still 3.
    #[arg(long)]
    force: bool,
}

pub fn run(a: Args) -> CliResult {
    // compliance.json next to the URDF, when the fit may estimate compliances.
    let wants_compliance = a
        .est
        .params
        .as_deref()
        .is_some_and(|p| p.to_ascii_lowercase().contains("compliance"));
    let compliance_out = a
        .est
        .compliance
        .compliance_out
        .clone()
        .or_else(|| wants_compliance.then(|| crate::cmd::compliance::compliance_path(&a.out)));
    let files = Files::new()
        .input("--urdf", a.robot.urdf.as_deref())
        .input("--poses", a.poses.as_deref())
        .input("--sweeps", a.sweeps.as_deref())
        .input("--validate", a.validate.as_deref())
        .output("--out", Some(&a.out))
        .output("--report", a.report.as_deref())
        .output("--markdown", a.markdown.as_deref())
        .output("--html", a.html.as_deref())
        .output("--compliance-out", compliance_out.as_deref())
        .output("--xacro-properties", a.forms.xacro_properties.as_deref())
        .output("--yaml", a.forms.yaml.as_deref())
        .in_place("--out", "--urdf", a.in_place)
        .check()?;
    let r = a.robot.load()?;
    let chain = &r.chain;
    if chain.dof() == 0 {
        return Err(CliError::with_hint(
            format!(
                "{}: the chain {} -> {} has no movable joint: there is nothing to calibrate \
                 (every joint column of the data would be ignored)",
                r.urdf.file_name,
                chain.base_link(),
                chain.tip_link()
            ),
            "choose --base and --tip so that the chain holds the measured joints (`urdfcal info` lists the tree)",
        ));
    }
    // Without --method: lm over the groups the data support, with the sweeps (when
    // given) as axis priors. The paper's two-step method is `--method axis+kf`.
    let method = a.method.unwrap_or(Method::Lm);
    let mut opts = a.est.options(method)?;
    a.axis.apply(&mut opts.axis)?;
    let read = a.input.options(Some(chain))?;
    let poses = a
        .poses
        .as_ref()
        .map(|p| read_poses(p, "--poses", chain, &read))
        .transpose()?;
    if method.needs_poses() && poses.is_none() {
        return Err(CliError::with_hint(
            format!("method '{}' needs measured poses", method.as_str()),
            "pass --poses P.csv (or --method axis with --sweeps)",
        ));
    }
    if method.needs_sweeps() && a.sweeps.is_none() {
        return Err(CliError::with_hint(
            format!("method '{}' needs sweeps", method.as_str()),
            "pass --sweeps S.csv, or use --method lm",
        ));
    }
    let sweeps = a
        .sweeps
        .as_ref()
        .map(|p| read_sweeps(p, "--sweeps", Some(chain), &read))
        .transpose()?;
    let mut validate = a
        .validate
        .as_ref()
        .map(|p| read_poses(p, "--validate", chain, &read))
        .transpose()?;
    if let Some(p) = &poses {
        super::applies::check_measurements(method, p)?;
    }
    // Several targets per pose: one tool point each (crate::targets).
    let mut others: Vec<(&str, &mut urdfcal::data::PoseSet)> =
        validate.iter_mut().map(|v| ("--validate", v)).collect();
    let (targeted, mut nominal) =
        crate::targets::targeted(chain, &a.tool, poses.as_ref(), &mut others)?;
    let chain = &targeted;
    a.est
        .compliance
        .apply(&r.urdf, chain, &mut opts, &mut nominal)?;
    let frame = poses
        .as_ref()
        .and_then(|p| check_frame(chain, &nominal, p, opts.sigma_m));
    if let Some(f) = frame.as_ref().filter(|f| f.another_frame) {
        measurement_frame(f, method, &mut opts, a.est.params.is_some(), chain);
    }
    let cal = calibrate(chain, &nominal, poses.as_ref(), sweeps.as_ref(), &opts)?;
    let edits = origin_edits(chain, &cal.nominal, &cal.params);
    let text = patch(&r.urdf, &edits)?;
    let kf = method.uses_kf().then_some(opts.kf);
    if let Some(b) = cal.world_from_base() {
        eprintln!(
            "note: the estimated base frame (world_from_base: xyz {:?} m, rotation vector {:?} rad) goes into the report, not the URDF",
            b.translation.vector.as_slice(),
            b.rotation.scaled_axis().as_slice()
        );
    }
    let mut report = CalibrationReport::new(
        chain,
        &cal,
        kf,
        opts.sigma_m,
        poses.as_ref(),
        validate.as_ref(),
    );
    let verdict = Usability::of(
        chain,
        &cal,
        poses.as_ref(),
        validate.as_ref(),
        opts.sigma_m,
        frame.as_ref(),
    );
    let refused = !verdict.usable;
    let writes = !refused || a.force;
    report.usability = Some(Usability {
        forced: refused && a.force,
        ..verdict.clone()
    });
    report.frame_check = frame;
    report.urdf_file = Some(r.urdf.file_name.clone());
    report.out_file = writes.then(|| a.out.display().to_string());
    report.fingerprint = Some(Fingerprints::new(
        r.urdf.source(),
        chain,
        &a.tool.point(),
        writes.then_some(text.as_str()),
    ));
    let json = serde_json::to_string_pretty(&report).expect("report serialises");
    if writes {
        // The URDF and the report together, or neither.
        let mut outputs = vec![Output {
            path: &a.out,
            bytes: text.as_bytes(),
            in_place: files.is_in_place("--out"),
        }];
        if let Some(p) = &a.report {
            outputs.push(Output {
                path: p,
                bytes: json.as_bytes(),
                in_place: false,
            });
        }
        let compliance_json = report
            .compliance
            .as_ref()
            .map(|c| serde_json::to_string_pretty(c).expect("compliance serialises"));
        if let (Some(p), Some(text)) = (&compliance_out, &compliance_json) {
            outputs.push(Output {
                path: p,
                bytes: text.as_bytes(),
                in_place: false,
            });
        }
        let md = a
            .markdown
            .as_ref()
            .map(|p| (p, urdfcal::export::calibration_markdown(&report)));
        let html = a.html.as_ref().map(|p| {
            let ev = urdfcal::export::html::Evidence::new(
                chain,
                &cal,
                poses.as_ref(),
                validate.as_ref(),
            );
            (p, urdfcal::export::html::calibration_html(&report, &ev))
        });
        let forms = a.forms.texts(&edits, &r.urdf.file_name)?;
        outputs.extend(
            md.iter()
                .chain(&html)
                .chain(&forms)
                .map(|(p, text)| Output {
                    path: p,
                    bytes: text.as_bytes(),
                    in_place: false,
                }),
        );
        write_all(&outputs)?;
    }
    // Skipped sweep groups and questionable axis fits (e.g. regression planes that are
    // nearly vertical) are reported on stderr, as `urdfcal axes` does, whatever the
    // output format.
    let sweeps_file = sweeps.as_ref().map_or("", |s| s.file.as_str());
    warn_skipped(&cal.skipped_sweeps, sweeps_file);
    crate::cmd::model_print::warn_model(&report);
    for s in &cal.sweeps {
        for w in &s.fit.warnings {
            eprintln!(
                "warning: {sweeps_file}: the sweep of '{}'{}: {w}",
                s.joint,
                s.target
                    .as_deref()
                    .map(|t| format!(" (target '{t}')"))
                    .unwrap_or_default()
            );
        }
    }
    if a.json {
        println!("{json}");
    } else {
        print_summary(chain, &cal, &report);
        if let Some(c) = &report.compliance {
            crate::cmd::compliance::print_compliance(c);
        }
        crate::cmd::model_print::print_model(&report);
        if writes {
            eprintln!(
                "wrote {} ({} joint origin(s) corrected)",
                a.out.display(),
                edits.len()
            );
            if let (Some(p), Some(_)) = (&compliance_out, &report.compliance) {
                eprintln!(
                    "wrote {} (joint compliances: not a URDF element)",
                    p.display()
                );
            }
        }
    }
    if refused {
        return Err(refusal(&verdict, &a, method));
    }
    Ok(())
}

/// The measurements look like another frame than the base link: the default fit
/// estimates the base frame (group `base`); otherwise say what to do.
fn measurement_frame(
    f: &FrameCheck,
    method: Method,
    opts: &mut CalibrateOptions,
    params_given: bool,
    chain: &Chain,
) {
    let (decision, what) = base_frame_decision(f, opts, params_given, chain);
    match decision {
        BaseFrameDecision::AlreadyEstimated => {}
        BaseFrameDecision::Added => {
            eprintln!(
                "note: {what}; estimating the base frame too (group 'base'): it goes into the \
                 report, not the URDF"
            );
        }
        BaseFrameDecision::NotSelected => {
            eprintln!(
                "warning: {what}; --params has no 'base', so the URDF will absorb that frame"
            );
            eprintln!("hint: add base to --params");
        }
        BaseFrameDecision::CannotEstimate => {
            eprintln!(
                "warning: {what}; '{}' cannot estimate a base frame",
                method.as_str()
            );
            eprintln!("hint: use --method lm (it estimates the base frame then)");
        }
    }
}

/// Exit 3: why the fit is not usable, the likely causes, and what was (not) written.
fn refusal(v: &Usability, a: &Args, method: Method) -> CliError {
    let mut lines = vec!["likely causes, most likely first:".to_string()];
    for (k, c) in v.causes.iter().enumerate() {
        lines.push(format!("  {}. {c}", k + 1));
    }
    if a.force {
        lines.push(format!(
            "note: --force: wrote {}{} although the fit is not usable; exit code 3",
            a.out.display(),
            a.report
                .as_ref()
                .map(|p| format!(" and {}", p.display()))
                .unwrap_or_default()
        ));
    } else {
        lines.push(format!(
            "note: nothing was written (not {}{}); --force writes the outputs anyway (and still exits 3)",
            a.out.display(),
            a.report
                .as_ref()
                .map(|p| format!(", not {}", p.display()))
                .unwrap_or_default()
        ));
    }
    CliError::Refused {
        message: format!(
            "the fit ({}) is not usable: {}",
            method.as_str(),
            v.reasons.join("; ")
        ),
        lines,
    }
}

/// The human-readable summary: axes, parameters, errors (mm, mrad).
pub fn print_summary(chain: &Chain, cal: &Calibration, rep: &CalibrationReport) {
    println!(
        "method {} on chain {} -> {}",
        cal.method.as_str(),
        chain.base_link(),
        chain.tip_link()
    );
    if !rep.sweeps.is_empty() {
        let origins = chain.origins(cal.params.as_slice());
        let mut t = Table::new([
            "joint",
            "target",
            "axis x",
            "axis y",
            "axis z",
            "r [rad]",
            "p [rad]",
            "y [rad]",
            "moved [mrad]",
            "fit rms [mm]",
            "flatness [mm]",
        ]);
        for s in &rep.sweeps {
            let o = origins
                .iter()
                .find(|(n, _)| *n == s.joint)
                .map(|(_, o)| o.rpy);
            let ax = rep.axes.iter().find(|a| a.joint == s.joint);
            let rpy = o.map(|v| [v.x, v.y, v.z]).unwrap_or([f64::NAN; 3]);
            t.row([
                s.joint.clone(),
                s.target.clone().unwrap_or_else(|| "-".into()),
                format!("{:.4}", s.direction[0]),
                format!("{:.4}", s.direction[1]),
                format!("{:.4}", s.direction[2]),
                format!("{:.4}", rpy[0]),
                format!("{:.4}", rpy[1]),
                format!("{:.4}", rpy[2]),
                ax.map(|a| format!("{:.3}", a.correction.angle_rad * 1e3))
                    .unwrap_or_default(),
                format!("{:.4}", s.fit_rms_m * 1e3),
                format!("{:.4}", s.flatness_m * 1e3),
            ]);
        }
        println!("\naxes (measurement frame) and the joint origins' rpy (cf. the paper's Tables 1 and 2):");
        print!("{}", t.render());
        if !rep.unswept.is_empty() {
            println!("no sweep (orientation kept): {}", rep.unswept.join(", "));
        }
    }
    if let Some(id) = &rep.identifiability {
        println!(
            "\nidentifiability: {} candidate parameters, rank {} (the model allows {}), {} estimated, {} fixed at nominal{}",
            id.candidates.len(),
            id.rank,
            id.structural_rank,
            cal.estimated.len(),
            id.fixed.len() + id.fixed_after_fit.len(),
            id.condition_number.map(|c| format!("; condition number {c:.3e}")).unwrap_or_default()
        );
        for f in &id.fixed {
            println!("  fixed {}", f.reason);
        }
        for f in id
            .fixed_after_fit
            .iter()
            .filter(|f| !id.weak.iter().any(|w| &w.name == *f))
        {
            println!("  fixed {f}: not determined by the data at the solution (standard error too large)");
        }
        for n in &id.near_unidentifiable {
            println!("  poorly determined (kept): {n}");
        }
    }
    if let Some(lm) = &rep.lm {
        println!(
            "levenberg-marquardt: {:?} after {} iterations, cost {:.6e} -> {:.6e}, {} linearisation pass{}{}",
            lm.termination,
            lm.iterations,
            lm.initial_cost,
            lm.cost,
            lm.passes,
            if lm.passes == 1 { "" } else { "es (re-linearised at the estimate)" },
            if lm.converged {
                ""
            } else {
                " (NOT converged: the result is the last iterate)"
            }
        );
        if !lm.downweighted.is_empty() {
            let lines: Vec<String> = lm
                .downweighted
                .iter()
                .map(|d| {
                    format!(
                        "line {} ({:.1}σ, w {:.2})",
                        d.line, d.residual_sigmas, d.weight
                    )
                })
                .collect();
            println!("  down-weighted poses: {}", lines.join(", "));
        }
    }
    if !cal.estimated.is_empty() {
        let mut t = Table::new([
            "parameter",
            "nominal",
            "estimate",
            "change",
            "std error",
            "unit",
        ]);
        for p in rep.parameters.iter().filter(|p| p.estimated) {
            let unit = match p.unit {
                Unit::Radian => "mrad",
                Unit::Metre => "mm",
                Unit::RadianPerNewtonMetre => "mrad/(N m)",
                Unit::MetrePerNewton => "mm/N",
                Unit::Kilogram => "g",
            };
            t.row([
                p.name.clone(),
                format!("{:.3}", p.nominal * 1e3),
                format!("{:.3}", p.estimate * 1e3),
                format!("{:.3}", (p.estimate - p.nominal) * 1e3),
                p.std_error
                    .map(|s| format!("{:.3}", s * 1e3))
                    .unwrap_or_else(|| "-".into()),
                unit.to_string(),
            ]);
        }
        println!("\nestimated parameters:");
        print!("{}", t.render());
        if cal.covariance.is_none() {
            println!("(no standard errors: with these filter settings P is not a covariance)");
        }
    }
    let mut t = Table::new(urdfcal::export::POSITION_ERROR_COLUMNS);
    for ba in [&rep.identify, &rep.validate].into_iter().flatten() {
        let mut row = |vs: &str,
                       b: Option<urdfcal::report::ErrorStats>,
                       a: Option<urdfcal::report::ErrorStats>| {
            if let (Some(b), Some(a)) = (b, a) {
                t.row([
                    format!("{} ({})", ba.file, ba.n_poses),
                    vs.to_string(),
                    format!("{:.3}", b.mean_m * 1e3),
                    format!("{:.3}", b.max_m * 1e3),
                    format!("{:.3}", b.std_m * 1e3),
                    format!("{:.3}", a.mean_m * 1e3),
                    format!("{:.3}", a.max_m * 1e3),
                    format!("{:.3}", a.std_m * 1e3),
                ]);
            }
        };
        row(
            "measured",
            Some(ba.before.vs_measured),
            Some(ba.after.vs_measured),
        );
        row("truth", ba.before.vs_truth, ba.after.vs_truth);
        for pt in &ba.per_target {
            row(
                &format!("target {} ({} rows), measured", pt.target, pt.rows),
                Some(pt.before.vs_measured),
                Some(pt.after.vs_measured),
            );
            row(
                &format!("target {}, truth", pt.target),
                pt.before.vs_truth,
                pt.after.vs_truth,
            );
        }
    }
    if let (Some(post), Some(scale)) = (rep.sigma_posterior_m, rep.residual_scale) {
        let stated = post / scale;
        println!(
            "\nσ per axis: stated {:.3} mm, a posteriori {:.3} mm (residual scale {:.3}); {}",
            stated * 1e3,
            post * 1e3,
            scale,
            if rep.sigma_fixed {
                "the statistics use the stated σ (--sigma-fixed)"
            } else {
                "the standard errors, the bound and the noise floor use the a-posteriori σ (--sigma-fixed to trust the stated one)"
            }
        );
    }
    if rep.identify.is_some() || rep.validate.is_some() {
        println!("\nposition error [mm]:");
        print!("{}", t.render());
        for ba in [&rep.identify, &rep.validate].into_iter().flatten() {
            if let Some(o) = &ba.orientation {
                println!(
                    "orientation error on {}: mean {:.3} -> {:.3} mrad, max {:.3} -> {:.3} mrad",
                    ba.file,
                    o.before.mean_rad * 1e3,
                    o.after.mean_rad * 1e3,
                    o.before.max_rad * 1e3,
                    o.after.max_rad * 1e3
                );
            }
        }
        print!(
            "noise floor (perfect model vs measurements): {:.3} mm",
            rep.noise_floor_mean_m * 1e3
        );
        if let Some(b) = rep.bound {
            print!(
                "; estimation bound ({} estimated parameters) on the validation poses: {:.3} mm vs truth, {:.3} mm vs measurements",
                cal.estimated.len(),
                b.vs_truth_mean_m * 1e3,
                b.vs_measured_mean_m * 1e3
            );
        }
        println!();
    }
}
