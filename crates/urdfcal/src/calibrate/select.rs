//! Cross-validated model selection (`--select cv[:K]`).
//!
//! **Family.** Nested models, each the previous one plus a parameter group, kept to the
//! groups the user allowed ([`NonlinearOptions::groups`]; empty or repeated steps are
//! dropped):
//!
//! ```text
//! base + tool  ⊂  + offsets  ⊂  + positions  ⊂  + orientations
//! ```
//!
//! each with its weak parameters fixed and kept (the kept variant is not refitted when
//! no fold's fit fixed a weak parameter: it is the same model) ([`crate::calibrate::model`]; with
//! priors weak parameters are always kept, so there is one variant). `--fix` and
//! `--free` apply to every model.
//!
//! **Score.** The poses are split into `K` folds (default 5) by a seeded shuffle
//! ([`CvOptions::seed`]); each model is fitted `K` times, each time on the poses outside
//! one fold, and predicts that fold's tool points. Its score is the held-out RMS
//! `√(Σ_i ‖p̂_i − z_i‖² / n)` over all poses (each held out once), metres. A model whose
//! fit fails on some fold is not a candidate (its error is kept).
//!
//! **Choice.** The model with the smallest held-out RMS (the earlier, smaller one on a
//! tie); it is then fitted on all poses ([`crate::calibrate::calibrate`] does that).

use super::error::CalibError;
use super::options::{CalibrateOptions, NonlinearOptions};
use super::run::calibrate;
use crate::calibrate::CvOptions;
use crate::data::{PoseSet, SweepSet};
use crate::model::{Chain, Params};
use crate::params::Group;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// One model of the family and how it predicted held-out poses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CvCandidate {
    /// Name, e.g. `tool+positions (weak fixed)`.
    pub name: String,
    /// Its parameter groups.
    pub groups: Vec<Group>,
    /// Whether weak parameters are kept.
    pub keep_weak: bool,
    /// Parameters estimated, per fold.
    pub parameters_per_fold: Vec<usize>,
    /// Held-out RMS of the tool-point error over all poses (m); `None` when a fold's
    /// fit failed.
    pub cv_rms_m: Option<f64>,
    /// Why a fold's fit failed.
    pub error: Option<String>,
}

/// The outcome of the cross-validation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelSelection {
    /// Folds.
    pub folds: usize,
    /// Seed of the fold assignment.
    pub seed: u64,
    /// Every model tried, smallest first.
    pub candidates: Vec<CvCandidate>,
    /// Index of the chosen model in `candidates`.
    pub chosen: usize,
}

impl ModelSelection {
    /// The chosen model.
    pub fn chosen(&self) -> &CvCandidate {
        &self.candidates[self.chosen]
    }

    /// `opts` with the chosen model's groups and weak rule (and no further selection).
    pub fn apply(&self, opts: &NonlinearOptions) -> NonlinearOptions {
        let c = self.chosen();
        let mut o = opts.clone();
        o.groups = c.groups.clone();
        o.weak.keep = c.keep_weak;
        o.select = None;
        o
    }
}

/// The nested family of models within `allowed` (module docs): groups and whether weak
/// parameters are kept.
pub fn family(allowed: &[Group], with_priors: bool) -> Vec<(Vec<Group>, bool)> {
    let steps: [&[Group]; 4] = [
        &[Group::Base, Group::Tool],
        &[Group::Offsets],
        &[Group::Positions],
        &[Group::Orientations],
    ];
    let mut out = Vec::new();
    let mut groups: Vec<Group> = Vec::new();
    for step in steps {
        let before = groups.len();
        groups.extend(step.iter().copied().filter(|g| allowed.contains(g)));
        if groups.len() == before {
            continue;
        }
        out.push((groups.clone(), false));
        if !with_priors {
            out.push((groups.clone(), true));
        }
    }
    out
}

fn name_of(groups: &[Group], keep_weak: bool, with_priors: bool) -> String {
    let g: Vec<&str> = groups.iter().map(|g| g.as_str()).collect();
    if with_priors {
        format!("{} (priors)", g.join("+"))
    } else {
        format!(
            "{} (weak {})",
            g.join("+"),
            if keep_weak { "kept" } else { "fixed" }
        )
    }
}

/// Fold of each pose: a seeded shuffle of `0..n`, dealt round-robin into `k` folds.
pub fn fold_assignment(n: usize, k: usize, seed: u64) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..n).collect();
    idx.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
    let mut fold = vec![0; n];
    for (r, &i) in idx.iter().enumerate() {
        fold[i] = r % k;
    }
    fold
}

/// Runs the cross-validation of `opts.nonlinear.select` (module docs) over `poses`.
pub fn cross_validate(
    chain: &Chain,
    nominal: &Params,
    poses: &PoseSet,
    sweeps: Option<&SweepSet>,
    opts: &CalibrateOptions,
    cv: &CvOptions,
) -> Result<ModelSelection, CalibError> {
    let n = poses.len();
    if cv.folds < 2 || n < 2 * cv.folds {
        return Err(CalibError::Invalid(format!(
            "{}: cross-validation with {} folds needs at least {} poses, got {n}",
            poses.file,
            cv.folds,
            2 * cv.folds.max(2)
        )));
    }
    let fold = fold_assignment(n, cv.folds, cv.seed);
    let splits: Vec<(PoseSet, PoseSet)> = (0..cv.folds)
        .map(|f| {
            let train: Vec<usize> = (0..n).filter(|&i| fold[i] != f).collect();
            let test: Vec<usize> = (0..n).filter(|&i| fold[i] == f).collect();
            (poses.subset(&train), poses.subset(&test))
        })
        .collect();
    let with_priors = opts.nonlinear.priors.is_some();
    let mut candidates: Vec<CvCandidate> = Vec::new();
    // Whether the last weak-fixed model fixed a weak parameter on some fold: if not, its
    // weak-kept twin fits the same models (and is not fitted again).
    let mut last_fixed_weak = true;
    for (groups, keep_weak) in family(&opts.nonlinear.groups, with_priors) {
        if keep_weak && !last_fixed_weak {
            if let Some(prev) = candidates.last() {
                let mut twin = prev.clone();
                twin.name = name_of(&groups, true, false);
                twin.keep_weak = true;
                candidates.push(twin);
                continue;
            }
        }
        last_fixed_weak = keep_weak;
        let mut o = opts.clone();
        o.nonlinear.groups = groups.clone();
        o.nonlinear.weak.keep = keep_weak;
        o.nonlinear.select = None;
        let mut sq = 0.0;
        let mut per_fold = Vec::new();
        let mut error = None;
        for (train, test) in &splits {
            match calibrate(chain, nominal, Some(train), sweeps, &o) {
                Ok(cal) => {
                    let kin = chain.kinematics(cal.params.as_slice());
                    let test = &cal.model_poses(chain, test);
                    sq += (0..test.len())
                        .map(|i| {
                            (kin.target_position(test.joints(i), test.target_of(i))
                                - test.measured[i])
                                .norm_squared()
                        })
                        .sum::<f64>();
                    per_fold.push(cal.estimated.len());
                    last_fixed_weak |= cal.weak.iter().any(|w| w.fixed);
                }
                Err(e) => {
                    error = Some(e.to_string());
                    break;
                }
            }
        }
        candidates.push(CvCandidate {
            name: name_of(&groups, keep_weak, with_priors),
            groups,
            keep_weak: keep_weak || with_priors,
            parameters_per_fold: per_fold,
            cv_rms_m: error.is_none().then(|| (sq / n as f64).sqrt()),
            error,
        });
    }
    let chosen = candidates
        .iter()
        .enumerate()
        .filter_map(|(k, c)| c.cv_rms_m.map(|r| (k, r)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(k, _)| k)
        .ok_or_else(|| {
            CalibError::Invalid(format!(
                "{}: cross-validation: no model of the family could be fitted on every fold ({})",
                poses.file,
                candidates
                    .iter()
                    .filter_map(|c| c.error.as_ref().map(|e| format!("{}: {e}", c.name)))
                    .collect::<Vec<_>>()
                    .join("; ")
            ))
        })?;
    Ok(ModelSelection {
        folds: cv.folds,
        seed: cv.seed,
        candidates,
        chosen,
    })
}
