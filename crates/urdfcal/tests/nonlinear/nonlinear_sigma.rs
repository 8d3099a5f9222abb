//! Honest statistics: measured with σ = 0.1 mm but calibrated with the default 1 mm
//! assumed (the poses file has no `sigma` column), the fit reports the a-posteriori σ
//! (≈ 0.1 mm), and its standard errors, bound and noise floor use it unless the stated
//! σ is trusted (`sigma_fixed`).
use crate::nonlinear_common::*;
use urdfcal::calibrate::report::CalibrationReport;
use urdfcal::calibrate::{calibrate, CalibrateOptions, Method};
use urdfcal::params::Group;
use urdfcal::sim::paper_robot;
use urdfcal::urdf::Urdf;

#[test]
fn the_posterior_sigma_replaces_an_assumed_one() {
    let mut s = sim(paper_robot(&Urdf::baxter(), true).unwrap(), 1e-4, 150, 21);
    s.identify.set_sigma(None);
    s.validate.set_sigma(None);
    let chain = &s.robot.chain;
    let run = |method, fixed: bool| {
        let mut o = match method {
            Method::Lm => lm_options(&[Group::Positions, Group::Orientations, Group::Tool], false),
            m => CalibrateOptions {
                method: m,
                ..CalibrateOptions::default()
            },
        };
        o.sigma_fixed = fixed;
        let cal = calibrate(chain, &s.robot.nominal_params, Some(&s.identify), None, &o).unwrap();
        let rep = CalibrationReport::new(
            chain,
            &cal,
            None,
            o.sigma_m,
            Some(&s.identify),
            Some(&s.validate),
        );
        (cal, rep)
    };
    let (cal, rep) = run(Method::Lm, false);
    let scale = cal.residual_scale.unwrap();
    // 450 rows: the scale is known to a few per cent.
    assert!((scale - 0.1).abs() < 0.01, "residual scale {scale}");
    let post = rep.sigma_posterior_m.unwrap();
    assert!((post - 1e-4).abs() < 1e-5, "{post}");
    assert_eq!(rep.sigma_m, 1e-3);
    // lm's own residual scale says the same.
    let lm_scale = cal.lm.as_ref().unwrap().residual_scale;
    assert!(
        (lm_scale / scale - 1.0).abs() < 0.02,
        "{lm_scale} vs {scale}"
    );
    // The noise floor is that of σ = 0.1 mm, not 1 mm.
    let floor = rep.noise_floor_mean_m;
    assert!((floor / 1.596e-4 - 1.0).abs() < 0.1, "{floor}");
    // Trusting the stated 1 mm gives 1/scale times larger standard errors and bound.
    let (cal_fixed, rep_fixed) = run(Method::Lm, true);
    let (se, se_fixed) = (cal.std_errors().unwrap(), cal_fixed.std_errors().unwrap());
    for (a, b) in se.iter().zip(se_fixed.iter()) {
        assert!((a / b - scale).abs() < 1e-9 * scale, "{a} vs {b}");
    }
    let (b, bf) = (rep.bound.unwrap(), rep_fixed.bound.unwrap());
    assert!((b.vs_truth_mean_m / bf.vs_truth_mean_m - scale).abs() < 1e-9);
    assert!((rep_fixed.noise_floor_mean_m - 1.5957691216057308e-3).abs() < 1e-12);
    assert!(rep_fixed.sigma_fixed && !rep.sigma_fixed);
    // The honest bound predicts the accuracy reached against the truth; the stated
    // σ's is ten times too pessimistic.
    let achieved = rep
        .validate
        .as_ref()
        .unwrap()
        .after
        .vs_truth
        .unwrap()
        .mean_m;
    let ratio = achieved / b.vs_truth_mean_m;
    assert!(
        ratio > 0.6 && ratio < 1.6,
        "achieved {achieved} vs bound {b:?}"
    );
    assert!(achieved < 0.2 * bf.vs_truth_mean_m, "{achieved} vs {bf:?}");
    // The linear methods get the same treatment.
    let (lsq, rep_lsq) = run(Method::Lsq, false);
    assert!(
        lsq.residual_scale.unwrap() > 1.0,
        "orientations are off: lsq cannot fit"
    );
    assert!(rep_lsq.sigma_posterior_m.unwrap() > 1e-4);
}

/// Beyond `ANALYSIS_MAX_POSES` poses the analysis and the solution check run on an evenly
/// spaced subset; the fit uses every pose and lands on the truth.
#[test]
fn large_pose_sets_take_the_subset_path() {
    let n = urdfcal::params::selection::ANALYSIS_MAX_POSES + 500;
    let s = sim(paper_robot(&Urdf::baxter(), true).unwrap(), 1e-3, n, 5);
    let o = lm_options(&[Group::Positions, Group::Orientations, Group::Tool], false);
    let cal = calibrate(
        &s.robot.chain,
        &s.robot.nominal_params,
        Some(&s.identify),
        None,
        &o,
    )
    .unwrap();
    let lm = cal.lm.as_ref().unwrap();
    assert!(lm.converged, "{lm:?}");
    assert_eq!(lm.rows, 3 * n);
    // The paper's tool point on w2's axis: its tilt is fixed at the solution, as with
    // fewer poses.
    assert!(lm.refit.is_some());
    let d = fk_difference(&s.robot.chain, &cal.params, &s.robot.true_params, 200, 3);
    // 3500 poses at σ = 1 mm: about 0.1 mm mean against the truth; 0.5 mm at worst.
    assert!(d < 5e-4, "largest tool-point difference to the truth {d} m");
}

/// σ = 0 (noise-free) in the poses file and as the stated σ: every method runs (the σ
/// is floored at `SIGMA_FLOOR_M` for the weights), lsq, kf and lm recover the
/// noise-free truth to 1e-9 m on the validation poses, ekf (one linearised pass) comes
/// within 0.1 mm, and nothing is NaN.
#[test]
fn zero_sigma_means_noise_free_and_every_method_works() {
    use urdfcal::report::PoseErrors;
    let mut s = sim(paper_robot(&Urdf::baxter(), false).unwrap(), 0.0, 60, 5);
    let n = s.identify.len();
    s.identify.set_sigma(Some(vec![0.0; n]));
    assert_eq!(
        s.identify.sigmas(0.0),
        vec![urdfcal::data::SIGMA_FLOOR_M; n]
    );
    let chain = &s.robot.chain;
    for (method, tol) in [
        (Method::Lsq, 1e-9),
        (Method::Kf, 1e-9),
        (Method::Lm, 1e-9),
        (Method::Ekf, 1e-4),
    ] {
        let mut o = match method {
            Method::Lm | Method::Ekf => {
                let mut o =
                    lm_options(&[Group::Positions, Group::Orientations, Group::Tool], false);
                o.method = method;
                o
            }
            m => CalibrateOptions {
                method: m,
                ..CalibrateOptions::default()
            },
        };
        o.sigma_m = 0.0;
        let cal = calibrate(chain, &s.robot.nominal_params, Some(&s.identify), None, &o)
            .unwrap_or_else(|e| panic!("{method:?}: {e}"));
        let kin = chain.kinematics(cal.params.as_slice());
        let truth = PoseErrors::of(&kin, &s.validate)
            .summary()
            .vs_truth
            .unwrap();
        assert!(truth.max_m < tol, "{method:?}: {} m", truth.max_m);
        if let Some(se) = cal.std_errors() {
            assert!(se.iter().all(|v| v.is_finite()), "{method:?}: {se:?}");
        }
    }
}
