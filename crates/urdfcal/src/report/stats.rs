//! Statistics of position errors.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use serde::Serialize;

/// Mean, max, std and RMS of error norms (metres), and the count.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct ErrorStats {
    /// Number of errors (poses).
    pub n: usize,
    /// Mean error norm (m); NaN when `n = 0`.
    pub mean_m: f64,
    /// Largest error norm (m); NaN when `n = 0`.
    pub max_m: f64,
    /// Sample standard deviation of the error norms (m, `n − 1` in the denominator; 0
    /// for one error); NaN when `n = 0`.
    pub std_m: f64,
    /// Root mean square of the error norms (m); NaN when `n = 0`.
    pub rms_m: f64,
}

impl ErrorStats {
    /// Statistics of the norms of `errors`.
    pub fn of_vectors<'a>(errors: impl IntoIterator<Item = &'a Vector3<f64>>) -> ErrorStats {
        let norms: Vec<f64> = errors.into_iter().map(|e| e.norm()).collect();
        ErrorStats::of_norms(&norms)
    }

    /// Statistics of error norms.
    pub fn of_norms(norms: &[f64]) -> ErrorStats {
        let n = norms.len();
        if n == 0 {
            return ErrorStats {
                n,
                mean_m: f64::NAN,
                max_m: f64::NAN,
                std_m: f64::NAN,
                rms_m: f64::NAN,
            };
        }
        let mean = norms.iter().sum::<f64>() / n as f64;
        let max = norms.iter().cloned().fold(0.0, f64::max);
        let var = if n > 1 {
            norms.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (n - 1) as f64
        } else {
            0.0
        };
        let rms = (norms.iter().map(|e| e * e).sum::<f64>() / n as f64).sqrt();
        ErrorStats {
            n,
            mean_m: mean,
            max_m: max,
            std_m: var.sqrt(),
            rms_m: rms,
        }
    }
}

/// Mean error norm of a perfect model against measurements with isotropic noise σ per
/// axis: `E‖N(0, σ²I₃)‖ = 2σ√(2/π)`.
pub fn noise_floor_mean(sigma: f64) -> f64 {
    2.0 * sigma * (2.0 / std::f64::consts::PI).sqrt()
}

/// `E‖e‖` for `e ~ N(0, Σ)`, Σ a 3×3 covariance.
///
/// With the eigenvalues `λ_i` of Σ (scaled so that the largest is 1, and the result
/// multiplied back by `√λ_max`), `‖e‖² = Σ λ_i z_i²`. Using
/// `E√X = (1/(2√π)) ∫₀^∞ (1 − E e^{−tX}) t^{−3/2} dt` and
/// `E e^{−tX} = Π (1 + 2tλ_i)^{−1/2}`, the expectation is a one-dimensional integral;
/// the substitutions `t = u²` and `u = tan θ` map it to
/// `(1/√π) ∫₀^{π/2} (1 − Π(1 + 2 tan²θ λ_i)^{−1/2}) / sin²θ dθ`, evaluated by 16-point
/// Gauss–Legendre on 64 panels of θ. Agrees with the closed forms `2σ√(2/π)` (Σ = σ²I)
/// to 1e-9 and `σ√(2/π)` (rank 1) to 1e-8, and with Monte Carlo (tests below).
pub fn expected_norm(cov: &Matrix3<f64>) -> f64 {
    let eig = SymmetricEigen::new(*cov);
    let lam: Vec<f64> = eig.eigenvalues.iter().map(|l| l.max(0.0)).collect();
    let lmax = lam.iter().cloned().fold(0.0, f64::max);
    if lmax <= 0.0 {
        return 0.0;
    }
    // Scale so that the largest eigenvalue is 1: E‖e‖ = √lmax · E‖e'‖.
    let l: Vec<f64> = lam.iter().map(|x| x / lmax).collect();
    // E√X = (1/(2√π)) ∫₀^∞ (1 − Π(1+2tλ)^{-1/2}) t^{-3/2} dt. Substitute t = u²:
    // = (1/√π) ∫₀^∞ (1 − f(u²)) u^{-2} du, then u = tan(θ), θ ∈ (0, π/2).
    let f = |u: f64| -> f64 {
        let t = u * u;
        let prod: f64 = l.iter().map(|li| (1.0 + 2.0 * t * li).sqrt()).product();
        let g = 1.0 - 1.0 / prod;
        g / t
    };
    // Composite Gauss–Legendre on θ ∈ (0, π/2) with du = sec²θ dθ.
    let (nodes, weights) = gauss_legendre_16();
    let panels = 64;
    let h = std::f64::consts::FRAC_PI_2 / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let a = p as f64 * h;
        for (x, w) in nodes.iter().zip(&weights) {
            let th = a + 0.5 * h * (x + 1.0);
            let u = th.tan();
            let sec2 = 1.0 + u * u;
            sum += 0.5 * h * w * f(u) * sec2;
        }
    }
    lmax.sqrt() * sum / std::f64::consts::PI.sqrt()
}

fn gauss_legendre_16() -> ([f64; 16], [f64; 16]) {
    let x = [
        -0.989_400_934_991_649_9,
        -0.944_575_023_073_232_6,
        -0.865_631_202_387_831_8,
        -0.755_404_408_355_003,
        -0.617_876_244_402_643_8,
        -0.458_016_777_657_227_4,
        -0.281_603_550_779_258_9,
        -0.095_012_509_837_637_44,
        0.095_012_509_837_637_44,
        0.281_603_550_779_258_9,
        0.458_016_777_657_227_4,
        0.617_876_244_402_643_8,
        0.755_404_408_355_003,
        0.865_631_202_387_831_8,
        0.944_575_023_073_232_6,
        0.989_400_934_991_649_9,
    ];
    let w = [
        0.027_152_459_411_754_1,
        0.062_253_523_938_647_9,
        0.095_158_511_682_492_8,
        0.124_628_971_255_533_9,
        0.149_595_988_816_576_7,
        0.169_156_519_395_002_5,
        0.182_603_415_044_923_6,
        0.189_450_610_455_068_5,
        0.189_450_610_455_068_5,
        0.182_603_415_044_923_6,
        0.169_156_519_395_002_5,
        0.149_595_988_816_576_7,
        0.124_628_971_255_533_9,
        0.095_158_511_682_492_8,
        0.062_253_523_938_647_9,
        0.027_152_459_411_754_1,
    ];
    (x, w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};

    #[test]
    fn expected_norm_isotropic_is_the_chi_mean() {
        for s in [1e-3, 0.5, 3.0] {
            let e = expected_norm(&(Matrix3::identity() * s * s));
            assert!((e / noise_floor_mean(s) - 1.0).abs() < 1e-9, "{e}");
        }
        assert!((noise_floor_mean(1e-3) - 1.5957691216057308e-3).abs() < 1e-15);
    }

    #[test]
    fn expected_norm_one_dimensional_is_half_normal() {
        // Σ = diag(σ², 0, 0): E|z|σ = σ√(2/π).
        let e = expected_norm(&Matrix3::from_diagonal(&Vector3::new(4.0, 0.0, 0.0)));
        assert!(
            (e - 2.0 * (2.0 / std::f64::consts::PI).sqrt()).abs() < 1e-8,
            "{e}"
        );
    }

    #[test]
    fn expected_norm_matches_monte_carlo() {
        let a = Matrix3::new(1.0, 0.2, 0.0, 0.3, 0.5, 0.1, 0.0, 0.4, 0.05);
        let cov = a * a.transpose();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let n = 400_000;
        let mut sum = 0.0;
        for _ in 0..n {
            let z = Vector3::from_fn(|_, _| {
                let v: f64 = StandardNormal.sample(&mut rng);
                v
            });
            sum += (a * z).norm();
        }
        let mc = sum / n as f64;
        let e = expected_norm(&cov);
        assert!((e / mc - 1.0).abs() < 3e-3, "quadrature {e} vs MC {mc}");
    }

    #[test]
    fn stats_by_hand() {
        let s = ErrorStats::of_norms(&[1.0, 2.0, 3.0, 6.0]);
        assert_eq!(s.mean_m, 3.0);
        assert_eq!(s.max_m, 6.0);
        assert!((s.std_m - (14.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert!((s.rms_m - 12.5f64.sqrt()).abs() < 1e-15);
    }
}
