//! Planning a measurement campaign: which joint vectors to measure.
//!
//! 1. **Ranges.** Each joint within its URDF limits shrunk by the margin on both
//!    sides (`[lower + m, upper − m]`); a continuous joint (or one without limits)
//!    within `[−π, π]`, unshrunk ([`plan_ranges`]).
//! 2. **Candidates.** `M` joint vectors drawn uniformly within the ranges (seeded
//!    `ChaCha8Rng`, stream 0), kept when the nominal model's tool point lies inside the
//!    optional box (base frame, metres) ([`draw_poses`]).
//! 3. **Parameters.** Which parameters of the chosen groups are identifiable is
//!    decided on the candidate set by the analysis `lm` uses
//!    ([`crate::calibrate::identifiability`]): structurally, at the nominal model.
//! 4. **Design.** Every candidate's 3×p position Jacobian of those parameters at the
//!    nominal model, columns scaled by `d_k = 1/√(mean_c (J_cᵀJ_c)_kk)` (fixed by the
//!    candidate set, so criteria of different designs compare like with like), then
//!    greedy D-optimal selection and exchange ([`design`]).
//! 5. **Summary.** For a design: `log det`, O4, the condition number
//!    `σ_max/σ_min` of the scaled stacked Jacobian, and the estimation bound
//!    ([`crate::report::estimation_bound`]) on validation poses ([`summarize`]).
//!
//! The axis method's schedule ([`sweep_schedule`]) moves one revolute joint at a time
//! over `points` angles `step` apart, centred as near zero as the (shrunk) limits allow,
//! every other joint at zero clamped into its range: the schedule `sim` measures.

pub mod design;
pub mod study;

pub use design::Criterion;

use crate::calibrate::{identifiability, CalibError, CalibrateOptions};
use crate::data::PoseSet;
use crate::model::{Chain, Motion, Params};
use crate::report::estimation_bound;
use crate::sim::{joint_ranges, uniform_joints};
use nalgebra::{DMatrix, Matrix3xX};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::io::Write;

/// Options of [`plan`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlanOptions {
    /// Poses to plan, N.
    pub poses: usize,
    /// Random candidates, M (default 2000).
    pub candidates: usize,
    /// `[xmin, ymin, zmin, xmax, ymax, zmax]` of the tool point, base frame, metres.
    pub bounds: Option<[f64; 6]>,
    /// Distance kept from every joint limit, radians (default 0).
    pub limit_margin_rad: f64,
    /// Seed of the candidates (default 0).
    pub seed: u64,
    /// The criterion (default D).
    pub criterion: Criterion,
    /// Most exchange passes (default 20).
    pub max_passes: usize,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            poses: 40,
            candidates: 2000,
            bounds: None,
            limit_margin_rad: 0.0,
            seed: 0,
            criterion: Criterion::D,
            max_passes: 20,
        }
    }
}

/// A planned campaign.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The planned joint vectors (no measurements), in the order chosen.
    pub poses: PoseSet,
    /// The candidate set.
    pub candidates: PoseSet,
    /// Index in the candidate set of each planned pose.
    pub chosen: Vec<usize>,
    /// Full-vector indices of the identifiable parameters the design is for.
    pub kept: Vec<usize>,
    /// Column scale `d_k` of each kept parameter.
    pub scale: Vec<f64>,
    /// The criterion after the greedy selection.
    pub greedy_criterion: f64,
    /// The criterion after the exchange.
    pub criterion: f64,
    /// Exchange passes.
    pub passes: usize,
    /// Exchange swaps.
    pub swaps: usize,
}

/// The joint ranges of the plan (see the module docs).
pub fn plan_ranges(chain: &Chain, margin: f64) -> Result<Vec<(f64, f64)>, CalibError> {
    if !(margin.is_finite() && margin >= 0.0) {
        return Err(CalibError::Invalid(format!(
            "the limit margin must be a non-negative number of radians, got {margin}"
        )));
    }
    let mut out = joint_ranges(chain);
    for (j, r) in out.iter_mut().enumerate() {
        let joint = &chain.joints[j];
        let limited =
            matches!((joint.limit, joint.continuous), (Some(l), false) if l.upper > l.lower);
        if limited {
            let (lo, hi) = (r.0 + margin, r.1 - margin);
            if lo >= hi {
                return Err(CalibError::Invalid(format!(
                    "joint '{}': the limit margin {margin} rad leaves nothing of its range [{}, {}]",
                    joint.name, r.0, r.1
                )));
            }
            *r = (lo, hi);
        }
    }
    Ok(out)
}

/// Whether `p` lies inside `bounds` (`[xmin, ymin, zmin, xmax, ymax, zmax]`).
pub fn inside(bounds: &[f64; 6], p: &nalgebra::Vector3<f64>) -> bool {
    (0..3).all(|k| p[k] >= bounds[k] && p[k] <= bounds[k + 3])
}

/// `n` joint vectors uniform within `ranges` whose tool point at `params` lies in
/// `bounds` (seeded, ChaCha8 stream `stream`); at most `1000 n` draws.
pub fn draw_poses(
    chain: &Chain,
    params: &Params,
    ranges: &[(f64, f64)],
    bounds: Option<&[f64; 6]>,
    n: usize,
    seed: u64,
    stream: u64,
) -> Result<PoseSet, CalibError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    let kin = chain.kinematics(params.as_slice());
    let mut q = Vec::with_capacity(n * chain.dof());
    let mut one = Vec::new();
    let (mut got, mut draws) = (0, 0usize);
    while got < n {
        if draws >= 1000 * n.max(1) {
            return Err(CalibError::Invalid(format!(
                "only {got} of {draws} random joint vectors put the tool point inside the box \
                 (wanted {n}): enlarge the box"
            )));
        }
        draws += 1;
        uniform_joints(ranges, &mut rng, &mut one);
        if bounds.is_none_or(|b| inside(b, &kin.tool_position(&one))) {
            q.extend_from_slice(&one);
            got += 1;
        }
    }
    Ok(PoseSet::unmeasured(
        "planned joint vectors",
        chain.joint_names().iter().map(|s| s.to_string()).collect(),
        q,
    ))
}

/// The 3×p Jacobian blocks of `poses` for `kept` at `params` (unscaled).
pub fn blocks(
    chain: &Chain,
    params: &Params,
    kept: &[usize],
    poses: &PoseSet,
) -> Vec<DMatrix<f64>> {
    let kin = chain.kinematics(params.as_slice());
    let mut jac = Matrix3xX::zeros(params.len());
    (0..poses.len())
        .map(|i| {
            kin.position_jacobian(poses.joints(i), &mut jac);
            DMatrix::from_fn(3, kept.len(), |r, c| jac[(r, kept[c])])
        })
        .collect()
}

/// The column scale `1/√(mean (J_cᵀJ_c)_kk)` of a set of blocks (1 for a column of zeros).
pub fn column_scale(blocks: &[DMatrix<f64>]) -> Vec<f64> {
    let p = blocks.first().map_or(0, |b| b.ncols());
    (0..p)
        .map(|k| {
            let s: f64 = blocks
                .iter()
                .map(|b| b.column(k).norm_squared())
                .sum::<f64>()
                / blocks.len().max(1) as f64;
            if s > 0.0 {
                1.0 / s.sqrt()
            } else {
                1.0
            }
        })
        .collect()
}

fn scaled(blocks: &[DMatrix<f64>], scale: &[f64]) -> Vec<DMatrix<f64>> {
    blocks
        .iter()
        .map(|b| DMatrix::from_fn(3, b.ncols(), |r, c| b[(r, c)] * scale[c]))
        .collect()
}

/// Plans `opts.poses` joint vectors for the groups of `cal.nonlinear` at `nominal`.
pub fn plan(
    chain: &Chain,
    nominal: &Params,
    opts: &PlanOptions,
    cal: &CalibrateOptions,
) -> Result<Plan, CalibError> {
    if opts.poses == 0 {
        return Err(CalibError::Invalid("plan at least one pose".into()));
    }
    if opts.candidates < opts.poses {
        return Err(CalibError::Invalid(format!(
            "{} candidates cannot give {} distinct poses: give at least as many candidates as poses",
            opts.candidates, opts.poses
        )));
    }
    let ranges = plan_ranges(chain, opts.limit_margin_rad)?;
    let mut candidates = draw_poses(
        chain,
        nominal,
        &ranges,
        opts.bounds.as_ref(),
        opts.candidates,
        opts.seed,
        0,
    )?;
    candidates.file = "candidate joint vectors".into();
    // The identifiability analysis wants measured points: the nominal model's.
    let kin = chain.kinematics(nominal.as_slice());
    let mut measured = candidates.clone();
    measured.measured = (0..measured.len())
        .map(|i| kin.tool_position(measured.joints(i)))
        .collect();
    let sel = identifiability(chain, nominal, &measured, &[], cal)?;
    let kept = sel.kept;
    if kept.is_empty() {
        return Err(CalibError::Invalid(
            "no parameter of the chosen groups is identifiable from points".into(),
        ));
    }
    let raw = blocks(chain, nominal, &kept, &candidates);
    let scale = column_scale(&raw);
    let b = scaled(&raw, &scale);
    let p = kept.len();
    let greedy = design::greedy(&b, opts.poses, p);
    let ex = design::exchange(&b, &greedy, p, opts.criterion, opts.max_passes);
    let poses = PoseSet::unmeasured(
        "planned joint vectors",
        candidates.joint_names.clone(),
        ex.design
            .iter()
            .flat_map(|&c| candidates.joints(c).to_vec())
            .collect(),
    );
    Ok(Plan {
        poses,
        candidates,
        chosen: ex.design,
        kept,
        scale,
        greedy_criterion: ex.before,
        criterion: ex.after,
        passes: ex.passes,
        swaps: ex.swaps,
    })
}

/// The figures of one design (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignSummary {
    /// Poses.
    pub poses: usize,
    /// `log det` of the scaled information (with ε).
    pub log_det: f64,
    /// O4 of the scaled information.
    pub o4: f64,
    /// `σ_max/σ_min` of the scaled stacked Jacobian (∞ when rank deficient).
    pub condition: f64,
    /// The estimation bound against the truth on the validation poses, metres.
    pub bound_m: Option<f64>,
}

/// The figures of `design` for the plan's parameters (scaled by `plan.scale`), the bound
/// at `params` with σ `sigma_m` on `validate`.
pub fn summarize(
    chain: &Chain,
    params: &Params,
    plan: &Plan,
    design: &PoseSet,
    validate: &PoseSet,
    sigma_m: f64,
) -> DesignSummary {
    let raw = blocks(chain, params, &plan.kept, design);
    let b = scaled(&raw, &plan.scale);
    let p = plan.kept.len();
    let all: Vec<usize> = (0..b.len()).collect();
    let m = design::information(&b, &all, p);
    let mut exact = m.clone();
    for k in 0..p {
        exact[(k, k)] -= design::EPSILON;
    }
    let ev = exact.symmetric_eigenvalues();
    let max = ev.iter().copied().fold(0.0, f64::max);
    let min = ev.iter().copied().fold(f64::INFINITY, f64::min);
    let condition = if min > max * 1e-16 && min > 0.0 {
        (max / min).sqrt()
    } else {
        f64::INFINITY
    };
    DesignSummary {
        poses: design.len(),
        log_det: design::log_det(&m),
        o4: design::o4(&exact),
        condition,
        bound_m: estimation_bound(chain, params, &plan.kept, design, validate, sigma_m)
            .map(|b| b.vs_truth_mean_m),
    }
}

/// The axis method's schedule: one sweep per revolute joint (see the module docs), as
/// `(joint name, joint vectors)`.
pub fn sweep_schedule(
    chain: &Chain,
    points: usize,
    step_rad: f64,
    margin: f64,
) -> Result<Vec<(String, PoseSet)>, CalibError> {
    if points < 3 || !(step_rad.is_finite() && step_rad > 0.0) {
        return Err(CalibError::Invalid(format!(
            "a sweep needs at least 3 points and a positive step, got {points} points at {step_rad} rad"
        )));
    }
    let ranges = plan_ranges(chain, margin)?;
    let half = 0.5 * (points - 1) as f64 * step_rad;
    let names: Vec<String> = chain.joint_names().iter().map(|s| s.to_string()).collect();
    let mut out = Vec::new();
    for (j, cj) in chain.joints.iter().enumerate() {
        if cj.motion != Motion::Revolute {
            continue;
        }
        let (lo, hi) = ranges[j];
        if hi - lo < 2.0 * half {
            return Err(CalibError::Invalid(format!(
                "joint '{}': its range [{lo}, {hi}] is shorter than the sweep ({points} points at {step_rad} rad)",
                cj.name
            )));
        }
        let centre = 0f64.clamp(lo + half, hi - half);
        let mut q0: Vec<f64> = ranges.iter().map(|&(lo, hi)| 0f64.clamp(lo, hi)).collect();
        let mut q = Vec::with_capacity(points * q0.len());
        for k in 0..points {
            q0[j] = centre - half + k as f64 * step_rad;
            q.extend_from_slice(&q0);
        }
        out.push((
            cj.name.clone(),
            PoseSet::unmeasured("sweep schedule", names.clone(), q),
        ));
    }
    Ok(out)
}

/// Writes joint vectors as a joints CSV (`fk --joints`): the joint columns only, 17
/// significant digits.
pub fn write_joints<W: Write>(w: W, set: &PoseSet) -> std::io::Result<()> {
    let mut out = csv::Writer::from_writer(w);
    out.write_record(&set.joint_names)?;
    for i in 0..set.len() {
        out.write_record(set.joints(i).iter().map(|v| format!("{v:?}")))?;
    }
    out.flush()
}

/// Writes a sweep schedule: a `joint` column naming the moving joint, then the joint
/// columns (a sweeps file without `x,y,z`).
pub fn write_schedule<W: Write>(w: W, schedule: &[(String, PoseSet)]) -> std::io::Result<()> {
    let mut out = csv::Writer::from_writer(w);
    let Some((_, first)) = schedule.first() else {
        return out.flush();
    };
    let mut header = vec!["joint".to_string()];
    header.extend(first.joint_names.iter().cloned());
    out.write_record(&header)?;
    for (name, set) in schedule {
        for i in 0..set.len() {
            let mut rec = vec![name.clone()];
            rec.extend(set.joints(i).iter().map(|v| format!("{v:?}")));
            out.write_record(&rec)?;
        }
    }
    out.flush()
}
