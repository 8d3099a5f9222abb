//! Dense linear algebra that nalgebra 0.34 does not do reliably.
//!
//! **SVD.** nalgebra 0.34's `SVD` (Golub–Kahan with a fixed absolute tolerance) can
//! return wrong singular values when singular vectors are requested, e.g. on
//! rank-deficient matrices (nalgebra issue #1172, open; PR #1590 unmerged). Here a
//! 7 x 7 triangular factor of rank 5 came back with `σ_max` off by `2e-6` relative, enough
//! to break scale invariance of rank decisions. [`svd`] is a one-sided Jacobi SVD
//! (Hestenes): plane rotations `A ← A G`, `V ← V G` orthogonalise the columns of `A`
//! pairwise until every pair satisfies `|a_pᵀ a_q| ≤ ε ‖a_p‖ ‖a_q‖`; then `σ_j = ‖a_j‖`,
//! `u_j = a_j / σ_j`. It is slower than bidiagonalisation (`O(m n²)` per sweep, 5–10
//! sweeps) but simple and robust, and it computes the singular values of a matrix whose
//! columns are badly scaled to high relative accuracy (Demmel & Veselić 1992). Use it on
//! `n x n` factors (after a QR) or small matrices.
//!
//! A private helper: the public way in is
//! [`crate::params::identifiability::singular_values`].

use nalgebra::{DMatrix, DVector};

/// Thin SVD `A = U Σ Vᵀ` with `k = min(m, n)` singular values.
#[derive(Debug, Clone)]
pub struct Svd {
    /// Descending, non-negative.
    pub singular_values: DVector<f64>,
    /// `m x k`, orthonormal columns; column `j` is `A v_j / σ_j` when `σ_j > 0` (else an
    /// orthonormal completion).
    pub u: DMatrix<f64>,
    /// `n x k`, orthonormal columns.
    pub v: DMatrix<f64>,
}

/// One-sided Jacobi SVD of `a` (see the module docs). Entries must be finite.
pub fn svd(a: &DMatrix<f64>) -> Svd {
    let (m, n) = a.shape();
    if m < n {
        let t = svd(&a.transpose());
        return Svd {
            singular_values: t.singular_values,
            u: t.v,
            v: t.u,
        };
    }
    let mut w = a.clone();
    let mut v = DMatrix::<f64>::identity(n, n);
    let eps = f64::EPSILON;
    for _sweep in 0..100 {
        let mut rotated = false;
        for p in 0..n {
            for q in (p + 1)..n {
                let (alpha, beta, gamma) = {
                    let cp = w.column(p);
                    let cq = w.column(q);
                    (cp.norm_squared(), cq.norm_squared(), cp.dot(&cq))
                };
                if gamma == 0.0 || gamma.abs() <= eps * (alpha * beta).sqrt() {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                rotate(&mut w, p, q, c, s);
                rotate(&mut v, p, q, c, s);
            }
        }
        if !rotated {
            break;
        }
    }
    let norms: Vec<f64> = w.column_iter().map(|c| c.norm()).collect();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| norms[j].total_cmp(&norms[i]).then(i.cmp(&j)));
    let mut u = DMatrix::zeros(m, n);
    let mut vs = DMatrix::zeros(n, n);
    let mut missing = Vec::new();
    for (dst, &src) in order.iter().enumerate() {
        if norms[src] > 0.0 {
            u.set_column(dst, &(w.column(src) / norms[src]));
        } else {
            missing.push(dst);
        }
        vs.set_column(dst, &v.column(src));
    }
    complete_orthonormal(&mut u, &missing);
    Svd {
        singular_values: DVector::from_iterator(n, order.iter().map(|&i| norms[i])),
        u,
        v: vs,
    }
}

/// Fill the columns `missing` of `u` (`m x k`, `k ≤ m`, the other columns orthonormal)
/// with an orthonormal completion: Gram–Schmidt (twice) of the unit vectors.
fn complete_orthonormal(u: &mut DMatrix<f64>, missing: &[usize]) {
    let m = u.nrows();
    let mut filled: Vec<usize> = (0..u.ncols()).filter(|j| !missing.contains(j)).collect();
    let mut candidate = 0;
    for &j in missing {
        while candidate < m {
            let mut x = DVector::<f64>::zeros(m);
            x[candidate] = 1.0;
            candidate += 1;
            for _ in 0..2 {
                for &f in &filled {
                    let d = u.column(f).dot(&x);
                    x -= u.column(f) * d;
                }
            }
            let norm = x.norm();
            if norm > 0.5 {
                u.set_column(j, &(x / norm));
                filled.push(j);
                break;
            }
        }
    }
}

/// Columns `p, q ← c·p − s·q, s·p + c·q`.
fn rotate(a: &mut DMatrix<f64>, p: usize, q: usize, c: f64, s: f64) {
    let m = a.nrows();
    let data = a.as_mut_slice();
    let (lo, hi) = data.split_at_mut(q * m);
    let cp = &mut lo[p * m..(p + 1) * m];
    let cq = &mut hi[..m];
    for (x, y) in cp.iter_mut().zip(cq.iter_mut()) {
        let (a, b) = (*x, *y);
        *x = c * a - s * b;
        *y = s * a + c * b;
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn rank_one_ones() {
        use nalgebra::DMatrix;
        // The all-ones 3 x 5 matrix is 1·1ᵀ: one singular value √15, the others zero.
        let s = super::svd(&DMatrix::from_element(3, 5, 1.0));
        assert!((s.singular_values[0] - 15f64.sqrt()).abs() < 1e-14);
        assert!(s.singular_values[1].abs() < 1e-14);
    }

    use super::*;

    fn check(a: &DMatrix<f64>) {
        let s = svd(a);
        let k = a.nrows().min(a.ncols());
        assert_eq!(s.singular_values.len(), k);
        let recon = &s.u * DMatrix::from_diagonal(&s.singular_values) * s.v.transpose();
        assert!((recon - a).abs().max() < 1e-13 * a.abs().max().max(1.0));
        let vtv = s.v.transpose() * &s.v;
        assert!((vtv - DMatrix::identity(k, k)).abs().max() < 1e-13);
        let utu = s.u.transpose() * &s.u;
        assert!((utu - DMatrix::identity(k, k)).abs().max() < 1e-13);
        for i in 1..k {
            assert!(s.singular_values[i] <= s.singular_values[i - 1]);
        }
    }

    #[test]
    fn reconstructs_tall_wide_and_rank_deficient_matrices() {
        let a = DMatrix::from_fn(7, 4, |i, j| {
            ((i * 5 + j * 3) % 7) as f64 - 3.0 + 0.01 * j as f64
        });
        check(&a);
        check(&a.transpose());
        let mut b = a.clone();
        let c0 = b.column(0) * 2.0 - b.column(1);
        b.set_column(3, &c0);
        check(&b);
        assert!(svd(&b).singular_values[3] < 1e-14 * svd(&b).singular_values[0]);
        check(&DMatrix::zeros(3, 2));
    }

    /// The singular values of a diagonal matrix times orthogonal factors are known exactly.
    #[test]
    fn known_singular_values_to_high_relative_accuracy() {
        let d = [1.0, 1e-3, 1e-9, 1e-15];
        let q1 = DMatrix::from_fn(4, 4, |i, j| ((i + 1) * (j + 2)) as f64)
            .qr()
            .q();
        let q2 = DMatrix::from_fn(4, 4, |i, j| ((i * 3 + j * 7) % 5) as f64 + 0.5)
            .qr()
            .q();
        let a = &q1 * DMatrix::from_diagonal(&DVector::from_row_slice(&d)) * q2.transpose();
        let s = svd(&a);
        for (i, di) in d.iter().enumerate().take(3) {
            assert!(
                (s.singular_values[i] / di - 1.0).abs() < 1e-6,
                "{i}: {}",
                s.singular_values[i]
            );
        }
    }

    /// nalgebra 0.34.2 `SVD::new(ones(3, 5), _, true)` returns σ₁ = 4.5415 (exact √15 =
    /// 3.8730) and `‖A‖_F² ≠ Σσ²`; with `compute_v = false` it is right.
    #[test]
    fn all_ones_matrix_that_nalgebra_gets_wrong() {
        for (m, n) in [(3, 5), (5, 3), (6, 21)] {
            let a = DMatrix::from_element(m, n, 1.0);
            let s = svd(&a);
            let exact = ((m * n) as f64).sqrt();
            assert!(
                (s.singular_values[0] - exact).abs() < 1e-13 * exact,
                "{m}x{n}"
            );
            assert!(s.singular_values.iter().skip(1).all(|x| x.abs() < 1e-13));
            let frob: f64 = s.singular_values.iter().map(|x| x * x).sum();
            assert!((frob - (m * n) as f64).abs() < 1e-12 * frob);
            check(&a);
        }
    }
}
