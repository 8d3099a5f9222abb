//! Planned against random poses on a simulated robot, at equal N.
//!
//! The poses are planned once at the nominal model. Each noise draw `d` measures the
//! planned poses on the true robot with noise `N(0, σ² I)` (seed `seed + d`), draws
//! as many poses uniformly within the limits (minus the margin, inside the box) and
//! measures them likewise, calibrates both with the given options (e.g. `lm`), and
//! takes the mean error `‖p_cal(q) − p_true(q)‖` over validation poses drawn uniformly
//! within the same ranges (and box). The bound of each design is the estimation bound
//! at the truth on the same validation poses.

use super::{draw_poses, plan, plan_ranges, Plan, PlanOptions};
use crate::calibrate::{calibrate, CalibError, CalibrateOptions};
use crate::data::PoseSet;
use crate::model::{Chain, Params};
use crate::report::estimation_bound;
use crate::sim::SimRobot;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;

/// The figures of a study.
#[derive(Debug, Clone)]
pub struct PlanStudy {
    /// The plan.
    pub plan: Plan,
    /// Mean validation error against the truth of each draw: planned poses, metres.
    pub planned_m: Vec<f64>,
    /// The same for the random poses.
    pub random_m: Vec<f64>,
    /// The bound of the planned poses, metres.
    pub planned_bound_m: f64,
    /// The bound of the random poses, averaged over the draws, metres.
    pub random_bound_m: f64,
}

impl PlanStudy {
    /// Mean planned error over mean random error.
    pub fn ratio(&self) -> f64 {
        mean(&self.planned_m) / mean(&self.random_m)
    }

    /// Planned bound over random bound.
    pub fn bound_ratio(&self) -> f64 {
        self.planned_bound_m / self.random_bound_m
    }
}

/// The mean of a sample.
pub fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// `poses` measured on the robot `truth` with noise σ (seeded).
fn measure(chain: &Chain, truth: &Params, poses: &PoseSet, sigma: f64, seed: u64) -> PoseSet {
    let kin = chain.kinematics(truth.as_slice());
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(11);
    let mut out = poses.clone();
    out.truth = Some(Vec::with_capacity(poses.len()));
    out.measured = (0..poses.len())
        .map(|i| {
            let p = kin.tool_position(poses.joints(i));
            if let Some(t) = out.truth.as_mut() {
                t.push(p);
            }
            let mut v = p;
            for k in 0..3 {
                let z: f64 = StandardNormal.sample(&mut rng);
                v[k] += sigma * z;
            }
            v
        })
        .collect();
    out.sigma = (sigma > 0.0).then(|| vec![sigma; poses.len()]);
    out
}

/// Mean `‖p_a(q) − p_b(q)‖` over `poses`.
fn mean_error(chain: &Chain, a: &Params, b: &Params, poses: &PoseSet) -> f64 {
    let (ka, kb) = (
        chain.kinematics(a.as_slice()),
        chain.kinematics(b.as_slice()),
    );
    let s: f64 = (0..poses.len())
        .map(|i| (ka.tool_position(poses.joints(i)) - kb.tool_position(poses.joints(i))).norm())
        .sum();
    s / poses.len().max(1) as f64
}

/// The study (see the module docs): `draws` noise draws, `n_validate` validation poses.
pub fn planned_vs_random(
    robot: &SimRobot,
    opts: &PlanOptions,
    cal: &CalibrateOptions,
    sigma: f64,
    draws: usize,
    n_validate: usize,
    seed: u64,
) -> Result<PlanStudy, CalibError> {
    let chain = &robot.chain;
    let nominal = &robot.nominal_params;
    let truth = &robot.true_params;
    let planned = plan(chain, nominal, opts, cal)?;
    let ranges = plan_ranges(chain, opts.limit_margin_rad)?;
    let bounds = opts.bounds.as_ref();
    let validate = draw_poses(chain, nominal, &ranges, bounds, n_validate, seed, 7)?;
    let planned_bound = estimation_bound(
        chain,
        truth,
        &planned.kept,
        &planned.poses,
        &validate,
        sigma,
    )
    .map_or(f64::NAN, |b| b.vs_truth_mean_m);
    let one = |d: usize| -> Result<(f64, f64, f64), CalibError> {
        let s = seed + d as u64;
        let random = draw_poses(chain, nominal, &ranges, bounds, opts.poses, s, 8)?;
        let a = measure(chain, truth, &planned.poses, sigma, s);
        let b = measure(chain, truth, &random, sigma, s ^ 0x5a5a);
        let ca = calibrate(chain, nominal, Some(&a), None, cal)?;
        let cb = calibrate(chain, nominal, Some(&b), None, cal)?;
        let rb = estimation_bound(chain, truth, &planned.kept, &random, &validate, sigma)
            .map_or(f64::NAN, |b| b.vs_truth_mean_m);
        Ok((
            mean_error(chain, &ca.params, truth, &validate),
            mean_error(chain, &cb.params, truth, &validate),
            rb,
        ))
    };
    let rows: Vec<(f64, f64, f64)> = (0..draws)
        .into_par_iter()
        .map(one)
        .collect::<Result<_, _>>()?;
    Ok(PlanStudy {
        plan: planned,
        planned_m: rows.iter().map(|r| r.0).collect(),
        random_m: rows.iter().map(|r| r.1).collect(),
        planned_bound_m: planned_bound,
        random_bound_m: mean(&rows.iter().map(|r| r.2).collect::<Vec<_>>()),
    })
}
