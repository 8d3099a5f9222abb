//! `combine`: weighted mean of axis estimates on the sphere.

use nalgebra::{Matrix3, Point3, Unit, UnitQuaternion, Vector3};
use urdfcal::axis::{combine, tangent_basis, AxisError, AxisEstimate};

/// An estimate with isotropic tangent covariance `var` (rad²).
fn iso(d: Vector3<f64>, var: f64, p: Point3<f64>, pvar: f64) -> AxisEstimate {
    let d = Unit::new_normalize(d);
    let proj = Matrix3::identity() - d.into_inner() * d.transpose();
    AxisEstimate::new(d, proj * var, p, proj * pvar)
}

fn tilted(beta: f64) -> Vector3<f64> {
    // z tilted towards x by beta.
    Vector3::new(beta.sin(), 0.0, beta.cos())
}

#[test]
fn identical_axes_give_that_axis_with_reduced_covariance() {
    let d = Vector3::new(0.3, -0.5, 0.8);
    let mut c = Matrix3::new(2.0, 0.3, 0.1, 0.3, 1.0, -0.2, 0.1, -0.2, 3.0) * 1e-6;
    c = (c + c.transpose()) * 0.5;
    let a = AxisEstimate::new(Unit::new_normalize(d), c, Point3::new(0.1, 0.2, 0.3), c);
    for k in 1..5 {
        let axes = vec![a.clone(); k];
        let out = combine(&axes).unwrap();
        assert!((out.axis.direction.into_inner() - a.direction.into_inner()).norm() < 1e-15);
        assert!((out.axis.covariance * k as f64 - a.covariance).norm() < 1e-20);
        assert!((out.axis.point_on_axis - a.point_on_axis).norm() < 1e-15);
        assert!((out.axis.point_covariance * k as f64 - a.point_covariance).norm() < 1e-20);
        assert!(out.agreement.chi2.abs() < 1e-20);
        assert_eq!(out.agreement.dof, 2 * (k - 1));
        assert!((out.agreement.p_value - 1.0).abs() < 1e-12);
        assert!(out.agreement.max_pairwise_angle < 1e-15);
    }
}

#[test]
fn weights_follow_the_inverse_variances() {
    // Two axes in the x-z plane at beta1 = +3 mrad and beta2 = -5 mrad with isotropic
    // variances v1, v2: the mean sits at (beta1/v1 + beta2/v2)/(1/v1 + 1/v2) exactly
    // (the log map makes the weighted mean of angles exact), the variance is
    // 1/(1/v1 + 1/v2), and chi2 = (beta1 - beta2)^2 / (v1 + v2).
    let (b1, b2) = (3e-3, -5e-3);
    let (v1, v2) = (1e-6, 4e-6);
    let axes = [
        iso(tilted(b1), v1, Point3::new(0.0, 0.0, 0.0), 0.0),
        iso(tilted(b2), v2, Point3::new(0.0, 0.0, 1.0), 0.0),
    ];
    let out = combine(&axes).unwrap();
    let beta = (b1 / v1 + b2 / v2) / (1.0 / v1 + 1.0 / v2);
    let got = out.axis.direction.x.atan2(out.axis.direction.z);
    assert!((got - beta).abs() < 1e-15, "{got} vs {beta}");
    assert!(out.axis.direction.y.abs() < 1e-15);
    let var = 1.0 / (1.0 / v1 + 1.0 / v2);
    let ct = out.axis.covariance_tangent();
    assert!((ct.trace() - 2.0 * var).abs() < 1e-12 * var);
    assert!((ct.determinant() - var * var).abs() < 1e-10 * var * var);
    let chi2 = (b1 - b2).powi(2) / (v1 + v2);
    assert!((out.agreement.chi2 - chi2).abs() < 1e-10 * chi2);
    assert!((out.agreement.p_value - (-chi2 / 2.0f64).exp()).abs() < 1e-12);
    assert!((out.agreement.max_pairwise_angle - (b1 - b2)).abs() < 1e-15);
    // Zero point covariances: equal point weights.
    assert!((out.axis.point_on_axis - Point3::new(0.0, 0.0, 0.5)).norm() < 1e-15);

    // Point weights: same axis, point variances 1 : 4 -> weights 0.8 : 0.2, and the
    // combined point variance is 0.8^2 1 + 0.2^2 4 = 0.8 (times 1e-8). The points are
    // sqrt(3) apart across the axis.
    let d = Vector3::new(1.0, 1.0, 0.0);
    let axes = [
        iso(d, v1, Point3::new(0.0, 0.0, 1.0), 1e-8),
        iso(d, v1, Point3::new(1.0, -1.0, 2.0), 4e-8),
    ];
    let out = combine(&axes).unwrap();
    assert!((out.axis.point_on_axis - Point3::new(0.2, -0.2, 1.2)).norm() < 1e-15);
    assert!((out.axis.point_covariance.trace() - 2.0 * 0.8e-8).abs() < 1e-22);
    assert!((out.agreement.max_point_offset - 0.8 * 3f64.sqrt()).abs() < 1e-15);
}

#[test]
fn anisotropic_weights_act_per_direction() {
    // Axis 1 is precise about x, poor about y; axis 2 the opposite. Tilts: axis 1 by
    // (+a, +b), axis 2 by (-a, -b) in tangent coordinates (x, y). The mean takes each
    // component from the axis that is precise in it.
    let (a, b) = (2e-3, 1e-3);
    let d0 = Unit::new_normalize(Vector3::z());
    let (e1, e2) = tangent_basis(&d0);
    let make = |zx: f64, zy: f64, vx: f64, vy: f64| {
        let w = e1.into_inner() * zx + e2.into_inner() * zy;
        // Rotation by |w| about d0 x w tilts d0 towards w.
        let q = UnitQuaternion::from_scaled_axis(d0.cross(&w));
        let d = q * d0;
        // Covariance built at d0 in (e1, e2), then carried to d.
        let c0 = e1.into_inner() * e1.transpose() * vx + e2.into_inner() * e2.transpose() * vy;
        let r = q.to_rotation_matrix();
        AxisEstimate::new(
            d,
            r.matrix() * c0 * r.matrix().transpose(),
            Point3::origin(),
            Matrix3::zeros(),
        )
    };
    let (lo, hi) = (1e-8, 1e-4);
    let out = combine(&[make(a, b, lo, hi), make(-a, -b, hi, lo)]).unwrap();
    let zx = out.axis.direction.dot(&e1);
    let zy = out.axis.direction.dot(&e2);
    // Along e1 the first axis dominates (+a), along e2 the second (-b).
    let f = hi / (hi + lo);
    assert!((zx - a * (2.0 * f - 1.0)).abs() < 1e-8, "{zx}");
    assert!((zy + b * (2.0 * f - 1.0)).abs() < 1e-8, "{zy}");
}

#[test]
fn bad_input_is_an_error() {
    assert!(matches!(combine(&[]), Err(AxisError::NoAxes)));
    let a = iso(Vector3::z(), 1e-6, Point3::origin(), 0.0);
    let b = iso(
        -Vector3::z() + Vector3::x() * 0.01,
        1e-6,
        Point3::origin(),
        0.0,
    );
    let e = combine(&[a.clone(), b]).unwrap_err();
    assert!(matches!(e, AxisError::OpposedAxes { index: 1, .. }), "{e}");
    assert!(e.to_string().contains("179."), "{e}");
    let z = iso(Vector3::z(), 0.0, Point3::origin(), 0.0);
    let e = combine(&[a, z]).unwrap_err();
    assert!(
        matches!(e, AxisError::SingularCovariance { index: 1, .. }),
        "{e}"
    );
}
