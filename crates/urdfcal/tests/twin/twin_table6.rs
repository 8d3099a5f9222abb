//! The tuned twin against the paper's Table 6, and the full model's bound.

use super::twin_effects::twin;
use urdfcal::calibrate::compare::{compare, CompareData};
use urdfcal::calibrate::twin::{table6, twin_methods};
use urdfcal::report::{estimation_bound, full_model_bound, JointSide};
use urdfcal::sim::twin::{Effect, DEFAULT_TRACKER_FRAME};

/// Mean validation errors (mm) vs the measurements: nominal, then each twin method.
fn rows(seed: u64) -> Vec<(String, f64)> {
    let s = twin(&Effect::ALL, Some(DEFAULT_TRACKER_FRAME), seed);
    let methods: Vec<_> = twin_methods(1e-3, None)
        .into_iter()
        .map(|m| m.spec)
        .collect();
    let c = compare(
        &s.robot.chain,
        &s.robot.nominal_params,
        &CompareData {
            identify: &s.identify,
            validate: &s.validate,
            sweeps: Some(&s.sweeps),
            truth: Some(&s.robot.true_params),
            sigma_m: 1e-3,
        },
        &methods,
    );
    let mut out = vec![(
        "nominal model".to_string(),
        c.before.vs_measured.mean_m * 1e3,
    )];
    for m in &c.methods {
        let (_, e) = m.result.as_ref().unwrap();
        out.push((m.name.clone(), e.vs_measured.mean_m * 1e3));
    }
    out
}

/// The tolerances of the README's twin section: the paper's headline row (axis + KF)
/// within 20 %, least squares within 25 %; the nominal model and the axis method
/// cannot come near with Table 5 + Table 1 as the truth (its geometry alone puts the
/// nominal model 22 mm off, and makes the axis method better than nominal): they are
/// held to the twin's own figures (nominal 24-30 mm, axis 11-16 mm).
#[test]
fn the_tuned_twin_lands_near_the_papers_table6() {
    for seed in [0, 1] {
        let r = rows(seed);
        eprintln!("seed {seed}: {r:?}");
        let get = |name: &str| r.iter().find(|(n, _)| n.starts_with(name)).unwrap().1;
        let paper = |label: &str| table6(label).unwrap().mean_mm;
        let rel = |x: f64, p: f64| (x - p).abs() / p;
        assert!(rel(get("axis + kf"), paper("axis + KF")) < 0.20, "{r:?}");
        assert!(rel(get("lsq"), paper("least squares")) < 0.25, "{r:?}");
        assert!((24.0..30.0).contains(&get("nominal")), "{r:?}");
        assert!((11.0..16.0).contains(&get("axis (")), "{r:?}");
        // urdfcal's geometry-only fit: better than the paper's, far above the noise.
        let lm = get("lm (geometry only)");
        assert!(lm < get("axis + kf") && lm > 1.0, "{r:?}");
    }
}

#[test]
fn the_full_model_bound_reduces_to_the_estimation_bound_and_grows_with_joint_noise() {
    let s = twin(&[Effect::TrackerNoise], None, 2);
    let chain = &s.robot.chain;
    let p = &s.robot.true_params;
    let kept = urdfcal::params::scheme::paper_scheme(chain).identifiable;
    let zero = [0.0; 7];
    let none = [false; 7];
    let mut no_torque = |_: &[f64], out: &mut [f64]| out.fill(0.0);
    let side = JointSide {
        variance: &zero,
        compliance: &none,
    };
    let a = full_model_bound(
        chain,
        p,
        &kept,
        &side,
        &mut no_torque,
        &s.identify,
        &s.validate,
        1e-3,
    )
    .unwrap();
    let b = estimation_bound(chain, p, &kept, &s.identify, &s.validate, 1e-3).unwrap();
    assert!((a.vs_truth_mean_m - b.vs_truth_mean_m).abs() < 1e-9 * b.vs_truth_mean_m);
    assert!((a.vs_measured_mean_m - b.vs_measured_mean_m).abs() < 1e-9 * b.vs_measured_mean_m);
    // Joint noise of 0.5 mrad per joint: the bound rises to about the noise's own
    // end-point error (a few tenths of a millimetre), far above the tracker's 20 µm.
    let v = [0.25e-6; 7];
    let side = JointSide {
        variance: &v,
        compliance: &none,
    };
    let c = full_model_bound(
        chain,
        p,
        &kept,
        &side,
        &mut no_torque,
        &s.identify,
        &s.validate,
        1e-3,
    )
    .unwrap();
    assert!(
        c.vs_truth_mean_m > 1e-4 && c.vs_truth_mean_m < 1e-3,
        "{c:?}"
    );
    // Estimating the compliances too can only widen it.
    let u = urdfcal::urdf::Urdf::baxter();
    let masses = urdfcal::model::MassModel::new(&u, chain).unwrap();
    let mut g = masses
        .at(
            chain,
            p.as_slice(),
            nalgebra::Vector3::new(0.0, 0.0, -9.81),
            None,
        )
        .unwrap();
    let all = [true; 7];
    let side = JointSide {
        variance: &v,
        compliance: &all,
    };
    let d = full_model_bound(
        chain,
        p,
        &kept,
        &side,
        &mut |q, out| g.torques(q, out),
        &s.identify,
        &s.validate,
        1e-3,
    )
    .unwrap();
    assert!(
        d.vs_truth_mean_m >= c.vs_truth_mean_m * (1.0 - 1e-9),
        "{d:?} {c:?}"
    );
}
