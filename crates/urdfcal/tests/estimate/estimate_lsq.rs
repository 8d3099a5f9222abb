//! Weighted least squares against closed forms, an SVD solution and Monte Carlo.

use crate::estimate_common::*;
use nalgebra::{DMatrix, DVector};
use urdfcal::estimate::lsq::{self, LsqOptions, SigmaSource};
use urdfcal::estimate::{EstimateError, LinearSystem};

/// A small well-conditioned weighted problem: 8 rows, 3 parameters.
fn small() -> (LinearSystem, DMatrix<f64>, DVector<f64>, DVector<f64>) {
    let h = DMatrix::from_row_slice(
        8,
        3,
        &[
            1.0, 0.2, -0.3, //
            0.1, 1.1, 0.4, //
            -0.2, 0.3, 0.9, //
            0.7, -0.6, 0.2, //
            0.5, 0.5, 0.5, //
            -0.4, 0.8, -0.1, //
            0.3, -0.2, -0.7, //
            0.9, 0.1, 0.6,
        ],
    );
    let d = DVector::from_row_slice(&[0.01, -0.02, 0.03, 0.0, 0.05, -0.01, 0.02, 0.04]);
    let z = DVector::from_row_slice(&[0.21, 0.33, -0.12, 0.05, 0.27, 0.18, -0.09, 0.36]);
    let sigma = DVector::from_row_slice(&[1.0, 2.0, 0.5, 1.5, 1.0, 0.8, 1.2, 2.5]);
    let sys = LinearSystem::uniform(h.clone(), d.clone(), z.clone(), 1)
        .unwrap()
        .with_row_sigma(sigma.clone())
        .unwrap();
    let w = DMatrix::from_diagonal(&sigma.map(|s| 1.0 / (s * s)));
    (sys, h, &z - &d, w.diagonal())
}

#[test]
fn matches_the_normal_equations_on_a_small_weighted_case() {
    let (sys, h, b, w) = small();
    let fit = lsq::solve(&sys, &LsqOptions::default()).unwrap();
    // Closed form: x = (Hᵀ W H)⁻¹ Hᵀ W b, cov = σ̂² (Hᵀ W H)⁻¹.
    let wm = DMatrix::from_diagonal(&w);
    let info = h.transpose() * &wm * &h;
    let inv = info.clone().try_inverse().unwrap();
    let x = &inv * h.transpose() * &wm * &b;
    let r = &b - &h * &x;
    let rss = (r.transpose() * &wm * &r)[(0, 0)];
    let s2 = rss / 5.0;
    assert!(
        max_abs_diff(&fit.estimate, &x) < 1e-13,
        "{}",
        fit.estimate - x
    );
    assert!((fit.weighted_rss - rss).abs() < 1e-15);
    assert_eq!(fit.dof, 5);
    assert!((fit.sigma_hat.unwrap() - s2.sqrt()).abs() < 1e-14);
    assert!(rel_diff(&fit.covariance, &(inv * s2)) < 1e-12);
    assert!(max_abs_diff(&fit.residuals, &r) < 1e-15);
}

#[test]
fn matches_an_svd_solution_on_a_robot_like_problem() {
    let p = problem(3, 150, 1e-3);
    let fit = lsq::solve(&p.sys, &LsqOptions::default()).unwrap();
    let b = p.sys.z() - p.sys.d();
    let svd = p.sys.h().clone().svd(true, true);
    let x = svd.solve(&b, 1e-12).unwrap();
    let dx = max_abs_diff(&fit.estimate, &x);
    eprintln!("QR vs SVD: {dx:.2e} m; rcond {:.3e}", fit.rcond);
    assert!(dx < 1e-12, "{dx:e}");
    // Covariance from the SVD: σ² V Σ⁻² Vᵀ.
    let v = svd.v_t.unwrap().transpose();
    let s2 = fit.sigma * fit.sigma;
    let cov =
        &v * DMatrix::from_diagonal(&svd.singular_values.map(|s| s2 / (s * s))) * v.transpose();
    assert!(rel_diff(&fit.covariance, &cov) < 1e-10);
    assert!(fit.rcond > 1e-2 && fit.rcond <= 1.0);
}

#[test]
fn covariance_matches_the_empirical_covariance_of_500_trials() {
    let p = problem(47, 150, 1e-3);
    let opts = LsqOptions {
        sigma: SigmaSource::Known(p.sigma),
        ..LsqOptions::default()
    };
    let predicted = lsq::solve(&p.sys, &opts).unwrap().covariance;
    let info = predicted.clone().try_inverse().unwrap();
    let mut rng = rng(2024);
    let trials = 500;
    let mut sum_outer = DMatrix::zeros(N_PARAMS, N_PARAMS);
    let (mut maha, mut s2) = (0.0, 0.0);
    for _ in 0..trials {
        let sys = renoise(&p, &mut rng);
        let fit = lsq::solve(&sys, &LsqOptions::default()).unwrap();
        let e = &fit.estimate - &p.truth;
        sum_outer += &e * e.transpose();
        maha += (e.transpose() * &info * &e)[(0, 0)];
        s2 += fit.sigma_hat.unwrap().powi(2);
    }
    let empirical = sum_outer / trials as f64;
    let ratios: Vec<f64> = (0..N_PARAMS)
        .map(|i| empirical[(i, i)] / predicted[(i, i)])
        .collect();
    let mean_ratio = ratios.iter().sum::<f64>() / N_PARAMS as f64;
    let maha = maha / trials as f64;
    let s2 = s2 / trials as f64 / (p.sigma * p.sigma);
    eprintln!(
        "empirical/predicted variance: mean {mean_ratio:.3}, range {:.3}..{:.3}; \
         mean Mahalanobis {maha:.2} (expect 17); mean sigma_hat²/σ² {s2:.4}",
        ratios.iter().cloned().fold(f64::INFINITY, f64::min),
        ratios.iter().cloned().fold(0.0, f64::max)
    );
    // Each ratio has sd sqrt(2/500) = 6 %: 25 % is 4 sd; the mean over 17 ~10 % .
    assert!(ratios.iter().all(|r| (r - 1.0).abs() < 0.25), "{ratios:?}");
    assert!((mean_ratio - 1.0).abs() < 0.10, "{mean_ratio}");
    // E[eᵀ C⁻¹ e] = n checks the full matrix, off-diagonals included (sd ~1.5 %).
    assert!((maha / 17.0 - 1.0).abs() < 0.10, "{maha}");
    // σ̂² is unbiased (sd of the mean ~0.3 %).
    assert!((s2 - 1.0).abs() < 0.02, "{s2}");
}

#[test]
fn known_sigma_scales_the_covariance() {
    let p = problem(53, 150, 1e-3);
    let known = |s| LsqOptions {
        sigma: SigmaSource::Known(s),
        ..LsqOptions::default()
    };
    let a = lsq::solve(&p.sys, &known(1e-3)).unwrap();
    let b = lsq::solve(&p.sys, &known(2e-3)).unwrap();
    let est = lsq::solve(&p.sys, &LsqOptions::default()).unwrap();
    assert_eq!(a.estimate, b.estimate);
    assert!(rel_diff(&(&a.covariance * 4.0), &b.covariance) < 1e-14);
    let s = est.sigma_hat.unwrap();
    assert_eq!(est.sigma, s);
    assert!((s / 1e-3 - 1.0).abs() < 0.1, "{s}");
    assert!(rel_diff(&(&a.covariance * (s * s / 1e-6)), &est.covariance) < 1e-12);
}

#[test]
fn row_sigma_equals_manual_row_scaling() {
    let p = problem(59, 60, 1e-3);
    let mut rng = rng(8);
    let sig = DVector::from_fn(180, |_, _| 1e-3 * (0.3 + normal(&mut rng).abs()));
    let weighted = lsq::solve(
        &p.sys.clone().with_row_sigma(sig.clone()).unwrap(),
        &LsqOptions {
            sigma: SigmaSource::Known(1.0),
            ..LsqOptions::default()
        },
    )
    .unwrap();
    let mut h = p.sys.h().clone();
    let mut b = p.sys.z() - p.sys.d();
    for i in 0..180 {
        h.row_mut(i).unscale_mut(sig[i]);
        b[i] /= sig[i];
    }
    let manual = lsq::solve(
        &LinearSystem::uniform(h, DVector::zeros(180), b, 3).unwrap(),
        &LsqOptions {
            sigma: SigmaSource::Known(1.0),
            ..LsqOptions::default()
        },
    )
    .unwrap();
    assert!(max_abs_diff(&weighted.estimate, &manual.estimate) < 1e-13);
    assert!(rel_diff(&weighted.covariance, &manual.covariance) < 1e-12);
    assert!((weighted.weighted_rss - manual.weighted_rss).abs() < 1e-9 * manual.weighted_rss);
}

#[test]
fn rank_deficiency_names_the_dependent_columns() {
    let p = problem(61, 150, 1e-3);
    let mut h = p.sys.h().clone();
    // Column 7 = column 3 + 2 · column 11: an exact dependence.
    let c = h.column(3) + h.column(11) * 2.0;
    h.set_column(7, &c);
    let sys = LinearSystem::uniform(h, p.sys.d().clone(), p.sys.z().clone(), 3).unwrap();
    let names: Vec<String> = (0..17).map(|i| format!("p{i}")).collect();
    let opts = LsqOptions {
        column_names: Some(names),
        ..LsqOptions::default()
    };
    let e = lsq::solve(&sys, &opts).unwrap_err();
    eprintln!("{e}");
    let EstimateError::RankDeficient {
        rank,
        params,
        rcond,
        dependent,
        ..
    } = &e
    else {
        panic!("expected RankDeficient, got {e}");
    };
    assert_eq!((*rank, *params), (16, 17));
    assert!(*rcond < 1e-13);
    let mut idx: Vec<usize> = dependent.iter().map(|c| c.index).collect();
    idx.sort();
    assert_eq!(idx, vec![3, 7, 11]);
    // Null vector in scaled coordinates ∝ (‖c3‖ e3 + 2‖c11‖ e11 − ‖c7‖ e7): signs.
    let w = |i| dependent.iter().find(|c| c.index == i).unwrap().weight;
    assert!(w(3) * w(11) > 0.0 && w(3) * w(7) < 0.0);
    let msg = e.to_string();
    assert!(
        msg.contains("rank 16 of 17") && msg.contains("`p7`"),
        "{msg}"
    );
}

#[test]
fn zero_column_is_rank_deficient() {
    let p = problem(67, 30, 1e-3);
    let mut h = p.sys.h().clone();
    h.column_mut(5).fill(0.0);
    let sys = LinearSystem::uniform(h, p.sys.d().clone(), p.sys.z().clone(), 3).unwrap();
    match lsq::solve(&sys, &LsqOptions::default()) {
        Err(EstimateError::RankDeficient {
            dependent, rank, ..
        }) => {
            assert_eq!(rank, 16);
            assert_eq!(dependent.len(), 1);
            assert_eq!(dependent[0].index, 5);
            assert!((dependent[0].weight - 1.0).abs() < 1e-12);
        }
        other => panic!("expected RankDeficient, got {other:?}"),
    }
}

#[test]
fn ill_conditioning_is_judged_after_column_scaling() {
    // Columns of 1e-6 m and 1e3 scale: badly scaled but independent. Unscaled
    // σ_min/σ_max would be ~1e-9; after column scaling the problem is fine.
    let p = problem(71, 50, 1e-3);
    let mut h = p.sys.h().clone();
    h.column_mut(0).scale_mut(1e-6);
    h.column_mut(1).scale_mut(1e3);
    let sys = LinearSystem::uniform(h.clone(), p.sys.d().clone(), p.sys.z().clone(), 3).unwrap();
    let fit = lsq::solve(&sys, &LsqOptions::default()).unwrap();
    assert!(fit.rcond > 1e-3, "{}", fit.rcond);
    let plain = lsq::solve(&p.sys, &LsqOptions::default()).unwrap();
    assert!((fit.estimate[0] * 1e-6 / plain.estimate[0] - 1.0).abs() < 1e-9);
    assert!((fit.estimate[1] * 1e3 / plain.estimate[1] - 1.0).abs() < 1e-9);
}

#[test]
fn underdetermined_and_zero_dof_are_errors() {
    let h = DMatrix::<f64>::identity(2, 3);
    let sys = LinearSystem::uniform(h, DVector::zeros(2), DVector::zeros(2), 1).unwrap();
    assert_eq!(
        lsq::solve(&sys, &LsqOptions::default()).unwrap_err(),
        EstimateError::Underdetermined { rows: 2, params: 3 }
    );
    let sq = LinearSystem::uniform(
        DMatrix::identity(3, 3),
        DVector::zeros(3),
        DVector::zeros(3),
        3,
    )
    .unwrap();
    let e = lsq::solve(&sq, &LsqOptions::default()).unwrap_err();
    assert!(e.to_string().contains("0 degrees of freedom"), "{e}");
    let ok = lsq::solve(
        &sq,
        &LsqOptions {
            sigma: SigmaSource::Known(1.0),
            ..LsqOptions::default()
        },
    )
    .unwrap();
    assert_eq!(ok.sigma_hat, None);
}

#[test]
fn prior_augmented_matches_its_closed_form() {
    let (sys, h, b, w) = small();
    let mu = DVector::from_row_slice(&[0.1, 0.2, -0.1]);
    let pp = DMatrix::from_row_slice(
        3,
        3,
        &[0.04, 0.01, 0.0, 0.01, 0.09, -0.02, 0.0, -0.02, 0.05],
    );
    let sigma = 0.3;
    let fit = lsq::solve_with_prior(&sys, &mu, &pp, sigma, &LsqOptions::default()).unwrap();
    // x = (Hᵀ W H / σ² + P⁻¹)⁻¹ (Hᵀ W b / σ² + P⁻¹ μ).
    let wm = DMatrix::from_diagonal(&w) / (sigma * sigma);
    let pinv = pp.clone().try_inverse().unwrap();
    let info = h.transpose() * &wm * &h + &pinv;
    let cov = info.try_inverse().unwrap();
    let x = &cov * (h.transpose() * &wm * &b + &pinv * &mu);
    assert!(max_abs_diff(&fit.estimate, &x) < 1e-13);
    assert!(rel_diff(&fit.covariance, &cov) < 1e-12);
    assert_eq!(fit.sigma, sigma);
}

#[test]
fn tight_prior_returns_the_prior_and_vague_prior_returns_lsq() {
    let p = problem(73, 150, 1e-3);
    let eye = DMatrix::<f64>::identity(17, 17);
    let plain = lsq::solve(&p.sys, &LsqOptions::default()).unwrap();
    let vague =
        lsq::solve_with_prior(&p.sys, &p.x0, &(&eye * 1e4), 1e-3, &LsqOptions::default()).unwrap();
    let tight = lsq::solve_with_prior(&p.sys, &p.x0, &(&eye * 1e-20), 1e-3, &LsqOptions::default())
        .unwrap();
    assert!(max_abs_diff(&vague.estimate, &plain.estimate) < 1e-12);
    assert!(max_abs_diff(&tight.estimate, &p.x0) < 1e-12);
    // A rank-deficient design is rescued by the prior.
    let mut h = p.sys.h().clone();
    h.column_mut(4).fill(0.0);
    let sys = LinearSystem::uniform(h, p.sys.d().clone(), p.sys.z().clone(), 3).unwrap();
    let fit =
        lsq::solve_with_prior(&sys, &p.x0, &(&eye * 1e-4), 1e-3, &LsqOptions::default()).unwrap();
    assert!((fit.estimate[4] - p.x0[4]).abs() < 1e-15);
    assert!((fit.covariance[(4, 4)] - 1e-4).abs() < 1e-18);
    // A prior that is not positive definite is rejected.
    let e = lsq::solve_with_prior(&p.sys, &p.x0, &(&eye * 0.0), 1e-3, &LsqOptions::default())
        .unwrap_err();
    assert!(e.to_string().contains("not positive definite"), "{e}");
}

#[test]
fn non_finite_input_is_rejected_with_its_position() {
    let mut h = DMatrix::<f64>::identity(4, 2);
    h[(2, 1)] = f64::INFINITY;
    let e = LinearSystem::uniform(h, DVector::zeros(4), DVector::zeros(4), 2).unwrap_err();
    assert_eq!(e.to_string(), "non-finite value in H[2, 1] = inf");
    let e = LinearSystem::uniform(
        DMatrix::identity(4, 2),
        DVector::zeros(4),
        DVector::zeros(3),
        2,
    )
    .unwrap_err();
    assert!(matches!(
        e,
        EstimateError::DimensionMismatch {
            expected: 4,
            found: 3,
            ..
        }
    ));
}
