//! Noise-free recovery by LM: every identifiable parameter to 1e-9 (Table 3 truth,
//! the paper's Table 1 truth, a random truth on the test robot with a prismatic joint
//! and every parameter group).
//!
//! A truth whose fixed parameters differ from nominal (Table 1: rotations about the
//! joint axes, a tilted w2 with the tool on its axis) is compared in its canonical
//! form: the same forward kinematics written with the fixed parameters at nominal,
//! computed here independently by moving each joint's twist about its axis and slide
//! along it into the next frame (Baxter: every axis is z and no fixed joint sits
//! between two arm joints), and the w2 tilt into w2's origin and the tool point.
use crate::nonlinear_common::*;
use nalgebra::{DVector, Matrix3, UnitQuaternion, Vector3};
use urdfcal::calibrate::identifiability;
use urdfcal::model::{so3, Chain};
use urdfcal::params::scheme::paper_scheme;
use urdfcal::params::{Group, Registry};
use urdfcal::report::PoseErrors;
use urdfcal::sim::paper_robot;
use urdfcal::urdf::Urdf;

const DEFAULT: [Group; 3] = [Group::Positions, Group::Orientations, Group::Tool];

/// `Exp(dphi) = Exp(swing) · Rz(twist)` with `swing.z = 0`.
fn swing_twist(dphi: &Vector3<f64>) -> (Vector3<f64>, f64) {
    let q = UnitQuaternion::from_scaled_axis(*dphi);
    let twist = 2.0 * q.k.atan2(q.w);
    let swing = q * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -twist);
    (swing.scaled_axis(), twist)
}

/// The truth with every joint's twist about (and slide along) its z axis moved down the
/// chain, and, if `untilt_last`, the last joint's tilt moved into its origin and the
/// tool point (valid when the tool point is on the last axis).
fn canonical(
    chain: &Chain,
    nominal: &DVector<f64>,
    truth: &DVector<f64>,
    untilt_last: bool,
) -> DVector<f64> {
    let lay = chain.layout();
    let n = chain.dof();
    let scheme = paper_scheme(chain);
    let mut p = truth.clone();
    let get = |p: &DVector<f64>, i: usize| Vector3::new(p[i], p[i + 1], p[i + 2]);
    let put = |p: &mut DVector<f64>, i: usize, v: Vector3<f64>| {
        for k in 0..3 {
            p[i + k] = v[k];
        }
    };
    for j in 0..n {
        let rpy = so3::rpy_matrix(&chain.joints()[j].origin.rpy);
        let (swing, twist) = swing_twist(&get(&p, lay.dphi(j)));
        put(&mut p, lay.dphi(j), swing);
        let rz: Matrix3<f64> = so3::exp(&(Vector3::z() * twist));
        if j + 1 < n {
            let r1 = so3::rpy_matrix(&chain.joints()[j + 1].origin.rpy);
            let t1 = rz * get(&p, lay.origin_xyz(j + 1));
            put(&mut p, lay.origin_xyz(j + 1), t1);
            let d1 = so3::log(&(r1.transpose() * rz * r1 * so3::exp(&get(&p, lay.dphi(j + 1)))));
            put(&mut p, lay.dphi(j + 1), d1);
        } else {
            let t = rz * get(&p, lay.tool());
            put(&mut p, lay.tool(), t);
        }
        // Slide along the axis (in the parent frame) back to the nominal coordinate.
        let u = rpy * so3::exp(&swing) * Vector3::z();
        let c = scheme.fixed[j] - lay.origin_xyz(j);
        let delta = (nominal[scheme.fixed[j]] - p[scheme.fixed[j]]) / u[c];
        let t = get(&p, lay.origin_xyz(j)) + u * delta;
        put(&mut p, lay.origin_xyz(j), t);
        let next = if j + 1 < n {
            lay.origin_xyz(j + 1)
        } else {
            lay.tool()
        };
        p[next + 2] -= delta;
    }
    if untilt_last {
        let j = n - 1;
        let rpy = so3::rpy_matrix(&chain.joints()[j].origin.rpy);
        let tool = get(&p, lay.tool());
        assert!(
            tool.xy().norm() < 1e-12,
            "the tool point is not on the last axis"
        );
        let v = rpy * so3::exp(&get(&p, lay.dphi(j))) * tool;
        let u = rpy * Vector3::z();
        let c = scheme.fixed[j] - lay.origin_xyz(j);
        let t = get(&p, lay.origin_xyz(j));
        let tz = (t[c] + v[c] - nominal[scheme.fixed[j]]) / u[c];
        put(&mut p, lay.origin_xyz(j), t + v - u * tz);
        put(&mut p, lay.tool(), Vector3::new(0.0, 0.0, tz));
        put(&mut p, lay.dphi(j), Vector3::zeros());
    }
    p
}

fn paper_case(with_table1: bool) {
    let robot = paper_robot(&Urdf::baxter(), with_table1).unwrap();
    let s = sim(robot, 0.0, 150, 5);
    let chain = &s.robot.chain;
    let cal = run(&s, &lm_options(&DEFAULT, false));
    let lm = cal.lm.as_ref().unwrap();
    assert!(lm.converged, "{:?}", lm.termination);
    // The true tool point lies on w2's axis: the first solution shows w2's tilt is not
    // identifiable; it is fixed and the fit repeated.
    let refit = lm.refit.as_ref().expect("refit");
    let reg = Registry::new(chain);
    let names: Vec<&str> = refit
        .fixed
        .iter()
        .map(|&i| reg.params[i].name.as_str())
        .collect();
    assert_eq!(names, ["left_w2.dphi.x", "left_w2.dphi.y"]);
    let truth = canonical(chain, &s.robot.nominal_params, &s.robot.true_params, true);
    // The canonical truth is the same robot ...
    let same = fk_difference(chain, &truth, &s.robot.true_params, 500, 1);
    assert!(same < 1e-14, "{same:e}");
    // ... with the fixed parameters at nominal ...
    for i in (0..truth.len()).filter(|i| !cal.estimated.contains(i)) {
        assert!(
            (truth[i] - s.robot.nominal_params[i]).abs() < 1e-14,
            "{}",
            reg.params[i].name
        );
    }
    // ... and LM recovers every estimated parameter.
    let (w, name) = worst(chain, &cal.params, &truth, &cal.estimated);
    assert!(w < 1e-9, "table1 = {with_table1}: {name} off by {w:e}");
    // Table 1's truth is not in canonical form (Table 3's is): the comparison above is
    // not the trivial one.
    let (raw, _) = worst(chain, &cal.params, &s.robot.true_params, &cal.estimated);
    assert_eq!(raw > 1e-4, with_table1, "{raw:e}");
    let e = PoseErrors::of(&chain.kinematics(cal.params.as_slice()), &s.validate).summary();
    assert!(e.vs_truth.unwrap().max_m < 1e-9);
    assert!(fk_difference(chain, &cal.params, &s.robot.true_params, 500, 2) < 1e-9);
}

#[test]
fn lm_recovers_the_table3_truth() {
    paper_case(false);
}

#[test]
fn lm_recovers_the_table1_truth_in_canonical_form() {
    paper_case(true);
}

#[test]
fn lm_recovers_a_random_truth_on_the_test_robot_with_every_group() {
    let urdf = test_robot();
    let chain = Chain::new(&urdf, "world", "tool_link").unwrap();
    let nominal = chain.nominal_params(v3(0.03, -0.02, 0.08));
    let groups = [
        Group::Positions,
        Group::Orientations,
        Group::Offsets,
        Group::Base,
        Group::Tool,
    ];
    let opts = lm_options(&groups, false);
    let probe = sim(
        robot_with_truth(&urdf, chain.clone(), nominal.clone(), nominal.clone()),
        0.0,
        200,
        7,
    );
    let sel = identifiability(&chain, &nominal, &probe.identify, &[], &opts).unwrap();
    assert_eq!(sel.candidates.len(), 7 * 6 + 9);
    // Truth: the identifiable parameters perturbed (2 cm, 20 mrad), the base by more.
    let mut truth = perturbed(&chain, &nominal, &sel.kept, 0.02, 0.02, 8);
    let lay = chain.layout();
    for k in 0..3 {
        if sel.kept.contains(&(lay.base_xyz() + k)) {
            truth[lay.base_xyz() + k] += 0.3;
        }
    }
    let s = sim(
        robot_with_truth(&urdf, chain.clone(), nominal.clone(), truth.clone()),
        0.0,
        200,
        9,
    );
    let cal = run(&s, &opts);
    let lm = cal.lm.as_ref().unwrap();
    assert!(lm.converged && lm.refit.is_none(), "{lm:?}");
    assert_eq!(cal.estimated, sel.kept);
    let (w, name) = worst(&chain, &cal.params, &truth, &cal.estimated);
    assert!(w < 1e-9, "{name} off by {w:e}");
    // The prismatic joint's offset is confounded with its origin's slide: fixed.
    let reg = Registry::new(&chain);
    let fixed: Vec<&str> = sel
        .fixed
        .iter()
        .map(|&i| reg.params[i].name.as_str())
        .collect();
    assert!(fixed.contains(&"j3.offset"), "{fixed:?}");
    assert!(fk_difference(&chain, &cal.params, &truth, 500, 3) < 1e-9);
}
