//! The digital twin of the paper's laser-tracker experiment (its §3.3, Tables 5 and 6).
//!
//! **Robot.** Baxter's left arm, `base -> left_wrist`, the reflector at the paper's tool
//! point P8. The nominal model is the embedded URDF as it is (the paper's Table 5
//! "nominal" columns are that URDF, rounded) with P8 = (0, 0, 158.6) mm. The true
//! geometry ([`paper_experiment_robot`]) has the positions of Table 5's "corrected"
//! columns ([`TABLE5_CORRECTED_MM`]; the entries marked × keep the URDF's value) and
//! the orientations of Table 1 (its rpy as printed, [`super::paper::TABLE1_RPY`]).
//!
//! **Effects** ([`Effect`], each switched on or off by [`TwinOptions::effects`]). For
//! every configuration, in the order the robot visits them (the sweeps, then the
//! identification poses, then the validation poses; the arm starts at rest at zero
//! having approached it from below), the motor-side joint vector `q_m` (the commanded
//! pose) becomes:
//!
//! ```text
//! recorded  q_rec = Δ · round(q_m / Δ)                                   (quantisation)
//! link side q_i   = q_m,i − c_i g_i(q_m) − ½ b_i s_i + ε_i                (compliance, backlash, jitter)
//! measured  z     = T_tracker_from_base · p_true(q) + v,  v ~ N(0, σ(L)² I) (tracker noise)
//! ```
//!
//! * compliance: `g(q_m)` the gravity torques ([`crate::model::gravity`]) of the true
//!   geometry at the motor position (which is the encoder reading when quantisation is
//!   off, so that then `q = q_rec − c ∘ g(q_rec)` exactly), `c_i` in rad/(N·m);
//! * backlash: `s_i = +1` when joint `i` last moved in the positive direction, `−1`
//!   when it last moved negatively (a joint that does not move keeps its sign): the
//!   link lags the motor by half the play `b_i`, so the same pose approached from the
//!   other side stands `b_i` away, and the pose order matters;
//! * jitter: `ε_i ~ N(0, σ_j,i²)`, independent per configuration;
//! * quantisation: `Δ` = [`ENCODER_STEP_RAD`] (Baxter's 14-bit joint encoders,
//!   2π/16384), the data hold the quantised reading;
//! * tracker noise: per axis `σ(L) = σ₀ + σ₁ L`, `L` the distance of the point from the
//!   tracker instrument ([`TwinOptions::tracker_position_m`], base frame), the poses'
//!   `sigma` column holds it;
//! * the tracker frame ([`with_tracker_frame`], not an effect: for every scenario) is
//!   the true base parameters, recoverable by the `base` group.
//!
//! The random streams are one per purpose (poses as in [`super::simulate`], sweep noise,
//! jitter, tracker noise on poses), so switching one effect off leaves the numbers of
//! the others unchanged.

use super::sample::{
    empty_poses, empty_sweep, joint_ranges, push_point, sweep_set, sweep_starts, uniform_joints,
};
use super::{paper, SimError, SimOptions, SimRobot, Simulation};
use crate::data::{PoseSet, SweepSet};
use crate::model::{Chain, MassModel};
use crate::urdf::write::{patch, OriginEdit};
use crate::urdf::Urdf;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// Baxter's joint encoder resolution as the paper states it (rad): 2π/16384.
pub const ENCODER_STEP_RAD: f64 = 3.834e-4;

/// The twin's nominal tool point P8 (Table 5, nominal), millimetres in `left_wrist`.
pub const TABLE5_NOMINAL_TOOL_MM: [f64; 3] = [0.0, 0.0, 158.6];

/// Table 5, "corrected" (after the paper's axis + KF), millimetres, rows 1..8 as in
/// [`paper::TABLE3_NOMINAL_MM`]; `None` = × (not identified: the URDF's value stays).
pub const TABLE5_CORRECTED_MM: [[Option<f64>; 3]; 8] = [
    [Some(62.79), Some(260.73), None],
    [Some(73.11), None, Some(265.52)],
    [None, Some(2.21), Some(1.31)],
    [Some(68.31), None, Some(261.24)],
    [None, Some(0.32), Some(-2.82)],
    [Some(10.07), None, Some(271.04)],
    [None, Some(0.59), Some(2.43)],
    [Some(4.77), Some(2.39), Some(157.73)],
];

/// One row of the paper's Table 6 (experiment, validation poses, mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table6Row {
    /// The paper's label.
    pub label: &'static str,
    /// Mean error, mm.
    pub mean_mm: f64,
    /// Max error, mm.
    pub max_mm: f64,
    /// Standard deviation, mm.
    pub std_mm: f64,
}

/// The paper's Table 6, as printed.
pub const TABLE6: [Table6Row; 5] = [
    Table6Row {
        label: "nominal model",
        mean_mm: 14.2141,
        max_mm: 27.7420,
        std_mm: 5.3895,
    },
    Table6Row {
        label: "axis + KF",
        mean_mm: 6.2560,
        max_mm: 13.6045,
        std_mm: 3.2208,
    },
    Table6Row {
        label: "least squares",
        mean_mm: 13.4335,
        max_mm: 25.3783,
        std_mm: 4.9640,
    },
    Table6Row {
        label: "EKF",
        mean_mm: 16.1058,
        max_mm: 60.1835,
        std_mm: 10.7767,
    },
    Table6Row {
        label: "axis method",
        mean_mm: 18.4623,
        max_mm: 34.9796,
        std_mm: 6.2058,
    },
];

/// One non-geometric effect of the twin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Effect {
    /// Joint compliance under gravity (SEA springs).
    Compliance,
    /// Gear backlash: a deflection by the direction a joint last moved.
    Backlash,
    /// Encoder quantisation of the recorded joint angles.
    Quantisation,
    /// Joint jitter: independent joint-side noise per configuration.
    Jitter,
    /// Laser-tracker noise `σ₀ + σ₁ L` on every measured point.
    TrackerNoise,
}

impl Effect {
    /// Every effect.
    pub const ALL: [Effect; 5] = [
        Effect::Compliance,
        Effect::Backlash,
        Effect::Quantisation,
        Effect::Jitter,
        Effect::TrackerNoise,
    ];

    /// The command-line spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Effect::Compliance => "compliance",
            Effect::Backlash => "backlash",
            Effect::Quantisation => "quantisation",
            Effect::Jitter => "jitter",
            Effect::TrackerNoise => "tracker-noise",
        }
    }

    /// One line on the effect.
    pub fn description(self) -> &'static str {
        match self {
            Effect::Compliance => "joint sag c_i g_i(q) under gravity",
            Effect::Backlash => "half the gear play, by the direction a joint last moved",
            Effect::Quantisation => "recorded angles on the encoder's 3.834e-4 rad grid",
            Effect::Jitter => "independent joint-side noise per configuration",
            Effect::TrackerNoise => "tracker noise (10 + 5 L) µm per axis",
        }
    }
}

impl std::str::FromStr for Effect {
    type Err = crate::names::ParseNameError;
    /// The command-line spelling, case-insensitive (`quantization` too).
    fn from_str(s: &str) -> Result<Effect, Self::Err> {
        if s.trim().eq_ignore_ascii_case("quantization") {
            return Ok(Effect::Quantisation);
        }
        crate::names::parse_name(s, "effect", &Effect::ALL, Effect::as_str)
    }
}

impl std::fmt::Display for Effect {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The magnitudes of the twin's effects, and which are on. Per-joint arrays are in
/// the order of [`paper::JOINTS`] (s0, s1, e0, e1, w0, w1, w2). The defaults are the
/// tuned values of the README's "digital twin" section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TwinOptions {
    /// The effects switched on (the others are off).
    pub effects: Vec<Effect>,
    /// Joint compliance `c_i`, rad/(N·m) (the inverse of the spring stiffness).
    pub compliance: [f64; 7],
    /// Gear play `b_i` (rad): the link stands `b_i / 2` behind the motor.
    pub backlash_rad: [f64; 7],
    /// Jitter σ per joint (rad).
    pub jitter_rad: [f64; 7],
    /// Encoder step Δ (rad).
    pub encoder_step_rad: f64,
    /// Tracker noise σ₀ (m, per axis).
    pub tracker_sigma0_m: f64,
    /// Tracker noise σ₁ (m per metre of distance, per axis).
    pub tracker_sigma1: f64,
    /// Where the tracker instrument stands, in the robot's base frame (m).
    pub tracker_position_m: [f64; 3],
    /// Gravity in the base frame (m/s²).
    pub gravity: [f64; 3],
}

/// The twin's default tracker frame in the base frame, `[x, y, z, roll, pitch, yaw]`
/// (m, rad): the paper located the tracker's frame on the base's threaded holes; this
/// is the residual of such a registration (see the README).
pub const DEFAULT_TRACKER_FRAME: [f64; 6] = [1.0e-3, -0.8e-3, 0.5e-3, 0.5e-3, -0.4e-3, 0.8e-3];

/// Default joint stiffness (N·m/rad) of the twin, s0 … w2: see the README.
pub const DEFAULT_STIFFNESS_NM_PER_RAD: [f64; 7] =
    [5000.0, 3800.0, 5000.0, 2900.0, 1300.0, 1300.0, 1300.0];

/// Default gear play (rad) of the twin, s0 … w2: see the README.
pub const DEFAULT_BACKLASH_RAD: [f64; 7] = [1.0e-3, 1.0e-3, 1.0e-3, 1.0e-3, 1.5e-3, 1.5e-3, 1.5e-3];

/// Default jitter σ (rad) of the twin, s0 … w2: see the README.
pub const DEFAULT_JITTER_RAD: [f64; 7] = [3.0e-4; 7];

impl Default for TwinOptions {
    fn default() -> Self {
        TwinOptions {
            effects: Effect::ALL.to_vec(),
            compliance: DEFAULT_STIFFNESS_NM_PER_RAD.map(|k| 1.0 / k),
            backlash_rad: DEFAULT_BACKLASH_RAD,
            jitter_rad: DEFAULT_JITTER_RAD,
            encoder_step_rad: ENCODER_STEP_RAD,
            tracker_sigma0_m: 10e-6,
            tracker_sigma1: 5e-6,
            tracker_position_m: [1.6, 1.2, 0.0],
            gravity: [0.0, 0.0, -9.81],
        }
    }
}

impl TwinOptions {
    /// Whether `e` is switched on.
    pub fn has(&self, e: Effect) -> bool {
        self.effects.contains(&e)
    }

    /// The options with no effect at all (the geometric truth, measured exactly).
    pub fn none() -> TwinOptions {
        TwinOptions {
            effects: vec![],
            ..TwinOptions::default()
        }
    }

    /// The joint-side noise variance per joint (rad²) of the effects that are on and
    /// that a model of the geometry and the compliance cannot predict: `Δ²/12`
    /// (quantisation, uniform), `σ_j²` (jitter) and `b²/4` (backlash taken as noise of
    /// random sign).
    pub fn joint_noise_variance(&self) -> [f64; 7] {
        let mut v = [0.0; 7];
        for (i, vi) in v.iter_mut().enumerate() {
            if self.has(Effect::Quantisation) {
                *vi += self.encoder_step_rad.powi(2) / 12.0;
            }
            if self.has(Effect::Jitter) {
                *vi += self.jitter_rad[i].powi(2);
            }
            if self.has(Effect::Backlash) {
                *vi += 0.25 * self.backlash_rad[i].powi(2);
            }
        }
        v
    }

    /// The tracker's σ per axis (m) at a point `p` of the base frame.
    pub fn tracker_sigma(&self, p_base: &Vector3<f64>) -> f64 {
        let t = Vector3::from(self.tracker_position_m);
        self.tracker_sigma0_m + self.tracker_sigma1 * (p_base - t).norm()
    }
}

/// What the twin adds to the truth of a [`Simulation`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TwinTruth {
    /// The options it was simulated with.
    pub options: TwinOptions,
    /// The joints, in chain order.
    pub joints: Vec<String>,
    /// The compliance in effect per joint (rad/(N·m); 0 when compliance is off).
    pub compliance: Vec<f64>,
    /// The largest |c_i g_i| over the poses, per joint (rad).
    pub max_deflection_rad: Vec<f64>,
}

fn mm(v: [f64; 3]) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2]) * 1e-3
}

/// The twin's robot on `baxter` (normally [`Urdf::baxter`]): the URDF itself as the
/// nominal model (tool [`TABLE5_NOMINAL_TOOL_MM`]), Table 5's corrected positions and
/// Table 1's orientations as the truth (module docs).
pub fn paper_experiment_robot(baxter: &Urdf) -> Result<SimRobot, SimError> {
    let missing = |n: &str| SimError::Invalid(format!("no joint '{n}'"));
    let mount = baxter
        .joint(paper::MOUNT_JOINT)
        .ok_or_else(|| missing(paper::MOUNT_JOINT))?;
    let mount_iso = mount.origin.isometry();
    let mount_rot = mount_iso.rotation.to_rotation_matrix();
    let mut edits = Vec::new();
    for (row, name) in paper::JOINTS.iter().enumerate() {
        let j = baxter.joint(name).ok_or_else(|| missing(name))?;
        let mut origin = j.origin;
        // Row 1 is in the torso frame (the mount composed with the s0 origin).
        let nominal_row = if row == 0 {
            mount_iso.translation.vector + mount_iso.rotation * j.origin.xyz
        } else {
            j.origin.xyz
        };
        let mut p = nominal_row;
        for k in 0..3 {
            if let Some(v) = TABLE5_CORRECTED_MM[row][k] {
                p[k] = v * 1e-3;
            }
        }
        origin.xyz = if row == 0 {
            mount_iso.rotation.inverse() * (p - mount_iso.translation.vector)
        } else {
            p
        };
        let r = Vector3::from(paper::TABLE1_RPY[row]);
        let rot = crate::urdf::rpy::rotation_from_rpy(&r);
        origin.rpy = if row == 0 {
            crate::urdf::rpy::rpy_nearest(&(mount_rot.inverse() * rot), &j.origin.rpy)
        } else {
            r
        };
        edits.push(OriginEdit {
            joint: name.to_string(),
            origin,
        });
    }
    let actual_text = patch(baxter, &edits)?;
    let actual = Urdf::parse(&actual_text, "actual.urdf")?;
    let chain = Chain::new(baxter, "base", paper::TIP)?;
    let nominal_params = chain.nominal_params(mm(TABLE5_NOMINAL_TOOL_MM));
    let tool = TABLE5_CORRECTED_MM[7].map(|v| v.unwrap_or(0.0));
    let true_params = super::params_from_urdf(baxter, &chain, &actual, mm(tool))?;
    Ok(SimRobot {
        nominal: baxter.clone(),
        actual_text,
        chain,
        nominal_params,
        true_params,
    })
}

/// `robot` measured in a tracker frame at `xyz` (m) and `rpy` (rad, URDF convention)
/// in the robot's base frame: the true base parameters become
/// `world_from_base = (Trans(xyz) · R(rpy))⁻¹`, which the `base` group estimates.
pub fn with_tracker_frame(mut robot: SimRobot, xyz: &Vector3<f64>, rpy: &Vector3<f64>) -> SimRobot {
    let rot = UnitQuaternion::from_rotation_matrix(&crate::urdf::rpy::rotation_from_rpy(rpy));
    let base_from_tracker = Isometry3::from_parts(Translation3::from(*xyz), rot);
    let world_from_base = base_from_tracker.inverse();
    robot.true_params.set_base(
        &world_from_base.translation.vector,
        &world_from_base.rotation.scaled_axis(),
    );
    robot
}

fn rng(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(stream);
    r
}

fn gauss(r: &mut ChaCha8Rng) -> f64 {
    StandardNormal.sample(r)
}

/// The arm as it moves through its configurations: backlash state, jitter stream.
struct Arm<'a> {
    twin: &'a TwinOptions,
    torques: crate::model::GravityTorques<'a>,
    last: Vec<f64>,
    dir: Vec<f64>,
    jitter: ChaCha8Rng,
    g: Vec<f64>,
    max_deflection: Vec<f64>,
}

impl Arm<'_> {
    /// Moves to motor position `q_m`: the recorded and the link-side joint vectors.
    fn visit(&mut self, q_m: &[f64], rec: &mut Vec<f64>, link: &mut Vec<f64>) {
        let t = self.twin;
        rec.clear();
        link.clear();
        if t.has(Effect::Compliance) {
            self.torques.torques(q_m, &mut self.g);
        }
        for (i, &qm) in q_m.iter().enumerate() {
            if qm > self.last[i] {
                self.dir[i] = 1.0;
            } else if qm < self.last[i] {
                self.dir[i] = -1.0;
            }
            self.last[i] = qm;
            let mut q = qm;
            if t.has(Effect::Compliance) {
                let d = t.compliance[i] * self.g[i];
                self.max_deflection[i] = self.max_deflection[i].max(d.abs());
                q -= d;
            }
            if t.has(Effect::Backlash) {
                q -= 0.5 * t.backlash_rad[i] * self.dir[i];
            }
            // Drawn whatever the switch, so the stream does not depend on it.
            let e = gauss(&mut self.jitter);
            if t.has(Effect::Jitter) {
                q += t.jitter_rad[i] * e;
            }
            link.push(q);
            rec.push(if t.has(Effect::Quantisation) {
                t.encoder_step_rad * (qm / t.encoder_step_rad).round()
            } else {
                qm
            });
        }
    }
}

/// Simulates the twin: `robot` (from [`paper_experiment_robot`], perhaps moved by
/// [`with_tracker_frame`]) measured with the effects of `twin`; `urdf` carries the
/// masses (its inertials), `opts` the pose counts, the sweep shape and the seed
/// (`opts.noise_m` and `opts.flex_noise_m` are not used: the noise is the effects').
pub fn simulate_twin(
    robot: SimRobot,
    urdf: &Urdf,
    opts: &SimOptions,
    twin: &TwinOptions,
) -> Result<(Simulation, TwinTruth), SimError> {
    let chain = &robot.chain;
    let dof = chain.dof();
    if dof != 7 {
        return Err(SimError::Invalid(format!(
            "the twin needs Baxter's 7-joint left arm, the chain has {dof} joints"
        )));
    }
    let masses = MassModel::new(urdf, chain).map_err(|e| SimError::Invalid(e.to_string()))?;
    let gravity = Vector3::from(twin.gravity);
    let torques = masses
        .at(chain, robot.true_params.as_slice(), gravity, None)
        .map_err(|e| SimError::Invalid(e.to_string()))?;
    let truth = chain.kinematics(robot.true_params.as_slice());
    let base_from_world = robot.true_params.world_from_base().inverse();
    let mut arm = Arm {
        twin,
        torques,
        last: vec![0.0; dof],
        dir: vec![1.0; dof],
        jitter: rng(opts.seed, 10),
        g: vec![0.0; dof],
        max_deflection: vec![0.0; dof],
    };
    let (mut rec, mut link) = (Vec::with_capacity(dof), Vec::with_capacity(dof));
    let sweeps = twin_sweeps(chain, &truth, opts, twin, &mut arm, &base_from_world)?;
    let mut tracker = rng(opts.seed, 11);
    let ranges = joint_ranges(chain);
    let mut poses = |stream: u64, n: usize, file: &str| -> PoseSet {
        let mut draw = rng(opts.seed, stream);
        let mut set = empty_poses(
            chain,
            file,
            n,
            twin.has(Effect::TrackerNoise).then(Vec::new),
        );
        let mut q_m = Vec::with_capacity(dof);
        for _ in 0..n {
            uniform_joints(&ranges, &mut draw, &mut q_m);
            // The plain simulator draws its pose noise from this stream: drawn and
            // dropped, so that the twin visits the same poses as the other scenarios.
            for _ in 0..3 {
                let _ = gauss(&mut draw);
            }
            arm.visit(&q_m, &mut rec, &mut link);
            let p = truth.tool_position(&link);
            let s = twin.tracker_sigma(&(base_from_world * Point3::from(p)).coords);
            let v = Vector3::new(
                gauss(&mut tracker),
                gauss(&mut tracker),
                gauss(&mut tracker),
            );
            let noise = if twin.has(Effect::TrackerNoise) {
                v * s
            } else {
                Vector3::zeros()
            };
            set.q.extend_from_slice(&rec);
            set.measured.push(p + noise);
            if let Some(sig) = set.sigma.as_mut() {
                sig.push(s);
            }
            if let Some(t) = set.truth.as_mut() {
                t.push(p);
            }
        }
        set
    };
    let identify = poses(1, opts.n_identify, "identify.csv");
    let validate = poses(2, opts.n_validate, "validate.csv");
    let compliance = (0..dof)
        .map(|i| {
            if twin.has(Effect::Compliance) {
                twin.compliance[i]
            } else {
                0.0
            }
        })
        .collect();
    let record = TwinTruth {
        options: twin.clone(),
        joints: chain.joint_names().iter().map(|s| s.to_string()).collect(),
        compliance,
        max_deflection_rad: arm.max_deflection.clone(),
    };
    Ok((
        Simulation {
            robot,
            identify,
            validate,
            sweeps,
        },
        record,
    ))
}

/// The sweeps of [`super::sample_sweeps`] (same shape and reflector), visited by the
/// arm in order, each approached from its first point's side.
fn twin_sweeps(
    chain: &Chain,
    truth: &crate::model::Kinematics,
    opts: &SimOptions,
    twin: &TwinOptions,
    arm: &mut Arm<'_>,
    base_from_world: &Isometry3<f64>,
) -> Result<SweepSet, SimError> {
    let mut r = rng(opts.seed, 3);
    let dof = chain.dof();
    let mut frames: Vec<Isometry3<f64>> = Vec::new();
    let mut sweeps = Vec::new();
    let mut line = 2;
    let (mut rec, mut link) = (Vec::with_capacity(dof), Vec::with_capacity(dof));
    for st in sweep_starts(chain, opts)? {
        let (j, mut q_m) = (st.joint, st.rest);
        // Approach the first point from below, as the sweep then continues.
        q_m[j] = st.first - opts.sweep_step_rad;
        arm.visit(&q_m, &mut rec, &mut link);
        let mut s = empty_sweep(&chain.joints[j].name, opts.sweep_points, dof);
        for k in 0..opts.sweep_points {
            q_m[j] = st.first + k as f64 * opts.sweep_step_rad;
            arm.visit(&q_m, &mut rec, &mut link);
            truth.world_from_links(&link, &mut frames);
            let p = frames[st.child] * st.reflector;
            let sigma = twin.tracker_sigma(&(base_from_world * p).coords);
            let v = Vector3::new(gauss(&mut r), gauss(&mut r), gauss(&mut r));
            let p = if twin.has(Effect::TrackerNoise) {
                p + v * sigma
            } else {
                p
            };
            push_point(&mut s, &rec, j, p, &mut line);
        }
        sweeps.push(s);
    }
    Ok(sweep_set(chain, sweeps))
}
