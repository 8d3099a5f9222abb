//! Linear Kalman filter against batch least squares and its own invariants.

use crate::estimate_common::*;
use nalgebra::{DMatrix, DVector, Matrix3xX, SMatrix};
use urdfcal::estimate::lsq::{self, LsqOptions, SigmaSource};
use urdfcal::estimate::{
    kf, Covariance, CovarianceUpdate, EstimateError, KfSettings, LinearSystem, StepNoise,
};

#[test]
fn kf_with_q0_and_vague_prior_equals_batch_lsq() {
    for seed in 1..=3 {
        let p = problem(seed, 150, 1e-3);
        let filt = kf::run(p.x0.clone(), &KfSettings::statistical(p.sigma), &p.sys).unwrap();
        let opts = LsqOptions {
            sigma: SigmaSource::Known(p.sigma),
            ..LsqOptions::default()
        };
        let ls = lsq::solve(&p.sys, &opts).unwrap();
        let dx = max_abs_diff(&filt.estimate, &ls.estimate);
        let dp = rel_diff(&filt.covariance, &ls.covariance);
        eprintln!("seed {seed}: |x_kf - x_lsq| = {dx:.2e} m, rel |P - cov| = {dp:.2e}");
        assert!(dx < 1e-9, "seed {seed}: KF differs from LSQ by {dx:e} m");
        // The prior adds P0⁻¹ = 1 to an information of ~1e8: relative 1e-8.
        assert!(
            dp < 1e-5,
            "seed {seed}: covariance differs by {dp:e} (relative)"
        );
        // Both are close to the truth (a sanity check, 5σ of the estimate).
        let err = (&ls.estimate - &p.truth)
            .component_div(&ls.std_errors)
            .amax();
        assert!(
            err < 5.0,
            "seed {seed}: LSQ {err} standard errors from the truth"
        );
    }
}

#[test]
fn kf_with_q0_equals_prior_augmented_lsq_to_round_off() {
    // An informative prior (the paper's P0) with statistical R: the KF is the exact
    // MAP solution, whatever P0 is.
    let p = problem(7, 150, 1e-3);
    let p0 = 1e-4;
    let settings = KfSettings::new(
        Covariance::Isotropic(p0),
        Covariance::Isotropic(0.0),
        Covariance::Isotropic(p.sigma * p.sigma),
    );
    let filt = kf::run(p.x0.clone(), &settings, &p.sys).unwrap();
    let prior = DMatrix::identity(N_PARAMS, N_PARAMS) * p0;
    let map =
        lsq::solve_with_prior(&p.sys, &p.x0, &prior, p.sigma, &LsqOptions::default()).unwrap();
    let dx = max_abs_diff(&filt.estimate, &map.estimate);
    let dp = rel_diff(&filt.covariance, &map.covariance);
    eprintln!("KF vs MAP: {dx:.2e} m, covariance {dp:.2e} relative");
    assert!(dx < 1e-12, "{dx:e}");
    assert!(dp < 1e-8, "{dp:e}");
}

#[test]
fn noise_free_data_recovered_by_kf_and_lsq() {
    let p = problem(11, 150, 0.0);
    let ls = lsq::solve(&p.sys, &LsqOptions::default()).unwrap();
    let filt = kf::run(p.x0.clone(), &KfSettings::statistical(1e-3), &p.sys).unwrap();
    let (e_ls, e_kf) = (
        max_abs_diff(&ls.estimate, &p.truth),
        max_abs_diff(&filt.estimate, &p.truth),
    );
    eprintln!("noise-free: LSQ {e_ls:.2e} m, KF {e_kf:.2e} m");
    assert!(e_ls < 1e-12, "{e_ls:e}");
    assert!(e_kf < 1e-9, "{e_kf:e}");
    assert!(ls.weighted_rss < 1e-24);
}

#[test]
fn joseph_and_paper_covariance_forms_agree_for_the_optimal_gain() {
    let p = problem(5, 150, 1e-3);
    for settings in [KfSettings::statistical(1e-3), KfSettings::paper()] {
        let joseph = kf::run(p.x0.clone(), &settings, &p.sys).unwrap();
        let simple = kf::run(
            p.x0.clone(),
            &settings
                .clone()
                .with_covariance_update(CovarianceUpdate::Simple),
            &p.sys,
        )
        .unwrap();
        let dx = max_abs_diff(&joseph.estimate, &simple.estimate);
        let dp = rel_diff(&simple.covariance, &joseph.covariance);
        eprintln!("Joseph vs simple: {dx:.2e} m, P {dp:.2e} relative");
        assert!(dx < 1e-10, "{dx:e}");
        assert!(dp < 1e-6, "{dp:e}");
        assert!(joseph.covariance.clone().cholesky().is_some());
    }
}

#[test]
fn random_walk_q_tracks_a_drifting_parameter() {
    // Parameter 0 drifts by 30 mm over 150 steps; the others stay constant.
    let steps = 150;
    let p = problem(13, steps, 1e-3);
    let mut rng = rng(99);
    let drift = |k: usize| 0.03 * k as f64 / steps as f64;
    let mut z = DVector::zeros(3 * steps);
    for k in 0..steps {
        let mut xk = p.truth.clone();
        xk[0] += drift(k);
        let zk = p.sys.h_step(k) * &xk + p.sys.d_step(k);
        for i in 0..3 {
            z[3 * k + i] = zk[i] + p.sigma * normal(&mut rng);
        }
    }
    let sys = LinearSystem::uniform(p.sys.h().clone(), p.sys.d().clone(), z, 3).unwrap();
    let still = kf::run(p.x0.clone(), &KfSettings::statistical(p.sigma), &sys).unwrap();
    // Random-walk std per step ~ the drift per step (0.2 mm).
    let mut q = DVector::zeros(N_PARAMS);
    q[0] = (2e-4_f64).powi(2);
    let settings = KfSettings::new(
        Covariance::Isotropic(KfSettings::VAGUE_PRIOR_VARIANCE),
        Covariance::Diagonal(q),
        Covariance::Isotropic(p.sigma * p.sigma),
    );
    let walk = kf::run(p.x0.clone(), &settings, &sys).unwrap();
    let rms = |hist: &DMatrix<f64>| {
        let s: f64 = (100..steps)
            .map(|k| (hist[(0, k + 1)] - p.truth[0] - drift(k)).powi(2))
            .sum();
        (s / (steps - 100) as f64).sqrt()
    };
    let (e_still, e_walk) = (rms(&still.history), rms(&walk.history));
    eprintln!("tracking RMS over steps 100..150: Q=0 {e_still:.2e} m, Q>0 {e_walk:.2e} m");
    assert!(e_walk < 0.3 * e_still, "Q>0 {e_walk:e} vs Q=0 {e_still:e}");
    assert!(e_walk < 3e-3);
}

#[test]
fn paper_settings_differ_from_lsq_and_are_invariant_to_common_scaling() {
    let p = problem(17, 150, 1e-3);
    let ls = lsq::solve(&p.sys, &LsqOptions::default()).unwrap();
    let base = kf::run(p.x0.clone(), &KfSettings::paper(), &p.sys).unwrap();
    let d_ls = max_abs_diff(&base.estimate, &ls.estimate);
    eprintln!("paper settings vs LSQ: {d_ls:.2e} m");
    assert!(
        d_ls > 1e-4,
        "paper settings should not reproduce LSQ ({d_ls:e})"
    );
    // mm² instead of m² (1e6) and the other way (1e-6): same estimate, P scaled.
    for factor in [1e6, 1e-6, 3.7] {
        let scaled = kf::run(p.x0.clone(), &KfSettings::paper().scaled(factor), &p.sys).unwrap();
        let dx = max_abs_diff(&scaled.estimate, &base.estimate);
        let dp = rel_diff(&(&scaled.covariance / factor), &base.covariance);
        assert!(dx < 1e-12, "factor {factor}: estimate moved by {dx:e}");
        assert!(dp < 1e-10, "factor {factor}: P/factor differs by {dp:e}");
    }
}

#[test]
fn nis_is_chi_square_with_m_dof_when_settings_are_right() {
    let p = problem(19, 150, 1e-3);
    let filt = kf::run(p.x0.clone(), &KfSettings::statistical(p.sigma), &p.sys).unwrap();
    assert_eq!(filt.nis.len(), 150);
    assert_eq!(filt.innovations.len(), 450);
    // After the first steps the prior no longer matters: E[NIS] = 3, sd of the mean
    // over 130 steps sqrt(6/130) = 0.21.
    let mean = filt.nis[20..].iter().sum::<f64>() / 130.0;
    eprintln!("mean NIS over steps 20..150: {mean:.3}");
    assert!((mean - 3.0).abs() < 0.65, "{mean}");
    // With R a hundred times too small the NIS is a hundred times too large.
    let wrong = kf::run(
        p.x0.clone(),
        &KfSettings::statistical(p.sigma / 10.0),
        &p.sys,
    )
    .unwrap();
    let mean_wrong = wrong.nis[20..].iter().sum::<f64>() / 130.0;
    assert!(mean_wrong > 30.0 * mean, "{mean_wrong}");
}

#[test]
fn per_row_sigma_matches_weighted_lsq() {
    let p = problem(23, 150, 1e-3);
    let mut rng = rng(5);
    let sig = DVector::from_fn(450, |_, _| 1e-3 * (0.5 + 1.5 * normal(&mut rng).abs()));
    let sys = p.sys.clone().with_row_sigma(sig).unwrap();
    let filt = kf::run(p.x0.clone(), &KfSettings::statistical(1.0), &sys).unwrap();
    let opts = LsqOptions {
        sigma: SigmaSource::Known(1.0),
        ..LsqOptions::default()
    };
    let ls = lsq::solve(&sys, &opts).unwrap();
    let dx = max_abs_diff(&filt.estimate, &ls.estimate);
    assert!(dx < 1e-9, "{dx:e}");
    assert!(rel_diff(&filt.covariance, &ls.covariance) < 1e-5);
    // The weights matter: unweighted LSQ differs.
    let plain = lsq::solve(&p.sys, &LsqOptions::default()).unwrap();
    assert!(max_abs_diff(&plain.estimate, &ls.estimate) > 1e-6);
}

#[test]
fn step_api_accepts_fixed_size_and_full_matrices() {
    let p = problem(29, 40, 1e-3);
    let settings = KfSettings::statistical(p.sigma);
    let reference = kf::run(p.x0.clone(), &settings, &p.sys).unwrap();
    // Matrix3xX + explicit full R per step.
    let r = DMatrix::identity(3, 3) * (p.sigma * p.sigma);
    let mut a = kf::LinearKf::new(p.x0.clone(), &settings).unwrap();
    // SMatrix<3, 17> + per-row sigma.
    let mut b = kf::LinearKf::new(p.x0.clone(), &settings).unwrap();
    let sig = [p.sigma; 3];
    for k in 0..40 {
        let h3: Matrix3xX<f64> = Matrix3xX::from_iterator(17, p.sys.h_step(k).iter().copied());
        let hs: SMatrix<f64, 3, 17> = SMatrix::from_iterator(p.sys.h_step(k).iter().copied());
        let (d, z) = (p.sys.d_step(k), p.sys.z_step(k));
        a.update(&h3, &d, &z, StepNoise::Covariance(r.as_view()))
            .unwrap();
        b.update(
            &hs,
            &d.into_owned(),
            &z.into_owned(),
            StepNoise::Sigma(&sig),
        )
        .unwrap();
    }
    assert_eq!(a.steps(), 40);
    assert!(max_abs_diff(a.estimate(), &reference.estimate) < 1e-15);
    assert!(max_abs_diff(b.estimate(), &reference.estimate) < 1e-15);
    assert_eq!(a.history(), reference.history);
    assert_eq!(b.covariance(), &reference.covariance);
}

#[test]
fn full_and_diagonal_settings_match_isotropic() {
    let p = problem(31, 60, 1e-3);
    let iso = kf::run(p.x0.clone(), &KfSettings::statistical(p.sigma), &p.sys).unwrap();
    let full = KfSettings::new(
        Covariance::Full(DMatrix::identity(17, 17) * KfSettings::VAGUE_PRIOR_VARIANCE),
        Covariance::Diagonal(DVector::zeros(17)),
        Covariance::Full(DMatrix::identity(3, 3) * (p.sigma * p.sigma)),
    );
    let full = kf::run(p.x0.clone(), &full, &p.sys).unwrap();
    assert!(max_abs_diff(&iso.estimate, &full.estimate) < 1e-15);
    // A correlated R changes the answer.
    let mut rc = DMatrix::identity(3, 3) * (p.sigma * p.sigma);
    rc[(0, 1)] = 0.5 * p.sigma * p.sigma;
    rc[(1, 0)] = rc[(0, 1)];
    let corr = KfSettings::new(
        Covariance::Isotropic(1.0),
        Covariance::Isotropic(0.0),
        Covariance::Full(rc),
    );
    let corr = kf::run(p.x0.clone(), &corr, &p.sys).unwrap();
    assert!(max_abs_diff(&iso.estimate, &corr.estimate) > 1e-7);
}

#[test]
fn p_diag_history_is_recorded_and_never_grows_with_q0() {
    let p = problem(37, 50, 1e-3);
    let settings = KfSettings::statistical(p.sigma).with_p_diag_history(true);
    let filt = kf::run(p.x0.clone(), &settings, &p.sys).unwrap();
    let hist = filt.p_diag_history.unwrap();
    assert_eq!(hist.shape(), (17, 51));
    assert!(hist.column(0).iter().all(|v| *v == 1.0));
    assert_eq!(hist.column(50).into_owned(), filt.covariance.diagonal());
    for k in 0..50 {
        for i in 0..17 {
            assert!(
                hist[(i, k + 1)] <= hist[(i, k)] * (1.0 + 1e-12),
                "step {k} param {i}"
            );
        }
    }
    assert_eq!(filt.history.column(0).into_owned(), p.x0);
    assert_eq!(filt.history.column(50).into_owned(), filt.estimate);
    assert_eq!(filt.std_errors, filt.covariance.diagonal().map(f64::sqrt));
}

#[test]
fn input_errors_are_reported_with_their_step() {
    let p = problem(41, 10, 1e-3);
    let settings = KfSettings::statistical(1e-3);
    let mut kf = kf::LinearKf::new(p.x0.clone(), &settings).unwrap();
    let d = DVector::zeros(3);
    // Wrong column count.
    let h16 = DMatrix::<f64>::zeros(3, 16);
    let e = kf.update(&h16, &d, &d, StepNoise::Default).unwrap_err();
    assert!(
        matches!(
            e,
            EstimateError::DimensionMismatch {
                expected: 17,
                found: 16,
                ..
            }
        ),
        "{e}"
    );
    // NaN in z at step 1 (after one good step).
    kf.update(
        &p.sys.h_step(0),
        &p.sys.d_step(0),
        &p.sys.z_step(0),
        StepNoise::Default,
    )
    .unwrap();
    let mut z = p.sys.z_step(1).into_owned();
    z[2] = f64::NAN;
    let e = kf
        .update(&p.sys.h_step(1), &p.sys.d_step(1), &z, StepNoise::Default)
        .unwrap_err();
    assert_eq!(e.to_string(), "non-finite value in step 1: z[2] = NaN");
    assert_eq!(kf.steps(), 1);
    // Sigma of the wrong length.
    let e = kf
        .update(
            &p.sys.h_step(1),
            &p.sys.d_step(1),
            &p.sys.z_step(1),
            StepNoise::Sigma(&[1e-3; 2]),
        )
        .unwrap_err();
    assert!(e.to_string().contains("step 1: sigma length"), "{e}");
    // Bad settings.
    let neg = KfSettings::new(
        Covariance::Isotropic(-1.0),
        Covariance::Isotropic(0.0),
        Covariance::Isotropic(1.0),
    );
    let e = kf::LinearKf::new(p.x0.clone(), &neg).unwrap_err();
    assert!(matches!(e, EstimateError::InvalidSetting { .. }), "{e}");
    let r2 = KfSettings::new(
        Covariance::Isotropic(1.0),
        Covariance::Isotropic(0.0),
        Covariance::Diagonal(DVector::from_element(2, 1.0)),
    );
    let e = kf::run(p.x0.clone(), &r2, &p.sys).unwrap_err();
    assert!(e.to_string().contains("step 0: R size"), "{e}");
    let p0 = KfSettings::new(
        Covariance::Full(DMatrix::identity(3, 3)),
        Covariance::Isotropic(0.0),
        Covariance::Isotropic(1.0),
    );
    assert!(matches!(
        kf::LinearKf::new(p.x0.clone(), &p0).unwrap_err(),
        EstimateError::DimensionMismatch {
            expected: 17,
            found: 3,
            ..
        }
    ));
}

#[test]
fn zero_noise_and_zero_prior_fail_at_the_first_step() {
    let p = problem(43, 10, 1e-3);
    let none = KfSettings::new(
        Covariance::Isotropic(0.0),
        Covariance::Isotropic(0.0),
        Covariance::Isotropic(0.0),
    );
    let e = kf::run(p.x0.clone(), &none, &p.sys).unwrap_err();
    assert_eq!(
        e,
        EstimateError::InnovationNotPositiveDefinite {
            step: 0,
            pass: None
        }
    );
    assert!(e.to_string().contains("at step 0;"), "{e}");
    // Noise-free measurements (R = 0) with a proper prior are fine while H P Hᵀ > 0.
    let exact = KfSettings::new(
        Covariance::Isotropic(1.0),
        Covariance::Isotropic(0.0),
        Covariance::Isotropic(0.0),
    );
    kf::run(p.x0.clone(), &exact, &problem(43, 3, 0.0).sys).unwrap();
}
