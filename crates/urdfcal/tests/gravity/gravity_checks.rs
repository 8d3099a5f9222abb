use crate::common::*;
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use serde_json::Value;
use std::collections::HashMap;
use urdfcal::model::gravity::{gravity_torques, MassModel, Payload};
use urdfcal::model::Chain;
use urdfcal::urdf::Urdf;

fn data_path(file: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(file)
}

fn gravity_robot() -> Urdf {
    Urdf::from_file(&data_path("gravity_robot.urdf")).expect("gravity robot parses")
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn v3(v: &[f64]) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

#[test]
fn torques_match_pinocchio() {
    let text = std::fs::read_to_string(data_path("golden_gravity.json")).unwrap();
    let doc: Value = serde_json::from_str(&text).unwrap();
    let mut worst = 0.0f64;
    let mut count = 0;
    for c in doc["cases"].as_array().unwrap() {
        let urdf = match c["urdf"].as_str().unwrap() {
            "crates/urdfcal/robots/baxter.urdf" => Urdf::baxter(),
            "crates/urdfcal/tests/data/gravity_robot.urdf" => gravity_robot(),
            other => panic!("unknown URDF {other}"),
        };
        let chain = Chain::new(
            &urdf,
            c["base"].as_str().unwrap(),
            c["tip"].as_str().unwrap(),
        )
        .unwrap();
        let names: Vec<&str> = c["joints"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s.as_str().unwrap())
            .collect();
        assert_eq!(chain.joint_names(), names);
        let gravity = v3(&floats(&c["gravity"]));
        let payload = (!c["payload"].is_null()).then(|| Payload {
            mass: c["payload"]["mass"].as_f64().unwrap(),
            point: Some(v3(&floats(&c["payload"]["point"]))),
        });
        let model = MassModel::new(&urdf, &chain).unwrap();
        // A tool point that must not matter when the payload has its own point.
        let params = chain.nominal_params(Vector3::new(0.3, -0.2, 0.1));
        let mut g = model
            .at(&chain, params.as_slice(), gravity, payload)
            .unwrap();
        let mut tau = vec![0.0; chain.dof()];
        for s in c["samples"].as_array().unwrap() {
            let q = floats(&s["q"]);
            g.torques(&q, &mut tau);
            for (a, b) in tau.iter().zip(floats(&s["tau"])) {
                worst = worst.max((a - b).abs());
                count += 1;
            }
        }
    }
    eprintln!("gravity vs Pinocchio: {count} torques, max |diff| = {worst:.3e} N·m");
    assert!(count > 700, "{count}");
    assert!(worst < 1e-9, "max |urdfcal - Pinocchio| = {worst:e}");
}

/// Potential energy `−Σ m gᵀ p` of every link below `base` with an `<inertial>` (plus
/// the payload), from a naive forward kinematics of the whole subtree: the chain's links
/// by `naive_link_frames`, every other link by composing URDF origins (joints off the
/// chain at 0) from its parent's frame.
fn potential(
    urdf: &Urdf,
    base: &str,
    tip: &str,
    q: &[f64],
    params: &[f64],
    gravity: Vector3<f64>,
    payload: Option<(f64, Vector3<f64>)>,
) -> f64 {
    let mut frames: HashMap<String, Isometry3<f64>> = naive_link_frames(urdf, base, tip, q, params)
        .into_iter()
        .collect();
    let mut grew = true;
    while grew {
        grew = false;
        for j in &urdf.joints {
            if !frames.contains_key(&j.child) {
                if let Some(p) = frames.get(&j.parent).copied() {
                    frames.insert(j.child.clone(), p * j.origin.isometry());
                    grew = true;
                }
            }
        }
    }
    let layout = Chain::new(urdf, base, tip).unwrap().layout();
    let br = Vector3::new(
        params[layout.base_rot()],
        params[layout.base_rot() + 1],
        params[layout.base_rot() + 2],
    );
    let g_world = UnitQuaternion::from_scaled_axis(br) * gravity;
    let mut v = 0.0;
    for l in &urdf.links {
        if let (Some(i), Some(f)) = (&l.inertial, frames.get(&l.name)) {
            let p = f * Point3::from(i.origin.xyz);
            v -= i.mass * g_world.dot(&p.coords);
        }
    }
    if let Some((m, point)) = payload {
        let p = frames[tip] * Point3::from(point);
        v -= m * g_world.dot(&p.coords);
    }
    v
}

fn fd_case(urdf: &Urdf, base: &str, tip: &str, seed: u64, perturb: bool) -> f64 {
    let chain = Chain::new(urdf, base, tip).unwrap();
    let model = MassModel::new(urdf, &chain).unwrap();
    let mut r = rng(seed);
    let mut worst = 0.0f64;
    for trial in 0..6 {
        let params: Vec<f64> = if perturb && trial > 0 {
            random_params(&mut r, &chain, 0.02, 0.05)
        } else {
            chain
                .nominal_params(Vector3::new(0.01, -0.02, 0.1))
                .as_slice()
                .to_vec()
        };
        let gravity = if trial % 2 == 0 {
            Vector3::new(0.0, 0.0, -9.81)
        } else {
            Vector3::new(1.1, -2.3, -9.2)
        };
        let payload = match trial % 3 {
            0 => None,
            1 => Some(Payload {
                mass: 1.7,
                point: None,
            }),
            _ => Some(Payload {
                mass: 0.6,
                point: Some(Vector3::new(-0.04, 0.02, 0.2)),
            }),
        };
        let t = chain.layout().tool();
        let tool = Vector3::new(params[t], params[t + 1], params[t + 2]);
        let pl = payload.map(|p| (p.mass, p.point.unwrap_or(tool)));
        let q = random_q(&mut r, chain.dof(), 1.5);
        let mut tau = vec![0.0; chain.dof()];
        model
            .at(&chain, &params, gravity, payload)
            .unwrap()
            .torques(&q, &mut tau);
        let scale = tau.iter().fold(1.0f64, |a, t| a.max(t.abs()));
        let h = 1e-4;
        for i in 0..chain.dof() {
            let at = |d: f64| {
                let mut qq = q.clone();
                qq[i] += d;
                potential(urdf, base, tip, &qq, &params, gravity, pl)
            };
            let fd = (-at(2.0 * h) + 8.0 * at(h) - 8.0 * at(-h) + at(-2.0 * h)) / (12.0 * h);
            let rel = (tau[i] - fd).abs() / scale;
            worst = worst.max(rel);
            assert!(
                rel < 1e-7,
                "{base} -> {tip}, trial {trial}, joint {}: τ = {}, FD = {fd}",
                chain.joint_names()[i],
                tau[i]
            );
        }
        // Not a zero test: something hangs on the chain.
        assert!(scale > 1.0 + 1e-3 || tau.iter().any(|t| t.abs() > 1e-3));
    }
    worst
}

#[test]
fn torques_match_finite_differences_of_the_potential() {
    let mut worst = 0.0f64;
    for (urdf, base, tip) in [
        (Urdf::baxter(), "base", "left_hand_link"),
        (Urdf::baxter(), "base", "left_wrist"),
        (Urdf::baxter(), "base", "right_gripper"),
        (Urdf::baxter(), "torso", "left_lower_elbow"),
        (gravity_robot(), "world", "tool_link"),
        (gravity_robot(), "base_link", "link4a"),
        (gravity_robot(), "link2", "link6"),
        (test_robot(), "world", "tool_link"),
    ] {
        for perturb in [false, true] {
            worst = worst.max(fd_case(&urdf, base, tip, 41, perturb));
        }
    }
    eprintln!("gravity vs FD of V: max |τ − FD| / max(1, max|τ|) = {worst:.3e}");
}

#[test]
fn planar_two_link_arm_closed_form() {
    // Joints about z, link lengths 0.7 and 0.4 m, point masses 3 kg and 2 kg at the
    // link ends; gravity −y: τ1 = g((m1 + m2) l1 cos q1 + m2 l2 cos(q1 + q2)),
    // τ2 = g m2 l2 cos(q1 + q2).
    let urdf = Urdf::parse(
        r#"<robot name="planar">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.7 0 0"/><mass value="3"/>
    <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.4 0 0"/><mass value="2"/>
    <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.7 0 0"/><axis xyz="0 0 1"/></joint>
</robot>"#,
        "planar.urdf",
    )
    .unwrap();
    let chain = Chain::new(&urdf, "base", "l2").unwrap();
    let params = chain.nominal_params(Vector3::zeros());
    let (g, m1, m2, l1, l2) = (9.81, 3.0, 2.0, 0.7, 0.4);
    let mut worst = 0.0f64;
    for (q1, q2) in [
        (0.0, 0.0),
        (0.3, -1.1),
        (-2.0, 0.5),
        (std::f64::consts::FRAC_PI_2, 0.0),
    ] {
        let tau = gravity_torques(
            &urdf,
            &chain,
            params.as_slice(),
            &[q1, q2],
            Vector3::new(0.0, -g, 0.0),
            None,
        )
        .unwrap();
        let t2 = g * m2 * l2 * f64::cos(q1 + q2);
        let t1 = g * (m1 + m2) * l1 * f64::cos(q1) + t2;
        worst = worst.max((tau[0] - t1).abs()).max((tau[1] - t2).abs());
    }
    // A payload of 1 kg at the tool point (0.1, 0, 0) of l2 adds g·1·(l1 cos q1 +
    // 0.5 cos(q1+q2)) and g·1·0.5 cos(q1+q2).
    let params = chain.nominal_params(Vector3::new(0.5, 0.0, 0.0));
    let (q1, q2) = (0.4, 0.9);
    let tau = gravity_torques(
        &urdf,
        &chain,
        params.as_slice(),
        &[q1, q2],
        Vector3::new(0.0, -g, 0.0),
        Some(Payload {
            mass: 1.0,
            point: None,
        }),
    )
    .unwrap();
    let t2 = g * m2 * l2 * f64::cos(q1 + q2) + g * 0.5 * f64::cos(q1 + q2);
    let t1 = g * (m1 + m2) * l1 * f64::cos(q1)
        + g * m2 * l2 * f64::cos(q1 + q2)
        + g * (l1 * f64::cos(q1) + 0.5 * f64::cos(q1 + q2));
    worst = worst.max((tau[0] - t1).abs()).max((tau[1] - t2).abs());
    eprintln!("planar arm vs closed form: max |diff| = {worst:.3e} N·m");
    assert!(worst < 1e-12, "{worst:e}");
}

#[test]
fn carried_links_held_joints_and_massless_links() {
    let urdf = gravity_robot();
    let chain = Chain::new(&urdf, "world", "tool_link").unwrap();
    let model = MassModel::new(&urdf, &chain).unwrap();
    let sources: Vec<&str> = model.masses().iter().map(|m| m.source.as_str()).collect();
    // base_link hangs before j1 and camera_link off world: not carried.
    assert!(!sources.contains(&"base_link") && !sources.contains(&"camera_link"));
    for l in [
        "link1",
        "link2b",
        "side_link2",
        "sensor_link",
        "flange",
        "gripper",
        "finger",
    ] {
        assert!(sources.contains(&l), "{l} in {sources:?}");
    }
    let held: Vec<&str> = model
        .held_joints()
        .iter()
        .map(|(n, _)| n.as_str())
        .collect();
    assert_eq!(held, ["side_j", "finger_joint"]);
    for l in ["link2", "link2a", "side_link1", "link4", "link6"] {
        assert!(model.massless_links().contains(&l.to_string()), "{l}");
    }
    // Bad payloads and gravity are refused.
    let p = chain.nominal_params(Vector3::zeros());
    for mass in [-1.0, f64::NAN, f64::INFINITY] {
        let e = model
            .at(
                &chain,
                p.as_slice(),
                Vector3::z(),
                Some(Payload { mass, point: None }),
            )
            .unwrap_err();
        assert!(e.to_string().starts_with("payload: mass"), "{e}");
    }
    let e = model
        .at(&chain, p.as_slice(), Vector3::new(0.0, f64::NAN, 0.0), None)
        .unwrap_err();
    assert!(e.to_string().starts_with("gravity:"), "{e}");
    assert!(model.at(&chain, &[0.0; 3], Vector3::z(), None).is_err());
}

#[test]
fn a_vertical_first_axis_carries_no_gravity_torque_and_the_sign_is_pinocchios() {
    // Baxter's left_s0 is vertical: zero torque at any pose. At q = 0 the left arm
    // stretches out horizontally; left_s1 (axis +y in its frame, pitching the arm)
    // must push the arm up against gravity.
    let urdf = Urdf::baxter();
    let chain = Chain::baxter_left_arm();
    let params = chain.nominal_params(Vector3::zeros());
    let mut r = rng(7);
    for _ in 0..5 {
        let q = random_q(&mut r, 7, 1.5);
        let tau = gravity_torques(
            &urdf,
            &chain,
            params.as_slice(),
            &q,
            Vector3::new(0.0, 0.0, -9.81),
            None,
        )
        .unwrap();
        assert!(tau[0].abs() < 1e-12, "{}", tau[0]);
    }
    let tau0 = gravity_torques(
        &urdf,
        &chain,
        params.as_slice(),
        &[0.0; 7],
        Vector3::new(0.0, 0.0, -9.81),
        None,
    )
    .unwrap();
    assert!(tau0[1] < -10.0, "{tau0:?}");
    // Reversed gravity reverses every torque.
    let up = gravity_torques(
        &urdf,
        &chain,
        params.as_slice(),
        &[0.0; 7],
        Vector3::new(0.0, 0.0, 9.81),
        None,
    )
    .unwrap();
    for (a, b) in tau0.iter().zip(&up) {
        assert!((a + b).abs() < 1e-12);
    }
}
