//! Monte Carlo: the axis error of the TLS fit against first-order theory.
//!
//! Configuration: 60 points at 1° steps on a circle of radius 100 mm, Gaussian noise of
//! 0.02 mm per coordinate. Theory: the normal's error is `N(0, σ² S⁻¹)` in the tangent
//! plane, `S` the in-plane scatter of the centred noise-free points. With principal
//! standard deviations `a = σ/√s1`, `b = σ/√s2`, the angle error is
//! `|δ| = ρ g(φ)` in polar coordinates `(ρ, φ)` of a standard 2-D normal, with
//! `g² = a² cos² φ + b² sin² φ`, so `P(|δ| ≤ m) = (1/2π) ∫ (1 - exp(-m²/(2 g²))) dφ`.
//! The median solves `P = 1/2`; the integrand is smooth and periodic, so the trapezoid
//! rule converges exponentially. None of this uses the fitting code.

use crate::axis_common::{angle, gauss, random_rotation, Circle};
use nalgebra::{Matrix2, Point3, Vector2, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use urdfcal::axis::{combine, fit_axis, AxisFitOptions};

const SIGMA: f64 = 2e-5;
const RADIUS: f64 = 0.1;
const N: usize = 60;
const TRIALS: usize = 2000;

fn config_angles() -> Vec<f64> {
    (0..N).map(|k| (k as f64).to_radians()).collect()
}

/// In-plane scatter of the centred noise-free points, in the circle's own basis.
fn in_plane_scatter(angles: &[f64], r: f64) -> Matrix2<f64> {
    let q: Vec<Vector2<f64>> = angles
        .iter()
        .map(|t| Vector2::new(r * t.cos(), r * t.sin()))
        .collect();
    let mean = q.iter().sum::<Vector2<f64>>() / q.len() as f64;
    q.iter().map(|p| (p - mean) * (p - mean).transpose()).sum()
}

/// Median of `sqrt(a² X² + b² Y²)`, X, Y standard normal (see the module docs).
fn median_angle(a: f64, b: f64) -> f64 {
    let cdf = |m: f64| {
        let k = 4096;
        (0..k)
            .map(|i| {
                let phi = std::f64::consts::TAU * i as f64 / k as f64;
                let g2 = (a * phi.cos()).powi(2) + (b * phi.sin()).powi(2);
                1.0 - (-m * m / (2.0 * g2)).exp()
            })
            .sum::<f64>()
            / k as f64
    };
    let (mut lo, mut hi) = (0.0, 10.0 * a.max(b));
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if cdf(mid) < 0.5 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn median_formula_matches_closed_forms() {
    // Isotropic: Rayleigh median a sqrt(2 ln 2). One-dimensional limit: half-normal
    // median 0.674489750196082 b.
    let m = median_angle(1.0, 1.0);
    assert!((m - (2.0 * 2f64.ln()).sqrt()).abs() < 1e-12, "{m}");
    let m = median_angle(1e-9, 1.0);
    assert!((m - 0.674_489_750_196_082).abs() < 1e-6, "{m}");
}

fn principal(s: &Matrix2<f64>) -> (f64, f64, Vector2<f64>, Vector2<f64>) {
    let e = s.symmetric_eigen();
    let (i, j) = if e.eigenvalues[0] > e.eigenvalues[1] {
        (0, 1)
    } else {
        (1, 0)
    };
    (
        e.eigenvalues[i],
        e.eigenvalues[j],
        e.eigenvectors.column(i).into_owned(),
        e.eigenvectors.column(j).into_owned(),
    )
}

#[test]
fn median_axis_error_matches_tls_theory_and_covariance_is_calibrated() {
    let angles = config_angles();
    let s = in_plane_scatter(&angles, RADIUS);
    let (s1, s2, w1, w2) = principal(&s);
    let (a, b) = (SIGMA / s1.sqrt(), SIGMA / s2.sqrt());
    let theory = median_angle(a, b);

    let mut rng = ChaCha8Rng::seed_from_u64(20);
    let mut errors = Vec::with_capacity(TRIALS);
    // Errors in the principal basis (w1, w2) of S, carried into 3-D per trial.
    let mut emp = Matrix2::zeros();
    let mut rep = Matrix2::zeros();
    let mut sigma_hat_mean = 0.0;
    for _ in 0..TRIALS {
        let rot = random_rotation(&mut rng);
        let centre = Point3::new(0.4, -0.3, 0.9);
        let circle = Circle::new(rot * Vector3::z(), centre, RADIUS, rot * Vector3::x());
        let pts: Vec<_> = circle
            .points(&angles)
            .into_iter()
            .map(|p| p + Vector3::from_fn(|_, _| SIGMA * gauss(&mut rng)))
            .collect();
        let fit = fit_axis(&pts, Some(&angles), &AxisFitOptions::default()).unwrap();
        assert!(fit.direction.dot(&circle.d) > 0.0, "wrong sign");
        assert!(fit.warnings.is_empty(), "{:?}", fit.warnings);
        errors.push(angle(&fit.direction, &circle.d));
        // Tangent directions of the principal axes: the normal tilts about w_k^perp;
        // the error component along the in-plane direction t is (n̂ - n) · t.
        let t1 = circle.e1 * w1.x + circle.e2 * w1.y;
        let t2 = circle.e1 * w2.x + circle.e2 * w2.y;
        let dn = fit.direction.into_inner() - circle.d.into_inner();
        let z = Vector2::new(dn.dot(&t1), dn.dot(&t2));
        emp += z * z.transpose();
        let c = fit.covariance;
        rep += Matrix2::new(
            t1.dot(&(c * t1)),
            t1.dot(&(c * t2)),
            t2.dot(&(c * t1)),
            t2.dot(&(c * t2)),
        );
        sigma_hat_mean += fit.sigma;
    }
    emp /= TRIALS as f64;
    rep /= TRIALS as f64;
    sigma_hat_mean /= TRIALS as f64;
    errors.sort_by(f64::total_cmp);
    let median = errors[TRIALS / 2];
    println!(
        "principal std {:.4} / {:.4} mrad; median error {:.4} mrad, theory {:.4} mrad \
         (ratio {:.3}); mean sigma_hat {:.4} mm",
        a * 1e3,
        b * 1e3,
        median * 1e3,
        theory * 1e3,
        median / theory,
        sigma_hat_mean * 1e3
    );
    println!(
        "variance along principal 1: empirical {:.4e}, reported {:.4e}, theory {:.4e}; \
         principal 2: {:.4e}, {:.4e}, {:.4e}; correlation empirical {:.3}",
        emp[(0, 0)],
        rep[(0, 0)],
        a * a,
        emp[(1, 1)],
        rep[(1, 1)],
        b * b,
        emp[(0, 1)] / (emp[(0, 0)] * emp[(1, 1)]).sqrt()
    );
    assert!((0.40e-3..0.50e-3).contains(&theory), "theory {theory}");
    assert!(
        (median / theory - 1.0).abs() < 0.10,
        "median {median} theory {theory}"
    );
    for k in 0..2 {
        assert!(
            (emp[(k, k)] / rep[(k, k)] - 1.0).abs() < 0.15,
            "component {k}: empirical {} reported {}",
            emp[(k, k)],
            rep[(k, k)]
        );
    }
    assert!((rep[(0, 0)] / (a * a) - 1.0).abs() < 0.05);
    assert!((rep[(1, 1)] / (b * b) - 1.0).abs() < 0.05);
    assert!((emp[(0, 1)] / (emp[(0, 0)] * emp[(1, 1)]).sqrt()).abs() < 0.1);
    assert!((sigma_hat_mean / SIGMA - 1.0).abs() < 0.03);
}

#[test]
fn combined_reflectors_have_calibrated_covariance_and_chi2() {
    // Two reflectors on the same link during one sweep: radii 100 mm and 60 mm, 0.2 m
    // apart along the axis, independent noise. The combined axis' empirical covariance
    // matches the reported one and χ² averages its 2 degrees of freedom.
    let angles = config_angles();
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let trials = 1000;
    let (mut emp, mut rep) = (Matrix2::zeros(), Matrix2::zeros());
    let mut chi2_mean = 0.0;
    let mut single_var = 0.0;
    for _ in 0..trials {
        let rot = random_rotation(&mut rng);
        let d = rot * Vector3::z();
        let c0 = Point3::new(0.1, 0.2, 0.3);
        let fits: Vec<_> = [(RADIUS, 0.0), (0.06, 0.2)]
            .iter()
            .map(|&(r, h)| {
                let circle = Circle::new(d, c0 + d * h, r, rot * Vector3::x());
                let pts: Vec<_> = circle
                    .points(&angles)
                    .into_iter()
                    .map(|p| p + Vector3::from_fn(|_, _| SIGMA * gauss(&mut rng)))
                    .collect();
                fit_axis(&pts, Some(&angles), &AxisFitOptions::default()).unwrap()
            })
            .collect();
        let est: Vec<_> = fits.iter().map(|f| f.estimate()).collect();
        let comb = combine(&est).unwrap();
        chi2_mean += comb.agreement.chi2;
        let (t1, t2) = (rot * Vector3::x(), rot * Vector3::y());
        let dn = comb.axis.direction.into_inner() - d;
        let z = Vector2::new(dn.dot(&t1), dn.dot(&t2));
        emp += z * z.transpose();
        let c = comb.axis.covariance;
        rep += Matrix2::new(
            t1.dot(&(c * t1)),
            t1.dot(&(c * t2)),
            t2.dot(&(c * t1)),
            t2.dot(&(c * t2)),
        );
        single_var += est[0].covariance.trace();
        // The combined point lies on the true axis.
        let off = comb.axis.point_on_axis - c0;
        assert!((off - d * off.dot(&d)).norm() < 1e-3);
    }
    emp /= trials as f64;
    rep /= trials as f64;
    chi2_mean /= trials as f64;
    single_var /= trials as f64;
    println!(
        "combined: trace empirical {:.4e}, reported {:.4e} (first reflector alone {:.4e}); \
         mean chi2 {:.3} (dof 2)",
        emp.trace(),
        rep.trace(),
        single_var,
        chi2_mean
    );
    assert!((emp.trace() / rep.trace() - 1.0).abs() < 0.15);
    assert!(rep.trace() < single_var);
    assert!((chi2_mean / 2.0 - 1.0).abs() < 0.15, "{chi2_mean}");
}
