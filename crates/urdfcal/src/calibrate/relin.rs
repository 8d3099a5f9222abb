//! Re-linearisation of a converged LM fit at its estimate.
//!
//! **Why.** The identifiability analysis fixes parameters that are symmetries of the
//! data at the point it is done (nominal): an orientation error about a joint's own axis
//! and that joint's offset, say, against the next joint's tilt. For rotations these
//! symmetries hold only to first order: with the true frames tilted by tens of mrad the
//! fixed coordinates are no longer a slice of the symmetry, and the one fit stops short
//! of noise-free data (0.034 mm on the paper's twin).
//!
//! **What.** After a converged fit the estimate is folded into the nominal frames
//! ([`crate::model::rebase`]: each joint's nominal rotation becomes `R(rpy)·Exp(dphi)`,
//! its orientation error 0; translations, offsets, base, tool and compliances are
//! additive and keep their values), the identifiability analysis is repeated there over
//! the same candidates (with the parameters the solution check fixed held fixed; one it
//! newly frees but finds near-unidentifiable is held, and the pass repeated, unless the
//! pass fits the data to [`EXACT_SCALE`] of σ), and
//! LM is run again from the folded point with the full iteration budget. A pass ends the
//! loop when it changed no estimated parameter by more than [`STEP_TOL`] (m, rad; times
//! the largest parameter when that exceeds 1), or lowered the cost by no more than
//! [`COST_TOL`] relative, or after [`MAX_PASSES`] linearisations in all. The estimate,
//! its covariance (transformed by `∂dphi/∂dphi' = Jr(dphi)⁻¹·Jr(dphi')` per joint) and
//! the analysis reported are the last pass's, in the user's coordinates (orientation
//! errors relative to the user's nominal rpy): a rotation coordinate the analysis fixed
//! then changes by the second-order amount the symmetry needs.
//!
//! A converged pass that does not lower the cost by more than the noise
//! ([`SIGNIFICANT_CHI2`] units of χ² in the smaller of the stated and the previous
//! fit's a-posteriori σ; unless the previous fit is exact, to [`EXACT_SCALE`] of σ) is
//! discarded too and ends the loop: the previous fit, its
//! analysis and its held list stand. On noisy data the first-order-symmetry error is
//! far below the noise, so the first fit is reported as without re-linearisation.
//!
//! A pass whose LM does not converge is discarded (its leg stays in the summary) and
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
use super::nonlinear::{check_solution, leg, lm_fit, Data, WEAK_MAX_SCALE};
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
/// stated σ and the previous fit's a-posteriori σ) by more than this.
pub const SIGNIFICANT_CHI2: f64 = 1.0;

/// Iterations of a trial pass (one that frees a near-unidentifiable parameter).
pub const TRIAL_ITERATIONS: usize = 30;

/// Residual scale (in units of the stated σ) below which a pass fits the data exactly
/// enough to keep a newly freed near-unidentifiable parameter.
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
    /// The analysis of the last pass (`None`: no pass ran).
    pub selection: Option<Selection>,
    /// Linearisation points in all (1: the first fit only).
    pub passes: usize,
    /// Largest change of an estimated parameter in each pass after the first (SI).
    pub changes: Vec<f64>,
    /// Parameters a pass's analysis freed that it found near-unidentifiable, or that
    /// the solution check then held fixed (undetermined or weak there).
    pub held: Vec<usize>,
    /// The weak ones of `held`.
    pub weak: Vec<WeakParam>,
}

/// `√(2 cost / (rows − rank))`: the residuals' scale in units of the stated σ.
fn scale_of(rep: &LmReport) -> f64 {
    let dof = rep.rows.saturating_sub(rep.rank).max(1);
    (2.0 * rep.cost / dof as f64).sqrt()
}

/// Whether a pass reaching `cost` improves on the fit `previous` by more than the
/// noise: by more than [`SIGNIFICANT_CHI2`] units of χ² in the smaller of the stated σ
/// and the previous fit's a-posteriori σ (`s² = 2 cost / (rows − rank)`):
/// `previous.cost − cost > SIGNIFICANT_CHI2 · min(1, s²) / 2` (see the module docs).
/// When the previous fit is exact (`s ≤` [`EXACT_SCALE`]: noise-free data) there is no
/// noise to be within, and every pass is kept.
fn significant(previous: &LmReport, cost: f64) -> bool {
    let dof = previous.rows.saturating_sub(previous.rank).max(1);
    let s2 = 2.0 * previous.cost / dof as f64;
    s2 <= EXACT_SCALE * EXACT_SCALE || previous.cost - cost > SIGNIFICANT_CHI2 * s2.min(1.0) / 2.0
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

/// Re-linearises `fit` (see the module docs) over `candidates`, holding `after_fit` (the
/// solution check's fixes) fixed; appends one `relinearised` leg per pass to `legs`.
/// A parameter a pass's analysis frees that the first fit did not estimate goes
/// through the solution check at that pass's solution, when that pass converged (the weak rule's a-posteriori σ
/// that pass's, unless `sigma_fixed`); if the check fixes it, the pass is repeated
/// without it.
#[allow(clippy::too_many_arguments)]
pub(super) fn relinearise(
    data: &Data<'_>,
    cal: &Calibration,
    candidates: &[usize],
    after_fit: &[usize],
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
        held: Vec::new(),
        weak: Vec::new(),
    };
    let first_kept = fit.kept.clone();
    let mut after_fit = after_fit.to_vec();
    let on_rotation =
        data.params.priors().iter().any(|p| {
            (0..layout.n_joints).any(|j| (layout.dphi(j)..layout.dphi(j) + 3).contains(&p.0))
        });
    let first_converged = fit.rep.termination.converged();
    // What the last accepted fit was reported with: an insignificant pass restores it.
    let mut accepted_held = (out.held.clone(), out.weak.clone());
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
        // The analysis at the folded point. A parameter it newly frees (the first fit
        // did not estimate it) but finds near-unidentifiable (a tool point just off
        // w2's axis in noise) is kept only if this pass then fits the data to
        // [`EXACT_SCALE`] of σ; else it is held and the pass repeated without it.
        let cands: Vec<usize> = candidates
            .iter()
            .copied()
            .filter(|i| !out.held.contains(i))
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
        let near: Vec<usize> = sel
            .report
            .near_unidentifiable
            .iter()
            .filter_map(|n| registry.index_of(&n.name))
            .filter(|i| !first_kept.contains(i) && !after_fit.contains(i) && sel.kept.contains(i))
            .collect();
        let sel = explain_fixed(&chain, sel);
        let mut kept: Vec<usize> = sel
            .kept
            .iter()
            .copied()
            .filter(|i| !after_fit.contains(i))
            .collect();
        if kept.is_empty() {
            break;
        }
        // With such a parameter the pass is a trial of at most TRIAL_ITERATIONS.
        let budget = if near.is_empty() {
            nl.max_iterations
        } else {
            nl.max_iterations.min(TRIAL_ITERATIONS)
        };
        let (mut p, mut rep) = lm_fit(&rdata, &start, &kept, nl, budget)?;
        legs.push(leg("relinearised", &rep));
        if !near.is_empty() {
            let scale = scale_of(&rep);
            if scale.is_nan() || scale > EXACT_SCALE {
                out.held.extend(&near);
                after_fit.extend(&near);
                out.passes += 1;
                out.changes.push(0.0);
                continue;
            }
        }
        if rep.termination.converged() && kept.iter().any(|i| !first_kept.contains(i)) {
            let dof = rep.rows.saturating_sub(rep.rank);
            let scale = (2.0 * rep.cost / dof as f64).sqrt();
            let sigma_scale = if sigma_fixed || dof == 0 || !scale.is_finite() {
                1.0
            } else {
                scale.min(WEAK_MAX_SCALE)
            };
            let check =
                check_solution(&rdata, cal, &p, &kept, rep.rank_deficient, sigma_scale, nl)?;
            let held: Vec<usize> = check
                .fixed
                .iter()
                .copied()
                .filter(|i| !first_kept.contains(i))
                .collect();
            if !held.is_empty() {
                kept.retain(|i| !held.contains(i));
                out.weak.extend(
                    check
                        .weak
                        .into_iter()
                        .filter(|w| held.iter().any(|&i| registry.params[i].name == w.name)),
                );
                after_fit.extend(&held);
                out.held.extend(&held);
                if kept.is_empty() {
                    break;
                }
                (p, rep) = lm_fit(&rdata, &start, &kept, nl, nl.max_iterations)?;
                legs.push(leg("relinearised", &rep));
            }
        }
        // A pass that does not converge (a near-symmetry the folded analysis left free)
        // is discarded: the last converged fit stands.
        if !rep.termination.converged() {
            break;
        }
        out.passes += 1;
        let previous_cost = fit.rep.cost;
        if !significant(&fit.rep, rep.cost) {
            // The pass's gain is within the noise: the previous fit (and its analysis)
            // stands, the parameters this pass held are not reported.
            out.changes.push(
                kept.iter()
                    .map(|&i| (p[i] - start[i]).abs())
                    .fold(0.0, f64::max),
            );
            (out.held, out.weak) = accepted_held;
            break;
        }
        let change = kept
            .iter()
            .map(|&i| (p[i] - start[i]).abs())
            .fold(0.0, f64::max);
        let scale = kept.iter().map(|&i| p[i].abs()).fold(1.0, f64::max);
        out.changes.push(change);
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
        accepted_held = (out.held.clone(), out.weak.clone());
        if change <= STEP_TOL * scale || previous_cost - fit.rep.cost <= COST_TOL * previous_cost {
            break;
        }
    }
    Ok(out)
}
