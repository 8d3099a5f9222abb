//! Forward kinematics against Pinocchio's (tests/data/golden_fk_*.json, format in that
//! folder's README), and the embedded Baxter's chains.
use crate::common::*;
use nalgebra::{Matrix3, Vector3};
use serde_json::Value;
use urdfcal::model::Chain;
use urdfcal::urdf::Urdf;

fn golden(file: &str) -> Value {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(file);
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn v3(v: &Value) -> Vector3<f64> {
    Vector3::from_iterator(v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
}

fn m3(v: &Value) -> Matrix3<f64> {
    let rows = v.as_array().unwrap();
    Matrix3::from_fn(|i, j| rows[i][j].as_f64().unwrap())
}

fn strings(v: &Value) -> Vec<String> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect()
}

/// Largest translation and rotation-entry differences over all chains, samples, links.
fn compare(urdf: &Urdf, file: &str) -> (f64, f64) {
    let data = golden(file);
    let mut worst = (0.0f64, 0.0f64);
    let mut frames = vec![];
    let mut count = 0;
    for c in data["chains"].as_array().unwrap() {
        let (base, tip) = (c["base"].as_str().unwrap(), c["tip"].as_str().unwrap());
        let chain = Chain::new(urdf, base, tip).unwrap();
        assert_eq!(chain.joint_names(), strings(&c["joints"]));
        let links: Vec<String> = chain.links().iter().map(|l| l.name.clone()).collect();
        assert_eq!(links, strings(&c["links"]));
        let params = chain.nominal_params(Vector3::zeros());
        let k = chain.kinematics(params.as_slice());
        for s in c["samples"].as_array().unwrap() {
            let q: Vec<f64> = s["q"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            k.world_from_links(&q, &mut frames);
            for (link, frame) in chain.links().iter().zip(&frames) {
                let g = &s["frames"][&link.name];
                let t = (frame.translation.vector - v3(&g["translation"]))
                    .abs()
                    .max();
                let r = (frame.rotation.to_rotation_matrix().into_inner() - m3(&g["rotation"]))
                    .abs()
                    .max();
                worst = (worst.0.max(t), worst.1.max(r));
                count += 1;
            }
            let g = &s["frames"][tip];
            let m = k.world_from_tip_matrix(&q);
            worst.0 = worst
                .0
                .max((m.translation.vector - v3(&g["translation"])).abs().max());
            worst.1 = worst
                .1
                .max((m.rotation.matrix() - m3(&g["rotation"])).abs().max());
            let w = k.world_from_tip(&q);
            worst.0 = worst
                .0
                .max((w.translation.vector - v3(&g["translation"])).abs().max());
            let wr = w.rotation.to_rotation_matrix().into_inner();
            worst.1 = worst.1.max((wr - m3(&g["rotation"])).abs().max());
            let tool = Vector3::new(0.003, 0.004, 0.162);
            let kt = chain.kinematics(chain.nominal_params(tool).as_slice());
            let expected = m3(&g["rotation"]) * tool + v3(&g["translation"]);
            worst.0 = worst.0.max((kt.tool_position(&q) - expected).abs().max());
        }
    }
    assert!(count > 600, "{count} frames compared");
    eprintln!(
        "{file}: {count} frames, max |dt| = {:e} m, max |dR| = {:e}",
        worst.0, worst.1
    );
    worst
}

#[test]
fn baxter_fk_matches_pinocchio() {
    let (t, r) = compare(&Urdf::baxter(), "golden_fk_baxter.json");
    assert!(t < 1e-12 && r < 1e-12, "{t:e} {r:e}");
}

#[test]
fn test_robot_fk_matches_pinocchio() {
    let (t, r) = compare(&test_robot(), "golden_fk_test_robot.json");
    assert!(t < 1e-12 && r < 1e-12, "{t:e} {r:e}");
}

#[test]
fn paper_setup_wrist_tip_with_tool_matches_pinocchio() {
    // The paper's set-up: tip left_wrist, tool point (3, 4, 162) mm in the wrist frame.
    let urdf = Urdf::baxter();
    let chain = Chain::new(&urdf, "base", "left_wrist").unwrap();
    assert_eq!(chain.dof(), 7);
    assert_eq!(chain.last_from_tip(), nalgebra::Isometry3::identity());
    let tool = Vector3::new(0.003, 0.004, 0.162);
    let k = chain.kinematics(chain.nominal_params(tool).as_slice());
    let data = golden("golden_fk_baxter.json");
    let c = data["chains"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["tip"] == "left_hand_link")
        .unwrap();
    let mut worst = 0.0f64;
    for s in c["samples"].as_array().unwrap() {
        let q: Vec<f64> = s["q"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let g = &s["frames"]["left_wrist"];
        let expected = m3(&g["rotation"]) * tool + v3(&g["translation"]);
        worst = worst.max((k.tool_position(&q) - expected).abs().max());
    }
    eprintln!("wrist + tool: max |dp| = {worst:e} m");
    assert!(worst < 1e-12);
}

#[test]
fn embedded_baxter_chains() {
    let urdf = Urdf::baxter();
    let chain = Chain::new(&urdf, "base", "left_hand_link").unwrap();
    assert_eq!(chain, Chain::baxter_left_arm());
    assert_eq!(chain, Chain::default());
    assert_eq!(
        chain.joint_names(),
        ["left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"]
    );
    assert_eq!(
        chain.fixed_joints(),
        ["torso_t0", "left_torso_arm_mount", "left_hand_joint"]
    );
    assert_eq!(chain.layout().len(), 66);
    assert_eq!(chain.layout().geometric_len(), 58);
    // Same numbers as the hand-built copy.
    let by_hand = Chain::new(&baxter_by_hand(), "base", "left_hand_link").unwrap();
    for (a, b) in chain.joints().iter().zip(by_hand.joints()) {
        assert_eq!(a.origin, b.origin, "{}", a.name);
        assert_eq!(a.axis, b.axis);
        assert_eq!(a.limit, urdf.joint(&a.name).unwrap().limit);
    }
    // The gripper finger mimics the other one.
    let err = Chain::new(&urdf, "base", "l_gripper_r_finger")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("l_gripper_r_finger_joint") && err.contains("<embedded baxter.urdf>"),
        "{err}"
    );
    let err = Chain::new(&urdf, "left_hand_link", "base")
        .unwrap_err()
        .to_string();
    assert!(err.contains("swap"), "{err}");
}
