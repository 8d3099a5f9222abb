//! Levenberg–Marquardt on an analytic Jacobian, streamed block by block.
//!
//! Minimises `cost(x) = ½ Σ_i σ² ρ(‖r_i(x)‖² / σ²)` over blocks `i` (one block per pose,
//! typically 3 rows); with [`Loss::None`] this is `½ ‖r(x)‖²`.
//!
//! **Linear algebra.** Each iteration streams all blocks once, folding their weighted rows
//! `[√w_i J_i | √w_i r_i]` into an `(n+1) x (n+1)` triangular factor by Householder
//! reflections (chunks of 256 rows, see `triangle.rs`). The Jacobian is never stored
//! whole and the normal equations are never formed, so the accuracy is that of a QR of
//! `J` (condition number `κ(J)`, not `κ(J)²`) and memory is `O(n²)` plus one weight per
//! block. Large problems are evaluated in parallel in fixed segments of 1024 blocks whose
//! factors are merged in order, so results do not depend on the number of threads.
//!
//! **Step.** Moré's scaled trust region (MINPACK's `lmder`/`lmpar`): with `D_k` the
//! running maximum of the column norms of `J`, the step solves
//! `min ‖R p + z‖² + λ ‖D p‖²` with `λ = 0` when the Gauss–Newton step lies in the radius
//! `Δ`, else `λ` such that `‖D p‖ ≈ Δ`. The ratio `ρ = actual / predicted` reduction drives
//! `Δ` (halved or less when `ρ < ¼`, set to `2‖D p‖` when `ρ > ¾` or `λ = 0`), and steps
//! with `ρ < 10⁻⁴` are rejected. Trial points need residuals only; the Jacobian is
//! evaluated once per accepted step. The scaling makes the iterates invariant to the units
//! of the parameters.
//!
//! **Robust loss (iteratively reweighted steps).** At the current `x` every block gets the
//! weight `w_i = ρ'(s_i)` (`s_i = ‖r_i‖²/σ²`, see [`Loss`]), and the step is the LM step of
//! the weighted least-squares model `½ Σ w_i ‖r_i + J_i p‖²`. Steps are accepted on the
//! true robust cost, and the weights are recomputed at every accepted point. For concave
//! `ρ` (Huber, Cauchy) the model majorises the robust cost, and at convergence
//! `Σ w_i J_iᵀ r_i = 0`, which is the stationarity condition of the robust cost itself.
//! The report lists the blocks beyond the threshold (`‖r_i‖/σ > k`) with their weights.
//!
//! **Covariance.** At the solution `Cov = σ² (JᵀWJ)⁻¹` from the final factor (see
//! `covariance.rs`), `σ` given in [`LmOptions::sigma`] or estimated as
//! `‖√W r‖ / √(m − rank)`; the rank comes from the SVD of the column-scaled `R`.
//!
//! ```
//! use nalgebra::{DMatrixViewMut, DVector, DVectorViewMut};
//! use urdfcal::estimate::lm::{solve, LeastSquaresProblem, LmOptions};
//!
//! /// Fit `y = a exp(b t)` to points `(t, y)`, one row per block.
//! struct Exp(Vec<(f64, f64)>);
//! impl LeastSquaresProblem for Exp {
//!     fn n_params(&self) -> usize { 2 }
//!     fn n_blocks(&self) -> usize { self.0.len() }
//!     fn block_rows(&self, _: usize) -> usize { 1 }
//!     fn eval_block(&self, x: &DVector<f64>, i: usize, mut r: DVectorViewMut<'_, f64>,
//!                   jac: Option<DMatrixViewMut<'_, f64>>) {
//!         let (t, y) = self.0[i];
//!         let e = (x[1] * t).exp();
//!         r[0] = x[0] * e - y;
//!         if let Some(mut j) = jac {
//!             j[(0, 0)] = e;
//!             j[(0, 1)] = x[0] * t * e;
//!         }
//!     }
//! }
//! let data = (0..10).map(|i| { let t = 0.1 * i as f64; (t, 2.0 * (-1.5 * t).exp()) }).collect();
//! let report = solve(&Exp(data), &DVector::from_vec(vec![1.0, 0.0]), &LmOptions::default()).unwrap();
//! assert!(report.termination.converged());
//! assert!((report.x[0] - 2.0).abs() < 1e-10 && (report.x[1] + 1.5).abs() < 1e-10);
//! ```

mod covariance;
mod loss;
mod passes;
mod step;
mod triangle;

pub use loss::Loss;

use nalgebra::{DMatrix, DMatrixViewMut, DVector, DVectorViewMut};
use passes::{cost_pass, jacobian_pass, Layout, Weighting};
use serde::Serialize;
use step::{lm_step, Upper};

/// A least-squares problem given as blocks of residual rows.
///
/// The solver asks for one block at a time and folds it into a small factor right away,
/// so memory stays linear in the number of blocks and nothing is allocated per block.
/// `eval_block` is called from several threads at once for large problems (hence `Sync`).
pub trait LeastSquaresProblem: Sync {
    /// Number of parameters `n` (length of `x`).
    fn n_params(&self) -> usize;
    /// Number of blocks (e.g. poses).
    fn n_blocks(&self) -> usize;
    /// Rows of block `block` (e.g. 3 for a measured point). Must not change during a solve.
    fn block_rows(&self, block: usize) -> usize;
    /// Write the residual `r` (`rows` entries) of `block` at `x` and, when `jac` is `Some`,
    /// its Jacobian `∂r/∂x` (`rows x n`). Both arrive filled with zeros.
    fn eval_block(
        &self,
        x: &DVector<f64>,
        block: usize,
        r: DVectorViewMut<'_, f64>,
        jac: Option<DMatrixViewMut<'_, f64>>,
    );
}

/// Options of [`solve`]. Each field's default is stated in its doc.
#[derive(Debug, Clone, Serialize)]
pub struct LmOptions {
    /// Maximum number of trial steps (each costs one residual pass; accepted ones also a
    /// Jacobian pass). Default `100`.
    pub max_iterations: usize,
    /// Converged ([`Termination::SmallCostChange`]) when both the actual and the predicted
    /// relative reduction of the cost are below this. Default `1e-12`.
    pub ftol: f64,
    /// Converged ([`Termination::SmallStep`]) when the trust radius falls below
    /// `xtol · ‖D x‖` (relative change of the scaled parameters). Default `1e-12`.
    pub xtol: f64,
    /// Converged ([`Termination::SmallGradient`]) when every column of `J` is within
    /// `gtol` of orthogonal to the residual: `max_k |J_kᵀ r| / (‖J_k‖ ‖r‖) ≤ gtol`.
    /// Default `1e-12`.
    pub gtol: f64,
    /// Initial trust radius as a multiple of `‖D x₀‖` (or absolute if `x₀ = 0`). Default `100`.
    pub initial_step_bound: f64,
    /// Robust loss per block. Default [`Loss::None`].
    pub loss: Loss,
    /// Standard deviation of one residual component. Scales the robust loss
    /// (`u_i = ‖r_i‖/σ`; with `None` the loss uses `σ = 1`, i.e. residuals already in
    /// standard deviations) and the covariance (with `None` it is estimated from the
    /// residuals at the solution). Default `None`.
    pub sigma: Option<f64>,
    /// Relative threshold of the numerical rank: singular values of the column-scaled
    /// Jacobian `≤ rank_tol · σ_max` count as zero. Default `1e-8` (see
    /// [`crate::params::identifiability`] for why).
    pub rank_tol: f64,
}

impl Default for LmOptions {
    fn default() -> Self {
        Self {
            max_iterations: 100,
            ftol: 1e-12,
            xtol: 1e-12,
            gtol: 1e-12,
            initial_step_bound: 100.0,
            loss: Loss::None,
            sigma: None,
            rank_tol: 1e-8,
        }
    }
}

/// Why the solver stopped. Not converging is a result, not an error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[non_exhaustive]
pub enum Termination {
    /// Converged: the trust radius fell below `xtol · ‖D x‖`.
    SmallStep,
    /// Converged: the gradient is orthogonal to the Jacobian's columns within `gtol`
    /// (includes a zero residual).
    SmallGradient,
    /// Converged: actual and predicted relative cost reductions below `ftol`.
    SmallCostChange,
    /// Stopped after `max_iterations` trial steps.
    MaxIterations,
    /// No further reduction possible at machine precision, tolerances not met (they are
    /// probably too small for this problem).
    NoProgress,
    /// No finite step could be computed (the damped system was singular).
    Singular,
}

impl Termination {
    /// One of the three convergence tests was met.
    pub fn converged(&self) -> bool {
        matches!(
            self,
            Termination::SmallStep | Termination::SmallGradient | Termination::SmallCostChange
        )
    }
}

/// One trial step.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct IterationRecord {
    /// Cost at the trial point (`+∞` if a residual was not finite there).
    pub cost: f64,
    /// Damping `λ` of the step (0 for a Gauss–Newton step).
    pub lambda: f64,
    /// Scaled step length `‖D p‖`.
    pub step_norm: f64,
    /// Trust radius after the update.
    pub radius: f64,
    /// Actual / predicted reduction.
    pub ratio: f64,
    /// The step was taken.
    pub accepted: bool,
}

/// Where σ in the covariance came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum SigmaSource {
    /// [`LmOptions::sigma`].
    Given,
    /// `‖√W r‖ / √(m − rank)` at the solution.
    Estimated,
    /// Not available (no more rows than the rank).
    Unavailable,
}

/// Result of [`solve`].
#[derive(Debug, Clone, Serialize)]
pub struct LmReport {
    /// The last accepted iterate.
    pub x: DVector<f64>,
    /// Cost at `x`: `½ Σ σ²ρ(‖r_i‖²/σ²)` (`½‖r‖²` without a robust loss).
    pub cost: f64,
    /// Cost at the start.
    pub initial_cost: f64,
    /// Trial steps taken.
    pub iterations: usize,
    /// Residual-only passes over all blocks (one per trial step).
    pub evaluations: usize,
    /// Residual + Jacobian passes (the start and every accepted step).
    pub jacobian_evaluations: usize,
    /// Why the solver stopped.
    pub termination: Termination,
    /// One record per trial step.
    pub history: Vec<IterationRecord>,
    /// Residual rows `m`.
    pub rows: usize,
    /// Blocks.
    pub blocks: usize,
    /// σ used for the covariance.
    pub sigma: Option<f64>,
    /// Whether `sigma` was given, estimated or is unavailable.
    pub sigma_source: SigmaSource,
    /// `σ² (JᵀWJ)⁻¹` at `x` (pseudo-inverse when rank-deficient); `None` without σ.
    pub covariance: Option<DMatrix<f64>>,
    /// Square roots of the covariance's diagonal.
    pub standard_errors: Option<DVector<f64>>,
    /// Singular values of the column-scaled `√W J` at `x`, descending.
    pub singular_values: Vec<f64>,
    /// Numerical rank (see [`LmOptions::rank_tol`]).
    pub rank: usize,
    /// `rank < n`: some parameters are not identifiable; the covariance is then a
    /// pseudo-inverse and says nothing about the null-space directions.
    pub rank_deficient: bool,
    /// Robust weight of every block at `x` (all 1 without a robust loss).
    pub weights: Vec<f64>,
    /// Blocks beyond the loss threshold (`‖r_i‖/σ > k`), with their weights, by index.
    pub downweighted: Vec<(usize, f64)>,
}

/// Errors of [`solve`]: bad input, not failure to converge.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LmError {
    /// [`LeastSquaresProblem::n_params`] is 0.
    #[error("the problem has no parameters")]
    NoParameters,
    /// The start vector's length is not the number of parameters.
    #[error("the start vector has {got} entries but the problem has {expected} parameters")]
    DimensionMismatch {
        /// Number of parameters of the problem.
        expected: usize,
        /// Length of the start vector.
        got: usize,
    },
    /// The start vector contains NaN or an infinity.
    #[error("start vector entry {index} is not finite ({value})")]
    NonFiniteStart {
        /// Index of the entry.
        index: usize,
        /// The entry.
        value: f64,
    },
    /// A residual or Jacobian entry is not finite where the Jacobian is evaluated (the
    /// start or an accepted point; at a trial point a non-finite residual only rejects
    /// the step).
    #[error("block {block}, row {row}: {what} is not finite")]
    NonFinite {
        /// Block (0-based).
        block: usize,
        /// Row within the block (0-based).
        row: usize,
        /// `residual` or `Jacobian column <k>`.
        what: String,
    },
    /// A field of [`LmOptions`] (or the loss threshold) is out of range.
    #[error("invalid option {name} = {value}: {reason}")]
    InvalidOption {
        /// Field name, e.g. `ftol` or `loss threshold`.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The accepted range, e.g. `must be finite and positive`.
        reason: &'static str,
    },
}

fn check_options(o: &LmOptions) -> Result<(), LmError> {
    let bad = |name, value, reason| {
        Err(LmError::InvalidOption {
            name,
            value,
            reason,
        })
    };
    for (name, v) in [("ftol", o.ftol), ("xtol", o.xtol), ("gtol", o.gtol)] {
        if !(v >= 0.0 && v.is_finite()) {
            return bad(name, v, "must be finite and non-negative");
        }
    }
    if !(o.initial_step_bound > 0.0 && o.initial_step_bound.is_finite()) {
        return bad(
            "initial_step_bound",
            o.initial_step_bound,
            "must be finite and positive",
        );
    }
    if !(o.rank_tol > 0.0 && o.rank_tol < 1.0) {
        return bad("rank_tol", o.rank_tol, "must lie in (0, 1)");
    }
    if let Some(s) = o.sigma {
        if !(s > 0.0 && s.is_finite()) {
            return bad("sigma", s, "must be finite and positive");
        }
    }
    if let Some(k) = o.loss.threshold() {
        if !(k > 0.0 && k.is_finite()) {
            return bad("loss threshold", k, "must be finite and positive");
        }
    }
    Ok(())
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|v| v * v).sum::<f64>().sqrt()
}

fn scaled_norm(d: &[f64], x: &DVector<f64>) -> f64 {
    d.iter()
        .zip(x.iter())
        .map(|(d, x)| (d * x).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Minimise the problem's cost from `x0`.
///
/// Errors only on invalid input (dimensions, options, non-finite values at `x0` or in a
/// Jacobian); every way of stopping is reported in [`LmReport::termination`].
pub fn solve<P: LeastSquaresProblem + ?Sized>(
    problem: &P,
    x0: &DVector<f64>,
    opts: &LmOptions,
) -> Result<LmReport, LmError> {
    check_options(opts)?;
    let n = problem.n_params();
    if n == 0 {
        return Err(LmError::NoParameters);
    }
    if x0.len() != n {
        return Err(LmError::DimensionMismatch {
            expected: n,
            got: x0.len(),
        });
    }
    if let Some((index, value)) = x0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(LmError::NonFiniteStart {
            index,
            value: *value,
        });
    }
    let n_blocks = problem.n_blocks();
    let (mut rows, mut max_block_rows) = (0, 0);
    for b in 0..n_blocks {
        let r = problem.block_rows(b);
        rows += r;
        max_block_rows = max_block_rows.max(r);
    }
    let layout = Layout {
        n,
        n_blocks,
        max_block_rows,
    };
    let weighting = Weighting {
        loss: opts.loss,
        sigma: opts.sigma.unwrap_or(1.0),
    };
    let eps = f64::EPSILON;

    let mut x = x0.clone();
    let mut weights = vec![1.0; n_blocks];
    let mut pass = jacobian_pass(problem, &x, &layout, weighting, &mut weights)?;
    let mut jacobian_evaluations = 1;
    let mut evaluations = 0;
    let initial_cost = pass.cost;
    let mut diag = vec![0.0; n];
    let mut delta = 0.0;
    let mut lambda = 0.0;
    let mut iterations = 0;
    let mut history = Vec::new();
    let mut first = true;

    let termination = 'outer: loop {
        let cost = pass.cost;
        let r = Upper::of(&pass.tri);
        let colnorms: Vec<f64> = (0..n).map(|k| norm(pass.tri.r_col(k))).collect();
        for k in 0..n {
            if first {
                diag[k] = if colnorms[k] > 0.0 { colnorms[k] } else { 1.0 };
            } else {
                diag[k] = diag[k].max(colnorms[k]);
            }
        }
        let mut xnorm = scaled_norm(&diag, &x);
        if first {
            delta = opts.initial_step_bound * if xnorm > 0.0 { xnorm } else { 1.0 };
        }

        // Gradient test on the weighted linearisation: g = Rᵀ z.
        let z = pass.tri.z();
        let fnorm_w = (norm(z).powi(2) + pass.tri.rho().powi(2)).sqrt();
        let g = r.tr_mul(z);
        let gnorm = if fnorm_w == 0.0 {
            0.0
        } else {
            (0..n)
                .filter(|&k| colnorms[k] > 0.0)
                .map(|k| (g[k] / (colnorms[k] * fnorm_w)).abs())
                .fold(0.0, f64::max)
        };
        if gnorm <= opts.gtol || cost == 0.0 {
            break Termination::SmallGradient;
        }

        loop {
            if iterations >= opts.max_iterations {
                break 'outer Termination::MaxIterations;
            }
            let Some(step) = lm_step(&pass.tri, &r, &diag, delta, lambda) else {
                break 'outer Termination::Singular;
            };
            lambda = step.lambda;
            let p = DVector::from_vec(step.p);
            let pnorm = scaled_norm(&diag, &p);
            if first {
                delta = delta.min(pnorm);
                first = false;
            }
            let x1 = &x + &p;
            let cost1 = cost_pass(problem, &x1, &layout, weighting);
            evaluations += 1;
            iterations += 1;

            let actred = if cost1.is_finite() && cost1 < 100.0 * cost {
                1.0 - cost1 / cost
            } else {
                -1.0
            };
            let rp = norm(&r.mul(p.as_slice()));
            let t1 = rp * rp / (2.0 * cost);
            let t2 = lambda * pnorm * pnorm / (2.0 * cost);
            let prered = t1 + 2.0 * t2;
            let dirder = -(t1 + t2);
            let ratio = if prered != 0.0 { actred / prered } else { 0.0 };

            if ratio <= 0.25 {
                let mut temp = if actred >= 0.0 {
                    0.5
                } else {
                    0.5 * dirder / (dirder + 0.5 * actred)
                };
                if cost1 >= 100.0 * cost || !cost1.is_finite() || temp.is_nan() || temp < 0.1 {
                    temp = 0.1;
                }
                delta = temp * delta.min(pnorm / 0.1);
                lambda /= temp;
            } else if lambda == 0.0 || ratio >= 0.75 {
                delta = pnorm / 0.5;
                lambda *= 0.5;
            }
            let accepted = ratio >= 1e-4;
            history.push(IterationRecord {
                cost: cost1,
                lambda: step.lambda,
                step_norm: pnorm,
                radius: delta,
                ratio,
                accepted,
            });
            if accepted {
                x = x1;
                xnorm = scaled_norm(&diag, &x);
            }
            let reason = if actred.abs() <= opts.ftol && prered <= opts.ftol && ratio <= 2.0 {
                Some(Termination::SmallCostChange)
            } else if delta <= opts.xtol * xnorm {
                Some(Termination::SmallStep)
            } else if (actred.abs() <= eps && prered <= eps && ratio <= 2.0) || delta <= eps * xnorm
            {
                Some(Termination::NoProgress)
            } else {
                None
            };
            if accepted {
                pass = jacobian_pass(problem, &x, &layout, weighting, &mut weights)?;
                jacobian_evaluations += 1;
            }
            if let Some(reason) = reason {
                break 'outer reason;
            }
            if accepted {
                break;
            }
        }
    };

    let sol = covariance::analyse(&pass.tri, rows, opts.sigma, opts.rank_tol);
    let sigma_source = match (opts.sigma, sol.sigma) {
        (Some(_), _) => SigmaSource::Given,
        (None, Some(_)) => SigmaSource::Estimated,
        (None, None) => SigmaSource::Unavailable,
    };
    let standard_errors = sol
        .covariance
        .as_ref()
        .map(|c| DVector::from_iterator(n, (0..n).map(|i| c[(i, i)].max(0.0).sqrt())));
    // Beyond the threshold `k`: Huber weight < 1, Cauchy weight < ½.
    let limit = match opts.loss {
        Loss::None => 0.0,
        Loss::Huber(_) => 1.0,
        Loss::Cauchy(_) => 0.5,
    };
    let downweighted = weights
        .iter()
        .enumerate()
        .filter(|(_, w)| **w < limit)
        .map(|(i, w)| (i, *w))
        .collect();
    Ok(LmReport {
        x,
        cost: pass.cost,
        initial_cost,
        iterations,
        evaluations,
        jacobian_evaluations,
        termination,
        history,
        rows,
        blocks: n_blocks,
        sigma: sol.sigma,
        sigma_source,
        covariance: sol.covariance,
        standard_errors,
        singular_values: sol.singular_values,
        rank: sol.rank,
        rank_deficient: sol.rank < n,
        weights,
        downweighted,
    })
}
