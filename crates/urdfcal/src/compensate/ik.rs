//! Damped least-squares inverse kinematics within joint limits.
//!
//! **Residual.** For a goal point `p*` (and optionally a tip orientation `R*`):
//! `e(q) = [p(q) − p*; w · log(R(q) R*ᵀ)]`, `w` = [`IkOptions::rotation_weight_m`]
//! (metres per radian; it sets only the path, both parts vanish at a solution).
//! Position-only goals use the first three rows.
//!
//! **Step** (Levenberg–Marquardt in the minimum-norm form, suited to redundant arms):
//! `δq = Jᵀ (J Jᵀ + λ I)⁻¹ (−e)` over the free joints, `J` = [`ArmModel::jacobian`].
//! Of all steps that reduce `‖e‖` at first order, it is the shortest one: the solution
//! stays near the start (a 7-joint arm reaching a point has a 4-dimensional family of
//! solutions; the one returned is the one the damped minimum-norm steps lead to from
//! the start, typically a few micro-radians from it when the start nearly reaches).
//! A step that lowers `‖e‖²` (tried whole, then halved twice) is taken and `λ`
//! divided by 10; one that does not is retried with `λ` times 10.
//!
//! **Joint limits** (URDF `<limit>`; continuous joints are unbounded): the start is
//! clamped into the limits; a step that would carry a joint beyond a limit moves it to
//! the limit, locks it for that step and solves again for the other joints with the
//! residual that remains (an active set, recomputed at every iteration so a joint
//! leaves its limit when the step points inward).
//!
//! **Stop**: `‖e‖` below 1e-13 (m), a step shorter than 1e-15, no lowering step for
//! `λ` up to 1e10 times its start, or [`IkOptions::max_iterations`].

use nalgebra::{DMatrix, DVector, Matrix6xX, UnitQuaternion, Vector3};

use super::model::ArmModel;
use crate::model::so3;

/// A goal: a tool point and, optionally, the tip link frame's orientation (world).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Goal {
    /// The tool point (m).
    pub position: Vector3<f64>,
    /// The tip link frame's orientation, when it is part of the goal.
    pub orientation: Option<UnitQuaternion<f64>>,
}

/// Settings of [`solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkOptions {
    /// Largest number of iterations.
    pub max_iterations: usize,
    /// Weight of the orientation rows (m/rad).
    pub rotation_weight_m: f64,
}

impl Default for IkOptions {
    fn default() -> IkOptions {
        IkOptions {
            max_iterations: 200,
            rotation_weight_m: 0.5,
        }
    }
}

/// What [`solve`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// The joint command.
    pub q: Vec<f64>,
    /// `‖p(q) − p*‖` (m).
    pub position_error_m: f64,
    /// The angle of `R(q) R*ᵀ` (rad), for goals with an orientation.
    pub orientation_error_rad: Option<f64>,
    /// Iterations taken.
    pub iterations: usize,
    /// The joints (indices) at a limit at the end.
    pub at_limit: Vec<usize>,
}

/// Joint bounds of `model`'s chain: the URDF limits, `(-∞, ∞)` for continuous joints
/// and joints without a usable `<limit>`.
pub fn joint_bounds(model: &ArmModel) -> Vec<(f64, f64)> {
    model
        .chain()
        .joints()
        .iter()
        .map(|j| match (j.limit, j.continuous) {
            (Some(l), false) if l.upper >= l.lower => (l.lower, l.upper),
            _ => (f64::NEG_INFINITY, f64::INFINITY),
        })
        .collect()
}

fn residual(
    model: &ArmModel,
    goal: &Goal,
    q: &[f64],
    w: f64,
    jac: Option<&mut Matrix6xX<f64>>,
) -> DVector<f64> {
    let s = match jac {
        Some(j) => model.jacobian(q, j),
        None => model.pose(q),
    };
    let ep = s.tool - goal.position;
    match goal.orientation {
        None => DVector::from_column_slice(ep.as_slice()),
        Some(r) => {
            let rel = s.tip.rotation * r.inverse();
            let er = so3::log(rel.to_rotation_matrix().matrix()) * w;
            DVector::from_column_slice(&[ep.x, ep.y, ep.z, er.x, er.y, er.z])
        }
    }
}

/// The damped minimum-norm step over the joints not in `locked` (columns of `j`).
fn damped_step(j: &DMatrix<f64>, e: &DVector<f64>, lambda: f64, locked: &[bool]) -> DVector<f64> {
    let mut jf = j.clone();
    for (c, _) in locked.iter().enumerate().filter(|(_, &l)| l) {
        jf.column_mut(c).fill(0.0);
    }
    let m = jf.nrows();
    let a = &jf * jf.transpose() + DMatrix::<f64>::identity(m, m) * lambda;
    let y = match a.clone().cholesky() {
        Some(ch) => ch.solve(&(-e)),
        None => a.lu().solve(&(-e)).unwrap_or_else(|| DVector::zeros(m)),
    };
    jf.transpose() * y
}

/// The step within `bounds` (module docs): joints the step would carry beyond a limit
/// go to the limit and are locked; the others are solved again.
fn bounded_step(
    j: &DMatrix<f64>,
    e: &DVector<f64>,
    lambda: f64,
    q: &[f64],
    bounds: &[(f64, f64)],
) -> Vec<f64> {
    let n = q.len();
    let mut locked = vec![false; n];
    let mut fixed = vec![0.0; n];
    let mut e = e.clone();
    loop {
        let dq = damped_step(j, &e, lambda, &locked);
        let mut newly = false;
        for i in 0..n {
            if locked[i] {
                continue;
            }
            let (lo, hi) = bounds[i];
            let t = q[i] + dq[i];
            if t < lo || t > hi {
                let d = t.clamp(lo, hi) - q[i];
                fixed[i] = d;
                locked[i] = true;
                e += j.column(i) * d;
                newly = true;
            }
        }
        if !newly {
            return (0..n)
                .map(|i| if locked[i] { fixed[i] } else { dq[i] })
                .collect();
        }
    }
}

/// Damped least-squares IK of `model` toward `goal` from `start` within `bounds`
/// (module docs).
pub fn solve(
    model: &ArmModel,
    goal: &Goal,
    start: &[f64],
    bounds: &[(f64, f64)],
    opts: &IkOptions,
) -> IkSolution {
    let w = opts.rotation_weight_m;
    let n = start.len();
    let rows = if goal.orientation.is_some() { 6 } else { 3 };
    let mut q: Vec<f64> = start
        .iter()
        .zip(bounds)
        .map(|(&x, &(lo, hi))| x.clamp(lo, hi))
        .collect();
    let mut jac = Matrix6xX::zeros(n);
    let mut e = residual(model, goal, &q, w, Some(&mut jac));
    let mut cost = e.norm_squared();
    let mut lambda0 = 0.0;
    let mut lambda = 0.0;
    let mut iterations = 0;
    while iterations < opts.max_iterations && e.norm() > 1e-13 {
        iterations += 1;
        let mut jm = DMatrix::<f64>::zeros(rows, n);
        for r in 0..rows {
            for c in 0..n {
                jm[(r, c)] = jac[(r, c)] * if r >= 3 { w } else { 1.0 };
            }
        }
        if lambda0 == 0.0 {
            lambda0 = 1e-9 * (jm.norm_squared() / rows as f64).max(1e-300);
            lambda = lambda0;
        }
        let mut improved = false;
        while lambda <= lambda0 * 1e10 {
            let dq = bounded_step(&jm, &e, lambda, &q, bounds);
            let step = dq.iter().map(|d| d * d).sum::<f64>().sqrt();
            if step < 1e-15 {
                break;
            }
            // The step, then halved twice (within the limits: the bounds are convex).
            for scale in [1.0, 0.5, 0.25] {
                let trial: Vec<f64> = q.iter().zip(&dq).map(|(a, d)| a + scale * d).collect();
                let ct = residual(model, goal, &trial, w, None).norm_squared();
                if ct < cost {
                    q = trial;
                    cost = ct;
                    improved = true;
                    break;
                }
            }
            if improved {
                lambda = (lambda / 10.0).max(lambda0 * 1e-6);
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
        e = residual(model, goal, &q, w, Some(&mut jac));
    }
    let s = model.pose(&q);
    let orientation_error_rad = goal
        .orientation
        .map(|r| (s.tip.rotation * r.inverse()).angle());
    let at_limit = (0..n)
        .filter(|&i| q[i] <= bounds[i].0 || q[i] >= bounds[i].1)
        .collect();
    IkSolution {
        position_error_m: (s.tool - goal.position).norm(),
        orientation_error_rad,
        iterations,
        at_limit,
        q,
    }
}
