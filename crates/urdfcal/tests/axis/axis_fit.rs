//! Axis fit on noise-free and hand-computable data; sign conventions; degenerate input.

use crate::axis_common;
use crate::axis_common::{angle, random_axis, random_rotation, random_unit, Circle};
use nalgebra::{Point3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use urdfcal::axis::{
    fit_axis, fit_plane, AxisError, AxisFitOptions, AxisWarning, PlaneMethod, COLLINEAR_TOLERANCE,
};

fn random_circle(rng: &mut ChaCha8Rng, kind: &str) -> (Circle, Vec<f64>) {
    let d = random_axis(rng, kind);
    let c = Point3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    );
    let r = rng.random_range(0.05..0.5);
    let circle = Circle::new(d, c, r, random_unit(rng));
    let n: usize = rng.random_range(8..80);
    let sweep = rng.random_range(20f64..350.0).to_radians();
    let t0 = rng.random_range(-3.0..3.0);
    let angles = (0..n)
        .map(|k| t0 + sweep * k as f64 / (n - 1) as f64)
        .collect();
    (circle, angles)
}

#[test]
fn noise_free_circles_recover_axis_centre_radius() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let opts = AxisFitOptions::default();
    for kind in ["vertical", "horizontal", "oblique"] {
        let (mut worst_dir, mut worst_c, mut worst_r): (f64, f64, f64) = (0.0, 0.0, 0.0);
        for _ in 0..200 {
            let (circle, angles) = random_circle(&mut rng, kind);
            let pts = circle.points(&angles);
            for given in [None, Some(angles.as_slice())] {
                let fit = fit_axis(&pts, given, &opts).unwrap();
                worst_dir = worst_dir.max(angle(&fit.direction, &circle.d));
                worst_c = worst_c.max((fit.point_on_axis - circle.c).norm());
                worst_r = worst_r.max((fit.radius - circle.r).abs());
                let sweep = angles[angles.len() - 1] - angles[0];
                assert!((fit.sweep - sweep).abs() < 1e-11, "{} {}", fit.sweep, sweep);
                assert!(fit.warnings.is_empty(), "{:?}", fit.warnings);
                assert!(fit.flatness < 1e-14 && fit.fit_rms < 1e-14 && fit.circle_rms < 1e-14);
                assert_eq!(fit.plane.normal, fit.direction);
            }
        }
        println!("{kind}: worst direction {worst_dir:.2e} rad, centre {worst_c:.2e} m, radius {worst_r:.2e} m");
        assert!(worst_dir < 1e-12, "{kind}: direction error {worst_dir:e}");
        assert!(worst_c < 1e-12, "{kind}: centre error {worst_c:e}");
        assert!(worst_r < 1e-12, "{kind}: radius error {worst_r:e}");
    }
}

#[test]
fn reversed_order_flips_the_axis_and_decreasing_angles_do_not() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let opts = AxisFitOptions::default();
    for _ in 0..20 {
        let (circle, angles) = random_circle(&mut rng, "oblique");
        let pts = circle.points(&angles);
        let fwd = fit_axis(&pts, None, &opts).unwrap();
        // The same sweep listed from high to low angle, without angles: opposite sense.
        let rev_pts: Vec<_> = pts.iter().rev().copied().collect();
        let rev = fit_axis(&rev_pts, None, &opts).unwrap();
        assert!(angle(&rev.direction, &(-circle.d.into_inner())) < 1e-12);
        assert!((rev.point_on_axis - fwd.point_on_axis).norm() < 1e-12);
        // A sweep recorded with decreasing joint angle, angles given: the right axis.
        let rev_angles: Vec<f64> = angles.iter().rev().copied().collect();
        let rec = fit_axis(&rev_pts, Some(&rev_angles), &opts).unwrap();
        assert!(angle(&rec.direction, &circle.d) < 1e-12);
        // Shuffled recording order with angles: still right.
        let mut idx: Vec<usize> = (0..pts.len()).collect();
        for i in (1..idx.len()).rev() {
            idx.swap(i, rng.random_range(0..=i));
        }
        let sh_pts: Vec<_> = idx.iter().map(|&i| pts[i]).collect();
        let sh_angles: Vec<f64> = idx.iter().map(|&i| angles[i]).collect();
        let sh = fit_axis(&sh_pts, Some(&sh_angles), &opts).unwrap();
        assert!(angle(&sh.direction, &circle.d) < 1e-12);
        // The shuffled points without angles are flagged.
        if let Ok(bad) = fit_axis(&sh_pts, None, &opts) {
            assert!(bad
                .warnings
                .iter()
                .any(|w| matches!(w, AxisWarning::NonMonotonicSweep { .. })));
        }
    }
}

#[test]
fn regression_fails_for_vertical_planes_and_matches_tls_for_horizontal_ones() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let reg = AxisFitOptions {
        plane_method: PlaneMethod::Regression,
        ..AxisFitOptions::default()
    };
    let tls = AxisFitOptions::default();
    let angles: Vec<f64> = (0..60).map(|k| f64::from(k).to_radians()).collect();
    let sigma = 2e-5;
    let (mut vertical_reg, mut vertical_tls) = (Vec::new(), Vec::new());
    let mut worst_horizontal_diff: f64 = 0.0;
    for _ in 0..20 {
        // Vertical plane, noise-free: the regression's design matrix is singular.
        let circle = Circle::new(
            random_axis(&mut rng, "vertical"),
            Point3::new(0.3, -0.2, 0.8),
            0.1,
            Vector3::z(),
        );
        let pts = circle.points(&angles);
        assert!(matches!(
            fit_axis(&pts, Some(&angles), &reg),
            Err(AxisError::RegressionDegenerate { .. })
        ));
        // With noise it returns garbage, flagged by a warning.
        let noisy: Vec<_> = pts
            .iter()
            .map(|p| p + Vector3::from_fn(|_, _| sigma * axis_common::gauss(&mut rng)))
            .collect();
        let r = fit_axis(&noisy, Some(&angles), &reg).unwrap();
        assert!(r
            .warnings
            .iter()
            .any(|w| matches!(w, AxisWarning::RegressionNearlyVertical { .. })));
        let t = fit_axis(&noisy, Some(&angles), &tls).unwrap();
        vertical_reg.push(angle(&r.direction, &circle.d));
        vertical_tls.push(angle(&t.direction, &circle.d));

        // Horizontal plane: regression and TLS agree (noise-free exactly, noisy closely).
        let circle = Circle::new(
            Vector3::z(),
            Point3::new(0.3, -0.2, 0.8),
            0.1,
            random_unit(&mut rng),
        );
        let pts = circle.points(&angles);
        let r = fit_axis(&pts, Some(&angles), &reg).unwrap();
        assert!(angle(&r.direction, &circle.d) < 1e-12);
        assert!(r.warnings.is_empty());
        let noisy: Vec<_> = pts
            .iter()
            .map(|p| p + Vector3::from_fn(|_, _| sigma * axis_common::gauss(&mut rng)))
            .collect();
        let r = fit_axis(&noisy, Some(&angles), &reg).unwrap();
        let t = fit_axis(&noisy, Some(&angles), &tls).unwrap();
        worst_horizontal_diff = worst_horizontal_diff.max(angle(&r.direction, &t.direction));
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (mr, mt) = (median(&mut vertical_reg), median(&mut vertical_tls));
    println!(
        "vertical: median regression error {:.1} mrad, median TLS error {:.3} mrad; \
         horizontal: largest regression-TLS difference {:.2e} rad",
        mr * 1e3,
        mt * 1e3,
        worst_horizontal_diff
    );
    assert!(mr > 20.0 * mt);
    assert!(worst_horizontal_diff < 1e-6);
}

#[test]
fn flatness_and_rms_match_a_hand_computation() {
    // In-plane points (0.1 m cross and its centre) with offsets along the normal chosen
    // so that the TLS plane is z = 0: Σd = 0 and Σ d q = 0. Offsets 3h, 3h, -h, -h, -4h:
    // flatness 7h, RMS sqrt(36/5) h.
    let h = 1e-4;
    let local = [
        Point3::new(0.1, 0.0, 3.0 * h),
        Point3::new(-0.1, 0.0, 3.0 * h),
        Point3::new(0.0, 0.1, -h),
        Point3::new(0.0, -0.1, -h),
        Point3::new(0.0, 0.0, -4.0 * h),
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for _ in 0..10 {
        let rot = random_rotation(&mut rng);
        let shift = random_unit(&mut rng) * 0.7;
        let pts: Vec<_> = local.iter().map(|p| rot * p + shift).collect();
        let f = fit_plane(&pts, PlaneMethod::TotalLeastSquares).unwrap();
        assert!((f.flatness - 7.0 * h).abs() < 1e-15, "{}", f.flatness);
        assert!(
            (f.fit_rms - (36.0f64 / 5.0).sqrt() * h).abs() < 1e-15,
            "{}",
            f.fit_rms
        );
        assert!(
            angle(&f.normal, &(rot * Vector3::z())).min(angle(&f.normal, &(rot * -Vector3::z())))
                < 1e-13
        );
        assert!((f.centroid - Point3::from(shift)).norm() < 1e-15);
    }
}

#[test]
fn circle_rms_matches_a_hand_computation() {
    // 8 points at 45 deg steps, radii alternating R + e and R - e: by symmetry the
    // geometric circle has centre c and radius R, and the RMS residual is e.
    let (r, e) = (0.2, 1e-4);
    let circle = Circle::new(
        Vector3::new(1.0, 2.0, 3.0),
        Point3::new(0.4, 0.5, -0.6),
        r,
        Vector3::x(),
    );
    let angles: Vec<f64> = (0..8)
        .map(|k| f64::from(k) * std::f64::consts::FRAC_PI_4)
        .collect();
    let pts: Vec<_> = angles
        .iter()
        .enumerate()
        .map(|(k, t)| {
            let rk = if k % 2 == 0 { r + e } else { r - e };
            circle.c + (circle.e1 * t.cos() + circle.e2 * t.sin()) * rk
        })
        .collect();
    let fit = fit_axis(&pts, Some(&angles), &AxisFitOptions::default()).unwrap();
    assert!((fit.circle_rms - e).abs() < 1e-15, "{}", fit.circle_rms);
    assert!((fit.radius - r).abs() < 1e-15);
    assert!((fit.point_on_axis - circle.c).norm() < 1e-15);
    assert!((fit.sweep - 7.0 * std::f64::consts::FRAC_PI_4).abs() < 1e-13);
    assert!(angle(&fit.direction, &circle.d) < 1e-14);
}

#[test]
fn degenerate_input_is_an_error_with_numbers() {
    let opts = AxisFitOptions::default();
    let arc: Vec<_> = (0..10)
        .map(|k| {
            let t = f64::from(k) * 0.1;
            Point3::new(0.1 * t.cos(), 0.1 * t.sin(), 0.0)
        })
        .collect();

    let e = fit_axis(
        &arc[..2],
        None,
        &AxisFitOptions {
            sigma: Some(1e-5),
            ..opts.clone()
        },
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            AxisError::TooFewPoints {
                n: 2,
                needed: 3,
                ..
            }
        ),
        "{e}"
    );
    let e = fit_axis(&arc[..3], None, &opts).unwrap_err();
    assert!(
        matches!(
            e,
            AxisError::TooFewPoints {
                n: 3,
                needed: 4,
                ..
            }
        ),
        "{e}"
    );
    // Three points fit exactly when sigma is given.
    let f = fit_axis(
        &arc[..3],
        None,
        &AxisFitOptions {
            sigma: Some(1e-5),
            ..opts.clone()
        },
    )
    .unwrap();
    assert!((f.radius - 0.1).abs() < 1e-14);

    let dup = [arc[0], arc[1], arc[1], arc[0]];
    let e = fit_axis(&dup, None, &opts).unwrap_err();
    assert!(
        matches!(e, AxisError::TooFewDistinctPoints { n: 4, distinct: 2 }),
        "{e}"
    );
    assert!(e.to_string().contains("only 2 distinct"), "{e}");
    let same = [arc[3]; 5];
    let e = fit_axis(&same, None, &opts).unwrap_err();
    assert!(
        matches!(e, AxisError::TooFewDistinctPoints { distinct: 1, .. }),
        "{e}"
    );

    let line: Vec<_> = (0..10)
        .map(|k| Point3::new(0.3, 0.1, 0.2) + Vector3::new(1.0, -2.0, 0.5) * (0.01 * f64::from(k)))
        .collect();
    let e = fit_axis(&line, None, &opts).unwrap_err();
    match e {
        AxisError::Collinear {
            n,
            ratio,
            tolerance,
            ..
        } => {
            assert_eq!(n, 10);
            assert!(ratio < 1e-14 && tolerance == COLLINEAR_TOLERANCE);
        }
        other => panic!("{other}"),
    }

    // A noisy straight line passes the collinearity test but is refused, not fitted.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let noisy_line: Vec<_> = line
        .iter()
        .map(|p| p + Vector3::from_fn(|_, _| 2e-5 * axis_common::gauss(&mut rng)))
        .collect();
    let e = fit_axis(&noisy_line, None, &opts).unwrap_err();
    assert!(
        matches!(
            e,
            AxisError::SweepTooSmall { .. } | AxisError::CircleFitFailed { .. }
        ),
        "{e}"
    );

    let mut nan = arc.clone();
    nan[4].y = f64::NAN;
    let e = fit_axis(&nan, None, &opts).unwrap_err();
    assert!(
        matches!(e, AxisError::NonFinitePoint { index: 4, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("point 4"), "{e}");
    let mut inf = arc.clone();
    inf[7].z = f64::INFINITY;
    assert!(matches!(
        fit_axis(&inf, None, &opts),
        Err(AxisError::NonFinitePoint { index: 7, .. })
    ));

    let mut angles: Vec<f64> = (0..10).map(|k| f64::from(k) * 0.1).collect();
    let e = fit_axis(&arc, Some(&angles[..9]), &opts).unwrap_err();
    assert!(
        matches!(
            e,
            AxisError::AngleCountMismatch {
                points: 10,
                angles: 9
            }
        ),
        "{e}"
    );
    angles[2] = f64::NAN;
    assert!(matches!(
        fit_axis(&arc, Some(&angles), &opts),
        Err(AxisError::NonFiniteAngle { index: 2, .. })
    ));

    // A 2 deg arc: measured sweep too small.
    let short: Vec<_> = (0..10)
        .map(|k| {
            let t = f64::from(k) * (2f64 / 9.0).to_radians();
            Point3::new(0.1 * t.cos(), 0.1 * t.sin(), 0.0)
        })
        .collect();
    let e = fit_axis(&short, None, &opts).unwrap_err();
    match &e {
        AxisError::SweepTooSmall {
            what, sweep_deg, ..
        } => {
            assert_eq!(*what, "measured");
            assert!((sweep_deg - 2.0).abs() < 1e-9);
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("2.000 deg"), "{e}");
    // Commanded angles that barely move (e.g. wrong joint column): commanded too small.
    let tiny: Vec<f64> = (0..10).map(|k| f64::from(k) * 1e-4).collect();
    let e = fit_axis(&arc, Some(&tiny), &opts).unwrap_err();
    assert!(
        matches!(
            e,
            AxisError::SweepTooSmall {
                what: "commanded",
                ..
            }
        ),
        "{e}"
    );

    let e = fit_axis(
        &arc,
        None,
        &AxisFitOptions {
            sigma: Some(-1.0),
            ..opts.clone()
        },
    )
    .unwrap_err();
    assert!(
        matches!(e, AxisError::InvalidOption { name: "sigma", .. }),
        "{e}"
    );
}

#[test]
fn angles_in_degrees_are_flagged_as_a_sweep_mismatch() {
    let circle = Circle::new(
        Vector3::new(0.2, 1.0, 0.1),
        Point3::new(0.1, 0.2, 0.3),
        0.1,
        Vector3::x(),
    );
    let rad: Vec<f64> = (0..40).map(|k| f64::from(k).to_radians()).collect();
    let deg: Vec<f64> = (0..40).map(f64::from).collect();
    let pts = circle.points(&rad);
    let ok = fit_axis(&pts, Some(&rad), &AxisFitOptions::default()).unwrap();
    assert!(ok.warnings.is_empty());
    let bad = fit_axis(&pts, Some(&deg), &AxisFitOptions::default()).unwrap();
    assert!(bad
        .warnings
        .iter()
        .any(|w| matches!(w, AxisWarning::SweepMismatch { .. })));
    assert!(angle(&bad.direction, &circle.d) < 1e-12);
}

#[test]
fn result_serialises_to_json() {
    let circle = Circle::new(Vector3::z(), Point3::origin(), 0.1, Vector3::x());
    let angles: Vec<f64> = (0..20).map(|k| f64::from(k).to_radians()).collect();
    let fit = fit_axis(
        &circle.points(&angles),
        Some(&angles),
        &AxisFitOptions {
            sigma: Some(1e-5),
            ..AxisFitOptions::default()
        },
    )
    .unwrap();
    let json = serde_json::to_value(&fit).unwrap();
    let d = json["direction"].as_array().unwrap();
    assert!((d[2].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert!((json["radius"].as_f64().unwrap() - 0.1).abs() < 1e-12);
    assert_eq!(json["plane"]["method"], "total_least_squares");
}
