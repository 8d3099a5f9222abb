//! Plane fits: total least squares (default) and the paper's regression (eq. 5-6).
//!
//! Total least squares (TLS): with the centroid `c = (1/N) Σ p_i` and the centred
//! N x 3 matrix `A` whose rows are `(p_i - c)^T`, the plane through `c` that minimises
//! the sum of squared orthogonal distances has the normal `n = v_3`, the right singular
//! vector of `A` for its smallest singular value `s_3`. The SVD is taken of `A`
//! itself by one-sided (Hestenes) Jacobi rotations of its three columns, not of the
//! scatter matrix `A^T A`: an eigen-decomposition of `A^T A` squares the conditioning
//! (normal error ~ eps (s_1/s_2)^2 instead of eps s_1/s_2). nalgebra's SVD is not used:
//! its `Matrix3` SVD is computed from `A^T A`, and its general SVD (0.34.2) returned a
//! wrong decomposition (reconstruction error 6e-4 on a 5 x 3 matrix with two equal
//! singular values, see the test `svd_of_equal_in_plane_spread`; cf. nalgebra issue
//! #1172). The other two right singular vectors `u = v_1`,
//! `v = v_2` span the plane; the in-plane scatter of the points is `diag(s_1^2, s_2^2)` in
//! that basis.
//!
//! Regression (paper eq. 5): `z = λ1 x + λ2 y + λ3` by ordinary least squares, solved on
//! the centred coordinates through the 2 x 2 normal equations
//! `[Sxx Sxy; Sxy Syy] [λ1 λ2]^T = [Sxz Syz]^T`, normal `∝ (λ1, λ2, -1)` (eq. 6). It
//! measures distances along z, so it breaks down as the plane approaches the vertical:
//! the x, y coordinates of the points then collapse onto a line and the design matrix
//! becomes singular. It is kept only to reproduce the paper.
//!
//! Quality figures (paper Table 2), from the signed distances `d_i = (p_i - c) · n`:
//! flatness `max d_i - min d_i`, fit `sqrt((1/N) Σ d_i^2)` (RMS; the paper calls it the
//! mean squared distance but quotes millimetres).

use nalgebra::{Matrix2, Matrix3, Point2, Point3, Unit, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use super::error::AxisError;

/// Points are collinear when the second singular value of the centred points is at
/// most this fraction of the first, i.e. their RMS spread across the best line is at
/// most 1e-9 of their spread along it (0.1 nm across a 100 mm line). Rounding errors
/// of exactly collinear points give about 1e-16.
pub const COLLINEAR_TOLERANCE: f64 = 1e-9;

/// The regression's 2 x 2 design matrix is treated as singular (an error, not a
/// warning) above this condition number.
pub const REGRESSION_SINGULAR_CONDITION: f64 = 1e12;

/// How the plane is fitted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlaneMethod {
    /// Orthogonal (total) least squares via the SVD of the centred points. The default.
    #[default]
    TotalLeastSquares,
    /// The paper's regression `z = λ1 x + λ2 y + λ3` (eq. 5), normal `∝ (λ1, λ2, -1)`.
    /// Degenerate for vertical planes; kept to reproduce the paper.
    Regression,
}

impl PlaneMethod {
    /// Both methods.
    pub const ALL: [PlaneMethod; 2] = [PlaneMethod::TotalLeastSquares, PlaneMethod::Regression];

    /// The command-line spelling: `tls`, `regression`.
    pub fn as_str(self) -> &'static str {
        match self {
            PlaneMethod::TotalLeastSquares => "tls",
            PlaneMethod::Regression => "regression",
        }
    }

    /// One line on the method.
    pub fn description(self) -> &'static str {
        match self {
            PlaneMethod::TotalLeastSquares => {
                "Total least squares (smallest singular vector of the centred points)"
            }
            PlaneMethod::Regression => {
                "The paper's regression z = λ1 x + λ2 y + λ3 (degenerate for vertical planes)"
            }
        }
    }
}

impl std::str::FromStr for PlaneMethod {
    type Err = crate::names::ParseNameError;
    /// `tls` or `regression`, case-insensitive.
    fn from_str(s: &str) -> Result<PlaneMethod, Self::Err> {
        crate::names::parse_name(s, "plane fit", &PlaneMethod::ALL, PlaneMethod::as_str)
    }
}

impl std::fmt::Display for PlaneMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Extra output of the regression method.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RegressionInfo {
    /// `[λ1, λ2, λ3]` of `z = λ1 x + λ2 y + λ3` (λ3 in metres).
    pub coefficients: [f64; 3],
    /// Condition number of the 2 x 2 design matrix of the centred x, y coordinates.
    pub condition: f64,
    /// z component of the total-least-squares normal of the same points (sign as
    /// returned by the TLS fit); small means the plane is near vertical.
    pub tls_normal_z: f64,
}

/// A fitted plane.
///
/// The sign of `normal` from [`fit_plane`] is arbitrary (the largest component of the
/// normal is made positive so the result is deterministic); [`fit_axis`](super::fit_axis)
/// orients it by the rotation sense.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct PlaneFit {
    /// The method used.
    pub method: PlaneMethod,
    /// Centroid of the points; the plane passes through it (m).
    pub centroid: Point3<f64>,
    /// Unit normal.
    pub normal: Unit<Vector3<f64>>,
    /// First in-plane unit vector (TLS: direction of the largest spread).
    pub u: Unit<Vector3<f64>>,
    /// Second in-plane unit vector, `v = normal × u`, so `(u, v, normal)` is right-handed.
    pub v: Unit<Vector3<f64>>,
    /// Singular values of the centred N x 3 matrix, descending (m). `s[2]` is the
    /// root of the sum of squared TLS distances.
    pub singular_values: [f64; 3],
    /// Max minus min signed distance of the points to this plane (m).
    pub flatness: f64,
    /// RMS distance of the points to this plane (m).
    pub fit_rms: f64,
    /// Number of points.
    pub n_points: usize,
    /// Regression details (only for [`PlaneMethod::Regression`]).
    pub regression: Option<RegressionInfo>,
}

impl PlaneFit {
    /// Signed distance of `p` to the plane along `normal` (m).
    pub fn signed_distance(&self, p: &Point3<f64>) -> f64 {
        (p - self.centroid).dot(&self.normal)
    }

    /// Coordinates of `p` in the plane basis `(u, v)` relative to the centroid (m).
    pub fn project(&self, p: &Point3<f64>) -> Point2<f64> {
        let d = p - self.centroid;
        Point2::new(d.dot(&self.u), d.dot(&self.v))
    }

    /// The 3-D point with plane coordinates `q` (inverse of [`project`](Self::project)
    /// on the plane).
    pub fn lift(&self, q: &Point2<f64>) -> Point3<f64> {
        self.centroid + self.u.into_inner() * q.x + self.v.into_inner() * q.y
    }

    /// The same plane with the normal reversed (`v` is reversed too, so the basis
    /// stays right-handed).
    pub fn flipped(&self) -> PlaneFit {
        let mut out = self.clone();
        out.normal = -self.normal;
        out.v = -self.v;
        out
    }
}

/// Checks that every coordinate is finite.
pub(crate) fn check_finite(points: &[Point3<f64>]) -> Result<(), AxisError> {
    match points
        .iter()
        .position(|p| !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()))
    {
        Some(index) => {
            let p = points[index];
            Err(AxisError::NonFinitePoint {
                index,
                x: p.x,
                y: p.y,
                z: p.z,
            })
        }
        None => Ok(()),
    }
}

fn count_distinct(points: &[Point3<f64>]) -> usize {
    let mut v: Vec<[f64; 3]> = points.iter().map(|p| [p.x, p.y, p.z]).collect();
    v.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    v.dedup();
    v.len()
}

/// Fits a plane to `points` (at least 3 distinct, not collinear, finite).
///
/// Errors: [`AxisError::TooFewPoints`], [`AxisError::NonFinitePoint`],
/// [`AxisError::TooFewDistinctPoints`], [`AxisError::Collinear`] (tolerance
/// [`COLLINEAR_TOLERANCE`]), and for the regression [`AxisError::RegressionDegenerate`]
/// when its design matrix has a condition number above
/// [`REGRESSION_SINGULAR_CONDITION`].
pub fn fit_plane(points: &[Point3<f64>], method: PlaneMethod) -> Result<PlaneFit, AxisError> {
    let n = points.len();
    if n < 3 {
        return Err(AxisError::TooFewPoints {
            n,
            needed: 3,
            reason: "a plane needs 3 points",
        });
    }
    check_finite(points)?;

    let sum = points.iter().fold(Vector3::zeros(), |s, p| s + p.coords);
    let mut centroid = sum / n as f64;
    // One correction pass: the mean of the residuals removes the rounding of the sum.
    let corr = points
        .iter()
        .fold(Vector3::zeros(), |s, p| s + (p.coords - centroid))
        / n as f64;
    centroid += corr;
    let centroid = Point3::from(centroid);

    let mut rows: Vec<[f64; 3]> = points
        .iter()
        .map(|p| [p.x - centroid.x, p.y - centroid.y, p.z - centroid.z])
        .collect();
    let (s, vmat) = right_svd(&mut rows).ok_or(AxisError::SvdFailed { n })?;

    let scale = centroid.coords.amax().max(f64::MIN_POSITIVE);
    if s[0] == 0.0 || s[0] / (n as f64).sqrt() <= 1e-14 * scale {
        return Err(AxisError::TooFewDistinctPoints {
            n,
            distinct: count_distinct(points),
        });
    }
    let ratio = s[1] / s[0];
    if ratio <= COLLINEAR_TOLERANCE {
        let distinct = count_distinct(points);
        if distinct < 3 {
            return Err(AxisError::TooFewDistinctPoints { n, distinct });
        }
        let rn = (n as f64).sqrt();
        return Err(AxisError::Collinear {
            n,
            ratio,
            tolerance: COLLINEAR_TOLERANCE,
            spread_along: s[0] / rn,
            spread_across: s[1] / rn,
        });
    }

    let row = |k: usize| vmat.column(k).into_owned();
    let mut normal = row(2);
    // Deterministic sign: largest component positive.
    if normal[normal.iamax()] < 0.0 {
        normal = -normal;
    }
    let normal = Unit::new_normalize(normal);
    let u = Unit::new_normalize(row(0));

    let (normal, u, regression) = match method {
        PlaneMethod::TotalLeastSquares => (normal, u, None),
        PlaneMethod::Regression => {
            let (nr, info) = regression_normal(points, &centroid, normal.z)?;
            // In-plane basis: TLS u projected onto the regression plane.
            let mut ur = u.into_inner() - nr.into_inner() * u.dot(&nr);
            if ur.norm() < 0.5 {
                ur = nr.cross(&row(1));
            }
            (nr, Unit::new_normalize(ur), Some(info))
        }
    };
    let v = Unit::new_normalize(normal.cross(&u));

    let (mut dmin, mut dmax, mut ss) = (f64::INFINITY, f64::NEG_INFINITY, 0.0);
    for p in points {
        let d = (p - centroid).dot(&normal);
        dmin = dmin.min(d);
        dmax = dmax.max(d);
        ss += d * d;
    }
    Ok(PlaneFit {
        method,
        centroid,
        normal,
        u,
        v,
        singular_values: s,
        flatness: dmax - dmin,
        fit_rms: (ss / n as f64).sqrt(),
        n_points: n,
        regression,
    })
}

/// Singular values (descending) and right singular vectors (columns, same order) of the
/// N x 3 matrix `rows`, by one-sided Jacobi: rotate column pairs `(p, q)` until every
/// pair is orthogonal to `|a_p · a_q| <= 1e-15 |a_p| |a_q|`; the singular values are
/// then the column norms and the accumulated rotations the right singular vectors.
/// `rows` is overwritten with `A V` (columns in the same order). `None` if 60 sweeps do not converge.
///
/// The same algorithm as [`crate::linalg::svd`], specialised to three columns on the
/// caller's buffer: a fit of 60 points must not allocate a `DMatrix` (goal ≤ 50 µs).
pub(crate) fn right_svd(rows: &mut [[f64; 3]]) -> Option<([f64; 3], Matrix3<f64>)> {
    let mut v = Matrix3::identity();
    let mut converged = false;
    for _sweep in 0..60 {
        let mut rotated = false;
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            let (mut alpha, mut beta, mut gamma) = (0.0, 0.0, 0.0);
            for r in rows.iter() {
                alpha += r[p] * r[p];
                beta += r[q] * r[q];
                gamma += r[p] * r[q];
            }
            if gamma == 0.0 || gamma.abs() <= 1e-15 * (alpha * beta).sqrt() {
                continue;
            }
            rotated = true;
            let zeta = (beta - alpha) / (2.0 * gamma);
            let t = zeta.signum() / (zeta.abs() + zeta.hypot(1.0));
            let c = 1.0 / t.hypot(1.0);
            let s = c * t;
            for r in rows.iter_mut() {
                let (a, b) = (r[p], r[q]);
                r[p] = c * a - s * b;
                r[q] = s * a + c * b;
            }
            for k in 0..3 {
                let (a, b) = (v[(k, p)], v[(k, q)]);
                v[(k, p)] = c * a - s * b;
                v[(k, q)] = s * a + c * b;
            }
        }
        if !rotated {
            converged = true;
            break;
        }
    }
    if !converged {
        return None;
    }
    let mut norms = [0.0; 3];
    for (k, nk) in norms.iter_mut().enumerate() {
        *nk = rows.iter().map(|r| r[k] * r[k]).sum::<f64>().sqrt();
    }
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&i, &j| norms[j].total_cmp(&norms[i]));
    let s = [norms[idx[0]], norms[idx[1]], norms[idx[2]]];
    let vs = Matrix3::from_columns(&[v.column(idx[0]), v.column(idx[1]), v.column(idx[2])]);
    for r in rows.iter_mut() {
        *r = [r[idx[0]], r[idx[1]], r[idx[2]]];
    }
    Some((s, vs))
}

/// The paper's regression on centred coordinates.
fn regression_normal(
    points: &[Point3<f64>],
    c: &Point3<f64>,
    tls_normal_z: f64,
) -> Result<(Unit<Vector3<f64>>, RegressionInfo), AxisError> {
    let mut m = Matrix2::zeros();
    let mut b = Vector2::zeros();
    for p in points {
        let d = p - c;
        let xy = Vector2::new(d.x, d.y);
        m += xy * xy.transpose();
        b += xy * d.z;
    }
    // Eigenvalues of the symmetric 2 x 2 design matrix, in closed form.
    let half_tr = 0.5 * (m[(0, 0)] + m[(1, 1)]);
    let half_diff = 0.5 * (m[(0, 0)] - m[(1, 1)]);
    let rad = half_diff.hypot(m[(0, 1)]);
    let (l_max, l_min) = (half_tr + rad, half_tr - rad);
    let condition = if l_min > 0.0 {
        l_max / l_min
    } else {
        f64::INFINITY
    };
    if condition.is_nan() || condition > REGRESSION_SINGULAR_CONDITION {
        return Err(AxisError::RegressionDegenerate {
            condition,
            normal_z: tls_normal_z,
        });
    }
    let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
    let l1 = (m[(1, 1)] * b.x - m[(0, 1)] * b.y) / det;
    let l2 = (m[(0, 0)] * b.y - m[(1, 0)] * b.x) / det;
    let l3 = c.z - l1 * c.x - l2 * c.y;
    let normal = Unit::new_normalize(Vector3::new(l1, l2, -1.0));
    Ok((
        normal,
        RegressionInfo {
            coefficients: [l1, l2, l3],
            condition,
            tls_normal_z,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn horizontal_square_has_z_normal() {
        let pts = [
            Point3::new(0.0, 0.0, 1.0),
            Point3::new(1.0, 0.0, 1.0),
            Point3::new(1.0, 1.0, 1.0),
            Point3::new(0.0, 1.0, 1.0),
        ];
        let f = fit_plane(&pts, PlaneMethod::TotalLeastSquares).unwrap();
        assert!((f.normal.z - 1.0).abs() < 1e-15);
        assert!(f.flatness < 1e-15 && f.fit_rms < 1e-15);
        assert!((f.centroid - Point3::new(0.5, 0.5, 1.0)).norm() < 1e-15);
        let r = fit_plane(&pts, PlaneMethod::Regression).unwrap();
        assert!((r.normal.z.abs() - 1.0).abs() < 1e-15);
        let info = r.regression.unwrap();
        assert!((info.coefficients[2] - 1.0).abs() < 1e-15);
        // Basis is orthonormal and right-handed.
        for p in [&f, &r] {
            assert!((p.u.cross(&p.v) - p.normal.into_inner()).norm() < 1e-15);
        }
    }

    #[test]
    fn project_lift_round_trip() {
        let pts = [
            Point3::new(0.3, -0.2, 1.0),
            Point3::new(1.0, 0.1, 1.2),
            Point3::new(1.0, 1.0, 0.7),
            Point3::new(0.0, 1.0, 1.1),
        ];
        let f = fit_plane(&pts, PlaneMethod::TotalLeastSquares).unwrap();
        for p in &pts {
            let back = f.lift(&f.project(p)) + f.normal.into_inner() * f.signed_distance(p);
            assert!((back - p).norm() < 1e-15);
        }
        let g = f.flipped();
        assert!((g.u.cross(&g.v) - g.normal.into_inner()).norm() < 1e-15);
    }

    #[test]
    fn svd_of_equal_in_plane_spread() {
        // A matrix on which nalgebra 0.34.2's SVD returned a wrong decomposition: rows of
        // a rotated cross with equal in-plane spread. Singular values are known exactly:
        // sqrt(0.02), sqrt(0.02), sqrt(36) 1e-4.
        let h = 1e-4;
        let local = [
            Vector3::new(0.1, 0.0, 3.0 * h),
            Vector3::new(-0.1, 0.0, 3.0 * h),
            Vector3::new(0.0, 0.1, -h),
            Vector3::new(0.0, -0.1, -h),
            Vector3::new(0.0, 0.0, -4.0 * h),
        ];
        let rot = nalgebra::Rotation3::from_axis_angle(
            &Unit::new_normalize(Vector3::new(0.3, 0.5, -0.2)),
            1.1,
        );
        let a: Vec<Vector3<f64>> = local.iter().map(|p| rot * p).collect();
        let mut rows: Vec<[f64; 3]> = a.iter().map(|p| [p.x, p.y, p.z]).collect();
        let (s, v) = right_svd(&mut rows).unwrap();
        assert!((s[0] - 0.02f64.sqrt()).abs() < 1e-15);
        assert!((s[1] - 0.02f64.sqrt()).abs() < 1e-15);
        assert!((s[2] - 6e-4).abs() < 1e-17);
        assert!((v.transpose() * v - Matrix3::identity()).norm() < 1e-15);
        // A = (A V) V^T: reconstruction.
        for (r, p) in rows.iter().zip(&a) {
            let back = v * Vector3::new(r[0], r[1], r[2]);
            assert!((back - p).norm() < 1e-16, "{:e}", (back - p).norm());
        }
        assert!(v.column(2).cross(&(rot * Vector3::z())).norm() < 1e-15);
    }

    #[test]
    fn vertical_plane_regression_is_an_error() {
        let pts: Vec<_> = (0..10)
            .map(|k| {
                let t = k as f64 * 0.2;
                Point3::new(t.cos(), 0.0, t.sin())
            })
            .collect();
        let err = fit_plane(&pts, PlaneMethod::Regression).unwrap_err();
        assert!(
            matches!(err, AxisError::RegressionDegenerate { .. }),
            "{err}"
        );
    }
}
