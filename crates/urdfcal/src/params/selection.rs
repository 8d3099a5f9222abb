//! Which of the selected parameters the data identify, and which to fix.
//!
//! The whitened Jacobian of the measurements w.r.t. the candidate parameters (stacked
//! at the start point, normally the nominal parameters) is handed to [`analyse`] with
//! the priority of [`fix_priority`]: parameters that lie in the span of the others are
//! fixed at their start value, earliest in the priority first.
//!
//! **Structural rank.** The same Jacobian over `n + 20` joint vectors drawn uniformly
//! within the joint limits (seeded, `n` candidates) gives the rank the model allows for
//! these parameter groups. If the data reach a lower rank, the poses are too few or do
//! not move the joints enough (single-joint sweeps, a restricted range): the parameters
//! in the span of the others are fixed as for a structural dependency, the rest is
//! fitted, and [`Selection::unseen`] says so (a warning). Data that leave no redundancy
//! for what they see (no more equations than the rank they reach: too few poses, whose
//! exact fit says nothing about the noise or the model), or that determine less than
//! [`MIN_SEEN_FRACTION`] (half) of the combinations the model allows (one pose measured
//! many times, a single joint moved: too little to say anything about the rest of the
//! robot), are an error ([`SelectError::InsufficientPoses`]).
//!
//! **Large data sets.** Beyond [`ANALYSIS_MAX_POSES`] poses the analysis may run on that
//! many evenly spaced poses (and every prior) when they reach the structural rank,
//! which they then share with the full set: the null space is the same, so the same
//! parameters are fixed (only the reported singular values and inflations are those of
//! the subset). The caller builds the Jacobians (`calibrate`); this module decides.

use super::fix::fix_priority;
use super::identifiability::{analyse, IdentError, IdentOptions, IdentReport};
use super::Registry;
use crate::linalg::svd;
use crate::model::Chain;
use nalgebra::DMatrix;
use serde::Serialize;

/// Poses used for the identifiability analysis at most (see the module docs).
pub const ANALYSIS_MAX_POSES: usize = 3000;

/// The smallest fraction of the structural rank the data must reach to be fitted in
/// part (module docs).
pub const MIN_SEEN_FRACTION: f64 = 0.5;

/// Why the analysis refused the data.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SelectError {
    /// The data reach a lower rank than the model allows and leave no redundancy (no
    /// more equations than the rank they reach, e.g. too few poses), or determine
    /// nothing at all.
    #[error(
        "{file}: {poses} poses ({rows} equations) determine only {rank} of the \
         {structural_rank} independent combinations the model allows for the \
         {candidates} selected parameters: measure more poses (at least {need}), \
         spread over the joint ranges, or select fewer parameter groups"
    )]
    InsufficientPoses {
        /// The poses file.
        file: String,
        /// Poses given.
        poses: usize,
        /// Residual rows (3 per pose, 2 per axis prior).
        rows: usize,
        /// Rank the data reach.
        rank: usize,
        /// Rank the model allows.
        structural_rank: usize,
        /// Candidate parameters.
        candidates: usize,
        /// Poses needed at least.
        need: usize,
    },
    /// The analysis itself failed (a non-finite Jacobian).
    #[error("{0}")]
    Analysis(#[from] IdentError),
}

/// How much data the Jacobian came from (for the error message).
#[derive(Debug, Clone, PartialEq)]
pub struct DataSize {
    /// The poses file.
    pub file: String,
    /// Poses.
    pub poses: usize,
    /// Axis priors (2 rows each).
    pub priors: usize,
    /// Parameter priors (1 row each).
    pub param_priors: usize,
}

/// The outcome of the analysis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Selection {
    /// Full-vector indices of the candidate parameters (the selected groups), ascending.
    pub candidates: Vec<usize>,
    /// Full-vector indices of the parameters to estimate, ascending.
    pub kept: Vec<usize>,
    /// Full-vector indices of the fixed candidates, in the order they were fixed.
    pub fixed: Vec<usize>,
    /// The analysis; its column `k` is `candidates[k]` (names are the registry's).
    pub report: IdentReport,
    /// Rank of the model's Jacobian over random joint vectors.
    pub structural_rank: usize,
    /// Set when the data reach a lower rank than the model allows: the parameters they
    /// cannot see are among [`Selection::fixed`] (a warning, not an error).
    pub unseen: Option<Unseen>,
}

/// The data reach a lower rank than the model allows (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unseen {
    /// The poses file.
    pub file: String,
    /// Poses given.
    pub poses: usize,
    /// Rank the data reach.
    pub rank: usize,
    /// Rank the model allows.
    pub structural_rank: usize,
    /// Poses that could reach the structural rank at least (3 equations each).
    pub need: usize,
}

impl Unseen {
    /// The warning, in words.
    pub fn message(&self) -> String {
        format!(
            "{}: {} poses determine only {} of the {} independent combinations the model \
             allows: the parameters the data cannot see are fixed at nominal and the rest \
             is fitted; to estimate them, measure more poses (at least {}) spread over the \
             joint ranges",
            self.file, self.poses, self.rank, self.structural_rank, self.need
        )
    }
}

/// Numerical rank of the column-scaled `j` (as [`analyse`] decides it).
pub fn scaled_rank(j: &DMatrix<f64>, opts: &IdentOptions) -> usize {
    let mut js = j.clone();
    let norms: Vec<f64> = js.column_iter().map(|c| c.norm()).collect();
    let max = norms.iter().copied().fold(0.0, f64::max);
    for (k, mut c) in js.column_iter_mut().enumerate() {
        if norms[k] == 0.0 || norms[k] <= opts.zero_column_tol * max {
            c.fill(0.0);
        } else {
            c /= norms[k];
        }
    }
    let n = js.ncols();
    let reduced = if js.nrows() > 2 * n { js.qr().r() } else { js };
    let sv = svd(&reduced).singular_values;
    let smax = sv.iter().copied().fold(0.0, f64::max);
    sv.iter().filter(|s| **s > opts.rank_tol * smax).count()
}

/// Analyses `candidates` (full-vector indices, ascending) from `j_data` (the data's
/// whitened Jacobian, columns = candidates) given the `structural_rank`
/// ([`scaled_rank`] of the Jacobian over random joint vectors).
pub fn select(
    chain: &Chain,
    registry: &Registry,
    candidates: &[usize],
    structural_rank: usize,
    j_data: &DMatrix<f64>,
    data: &DataSize,
    opts: &IdentOptions,
) -> Result<Selection, SelectError> {
    let names: Vec<String> = candidates
        .iter()
        .map(|&i| registry.params[i].name.clone())
        .collect();
    let priority: Vec<usize> = fix_priority(chain, candidates)
        .iter()
        .filter_map(|i| candidates.iter().position(|c| c == i))
        .collect();
    let rank = scaled_rank(j_data, opts);
    let need = structural_rank
        .saturating_sub(2 * data.priors)
        .div_ceil(3)
        .max(1);
    let rows = 3 * data.poses + 2 * data.priors + data.param_priors;
    let too_little = (rank as f64) < MIN_SEEN_FRACTION * structural_rank as f64;
    if rank == 0 || (rank < structural_rank && (rows <= rank || too_little)) {
        return Err(SelectError::InsufficientPoses {
            file: data.file.clone(),
            poses: data.poses,
            rows: 3 * data.poses + 2 * data.priors,
            rank,
            structural_rank,
            candidates: candidates.len(),
            need,
        });
    }
    let unseen = (rank < structural_rank).then(|| Unseen {
        file: data.file.clone(),
        poses: data.poses,
        rank,
        structural_rank,
        need,
    });
    let report = analyse(j_data, &names, &priority, opts)?;
    let kept = report.kept.iter().map(|&k| candidates[k]).collect();
    let fixed = report.fixed.iter().map(|f| candidates[f.index]).collect();
    Ok(Selection {
        candidates: candidates.to_vec(),
        kept,
        fixed,
        report,
        structural_rank,
        unseen,
    })
}
