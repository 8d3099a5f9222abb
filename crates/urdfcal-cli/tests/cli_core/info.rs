//! `urdfcal info` on the embedded Baxter and the test robot, and its errors.

use super::helpers::*;
use predicates::prelude::*;
use predicates::str::contains;

#[test]
fn info_embedded_baxter_text() {
    let a = urdfcal().arg("info").assert().success();
    let out = stdout_of(&a);
    assert!(
        out.contains("chain base -> left_hand_link: 7 movable joints"),
        "{out}"
    );
    assert!(out.contains("\n66 parameters:\n"), "{out}");
    assert!(out.contains("left_s1.compliance"), "{out}");
    assert!(out.contains("payload.mass"), "{out}");
    // The link tree shows both arms and the joint leading to each link.
    assert!(out.contains("\nlink tree:\nbase\n"), "{out}");
    assert!(
        out.contains("left_hand_link (fixed left_hand_joint)"),
        "{out}"
    );
    assert!(out.contains("right_wrist (revolute right_w2)"), "{out}");
    // The chain's links.
    assert!(out.contains(
        "links: base -> torso -> left_arm_mount -> left_upper_shoulder -> left_lower_shoulder \
         -> left_upper_elbow -> left_lower_elbow -> left_upper_forearm -> left_lower_forearm \
         -> left_wrist -> left_hand_link\n"
    ));
    // Joint table: one row per joint, with the URDF's origin, axis and limits.
    let urdf = text(&baxter_urdf());
    for name in BAXTER_LEFT {
        let row = out
            .lines()
            .find(|l| l.starts_with(&format!("{name} ")))
            .unwrap_or_else(|| panic!("no row for {name} in\n{out}"));
        let (xyz, rpy) = urdf_origin(&urdf, name);
        let v3 = |v: [f64; 3]| format!("{:.6} {:.6} {:.6}", v[0], v[1], v[2]);
        assert!(row.contains(" revolute "), "{row}");
        assert!(row.contains(&v3(xyz)), "{row}: xyz {xyz:?}");
        assert!(row.contains(&v3(rpy)), "{row}: rpy {rpy:?}");
        assert!(row.contains("0.0000 0.0000 1.0000"), "{row}");
    }
    assert!(out.contains("[-1.7017, 1.7017]"), "left_s0 limits\n{out}");
    assert!(out.contains("[-0.0500, 2.6180]"), "left_e1 limits\n{out}");
    // Parameter table: 66 numbered rows, in mm and deg (the compliances in SI).
    assert!(
        out.contains(" 0  left_s0.origin.x    positions     55.695 mm"),
        "{out}"
    );
    assert!(out.contains("57  tool.z"), "{out}");
    assert!(
        out.contains("59  left_s1.compliance  compliance    0 rad/(N m)"),
        "{out}"
    );
}

#[test]
fn info_embedded_baxter_json() {
    let a = urdfcal().args(["info", "--json"]).assert().success();
    let v = json_of(&a);
    assert_eq!(v["robot"], "baxter");
    assert_eq!(v["base"], "base");
    assert_eq!(v["tip"], "left_hand_link");
    let links: Vec<&str> = v["links"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l.as_str().unwrap())
        .collect();
    assert_eq!(links.len(), 11);
    assert_eq!(links[0], "base");
    assert_eq!(links[10], "left_hand_link");
    assert_eq!(
        v["fixed_joints"],
        serde_json::json!(["torso_t0", "left_torso_arm_mount", "left_hand_joint"])
    );

    let urdf = text(&baxter_urdf());
    let joints = v["joints"].as_array().unwrap();
    let names: Vec<&str> = joints.iter().map(|j| j["name"].as_str().unwrap()).collect();
    assert_eq!(names, BAXTER_LEFT);
    for j in joints {
        let name = j["name"].as_str().unwrap();
        assert_eq!(j["type"], "revolute", "{name}");
        let (xyz, rpy) = urdf_origin(&urdf, name);
        assert_eq!(f64s(&j["xyz"]), xyz, "{name} xyz");
        assert_eq!(f64s(&j["rpy"]), rpy, "{name} rpy");
        assert_eq!(f64s(&j["axis"]), [0.0, 0.0, 1.0], "{name} axis");
        assert!(j["lower"].as_f64().unwrap() < j["upper"].as_f64().unwrap());
    }
    assert_eq!(joints[0]["lower"].as_f64(), Some(-1.70167993878));
    assert_eq!(joints[0]["parent"], "left_arm_mount");
    assert_eq!(joints[0]["child"], "left_upper_shoulder");

    // 7 per joint (origin xyz, dphi xyz, offset) + base (6) + tool (3), then one
    // compliance per joint and the payload mass.
    let params = v["parameters"].as_array().unwrap();
    assert_eq!(params.len(), 66);
    assert_eq!(params[58]["name"], "left_s0.compliance");
    assert_eq!(params[58]["group"], "compliance");
    assert_eq!(params[65]["name"], "payload.mass");
    let pnames: Vec<&str> = params.iter().map(|p| p["name"].as_str().unwrap()).collect();
    let mut unique = pnames.clone();
    unique.sort_unstable();
    unique.dedup();
    assert_eq!(unique.len(), 66, "parameter names are unique");
    for (k, name) in BAXTER_LEFT.iter().enumerate() {
        let (xyz, _) = urdf_origin(&urdf, name);
        for (c, axis) in ["x", "y", "z"].iter().enumerate() {
            let p = &params[7 * k + c];
            assert_eq!(p["name"], format!("{name}.origin.{axis}"));
            assert_eq!(p["nominal"].as_f64(), Some(xyz[c]));
        }
        assert_eq!(params[7 * k + 6]["name"], format!("{name}.offset"));
    }
    assert_eq!(params[55]["name"], "tool.x");
    assert!(params[49..].iter().all(|p| p["nominal"] == 0.0));

    // The link tree: every link of the URDF once, each below its parent.
    let tree = v["tree"].as_array().unwrap();
    assert_eq!(tree.len(), urdf.matches("<link ").count());
    assert_eq!(tree[0]["link"], "base");
    assert_eq!(tree[0]["depth"], 0);
    assert!(tree[0]["joint"].is_null());
    for (i, e) in tree.iter().enumerate().skip(1) {
        let parent = e["parent"].as_str().unwrap();
        let depth = e["depth"].as_u64().unwrap();
        let above = tree[..i]
            .iter()
            .rev()
            .find(|p| p["depth"].as_u64().unwrap() < depth)
            .unwrap();
        assert_eq!(above["link"], parent, "{e}");
        assert_eq!(above["depth"].as_u64().unwrap() + 1, depth, "{e}");
    }
    let hand = tree.iter().find(|e| e["link"] == "left_hand_link").unwrap();
    assert_eq!(hand["joint"], "left_hand_joint");
    assert_eq!(hand["type"], "fixed");
}

#[test]
fn info_tool_sets_the_tool_parameters() {
    let a = urdfcal()
        .args(["info", "--json", "--tool", "0.003,0.004,0.162"])
        .assert()
        .success();
    let v = json_of(&a);
    let nominal: Vec<f64> = v["parameters"].as_array().unwrap()[55..58]
        .iter()
        .map(|p| p["nominal"].as_f64().unwrap())
        .collect();
    assert_eq!(nominal, [0.003, 0.004, 0.162]);
}

#[test]
fn info_test_robot() {
    let urdf = data("test_robot.urdf");
    let urdf_s = urdf.to_str().unwrap();
    // Without --tip: several leaves below the root, so the tip must be chosen.
    urdfcal()
        .args(["info", "--urdf", urdf_s])
        .assert()
        .code(2)
        .stderr(
            contains("4 leaf links below 'world'")
                .and(contains("tool_link"))
                .and(contains("hint: choose the chain's tip with --tip")),
        );

    let a = urdfcal()
        .args(["info", "--urdf", urdf_s, "--tip", "tool_link", "--json"])
        .assert()
        .success();
    let v = json_of(&a);
    assert_eq!(v["robot"], "urdfcal_test_robot");
    assert_eq!(v["base"], "world");
    assert_eq!(v["tip"], "tool_link");
    assert_eq!(
        v["fixed_joints"],
        serde_json::json!(["mount", "f2a", "f2b", "f4", "flange_joint", "tool_joint"])
    );
    let joints = v["joints"].as_array().unwrap();
    let kinds: Vec<(&str, &str)> = joints
        .iter()
        .map(|j| (j["name"].as_str().unwrap(), j["type"].as_str().unwrap()))
        .collect();
    assert_eq!(
        kinds,
        [
            ("j1", "revolute"),
            ("j2", "revolute"),
            ("j3", "prismatic"),
            ("j4", "continuous"),
            ("j5", "revolute"),
            ("j6", "revolute"),
        ]
    );
    assert_eq!(v["parameters"].as_array().unwrap().len(), 6 * 8 + 10);
    let src = text(&urdf);
    for j in joints {
        let name = j["name"].as_str().unwrap();
        let (xyz, rpy) = urdf_origin(&src, name);
        assert_eq!(f64s(&j["xyz"]), xyz, "{name}");
        assert_eq!(f64s(&j["rpy"]), rpy, "{name}");
        let axis = f64s(&j["axis"]);
        let norm = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-15, "{name}: axis is normalised");
    }
    // j1's file axis 0.267 -0.534 0.802, normalised.
    let n = (0.267f64.powi(2) + 0.534f64.powi(2) + 0.802f64.powi(2)).sqrt();
    let a1 = f64s(&joints[0]["axis"]);
    assert!(max_abs_diff(&a1, &[0.267 / n, -0.534 / n, 0.802 / n]) < 1e-15);
    assert_eq!(
        f64s(&joints[5]["axis"]),
        [1.0, 0.0, 0.0],
        "j6: default axis"
    );
    assert_eq!(f64s(&joints[1]["xyz"]), [0.0; 3], "j2 has no <origin>");
    // Prismatic limits in metres; a continuous joint has no bounds even with <limit>.
    assert_eq!(joints[2]["lower"].as_f64(), Some(-0.1));
    assert_eq!(joints[2]["upper"].as_f64(), Some(0.25));
    assert!(joints[3]["lower"].is_null(), "{}", joints[3]);
    assert!(joints[3]["upper"].is_null(), "{}", joints[3]);

    let a = urdfcal()
        .args(["info", "--urdf", urdf_s, "--tip", "tool_link"])
        .assert()
        .success();
    let out = stdout_of(&a);
    assert!(out.contains("chain world -> tool_link: 6 movable joints, 6 fixed joints"));
    assert!(out.contains("\n58 parameters:\n"));
    let j4 = out.lines().find(|l| l.starts_with("j4 ")).unwrap();
    assert!(
        j4.contains("continuous") && j4.trim_end().ends_with("none"),
        "{j4}"
    );
    let j3 = out.lines().find(|l| l.starts_with("j3 ")).unwrap();
    assert!(
        j3.contains("prismatic") && j3.contains("[-0.1000, 0.2500]"),
        "{j3}"
    );
    // Side branches are in the tree but not in the chain.
    assert!(out.contains("side_link1 (revolute side_j)"));
    assert!(out.contains("camera_link (fixed camera_joint)"));

    // A sub-chain with an explicit base.
    let a = urdfcal()
        .args([
            "info", "--urdf", urdf_s, "--base", "link3", "--tip", "link6",
        ])
        .args(["--json"])
        .assert()
        .success();
    let v = json_of(&a);
    let names: Vec<&str> = v["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["j4", "j5", "j6"]);
    assert_eq!(v["fixed_joints"], serde_json::json!(["f4"]));
}

#[test]
fn info_unknown_links() {
    // Misspelt tip: the message names it and suggests; the hint lists what is reachable.
    let a = urdfcal()
        .args(["info", "--tip", "left_hand"])
        .assert()
        .code(2);
    let err = stderr_of(&a);
    assert!(
        err.contains("no link named 'left_hand' (the chain's tip)"),
        "{err}"
    );
    assert!(err.contains("did you mean"), "{err}");
    let hint = err
        .lines()
        .find(|l| l.starts_with("hint: "))
        .expect("hint line");
    assert!(hint.contains("links reachable from 'base'"), "{hint}");
    assert!(hint.contains("'torso'") && hint.contains("'right_upper_shoulder'"));
    assert!(hint.contains("more"), "long lists are cut: {hint}");

    // Nothing similar: still named, and the reachable links are listed.
    let a = urdfcal()
        .args(["info", "--base", "left_wrist", "--tip", "nowhere"])
        .assert()
        .code(2);
    let err = stderr_of(&a);
    assert!(err.contains("'nowhere'"), "{err}");
    assert!(
        err.contains(
            "hint: choose --tip among the links reachable from 'left_wrist': 'left_hand_link', "
        ),
        "{err}"
    );
    assert!(err.contains("'left_gripper'"), "{err}");

    // Unknown base: the hint names the root link.
    let a = urdfcal().args(["info", "--base", "bse"]).assert().code(2);
    let err = stderr_of(&a);
    assert!(
        err.contains("no link named 'bse' (the chain's base)"),
        "{err}"
    );
    assert!(err.contains("hint:") && err.contains("'base'"), "{err}");

    // The same on a file: the file is named.
    let urdf = data("test_robot.urdf");
    urdfcal()
        .args(["info", "--urdf", urdf.to_str().unwrap(), "--tip", "tool"])
        .assert()
        .code(2)
        .stderr(
            contains("test_robot.urdf: no link named 'tool'")
                .and(contains("'tool_link'"))
                .and(contains(
                    "hint: choose --tip among the links reachable from 'world'",
                )),
        );
}

#[test]
fn info_no_path() {
    // Tip above the base.
    let a = urdfcal()
        .args(["info", "--base", "left_hand_link", "--tip", "base"])
        .assert()
        .code(2);
    let err = stderr_of(&a);
    assert!(
        err.contains("no chain from base 'left_hand_link' to tip 'base'"),
        "{err}"
    );
    assert!(err.contains("hint: swap --base and --tip"), "{err}");

    // Tip on another branch: the links reachable from the base are listed.
    let a = urdfcal()
        .args([
            "info",
            "--base",
            "left_arm_mount",
            "--tip",
            "right_hand_link",
        ])
        .assert()
        .code(2);
    let err = stderr_of(&a);
    assert!(err.contains("another branch"), "{err}");
    assert!(
        err.contains("links reachable from 'left_arm_mount': 'left_upper_shoulder'"),
        "{err}"
    );
    assert!(err.contains("'left_hand_link'"), "{err}");
    assert!(
        !err.contains("'right_upper_shoulder'"),
        "only links below the base: {err}"
    );
    assert!(err.contains("hint: choose --tip"), "{err}");

    // A leaf as base: nothing is reachable.
    let urdf = data("test_robot.urdf");
    urdfcal()
        .args(["info", "--urdf", urdf.to_str().unwrap()])
        .args(["--base", "camera_link", "--tip", "tool_link"])
        .assert()
        .code(2)
        .stderr(contains("no link hangs below 'camera_link'").and(contains("hint:")));
}

#[test]
fn info_bad_files() {
    let dir = tempfile::tempdir().unwrap();
    // XML syntax error: unclosed <link>, detected at `</robot>` (line 4, column 1).
    let bad = dir.path().join("bad.urdf");
    std::fs::write(
        &bad,
        "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"b\">\n</robot>\n",
    )
    .unwrap();
    let a = urdfcal()
        .args(["info", "--urdf", bad.to_str().unwrap()])
        .assert()
        .code(2);
    let err = stderr_of(&a);
    assert!(err.contains(&format!("{}:4:1:", bad.display())), "{err}");
    assert!(a.get_output().stdout.is_empty());

    // A joint naming a link that does not exist: its position is named.
    let bad2 = dir.path().join("bad2.urdf");
    std::fs::write(
        &bad2,
        "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n  \
         <joint name=\"j\" type=\"revolute\">\n    <parent link=\"a\"/>\n    \
         <child link=\"c\"/>\n  </joint>\n</robot>\n",
    )
    .unwrap();
    let a = urdfcal()
        .args(["info", "--urdf", bad2.to_str().unwrap()])
        .assert()
        .code(2);
    let err = stderr_of(&a);
    assert!(err.contains(&format!("{}:", bad2.display())), "{err}");
    assert!(err.contains("'c'"), "{err}");

    // Missing file.
    let missing = dir.path().join("missing.urdf");
    urdfcal()
        .args(["info", "--urdf", missing.to_str().unwrap()])
        .assert()
        .code(2)
        .stderr(contains(missing.to_str().unwrap()).and(contains("error:")));
}
