//! Driving the identifiability analysis ([`crate::params::selection`]) on data: the
//! Jacobians it decides from, built from the measurement model.

use super::error::CalibError;
use super::model::resolve_names;
use super::options::{CalibrateOptions, NonlinearOptions};
use crate::axis::{fit_sweeps, AxisFitOptions};
use crate::data::{PoseSet, SweepSet};
use crate::model::{Chain, Params};
use crate::params::identifiability::IdentOptions;
use crate::params::selection::{scaled_rank, select, DataSize, Selection, ANALYSIS_MAX_POSES};
use crate::params::Registry;
use crate::problem::{
    AxisPrior, AxisPriors, Measurements, ParamPriors, PointMeasurements, Problem,
};
use crate::sim::{joint_ranges, uniform_joints};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Seed of the random joint vectors of the structural rank.
const STRUCTURAL_SEED: u64 = 0x5eed_1de7;

/// The analysis options of the nonlinear options.
pub(super) fn ident_options(opts: &NonlinearOptions) -> IdentOptions {
    IdentOptions {
        rank_tol: opts.rank_tol,
        ..IdentOptions::default()
    }
}

/// σ per pose, after checking the poses fit the chain and carry positions.
pub(super) fn pose_sigmas(
    chain: &Chain,
    poses: &PoseSet,
    sigma_m: f64,
) -> Result<Vec<f64>, CalibError> {
    if poses
        .joint_names
        .iter()
        .map(String::as_str)
        .ne(chain.joint_names())
    {
        return Err(CalibError::Invalid(format!(
            "{}: the poses' joint columns are not the chain's joints",
            poses.file
        )));
    }
    if poses.measured.len() != poses.len() {
        return Err(CalibError::Invalid(format!(
            "{}: the poses have no measured positions (x, y, z columns)",
            poses.file
        )));
    }
    let sigma = poses.sigmas(sigma_m);
    if let Some((i, s)) = sigma
        .iter()
        .enumerate()
        .find(|(_, s)| !(s.is_finite() && **s > 0.0))
    {
        return Err(CalibError::Invalid(format!(
            "{}: line {}: sigma {s} must be positive (metres)",
            poses.file,
            poses.lines.get(i).copied().unwrap_or(0)
        )));
    }
    Ok(sigma)
}

/// Candidate parameters: the selected groups, plus [`NonlinearOptions::free`], minus
/// [`NonlinearOptions::fix`] (ascending).
pub(super) fn candidates(
    registry: &Registry,
    opts: &NonlinearOptions,
) -> Result<Vec<usize>, CalibError> {
    let mut c = registry.groups(&opts.groups);
    let free = resolve_names(registry, &opts.free, "--free").map_err(CalibError::Invalid)?;
    let fix = resolve_names(registry, &opts.fix, "--fix").map_err(CalibError::Invalid)?;
    if let Some(&i) = free.iter().find(|i| fix.contains(i)) {
        return Err(CalibError::Invalid(format!(
            "--fix and --free both name {}",
            registry.params[i].name
        )));
    }
    c.extend(free);
    c.sort_unstable();
    c.dedup();
    c.retain(|i| !fix.contains(i));
    if c.is_empty() {
        return Err(CalibError::Invalid(
            "no parameters selected: choose at least one of positions, orientations, \
             offsets, base, tool (or name some with --free)"
                .into(),
        ));
    }
    Ok(c)
}

/// At most [`ANALYSIS_MAX_POSES`] evenly spaced poses of `points` (with their σ) and
/// the number of poses each stands for; `None` when there are no more than that.
pub(super) fn analysis_subset(points: &PointMeasurements<'_>) -> Option<(PoseSet, Vec<f64>, f64)> {
    let n = points.poses().len();
    if n <= ANALYSIS_MAX_POSES {
        return None;
    }
    let idx: Vec<usize> = (0..ANALYSIS_MAX_POSES)
        .map(|k| k * n / ANALYSIS_MAX_POSES)
        .collect();
    let sigma = idx.iter().map(|&i| points.sigma()[i]).collect();
    Some((
        points.poses().subset(&idx),
        sigma,
        n as f64 / ANALYSIS_MAX_POSES as f64,
    ))
}

/// Random joint vectors within the limits (continuous joints in [−π, π]), seeded.
fn random_poses(chain: &Chain, n: usize) -> PoseSet {
    let mut rng = ChaCha8Rng::seed_from_u64(STRUCTURAL_SEED);
    let ranges = joint_ranges(chain);
    let mut q = Vec::with_capacity(n * chain.dof());
    let mut one = Vec::new();
    for _ in 0..n {
        uniform_joints(&ranges, &mut rng, &mut one);
        q.extend_from_slice(&one);
    }
    PoseSet::unmeasured(
        "random joint vectors",
        chain.joint_names().iter().map(|s| s.to_string()).collect(),
        q,
    )
}

/// The whitened Jacobian of `points`, `priors` and `params` at `start` for `candidates`.
fn jacobian(
    chain: &Chain,
    start: &Params,
    candidates: &[usize],
    points: &PointMeasurements<'_>,
    priors: &AxisPriors<'_>,
    params: &ParamPriors,
) -> Result<nalgebra::DMatrix<f64>, CalibError> {
    let kinds: Vec<&dyn Measurements> = vec![points, priors, params];
    let problem = Problem::new(chain, start, candidates.to_vec(), kinds)?;
    Ok(problem.stacked_jacobian(&start.select(candidates)))
}

/// Analyses `candidates` at the full vector `start` over `points`, `priors` and the
/// parameter priors `params` (a parameter with a prior is always identifiable).
#[allow(clippy::too_many_arguments)]
pub(super) fn select_on_data(
    chain: &Chain,
    registry: &Registry,
    start: &Params,
    candidates: &[usize],
    points: &PointMeasurements<'_>,
    priors: &AxisPriors<'_>,
    params: &ParamPriors,
    opts: &IdentOptions,
) -> Result<Selection, CalibError> {
    let poses = points.poses();
    let sigma = points.sigma();
    let typical_sigma = median(sigma);

    // Structural rank over random joint vectors.
    let random = random_poses(chain, candidates.len() + 20).measured_like(poses);
    let random_points = PointMeasurements::new(&random, vec![typical_sigma; random.len()])
        .with_compliance(points.compliance());
    let structural_rank = scaled_rank(
        &jacobian(chain, start, candidates, &random_points, priors, params)?,
        opts,
    );

    // The data (or an evenly spaced subset of it). The rank is checked before the
    // analysis proper, which is slow on a rank-deficient Jacobian of many columns.
    let n = poses.len();
    let mut j = None;
    if let Some((sub, sub_sigma, _)) = analysis_subset(points) {
        let sub_points =
            PointMeasurements::new(&sub, sub_sigma).with_compliance(points.compliance());
        let js = jacobian(chain, start, candidates, &sub_points, priors, params)?;
        if scaled_rank(&js, opts) >= structural_rank {
            j = Some(js);
        }
    }
    let j = match j {
        Some(j) => j,
        None => jacobian(chain, start, candidates, points, priors, params)?,
    };
    let size = DataSize {
        file: poses.file.clone(),
        poses: n,
        priors: priors.n_blocks(),
        param_priors: params.n_blocks(),
    };
    Ok(select(
        chain,
        registry,
        candidates,
        structural_rank,
        &j,
        &size,
        opts,
    )?)
}

/// The parameter priors of [`NonlinearOptions::priors`] on `candidates`, centred on
/// `nominal`.
pub(super) fn param_priors(
    registry: &Registry,
    nominal: &Params,
    candidates: &[usize],
    opts: &NonlinearOptions,
) -> ParamPriors {
    match &opts.priors {
        None => ParamPriors::none(),
        Some(p) => ParamPriors::new(
            p.for_slots(registry, candidates)
                .into_iter()
                .map(|(i, s)| (i, nominal[i], s))
                .collect(),
        ),
    }
}

fn median(v: &[f64]) -> f64 {
    let mut s: Vec<f64> = v.to_vec();
    s.sort_by(|a, b| a.total_cmp(b));
    s.get(s.len() / 2).copied().unwrap_or(1.0)
}

/// What the sweeps give the nonlinear fit: every sweep's fit, one prior per swept joint
/// (its targets combined, tangent covariance floored at `min_std_rad²`), and the
/// revolute joints without a sweep.
pub fn axis_priors(
    chain: &Chain,
    sweeps: &SweepSet,
    axis: &AxisFitOptions,
    min_std_rad: f64,
) -> Result<(crate::axis::SweepAxes, Vec<AxisPrior>), CalibError> {
    let measured = fit_sweeps(chain, sweeps, axis)?;
    let priors = measured
        .joints
        .iter()
        .map(|m| {
            AxisPrior::new(
                m.joint,
                m.q.clone(),
                m.estimate.direction,
                &m.estimate.covariance,
                min_std_rad,
            )
        })
        .collect();
    Ok((measured, priors))
}

/// The identifiability analysis `lm` and `ekf` start with, on its own: the parameters of
/// `opts.nonlinear.groups` at `nominal` over `poses` (and, with `priors`, axis priors
/// from [`axis_priors`]). Errors as [`crate::calibrate::calibrate`] (too few poses, no
/// parameters, poses of another chain).
pub fn identifiability(
    chain: &Chain,
    nominal: &Params,
    poses: &PoseSet,
    priors: &[AxisPrior],
    opts: &CalibrateOptions,
) -> Result<Selection, CalibError> {
    let registry = Registry::new(chain);
    let sigma = pose_sigmas(chain, poses, opts.sigma_m)?;
    let cands = candidates(&registry, &opts.nonlinear)?;
    let model =
        super::compliance::model_in_use(chain, &registry, nominal, &cands, &opts.nonlinear)?;
    let points = PointMeasurements::new(poses, sigma).with_compliance(model);
    let priors = AxisPriors::new(chain, priors);
    let params = param_priors(&registry, nominal, &cands, &opts.nonlinear);
    let selection = select_on_data(
        chain,
        &registry,
        nominal,
        &cands,
        &points,
        &priors,
        &params,
        &ident_options(&opts.nonlinear),
    )?;
    Ok(super::compliance::explain_fixed(chain, selection))
}
