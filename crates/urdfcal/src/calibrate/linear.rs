//! The paper's methods: orientations from the sweeps (`axis`), then the linear position
//! model (`kf`, `lsq`) on the identifiable positions of [`paper_scheme`].

use super::error::CalibError;
use super::options::{CalibrateOptions, Method};
use super::result::Calibration;
use crate::axis::{fit_sweeps, orient_joints};
use crate::data::{PoseSet, SweepSet};
use crate::estimate::{kf, lsq};
use crate::model::Chain;
use crate::params::identifiability::IdentOptions;
use crate::params::scheme::paper_scheme;
use crate::params::selection::scaled_rank;
use crate::params::SelectError;
use crate::problem::linear::linear_system;

/// The axis method: fits every sweep and corrects the orientations in `out.params`.
pub(super) fn axes(
    chain: &Chain,
    sweeps: &SweepSet,
    opts: &CalibrateOptions,
    out: &mut Calibration,
) -> Result<(), CalibError> {
    let measured = fit_sweeps(chain, sweeps, &opts.axis)?;
    out.axes = orient_joints(chain, &mut out.params, &measured)?;
    out.sweeps = measured.fits;
    out.skipped_sweeps = measured.skipped;
    out.unswept = measured.unswept;
    Ok(())
}

/// `kf` or `lsq` on the paper's identifiable positions, around `out.params`.
pub(super) fn positions(
    chain: &Chain,
    poses: &PoseSet,
    opts: &CalibrateOptions,
    out: &mut Calibration,
) -> Result<(), CalibError> {
    let selected = paper_scheme(chain).identifiable;
    let need = selected.len().div_ceil(3);
    if poses.len() < need {
        return Err(CalibError::TooFewPoses {
            file: poses.file.clone(),
            n: poses.len(),
            rows: 3 * poses.len(),
            params: selected.len(),
            need,
        });
    }
    let params = &out.params;
    check_rank(chain, params, &selected, poses)?;
    let (estimate, covariance) = match opts.method {
        Method::Lsq => {
            let sys = linear_system(chain, params, &selected, poses, Some(opts.sigma_m))?;
            let names = selected
                .iter()
                .map(|&i| out.registry.params[i].name.clone())
                .collect();
            let r = lsq::solve(
                &sys,
                &lsq::LsqOptions {
                    sigma: lsq::SigmaSource::Known(1.0),
                    column_names: Some(names),
                    ..Default::default()
                },
            )?;
            (r.estimate, Some(r.covariance))
        }
        _ => {
            let (settings, row_sigma) = opts.kf.settings(opts.sigma_m);
            let sys = linear_system(
                chain,
                params,
                &selected,
                poses,
                row_sigma.then_some(opts.sigma_m),
            )?;
            let r = kf::run(params.select(&selected), &settings, &sys)?;
            out.kf_history = Some(r.history);
            let cov = opts.kf.is_statistical().then_some(r.covariance);
            (r.estimate, cov)
        }
    };
    out.params = out.params.with_selected(&selected, estimate.as_slice());
    out.estimated = selected;
    out.covariance = covariance;
    Ok(())
}

/// Refuses poses that do not determine every selected position, the way `lm` and `ekf`
/// do ([`SelectError::InsufficientPoses`], naming the file and what to measure): the
/// paper's identifiable positions are structurally identifiable, so the data must reach
/// full rank (the column-scaled rank of [`crate::params::scaled_rank`], with the
/// identifiability analysis' default tolerance). Without this check the Kalman filter
/// would return its prior on the unseen directions (standard errors of a metre).
fn check_rank(
    chain: &Chain,
    params: &crate::model::Params,
    selected: &[usize],
    poses: &PoseSet,
) -> Result<(), CalibError> {
    let sys = linear_system(chain, params, selected, poses, None)?;
    let rank = scaled_rank(sys.h(), &IdentOptions::default());
    if rank < selected.len() {
        return Err(SelectError::InsufficientPoses {
            file: poses.file.clone(),
            poses: poses.len(),
            rows: 3 * poses.len(),
            rank,
            structural_rank: selected.len(),
            candidates: selected.len(),
            need: selected.len().div_ceil(3),
        }
        .into());
    }
    Ok(())
}
