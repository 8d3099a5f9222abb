//! Every method over seeded simulations: one [`Trial`] a seed, in parallel.

use super::compare::{compare, CompareData, MethodOutcome, MethodSpec};
use crate::report::{Bound, ErrorSummary};
use crate::sim::{simulate, SimError, SimOptions, SimRobot, Simulation};
use rayon::prelude::*;

/// One trial: the nominal model's errors, each method's, and the bounds (at the truth).
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// The trial's seed.
    pub seed: u64,
    /// The nominal model on the validation poses.
    pub before: ErrorSummary,
    /// Each method.
    pub methods: Vec<MethodOutcome>,
    /// The estimation bound for the paper's position parameters.
    pub bound: Option<Bound>,
    /// How many positions that is.
    pub bound_params: usize,
    /// The bound for the parameters the first `lm` method without sweeps estimated,
    /// when one ran.
    pub nonlinear_bound: Option<Bound>,
    /// How many parameters that `lm` estimated.
    pub nonlinear_bound_params: Option<usize>,
}

/// Runs every method on one simulation ([`compare`] with the truth and the sweeps).
pub fn run_trial(sim: &Simulation, methods: &[MethodSpec], seed: u64, sigma_m: f64) -> Trial {
    let c = compare(
        &sim.robot.chain,
        &sim.robot.nominal_params,
        &CompareData {
            identify: &sim.identify,
            validate: &sim.validate,
            sweeps: Some(&sim.sweeps),
            truth: Some(&sim.robot.true_params),
            sigma_m,
        },
        methods,
    );
    Trial {
        seed,
        before: c.before,
        methods: c.methods,
        bound: c.bound,
        bound_params: c.bound_params,
        nonlinear_bound: c.nonlinear_bound,
        nonlinear_bound_params: c.nonlinear_bound_params,
    }
}

/// `n` seeded trials (seeds `seed, seed + 1, ...`) in parallel; `robot(seed)` builds the
/// truth of each trial; `progress` is called after each finished trial.
pub fn run_trials<F, P>(
    robot: F,
    opts: &SimOptions,
    methods: &[MethodSpec],
    seed: u64,
    n: usize,
    progress: P,
) -> Result<Vec<Trial>, SimError>
where
    F: Fn(u64) -> Result<SimRobot, SimError> + Sync,
    P: Fn() + Sync,
{
    (0..n as u64)
        .into_par_iter()
        .map(|k| {
            let s = seed + k;
            let sim = simulate(
                robot(s)?,
                &SimOptions {
                    seed: s,
                    ..opts.clone()
                },
            )?;
            let t = run_trial(&sim, methods, s, opts.noise_m);
            progress();
            Ok(t)
        })
        .collect()
}

/// Median and 5–95 % band of a sample (NaN-free), by linear interpolation.
pub fn median_band(values: &[f64]) -> (f64, f64, f64) {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let q = |p: f64| {
        let h = p * (v.len() - 1) as f64;
        let (i, f) = (h.floor() as usize, h - h.floor());
        if i + 1 < v.len() {
            v[i] + f * (v[i + 1] - v[i])
        } else {
            v[i]
        }
    };
    (q(0.5), q(0.05), q(0.95))
}
