//! Gaussian priors on parameters as residual rows: the maximum a posteriori fit.
//!
//! Prior `k` on full-vector slot `i_k` with mean `μ_k` (the nominal value) and standard
//! deviation `σ_k` is one block of one row
//!
//! ```text
//! r_k(x) = (p_{i_k}(x) − μ_k) / σ_k,     ∂r_k/∂x_c = 1/σ_k if kept[c] = i_k, else 0.
//! ```
//!
//! Minimising `½‖r_points‖² + ½‖r_priors‖²` is maximising the posterior under
//! independent Gaussian priors; `(JᵀJ)⁻¹` is then the posterior covariance. A prior on
//! a slot that is not estimated contributes a constant (zero when the slot is held at
//! its mean).

use super::{BlockJacobian, Measurements, ModelAt};
use crate::model::Chain;
use nalgebra::DVectorViewMut;

/// Priors on single parameters: `(slot, mean, σ)` each.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamPriors {
    priors: Vec<(usize, f64, f64)>,
}

impl ParamPriors {
    /// `priors`: full-vector slot, mean and σ (> 0) of each.
    pub fn new(priors: Vec<(usize, f64, f64)>) -> ParamPriors {
        ParamPriors { priors }
    }

    /// No priors.
    pub fn none() -> ParamPriors {
        ParamPriors { priors: vec![] }
    }

    /// The priors: slot, mean, σ.
    pub fn priors(&self) -> &[(usize, f64, f64)] {
        &self.priors
    }
}

impl Measurements for ParamPriors {
    fn kind(&self) -> &'static str {
        "parameter priors"
    }

    fn n_blocks(&self) -> usize {
        self.priors.len()
    }

    fn block_rows(&self, _block: usize) -> usize {
        1
    }

    fn check(&self, chain: &Chain) -> Result<(), String> {
        let n = chain.layout().len();
        match self
            .priors
            .iter()
            .find(|(i, m, s)| *i >= n || !m.is_finite() || !(s.is_finite() && *s > 0.0))
        {
            Some((i, m, s)) => Err(format!(
                "a parameter prior (slot {i}, mean {m}, σ {s}) does not fit the {n} parameters \
                 or has no positive σ"
            )),
            None => Ok(()),
        }
    }

    fn eval(
        &self,
        model: &ModelAt<'_>,
        block: usize,
        mut r: DVectorViewMut<'_, f64>,
        jac: Option<BlockJacobian<'_>>,
    ) {
        let (i, mean, sigma) = self.priors[block];
        r[0] = (model.params[i] - mean) / sigma;
        if let Some(BlockJacobian { kept, mut jac }) = jac {
            if let Some(c) = kept.iter().position(|&k| k == i) {
                jac[(0, c)] = 1.0 / sigma;
            }
        }
    }
}
