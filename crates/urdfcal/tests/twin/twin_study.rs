//! `calibrate::twin_study`: one trial against `simulate_twin` + `compare` done by hand,
//! the full bound's wrapper against the plain estimation bound, the effects table's
//! rows.

use super::twin_effects::robot;
use urdfcal::calibrate::compare::{compare, CompareData};
use urdfcal::calibrate::twin_study::*;
use urdfcal::report::estimation_bound;
use urdfcal::sim::twin::{simulate_twin, Effect, TwinOptions};
use urdfcal::sim::SimOptions;
use urdfcal::urdf::Urdf;

fn small(seed: u64) -> SimOptions {
    SimOptions {
        seed,
        n_identify: 40,
        n_validate: 20,
        ..SimOptions::default()
    }
}

#[test]
fn a_trial_is_the_comparison_of_its_simulation_and_its_bound_reduces_to_the_plain_one() {
    let urdf = Urdf::baxter();
    let twin = TwinOptions::default();
    let r = robot(Some([1e-3, -0.8e-3, 0.5e-3, 0.5e-3, -0.4e-3, 0.8e-3]));
    let methods = twin_study_methods(&urdf, &r.chain, &twin, false).unwrap();
    assert_eq!(methods.len(), 5);
    let t = run_twin_trial(r.clone(), &urdf, &small(4), &twin, &methods).unwrap();
    // The same by hand.
    let (sim, rec) = simulate_twin(r, &urdf, &small(4), &twin).unwrap();
    let data = CompareData {
        identify: &sim.identify,
        validate: &sim.validate,
        sweeps: Some(&sim.sweeps),
        truth: Some(&sim.robot.true_params),
        sigma_m: twin_sigma(),
    };
    let c = compare(&sim.robot.chain, &sim.robot.nominal_params, &data, &methods);
    assert_eq!(c.methods, t.trial.methods);
    let fb = twin_full_bound(
        &urdf,
        &sim.robot.chain,
        &sim.robot.true_params,
        &twin.joint_noise_variance(),
        &rec.compliance,
        nalgebra::Vector3::from(twin.gravity),
        &c,
        &sim.identify,
        &sim.validate,
        twin_sigma(),
    )
    .unwrap();
    assert_eq!(fb, t.full_bound);
    // Without joint noise and compliance the full bound is the plain estimation bound
    // of the parameters lm estimated (report::information, another code path).
    let kept = &c.methods[3].result.as_ref().unwrap().0.estimated;
    let zero = vec![0.0; 7];
    let plain = twin_full_bound(
        &urdf,
        &sim.robot.chain,
        &sim.robot.true_params,
        &zero,
        &zero,
        nalgebra::Vector3::from(twin.gravity),
        &c,
        &sim.identify,
        &sim.validate,
        twin_sigma(),
    )
    .unwrap()
    .unwrap();
    let eb = estimation_bound(
        &sim.robot.chain,
        &sim.robot.true_params,
        kept,
        &sim.identify,
        &sim.validate,
        twin_sigma(),
    )
    .unwrap();
    assert!(
        (plain.vs_truth_mean_m - eb.vs_truth_mean_m).abs() < 1e-12 * eb.vs_truth_mean_m.max(1e-9)
    );
    assert!(
        (plain.vs_measured_mean_m - eb.vs_measured_mean_m).abs() < 1e-9 * eb.vs_measured_mean_m
    );
    // The noise floor: the validation poses' own σ.
    let f: f64 = (0..sim.validate.len())
        .map(|i| 2.0 * sim.validate.sigma_of(i, 1.0) * (2.0 / std::f64::consts::PI).sqrt())
        .sum::<f64>()
        / sim.validate.len() as f64;
    assert!(
        (t.noise_floor_m - f).abs() < 1e-15,
        "{} {f}",
        t.noise_floor_m
    );
    let ratio = ratio_to_full_bound(std::slice::from_ref(&t), "lm (geometry + compliance)");
    let lm = c.methods[4]
        .result
        .as_ref()
        .unwrap()
        .1
        .vs_truth
        .unwrap()
        .mean_m;
    assert_eq!(ratio, vec![Some(lm / fb.unwrap().vs_truth_mean_m)]);
}

#[test]
fn the_effects_table_has_all_all_but_alone_and_none() {
    let rows = effect_configs();
    assert_eq!(rows.len(), 2 + 2 * Effect::ALL.len());
    assert_eq!(rows[0].effects, Effect::ALL.to_vec());
    assert!(rows.last().unwrap().effects.is_empty());
    for (k, e) in Effect::ALL.iter().enumerate() {
        assert!(!rows[1 + k].effects.contains(e) && rows[1 + k].effects.len() == 4);
        assert_eq!(rows[6 + k].effects, vec![*e]);
        assert_eq!(rows[6 + k].label, format!("{e} alone"));
    }
}
