//! Levenberg–Marquardt solver: closed forms, certified reference data, noise-free
//! recovery, Monte Carlo covariance, robust losses, terminations, large problems.

use crate::lm_common::{arm30_params, identifiable_params, jacobian_error, stacked, Arm, Param};
use nalgebra::{DMatrix, DMatrixViewMut, DVector, DVectorViewMut};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use urdfcal::estimate::lm::{
    solve, LeastSquaresProblem, LmError, LmOptions, Loss, SigmaSource, Termination,
};

/// `r = A x − b`, `rows` rows per block.
struct Linear {
    a: DMatrix<f64>,
    b: DVector<f64>,
    rows: usize,
}

impl LeastSquaresProblem for Linear {
    fn n_params(&self) -> usize {
        self.a.ncols()
    }
    fn n_blocks(&self) -> usize {
        self.a.nrows() / self.rows
    }
    fn block_rows(&self, _: usize) -> usize {
        self.rows
    }
    fn eval_block(
        &self,
        x: &DVector<f64>,
        i: usize,
        mut r: DVectorViewMut<'_, f64>,
        jac: Option<DMatrixViewMut<'_, f64>>,
    ) {
        let a = self.a.rows(i * self.rows, self.rows);
        r.copy_from(&(a * x - self.b.rows(i * self.rows, self.rows)));
        if let Some(mut j) = jac {
            j.copy_from(&a);
        }
    }
}

fn random_matrix(m: usize, n: usize, seed: u64) -> DMatrix<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    DMatrix::from_fn(m, n, |_, _| rng.random_range(-1.0..1.0))
}

#[test]
fn linear_problem_equals_closed_form_least_squares() {
    let a = random_matrix(40, 6, 1);
    let b = DVector::from_iterator(40, random_matrix(40, 1, 2).iter().copied());
    let p = Linear {
        a: a.clone(),
        b: b.clone(),
        rows: 2,
    };
    let rep = solve(&p, &DVector::zeros(6), &LmOptions::default()).unwrap();
    let x_ls = a.clone().svd(true, true).solve(&b, 0.0).unwrap();
    assert!(rep.termination.converged(), "{:?}", rep.termination);
    assert!(
        (&rep.x - &x_ls).abs().max() < 1e-10,
        "{}",
        (&rep.x - &x_ls).abs().max()
    );
    let cost_ls = 0.5 * (&a * &x_ls - &b).norm_squared();
    assert!((rep.cost - cost_ls).abs() < 1e-12 * cost_ls);
    // Covariance: σ̂² (AᵀA)⁻¹ with σ̂² = RSS / (m − n).
    let s2 = 2.0 * cost_ls / 34.0;
    let cov = (a.transpose() * &a).try_inverse().unwrap() * s2;
    let got = rep.covariance.as_ref().unwrap();
    assert!((got - &cov).abs().max() < 1e-10 * cov.abs().max());
    assert_eq!(rep.sigma_source, SigmaSource::Estimated);
    assert!((rep.sigma.unwrap() - s2.sqrt()).abs() < 1e-12);
    assert_eq!(rep.rank, 6);
    assert!(!rep.rank_deficient);
    let json: serde_json::Value = serde_json::to_value(&rep).unwrap();
    assert_eq!(json["termination"], format!("{:?}", rep.termination));
    assert_eq!(json["weights"].as_array().unwrap().len(), 20);
}

/// κ(A) ≈ 1e7 with columns in units from 1e-6 to 1e6: normal equations would lose
/// κ² ε ≈ 1 of relative accuracy; the streamed QR keeps κ ε.
#[test]
fn ill_conditioned_linear_problem_keeps_qr_accuracy() {
    let mut a = random_matrix(60, 5, 3);
    let c0 = a.column(0).into_owned();
    let noise = random_matrix(60, 1, 4);
    a.set_column(1, &(c0 + noise.column(0) * 1e-7));
    for (j, s) in [1e-6, 1e6, 1.0, 1e3, 1e-3].iter().enumerate() {
        a.column_mut(j).scale_mut(*s);
    }
    let sv = a.clone().normalize_columns_copy().singular_values();
    let kappa = sv.max() / sv.min();
    assert!(kappa > 1e6, "κ = {kappa}");
    let x_true = DVector::from_vec(vec![1e6, -2e-6, 0.5, 3e-3, -7e2]);
    let b = &a * &x_true;
    // The same problem through the (column-scaled) normal equations, for contrast.
    let d = DVector::from_iterator(5, a.column_iter().map(|c| c.norm()));
    let a_s = DMatrix::from_fn(60, 5, |i, j| a[(i, j)] / d[j]);
    let ne = (a_s.transpose() * &a_s).cholesky().unwrap();
    let x_ne = ne.solve(&(a_s.transpose() * &b)).component_div(&d);
    let p = Linear { a, b, rows: 3 };
    let rep = solve(&p, &DVector::zeros(5), &LmOptions::default()).unwrap();
    let rel = |x: &DVector<f64>| -> f64 {
        (0..5)
            .map(|k| ((x[k] - x_true[k]) / x_true[k]).abs())
            .fold(0.0, f64::max)
    };
    // Measured: QR 3.2e-10, normal equations 4.4e-2.
    assert!(rel(&rep.x) < 1e-8, "{}", rel(&rep.x));
    assert!(
        rel(&x_ne) > 1e-4,
        "normal equations unexpectedly accurate: {}",
        rel(&x_ne)
    );
    assert!(!rep.rank_deficient);
}

trait NormalizeColumns {
    fn normalize_columns_copy(self) -> Self;
}
impl NormalizeColumns for DMatrix<f64> {
    fn normalize_columns_copy(mut self) -> Self {
        for mut c in self.column_iter_mut() {
            let n = c.norm();
            c /= n;
        }
        self
    }
}

/// Rosenbrock: `r = (10 (x₂ − x₁²), 1 − x₁)`, minimum `(1, 1)` (Moré, Garbow, Hillstrom).
struct Rosenbrock;

impl LeastSquaresProblem for Rosenbrock {
    fn n_params(&self) -> usize {
        2
    }
    fn n_blocks(&self) -> usize {
        1
    }
    fn block_rows(&self, _: usize) -> usize {
        2
    }
    fn eval_block(
        &self,
        x: &DVector<f64>,
        _: usize,
        mut r: DVectorViewMut<'_, f64>,
        jac: Option<DMatrixViewMut<'_, f64>>,
    ) {
        r[0] = 10.0 * (x[1] - x[0] * x[0]);
        r[1] = 1.0 - x[0];
        if let Some(mut j) = jac {
            j[(0, 0)] = -20.0 * x[0];
            j[(0, 1)] = 10.0;
            j[(1, 0)] = -1.0;
        }
    }
}

#[test]
fn rosenbrock_converges_from_standard_starting_points() {
    let x = DVector::from_vec(vec![-1.2, 1.0]);
    assert!(jacobian_error(&Rosenbrock, &x, 1e-6) < 1e-8);
    for factor in [1.0, 10.0, 100.0] {
        let rep = solve(&Rosenbrock, &(&x * factor), &LmOptions::default()).unwrap();
        assert!(
            rep.termination.converged(),
            "{factor}: {:?}",
            rep.termination
        );
        assert!((rep.x[0] - 1.0).abs() < 1e-10 && (rep.x[1] - 1.0).abs() < 1e-10);
        assert!(rep.cost < 1e-25, "{}", rep.cost);
        assert!(rep.history.len() == rep.iterations && rep.iterations < 100);
    }
}

#[test]
fn max_iterations_is_reported_with_the_last_iterate() {
    let opts = LmOptions {
        max_iterations: 3,
        ..Default::default()
    };
    let rep = solve(&Rosenbrock, &DVector::from_vec(vec![-1.2, 1.0]), &opts).unwrap();
    assert_eq!(rep.termination, Termination::MaxIterations);
    assert!(!rep.termination.converged());
    assert_eq!(rep.iterations, 3);
    assert_eq!(rep.history.len(), 3);
    // The reported cost is the cost at the reported x.
    let (r, _) = stacked(&Rosenbrock, &rep.x);
    assert!((rep.cost - 0.5 * r.norm_squared()).abs() < 1e-14 * rep.cost.max(1.0));
    assert!(rep.cost < rep.initial_cost);
}

/// NIST StRD Misra1a (public domain): `y = b1 (1 − exp(−b2 x))`, 14 observations.
const MISRA1A: [(f64, f64); 14] = [
    (10.07, 77.6),
    (14.73, 114.9),
    (17.94, 141.1),
    (23.93, 190.8),
    (29.61, 239.9),
    (35.18, 289.0),
    (40.02, 332.8),
    (44.82, 378.4),
    (50.76, 434.8),
    (55.05, 477.3),
    (61.01, 536.8),
    (66.40, 593.1),
    (75.47, 689.1),
    (81.78, 760.0),
];

struct Misra1a;

impl LeastSquaresProblem for Misra1a {
    fn n_params(&self) -> usize {
        2
    }
    fn n_blocks(&self) -> usize {
        MISRA1A.len()
    }
    fn block_rows(&self, _: usize) -> usize {
        1
    }
    fn eval_block(
        &self,
        b: &DVector<f64>,
        i: usize,
        mut r: DVectorViewMut<'_, f64>,
        jac: Option<DMatrixViewMut<'_, f64>>,
    ) {
        let (y, x) = MISRA1A[i];
        let e = (-b[1] * x).exp();
        r[0] = b[0] * (1.0 - e) - y;
        if let Some(mut j) = jac {
            j[(0, 0)] = 1.0 - e;
            j[(0, 1)] = b[0] * x * e;
        }
    }
}

#[test]
fn misra1a_matches_nist_certified_values() {
    let certified = [2.3894212918e2, 5.5015643181e-4];
    let certified_sd = [2.7070075241e0, 7.2668688436e-6];
    let certified_rss = 1.2455138894e-1;
    assert!(jacobian_error(&Misra1a, &DVector::from_vec(vec![250.0, 5e-4]), 1e-7) < 1e-7);
    for start in [[500.0, 1e-4], [250.0, 5e-4]] {
        let rep = solve(
            &Misra1a,
            &DVector::from_vec(start.to_vec()),
            &LmOptions::default(),
        )
        .unwrap();
        assert!(rep.termination.converged(), "{:?}", rep.termination);
        let se = rep.standard_errors.as_ref().unwrap();
        for k in 0..2 {
            assert!(
                ((rep.x[k] - certified[k]) / certified[k]).abs() < 1e-9,
                "b{} = {}",
                k + 1,
                rep.x[k]
            );
            assert!(
                ((se[k] - certified_sd[k]) / certified_sd[k]).abs() < 1e-8,
                "sd{} = {}",
                k + 1,
                se[k]
            );
        }
        assert!((2.0 * rep.cost / certified_rss - 1.0).abs() < 1e-9);
    }
}

fn arm10(poses: usize, sigma: f64, seed: u64) -> (Arm, DVector<f64>) {
    Arm::random(
        vec![2, 1],
        identifiable_params(&[2, 1], false),
        poses,
        sigma,
        seed,
    )
}

fn perturbed(x: &DVector<f64>, size: f64, seed: u64) -> DVector<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    x.map(|v| v + rng.random_range(-size..size))
}

#[test]
fn arm_jacobian_matches_finite_differences() {
    let (arm, truth) = arm10(5, 0.0, 7);
    assert!(jacobian_error(&arm, &perturbed(&truth, 0.1, 1), 1e-6) < 1e-8);
    let (axes, free) = arm30_params();
    let mut all = free.clone();
    all.push(Param::Offset(0));
    all.push(Param::Link(0, 2));
    let (arm, truth) = Arm::random(axes, all, 5, 0.0, 8);
    assert!(jacobian_error(&arm, &perturbed(&truth, 0.1, 2), 1e-6) < 1e-8);
}

#[test]
fn noise_free_arm_is_recovered_exactly() {
    let (arm, truth) = arm10(50, 0.0, 11);
    let rep = solve(&arm, &perturbed(&truth, 0.1, 3), &LmOptions::default()).unwrap();
    assert!(rep.termination.converged(), "{:?}", rep.termination);
    assert!(
        (&rep.x - &truth).abs().max() < 1e-10,
        "{}",
        (&rep.x - &truth).abs().max()
    );
    assert!(rep.cost < 1e-26, "{}", rep.cost);
    assert_eq!((rep.rank, rep.rank_deficient), (10, false));

    let (axes, free) = arm30_params();
    let (arm, truth) = Arm::random(axes, free, 150, 0.0, 12);
    let rep = solve(&arm, &perturbed(&truth, 0.02, 4), &LmOptions::default()).unwrap();
    assert!(rep.termination.converged(), "{:?}", rep.termination);
    assert!(
        (&rep.x - &truth).abs().max() < 1e-10,
        "{}",
        (&rep.x - &truth).abs().max()
    );
    assert!(rep.cost < 1e-26, "{}", rep.cost);
    assert_eq!((rep.rank, rep.rank_deficient), (30, false));
}

#[test]
fn starting_at_the_solution_stops_at_once() {
    let (arm, truth) = arm10(20, 0.0, 13);
    let rep = solve(&arm, &truth, &LmOptions::default()).unwrap();
    assert!(rep.termination.converged());
    assert!(rep.iterations <= 1);
    assert!((&rep.x - &truth).abs().max() < 1e-14);
}

#[test]
fn covariance_matches_monte_carlo_spread() {
    let sigma = 1e-3;
    let (mut arm, truth) = arm10(40, 0.0, 21);
    let opts = LmOptions {
        sigma: Some(sigma),
        ..Default::default()
    };
    let predicted = solve(&arm, &truth, &opts).unwrap().covariance.unwrap();
    let trials = 1000;
    let n = truth.len();
    let mut est = Vec::with_capacity(trials);
    let mut mean_se = DVector::zeros(n);
    for trial in 0..trials {
        arm.remeasure(sigma, 1000 + trial as u64);
        let rep = solve(&arm, &truth, &LmOptions::default()).unwrap();
        assert!(rep.termination.converged());
        mean_se += rep.standard_errors.unwrap() / trials as f64;
        est.push(rep.x - &truth);
    }
    let mean = est.iter().fold(DVector::zeros(n), |a, e| a + e) / trials as f64;
    let mut mc = DMatrix::zeros(n, n);
    for e in &est {
        let d = e - &mean;
        mc += &d * d.transpose() / (trials - 1) as f64;
    }
    for k in 0..n {
        let sp = predicted[(k, k)].sqrt();
        let sm = mc[(k, k)].sqrt();
        assert!(
            (sm / sp - 1.0).abs() < 0.1,
            "param {k}: MC {sm:.3e} predicted {sp:.3e}"
        );
        assert!(
            (mean_se[k] / sp - 1.0).abs() < 0.1,
            "param {k}: estimated-σ SE {:.3e}",
            mean_se[k]
        );
        for l in 0..n {
            let cp = predicted[(k, l)] / (predicted[(k, k)] * predicted[(l, l)]).sqrt();
            let cm = mc[(k, l)] / (mc[(k, k)] * mc[(l, l)]).sqrt();
            assert!(
                (cp - cm).abs() < 0.1,
                "correlation ({k},{l}): {cm:.3} vs {cp:.3}"
            );
        }
    }
}

#[test]
fn robust_losses_downweight_planted_outliers() {
    let sigma = 1e-3;
    let (mut arm, truth) = arm10(200, sigma, 31);
    let start = perturbed(&truth, 0.05, 6);
    let clean_err = (solve(&arm, &start, &LmOptions::default()).unwrap().x - &truth).norm();
    // Every tenth pose is off by 50 σ in a random direction.
    let planted: Vec<usize> = (0..200).filter(|i| i % 10 == 3).collect();
    arm.plant_outliers(&planted, 50.0 * sigma, 5);
    let plain = solve(&arm, &start, &LmOptions::default()).unwrap();
    let plain_err = (&plain.x - &truth).norm();
    assert!(
        plain_err > 5.0 * clean_err,
        "{plain_err:.2e} vs clean {clean_err:.2e}"
    );
    assert!(plain.downweighted.is_empty());
    assert!(plain.weights.iter().all(|w| *w == 1.0));
    for loss in [Loss::Huber(3.0), Loss::Cauchy(3.0)] {
        let opts = LmOptions {
            loss,
            sigma: Some(sigma),
            ..Default::default()
        };
        let rep = solve(&arm, &start, &opts).unwrap();
        assert!(
            rep.termination.converged(),
            "{loss:?}: {:?}",
            rep.termination
        );
        let err = (&rep.x - &truth).norm();
        // Measured: clean 5.0e-4, plain 3.5e-3, Huber 6.4e-4, Cauchy 5.8e-4.
        assert!(
            err < 1.5 * clean_err,
            "{loss:?}: {err:.2e} vs clean {clean_err:.2e}"
        );
        assert!(
            4.0 * err < plain_err,
            "{loss:?}: {err:.2e} vs plain {plain_err:.2e}"
        );
        let listed: Vec<usize> = rep.downweighted.iter().map(|(i, _)| *i).collect();
        for b in &planted {
            assert!(listed.contains(b), "{loss:?}: outlier {b} not listed");
            assert!(
                rep.weights[*b] < 0.1,
                "{loss:?}: weight {}",
                rep.weights[*b]
            );
        }
        let false_alarms = listed.iter().filter(|b| !planted.contains(b)).count();
        assert!(
            false_alarms <= 9,
            "{loss:?}: {false_alarms} clean blocks listed"
        );
        for (i, w) in &rep.downweighted {
            assert_eq!(rep.weights[*i], *w);
        }
    }
}

#[test]
fn rank_deficient_problem_is_flagged() {
    // The first link's component along its own joint axis slides with the base
    // translation: 11 parameters, rank 10.
    let mut free = identifiable_params(&[2, 1], false);
    free.push(Param::Link(0, 2));
    let (arm, truth) = Arm::random(vec![2, 1], free, 30, 0.0, 41);
    let rep = solve(&arm, &perturbed(&truth, 0.05, 7), &LmOptions::default()).unwrap();
    assert_eq!(rep.rank, 10);
    assert!(rep.rank_deficient);
    assert!(rep.singular_values[10] < 1e-8 * rep.singular_values[0]);
    // The fit itself is still exact.
    assert!(rep.cost < 1e-24, "{}", rep.cost);
    let full = solve(
        &arm10(30, 0.0, 41).0,
        &perturbed(&truth.rows(0, 10).into_owned(), 0.05, 7),
        &LmOptions::default(),
    )
    .unwrap();
    assert!(!full.rank_deficient);
}

#[test]
fn hundred_thousand_blocks_run() {
    let sigma = 1e-3;
    let (arm, truth) = arm10(100_000, sigma, 51);
    let rep = solve(&arm, &perturbed(&truth, 0.02, 8), &LmOptions::default()).unwrap();
    assert!(rep.termination.converged(), "{:?}", rep.termination);
    assert_eq!(
        (rep.blocks, rep.rows, rep.weights.len()),
        (100_000, 300_000, 100_000)
    );
    let se = rep.standard_errors.as_ref().unwrap();
    for k in 0..10 {
        assert!((rep.x[k] - truth[k]).abs() < 5.0 * se[k], "param {k}");
    }
    assert!((rep.sigma.unwrap() / sigma - 1.0).abs() < 0.01);
}

#[test]
fn results_do_not_depend_on_the_number_of_threads() {
    let (arm, truth) = arm10(5000, 1e-3, 61);
    let start = perturbed(&truth, 0.02, 9);
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| solve(&arm, &start, &LmOptions::default()).unwrap())
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a.x, b.x);
    assert_eq!(a.cost, b.cost);
}

/// A problem whose residual is NaN in one block.
struct NanAt(usize);

impl LeastSquaresProblem for NanAt {
    fn n_params(&self) -> usize {
        1
    }
    fn n_blocks(&self) -> usize {
        4
    }
    fn block_rows(&self, _: usize) -> usize {
        1
    }
    fn eval_block(
        &self,
        x: &DVector<f64>,
        i: usize,
        mut r: DVectorViewMut<'_, f64>,
        jac: Option<DMatrixViewMut<'_, f64>>,
    ) {
        r[0] = if i == self.0 {
            f64::NAN
        } else {
            x[0] - i as f64
        };
        if let Some(mut j) = jac {
            j[(0, 0)] = 1.0;
        }
    }
}

#[test]
fn invalid_input_is_an_error_not_a_panic() {
    let x = DVector::from_vec(vec![0.0]);
    assert!(matches!(
        solve(&NanAt(2), &x, &LmOptions::default()),
        Err(LmError::NonFinite {
            block: 2,
            row: 0,
            ..
        })
    ));
    assert!(matches!(
        solve(&NanAt(9), &DVector::zeros(2), &LmOptions::default()),
        Err(LmError::DimensionMismatch {
            expected: 1,
            got: 2
        })
    ));
    assert!(matches!(
        solve(
            &NanAt(9),
            &DVector::from_vec(vec![f64::INFINITY]),
            &LmOptions::default()
        ),
        Err(LmError::NonFiniteStart { index: 0, .. })
    ));
    let bad = LmOptions {
        loss: Loss::Huber(-1.0),
        ..Default::default()
    };
    let err = solve(&NanAt(9), &x, &bad).unwrap_err();
    assert!(err.to_string().contains("loss threshold"), "{err}");
    let ok = solve(&NanAt(9), &x, &LmOptions::default()).unwrap();
    assert!((ok.x[0] - 1.5).abs() < 1e-12);
}
