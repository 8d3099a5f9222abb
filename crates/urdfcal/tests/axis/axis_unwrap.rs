//! Sweeps read by their recorded joint angles: steps beyond 180° and sweeps beyond 360°,
//! and unusable sweep groups skipped while the others are used.

use crate::axis_common::{angle, Circle};
use nalgebra::{Point3, Vector3};
use urdfcal::axis::{fit_axis, fit_each_sweep, AxisError, AxisFitOptions, SweepError};
use urdfcal::data::{Sweep, SweepSet};

fn circle() -> Circle {
    Circle::new(
        Vector3::new(0.3, -0.2, 1.0),
        Point3::new(0.4, 0.1, 0.7),
        0.12,
        Vector3::x(),
    )
}

fn deg(v: &[f64]) -> Vec<f64> {
    v.iter().map(|d| d.to_radians()).collect()
}

/// The geometric step sum the fit used before the recorded angles unwrapped it: each
/// consecutive step folded into (-π, π] about the true axis.
fn geometric_sweep(c: &Circle, angles: &[f64]) -> f64 {
    let p = c.points(angles);
    p.windows(2)
        .map(|w| {
            let (a, b) = (w[0] - c.c, w[1] - c.c);
            a.cross(&b).dot(&c.d).atan2(a.dot(&b))
        })
        .sum::<f64>()
        .abs()
}

#[test]
fn a_wrist_sweep_at_minus_360_minus_72_216_360_deg_is_read_as_recorded() {
    let c = circle();
    let angles = deg(&[-360.0, -72.0, 216.0, 360.0]);
    let pts = c.points(&angles);
    // What the old, geometric reading saw: 288° steps folded to -72°, a 0.0° "arc"
    // (0.025° in the field data, with noise), below the 5° minimum.
    let old = geometric_sweep(&c, &angles);
    assert!(old < 1e-9, "{old}");
    let opts = AxisFitOptions::default();
    assert!(old < opts.min_sweep);
    let fit = fit_axis(&pts, Some(&angles), &opts).unwrap();
    assert!(
        angle(&fit.direction, &c.d) < 1e-9,
        "{}",
        angle(&fit.direction, &c.d)
    );
    assert!((fit.point_on_axis - c.c).norm() < 1e-9);
    assert!((fit.radius - c.r).abs() < 1e-9);
    assert!(
        (fit.sweep - 720f64.to_radians()).abs() < 1e-9,
        "{}",
        fit.sweep
    );
    assert!(fit.warnings.is_empty(), "{:?}", fit.warnings);
    // The same points recorded in decreasing order give the same axis.
    let rev_a: Vec<f64> = angles.iter().rev().copied().collect();
    let rev_p: Vec<_> = pts.iter().rev().copied().collect();
    let back = fit_axis(&rev_p, Some(&rev_a), &opts).unwrap();
    assert!(angle(&back.direction, &c.d) < 1e-9);
    // Without the angles, the geometry alone cannot tell: refused as too short an arc.
    assert!(matches!(
        fit_axis(&pts, None, &opts).unwrap_err(),
        AxisError::SweepTooSmall { .. }
    ));
}

#[test]
fn sweeps_through_180_and_beyond_360_deg_are_recovered() {
    let c = circle();
    let opts = AxisFitOptions::default();
    for (name, a) in [
        (
            "180 in 4 steps of 45",
            deg(&[0.0, 45.0, 90.0, 135.0, 180.0]),
        ),
        (
            "180 in 2 steps of 90 plus one",
            deg(&[-90.0, 0.0, 90.0, 91.0]),
        ),
        (
            "200 in steps of 100 and 200",
            deg(&[0.0, 100.0, 300.0, 310.0]),
        ),
        (
            "400 in steps of 40",
            (0..=10).map(|k| f64::from(40 * k).to_radians()).collect(),
        ),
        ("370 in steps of 185", deg(&[-185.0, 0.0, 185.0, 190.0])),
    ] {
        let fit = fit_axis(&c.points(&a), Some(&a), &opts).unwrap();
        let want = a[a.len() - 1] - a[0];
        assert!(angle(&fit.direction, &c.d) < 1e-9, "{name}");
        assert!((fit.point_on_axis - c.c).norm() < 1e-9, "{name}");
        assert!(
            (fit.sweep - want).abs() < 1e-9,
            "{name}: {} vs {want}",
            fit.sweep
        );
        assert!(fit.warnings.is_empty(), "{name}: {:?}", fit.warnings);
    }
}

fn sweep(joint: &str, c: &Circle, angles: &[f64], other: f64, line0: usize) -> Sweep {
    Sweep {
        joint: joint.into(),
        target: None,
        q: angles
            .iter()
            .flat_map(|&a| if joint == "a" { [a, other] } else { [other, a] })
            .collect(),
        angles: angles.to_vec(),
        points: c.points(angles),
        lines: (0..angles.len()).map(|k| line0 + k).collect(),
    }
}

#[test]
fn an_unusable_group_is_skipped_with_its_reason_and_the_rest_used() {
    let c = circle();
    let c2 = Circle::new(Vector3::x(), Point3::new(0.0, 0.5, 0.2), 0.1, Vector3::y());
    let good = deg(&[0.0, 20.0, 40.0, 60.0, 80.0]);
    let mut moving = sweep("b", &c2, &good, 0.3, 20);
    moving.q[2] = 0.35; // joint 'a' moves during the sweep of 'b'
    let set = SweepSet {
        file: "s.csv".into(),
        joint_names: vec!["a".into(), "b".into()],
        sweeps: vec![
            sweep("a", &c, &good, 0.1, 2),
            // Three points: the noise cannot be estimated.
            sweep("b", &c2, &deg(&[0.0, 30.0, 60.0]), 0.2, 10),
            // Too short an arc.
            sweep("a", &c, &deg(&[0.0, 1.0, 2.0, 3.0]), 0.5, 14),
            moving,
        ],
        ignored_columns: vec![],
    };
    let opts = AxisFitOptions::default();
    let (fits, skipped) = fit_each_sweep(&set, &opts).unwrap();
    assert_eq!(fits.len(), 1);
    assert_eq!(fits[0].0, 0);
    assert!(angle(&fits[0].1.direction, &c.d) < 1e-9);
    assert_eq!(skipped.len(), 3);
    let msgs: Vec<String> = skipped.iter().map(|s| s.to_string()).collect();
    assert!(
        msgs[0].starts_with("the sweep of 'b' (lines 10..12, 3 points) is skipped")
            && msgs[0].contains("--axis-sigma-mm"),
        "{}",
        msgs[0]
    );
    assert!(
        msgs[1].contains("lines 14..17") && msgs[1].contains("deg"),
        "{}",
        msgs[1]
    );
    assert!(
        msgs[2].contains("joint 'a' moved") && msgs[2].contains("(line 21)"),
        "{}",
        msgs[2]
    );
    // With the noise stated, the 3-point group is fitted too.
    let known = AxisFitOptions {
        sigma: Some(1e-5),
        ..AxisFitOptions::default()
    };
    let (fits, skipped) = fit_each_sweep(&set, &known).unwrap();
    assert_eq!(fits.iter().map(|f| f.0).collect::<Vec<_>>(), vec![0, 1]);
    assert!(angle(&fits[1].1.direction, &c2.d) < 1e-9);
    assert_eq!(skipped.len(), 2);
    // Nothing usable: an error listing every group.
    let none = SweepSet {
        sweeps: set.sweeps[1..].to_vec(),
        ..set.clone()
    };
    let e = fit_each_sweep(&none, &opts).unwrap_err();
    assert!(matches!(&e, SweepError::NoUsableSweep { skipped, .. } if skipped.len() == 3));
    assert!(e.to_string().starts_with("s.csv: no usable sweep"), "{e}");
}
