//! Full geometric identification: Levenberg–Marquardt ([`crate::calibrate::Method::Lm`])
//! and an extended Kalman filter ([`crate::calibrate::Method::Ekf`]) over any subset of
//! the parameter groups ([`Group`]: positions, orientations, offsets, base, tool;
//! default positions, orientations, tool).
//!
//! **Model.** For pose `i` with joint vector `q_i`, measured point `z_i` and noise `σ_i`
//! (per axis; the poses' `sigma` column, else [`crate::calibrate::CalibrateOptions::sigma_m`]),
//! the residual is `r_i(x) = (p(q_i; x) − z_i) / σ_i`, `p` the tool point of
//! [`crate::model::Kinematics`] in the measurement frame and `x` the estimated
//! parameters (every other parameter stays at its nominal value). LM minimises
//! `½ Σ ρ(‖r_i‖²)` (robust loss `ρ` optional, in units of σ); the EKF runs the poses
//! in file order as steps `z_i = p(q_i; x) + v_i`.
//!
//! **Identifiability first** ([`crate::params::selection`]): the Jacobian at the nominal parameters over
//! the poses decides which selected parameters the data identify; parameters in the
//! span of others are fixed at nominal, in the order of [`crate::params::fix_priority`]
//! (along-axis origin coordinates, orientation errors about each joint's own axis,
//! offsets, the first joint's frame when the base is selected, the remaining orientation
//! errors, the rest, and the base frame last (rotation, then translation), so the
//! whole tracker frame stays in the base estimate). The report is
//! kept in [`crate::calibrate::Calibration::identifiability`]. Poses that reach a lower
//! rank than the model allows are fitted in part: what they cannot see is fixed the same
//! way and [`crate::params::Selection::unseen`] carries the warning; only data that
//! determine nothing are an error ([`crate::params::SelectError::InsufficientPoses`]).
//!
//! **Solution check.** The analysis is linear, at nominal; some degeneracies show only
//! at the solution (the paper's true tool point lies on w2's axis, which makes w2's tilt
//! unidentifiable although the nominal tool point is 5 mm off it). So after the fit,
//! if LM found its Jacobian rank-deficient the analysis is repeated there, and any
//! parameter whose standard error exceeds [`NonlinearOptions::max_std_m`] /
//! [`NonlinearOptions::max_std_rad`] (0.1 m / 0.1 rad: the data do not determine it)
//! is fixed, one at a time in the same order, and so are the weak parameters (standard
//! error with the a-posteriori σ above 0.5 × 10 mm / 20 mrad, unless
//! [`crate::calibrate::WeakRule::keep`]; the rule is stated in [`crate::calibrate::model`]);
//! the fit is then repeated once from nominal without them ([`LmSummary::refit`] says
//! which and why; [`crate::calibrate::Calibration::weak`] lists the weak ones).
//!
//! **Re-linearisation** (LM): the parameters the analysis fixes are symmetries only to
//! first order where rotations are involved, so after a converged fit the estimate is
//! folded into the nominal frames, the analysis is repeated there and LM refits from
//! it, until a pass no longer changes the estimate (at most 6 linearisation points;
//! [`LmSummary::passes`]; the rules are in `calibrate/relin.rs`). The estimate, its
//! covariance and [`crate::calibrate::Calibration::identifiability`] are the last
//! pass's, expressed relative to the user's nominal; the EKF is not re-linearised this
//! way (its prior is centred on the start).
//!
//! **Priors** ([`NonlinearOptions::priors`]): one more measurement kind,
//! [`crate::problem::ParamPriors`], so LM's solution is the maximum a posteriori
//! estimate; the statistical EKF takes the prior σ as `P0`. Parameters with a prior
//! enter the identifiability analysis with their prior rows (so they are never fixed
//! there) and are exempt from the weak rule. `--fix` / `--free` change the candidates
//! ([`NonlinearOptions::fix`], [`NonlinearOptions::free`]); `--select cv` chooses the
//! groups first ([`crate::calibrate::select`]).
//!
//! **Axis priors** (LM with sweeps, [`NonlinearOptions::use_sweeps`]): each swept joint's
//! measured direction enters as two whitened rows ([`crate::problem::axis_prior`]), so one estimate uses
//! both kinds of data.
//!
//! **Covariance.** The residuals are in units of σ, so LM's `(JᵀWJ)⁻¹` (σ = 1) is the
//! covariance of the estimate when σ is right; [`LmSummary::residual_scale`]
//! `= √(2 cost / (m − rank))` says whether it is (≈ 1). The statistical EKF's `P` is
//! the posterior covariance under its prior.
//!
//! **EKF settings** ([`EkfConfig`]): by default `Q = 0`, `R = σ_i² I` per pose and
//! `P0 = diag(s²)` with `s` = 5 mm for translations (origins, base, tool, prismatic
//! offsets) and 10 mrad for angles (orientations, base rotation, revolute offsets): the
//! filter is then the recursive MAP estimate under that prior, one linearisation per
//! pose; with `passes > 1` it re-linearises about the previous pass's estimate and
//! converges to the batch MAP solution. The paper's `P0 = Q = 1e-4 I`, `R = 1e-2 I` are
//! [`EkfPreset::Paper`].
//!
//! ```
//! use nalgebra::Vector3;
//! use urdfcal::calibrate::{calibrate, CalibrateOptions, Method};
//! use urdfcal::model::Chain;
//! use urdfcal::params::Group;
//! use urdfcal::sim::{simulate, SimOptions, SimRobot};
//! use urdfcal::urdf::Urdf;
//!
//! // Baxter's arm seen by a tracker 0.5 m and 0.3 rad away from its base.
//! let chain = Chain::baxter_left_arm();
//! let nominal = chain.nominal_params(Vector3::new(0.02, 0.0, 0.1));
//! let mut truth = nominal.clone();
//! truth.set_base(&Vector3::new(0.5, 0.0, 0.0), &Vector3::new(0.0, 0.0, 0.3));
//! let robot = SimRobot {
//!     nominal: Urdf::baxter(), actual_text: String::new(), chain: chain.clone(),
//!     nominal_params: nominal.clone(), true_params: truth,
//! };
//! let sim = simulate(robot, &SimOptions { n_identify: 30, noise_m: 0.0, ..SimOptions::default() })
//!     .unwrap();
//! let mut opts = CalibrateOptions { method: Method::Lm, ..CalibrateOptions::default() };
//! opts.nonlinear.groups = vec![Group::Base, Group::Tool];
//! let cal = calibrate(&chain, &nominal, Some(&sim.identify), None, &opts).unwrap();
//! assert!(cal.lm.as_ref().unwrap().converged);
//! assert_eq!(cal.estimated.len(), 9);
//! assert!((cal.params.base_xyz().x - 0.5).abs() < 1e-9);
//! assert!((cal.params.base_rotation_vector().z - 0.3).abs() < 1e-9);
//! ```
//!
//! [`Group`]: crate::params::Group
//! [`EkfConfig`]: crate::calibrate::EkfConfig

use super::error::CalibError;
use super::identify::{
    analysis_subset, axis_priors, candidates, ident_options, param_priors, pose_sigmas,
    select_on_data,
};
use super::model::resolve_names;
use super::options::{CalibrateOptions, EkfPreset, Method, NonlinearOptions};
use super::relin::{relinearise, Fit};
use super::result::{
    Calibration, DownweightedPose, EkfSummary, LmLeg, LmSummary, Refit, WeakParam,
};
use crate::data::{PoseSet, SweepSet};
use crate::estimate::ekf::{self, EkfOptions};
use crate::estimate::lm::{self, LmOptions, Termination};
use crate::estimate::KfSettings;
use crate::model::{Chain, Params};
use crate::params::{fix_order, Registry, Selection, Unit};
use crate::problem::{
    AxisPrior, AxisPriors, Measurements, ParamPriors, PointMeasurements, PoseSteps, Problem,
};
use crate::report::Information;

/// The data of one nonlinear fit.
pub(super) struct Data<'a> {
    pub(super) chain: &'a Chain,
    pub(super) points: PointMeasurements<'a>,
    pub(super) priors: AxisPriors<'a>,
    pub(super) params: ParamPriors,
}

impl Data<'_> {
    fn problem(&self, start: &Params, kept: &[usize]) -> Result<Problem<'_>, CalibError> {
        let kinds: Vec<&dyn Measurements> = vec![&self.points, &self.priors, &self.params];
        Ok(Problem::new(self.chain, start, kept.to_vec(), kinds)?)
    }

    fn poses(&self) -> &PoseSet {
        self.points.poses()
    }
}

/// Runs `lm` or `ekf`, filling `out` (which starts at the nominal parameters).
pub(super) fn run(
    chain: &Chain,
    poses: &PoseSet,
    sweeps: Option<&SweepSet>,
    opts: &CalibrateOptions,
    out: &mut Calibration,
) -> Result<(), CalibError> {
    let nl = &opts.nonlinear;
    if !(nl.axis_min_std_rad.is_finite() && nl.axis_min_std_rad > 0.0) {
        return Err(CalibError::Invalid(format!(
            "the axis direction floor must be positive (rad), got {}",
            nl.axis_min_std_rad
        )));
    }
    let sigma = pose_sigmas(chain, poses, opts.sigma_m)?;
    let mut priors: Vec<AxisPrior> = Vec::new();
    if opts.method == Method::Lm && nl.use_sweeps {
        if let Some(s) = sweeps {
            let (measured, p) = axis_priors(chain, s, &opts.axis, nl.axis_min_std_rad)?;
            out.sweeps = measured.fits;
            out.skipped_sweeps = measured.skipped;
            out.unswept = measured.unswept;
            priors = p;
        }
    }
    let cands = candidates(&out.registry, nl)?;
    let compliance =
        super::compliance::model_in_use(chain, &out.registry, &out.nominal, &cands, nl)?;
    out.compliance = compliance.cloned();
    let data = Data {
        chain,
        points: PointMeasurements::new(poses, sigma).with_compliance(compliance),
        priors: AxisPriors::new(chain, &priors),
        params: param_priors(&out.registry, &out.nominal, &cands, nl),
    };
    let selection = select_on_data(
        chain,
        &out.registry,
        &super::compliance::analysis_point(chain, &out.nominal, &cands),
        &cands,
        &data.points,
        &data.priors,
        &data.params,
        &ident_options(nl),
    )?;
    let selection = super::compliance::explain_fixed(chain, selection);
    out.priors = nl.priors.clone();
    let last = match opts.method {
        Method::Ekf => {
            run_ekf(&data, &selection, nl, out)?;
            None
        }
        _ => run_lm(&data, &selection, nl, opts.sigma_fixed, out)?,
    };
    out.identifiability = Some(last.unwrap_or(selection));
    Ok(())
}

pub(super) fn lm_fit(
    data: &Data<'_>,
    start: &Params,
    kept: &[usize],
    nl: &NonlinearOptions,
    max_iterations: usize,
) -> Result<(Params, lm::LmReport), CalibError> {
    let problem = data.problem(start, kept)?;
    let lm_opts = LmOptions {
        max_iterations,
        loss: nl.loss,
        sigma: Some(1.0),
        rank_tol: nl.rank_tol,
        ..LmOptions::default()
    };
    let rep =
        lm::solve(&problem, &problem.select(start), &lm_opts).map_err(|e| CalibError::Lm {
            file: data.poses().file.clone(),
            source: e,
        })?;
    Ok((problem.full(rep.x.as_slice()), rep))
}

/// What [`check_solution`] found.
pub(super) struct SolutionCheck {
    at_solution: Option<Selection>,
    pub(super) poorly_determined: Vec<(String, f64)>,
    pub(super) weak: Vec<WeakParam>,
    pub(super) fixed: Vec<usize>,
}

impl SolutionCheck {
    /// What it fixed as not determined by the data (exact dependencies at the solution,
    /// standard errors above the bounds at the stated σ), not as weak: these do not
    /// depend on the residuals' scale.
    pub(super) fn undetermined(&self, registry: &Registry) -> Vec<usize> {
        self.fixed
            .iter()
            .copied()
            .filter(|&i| !self.weak.iter().any(|w| w.name == registry.params[i].name))
            .collect()
    }
}

/// The parameters the first solution `params` shows the data do not determine: exact
/// dependencies there (when LM found the Jacobian rank-deficient), parameters whose
/// standard error (stated σ) exceeds the bounds, and, unless [`WeakRule::keep`], weak
/// parameters (standard error with the a-posteriori σ, `sigma_scale` times the stated
/// one, above [`WeakRule::threshold`]; not those with a prior or freed by name), fixed
/// one at a time in [`fix_order`]. With `keep` the weak ones are only listed.
///
/// [`WeakRule::keep`]: crate::calibrate::WeakRule::keep
/// [`WeakRule::threshold`]: crate::calibrate::WeakRule::threshold
pub(super) fn check_solution(
    data: &Data<'_>,
    out: &Calibration,
    params: &Params,
    kept: &[usize],
    rank_deficient: bool,
    sigma_scale: f64,
    nl: &NonlinearOptions,
) -> Result<SolutionCheck, CalibError> {
    let reg = &out.registry;
    let mut at_solution = None;
    let mut remaining = kept.to_vec();
    if rank_deficient {
        let again = select_on_data(
            data.chain,
            reg,
            params,
            kept,
            &data.points,
            &data.priors,
            &data.params,
            &ident_options(nl),
        )?;
        remaining = again.kept.clone();
        at_solution = Some(again);
    }
    let info = information(data, params, kept)?;
    let order = fix_order(data.chain, kept);
    let freed = resolve_names(reg, &nl.free, "--free").map_err(CalibError::Invalid)?;
    let exempt = |i: usize| freed.contains(&i) || data.params.priors().iter().any(|p| p.0 == i);
    let mut poor = Vec::new();
    let mut weak = Vec::new();
    loop {
        let pos: Vec<usize> = remaining
            .iter()
            .filter_map(|i| kept.iter().position(|k| k == i))
            .collect();
        let se = info.std_errors(&pos, nl.rank_tol);
        let bound = |i: usize| match reg.params[i].unit {
            Unit::Metre => nl.max_std_m,
            Unit::Radian => nl.max_std_rad,
            Unit::RadianPerNewtonMetre | Unit::MetrePerNewton => nl.max_std_compliance,
            Unit::Kilogram => nl.max_std_payload_kg,
        };
        let se_of = |i: usize| remaining.iter().position(|r| *r == i).map(|k| se[k]);
        let undetermined = |i: usize| se_of(i).is_some_and(|s| s.is_nan() || s > bound(i));
        let is_weak = |i: usize| {
            !exempt(i)
                && se_of(i).is_some_and(|s| s * sigma_scale > nl.weak.threshold(reg.params[i].unit))
        };
        if let Some(i) = order.iter().copied().find(|&i| undetermined(i)) {
            let k = remaining.iter().position(|r| *r == i).unwrap_or(0);
            poor.push((reg.params[i].name.clone(), se[k]));
            remaining.remove(k);
        } else if nl.weak.keep {
            weak = order
                .iter()
                .copied()
                .filter(|&i| is_weak(i))
                .map(|i| WeakParam {
                    name: reg.params[i].name.clone(),
                    std_error: se_of(i).unwrap_or(f64::NAN) * sigma_scale,
                    threshold: nl.weak.threshold(reg.params[i].unit),
                    fixed: false,
                })
                .collect();
            break;
        } else if let Some(i) = order.iter().copied().find(|&i| is_weak(i)) {
            let k = remaining.iter().position(|r| *r == i).unwrap_or(0);
            weak.push(WeakParam {
                name: reg.params[i].name.clone(),
                std_error: se[k] * sigma_scale,
                threshold: nl.weak.threshold(reg.params[i].unit),
                fixed: true,
            });
            remaining.remove(k);
        } else {
            break;
        }
        if remaining.is_empty() {
            break;
        }
    }
    let fixed = kept
        .iter()
        .copied()
        .filter(|i| !remaining.contains(i))
        .collect();
    Ok(SolutionCheck {
        at_solution,
        poorly_determined: poor,
        weak,
        fixed,
    })
}

/// The information of the data at `at` for `kept`, from at most
/// [`crate::params::selection::ANALYSIS_MAX_POSES`] evenly spaced poses (their part
/// scaled to the full count) and every prior.
fn information(data: &Data<'_>, at: &Params, kept: &[usize]) -> Result<Information, CalibError> {
    let Some((sub, sigma, weight)) = analysis_subset(&data.points) else {
        let problem = data.problem(at, kept)?;
        return Ok(Information::of_problem(&problem, &at.select(kept)));
    };
    let points = PointMeasurements::new(&sub, sigma)
        .weighted(weight)
        .with_compliance(data.points.compliance());
    let kinds: Vec<&dyn Measurements> = vec![&points, &data.priors, &data.params];
    let problem = Problem::new(data.chain, at, kept.to_vec(), kinds)?;
    Ok(Information::of_problem(&problem, &at.select(kept)))
}

/// The weak rule's a-posteriori σ is at most this times the stated one: a larger
/// residual scale says the model misfits (another frame, a wrong chain), which more
/// fixed parameters would not cure.
pub(super) const WEAK_MAX_SCALE: f64 = 3.0;

/// Iterations of the first LM fit before the solution check (the rest of
/// [`NonlinearOptions::max_iterations`] continues it when the check fixes nothing).
const FIRST_FIT_ITERATIONS: usize = 30;

pub(super) fn leg(role: &str, rep: &lm::LmReport) -> LmLeg {
    LmLeg {
        role: role.to_string(),
        iterations: rep.iterations,
        jacobian_evaluations: rep.jacobian_evaluations,
        initial_cost: rep.initial_cost,
        cost: rep.cost,
        termination: rep.termination,
    }
}

/// A fit by [`fit_checked`].
pub(super) struct CheckedFit {
    pub(super) params: Params,
    pub(super) kept: Vec<usize>,
    pub(super) rep: lm::LmReport,
    pub(super) check: SolutionCheck,
    /// How the capped fit stopped, and its cost, when the check fixed something.
    pub(super) first: Option<(Termination, f64)>,
}

/// The roles of a checked fit's legs: the capped fit, its continuation, the refit.
pub(super) type Roles = [&'static str; 3];

const FIRST_ROLES: Roles = ["first", "continued", "refit"];

/// One LM fit of `kept` from `start` with its solution check, the rules of every
/// linearisation point: LM for at most [`FIRST_FIT_ITERATIONS`] (it only has to get
/// near the solution for the check: where the data do not determine a parameter LM can
/// wander in a flat valley for its whole budget), then [`check_solution`] there (the
/// weak rule at that fit's a-posteriori σ, unless `sigma_fixed`); if it fixes nothing,
/// the rest of the budget continues an unconverged fit, else LM fits again from
/// `start` without what it fixed. `None` when the check fixes every parameter. Appends
/// one leg per LM run to `legs`, named by `roles`.
#[allow(clippy::too_many_arguments)]
pub(super) fn fit_checked(
    data: &Data<'_>,
    out: &Calibration,
    start: &Params,
    kept: &[usize],
    sigma_fixed: bool,
    nl: &NonlinearOptions,
    roles: &Roles,
    legs: &mut Vec<LmLeg>,
) -> Result<Option<CheckedFit>, CalibError> {
    let mut kept = kept.to_vec();
    let first_cap = nl.max_iterations.min(FIRST_FIT_ITERATIONS);
    let (mut params, mut rep) = lm_fit(data, start, &kept, nl, first_cap)?;
    legs.push(leg(roles[0], &rep));
    // The a-posteriori σ of the fit, for the weak rule (1: σ trusted or unknown; at most
    // WEAK_MAX_SCALE times the stated σ, see crate::calibrate::model).
    let dof = rep.rows.saturating_sub(rep.rank);
    let scale = (2.0 * rep.cost / dof as f64).sqrt();
    let sigma_scale = if sigma_fixed || dof == 0 || !scale.is_finite() {
        1.0
    } else {
        scale.min(WEAK_MAX_SCALE)
    };
    let check = check_solution(
        data,
        out,
        &params,
        &kept,
        rep.rank_deficient,
        sigma_scale,
        nl,
    )?;
    let mut first = None;
    if check.fixed.is_empty() {
        let rest = nl.max_iterations - first_cap;
        if rep.termination == Termination::MaxIterations && rest > 0 {
            (params, rep) = lm_fit(data, &params, &kept, nl, rest)?;
            legs.push(leg(roles[1], &rep));
        }
    } else {
        kept.retain(|i| !check.fixed.contains(i));
        if kept.is_empty() {
            return Ok(None);
        }
        first = Some((rep.termination, rep.cost));
        (params, rep) = lm_fit(data, start, &kept, nl, nl.max_iterations)?;
        legs.push(leg(roles[2], &rep));
    }
    Ok(Some(CheckedFit {
        params,
        kept,
        rep,
        check,
        first,
    }))
}

fn run_lm(
    data: &Data<'_>,
    selection: &Selection,
    nl: &NonlinearOptions,
    sigma_fixed: bool,
    out: &mut Calibration,
) -> Result<Option<Selection>, CalibError> {
    let start = out.nominal.clone();
    let mut legs = Vec::new();
    let Some(f) = fit_checked(
        data,
        out,
        &start,
        &selection.kept,
        sigma_fixed,
        nl,
        &FIRST_ROLES,
        &mut legs,
    )?
    else {
        return Err(CalibError::Invalid(format!(
            "{}: the poses determine none of the selected parameters",
            data.poses().file
        )));
    };
    out.weak = f.check.weak.clone();
    let undetermined = f.check.undetermined(&out.registry);
    let refit = f.first.map(|first| Refit {
        first_termination: first.0,
        first_cost: first.1,
        at_solution: f.check.at_solution,
        poorly_determined: f.check.poorly_determined,
        weak: f
            .check
            .weak
            .iter()
            .map(|w| (w.name.clone(), w.std_error))
            .collect(),
        fixed: f.check.fixed,
    });
    let (params, kept, rep) = (f.params, f.kept, f.rep);
    let after_fit = refit.as_ref().map(|r| r.fixed.clone()).unwrap_or_default();
    let mut fit = Fit { params, kept, rep };
    let passes = relinearise(
        data,
        out,
        &selection.candidates,
        &undetermined,
        sigma_fixed,
        &mut fit,
        &mut legs,
        nl,
    )?;
    let Fit { params, kept, rep } = fit;
    if let Some(weak) = &passes.weak {
        out.weak = weak.clone();
    }
    let name = |i: &usize| out.registry.params[*i].name.clone();
    let pass_fixed: Option<Vec<String>> =
        passes.fixed.as_ref().map(|f| f.iter().map(name).collect());
    let held: Vec<String> = passes
        .fixed
        .iter()
        .flatten()
        .filter(|i| !after_fit.contains(i))
        .map(name)
        .collect();
    let poses = data.poses();
    let n_poses = poses.len();
    let kin = data.chain.kinematics(params.as_slice());
    let mut downweighted = Vec::new();
    let mut downweighted_axes = Vec::new();
    let priors = data.priors.priors();
    for &(b, weight) in &rep.downweighted {
        if b < n_poses {
            let p = kin.target_position(poses.joints(b), poses.target_of(b));
            downweighted.push(DownweightedPose {
                pose: b,
                line: poses.lines[b],
                residual_sigmas: (p - poses.measured[b]).norm() / data.points.sigma()[b],
                weight,
            });
        } else {
            let j = priors[b - n_poses].joint;
            downweighted_axes.push((data.chain.joints[j].name.clone(), weight));
        }
    }
    let dof_left = rep.rows.saturating_sub(rep.rank);
    out.lm = Some(LmSummary {
        termination: rep.termination,
        converged: rep.termination.converged(),
        iterations: legs.iter().map(|l| l.iterations).sum(),
        jacobian_evaluations: legs.iter().map(|l| l.jacobian_evaluations).sum(),
        initial_cost: legs[0].initial_cost,
        cost: rep.cost,
        legs,
        rows: rep.rows,
        rank: rep.rank,
        rank_deficient: rep.rank_deficient,
        residual_scale: if dof_left > 0 {
            (2.0 * rep.cost / dof_left as f64).sqrt()
        } else {
            f64::NAN
        },
        loss: nl.loss,
        downweighted,
        downweighted_axes,
        axis_priors: priors
            .iter()
            .map(|p| data.chain.joints[p.joint].name.clone())
            .collect(),
        refit,
        passes: passes.passes,
        pass_changes: passes.changes,
        held,
        pass_fixed,
    });
    out.params = params;
    out.estimated = kept;
    out.covariance = rep.covariance;
    Ok(passes.selection)
}

fn run_ekf(
    data: &Data<'_>,
    selection: &Selection,
    nl: &NonlinearOptions,
    out: &mut Calibration,
) -> Result<(), CalibError> {
    let cfg = nl.ekf;
    for (name, v) in [
        ("prior_std_m", cfg.prior_std_m),
        ("prior_std_rad", cfg.prior_std_rad),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(CalibError::Invalid(format!(
                "EKF {name} must be positive, got {v}"
            )));
        }
    }
    let kept = selection.kept.clone();
    let kinds: Vec<&dyn Measurements> = vec![&data.points];
    let problem = Problem::new(data.chain, &out.nominal, kept.clone(), kinds)?;
    let (settings, row_sigma) = match cfg.preset {
        EkfPreset::Statistical => {
            // The parameter priors (--prior), where given, are the filter's P0.
            let given = data.params.priors();
            let prior: Vec<f64> = kept
                .iter()
                .map(|&i| match given.iter().find(|p| p.0 == i) {
                    Some(p) => p.2,
                    None => match out.registry.params[i].unit {
                        Unit::Metre => cfg.prior_std_m,
                        Unit::Radian => cfg.prior_std_rad,
                        Unit::RadianPerNewtonMetre | Unit::MetrePerNewton => {
                            cfg.prior_std_compliance
                        }
                        Unit::Kilogram => cfg.prior_std_payload_kg,
                    },
                })
                .collect();
            (KfSettings::ekf_default(1.0, &prior), true)
        }
        EkfPreset::Paper => (KfSettings::paper(), false),
    };
    let model = PoseSteps {
        problem: &problem,
        points: &data.points,
        row_sigma,
    };
    let x0 = problem.select(&out.nominal);
    let r = ekf::run(&model, x0, &settings, &EkfOptions { passes: cfg.passes })?;
    let nis_mean = if r.nis.is_empty() {
        f64::NAN
    } else {
        r.nis.iter().sum::<f64>() / r.nis.len() as f64
    };
    out.params = problem.full(r.estimate.as_slice());
    out.estimated = kept;
    out.covariance = (cfg.preset == EkfPreset::Statistical).then_some(r.covariance);
    out.kf_history = Some(r.history);
    out.ekf = Some(EkfSummary {
        config: cfg,
        pass_changes: r.pass_changes,
        nis_mean,
    });
    Ok(())
}
