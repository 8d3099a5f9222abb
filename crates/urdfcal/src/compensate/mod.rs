//! Compensation: the joint commands that make the calibrated arm hit its targets.
//!
//! A controller that knows only the nominal URDF commands joint vectors whose nominal
//! forward kinematics reach its targets; the real arm (the calibrated model: geometry
//! and, when estimated, joint compliance) misses them by the calibration's
//! correction. For each target this finds the command `q` with
//! `FK_cal(q − C τ(q)) = target` ([`model`] states the models and frames):
//!
//! 1. **Intended pose.** A point target is its point (and orientation, when given). A
//!    joint target `q_n` (planned with the nominal model) means the nominal model's
//!    tool point at `q_n` (with the nominal tool), and with
//!    [`CompensateOptions::joint_orientation`] also its tip orientation.
//! 2. **Nominal solution.** A joint target's is `q_n` itself. A point target's is the
//!    nominal model's IK ([`ik::solve`]) from the mid-range of the joint limits and
//!    from [`CompensateOptions::seeds`] further starts drawn uniformly within the
//!    limits (seeded, [`SEED`]): of the solutions that reach the target (within the
//!    tolerances) the one nearest the mid-range (in units of each joint's range) is
//!    taken; when none reaches, the closest miss.
//! 3. **Compensated command.** The calibrated model's IK from the nominal solution,
//!    within the joint limits (minimum-norm damped steps: the command stays near the
//!    nominal solution). A point target that this does not reach is solved again
//!    from the calibrated model's own starts (as in step 2); the nominal solution is
//!    still reported as the command before compensation.
//! 4. **Verdict.** A target is refused, with its reason, when the remaining position
//!    error exceeds [`CompensateOptions::tolerance_m`] or the orientation error
//!    [`CompensateOptions::tolerance_rad`]; the reason names the joints held at a limit.
//!
//! Everything is in SI: metres, radians.

pub mod ik;
pub mod model;

use nalgebra::{UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

pub use ik::{Goal, IkOptions, IkSolution};
pub use model::{models_of_report, ArmModel, TargetFrame};

use crate::data::{TargetRows, TargetSet};

/// Seed of the random starts of the nominal IK of point targets.
pub const SEED: u64 = 0;

/// Settings of [`compensate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompensateOptions {
    /// Largest remaining position error of a reached target (m).
    pub tolerance_m: f64,
    /// Largest remaining orientation error of a reached target (rad).
    pub tolerance_rad: f64,
    /// Random starts of the nominal IK of a point target, besides the mid-range.
    pub seeds: usize,
    /// Joint targets: also keep the nominal tip orientation (else the point only).
    pub joint_orientation: bool,
    /// The solver's settings.
    pub ik: IkOptions,
}

impl Default for CompensateOptions {
    fn default() -> CompensateOptions {
        CompensateOptions {
            tolerance_m: 1e-5,
            tolerance_rad: 1e-5,
            seeds: 8,
            joint_orientation: false,
            ik: IkOptions::default(),
        }
    }
}

/// One target's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Compensation {
    /// The intended pose.
    pub goal: Goal,
    /// The nominal solution (the command the nominal controller would send).
    pub nominal_q: Vec<f64>,
    /// The calibrated model's error at the nominal solution (m): what compensation
    /// removes.
    pub nominal_error_m: f64,
    /// The compensated command and its remaining error.
    pub solution: IkSolution,
    /// Why the target is refused, if it is.
    pub refused: Option<String>,
}

impl Compensation {
    /// Largest joint change from the nominal solution (rad, or m for prismatic joints).
    pub fn max_joint_change(&self) -> f64 {
        self.nominal_q
            .iter()
            .zip(&self.solution.q)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }
}

fn reached(s: &IkSolution, opts: &CompensateOptions) -> bool {
    s.position_error_m <= opts.tolerance_m
        && s.orientation_error_rad
            .is_none_or(|e| e <= opts.tolerance_rad)
}

/// The nominal solution of a point goal (module docs, step 2).
pub fn nominal_solution(nominal: &ArmModel, goal: &Goal, opts: &CompensateOptions) -> IkSolution {
    let bounds = ik::joint_bounds(nominal);
    let ranges = crate::sim::joint_ranges(nominal.chain());
    let mid: Vec<f64> = ranges.iter().map(|(lo, hi)| 0.5 * (lo + hi)).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    let mut starts = vec![mid.clone()];
    let mut q = Vec::new();
    for _ in 0..opts.seeds {
        crate::sim::uniform_joints(&ranges, &mut rng, &mut q);
        starts.push(q.clone());
    }
    let distance = |q: &[f64]| {
        q.iter()
            .zip(&mid)
            .zip(&ranges)
            .map(|((a, m), (lo, hi))| ((a - m) / (hi - lo).max(1e-9)).powi(2))
            .sum::<f64>()
    };
    let mut best: Option<(bool, f64, IkSolution)> = None;
    for s in &starts {
        let sol = ik::solve(nominal, goal, s, &bounds, &opts.ik);
        let ok = reached(&sol, opts);
        let key = if ok {
            distance(&sol.q)
        } else {
            sol.position_error_m
        };
        let better = match &best {
            None => true,
            Some((bok, bkey, _)) => (ok && !bok) || (ok == *bok && key < *bkey),
        };
        if better {
            best = Some((ok, key, sol));
        }
    }
    best.expect("at least the mid-range start").2
}

/// The reason a solution is refused, if it is.
fn verdict(model: &ArmModel, s: &IkSolution, opts: &CompensateOptions) -> Option<String> {
    if reached(s, opts) {
        return None;
    }
    let mut what = Vec::new();
    if s.position_error_m > opts.tolerance_m {
        what.push(format!(
            "the position error stays {:.4} mm (tolerance {:.4} mm)",
            s.position_error_m * 1e3,
            opts.tolerance_m * 1e3
        ));
    }
    if let Some(e) = s.orientation_error_rad.filter(|&e| e > opts.tolerance_rad) {
        what.push(format!(
            "the orientation error stays {:.4} mrad (tolerance {:.4} mrad)",
            e * 1e3,
            opts.tolerance_rad * 1e3
        ));
    }
    let names = model.chain().joint_names();
    let why = if s.at_limit.is_empty() {
        "out of reach".to_string()
    } else {
        format!(
            "held at the joint limit of {}",
            s.at_limit
                .iter()
                .map(|&i| names[i])
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    Some(format!("{}: {why}", what.join(", ")))
}

/// Compensates one goal from the nominal solution `start`.
pub fn compensate_goal(
    nominal_q: Vec<f64>,
    goal: Goal,
    calibrated: &ArmModel,
    opts: &CompensateOptions,
) -> Compensation {
    let bounds = ik::joint_bounds(calibrated);
    let at_nominal = calibrated.pose(&nominal_q);
    let solution = ik::solve(calibrated, &goal, &nominal_q, &bounds, &opts.ik);
    Compensation {
        goal,
        nominal_error_m: (at_nominal.tool - goal.position).norm(),
        refused: verdict(calibrated, &solution, opts),
        nominal_q,
        solution,
    }
}

/// Compensates every target of `targets` (module docs), in file order.
pub fn compensate(
    nominal: &ArmModel,
    calibrated: &ArmModel,
    targets: &TargetSet,
    opts: &CompensateOptions,
) -> Vec<Compensation> {
    match &targets.rows {
        TargetRows::Points {
            positions,
            orientations,
        } => positions
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let goal = Goal {
                    position: *p,
                    orientation: orientations.get(i).copied(),
                };
                let n = nominal_solution(nominal, &goal, opts);
                let c = compensate_goal(n.q, goal, calibrated, opts);
                if c.refused.is_none() {
                    return c;
                }
                // From the calibrated model's own starts (step 3's fallback).
                let alt = nominal_solution(calibrated, &goal, opts);
                if reached(&alt, opts) {
                    let nominal_q = c.nominal_q.clone();
                    let mut c = compensate_goal(alt.q, goal, calibrated, opts);
                    c.nominal_error_m = (calibrated.pose(&nominal_q).tool - goal.position).norm();
                    c.nominal_q = nominal_q;
                    return c;
                }
                c
            })
            .collect(),
        TargetRows::Joints(set) => (0..set.len())
            .map(|i| {
                let q = set.joints(i).to_vec();
                let s = nominal.pose(&q);
                let goal = Goal {
                    position: s.tool,
                    orientation: opts
                        .joint_orientation
                        .then(|| UnitQuaternion::from(s.tip.rotation)),
                };
                compensate_goal(q, goal, calibrated, opts)
            })
            .collect(),
    }
}

/// The tool point of `model` at each command (e.g. the true arm's, in a test).
pub fn reached_points(model: &ArmModel, commands: &[Vec<f64>]) -> Vec<Vector3<f64>> {
    commands.iter().map(|q| model.pose(q).tool).collect()
}
