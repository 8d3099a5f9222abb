//! Base frame registration: poses measured in a tracker frame 0.5 m and 0.3 rad away
//! from the robot's base are calibrated when the `base` group is selected.
use crate::nonlinear_common::*;
use nalgebra::{Isometry3, Vector3};
use urdfcal::calibrate::report::CalibrationReport;
use urdfcal::model::{Chain, Params};
use urdfcal::params::{Group, Registry};
use urdfcal::report::PoseErrors;
use urdfcal::urdf::Urdf;

fn tracker_truth(chain: &Chain) -> (Params, Params) {
    let nominal = chain.nominal_params(v3(0.03, 0.04, 0.1));
    let mut truth = nominal.clone();
    let b = Vector3::new(0.5, -0.2, 0.3);
    let r = Vector3::new(0.1, -0.2, 0.2).normalize() * 0.3;
    truth.set_base(&b, &r);
    (nominal, truth)
}

#[test]
fn base_and_tool_are_registered_exactly_from_noise_free_poses() {
    let chain = Chain::baxter_left_arm();
    let (nominal, truth) = tracker_truth(&chain);
    let s = sim(
        robot_with_truth(&Urdf::baxter(), chain.clone(), nominal, truth.clone()),
        0.0,
        60,
        1,
    );
    let cal = run(&s, &lm_options(&[Group::Base, Group::Tool], false));
    assert_eq!(cal.estimated.len(), 9);
    assert!(cal.lm.as_ref().unwrap().converged);
    let (w, name) = worst(&chain, &cal.params, &truth, &cal.estimated);
    assert!(w < 1e-9, "{name}: {w:e}");
    let iso = cal.world_from_base().unwrap();
    let want = Isometry3::new(
        Vector3::new(0.5, -0.2, 0.3),
        Vector3::new(0.1, -0.2, 0.2).normalize() * 0.3,
    );
    assert!((iso.to_homogeneous() - want.to_homogeneous()).amax() < 1e-9);
    // The report carries the estimate.
    let rep = CalibrationReport::new(
        &chain,
        &cal,
        None,
        1e-3,
        Some(&s.identify),
        Some(&s.validate),
    );
    let bf = rep.base_frame.expect("base frame in the report");
    for k in 0..3 {
        assert!((bf.xyz[k] - truth[chain.layout().base_xyz() + k]).abs() < 1e-9);
        assert!((bf.rotation_vector[k] - truth[chain.layout().base_rot() + k]).abs() < 1e-9);
    }
    // Without the base the same data cannot be fitted.
    let cal = run(&s, &lm_options(&[Group::Tool], false));
    let e = PoseErrors::of(&chain.kinematics(cal.params.as_slice()), &s.validate).summary();
    assert!(e.vs_measured.mean_m > 0.05);
}

#[test]
fn base_with_the_whole_geometry_keeps_the_tracker_frame_in_the_base() {
    let chain = Chain::baxter_left_arm();
    let (nominal, truth) = tracker_truth(&chain);
    let s = sim(
        robot_with_truth(&Urdf::baxter(), chain.clone(), nominal, truth.clone()),
        0.0,
        150,
        2,
    );
    let groups = [
        Group::Positions,
        Group::Orientations,
        Group::Base,
        Group::Tool,
    ];
    let cal = run(&s, &lm_options(&groups, false));
    let lm = cal.lm.as_ref().unwrap();
    assert!(lm.converged, "{lm:?}");
    let reg = Registry::new(&chain);
    let kept: Vec<&str> = cal
        .estimated
        .iter()
        .map(|&i| reg.params[i].name.as_str())
        .filter(|n| n.starts_with("base") || n.starts_with("left_s0"))
        .collect();
    // The first joint's frame is fixed where the base absorbs it, and the shift along
    // and the turn about s0's axis (which s1's frame could take as well) stay in the
    // base too: the whole tracker frame is in the base estimate, none in the URDF.
    assert_eq!(
        kept,
        ["base.x", "base.y", "base.z", "base.rx", "base.ry", "base.rz"]
    );
    let fk = fk_difference(&chain, &cal.params, &truth, 500, 3);
    assert!(fk < 1e-9, "{fk:e} {:?}", cal.lm);
    // The truth differs from nominal in the tracker frame only, so every estimated
    // parameter is the truth: the joints' at nominal, the base at the tracker frame.
    let (w, name) = worst(&chain, &cal.params, &truth, &cal.estimated);
    assert!(w < 1e-9, "{name}: {w:e}");
    let want = Isometry3::new(
        Vector3::new(0.5, -0.2, 0.3),
        Vector3::new(0.1, -0.2, 0.2).normalize() * 0.3,
    );
    let iso = cal.world_from_base().unwrap();
    assert!((iso.to_homogeneous() - want.to_homogeneous()).amax() < 1e-9);
}

#[test]
fn noisy_registration_is_within_its_standard_errors() {
    let chain = Chain::baxter_left_arm();
    let (nominal, truth) = tracker_truth(&chain);
    let s = sim(
        robot_with_truth(&Urdf::baxter(), chain.clone(), nominal, truth.clone()),
        1e-3,
        150,
        3,
    );
    let cal = run(&s, &lm_options(&[Group::Base, Group::Tool], false));
    let se = cal.std_errors().unwrap();
    let lm = cal.lm.as_ref().unwrap();
    assert!(
        (lm.residual_scale - 1.0).abs() < 0.15,
        "{}",
        lm.residual_scale
    );
    for (k, &i) in cal.estimated.iter().enumerate() {
        let z = (cal.params[i] - truth[i]) / se[k];
        assert!(z.abs() < 4.0, "parameter {i}: z = {z}");
        assert!(se[k] > 0.0 && se[k] < 2e-3);
    }
}
