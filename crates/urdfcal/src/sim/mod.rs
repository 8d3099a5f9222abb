//! Simulated robots and measurements.
//!
//! A [`Simulation`] is a nominal model (what the user's URDF says), a true parameter
//! vector (the robot as built), and measurements of the true robot:
//!
//! * identification and validation poses, joint vectors drawn uniformly within the
//!   URDF joint limits (continuous joints in [−π, π]), with the tool point measured as
//!   `p_true(q) + v`, `v ~ N(0, σ² I)`;
//! * sweeps for the screw-axis method: every other joint at zero (clamped into its
//!   limits), the swept joint in 1° steps over 60 points centred as near zero as the
//!   limits allow, a reflector 100 mm off the axis on the joint's child link, measured
//!   with tracker noise `N(0, σ_t² I)` plus "flex" noise `N(0, σ_f² I)` standing for
//!   joint compliance.
//!
//! Every random stream is a `ChaCha8Rng` seeded with the simulation seed, one stream
//! per purpose (identification, validation, sweeps, perturbation), so a seed reproduces
//! every number.

pub mod paper;
mod sample;
pub mod targets;
pub mod twin;

pub use sample::{joint_ranges, sample_poses, sample_poses_within, sample_sweeps, uniform_joints};

use crate::data::{PoseSet, SweepSet};
use crate::model::Chain;
use crate::model::Params;
use crate::urdf::write::{patch, OriginEdit};
use crate::urdf::{Origin, Urdf, UrdfError};
use nalgebra::{Rotation3, Vector3};

/// Which truth to simulate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scenario {
    /// The paper's Table 3 on Baxter's left arm: nominal and actual position
    /// parameters as printed, orientations from the URDF.
    PaperTable3,
    /// Table 3 plus the paper's Table 1 orientations (its rpy, as printed) in the truth.
    PaperTable1,
    /// The digital twin of the paper's laser-tracker experiment ([`twin`]): Table 5's
    /// corrected positions and Table 1's orientations, with the twin's effects.
    PaperExperiment,
    /// Gaussian perturbations of every origin translation (σ metres), orientation error
    /// (σ radians) and the tool point (σ metres) of the chosen chain.
    Random {
        /// σ of each component of every origin translation and of the tool point (m).
        sigma_pos_m: f64,
        /// σ of each component of every orientation error `dφ` (rad).
        sigma_rot_rad: f64,
    },
}

impl Scenario {
    /// The kind of truth, without its parameters.
    pub fn kind(&self) -> ScenarioKind {
        match self {
            Scenario::PaperTable3 => ScenarioKind::PaperTable3,
            Scenario::PaperTable1 => ScenarioKind::PaperTable1,
            Scenario::PaperExperiment => ScenarioKind::PaperExperiment,
            Scenario::Random { .. } => ScenarioKind::Random,
        }
    }
}

/// The kinds of [`Scenario`], as the command line names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ScenarioKind {
    /// [`Scenario::PaperTable3`].
    PaperTable3,
    /// [`Scenario::PaperTable1`].
    PaperTable1,
    /// [`Scenario::PaperExperiment`].
    PaperExperiment,
    /// [`Scenario::Random`].
    Random,
}

impl ScenarioKind {
    /// Every kind.
    pub const ALL: [ScenarioKind; 4] = [
        ScenarioKind::PaperTable3,
        ScenarioKind::PaperTable1,
        ScenarioKind::PaperExperiment,
        ScenarioKind::Random,
    ];

    /// The command-line spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            ScenarioKind::PaperTable3 => "paper-table3",
            ScenarioKind::PaperTable1 => "paper-table1",
            ScenarioKind::PaperExperiment => "paper-experiment",
            ScenarioKind::Random => "random",
        }
    }

    /// One line on the truth.
    pub fn description(self) -> &'static str {
        match self {
            ScenarioKind::PaperTable3 => {
                "The paper's Table 3 on Baxter's left arm (base -> left_wrist, tool point row 8)"
            }
            ScenarioKind::PaperTable1 => {
                "Table 3 plus the paper's Table 1 orientations in the truth"
            }
            ScenarioKind::PaperExperiment => {
                "The twin of the paper's experiment: Table 5 + Table 1 truth, compliance, backlash, quantisation, jitter, tracker noise (--effects)"
            }
            ScenarioKind::Random => {
                "Random perturbations of the chosen chain (--sigma-pos-mm, --sigma-rot-mrad)"
            }
        }
    }

    /// Whether the scenario is one of the paper's (the embedded Baxter's left arm).
    pub fn is_paper(self) -> bool {
        self != ScenarioKind::Random
    }
}

impl std::str::FromStr for ScenarioKind {
    type Err = crate::names::ParseNameError;
    /// The command-line spelling, case-insensitive.
    fn from_str(s: &str) -> Result<ScenarioKind, Self::Err> {
        crate::names::parse_name(s, "scenario", &ScenarioKind::ALL, ScenarioKind::as_str)
    }
}

impl std::fmt::Display for ScenarioKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Options of [`simulate`]. Defaults are the paper's study.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOptions {
    /// Identification poses (default 150).
    pub n_identify: usize,
    /// Validation poses (default 150).
    pub n_validate: usize,
    /// Pose measurement noise σ per axis, metres (default 1 mm).
    pub noise_m: f64,
    /// Tracker noise σ on sweep points, metres (default 0.02 mm).
    pub tracker_noise_m: f64,
    /// Extra noise σ on sweep points standing for joint compliance (default 0).
    pub flex_noise_m: f64,
    /// Sweep points per joint (default 60).
    pub sweep_points: usize,
    /// Joint angle step between consecutive sweep points, radians (default 1°).
    pub sweep_step_rad: f64,
    /// Reflector distance from the swept joint's axis, metres (default 0.1).
    pub reflector_radius_m: f64,
    /// Seed of every random stream (default 0).
    pub seed: u64,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            n_identify: 150,
            n_validate: 150,
            noise_m: 1e-3,
            tracker_noise_m: 2e-5,
            flex_noise_m: 0.0,
            sweep_points: 60,
            sweep_step_rad: 1f64.to_radians(),
            reflector_radius_m: 0.1,
            seed: 0,
        }
    }
}

/// The robot of a simulation: nominal URDF and chain, and the truth.
#[derive(Debug, Clone)]
pub struct SimRobot {
    /// The nominal URDF (what calibration starts from).
    pub nominal: Urdf,
    /// The true robot written as a URDF (the nominal file with corrected origins).
    pub actual_text: String,
    /// The calibrated chain, extracted from the nominal URDF.
    pub chain: Chain,
    /// Full parameter vector of the nominal model (with the nominal tool point).
    pub nominal_params: Params,
    /// Full parameter vector of the true robot.
    pub true_params: Params,
}

/// A complete simulated data set.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The nominal model and the truth the measurements come from.
    pub robot: SimRobot,
    /// Identification poses: the tool point measured with noise σ =
    /// [`SimOptions::noise_m`].
    pub identify: PoseSet,
    /// Validation poses, drawn independently of the identification poses.
    pub validate: PoseSet,
    /// Sweeps of the revolute joints for the screw-axis method.
    pub sweeps: SweepSet,
}

/// Errors of the simulator.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// Patching origins into the URDF text, or parsing the result, failed.
    #[error(transparent)]
    Urdf(#[from] UrdfError),
    /// The chain cannot be extracted from the URDF.
    #[error(transparent)]
    Chain(#[from] crate::model::ChainError),
    /// The URDF or the options do not fit the simulation (a missing joint, a fixed joint
    /// that differs from the nominal model, a joint range shorter than the sweep).
    #[error("{0}")]
    Invalid(String),
}

fn mm(v: [f64; 3]) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2]) * 1e-3
}

/// The paper's set-up on `baxter` (normally [`Urdf::baxter`]): nominal and actual
/// URDFs from Table 3 (and Table 1 orientations in the truth when `with_table1`).
pub fn paper_robot(baxter: &Urdf, with_table1: bool) -> Result<SimRobot, SimError> {
    let mount = baxter
        .joint(paper::MOUNT_JOINT)
        .ok_or_else(|| SimError::Invalid(format!("no joint '{}'", paper::MOUNT_JOINT)))?;
    let mount_iso = mount.origin.isometry();
    let edits = |table: &[[f64; 3]; 8],
                 rpy_rows: Option<&[[f64; 3]; 7]>|
     -> Result<Vec<OriginEdit>, SimError> {
        let mut out = Vec::new();
        for (row, name) in paper::JOINTS.iter().enumerate() {
            let j = baxter
                .joint(name)
                .ok_or_else(|| SimError::Invalid(format!("no joint '{name}'")))?;
            let p = mm(table[row]);
            let mut origin = j.origin;
            origin.xyz = if row == 0 {
                mount_iso.rotation.inverse() * (p - mount_iso.translation.vector)
            } else {
                p
            };
            if let Some(rows) = rpy_rows {
                let r = Vector3::new(rows[row][0], rows[row][1], rows[row][2]);
                let rot = crate::urdf::rpy::rotation_from_rpy(&r);
                origin.rpy = if row == 0 {
                    let local = mount_iso.rotation.to_rotation_matrix().inverse() * rot;
                    crate::urdf::rpy::rpy_nearest(&local, &j.origin.rpy)
                } else {
                    r
                };
            }
            out.push(OriginEdit {
                joint: name.to_string(),
                origin,
            });
        }
        Ok(out)
    };
    let nominal_text = patch(baxter, &edits(&paper::TABLE3_NOMINAL_MM, None)?)?;
    let actual_text = patch(
        baxter,
        &edits(
            &paper::TABLE3_ACTUAL_MM,
            with_table1.then_some(&paper::TABLE1_RPY),
        )?,
    )?;
    let nominal = Urdf::parse(&nominal_text, "nominal.urdf")?;
    let actual = Urdf::parse(&actual_text, "actual.urdf")?;
    let chain = Chain::new(&nominal, "base", paper::TIP)?;
    let nominal_params = chain.nominal_params(paper::tool_m());
    let true_params = params_from_urdf(&nominal, &chain, &actual, mm(paper::TABLE3_ACTUAL_MM[7]))?;
    Ok(SimRobot {
        nominal,
        actual_text,
        chain,
        nominal_params,
        true_params,
    })
}

/// A random truth around `nominal`'s chain `base -> tip` with tool point `tool`.
pub fn random_robot(
    nominal: &Urdf,
    base: &str,
    tip: &str,
    tool: Vector3<f64>,
    sigma_pos_m: f64,
    sigma_rot_rad: f64,
    seed: u64,
) -> Result<SimRobot, SimError> {
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    let chain = Chain::new(nominal, base, tip)?;
    let nominal_params = chain.nominal_params(tool);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(4);
    let mut truth = nominal_params.clone();
    let mut gauss = |s: f64| -> f64 {
        let z: f64 = StandardNormal.sample(&mut rng);
        s * z
    };
    let mut gauss3 = |s: f64| Vector3::new(gauss(s), gauss(s), gauss(s));
    for j in 0..chain.dof() {
        let t = truth.origin(j) + gauss3(sigma_pos_m);
        truth.set_origin(j, &t);
        let d = truth.dphi(j) + gauss3(sigma_rot_rad);
        truth.set_dphi(j, &d);
    }
    let tool = truth.tool() + gauss3(sigma_pos_m);
    truth.set_tool(&tool);
    let edits: Vec<OriginEdit> = chain
        .origins(truth.as_slice())
        .into_iter()
        .map(|(joint, origin)| OriginEdit { joint, origin })
        .collect();
    let actual_text = patch(nominal, &edits)?;
    Ok(SimRobot {
        nominal: nominal.clone(),
        actual_text,
        chain,
        nominal_params,
        true_params: truth,
    })
}

/// The full parameter vector on `chain` (built from a nominal URDF) that describes
/// `actual`, a URDF of the same robot with other joint origins: `t_j` = the actual
/// xyz, `dφ_j = Log(R(rpy_nominal)ᵀ · R(rpy_actual))`, offsets and base zero.
/// Fixed joints on the chain must be identical in both files.
pub fn params_from_urdf(
    nominal: &Urdf,
    chain: &Chain,
    actual: &Urdf,
    tool: Vector3<f64>,
) -> Result<Params, SimError> {
    let mut p = chain.nominal_params(tool);
    for (j, cj) in chain.joints.iter().enumerate() {
        let aj = actual.joint(&cj.name).ok_or_else(|| {
            SimError::Invalid(format!("{}: no joint '{}'", actual.file_name, cj.name))
        })?;
        let o: &Origin = &aj.origin;
        p.set_origin(j, &o.xyz);
        let rn = crate::urdf::rpy::rotation_from_rpy(&cj.origin.rpy);
        let ra = crate::urdf::rpy::rotation_from_rpy(&o.rpy);
        let d: Rotation3<f64> = rn.inverse() * ra;
        p.set_dphi(j, &d.scaled_axis());
    }
    for name in &chain.fixed_joints {
        let a = actual.joint(name).map(|j| j.origin);
        let n = nominal.joint(name).map(|j| j.origin);
        if a.is_none() || n.is_none() || a != n {
            return Err(SimError::Invalid(format!(
                "{}: fixed joint '{name}' differs from the nominal model",
                actual.file_name
            )));
        }
    }
    Ok(p)
}

/// Simulates measurements of `robot` with `opts`.
pub fn simulate(robot: SimRobot, opts: &SimOptions) -> Result<Simulation, SimError> {
    let truth = robot.chain.kinematics(robot.true_params.as_slice());
    let identify = sample_poses(
        &robot.chain,
        &truth,
        opts.n_identify,
        opts.noise_m,
        opts.seed,
        1,
        "identify.csv",
    );
    let validate = sample_poses(
        &robot.chain,
        &truth,
        opts.n_validate,
        opts.noise_m,
        opts.seed,
        2,
        "validate.csv",
    );
    let sweeps = sample_sweeps(&robot.chain, &truth, opts)?;
    Ok(Simulation {
        robot,
        identify,
        validate,
        sweeps,
    })
}
