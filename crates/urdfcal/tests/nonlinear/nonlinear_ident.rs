//! The identifiability analysis `lm` and `ekf` start with: which parameters are fixed,
//! in which order, and why.
#![allow(clippy::result_large_err)] // CalibError is the library's error type.
use crate::nonlinear_common::*;
use urdfcal::calibrate::identifiability;
use urdfcal::calibrate::{CalibError, Selection};
use urdfcal::model::Chain;
use urdfcal::params::identifiability::FixReason;
use urdfcal::params::scheme::paper_scheme;
use urdfcal::params::{fix_order, fix_priority, SelectError};
use urdfcal::params::{Group, Registry};
use urdfcal::urdf::Urdf;

const DEFAULT: [Group; 3] = [Group::Positions, Group::Orientations, Group::Tool];

fn analysis(
    chain: &Chain,
    tool: nalgebra::Vector3<f64>,
    groups: &[Group],
    n: usize,
) -> Result<Selection, CalibError> {
    let nominal = chain.nominal_params(tool);
    let s = sim(
        robot_with_truth(
            &Urdf::baxter(),
            chain.clone(),
            nominal.clone(),
            nominal.clone(),
        ),
        1e-3,
        n,
        1,
    );
    identifiability(
        chain,
        &nominal,
        &s.identify,
        &[],
        &lm_options(groups, false),
    )
}

fn fixed_names(sel: &Selection) -> Vec<String> {
    sel.report.fixed.iter().map(|f| f.name.clone()).collect()
}

#[test]
fn along_axis_origin_coordinates_are_fixed_first_for_baxter() {
    let chain = Chain::baxter_left_arm();
    let sel = analysis(&chain, v3(0.03, 0.04, 0.1), &DEFAULT, 150).unwrap();
    let scheme = paper_scheme(&chain);
    // The first seven fixed are exactly the paper's along-axis coordinates, in order.
    assert_eq!(&sel.fixed[..7], &scheme.fixed[..]);
    for f in &sel.report.fixed[..7] {
        assert_eq!(f.reason, FixReason::InSpan);
        assert!(f.distance < 1e-8, "{}: {}", f.name, f.distance);
    }
    // Then the orientation about each joint's own axis (z for every Baxter joint).
    let reg = Registry::new(&chain);
    let lay = chain.layout();
    let about: Vec<usize> = (0..7).map(|j| lay.dphi(j) + 2).collect();
    assert_eq!(&sel.fixed[7..], &about[..], "{:?}", fixed_names(&sel));
    // 45 candidates − 14 = 31 = the structural rank; nothing else is fixed.
    assert_eq!(sel.candidates.len(), 45);
    assert_eq!(sel.kept.len(), 31);
    assert_eq!(sel.structural_rank, 31);
    assert_eq!(sel.report.rank, 31);
    assert!(sel.kept.iter().all(|i| !sel.fixed.contains(i)));
    assert!(reg.params[sel.fixed[0]].name == "left_s0.origin.z");
}

#[test]
fn tool_point_on_the_last_axis_makes_its_tilt_unidentifiable() {
    // The paper's own reflector, (0, 0, 158.6) mm in left_wrist: on w2's axis.
    let chain = Chain::new(&Urdf::baxter(), "base", "left_wrist").unwrap();
    let sel = analysis(&chain, v3(0.0, 0.0, 0.1586), &DEFAULT, 150).unwrap();
    let names = fixed_names(&sel);
    for tilt in ["left_w2.dphi.x", "left_w2.dphi.y"] {
        let f = sel
            .report
            .fixed
            .iter()
            .find(|f| f.name == tilt)
            .unwrap_or_else(|| panic!("{tilt} not fixed: {names:?}"));
        // Its column is a combination of w2's origin translations.
        assert!(
            f.in_span_of
                .iter()
                .all(|c| c.name.starts_with("left_w2.origin") || c.name.starts_with("tool")),
            "{}",
            f.message
        );
        assert!(f.distance < 1e-8);
    }
    // Off the axis (the paper's nominal tool point) the tilt is identifiable.
    let off = analysis(&chain, v3(0.003, 0.004, 0.162), &DEFAULT, 150).unwrap();
    assert!(!fixed_names(&off)
        .iter()
        .any(|n| n.starts_with("left_w2.dphi.x") || n.starts_with("left_w2.dphi.y")));
    assert_eq!(off.kept.len(), sel.kept.len() + 2);
}

#[test]
fn joint_offset_is_confounded_with_the_rotation_about_its_axis() {
    let chain = Chain::baxter_left_arm();
    let sel = analysis(
        &chain,
        v3(0.03, 0.04, 0.1),
        &[Group::Orientations, Group::Offsets],
        150,
    )
    .unwrap();
    let lay = chain.layout();
    assert_eq!(sel.candidates.len(), 28);
    // dphi.z of every joint is fixed, as exactly ± its joint's offset.
    for (j, cj) in chain.joints().iter().enumerate() {
        let f = sel
            .report
            .fixed
            .iter()
            .find(|f| sel.candidates[f.index] == lay.dphi(j) + 2)
            .unwrap_or_else(|| panic!("{}", cj.name));
        let first = &f.in_span_of[0];
        assert_eq!(first.name, format!("{}.offset", cj.name), "{}", f.message);
        assert!(
            (first.coefficient.abs() - 1.0).abs() < 1e-9,
            "{}",
            f.message
        );
        assert!(f.distance < 1e-9);
        assert!(sel.kept.contains(&lay.offset(j)));
    }
    assert_eq!(sel.kept.len(), 21);
}

#[test]
fn too_few_poses_is_an_error_that_names_the_rank() {
    let chain = Chain::baxter_left_arm();
    let groups = [
        Group::Positions,
        Group::Orientations,
        Group::Offsets,
        Group::Tool,
    ];
    let err = analysis(&chain, v3(0.03, 0.04, 0.1), &groups, 5).unwrap_err();
    match &err {
        CalibError::Select(SelectError::InsufficientPoses {
            poses,
            rows,
            rank,
            structural_rank,
            candidates,
            need,
            ..
        }) => {
            assert_eq!((*poses, *rows, *candidates), (5, 15, 52));
            assert!(*rank <= 15, "{rank}");
            assert_eq!(*structural_rank, 31);
            assert!(*need >= 11);
        }
        e => panic!("{e}"),
    }
    let msg = err.to_string();
    assert!(
        msg.contains("5 poses") && msg.contains("measure more poses"),
        "{msg}"
    );
    // calibrate refuses the same data.
    let nominal = chain.nominal_params(v3(0.03, 0.04, 0.1));
    let s = sim(
        robot_with_truth(&Urdf::baxter(), chain.clone(), nominal.clone(), nominal),
        1e-3,
        5,
        1,
    );
    let mut o = lm_options(&groups, false);
    assert!(matches!(
        urdfcal::calibrate::calibrate(&chain, &s.robot.nominal_params, Some(&s.identify), None, &o),
        Err(CalibError::Select(SelectError::InsufficientPoses { .. }))
    ));
    o.method = urdfcal::calibrate::Method::Ekf;
    assert!(matches!(
        urdfcal::calibrate::calibrate(&chain, &s.robot.nominal_params, Some(&s.identify), None, &o),
        Err(CalibError::Select(SelectError::InsufficientPoses { .. }))
    ));
}

/// Noise-free single-joint sweeps from the zero pose of the first `joints` joints of
/// Baxter's left arm (a perturbed truth), `steps` poses each from -0.6 rad by `step`:
/// the chain, its nominal parameters and the poses.
fn zero_pose_sweeps(
    joints: usize,
    steps: usize,
    step: f64,
) -> (Chain, urdfcal::model::Params, urdfcal::data::PoseSet) {
    let chain = Chain::baxter_left_arm();
    let nominal = chain.nominal_params(v3(0.03, 0.04, 0.1));
    let mut truth = nominal.clone();
    for j in 0..chain.dof() {
        let t = truth.origin(j) + v3(0.002, -0.001, 0.0015);
        truth.set_origin(j, &t);
    }
    let t = truth.tool() + v3(0.002, -0.001, 0.003);
    truth.set_tool(&t);
    let kin = chain.kinematics(truth.as_slice());
    let dof = chain.dof();
    let mut q = Vec::new();
    let mut measured = Vec::new();
    for j in 0..joints {
        for k in 0..steps {
            let mut v = vec![0.0; dof];
            v[j] = -0.6 + step * k as f64;
            measured.push(kin.tool_position(&v));
            q.extend_from_slice(&v);
        }
    }
    let mut poses = urdfcal::data::PoseSet::unmeasured(
        "sweeps.csv",
        chain.joint_names().iter().map(|s| s.to_string()).collect(),
        q,
    );
    poses.measured_mut().copy_from_slice(&measured);
    (chain, nominal, poses)
}

/// Single-joint sweeps from the zero pose (six joints, six poses each, 36 in all, as
/// issue 8 met them; the last joint never moves): more equations than the rank they reach, but a lower rank than
/// the model allows. What they cannot see is fixed and listed, the rest fitted: the
/// noise-free poses are reproduced to 1e-9.
#[test]
fn sweep_poses_fix_what_they_cannot_see_and_fit_the_rest() {
    let (chain, nominal, poses) = zero_pose_sweeps(6, 6, 0.24);
    let groups = [Group::Positions, Group::Orientations, Group::Tool];
    for method in [
        urdfcal::calibrate::Method::Lm,
        urdfcal::calibrate::Method::Ekf,
    ] {
        let mut o = lm_options(&groups, false);
        o.method = method;
        let cal = urdfcal::calibrate::calibrate(&chain, &nominal, Some(&poses), None, &o)
            .unwrap_or_else(|e| panic!("{method}: {e}"));
        let sel = cal.identifiability.as_ref().unwrap();
        let u = sel.unseen.as_ref().expect("the rank deficit is reported");
        assert_eq!(u.structural_rank, 31);
        assert!(u.rank < 31 && u.rank > 0, "{}", u.rank);
        assert_eq!(sel.kept.len(), u.rank);
        assert!(
            u.message().contains("36 poses determine only"),
            "{}",
            u.message()
        );
        assert!(
            cal.estimated.iter().all(|i| sel.kept.contains(i)),
            "{method}"
        );
        if method == urdfcal::calibrate::Method::Lm {
            let fit = chain.kinematics(cal.params.as_slice());
            for i in 0..poses.len() {
                let e = (fit.tool_position(poses.joints(i)) - poses.measured()[i]).norm();
                assert!(e < 1e-9, "pose {i}: {e:e}");
            }
        }
    }
}

/// Sweeps of three joints only determine 15 of the 31 combinations: less than half of
/// what the model allows ([`urdfcal::params::selection::MIN_SEEN_FRACTION`]) is refused,
/// naming the file and what to measure.
#[test]
fn sweeps_of_three_joints_see_too_little_and_are_refused() {
    let (chain, nominal, poses) = zero_pose_sweeps(3, 12, 0.1);
    let groups = [Group::Positions, Group::Orientations, Group::Tool];
    for method in [
        urdfcal::calibrate::Method::Lm,
        urdfcal::calibrate::Method::Ekf,
    ] {
        let mut o = lm_options(&groups, false);
        o.method = method;
        let e = urdfcal::calibrate::calibrate(&chain, &nominal, Some(&poses), None, &o)
            .expect_err("refused")
            .to_string();
        assert!(
            e.contains("sweeps.csv: 36 poses") && e.contains("determine only 15 of the 31"),
            "{method}: {e}"
        );
        assert!(e.contains("measure more poses"), "{e}");
    }
}

#[test]
fn fix_priority_is_deterministic_and_stated() {
    let chain = Chain::baxter_left_arm();
    let reg = Registry::new(&chain);
    let lay = chain.layout();
    let all: Vec<usize> = (0..reg.len()).collect();
    let order = fix_order(&chain, &all);
    assert_eq!(order.len(), all.len());
    let names: Vec<&str> = order.iter().map(|&i| reg.params[i].name.as_str()).collect();
    assert_eq!(&names[..2], &["left_s0.origin.z", "left_s1.origin.y"]);
    assert_eq!(names[7], "left_s0.dphi.z");
    assert_eq!(names[14], "left_s0.offset");
    // With the base: the first joint's frame first, the base frame last of all (so the
    // second joint's frame, not the base, takes the along-axis symmetries of the first).
    assert_eq!(
        &names[21..26],
        &[
            "left_s0.origin.x",
            "left_s0.origin.y",
            "left_s0.dphi.x",
            "left_s0.dphi.y",
            "left_s1.dphi.x",
        ]
    );
    assert_eq!(
        &names[names.len() - 6..],
        &["base.rx", "base.ry", "base.rz", "base.x", "base.y", "base.z"]
    );
    // Without the base, the first joint is not singled out.
    let no_base = reg.groups(&DEFAULT);
    let p = fix_priority(&chain, &no_base);
    assert!(p.iter().all(|i| no_base.contains(i)));
    assert_eq!(reg.params[p[14]].name, "left_s0.dphi.x");
    assert!(!p.contains(&lay.origin_xyz(0)));
    // The test robot's tilted axes: the dphi component with the largest axis component.
    let tr = Chain::new(&test_robot(), "world", "tool_link").unwrap();
    let treg = Registry::new(&tr);
    let p = fix_priority(&tr, &(0..treg.len()).collect::<Vec<_>>());
    let n = tr.dof();
    // After the along-axis coordinates (a prismatic joint's whole origin is fixed).
    let k = urdfcal::params::scheme::paper_scheme(&tr).fixed.len();
    let about: Vec<&str> = p[k..k + n]
        .iter()
        .map(|&i| treg.params[i].name.as_str())
        .collect();
    assert_eq!(
        about,
        [
            "j1.dphi.z",
            "j2.dphi.x",
            "j3.dphi.z",
            "j4.dphi.y",
            "j5.dphi.z",
            "j6.dphi.x"
        ]
    );
}
