//! Re-linearisation of a converged LM fit at its estimate.
//!
//! **Why.** The identifiability analysis fixes parameters that are symmetries of the
//! data at the point it is done (nominal): an orientation error about a joint's own axis
//! and that joint's offset, say, against the next joint's tilt. For rotations these
//! symmetries hold only to first order: with the true frames tilted by tens of mrad the
//! fixed coordinates are no longer a slice of the symmetry, and the one fit stops short
//! of noise-free data (0.034 mm on the paper's twin). At nominal's special geometry
//! (parallel and intersecting axes) some directions are also exactly unidentifiable that
//! are only weakly so at the tilted truth.
//!
//! **What.** After a converged fit the estimate is folded into the nominal frames
//! ([`crate::model::rebase`]: each joint's nominal rotation becomes `R(rpy)·Exp(dphi)`,
//! its orientation error 0; translations, offsets, base, tool and compliances are
//! additive and keep their values), and the fit is done again there **by the first
//! fit's rules**: the identifiability analysis at the folded point chooses what is
//! estimated (over the same candidates, less what a solution check found undetermined),
//! LM runs for at most the first fit's capped iterations, the solution check at that
//! solution fixes what the data do not determine (standard error above the bounds at
//! the stated σ) or, unless `--keep-weak`, determine only weakly (at that pass's own
//! a-posteriori σ), and LM fits again from the folded point without it. What a check
//! finds undetermined stays fixed in later passes (it does not depend on the residuals);
//! what it finds weak is judged again at each pass's σ, so on noise-free data the
//! inflated σ of the first, inexact fit does not keep a parameter fixed.
//!
//! A pass ends the loop when it changed no estimated parameter by more than
//! [`STEP_TOL`] (m, rad; times the largest parameter when that exceeds 1), or lowered
//! the cost by no more than [`COST_TOL`] relative, or after [`MAX_PASSES`]
//! linearisations in all. The estimate, its covariance (transformed by
//! `∂dphi/∂dphi' = Jr(dphi)⁻¹·Jr(dphi')` per joint), the analysis and the check reported
//! are the last accepted pass's, in the user's coordinates (orientation errors relative
//! to the user's nominal rpy): a rotation coordinate the analysis fixed then changes by
//! the second-order amount the symmetry needs.
//!
//! A converged pass that does not lower χ² by more than the noise is discarded and ends
//! the loop: by more than [`SIGNIFICANT_CHI2`] units (in the smaller of the stated and
//! the previous fit's a-posteriori σ) plus one unit per parameter it estimates that the
//! previous fit did not (a parameter fitted to pure noise lowers χ² by one on average);
//! every pass counts when the previous fit is exact (to [`EXACT_SCALE`] of σ). The
//! previous fit, its analysis and its check then stand: on noisy data the
//! first-order-symmetry error is far below the noise, so the first fit is reported as
//! without re-linearisation.
//!
//! A pass whose LM does not converge is discarded (its legs stay in the summary) and
//! ends the loop: the result is the last converged fit.
//!
//! **When not.** No pass runs when the first fit did not converge, when no joint with a
//! nonzero orientation error has one of its three `dphi` fixed (folding changes nothing
//! then: translations and offsets are linear, a fully free rotation is only
//! re-parametrised), or when a parameter prior (`--prior`) is on an orientation error
//! (its mean is in the user's coordinates).

use super::compliance::{analysis_point, explain_fixed};
use super::error::CalibError;
use super::identify::{ident_options, select_on_data};
use super::nonlinear::{fit_checked, CheckedFit, Data, Roles};
use super::options::NonlinearOptions;
use super::result::{Calibration, LmLeg, WeakParam};
use crate::estimate::lm::LmReport;
use crate::model::rebase::{dphi_jacobian, rebase, to_user};
use crate::model::{Layout, Params};
use crate::params::{Registry, Selection};
use crate::problem::AxisPriors;
use nalgebra::DMatrix;

/// Most linearisation points of one LM calibration (the first fit included).
pub const MAX_PASSES: usize = 6;

/// A pass that changes no estimated parameter by more than this (m, rad; relative to
/// the largest parameter when that exceeds 1) ends the re-linearisation.
pub const STEP_TOL: f64 = 1e-12;

/// A pass that lowers the cost by no more than this fraction ends the re-linearisation.
pub const COST_TOL: f64 = 1e-12;

/// A pass is kept only when it lowers χ² (`2·cost`, in units of the smaller of the
/// stated σ and the previous fit's a-posteriori σ) by more than this, plus this again
/// for every parameter it estimates that the previous fit did not.
pub const SIGNIFICANT_CHI2: f64 = 1.0;

/// Residual scale (in units of the stated σ) below which a fit is exact: every pass
/// after it is kept.
pub const EXACT_SCALE: f64 = 1e-3;

/// A fixed orientation-error coordinate that a pass moves by at most this (rad) is
/// rounding, not the second-order change of a symmetry: it keeps its value.
pub const ROUNDING: f64 = 1e-13;

/// A fit: the full parameters (user's coordinates), the estimated slots, LM's report
/// (its covariance in the user's coordinates).
pub(super) struct Fit {
    pub params: Params,
    pub kept: Vec<usize>,
    pub rep: LmReport,
}

/// What the re-linearisation did.
pub(super) struct Passes {
    /// The analysis of the last accepted pass (`None`: none was accepted).
    pub selection: Option<Selection>,
    /// Linearisation points in all (1: the first fit only).
    pub passes: usize,
    /// Largest change of an estimated parameter in each pass after the first (SI).
    pub changes: Vec<f64>,
    /// What the solution check fixed at the last accepted pass's solution (undetermined
    /// or weak there); `None`: no pass was accepted, the first fit's check stands.
    pub fixed: Option<Vec<usize>>,
    /// The weak parameters that check found (fixed, or listed with `--keep-weak`).
    pub weak: Option<Vec<WeakParam>>,
}

/// `√(2 cost / (rows − rank))`: the residuals' scale in units of the stated σ.
fn scale_of(rep: &LmReport) -> f64 {
    let dof = rep.rows.saturating_sub(rep.rank).max(1);
    (2.0 * rep.cost / dof as f64).sqrt()
}

/// Whether a pass reaching `cost` with `added` parameters the fit `previous` did not
/// estimate improves on it by more than the noise: by more than
/// `SIGNIFICANT_CHI2 · (1 + added)` units of χ² in the smaller of the stated σ and the
/// previous fit's a-posteriori σ (`s² = 2 cost / (rows − rank)`): a parameter fitted to
/// pure noise lowers χ² by one unit on average. When the previous fit is exact
/// (`s ≤` [`EXACT_SCALE`]: noise-free data) there is no noise to be within, and every
/// pass is kept.
fn significant(previous: &LmReport, cost: f64, added: usize) -> bool {
    let s = scale_of(previous);
    let s2 = s * s;
    s <= EXACT_SCALE
        || previous.cost - cost > SIGNIFICANT_CHI2 * (1 + added) as f64 * s2.min(1.0) / 2.0
}

/// Whether folding `params` into the nominal frames would change a fit of `kept`: some
/// joint has a nonzero orientation error and one of its `dphi` slots is not estimated.
fn folding_matters(layout: Layout, params: &Params, kept: &[usize]) -> bool {
    (0..layout.n_joints).any(|j| {
        let s = layout.dphi(j);
        params.dphi(j) != nalgebra::Vector3::zeros() && (s..s + 3).any(|i| !kept.contains(&i))
    })
}

/// The covariance of the re-based coordinates `cov` (over `kept`) in the user's.
fn user_covariance(
    layout: Layout,
    user: &Params,
    rebased: &Params,
    kept: &[usize],
    cov: &DMatrix<f64>,
) -> DMatrix<f64> {
    let mut g = DMatrix::<f64>::identity(kept.len(), kept.len());
    for j in 0..layout.n_joints {
        let s = layout.dphi(j);
        let pos: Vec<Option<usize>> = (0..3)
            .map(|a| kept.iter().position(|&k| k == s + a))
            .collect();
        if pos.iter().all(Option::is_none) {
            continue;
        }
        let jac = dphi_jacobian(user, rebased, j);
        for a in 0..3 {
            for b in 0..3 {
                if let (Some(pa), Some(pb)) = (pos[a], pos[b]) {
                    g[(pa, pb)] = jac[(a, b)];
                }
            }
        }
    }
    &g * cov * g.transpose()
}

/// The legs of a pass: all `relinearised`.
const PASS_ROLES: Roles = ["relinearised"; 3];

/// Re-linearises `fit` (see the module docs) over `candidates`, less `undetermined` (what
/// the first fit's check found the data do not determine); appends one `relinearised`
/// leg per LM run to `legs`. Every pass follows the first fit's rules
/// at its folded point: the analysis chooses what is estimated, LM fits, the solution
/// check (its weak rule at that pass's a-posteriori σ, unless `sigma_fixed`) fixes
/// what the data do not determine there, and LM fits again without it.
#[allow(clippy::too_many_arguments)]
pub(super) fn relinearise(
    data: &Data<'_>,
    cal: &Calibration,
    candidates: &[usize],
    undetermined: &[usize],
    sigma_fixed: bool,
    fit: &mut Fit,
    legs: &mut Vec<LmLeg>,
    nl: &NonlinearOptions,
) -> Result<Passes, CalibError> {
    let layout = data.chain.layout();
    let registry: &Registry = &cal.registry;
    let mut out = Passes {
        selection: None,
        passes: 1,
        changes: Vec::new(),
        fixed: None,
        weak: None,
    };
    let on_rotation =
        data.params.priors().iter().any(|p| {
            (0..layout.n_joints).any(|j| (layout.dphi(j)..layout.dphi(j) + 3).contains(&p.0))
        });
    let first_converged = fit.rep.termination.converged();
    // What a check found the data do not determine stays fixed in later passes: the
    // folded point is the same solution, its standard errors at the stated σ the same.
    let mut held: Vec<usize> = undetermined.to_vec();
    while out.passes < MAX_PASSES
        && first_converged
        && !on_rotation
        && folding_matters(layout, &fit.params, &fit.kept)
    {
        let (chain, start) = rebase(data.chain, &fit.params);
        let rdata = Data {
            chain: &chain,
            points: data.points.clone(),
            priors: AxisPriors::new(&chain, data.priors.priors()),
            params: data.params.clone(),
        };
        let cands: Vec<usize> = candidates
            .iter()
            .copied()
            .filter(|i| !held.contains(i))
            .collect();
        let sel = select_on_data(
            &chain,
            registry,
            &analysis_point(&chain, &start, &cands),
            &cands,
            &rdata.points,
            &rdata.priors,
            &rdata.params,
            &ident_options(nl),
        )?;
        let sel = explain_fixed(&chain, sel);
        if sel.kept.is_empty() {
            break;
        }
        let Some(pass) = fit_checked(
            &rdata,
            cal,
            &start,
            &sel.kept,
            sigma_fixed,
            nl,
            &PASS_ROLES,
            legs,
        )?
        else {
            break;
        };
        let CheckedFit {
            params: p,
            kept,
            mut rep,
            check,
            ..
        } = pass;
        // A pass that does not converge (a near-symmetry the folded analysis left free)
        // is discarded: the last converged fit stands.
        if !rep.termination.converged() {
            break;
        }
        out.passes += 1;
        let change = kept
            .iter()
            .map(|&i| (p[i] - start[i]).abs())
            .fold(0.0, f64::max);
        out.changes.push(change);
        let added = kept.iter().filter(|i| !fit.kept.contains(i)).count();
        if !significant(&fit.rep, rep.cost, added) {
            // The pass's gain is within the noise: the previous fit, its analysis and
            // its check stand.
            break;
        }
        let previous_cost = fit.rep.cost;
        let scale = kept.iter().map(|&i| p[i].abs()).fold(1.0, f64::max);
        let mut user = to_user(data.chain, &chain, &p);
        // A fixed rotation coordinate the fold moved by no more than rounding (the rpy
        // round trip, the logarithm) keeps its previous value exactly.
        for j in 0..layout.n_joints {
            for i in layout.dphi(j)..layout.dphi(j) + 3 {
                if !kept.contains(&i) && (user[i] - fit.params[i]).abs() <= ROUNDING {
                    user[i] = fit.params[i];
                }
            }
        }
        if let Some(c) = rep.covariance.as_mut() {
            *c = user_covariance(layout, &user, &p, &kept, c);
        }
        *fit = Fit {
            params: user,
            kept,
            rep,
        };
        out.selection = Some(sel);
        // Fixed after this fit: what earlier checks held, and what this one fixed.
        let mut fixed = held.clone();
        fixed.extend(check.fixed.iter().filter(|i| !held.contains(i)));
        held.extend(check.undetermined(registry));
        out.fixed = Some(fixed);
        out.weak = Some(check.weak);
        if change <= STEP_TOL * scale || previous_cost - fit.rep.cost <= COST_TOL * previous_cost {
            break;
        }
    }
    Ok(out)
}
