//! The measurement frame: the rigid registration of [`urdfcal::calibrate::frame`]
//! against exact transforms and against a second method (LM over the base frame alone),
//! its rule on data in the base frame and in a tracker frame 2 m and 30° away, and the
//! fit the default then runs (the base group added): the geometry recovered, the
//! tracker frame in the base estimate and not in the URDF.
use crate::nonlinear_common::*;
use nalgebra::{Isometry3, Point3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use urdfcal::calibrate::frame::{check_frame, register};
use urdfcal::params::{Group, Registry};
use urdfcal::report::PoseErrors;
use urdfcal::sim::{paper_robot, SimRobot};
use urdfcal::urdf::Urdf;

/// The tracker 2 m from the base, turned 30° about a tilted axis.
fn tracker() -> Isometry3<f64> {
    Isometry3::new(
        Vector3::new(1.2, -1.5, 0.4).normalize() * 2.0,
        Vector3::new(0.3, 0.2, 1.0).normalize() * 30f64.to_radians(),
    )
}

/// The paper's robot (Table 1 orientations wrong too) measured in the tracker frame.
fn robot_in_tracker() -> SimRobot {
    let mut r = paper_robot(&Urdf::baxter(), true).unwrap();
    let t = tracker();
    r.true_params
        .set_base(&t.translation.vector, &t.rotation.scaled_axis());
    r
}

#[test]
fn registration_recovers_an_exact_rigid_transform() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let t = tracker();
    let p: Vec<Vector3<f64>> = (0..20)
        .map(|_| {
            Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            )
        })
        .collect();
    let z: Vec<Vector3<f64>> = p.iter().map(|p| (t * Point3::from(*p)).coords).collect();
    let w: Vec<f64> = (0..20).map(|i| 1.0 + i as f64).collect();
    let got = register(&p, &z, &w).unwrap();
    let d = (got.to_homogeneous() - t.to_homogeneous()).amax();
    assert!(d < 1e-12, "{d:e}");
    // Collinear points leave a rotation free: no answer.
    let line: Vec<Vector3<f64>> = (0..5).map(|i| Vector3::new(i as f64, 0.0, 0.0)).collect();
    assert!(register(&line, &line, &[1.0; 5]).is_none());
    assert!(register(&p[..2], &z[..2], &[1.0; 2]).is_none());
}

#[test]
fn registration_equals_lm_over_the_base_frame_alone() {
    // Non-rigid data (geometric errors + noise): the closed form and LM over the six
    // base parameters minimise the same weighted sum of squares.
    let s = sim(robot_in_tracker(), 1e-3, 60, 4);
    let chain = &s.robot.chain;
    let nominal = &s.robot.nominal_params;
    let check = check_frame(chain, nominal, &s.identify, 1e-3).unwrap();
    let mut o = lm_options(&[Group::Base], false);
    o.nonlinear.max_iterations = 200;
    let cal = run(&s, &o);
    assert!(cal.lm.as_ref().unwrap().converged);
    let lm = cal.world_from_base().unwrap().to_homogeneous();
    let d = (check.transform().to_homogeneous() - lm).amax();
    assert!(d < 1e-8, "closed form vs LM: {d:e}");
}

fn report(label: &str, r: SimRobot, sigma: f64) -> bool {
    let s = sim(r, sigma, 60, 5);
    let c = check_frame(&s.robot.chain, &s.robot.nominal_params, &s.identify, 1e-3).unwrap();
    eprintln!(
        "{label}: rms {:.3} mm -> {:.3} mm registered ({:.1} % removed)",
        c.rms_nominal_m * 1e3,
        c.rms_registered_m * 1e3,
        c.removed_fraction() * 100.0
    );
    c.another_frame
}

#[test]
fn the_rule_tells_a_tracker_frame_from_geometric_errors() {
    let u = Urdf::baxter();
    assert!(!report(
        "table 3, base frame",
        paper_robot(&u, false).unwrap(),
        1e-3
    ));
    assert!(!report(
        "table 1, base frame",
        paper_robot(&u, true).unwrap(),
        1e-3
    ));
    assert!(report("table 1, tracker 2 m 30°", robot_in_tracker(), 1e-3));
    assert!(report(
        "table 1, tracker, noise-free",
        robot_in_tracker(),
        0.0
    ));
    // Half a metre and 0.3 rad (the base tests' tracker) is found too.
    let mut r = paper_robot(&u, true).unwrap();
    r.true_params
        .set_base(&Vector3::new(0.5, -0.2, 0.3), &Vector3::new(0.0, 0.0, 0.3));
    assert!(report("table 1, tracker 0.5 m 0.3 rad", r, 1e-3));
}

const GROUPS: [Group; 4] = [
    Group::Positions,
    Group::Orientations,
    Group::Tool,
    Group::Base,
];

/// The first joint's parameters (its frame, which the base frame replaces).
fn first_joint(reg: &Registry) -> Vec<usize> {
    (0..reg.params.len())
        .filter(|&i| reg.params[i].name.starts_with("left_s0."))
        .collect()
}

#[test]
fn with_the_base_the_geometry_is_recovered_and_the_urdf_keeps_no_tracker() {
    let s = sim(robot_in_tracker(), 0.0, 150, 6);
    let chain = &s.robot.chain;
    let cal = run(&s, &lm_options(&GROUPS, false));
    assert!(cal.lm.as_ref().unwrap().converged, "{:?}", cal.lm);
    // Predictions in the tracker frame equal the truth's.
    let fk = fk_difference(chain, &cal.params, &s.robot.true_params, 500, 9);
    assert!(fk < 1e-9, "{fk:e}");
    // The first joint's frame stays nominal: the tracker is in the base estimate.
    let reg = Registry::new(chain);
    for i in first_joint(&reg) {
        assert_eq!(
            cal.params[i], s.robot.nominal_params[i],
            "{}",
            reg.params[i].name
        );
    }
    let base = cal.world_from_base().unwrap();
    let d = base.translation.vector - tracker().translation.vector;
    assert!(d.norm() < 0.05, "base {:?}", base.translation);
    let angle = (base.rotation.inverse() * tracker().rotation).angle();
    assert!(angle < 0.05, "{angle}");
}

#[test]
fn noisy_tracker_data_give_a_sensible_fit() {
    let s = sim(robot_in_tracker(), 1e-3, 150, 8);
    let chain = &s.robot.chain;
    let cal = run(&s, &lm_options(&GROUPS, false));
    let kin = chain.kinematics(cal.params.as_slice());
    let e = PoseErrors::of(&kin, &s.validate).summary();
    let truth = e.vs_truth.unwrap().mean_m;
    assert!(truth < 0.6e-3, "vs truth {truth}");
    assert!(e.vs_measured.mean_m < 1.8e-3, "{}", e.vs_measured.mean_m);
    let scale = cal.residual_scale.unwrap();
    assert!((scale - 1.0).abs() < 0.15, "{scale}");
    let reg = Registry::new(chain);
    for i in first_joint(&reg) {
        assert_eq!(
            cal.params[i], s.robot.nominal_params[i],
            "{}",
            reg.params[i].name
        );
    }
}
