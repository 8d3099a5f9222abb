//! Chain extraction: structure, folding of fixed joints, and errors for bad chains.
use crate::common::*;
use nalgebra::{Isometry3, Vector3};
use urdfcal::model::{Chain, ChainError, Motion};
use urdfcal::urdf::JointKind;

#[test]
fn baxter_left_arm_structure() {
    let urdf = baxter_by_hand();
    let chain = Chain::new(&urdf, "base", "left_hand_link").unwrap();
    assert_eq!(
        chain.joint_names(),
        ["left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"]
    );
    assert_eq!(chain.dof(), 7);
    assert_eq!(chain.layout().len(), 66);
    assert_eq!(chain.layout().geometric_len(), 58);
    assert_eq!(
        chain.fixed_joints(),
        ["torso_t0", "left_torso_arm_mount", "left_hand_joint"]
    );
    // base -> torso -> mount folded into s0's prev_from_parent.
    let mount = urdf
        .joint("left_torso_arm_mount")
        .unwrap()
        .origin
        .isometry();
    let (dt, dr) = iso_diff(&chain.joints()[0].prev_from_parent, &mount);
    assert!(dt < 1e-16 && dr < 1e-16);
    for j in &chain.joints()[1..] {
        assert_eq!(j.prev_from_parent, Isometry3::identity());
    }
    let hand = urdf.joint("left_hand_joint").unwrap().origin.isometry();
    assert_eq!(chain.last_from_tip(), hand);
    let links: Vec<(&str, Option<usize>)> = chain
        .links()
        .iter()
        .map(|l| (l.name.as_str(), l.after_joint))
        .collect();
    assert_eq!(
        links,
        [
            ("base", None),
            ("torso", None),
            ("left_arm_mount", None),
            ("left_upper_shoulder", Some(0)),
            ("left_lower_shoulder", Some(1)),
            ("left_upper_elbow", Some(2)),
            ("left_lower_elbow", Some(3)),
            ("left_upper_forearm", Some(4)),
            ("left_lower_forearm", Some(5)),
            ("left_wrist", Some(6)),
            ("left_hand_link", Some(6)),
        ]
    );
    assert_eq!(chain.links().last().unwrap().anchor_from_link, hand);
    let s1 = &chain.joints()[1];
    assert_eq!(
        s1.urdf_index,
        urdf.joints
            .iter()
            .position(|j| j.name == "left_s1")
            .unwrap()
    );
    assert_eq!(s1.motion, Motion::Revolute);
    assert_eq!(s1.origin, urdf.joint("left_s1").unwrap().origin);
    assert!(s1.limit.is_some());
}

#[test]
fn fixed_joints_between_movable_joints_are_folded() {
    let urdf = odd_robot();
    let chain = Chain::new(&urdf, "world", "tip").unwrap();
    assert_eq!(chain.joint_names(), ["j1", "j2", "j3", "j4", "j5", "j6"]);
    assert_eq!(
        chain.fixed_joints(),
        [
            "world_to_base",
            "base_to_plate",
            "f1",
            "f2",
            "f3",
            "f_end1",
            "f_end2"
        ]
    );
    let o = |name: &str| urdf.joint(name).unwrap().origin.isometry();
    let close = |a: &Isometry3<f64>, b: &Isometry3<f64>| {
        let (dt, dr) = iso_diff(a, b);
        dt < 1e-15 && dr < 1e-15
    };
    assert!(close(
        &chain.joints()[0].prev_from_parent,
        &(o("world_to_base") * o("base_to_plate"))
    ));
    assert!(close(&chain.joints()[1].prev_from_parent, &o("f1")));
    assert!(close(
        &chain.joints()[4].prev_from_parent,
        &(o("f2") * o("f3"))
    ));
    assert!(close(&chain.last_from_tip(), &(o("f_end1") * o("f_end2"))));
    assert_eq!(chain.joints()[2].motion, Motion::Prismatic);
    assert!(chain.joints()[3].continuous);
    assert_eq!(
        chain.joints()[3].axis.into_inner(),
        Vector3::new(0.0, 0.0, -1.0)
    );
    let l4c = &chain.links()[chain.link_index("l4c").unwrap()];
    assert_eq!(l4c.after_joint, Some(3));
    assert!(close(&l4c.anchor_from_link, &(o("f2") * o("f3"))));
}

#[test]
fn unknown_link_names_the_file_and_suggests_close_names() {
    let urdf = baxter_by_hand();
    let err = Chain::new(&urdf, "base", "left_hnd_link").unwrap_err();
    match &err {
        ChainError::UnknownLink {
            role,
            link,
            suggestions,
            ..
        } => {
            assert_eq!(*role, "tip");
            assert_eq!(link, "left_hnd_link");
            assert_eq!(suggestions[0], "left_hand_link");
        }
        e => panic!("{e:?}"),
    }
    let msg = err.to_string();
    assert!(
        msg.contains("baxter_by_hand.urdf") && msg.contains("did you mean 'left_hand_link'"),
        "{msg}"
    );
    let err = Chain::new(&urdf, "bse", "left_hand_link")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("'bse'") && err.contains("base") && err.contains("did you mean"),
        "{err}"
    );
    let err = Chain::new(&urdf, "zzzzzzzzzz", "left_hand_link")
        .unwrap_err()
        .to_string();
    assert!(!err.contains("did you mean"), "{err}");
}

#[test]
fn no_path_says_where_the_tip_is_and_lists_reachable_links() {
    let urdf = odd_robot();
    // Tip above base.
    let err = Chain::new(&urdf, "l3", "l1").unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, ChainError::NoPath { .. }));
    assert!(msg.contains("above") && msg.contains("swap"), "{msg}");
    assert!(msg.contains("'l4'") && msg.contains("'tip'"), "{msg}");
    // Tip beside base.
    let err = Chain::new(&urdf, "side_link", "tip").unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("another branch") && msg.contains("'base'"),
        "{msg}"
    );
    assert!(msg.contains("no link hangs below 'side_link'"), "{msg}");
    if let ChainError::NoPath { reachable, .. } = Chain::new(&urdf, "l5", "l1").unwrap_err() {
        assert_eq!(reachable, ["l6", "l6b", "tip"]);
    } else {
        panic!();
    }
}

#[test]
fn floating_planar_and_mimic_joints_on_the_path_are_errors() {
    let urdf = odd_robot();
    let err = Chain::new(&urdf, "world", "float_child").unwrap_err();
    match &err {
        ChainError::UnsupportedJoint {
            joint, kind, line, ..
        } => {
            assert_eq!(joint, "float_j");
            assert_eq!(*kind, JointKind::Floating);
            assert!(*line > 0);
        }
        e => panic!("{e:?}"),
    }
    let msg = err.to_string();
    assert!(
        msg.contains("float_j") && msg.contains("floating") && msg.contains("odd_robot.urdf:"),
        "{msg}"
    );
    let msg = Chain::new(&urdf, "l1", "planar_link")
        .unwrap_err()
        .to_string();
    assert!(msg.contains("planar_j") && msg.contains("planar"), "{msg}");
    let err = Chain::new(&urdf, "world", "mimic_child").unwrap_err();
    assert!(
        matches!(&err, ChainError::MimicJoint { joint, mimicked, .. } if joint == "mimic_j" && mimicked == "j3")
    );
    let msg = err.to_string();
    assert!(
        msg.contains("mimic_j") && msg.contains("mimics joint 'j3'"),
        "{msg}"
    );
    // The Baxter gripper's mimic finger.
    let msg = Chain::new(&baxter_by_hand(), "base", "l_gripper_r_finger")
        .unwrap_err()
        .to_string();
    assert!(msg.contains("l_gripper_r_finger_joint"), "{msg}");
    // But branches off the path do not matter.
    assert!(Chain::new(&urdf, "world", "tip").is_ok());
}

#[test]
fn a_loop_of_joints_is_an_error_not_a_hang() {
    use JointKind::Fixed;
    let o = [0.0; 3];
    let urdf = Builder::new("loop")
        .link("root")
        .joint("a", Fixed, "c", "b", o, o, [1.0, 0.0, 0.0])
        .joint("b", Fixed, "b", "c", o, o, [1.0, 0.0, 0.0])
        .build();
    let err = Chain::new(&urdf, "root", "c").unwrap_err();
    assert!(matches!(err, ChainError::Loop { .. }), "{err:?}");
    assert!(err.to_string().contains("loop"));
}

/// A `<mimic>` on a fixed joint means nothing: the chain is built through it, and its
/// forward kinematics equal the naive reference's and those of the same URDF without
/// the tag (issue 8 item 8).
#[test]
fn a_fixed_joint_with_a_mimic_tag_is_accepted() {
    let text = |mimic: &str| {
        format!(
            r#"<robot name="m">
  <link name="a"/><link name="b"/><link name="c"/><link name="d"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="f" type="fixed"><parent link="b"/><child link="c"/>
    <origin xyz="0.05 0 0.2" rpy="0.1 0 0"/>{mimic}</joint>
  <joint name="j2" type="revolute"><parent link="c"/><child link="d"/>
    <origin xyz="0 0.02 0.1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"#
        )
    };
    let with = urdfcal::urdf::Urdf::parse(&text(r#"<mimic joint="j1"/>"#), "m.urdf").unwrap();
    let without = urdfcal::urdf::Urdf::parse(&text(""), "m.urdf").unwrap();
    let c1 = Chain::new(&with, "a", "d").unwrap();
    let c2 = Chain::new(&without, "a", "d").unwrap();
    assert_eq!(c1.fixed_joints(), ["f".to_string()]);
    let tool = nalgebra::Vector3::new(0.01, 0.0, 0.05);
    let k1 = c1.kinematics(c1.nominal_params(tool).as_slice());
    let k2 = c2.kinematics(c2.nominal_params(tool).as_slice());
    for q in [[0.0, 0.0], [0.3, -0.7], [-1.0, 1.0]] {
        let p1 = k1.tool_position(&q);
        let p2 = k2.tool_position(&q);
        let naive = naive_tool(&with, "a", "d", &q, c1.nominal_params(tool).as_slice());
        assert!((p1 - p2).norm() < 1e-15, "{p1} vs {p2}");
        assert!((p1 - naive).norm() < 1e-12, "{p1} vs {naive}");
    }
}
