//! The digital twin ([`crate::sim::twin`]) over seeds, and what each of its effects
//! costs.
//!
//! **One trial** ([`run_twin_trial`]): the twin simulated with one seed, the twin's
//! methods ([`super::twin::twin_methods`]) run on it by [`super::compare::compare`]
//! (with the truth and the sweeps), and the full model's bound
//! ([`crate::report::full_model_bound`], [`twin_full_bound`]) at the truth: the geometry
//! the first `lm` estimated plus the compliance of every joint that carries gravity
//! torque on the identification poses (when the twin simulated compliance), with the
//! twin's joint-side noise variance `Δ²/12 + σ_j² + b²/4` per joint.
//!
//! **σ.** With tracker noise on, every pose carries its σ (the `sigma` column); with it
//! off the points are exact and σ is 0, raised to the floor
//! [`crate::data::SIGMA_FLOOR_M`] (1 µm) for the weights and the bounds: the bound is
//! then the joint-side noise's alone ([`twin_sigma`]). The noise floor of a trial is the
//! mean of `2σ_i√(2/π)` over its validation poses.
//!
//! **Seeds** ([`run_twin_trials`]): seeds `seed, seed + 1, ...`, in parallel (rayon),
//! each trial independent of the others.
//!
//! **Effects** ([`effect_configs`]): the twin with every effect, with every effect but
//! one, with one effect alone, and with none; the tracker frame is the same in all.

use super::compare::MethodSpec;
use super::study::Trial;
use super::twin::twin_methods;
use crate::data::PoseSet;
use crate::model::{Chain, ComplianceModel, GravityError, MassModel, Params};
use crate::report::{full_model_bound, noise_floor_mean, Bound, JointSide};
use crate::sim::twin::{simulate_twin, Effect, TwinOptions};
use crate::sim::{SimError, SimOptions, SimRobot};
use crate::urdf::Urdf;
use nalgebra::Vector3;
use rayon::prelude::*;

/// One trial on the twin.
#[derive(Debug, Clone, PartialEq)]
pub struct TwinTrial {
    /// The comparison of the twin's methods, with the (geometric) bounds.
    pub trial: Trial,
    /// The full model's bound (module docs), when an `lm` ran.
    pub full_bound: Option<Bound>,
    /// The noise floor of the validation poses (m; module docs).
    pub noise_floor_m: f64,
    /// The σ used where poses have none (m; [`twin_sigma`]).
    pub sigma_m: f64,
}

/// The σ of the twin's poses where they have no `sigma` column (module docs): the floor
/// of σ = 0, the tracker-noise-free points being exact.
pub fn twin_sigma() -> f64 {
    crate::data::sigma_floored(0.0)
}

/// The full model's bound on the twin (module docs) for a comparison `c` run on
/// `identify`/`validate` of `chain` (from `urdf`'s masses), at the true parameters
/// `truth`; `variance` and `compliance` per chain joint (rad², rad/(N·m); 0 = off),
/// `gravity` in the base frame. `None` when no `lm` produced a result.
#[allow(clippy::too_many_arguments)]
pub fn twin_full_bound(
    urdf: &Urdf,
    chain: &Chain,
    truth: &Params,
    variance: &[f64],
    compliance: &[f64],
    gravity: Vector3<f64>,
    c: &super::compare::Comparison,
    identify: &PoseSet,
    validate: &PoseSet,
    sigma_m: f64,
) -> Result<Option<Bound>, GravityError> {
    let Some(kept) = c
        .methods
        .iter()
        .filter_map(|m| m.result.as_ref().ok())
        .find(|(cal, _)| cal.method == super::Method::Lm)
        .map(|(cal, _)| cal.estimated.clone())
    else {
        return Ok(None);
    };
    let masses = MassModel::new(urdf, chain)?;
    let mut g = masses.at(chain, truth.as_slice(), gravity, None)?;
    // A joint that carries no gravity torque on these poses has no compliance to see.
    let mut tau = vec![0.0; chain.dof()];
    let mut carries = vec![false; chain.dof()];
    for i in 0..identify.len() {
        g.torques(identify.joints(i), &mut tau);
        for (c, t) in carries.iter_mut().zip(&tau) {
            *c |= t.abs() > 1e-6;
        }
    }
    let on: Vec<bool> = carries
        .iter()
        .zip(compliance)
        .map(|(&c, &v)| c && v > 0.0)
        .collect();
    let side = JointSide {
        variance,
        compliance: &on,
    };
    Ok(full_model_bound(
        chain,
        truth,
        &kept,
        &side,
        &mut |q, out| g.torques(q, out),
        identify,
        validate,
        sigma_m,
    ))
}

/// The twin's methods for `chain` of `urdf` (its masses) under `twin`'s gravity: the
/// paper's, `lm` geometry only, and `lm`/`ekf` with the compliances (those two only
/// with `with_ekf`: the effects table leaves `ekf` out).
pub fn twin_study_methods(
    urdf: &Urdf,
    chain: &Chain,
    twin: &TwinOptions,
    with_ekf: bool,
) -> Result<Vec<MethodSpec>, GravityError> {
    let model = ComplianceModel::new(urdf, chain, Vector3::from(twin.gravity), None)?;
    Ok(twin_methods(twin_sigma(), Some(&model))
        .into_iter()
        .map(|m| m.spec)
        .filter(|m| with_ekf || m.opts.method != super::Method::Ekf)
        .collect())
}

/// One trial (module docs): `robot` (the twin's, in its tracker frame) simulated with
/// `opts` (its seed) and `twin`, `urdf` the masses.
pub fn run_twin_trial(
    robot: SimRobot,
    urdf: &Urdf,
    opts: &SimOptions,
    twin: &TwinOptions,
    methods: &[MethodSpec],
) -> Result<TwinTrial, SimError> {
    let (sim, record) = simulate_twin(robot, urdf, opts, twin)?;
    let sigma = twin_sigma();
    let trial = super::study::run_trial(&sim, methods, opts.seed, sigma);
    // `run_trial` keeps the comparison's parts; the bound needs which `lm` ran first.
    let c = super::compare::Comparison {
        before: trial.before,
        methods: trial.methods.clone(),
        skipped: vec![],
        bound: trial.bound,
        bound_params: trial.bound_params,
        nonlinear_bound: trial.nonlinear_bound,
        nonlinear_bound_params: trial.nonlinear_bound_params,
    };
    let chain = &sim.robot.chain;
    let full_bound = twin_full_bound(
        urdf,
        chain,
        &sim.robot.true_params,
        &twin.joint_noise_variance(),
        &record.compliance,
        Vector3::from(twin.gravity),
        &c,
        &sim.identify,
        &sim.validate,
        sigma,
    )
    .map_err(|e| SimError::Invalid(e.to_string()))?;
    let v = &sim.validate;
    let noise_floor_m = (0..v.len())
        .map(|i| noise_floor_mean(v.sigma_of(i, sigma)))
        .sum::<f64>()
        / v.len().max(1) as f64;
    Ok(TwinTrial {
        trial,
        full_bound,
        noise_floor_m,
        sigma_m: sigma,
    })
}

/// `n` trials (seeds `opts.seed, opts.seed + 1, ...`) in parallel; `robot()` builds the
/// twin's robot (the same for every seed), `progress` is called after each trial.
pub fn run_twin_trials<F, P>(
    robot: F,
    urdf: &Urdf,
    opts: &SimOptions,
    twin: &TwinOptions,
    methods: &[MethodSpec],
    n: usize,
    progress: P,
) -> Result<Vec<TwinTrial>, SimError>
where
    F: Fn() -> Result<SimRobot, SimError> + Sync,
    P: Fn() + Sync,
{
    (0..n as u64)
        .into_par_iter()
        .map(|k| {
            let o = SimOptions {
                seed: opts.seed + k,
                ..opts.clone()
            };
            let t = run_twin_trial(robot()?, urdf, &o, twin, methods);
            progress();
            t
        })
        .collect()
}

/// One configuration of the effects table.
#[derive(Debug, Clone, PartialEq)]
pub struct EffectConfig {
    /// The row label: `all`, `all but X`, `X alone`, `none`.
    pub label: String,
    /// The effects switched on.
    pub effects: Vec<Effect>,
}

/// The rows of the effects table (module docs): all, all but each effect, each effect
/// alone, none.
pub fn effect_configs() -> Vec<EffectConfig> {
    let mut rows = vec![EffectConfig {
        label: "all".into(),
        effects: Effect::ALL.to_vec(),
    }];
    for e in Effect::ALL {
        rows.push(EffectConfig {
            label: format!("all but {e}"),
            effects: Effect::ALL.iter().copied().filter(|&x| x != e).collect(),
        });
    }
    for e in Effect::ALL {
        rows.push(EffectConfig {
            label: format!("{e} alone"),
            effects: vec![e],
        });
    }
    rows.push(EffectConfig {
        label: "none".into(),
        effects: vec![],
    });
    rows
}

/// The ratio of the first method named `name` (its mean error against the truth) to the
/// full model's bound against the truth, per trial (`None` where either is missing).
pub fn ratio_to_full_bound(trials: &[TwinTrial], name: &str) -> Vec<Option<f64>> {
    trials
        .iter()
        .map(|t| {
            let m = t.trial.methods.iter().find(|m| m.name == name)?;
            let e = m.result.as_ref().ok()?.1.vs_truth?.mean_m;
            Some(e / t.full_bound?.vs_truth_mean_m)
        })
        .collect()
}

/// The effects table's trials: for each of [`effect_configs`] the twin of `base` (its
/// magnitudes) with that configuration's effects, `n` seeds each (`opts.seed, ...`),
/// every (configuration, seed) pair in parallel; `progress` after each trial.
pub fn run_effects_table<F, P>(
    robot: F,
    urdf: &Urdf,
    opts: &SimOptions,
    base: &TwinOptions,
    methods: &[MethodSpec],
    n: usize,
    progress: P,
) -> Result<Vec<(EffectConfig, Vec<TwinTrial>)>, SimError>
where
    F: Fn() -> Result<SimRobot, SimError> + Sync,
    P: Fn() + Sync,
{
    let configs = effect_configs();
    let jobs: Vec<(usize, u64)> = (0..configs.len())
        .flat_map(|c| (0..n as u64).map(move |k| (c, k)))
        .collect();
    let done: Vec<TwinTrial> = jobs
        .par_iter()
        .map(|&(c, k)| {
            let twin = TwinOptions {
                effects: configs[c].effects.clone(),
                ..base.clone()
            };
            let o = SimOptions {
                seed: opts.seed + k,
                ..opts.clone()
            };
            let t = run_twin_trial(robot()?, urdf, &o, &twin, methods);
            progress();
            t
        })
        .collect::<Result<_, _>>()?;
    let mut it = done.into_iter();
    Ok(configs
        .into_iter()
        .map(|c| {
            let trials = it.by_ref().take(n).collect();
            (c, trials)
        })
        .collect())
}
