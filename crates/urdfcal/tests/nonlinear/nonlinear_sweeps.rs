//! Both kinds of data in one estimate: the sweeps' measured axis directions enter LM
//! as prior rows (2 per joint, weighted by the plane fits' covariances).
use crate::nonlinear_common::*;
use urdfcal::model::AxisGeometry;
use urdfcal::params::{Group, Registry};
use urdfcal::report::PoseErrors;
use urdfcal::sim::paper_robot;
use urdfcal::urdf::Urdf;

const DEFAULT: [Group; 3] = [Group::Positions, Group::Orientations, Group::Tool];

#[test]
fn sweeps_reduce_the_orientation_standard_errors() {
    let s = sim(paper_robot(&Urdf::baxter(), true).unwrap(), 1e-3, 150, 21);
    let chain = &s.robot.chain;
    let reg = Registry::new(chain);
    let without = run(&s, &lm_options(&DEFAULT, false));
    let with = run(&s, &lm_options(&DEFAULT, true));
    let lm = with.lm.as_ref().unwrap();
    assert!(lm.converged);
    assert_eq!(lm.axis_priors.len(), 7);
    assert_eq!(with.sweeps.len(), 7);
    assert_eq!(lm.rows, 3 * 150 + 2 * 7);
    // The w2 sweep measures w2's tilt, which the poses alone cannot (the true tool
    // point is on w2's axis): without sweeps it is fixed, with them it is estimated.
    let w2x = reg.index_of("left_w2.dphi.x").unwrap();
    assert!(!without.estimated.contains(&w2x) && with.estimated.contains(&w2x));
    let (se0, se1) = (without.std_errors().unwrap(), with.std_errors().unwrap());
    let mut ratios = Vec::new();
    for (k, &i) in without.estimated.iter().enumerate() {
        if reg.params[i].group != Group::Orientations {
            continue;
        }
        let k1 = with.estimated.iter().position(|&e| e == i).unwrap();
        let r = se1[k1] / se0[k];
        assert!(
            r < 1.0 + 1e-9,
            "{}: {} -> {}",
            reg.params[i].name,
            se0[k],
            se1[k1]
        );
        ratios.push(r);
    }
    ratios.sort_by(f64::total_cmp);
    let median = ratios[ratios.len() / 2];
    println!(
        "orientation standard errors with / without sweeps: median ratio {median:.3}, min {:.3}",
        ratios[0]
    );
    assert!(median < 0.85, "{ratios:?}");
    // And the estimate is at least as good.
    let err = |c: &urdfcal::calibrate::Calibration| {
        PoseErrors::of(&chain.kinematics(c.params.as_slice()), &s.validate)
            .summary()
            .vs_truth
            .unwrap()
            .mean_m
    };
    assert!(
        err(&with) < 1.1 * err(&without),
        "{} vs {}",
        err(&with),
        err(&without)
    );
    // Orientation errors vs the truth are within 4 standard errors.
    for (k, &i) in with.estimated.iter().enumerate() {
        if reg.params[i].name.starts_with("left_w2.dphi") {
            let z = (with.params[i] - s.robot.true_params[i]) / se1[k];
            assert!(z.abs() < 4.0, "{}: z = {z}", reg.params[i].name);
        }
    }
}

#[test]
fn noise_free_sweeps_and_poses_recover_the_truth() {
    let s = sim(paper_robot(&Urdf::baxter(), true).unwrap(), 0.0, 150, 22);
    let cal = run(&s, &lm_options(&DEFAULT, true));
    let lm = cal.lm.as_ref().unwrap();
    assert!(lm.converged && lm.refit.is_none(), "{lm:?}");
    assert!(fk_difference(&s.robot.chain, &cal.params, &s.robot.true_params, 500, 1) < 1e-9);
    // With the sweeps w2's tilt is identified: its axis is where the truth's is (the
    // parameters themselves differ by the twist about the axis, fixed at nominal).
    let reg = Registry::new(&s.robot.chain);
    let i = reg.index_of("left_w2.dphi.x").unwrap();
    assert!(cal.estimated.contains(&i));
    let geometry = AxisGeometry::new(&s.robot.chain);
    let mut frames = Vec::new();
    let q = [0.1, -0.3, 0.2, 0.8, -0.4, 0.6, 0.0];
    let axis = |p: &nalgebra::DVector<f64>, frames: &mut Vec<_>| {
        geometry.world_axis(
            &s.robot.chain.kinematics(p.as_slice()),
            p.as_slice(),
            &q,
            6,
            frames,
            None,
        )
    };
    let d = (axis(&cal.params, &mut frames) - axis(&s.robot.true_params, &mut frames)).norm();
    assert!(d < 1e-9, "{d:e}");
    let nominal = axis(&s.robot.nominal_params, &mut frames);
    assert!((nominal - axis(&s.robot.true_params, &mut frames)).norm() > 1e-3);
}
