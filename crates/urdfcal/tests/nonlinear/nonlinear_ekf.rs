//! The EKF over the same parameters as LM: single-pass linearisation error on
//! noise-free data, iterated passes to 1e-9, and the default settings on noisy data.
use crate::nonlinear_common::*;
use urdfcal::calibrate::{EkfConfig, EkfPreset, Method};
use urdfcal::model::Chain;
use urdfcal::params::Group;
use urdfcal::report::PoseErrors;
use urdfcal::sim::paper_robot;
use urdfcal::urdf::Urdf;

const DEFAULT: [Group; 3] = [Group::Positions, Group::Orientations, Group::Tool];

fn ekf_options(cfg: EkfConfig) -> urdfcal::calibrate::CalibrateOptions {
    let mut o = lm_options(&DEFAULT, false);
    o.method = Method::Ekf;
    o.nonlinear.ekf = cfg;
    o
}

#[test]
fn ekf_single_pass_linearisation_error_and_iterated_passes() {
    let urdf = Urdf::baxter();
    let chain = Chain::baxter_left_arm();
    let nominal = chain.nominal_params(v3(0.03, 0.04, 0.1));
    let probe = sim(
        robot_with_truth(&urdf, chain.clone(), nominal.clone(), nominal.clone()),
        0.0,
        150,
        30,
    );
    let lm = run(&probe, &lm_options(&DEFAULT, false));
    let kept = lm.identifiability.as_ref().unwrap().kept.clone();
    // 5 mm / 10 mrad errors on the identifiable parameters.
    let truth = perturbed(&chain, &nominal, &kept, 5e-3, 10e-3, 31);
    let s = sim(
        robot_with_truth(&urdf, chain.clone(), nominal, truth.clone()),
        0.0,
        150,
        32,
    );
    // A vague prior (30 m, 30 rad): the batch solution is then least squares (to
    // ~1e-11; with 1 m and 1 rad the prior still pulls the weakly determined w2 tilt
    // by 2e-8 rad).
    let vague = EkfConfig {
        prior_std_m: 30.0,
        prior_std_rad: 30.0,
        ..EkfConfig::default()
    };
    let one = run(&s, &ekf_options(vague));
    assert_eq!(one.estimated, kept);
    let (w1, name) = worst(&chain, &one.params, &truth, &kept);
    let val = |c: &urdfcal::calibrate::Calibration| {
        PoseErrors::of(&chain.kinematics(c.params.as_slice()), &s.validate)
            .summary()
            .vs_truth
            .unwrap()
            .mean_m
    };
    let v1 = val(&one);
    println!(
        "EKF, one pass, noise-free: worst parameter error {w1:.3e} ({name}), validation {v1:.3e} m"
    );
    // Single pass: the early steps linearise far from the truth; the error is small but
    // far above round-off.
    assert!(w1 > 1e-8 && w1 < 1e-3, "{w1:e}");
    assert!(v1 > 1e-9 && v1 < 1e-4, "{v1:e}");
    // Iterated passes converge to the batch solution: the truth.
    let many = run(&s, &ekf_options(EkfConfig { passes: 5, ..vague }));
    let (w5, name) = worst(&chain, &many.params, &truth, &kept);
    let changes = &many.ekf.as_ref().unwrap().pass_changes;
    println!(
        "EKF, 5 passes: worst parameter error {w5:.3e} ({name}), pass changes {:?}",
        changes
            .iter()
            .map(|c| format!("{c:.1e}"))
            .collect::<Vec<_>>()
    );
    assert!(w5 < 1e-9, "{w5:e}");
    assert!(changes[4] < 1e-9);
    assert_eq!(many.kf_history.as_ref().unwrap().ncols(), 1 + 5 * 150);
}

#[test]
fn default_ekf_on_noisy_paper_data_is_close_to_lm() {
    let s = sim(paper_robot(&Urdf::baxter(), true).unwrap(), 1e-3, 150, 33);
    let chain = &s.robot.chain;
    let val = |c: &urdfcal::calibrate::Calibration| {
        PoseErrors::of(&chain.kinematics(c.params.as_slice()), &s.validate).summary()
    };
    let lm = run(&s, &lm_options(&DEFAULT, false));
    let ekf = run(&s, &ekf_options(EkfConfig::default()));
    let summary = ekf.ekf.as_ref().unwrap();
    assert_eq!(summary.config.prior_std_m, 5e-3);
    assert_eq!(summary.config.prior_std_rad, 10e-3);
    assert!(ekf.covariance.is_some());
    // NIS ≈ 3 per pose when R is right.
    assert!((summary.nis_mean - 3.0).abs() < 1.0, "{}", summary.nis_mean);
    let (e_lm, e_ekf) = (
        val(&lm).vs_truth.unwrap().mean_m,
        val(&ekf).vs_truth.unwrap().mean_m,
    );
    println!(
        "noisy paper data: LM {:.3} mm, EKF {:.3} mm vs truth",
        e_lm * 1e3,
        e_ekf * 1e3
    );
    assert!(e_ekf < 2.0 * e_lm, "{e_ekf} vs {e_lm}");
    let before = PoseErrors::of(
        &chain.kinematics(s.robot.nominal_params.as_slice()),
        &s.validate,
    )
    .summary();
    assert!(e_ekf < 0.1 * before.vs_truth.unwrap().mean_m);
    // The paper's settings run too; P is then no covariance.
    let paper = run(
        &s,
        &ekf_options(EkfConfig {
            preset: EkfPreset::Paper,
            ..EkfConfig::default()
        }),
    );
    assert!(paper.covariance.is_none());
    println!(
        "EKF with the paper's settings: {:.3} mm",
        val(&paper).vs_truth.unwrap().mean_m * 1e3
    );
    assert!(val(&paper).vs_truth.unwrap().mean_m < before.vs_truth.unwrap().mean_m);
}
