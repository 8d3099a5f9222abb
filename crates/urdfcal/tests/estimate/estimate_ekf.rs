//! Extended Kalman filter: equals the KF on linear models, converges on a rotation
//! fit (checked against a closed form and an independent Gauss–Newton).

use crate::estimate_common::*;
use nalgebra::{DMatrix, DMatrixViewMut, DVector, DVectorViewMut, Matrix3, Rotation3, Vector3};
use urdfcal::estimate::ekf::{self, EkfOptions, MeasurementModel};
use urdfcal::estimate::{kf, EstimateError, KfSettings, LinearSystem};

/// `h_k(x) = H_k x + d_k` wrapped as a nonlinear model.
struct Linear<'a>(&'a LinearSystem);

impl MeasurementModel for Linear<'_> {
    fn n_params(&self) -> usize {
        self.0.n_params()
    }
    fn n_steps(&self) -> usize {
        self.0.n_steps()
    }
    fn rows(&self, step: usize) -> usize {
        self.0.step_range(step).1
    }
    fn measured(&self, step: usize, mut z: DVectorViewMut<'_, f64>) {
        z.copy_from(&self.0.z_step(step));
    }
    fn predict(
        &self,
        x: &DVector<f64>,
        step: usize,
        mut h: DVectorViewMut<'_, f64>,
        mut jac: DMatrixViewMut<'_, f64>,
    ) {
        h.copy_from(&(self.0.h_step(step) * x + self.0.d_step(step)));
        jac.copy_from(&self.0.h_step(step));
    }
    fn row_sigma(&self, step: usize, sigma: &mut [f64]) -> bool {
        match self.0.sigma_step(step) {
            Some(s) => {
                sigma.copy_from_slice(s);
                true
            }
            None => false,
        }
    }
}

/// Points `p_k` rotated about z by `θ` and shifted by `t`: `h_k = Rz(θ) p_k + t`,
/// parameters `[θ, t_x, t_y, t_z]`.
struct RotationFit {
    points: Vec<Vector3<f64>>,
    measured: Vec<Vector3<f64>>,
    nan_at: Option<usize>,
}

impl RotationFit {
    fn new(seed: u64, steps: usize, theta: f64, t: Vector3<f64>, sigma: f64) -> Self {
        let mut rng = rng(seed);
        let points: Vec<Vector3<f64>> = (0..steps)
            .map(|_| Vector3::new(normal(&mut rng), normal(&mut rng), normal(&mut rng)) * 0.3)
            .collect();
        let rot = Rotation3::from_axis_angle(&Vector3::z_axis(), theta);
        let measured = points
            .iter()
            .map(|p| {
                rot * p
                    + t
                    + Vector3::new(normal(&mut rng), normal(&mut rng), normal(&mut rng)) * sigma
            })
            .collect();
        RotationFit {
            points,
            measured,
            nan_at: None,
        }
    }

    fn eval(&self, x: &DVector<f64>, k: usize) -> (Vector3<f64>, DMatrix<f64>) {
        let (s, c) = x[0].sin_cos();
        let rz = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
        let drz = Matrix3::new(-s, -c, 0.0, c, -s, 0.0, 0.0, 0.0, 0.0);
        let p = self.points[k];
        let h = rz * p + Vector3::new(x[1], x[2], x[3]);
        let mut jac = DMatrix::zeros(3, 4);
        jac.view_mut((0, 0), (3, 1)).copy_from(&(drz * p));
        jac.view_mut((0, 1), (3, 3)).copy_from(&Matrix3::identity());
        (h, jac)
    }

    /// Closed-form least squares (planar Procrustes): `t = q̄ − Rz(θ) p̄`,
    /// `θ = atan2(Σ p'×q' · z, Σ p'_xy · q'_xy)` on centred points.
    fn closed_form(&self) -> DVector<f64> {
        let n = self.points.len() as f64;
        let pm = self.points.iter().sum::<Vector3<f64>>() / n;
        let qm = self.measured.iter().sum::<Vector3<f64>>() / n;
        let (mut sin, mut cos) = (0.0, 0.0);
        for (p, q) in self.points.iter().zip(&self.measured) {
            let (p, q) = (p - pm, q - qm);
            sin += p.x * q.y - p.y * q.x;
            cos += p.x * q.x + p.y * q.y;
        }
        let theta = sin.atan2(cos);
        let t = qm - Rotation3::from_axis_angle(&Vector3::z_axis(), theta) * pm;
        DVector::from_row_slice(&[theta, t.x, t.y, t.z])
    }

    /// Independent dense Gauss–Newton on the MAP objective
    /// `‖x − x0‖²_{P0⁻¹} + Σ ‖z_k − h_k(x)‖² / σ²` with normal equations.
    fn map_gauss_newton(&self, x0: &DVector<f64>, p0: &DVector<f64>, sigma: f64) -> DVector<f64> {
        let mut x = x0.clone();
        for _ in 0..50 {
            let mut info = DMatrix::from_diagonal(&p0.map(|v| 1.0 / v));
            let mut grad = info.clone() * (x0 - &x);
            for k in 0..self.points.len() {
                let (h, jac) = self.eval(&x, k);
                let r = self.measured[k] - h;
                info += jac.transpose() * &jac / (sigma * sigma);
                grad +=
                    jac.transpose() * DVector::from_column_slice(r.as_slice()) / (sigma * sigma);
            }
            let step = info.cholesky().unwrap().solve(&grad);
            x += &step;
            if step.amax() < 1e-15 {
                break;
            }
        }
        x
    }
}

impl MeasurementModel for RotationFit {
    fn n_params(&self) -> usize {
        4
    }
    fn n_steps(&self) -> usize {
        self.points.len()
    }
    fn rows(&self, _step: usize) -> usize {
        3
    }
    fn measured(&self, step: usize, mut z: DVectorViewMut<'_, f64>) {
        z.copy_from(&self.measured[step]);
    }
    fn predict(
        &self,
        x: &DVector<f64>,
        step: usize,
        mut h: DVectorViewMut<'_, f64>,
        mut jac: DMatrixViewMut<'_, f64>,
    ) {
        let (hv, j) = self.eval(x, step);
        h.copy_from(&hv);
        jac.copy_from(&j);
        if self.nan_at == Some(step) {
            jac[(1, 2)] = f64::NAN;
        }
    }
}

#[test]
fn ekf_on_a_linear_model_equals_the_kf() {
    let p = problem(79, 150, 1e-3);
    for settings in [KfSettings::statistical(p.sigma), KfSettings::paper()] {
        let settings = settings.with_p_diag_history(true);
        let lin = kf::run(p.x0.clone(), &settings, &p.sys).unwrap();
        let ext = ekf::run(
            &Linear(&p.sys),
            p.x0.clone(),
            &settings,
            &EkfOptions::default(),
        )
        .unwrap();
        assert!(max_abs_diff(&lin.estimate, &ext.estimate) < 1e-14);
        assert!(rel_diff(&lin.covariance, &ext.covariance) < 1e-13);
        assert!(rel_diff(&lin.history, &ext.history) < 1e-13);
        assert_eq!(lin.p_diag_history, ext.p_diag_history);
        assert_eq!(ext.history.ncols(), 151);
        for (a, b) in lin.nis.iter().zip(&ext.nis) {
            assert!((a - b).abs() < 1e-9 * a.max(1.0));
        }
    }
}

#[test]
fn ekf_uses_the_model_row_sigma() {
    let p = problem(81, 100, 1e-3);
    let mut rng = rng(4);
    let sig = DVector::from_fn(300, |_, _| 1e-3 * (0.2 + normal(&mut rng).abs()));
    let sys = p.sys.clone().with_row_sigma(sig).unwrap();
    let settings = KfSettings::statistical(1.0);
    let lin = kf::run(p.x0.clone(), &settings, &sys).unwrap();
    let ext = ekf::run(
        &Linear(&sys),
        p.x0.clone(),
        &settings,
        &EkfOptions::default(),
    )
    .unwrap();
    assert!(max_abs_diff(&lin.estimate, &ext.estimate) < 1e-14);
    // Without the row sigmas (R = 1 m²) the answer is different.
    let plain = ekf::run(
        &Linear(&p.sys),
        p.x0.clone(),
        &settings,
        &EkfOptions::default(),
    )
    .unwrap();
    assert!(max_abs_diff(&plain.estimate, &ext.estimate) > 1e-6);
}

#[test]
fn iterated_passes_change_nothing_on_a_linear_model_with_q0() {
    // Gauss–Newton converges in one step on a linear problem: pass 2 reproduces
    // pass 1 (= the exact MAP estimate) up to round-off.
    let p = problem(83, 150, 1e-3);
    let settings = KfSettings::statistical(p.sigma);
    let lin = kf::run(p.x0.clone(), &settings, &p.sys).unwrap();
    let ext = ekf::run(
        &Linear(&p.sys),
        p.x0.clone(),
        &settings,
        &EkfOptions { passes: 3 },
    )
    .unwrap();
    assert_eq!(ext.pass_estimates.len(), 3);
    assert_eq!(ext.history.shape(), (17, 1 + 3 * 150));
    eprintln!("pass changes on a linear model: {:?}", ext.pass_changes);
    assert!(ext.pass_changes[1] < 1e-12 && ext.pass_changes[2] < 1e-12);
    assert!(max_abs_diff(&lin.estimate, &ext.estimate) < 1e-12);
    assert!(rel_diff(&lin.covariance, &ext.covariance) < 1e-9);
}

#[test]
fn rotation_model_jacobian_matches_finite_differences() {
    let model = RotationFit::new(1, 5, 0.2, Vector3::new(0.1, -0.2, 0.3), 0.0);
    let x = DVector::from_row_slice(&[0.37, 0.1, 0.2, -0.3]);
    let eps = 1e-6;
    for k in 0..5 {
        let (_, jac) = model.eval(&x, k);
        for j in 0..4 {
            let mut xp = x.clone();
            let mut xm = x.clone();
            xp[j] += eps;
            xm[j] -= eps;
            let fd = (model.eval(&xp, k).0 - model.eval(&xm, k).0) / (2.0 * eps);
            for i in 0..3 {
                assert!((fd[i] - jac[(i, j)]).abs() < 1e-9, "step {k} [{i},{j}]");
            }
        }
    }
}

#[test]
fn ekf_converges_on_a_rotation_fit_and_passes_improve_it() {
    let sigma = 1e-3;
    let t = Vector3::new(0.4, -0.1, 0.25);
    let model = RotationFit::new(89, 60, 0.3, t, sigma);
    // Start 0.3 rad and ~10 cm off; vague prior (1 rad, 1 m).
    let x0 = DVector::from_row_slice(&[0.0, 0.3, 0.0, 0.2]);
    let prior_sigmas = [1.0, 1.0, 1.0, 1.0];
    let settings = KfSettings::ekf_default(sigma, &prior_sigmas);
    let res = ekf::run(&model, x0.clone(), &settings, &EkfOptions { passes: 6 }).unwrap();
    let ls = model.closed_form();
    let map = model.map_gauss_newton(&x0, &DVector::from_element(4, 1.0), sigma);
    let errs: Vec<f64> = res
        .pass_estimates
        .iter()
        .map(|x| max_abs_diff(x, &map))
        .collect();
    eprintln!(
        "EKF pass errors vs MAP: {errs:?}; MAP vs closed-form LSQ {:.2e}",
        max_abs_diff(&map, &ls)
    );
    // The MAP with a vague prior is the closed-form least squares up to the prior's
    // pull (~P_post/P0 · 0.3 ≈ 1e-7).
    assert!(max_abs_diff(&map, &ls) < 1e-6);
    // One pass lands near the optimum (well within the 0.3 rad start error) ...
    assert!(errs[0] < 1e-2, "{errs:?}");
    // ... each further pass improves it until round-off, and it converges.
    assert!(errs[1] < 0.1 * errs[0], "{errs:?}");
    assert!(errs[2] < errs[1] || errs[2] < 1e-12, "{errs:?}");
    assert!(errs[5] < 1e-10, "{errs:?}");
    // Standard errors are a real covariance: close to the LSQ ones.
    let th_err = (res.estimate[0] - 0.3).abs();
    assert!(
        th_err < 5.0 * res.std_errors[0],
        "θ off by {th_err} vs sd {}",
        res.std_errors[0]
    );
    assert_eq!(res.history.shape(), (4, 1 + 6 * 60));
    assert_eq!(res.history.column(6 * 60).into_owned(), res.estimate);
}

#[test]
fn non_finite_model_output_and_bad_options_are_errors() {
    let mut model = RotationFit::new(97, 10, 0.1, Vector3::zeros(), 1e-3);
    model.nan_at = Some(5);
    let settings = KfSettings::ekf_default(1e-3, &[1.0; 4]);
    let e = ekf::run(&model, DVector::zeros(4), &settings, &EkfOptions::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "non-finite value in step 5: model Jacobian[1, 2] = NaN"
    );
    model.nan_at = None;
    let e = ekf::run(
        &model,
        DVector::zeros(4),
        &settings,
        &EkfOptions { passes: 0 },
    )
    .unwrap_err();
    assert!(matches!(e, EstimateError::InvalidSetting { .. }));
    let e = ekf::run(&model, DVector::zeros(3), &settings, &EkfOptions::default()).unwrap_err();
    assert!(matches!(
        e,
        EstimateError::DimensionMismatch {
            expected: 4,
            found: 3,
            ..
        }
    ));
    let zero = KfSettings::ekf_default(0.0, &[0.0; 4]);
    let e = ekf::run(&model, DVector::zeros(4), &zero, &EkfOptions { passes: 2 }).unwrap_err();
    assert_eq!(
        e,
        EstimateError::InnovationNotPositiveDefinite {
            step: 0,
            pass: Some(1)
        }
    );
    assert!(e.to_string().contains("at step 0 of pass 1"), "{e}");
}
