//! Measurement models: what the estimators fit, as blocks of whitened residual rows.
//!
//! Each kind of measurement is a [`Measurements`]: a set of blocks (one measured point
//! per pose in [`PointMeasurements`], one measured joint axis per swept joint in
//! [`AxisPriors`]), each block `b` a few rows `r_b(x) = W_b (h_b(x) − z_b)` whitened by
//! its noise (`W_bᵀW_b = R_b⁻¹`), with its Jacobian with respect to the parameters. A
//! [`Problem`] is a chain, the parameters to estimate (`kept`; every other slot of the
//! full vector is held at `fixed`) and any number of measurement kinds; it is the
//! [`LeastSquaresProblem`] Levenberg–Marquardt solves, and its point blocks are the EKF's
//! steps ([`PoseSteps`]). A new kind of measurement (several points per pose, a 6-D
//! pose, a distance) is one more implementation of [`Measurements`]; nothing else
//! changes. [`ParamPriors`] (Gaussian priors on single parameters) is one: with it the
//! fit is a maximum a posteriori estimate.
//!
//! **Cost.** LM minimises `½ Σ_b ρ(‖r_b‖²)`; with every `W_b` right, `(JᵀJ)⁻¹` at the
//! solution is the estimate's covariance.
//!
//! **Kinematics cache.** The solver asks for one block at a time, from several threads,
//! with the same `x` for a whole pass. Building a [`Kinematics`] costs about as much as
//! a few pose Jacobians, so each thread keeps the last one it built in a thread-local
//! slot keyed by (problem id, `x`): a pass rebuilds it once per thread, and a block
//! costs one comparison of `x` (no lock, no allocation).
//!
//! [`linear`] is the paper's linear position model, for the linear Kalman filter and
//! least squares.

pub mod axis_prior;
pub mod linear;
pub mod orientation;
pub mod param_prior;
mod points;
mod steps;

pub use axis_prior::{AxisPrior, AxisPriors};
pub use param_prior::ParamPriors;
pub use points::PointMeasurements;
pub use steps::PoseSteps;

use crate::estimate::lm::LeastSquaresProblem;
use crate::model::{Chain, Kinematics, Params};
use nalgebra::{DMatrix, DMatrixViewMut, DVector, DVectorViewMut};
use std::cell::RefCell;
use std::sync::atomic::{AtomicU64, Ordering};

/// The model at the current parameters, as a residual block sees it.
pub struct ModelAt<'a> {
    /// The chain.
    pub chain: &'a Chain,
    /// Its kinematics at `params`.
    pub kin: &'a Kinematics,
    /// The full parameter vector (slot order of [`crate::model::Layout`]).
    pub params: &'a [f64],
}

/// The Jacobian a block writes: `jac[(k, c)] = ∂r_k / ∂x_{kept[c]}` for each kept slot.
pub struct BlockJacobian<'v> {
    /// Full-vector slots of the estimated parameters (the columns of `jac`).
    pub kept: &'v [usize],
    /// `rows × kept.len()`, filled with zeros on entry.
    pub jac: DMatrixViewMut<'v, f64>,
}

/// One kind of measurement: blocks of whitened residual rows.
pub trait Measurements: Sync {
    /// What the blocks are, for messages ("poses", "axis priors").
    fn kind(&self) -> &'static str;
    /// Number of blocks.
    fn n_blocks(&self) -> usize;
    /// Rows of block `block` (at most [`MAX_BLOCK_ROWS`]).
    fn block_rows(&self, block: usize) -> usize;
    /// Checks the measurements fit `chain` (joint counts, indices); the message names
    /// what does not.
    fn check(&self, chain: &Chain) -> Result<(), String>;
    /// Writes the whitened residual `r` (`block_rows` entries, zeros on entry) of
    /// `block` at `model` and, when `jac` is given, its Jacobian.
    fn eval(
        &self,
        model: &ModelAt<'_>,
        block: usize,
        r: DVectorViewMut<'_, f64>,
        jac: Option<BlockJacobian<'_>>,
    );
    /// The information block `J_bᵀJ_b` over the kept slots scales by this factor when
    /// a subset of the blocks stands for all of them (see
    /// [`crate::report::Information`]); 1 here.
    fn weight(&self) -> f64 {
        1.0
    }
}

/// Most rows of one block.
pub const MAX_BLOCK_ROWS: usize = 6;

/// A problem that does not fit its chain.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
#[non_exhaustive]
pub struct ProblemError(pub String);

static NEXT_ID: AtomicU64 = AtomicU64::new(1);

struct Cached {
    id: u64,
    x: Vec<f64>,
    full: Vec<f64>,
    kin: Kinematics,
}

thread_local! {
    static CACHE: RefCell<Option<Cached>> = const { RefCell::new(None) };
}

/// Measurements of a chain over the parameters `kept`, the others held at `fixed`.
pub struct Problem<'a> {
    chain: &'a Chain,
    fixed: Params,
    kept: Vec<usize>,
    kinds: Vec<&'a dyn Measurements>,
    /// First block of each kind, and the total at the end.
    starts: Vec<usize>,
    id: u64,
}

impl<'a> Problem<'a> {
    /// `fixed`: the full parameter vector whose kept slots `x` replaces. Errors when
    /// the sizes do not fit the chain (the vector's length, a slot, a kind's
    /// [`Measurements::check`]).
    pub fn new(
        chain: &'a Chain,
        fixed: &Params,
        kept: Vec<usize>,
        kinds: Vec<&'a dyn Measurements>,
    ) -> Result<Problem<'a>, ProblemError> {
        let n = chain.layout().len();
        if fixed.len() != n {
            return Err(ProblemError(format!(
                "the parameter vector has {} entries, the chain {} -> {} needs {n}",
                fixed.len(),
                chain.base_link,
                chain.tip_link
            )));
        }
        if let Some(i) = kept.iter().find(|&&i| i >= n) {
            return Err(ProblemError(format!(
                "parameter index {i} is beyond the {n} parameters"
            )));
        }
        let mut starts = vec![0];
        for k in &kinds {
            k.check(chain).map_err(ProblemError)?;
            if let Some(b) = (0..k.n_blocks()).find(|&b| k.block_rows(b) > MAX_BLOCK_ROWS) {
                return Err(ProblemError(format!(
                    "{} block {b} has {} rows, more than {MAX_BLOCK_ROWS}",
                    k.kind(),
                    k.block_rows(b)
                )));
            }
            starts.push(starts.last().copied().unwrap_or(0) + k.n_blocks());
        }
        Ok(Problem {
            chain,
            fixed: fixed.clone(),
            kept,
            kinds,
            starts,
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
        })
    }

    /// The chain.
    pub fn chain(&self) -> &'a Chain {
        self.chain
    }

    /// Full-vector slots of the estimated parameters.
    pub fn kept(&self) -> &[usize] {
        &self.kept
    }

    /// The measurement kinds, in block order.
    pub fn kinds(&self) -> &[&'a dyn Measurements] {
        &self.kinds
    }

    /// The full parameter vector for `x`.
    pub fn full(&self, x: &[f64]) -> Params {
        self.fixed.with_selected(&self.kept, x)
    }

    /// The estimated parameters of a full vector.
    pub fn select(&self, full: &Params) -> DVector<f64> {
        full.select(&self.kept)
    }

    /// The kind of `block` and the block's index within it.
    fn locate(&self, block: usize) -> (usize, usize) {
        let k = self.starts[1..]
            .iter()
            .position(|&end| block < end)
            .unwrap_or(self.kinds.len() - 1);
        (k, block - self.starts[k])
    }

    /// First block of kind `k` (blocks of a kind are consecutive).
    pub fn first_block(&self, k: usize) -> usize {
        self.starts[k]
    }

    /// Runs `f` with the kinematics (and full vector) of `x`, from this thread's cache.
    pub(crate) fn with_kin<R>(&self, x: &[f64], f: impl FnOnce(&Kinematics, &[f64]) -> R) -> R {
        CACHE.with(|slot| {
            let mut slot = slot.borrow_mut();
            let hit = matches!(&*slot, Some(c) if c.id == self.id && c.x == x);
            if !hit {
                let full: Vec<f64> = self.full(x).iter().copied().collect();
                let kin = self.chain.kinematics(&full);
                *slot = Some(Cached {
                    id: self.id,
                    x: x.to_vec(),
                    full,
                    kin,
                });
            }
            match &*slot {
                Some(c) => f(&c.kin, &c.full),
                None => unreachable!("the cache was just filled"),
            }
        })
    }

    /// The whitened Jacobian of every block at `x` (dense, rows in block order), and
    /// the rows of each kind.
    pub fn stacked_jacobian(&self, x: &DVector<f64>) -> DMatrix<f64> {
        let n = self.n_params();
        let blocks = self.n_blocks();
        let m: usize = (0..blocks).map(|b| self.block_rows(b)).sum();
        let mut j = DMatrix::zeros(m, n);
        let mut r = [0.0; MAX_BLOCK_ROWS];
        let mut row = 0;
        for b in 0..blocks {
            let rows = self.block_rows(b);
            r.fill(0.0);
            self.eval_block(
                x,
                b,
                DVectorViewMut::from_slice(&mut r[..rows], rows),
                Some(j.view_mut((row, 0), (rows, n))),
            );
            row += rows;
        }
        j
    }

    /// `Σ_b w_b J_bᵀJ_b` at `x` over the kept parameters, `w_b` the kinds'
    /// [`Measurements::weight`].
    pub fn information(&self, x: &DVector<f64>) -> DMatrix<f64> {
        let n = self.n_params();
        let mut info = DMatrix::zeros(n, n);
        let mut r = [0.0; MAX_BLOCK_ROWS];
        let mut jb = DMatrix::zeros(MAX_BLOCK_ROWS, n);
        for (k, kind) in self.kinds.iter().enumerate() {
            let w = kind.weight();
            let start = self.starts[k];
            let mut part = DMatrix::zeros(n, n);
            for b in 0..kind.n_blocks() {
                let rows = kind.block_rows(b);
                r.fill(0.0);
                jb.fill(0.0);
                self.eval_block(
                    x,
                    start + b,
                    DVectorViewMut::from_slice(&mut r[..rows], rows),
                    Some(jb.view_mut((0, 0), (rows, n))),
                );
                let v = jb.rows(0, rows);
                part.gemm_tr(1.0, &v, &v, 1.0);
            }
            info += part * w;
        }
        info
    }
}

impl LeastSquaresProblem for Problem<'_> {
    fn n_params(&self) -> usize {
        self.kept.len()
    }

    fn n_blocks(&self) -> usize {
        self.starts.last().copied().unwrap_or(0)
    }

    fn block_rows(&self, block: usize) -> usize {
        let (k, b) = self.locate(block);
        self.kinds[k].block_rows(b)
    }

    fn eval_block(
        &self,
        x: &DVector<f64>,
        block: usize,
        r: DVectorViewMut<'_, f64>,
        jac: Option<DMatrixViewMut<'_, f64>>,
    ) {
        let (k, b) = self.locate(block);
        self.with_kin(x.as_slice(), |kin, full| {
            let model = ModelAt {
                chain: self.chain,
                kin,
                params: full,
            };
            let jac = jac.map(|jac| BlockJacobian {
                kept: &self.kept,
                jac,
            });
            self.kinds[k].eval(&model, b, r, jac)
        })
    }
}
