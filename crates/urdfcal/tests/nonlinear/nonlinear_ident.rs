//! The identifiability analysis `lm` and `ekf` start with: which parameters are fixed,
//! in which order, and why.
#![allow(clippy::result_large_err)] // CalibError is the library's error type.
use crate::nonlinear_common::*;
use urdfcal::calibrate::identifiability;
use urdfcal::calibrate::{CalibError, Selection};
use urdfcal::model::Chain;
use urdfcal::params::identifiability::FixReason;
use urdfcal::params::scheme::paper_scheme;
use urdfcal::params::{fix_order, fix_priority};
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
fn too_few_poses_fix_what_they_cannot_see_and_fit_the_rest() {
    let chain = Chain::baxter_left_arm();
    let groups = [
        Group::Positions,
        Group::Orientations,
        Group::Offsets,
        Group::Tool,
    ];
    let sel = analysis(&chain, v3(0.03, 0.04, 0.1), &groups, 5).unwrap();
    let u = sel.unseen.as_ref().expect("the rank deficit is reported");
    assert_eq!((u.poses, u.structural_rank), (5, 31));
    assert_eq!(u.rank, sel.report.rank);
    assert!(u.rank <= 15, "{}", u.rank);
    assert!(u.need >= 11);
    // Exactly the rank is kept; the rest is fixed.
    assert_eq!(sel.kept.len(), u.rank);
    assert_eq!(sel.kept.len() + sel.fixed.len(), 52);
    let msg = u.message();
    assert!(
        msg.contains("5 poses") && msg.contains("fixed at nominal") && msg.contains("at least"),
        "{msg}"
    );
    // calibrate fits what the data see: the parameters it estimates come from the
    // kept set and reproduce the noise-free poses.
    let nominal = chain.nominal_params(v3(0.03, 0.04, 0.1));
    let mut truth = nominal.clone();
    let t = truth.tool() + v3(0.002, -0.001, 0.003);
    truth.set_tool(&t);
    let s = sim(
        robot_with_truth(&Urdf::baxter(), chain.clone(), nominal.clone(), truth),
        0.0,
        5,
        1,
    );
    for method in [
        urdfcal::calibrate::Method::Lm,
        urdfcal::calibrate::Method::Ekf,
    ] {
        let mut o = lm_options(&groups, false);
        o.method = method;
        let cal = urdfcal::calibrate::calibrate(&chain, &nominal, Some(&s.identify), None, &o)
            .unwrap_or_else(|e| panic!("{method}: {e}"));
        let sel = cal.identifiability.as_ref().unwrap();
        assert!(sel.unseen.is_some(), "{method}");
        assert!(!cal.estimated.is_empty());
        assert!(
            cal.estimated.iter().all(|i| sel.kept.contains(i)),
            "{method}"
        );
        if method == urdfcal::calibrate::Method::Lm {
            let kin = chain.kinematics(cal.params.as_slice());
            for i in 0..s.identify.len() {
                let e = (kin.tool_position(s.identify.joints(i)) - s.identify.measured()[i]).norm();
                assert!(e < 1e-9, "pose {i}: {e:e}");
            }
        }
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
