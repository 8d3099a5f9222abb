//! What a calibration produced.

use super::model::GroupPriors;
use super::options::{EkfConfig, Method};
use super::select::ModelSelection;
use crate::axis::{JointAxis, SweepFit};
use crate::estimate::lm::{Loss, Termination};
use crate::model::Params;
use crate::params::{Registry, Selection};
use nalgebra::{DMatrix, DVector, Isometry3};
use serde::{Deserialize, Serialize};

/// What a calibration produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// The method that ran.
    pub method: Method,
    /// The chain's parameter registry (names, groups and units of every slot).
    pub registry: Registry,
    /// The full parameter vectors before and after.
    pub nominal: Params,
    /// The estimate.
    pub params: Params,
    /// Full-vector indices of the parameters estimated from the poses.
    pub estimated: Vec<usize>,
    /// Covariance of the estimated parameters, when it is one (least squares, or the
    /// statistical filter).
    pub covariance: Option<DMatrix<f64>>,
    /// The filter's estimate of each estimated parameter after each pose
    /// (`estimated.len() × (poses + 1)`, column 0 the start).
    pub kf_history: Option<DMatrix<f64>>,
    /// One fit per usable sweep.
    pub sweeps: Vec<SweepFit>,
    /// The sweep groups that could not be used, and why (the rest was used).
    pub skipped_sweeps: Vec<crate::axis::SkippedSweep>,
    /// The measured axes and the orientations they gave (the axis methods).
    pub axes: Vec<JointAxis>,
    /// Revolute joints without a sweep: they keep their orientation.
    pub unswept: Vec<String>,
    /// `lm`, `ekf`: which selected parameters the data identify, which were fixed, why.
    pub identifiability: Option<Selection>,
    /// `lm`: iterations, termination, robust weights.
    pub lm: Option<LmSummary>,
    /// `ekf`: settings and passes.
    pub ekf: Option<EkfSummary>,
    /// `s = √(Σ_i ‖(p_i − z_i)/σ_i‖² / (3n − k))` on the identification poses at the
    /// estimate (`k` estimated parameters): the residuals' scale in units of the stated
    /// σ (≈ 1 when σ is right). `None` without poses or degrees of freedom.
    pub residual_scale: Option<f64>,
    /// Whether the statistics trust the stated σ (else they are scaled by
    /// `residual_scale`; see [`crate::calibrate::CalibrateOptions::sigma_fixed`]).
    pub sigma_fixed: bool,
    /// `lm`: the weak parameters of the first solution ([`crate::calibrate::model`]),
    /// fixed or (with `--keep-weak`) kept.
    pub weak: Vec<WeakParam>,
    /// The priors of a maximum a posteriori fit (`lm`, `ekf` with `--prior`).
    pub priors: Option<GroupPriors>,
    /// The cross-validated model choice (`--select cv`).
    pub model_selection: Option<ModelSelection>,
    /// The compliance model when the fit used it ([`crate::calibrate::compliance`]):
    /// then `params` holds the compliances and the payload mass.
    pub compliance: Option<crate::model::ComplianceModel>,
}

/// A weakly determined parameter ([`crate::calibrate::model`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WeakParam {
    /// Its name.
    pub name: String,
    /// Its standard error at the first solution, a-posteriori σ (m or rad).
    pub std_error: f64,
    /// The threshold it exceeded (m or rad).
    pub threshold: f64,
    /// Whether it was fixed at nominal (else kept, `--keep-weak`).
    pub fixed: bool,
}

impl Calibration {
    /// A calibration that has not estimated anything yet: the nominal parameters.
    pub fn at_nominal(method: Method, registry: Registry, nominal: &Params) -> Calibration {
        Calibration {
            method,
            registry,
            nominal: nominal.clone(),
            params: nominal.clone(),
            estimated: vec![],
            covariance: None,
            kf_history: None,
            sweeps: vec![],
            skipped_sweeps: vec![],
            axes: vec![],
            unswept: vec![],
            identifiability: None,
            lm: None,
            ekf: None,
            residual_scale: None,
            sigma_fixed: false,
            weak: vec![],
            priors: None,
            model_selection: None,
            compliance: None,
        }
    }

    /// The factor the statistics apply to the stated σ: 1 when σ is fixed or unknown,
    /// else [`Calibration::residual_scale`].
    pub fn sigma_scale(&self) -> f64 {
        match (self.sigma_fixed, self.residual_scale) {
            (false, Some(s)) if s.is_finite() && s > 0.0 => s,
            _ => 1.0,
        }
    }

    /// Standard errors of the estimated parameters, when known: `√diag` of
    /// [`Calibration::covariance`] (which is for the stated σ) times
    /// [`Calibration::sigma_scale`].
    pub fn std_errors(&self) -> Option<DVector<f64>> {
        let s = self.sigma_scale();
        self.covariance
            .as_ref()
            .map(|c| c.diagonal().map(|v| v.max(0.0).sqrt() * s))
    }

    /// Whether some base-frame parameter was estimated.
    pub fn base_estimated(&self) -> bool {
        self.estimated
            .iter()
            .any(|&i| self.registry.params[i].group == crate::params::Group::Base)
    }

    /// The estimated `world_from_base = Trans(b)·Exp(br)` (identity at nominal), when
    /// some base parameter was estimated.
    pub fn world_from_base(&self) -> Option<Isometry3<f64>> {
        self.base_estimated().then(|| self.params.world_from_base())
    }
}

/// A pose the robust loss down-weighted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DownweightedPose {
    /// Index in the poses file (0-based).
    pub pose: usize,
    /// Its line in the file.
    pub line: usize,
    /// `‖p − z‖ / σ` at the solution.
    pub residual_sigmas: f64,
    /// The loss's weight.
    pub weight: f64,
}

/// What LM did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LmSummary {
    /// How the (last) fit stopped.
    pub termination: Termination,
    /// Whether it converged.
    pub converged: bool,
    /// Trial steps of every leg of the fit together (a fit continued after the
    /// solution check is two legs; a refit adds the first fit's; see `legs`).
    pub iterations: usize,
    /// Jacobian passes of every leg together.
    pub jacobian_evaluations: usize,
    /// `½ Σ ρ(‖r_i‖²)` at the start (of the first leg) and at the solution (residuals
    /// in σ).
    pub initial_cost: f64,
    /// The cost at the solution.
    pub cost: f64,
    /// Each leg on its own, in order.
    #[serde(default)]
    pub legs: Vec<LmLeg>,
    /// Residual rows (3 per pose, 2 per axis prior).
    pub rows: usize,
    /// Numerical rank of the Jacobian at the solution.
    pub rank: usize,
    /// Whether that rank is below the number of estimated parameters.
    pub rank_deficient: bool,
    /// `√(2 cost / (rows − rank))`: the residuals' scale in units of the given σ.
    pub residual_scale: f64,
    /// The robust loss.
    pub loss: Loss,
    /// Poses the loss down-weighted.
    pub downweighted: Vec<DownweightedPose>,
    /// Axis priors the loss down-weighted: joint name and weight.
    pub downweighted_axes: Vec<(String, f64)>,
    /// Joints whose measured axis entered as a prior.
    pub axis_priors: Vec<String>,
    /// Set when the first solution showed parameters the data do not determine; the
    /// fit was then repeated from nominal without them.
    pub refit: Option<Refit>,
    /// Linearisation points of the fit: 1 for the first fit (with its continuation or
    /// refit), plus one per re-linearisation at the folded estimate
    /// ([`crate::calibrate::nonlinear`], "Re-linearisation"; at most 6).
    #[serde(default = "one")]
    pub passes: usize,
    /// Largest change of an estimated parameter (m or rad, in the re-based coordinates)
    /// in each re-linearisation pass, in order; the last is the correction that ended the
    /// loop.
    #[serde(default)]
    pub pass_changes: Vec<f64>,
    /// Parameters the solution check at the last accepted re-linearisation pass's
    /// solution fixed (not determined, or weak there) that the first fit's check did
    /// not; they are also in the report's `identifiability.fixed_after_fit`.
    #[serde(default)]
    pub held: Vec<String>,
    /// Everything the solution check at the last accepted re-linearisation pass fixed
    /// (`None`: no pass was accepted, the first fit's `refit.fixed` stands). The
    /// report's `identifiability.fixed_after_fit`.
    #[serde(default)]
    pub pass_fixed: Option<Vec<String>>,
}

fn one() -> usize {
    1
}

/// One run of the LM solver within a calibration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LmLeg {
    /// Why the leg ran: `first` (up to the solution check), `continued` (the rest of the
    /// iteration budget from where the first stopped), `refit` (from nominal, without
    /// the parameters the check fixed) or `relinearised` (from the estimate folded into
    /// the nominal frames, with the analysis repeated there).
    pub role: String,
    /// Trial steps.
    pub iterations: usize,
    /// Jacobian passes.
    pub jacobian_evaluations: usize,
    /// Cost at the start and at the end.
    pub initial_cost: f64,
    /// Cost at the end.
    pub cost: f64,
    /// How it stopped.
    pub termination: Termination,
}

/// Why the LM fit was repeated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Refit {
    /// How the first fit stopped, and its cost.
    pub first_termination: Termination,
    /// The first fit's cost.
    pub first_cost: f64,
    /// The analysis at the first solution, when its Jacobian was rank-deficient there.
    #[serde(skip_deserializing)]
    pub at_solution: Option<Selection>,
    /// Parameters whose standard error at the first solution exceeded
    /// [`crate::calibrate::NonlinearOptions::max_std_m`] /
    /// [`crate::calibrate::NonlinearOptions::max_std_rad`], in the order they were
    /// fixed (by [`crate::params::fix_order`]), with that standard error.
    pub poorly_determined: Vec<(String, f64)>,
    /// Weak parameters fixed ([`crate::calibrate::model`]): name and standard error
    /// (a-posteriori σ), in the order they were fixed.
    #[serde(default)]
    pub weak: Vec<(String, f64)>,
    /// Every parameter the refit fixed (full-vector indices).
    pub fixed: Vec<usize>,
}

/// What the EKF did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EkfSummary {
    /// The settings.
    pub config: EkfConfig,
    /// `‖x_pass − x_previous‖` per pass.
    pub pass_changes: Vec<f64>,
    /// Mean normalised innovation squared over the last pass (≈ 3 when `R` is right).
    pub nis_mean: f64,
}
