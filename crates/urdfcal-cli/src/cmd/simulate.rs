//! `urdfcal simulate`: a simulated robot and its measurements, written to a folder.

use super::twin_args::TwinArgs;
use crate::common::{choices, CliError, CliResult, RobotArgs, ToolArgs};
use serde_json::json;
use std::path::{Path, PathBuf};
use urdfcal::data::{write_poses, write_sweeps};
use urdfcal::params::Registry;
use urdfcal::sim::twin::TwinTruth;
use urdfcal::sim::{self, Scenario, ScenarioKind, SimOptions, Simulation};

/// Options shared by `simulate`, `demo` and `study`.
#[derive(clap::Args, Debug, Clone)]
pub struct SimArgs {
    /// Which truth to simulate.
    #[arg(long, default_value = "paper-table3", value_parser = choices(&ScenarioKind::ALL, ScenarioKind::as_str, ScenarioKind::description))]
    pub scenario: ScenarioKind,
    /// Identification poses.
    #[arg(long, default_value_t = 150)]
    pub n_identify: usize,
    /// Validation poses.
    #[arg(long, default_value_t = 150)]
    pub n_validate: usize,
    /// Pose measurement noise σ per axis, millimetres.
    #[arg(long, default_value_t = 1.0)]
    pub noise_mm: f64,
    /// Tracker noise σ on sweep points, millimetres.
    #[arg(long, default_value_t = 0.02)]
    pub tracker_noise_mm: f64,
    /// Extra noise σ on sweep points for joint compliance, millimetres.
    #[arg(long, default_value_t = 0.0)]
    pub flex_noise_mm: f64,
    /// Random scenario: σ of origin translations and the tool point, millimetres.
    #[arg(long, default_value_t = 2.0)]
    pub sigma_pos_mm: f64,
    /// Random scenario: σ of orientation errors, milliradians.
    #[arg(long, default_value_t = 5.0)]
    pub sigma_rot_mrad: f64,
    /// Seed of every random stream.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[command(flatten)]
    pub twin: TwinArgs,
}

impl SimArgs {
    /// The simulation options, checked (before anything is written: `demo` and
    /// `simulate` call this before creating their folder).
    pub fn options(&self) -> CliResult<SimOptions> {
        for (name, n) in [
            ("--n-identify", self.n_identify),
            ("--n-validate", self.n_validate),
        ] {
            if n == 0 {
                return Err(CliError::with_hint(
                    format!("{name} must be at least 1, got 0"),
                    format!("give {name} a positive number of poses (default 150)"),
                ));
            }
        }
        for (name, v) in [
            ("--noise-mm", self.noise_mm),
            ("--tracker-noise-mm", self.tracker_noise_mm),
            ("--flex-noise-mm", self.flex_noise_mm),
            ("--sigma-pos-mm", self.sigma_pos_mm),
        ] {
            crate::checks::sigma_mm(name, v)?;
        }
        crate::checks::sigma_mrad("--sigma-rot-mrad", self.sigma_rot_mrad)?;
        Ok(SimOptions {
            n_identify: self.n_identify,
            n_validate: self.n_validate,
            noise_m: self.noise_mm * 1e-3,
            tracker_noise_m: self.tracker_noise_mm * 1e-3,
            flex_noise_m: self.flex_noise_mm * 1e-3,
            seed: self.seed,
            ..SimOptions::default()
        })
    }

    pub fn scenario(&self) -> Scenario {
        match self.scenario {
            ScenarioKind::PaperTable3 => Scenario::PaperTable3,
            ScenarioKind::PaperTable1 => Scenario::PaperTable1,
            ScenarioKind::PaperExperiment => Scenario::PaperExperiment,
            ScenarioKind::Random => Scenario::Random {
                sigma_pos_m: self.sigma_pos_mm * 1e-3,
                sigma_rot_rad: self.sigma_rot_mrad * 1e-3,
            },
        }
    }

    /// Builds the robot and simulates it.
    pub fn run(&self, robot: &RobotArgs, tool: &ToolArgs) -> CliResult<Simulation> {
        Ok(self.run_full(robot, tool)?.0)
    }

    /// The true robot of the scenario, in the tracker frame (before any measurement).
    pub fn robot(&self, robot: &RobotArgs, tool: &ToolArgs, seed: u64) -> CliResult<sim::SimRobot> {
        let twin = self.scenario == ScenarioKind::PaperExperiment;
        if !twin {
            if let Some(flag) = self.twin.any_twin_option() {
                return Err(CliError::with_hint(
                    format!("{flag} applies to --scenario paper-experiment only"),
                    "drop it, or simulate the twin with --scenario paper-experiment",
                ));
            }
        }
        let r = match self.scenario() {
            Scenario::PaperTable3 | Scenario::PaperTable1 | Scenario::PaperExperiment => {
                if robot.urdf.is_some() || robot.tip.is_some() || tool.is_given() {
                    return Err(CliError::with_hint(
                        "the paper scenarios use the embedded Baxter's left arm (base -> left_wrist, the paper's tool point)",
                        "use --scenario random to simulate another robot or chain",
                    ));
                }
                if twin {
                    sim::twin::paper_experiment_robot(&urdfcal::urdf::Urdf::baxter())
                } else {
                    sim::paper_robot(
                        &urdfcal::urdf::Urdf::baxter(),
                        self.scenario == ScenarioKind::PaperTable1,
                    )
                }
            }
            Scenario::Random {
                sigma_pos_m,
                sigma_rot_rad,
            } => {
                let urdf = robot.load_urdf()?;
                let (base, tip) = robot.chain_ends(&urdf)?;
                sim::random_robot(
                    &urdf,
                    &base,
                    &tip,
                    tool.single()?,
                    sigma_pos_m,
                    sigma_rot_rad,
                    seed,
                )
            }
        }?;
        let (xyz, rpy) = self.twin.tracker_frame(twin);
        Ok(sim::twin::with_tracker_frame(r, &xyz, &rpy))
    }

    /// Builds the robot and simulates it; for the twin also what it adds to the truth.
    pub fn run_full(
        &self,
        robot: &RobotArgs,
        tool: &ToolArgs,
    ) -> CliResult<(Simulation, Option<TwinTruth>)> {
        let opts = self.options()?;
        let r = self.robot(robot, tool, self.seed)?;
        if self.scenario == ScenarioKind::PaperExperiment {
            let twin = self.twin.twin_options()?;
            let (s, t) = sim::twin::simulate_twin(r, &urdfcal::urdf::Urdf::baxter(), &opts, &twin)?;
            return Ok((s, Some(t)));
        }
        Ok((sim::simulate(r, &opts)?, None))
    }
}

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    tool: ToolArgs,
    #[command(flatten)]
    sim: SimArgs,
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    #[command(flatten)]
    multi: crate::targets::MultiArgs,
}

pub fn run(a: Args) -> CliResult {
    let (s, twin) = a.sim.run_full(&a.robot, &a.tool)?;
    let s = a.multi.apply(s, &a.sim)?;
    write_simulation(&a.out, &s, &a.sim, twin.as_ref())?;
    eprintln!(
        "wrote {}: nominal.urdf actual.urdf truth.json identify.csv ({} poses) validate.csv ({} poses) sweeps.csv ({} sweeps)",
        a.out.display(),
        s.identify.len(),
        s.validate.len(),
        s.sweeps.sweeps.len()
    );
    Ok(())
}

/// Writes every file of a simulation into `dir`.
pub fn write_simulation(
    dir: &Path,
    s: &Simulation,
    args: &SimArgs,
    twin: Option<&TwinTruth>,
) -> CliResult {
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::input(format!("{}: cannot create: {e}", dir.display())))?;
    let w = |name: &str, bytes: &[u8]| -> CliResult {
        urdfcal::urdf::write::write_atomic(&dir.join(name), bytes).map_err(|e| {
            CliError::input(format!("{}: cannot write: {e}", dir.join(name).display()))
        })
    };
    w("nominal.urdf", s.robot.nominal.source().as_bytes())?;
    w("actual.urdf", s.robot.actual_text.as_bytes())?;
    let mut buf = Vec::new();
    write_poses(&mut buf, &s.identify).map_err(anyhow::Error::from)?;
    w("identify.csv", &buf)?;
    buf.clear();
    write_poses(&mut buf, &s.validate).map_err(anyhow::Error::from)?;
    w("validate.csv", &buf)?;
    buf.clear();
    write_sweeps(&mut buf, &s.sweeps).map_err(anyhow::Error::from)?;
    w("sweeps.csv", &buf)?;
    w(
        "truth.json",
        serde_json::to_string_pretty(&truth_json(s, args, twin))
            .expect("json")
            .as_bytes(),
    )?;
    Ok(())
}

/// Every true parameter, the tool point, and the true origins in `apply` format.
pub fn truth_json(s: &Simulation, args: &SimArgs, twin: Option<&TwinTruth>) -> serde_json::Value {
    let chain = &s.robot.chain;
    let reg = Registry::new(chain);
    let t = &s.robot.true_params;
    let params: serde_json::Map<String, serde_json::Value> = reg
        .params
        .iter()
        .zip(t.iter())
        .map(|(p, v)| (p.name.clone(), json!(v)))
        .collect();
    let origins: serde_json::Map<String, serde_json::Value> = chain
        .origins(t.as_slice())
        .into_iter()
        .map(|(j, o)| (j, json!({"xyz": o.xyz.as_slice(), "rpy": o.rpy.as_slice()})))
        .collect();
    let (xyz, rpy) = args
        .twin
        .tracker_frame(args.scenario == ScenarioKind::PaperExperiment);
    let mut out = json!({
        "scenario": args.scenario.as_str(),
        "seed": args.seed,
        "noise_m": if twin.is_some() { serde_json::Value::Null } else { json!(args.noise_mm * 1e-3) },
        "tracker_frame": {"xyz": xyz.as_slice(), "rpy": rpy.as_slice()},
        "base": chain.base_link(),
        "tip": chain.tip_link(),
        "tool": t.tool().as_slice(),
        "parameters": params,
        "origins": origins,
    });
    if let Some(t) = twin {
        out["twin"] = twin_json(t);
    }
    out
}

/// The twin's effects and magnitudes, and the true compliances (SI units).
fn twin_json(t: &TwinTruth) -> serde_json::Value {
    let o = &t.options;
    let per_joint = |v: &[f64]| -> serde_json::Map<String, serde_json::Value> {
        t.joints
            .iter()
            .zip(v)
            .map(|(j, x)| (j.clone(), json!(x)))
            .collect()
    };
    let stiffness: Vec<Option<f64>> = t
        .compliance
        .iter()
        .map(|&c| (c > 0.0).then(|| 1.0 / c))
        .collect();
    json!({
        "effects": o.effects.iter().map(|e| e.as_str()).collect::<Vec<_>>(),
        "compliance_rad_per_nm": per_joint(&t.compliance),
        "stiffness_nm_per_rad": t.joints.iter().zip(&stiffness).map(|(j, k)| (j.clone(), json!(k))).collect::<serde_json::Map<_, _>>(),
        "max_deflection_rad": per_joint(&t.max_deflection_rad),
        "backlash_rad": per_joint(&o.backlash_rad),
        "jitter_sigma_rad": per_joint(&o.jitter_rad),
        "encoder_step_rad": o.encoder_step_rad,
        "joint_noise_variance_rad2": per_joint(&o.joint_noise_variance()),
        "tracker_sigma0_m": o.tracker_sigma0_m,
        "tracker_sigma_per_m": o.tracker_sigma1,
        "tracker_position_m": o.tracker_position_m,
        "gravity_m_s2": o.gravity,
        "options": o,
    })
}
