//! URDF reader errors: each names the file, line and column, the element, and what is
//! wrong. Positions are checked against an independent line:column count of the text.

use urdfcal::urdf::{Urdf, UrdfError};

const FILE: &str = "bad.urdf";

fn error(text: &str) -> UrdfError {
    match Urdf::parse(text, FILE) {
        Ok(_) => panic!("parsed without error:\n{text}"),
        Err(e) => e,
    }
}

/// `line:col` of the first occurrence of `needle` in `text` (plus `offset` bytes).
fn pos(text: &str, needle: &str, offset: usize) -> String {
    let byte = text
        .find(needle)
        .unwrap_or_else(|| panic!("'{needle}' not in text"))
        + offset;
    let before = &text[..byte];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let col = text[line_start..byte].chars().count() + 1;
    format!("{line}:{col}")
}

/// The error's message is `bad.urdf:<pos of needle>: <element>: ...<problem>...`.
#[track_caller]
fn assert_error(text: &str, needle: &str, element: &str, problem: &str) {
    assert_error_at(text, needle, 0, element, problem);
}

#[track_caller]
fn assert_error_at(text: &str, needle: &str, offset: usize, element: &str, problem: &str) {
    let message = error(text).to_string();
    let prefix = format!("{FILE}:{}: {element}: ", pos(text, needle, offset));
    assert!(
        message.starts_with(&prefix),
        "expected prefix '{prefix}' in\n{message}"
    );
    assert!(
        message.contains(problem),
        "expected '{problem}' in\n{message}"
    );
}

/// A robot with links `a`, `b`, `c` and `body` after them.
fn robot(body: &str) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"a\"/>\n  \
         <link name=\"b\"/>\n  <link name=\"c\"/>\n{body}\n</robot>\n"
    )
}

/// A robot whose joint `j` (`type`, a → b) contains `extra`.
fn joint(kind: &str, extra: &str) -> String {
    robot(&format!(
        "  <joint name=\"j\" type=\"{kind}\">\n    <parent link=\"a\"/>\n    \
         <child link=\"b\"/>\n    {extra}\n  </joint>"
    ))
}

#[test]
fn full_message_for_comma_separated_numbers() {
    let text = joint("revolute", "<origin xyz=\"0.1,0.2,0.3\"/>");
    // Hand-counted: line 9 is `    <origin xyz="0.1,0.2,0.3"/>`, the value starts at 18.
    assert_eq!(
        error(&text).to_string(),
        "bad.urdf:9:18: joint 'j': <origin> xyz: expected 3 numbers separated by spaces, \
         got '0.1,0.2,0.3'"
    );
    match error(&text) {
        UrdfError::Invalid {
            file,
            line,
            col,
            element,
            ..
        } => assert_eq!(
            (file.as_str(), line, col, element.as_str()),
            (FILE, 9, 18, "joint 'j'")
        ),
        other => panic!("{other:?}"),
    }
}

#[test]
fn malformed_xml_is_mapped_to_its_position() {
    // Mismatched closing tag: roxmltree reports the position of `</robot>`'s name.
    let text = "<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n";
    match error(text) {
        UrdfError::Xml {
            file,
            line,
            col,
            message,
        } => {
            assert_eq!((file.as_str(), line), (FILE, 3));
            assert!(col >= 1);
            assert!(
                message.contains("malformed XML") && message.contains("link"),
                "{message}"
            );
            assert!(
                !message.contains(" at "),
                "position left in message: {message}"
            );
        }
        other => panic!("{other:?}"),
    }
    // Unquoted attribute value.
    let e = error("<robot name=\"r\">\n  <link name=a/>\n</robot>").to_string();
    assert!(e.starts_with("bad.urdf:2:14: malformed XML"), "{e}");
    // Truncated file: the position is the end of the text.
    let e = error("<robot name=\"r\">\n  <link name=\"a\"/>\n").to_string();
    assert!(e.starts_with("bad.urdf:3:1: malformed XML"), "{e}");
    assert!(error("")
        .to_string()
        .starts_with("bad.urdf:1:1: malformed XML"));
}

#[test]
fn root_must_be_robot_with_a_name_and_links() {
    let text = "<?xml version=\"1.0\"?>\n<sdf version=\"1.6\"/>\n";
    assert_error(
        text,
        "<sdf",
        "<sdf>",
        "the root element must be <robot>, found <sdf>",
    );
    let text = "\n<robot>\n  <link name=\"a\"/>\n</robot>\n";
    assert_error(text, "<robot", "robot", "<robot> has no 'name' attribute");
    let text = "<robot name=\"r\">\n  <!-- nothing -->\n</robot>\n";
    assert_error(text, "<robot", "robot 'r'", "the robot has no <link>");
}

#[test]
fn unknown_joint_type() {
    let text = robot(
        "  <joint name=\"j\" type=\"rotational\">\n    <parent link=\"a\"/>\n    \
         <child link=\"b\"/>\n  </joint>",
    );
    assert_error(
        &text,
        "rotational",
        "joint 'j'",
        "unknown joint type 'rotational' (expected revolute, continuous",
    );
}

#[test]
fn missing_required_attributes_and_elements() {
    let text =
        robot("  <joint type=\"fixed\">\n    <parent link=\"a\"/><child link=\"b\"/>\n  </joint>");
    assert_error(&text, "<joint", "joint", "<joint> has no 'name' attribute");
    let text =
        robot("  <joint name=\"j\">\n    <parent link=\"a\"/><child link=\"b\"/>\n  </joint>");
    assert_error(
        &text,
        "<joint",
        "joint 'j'",
        "<joint> has no 'type' attribute",
    );
    let text = robot("  <joint name=\"j\" type=\"fixed\">\n    <child link=\"b\"/>\n  </joint>");
    assert_error(
        &text,
        "<joint",
        "joint 'j'",
        "<joint> has no <parent> element",
    );
    let text = robot("  <joint name=\"j\" type=\"fixed\">\n    <parent link=\"a\"/>\n  </joint>");
    assert_error(
        &text,
        "<joint",
        "joint 'j'",
        "<joint> has no <child> element",
    );
    let text =
        robot("  <joint name=\"j\" type=\"fixed\">\n    <parent/><child link=\"b\"/>\n  </joint>");
    assert_error(
        &text,
        "<parent",
        "joint 'j'",
        "<parent> has no 'link' attribute",
    );
    let text = robot("  <joint name=\"j\" type=\"fixed\">\n    <parent link=\"a\"/><child link=\"\"/>\n  </joint>");
    assert_error_at(
        &text,
        "\"\"/>",
        1,
        "joint 'j'",
        "<child> has an empty 'link' attribute",
    );
    let text = robot("  <link>\n  </link>");
    assert_error(&text, "<link>", "link", "<link> has no 'name' attribute");
    let text = joint("revolute", "<mimic multiplier=\"2\"/>");
    assert_error(
        &text,
        "<mimic",
        "joint 'j'",
        "<mimic> has no 'joint' attribute",
    );
}

#[test]
fn non_numeric_values_point_at_the_bad_number() {
    let text = joint("revolute", "<origin xyz=\"0 abc 1\"/>");
    assert_error(
        &text,
        "abc",
        "joint 'j'",
        "<origin> xyz: 'abc' is not a number",
    );
    let text = joint("revolute", "<origin rpy=\"0 0 ${pi/2}\"/>");
    assert_error(&text, "${pi", "joint 'j'", "unexpanded xacro expression");
    let text = joint("revolute", "<limit lower=\"-1,5\" upper=\"1\"/>");
    assert_error(
        &text,
        "-1,5",
        "joint 'j'",
        "<limit> lower: '-1,5' is not a number (use '.'",
    );
    let text = joint("revolute", "<mimic joint=\"j\" multiplier=\"two\"/>");
    assert_error(
        &text,
        "two",
        "joint 'j'",
        "<mimic> multiplier: 'two' is not a number",
    );
}

#[test]
fn wrong_count_of_numbers() {
    let text = joint("revolute", "<origin xyz=\"0 1\"/>");
    assert_error_at(
        &text,
        "0 1\"",
        0,
        "joint 'j'",
        "<origin> xyz: expected 3 numbers separated by spaces, got 2: '0 1'",
    );
    let text = joint("revolute", "<origin rpy=\"0 1 2 3\"/>");
    assert_error(&text, "0 1 2 3", "joint 'j'", "got 4");
    let text = joint("revolute", "<origin xyz=\"\"/>");
    assert_error_at(&text, "xyz=\"\"", 5, "joint 'j'", "got an empty value");
    let text = joint("revolute", "<limit lower=\"-1 1\"/>");
    assert_error(
        &text,
        "-1 1",
        "joint 'j'",
        "<limit> lower: expected one number, got 2",
    );
    let text = joint("revolute", "<axis xyz=\"0 1\"/>");
    assert_error(&text, "0 1", "joint 'j'", "<axis> xyz: expected 3 numbers");
}

#[test]
fn nan_and_infinity_are_refused() {
    let text = joint("revolute", "<origin xyz=\"0 NaN 1\"/>");
    assert_error(&text, "NaN", "joint 'j'", "'NaN' is not a finite number");
    let text = joint("revolute", "<limit lower=\"-inf\" upper=\"1\"/>");
    assert_error(&text, "-inf", "joint 'j'", "'-inf' is not a finite number");
    let text = robot(
        "  <link name=\"m\">\n    <inertial><mass value=\"infinity\"/></inertial>\n  </link>",
    );
    assert_error(
        &text,
        "infinity",
        "link 'm'",
        "<mass> value: 'infinity' is not a finite number",
    );
}

#[test]
fn duplicate_names() {
    let text = robot("  <link name=\"b\"/>");
    assert_error_at(
        &text,
        "\"b\"/>\n</robot>",
        1,
        "link 'b'",
        "duplicate link name 'b' (first defined at 4:3)",
    );
    let text = robot(
        "  <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n  \
         <joint name=\"j\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint>",
    );
    assert_error_at(
        &text,
        "j\" type=\"fixed\"><parent link=\"b",
        0,
        "joint 'j'",
        "duplicate joint name 'j' (first defined at 6:3)",
    );
}

#[test]
fn joints_must_refer_to_existing_links() {
    let text = robot("  <joint name=\"j\" type=\"fixed\">\n    <parent link=\"base\"/><child link=\"b\"/>\n  </joint>");
    assert_error(
        &text,
        "base",
        "joint 'j'",
        "<parent> link 'base' does not exist",
    );
    let text = robot("  <joint name=\"j\" type=\"fixed\">\n    <parent link=\"a\"/><child link=\"tool\"/>\n  </joint>");
    assert_error(
        &text,
        "tool",
        "joint 'j'",
        "<child> link 'tool' does not exist",
    );
    let text = joint("revolute", "<mimic joint=\"nobody\"/>");
    assert_error(
        &text,
        "nobody",
        "joint 'j'",
        "<mimic> joint 'nobody' does not exist",
    );
    let text = joint("revolute", "<mimic joint=\"j\"/>");
    assert_error_at(
        &text,
        "\"j\"/>",
        1,
        "joint 'j'",
        "a joint cannot mimic itself",
    );
}

#[test]
fn a_link_with_two_parents() {
    let text = robot(
        "  <joint name=\"j1\" type=\"fixed\"><parent link=\"a\"/><child link=\"c\"/></joint>\n  \
         <joint name=\"j2\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint>",
    );
    assert_error_at(
        &text,
        "c\"/></joint>\n</robot>",
        0,
        "joint 'j2'",
        "<child> link 'c' is already the child of joint 'j1' (at 6:3); a link can have only one parent joint",
    );
}

#[test]
fn cycles_in_the_joint_graph() {
    // a -> b -> c -> a, plus a root elsewhere so that not every link is in the cycle.
    let text = robot(
        "  <link name=\"root\"/>\n  \
         <joint name=\"jb\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint>\n  \
         <joint name=\"ja\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n  \
         <joint name=\"jc\" type=\"fixed\"><parent link=\"c\"/><child link=\"a\"/></joint>",
    );
    // Reported at the first of the cycle's joints in the file.
    assert_error(
        &text,
        "<joint name=\"jb\"",
        "joint 'jb'",
        "the joints form a cycle: b -[jb]-> c -[jc]-> a -[ja]-> b",
    );
    let text =
        robot("  <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"a\"/></joint>");
    assert_error_at(
        &text,
        "a\"/></joint>",
        0,
        "joint 'j'",
        "link 'a' is both parent and child",
    );
}

#[test]
fn duplicate_child_elements() {
    let text = joint(
        "revolute",
        "<origin xyz=\"0 0 1\"/>\n    <origin rpy=\"0 0 1\"/>",
    );
    assert_error(
        &text,
        "<origin rpy",
        "joint 'j'",
        "more than one <origin> (the first is at 9:5)",
    );
    let text = joint("revolute", "<axis xyz=\"0 0 1\"/><axis xyz=\"0 1 0\"/>");
    assert_error(
        &text,
        "<axis xyz=\"0 1 0",
        "joint 'j'",
        "more than one <axis>",
    );
    let text = joint("revolute", "<limit/><limit/>");
    assert_error_at(
        &text,
        "<limit/><limit/>",
        8,
        "joint 'j'",
        "more than one <limit>",
    );
    let text = robot("  <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><parent link=\"c\"/><child link=\"b\"/></joint>");
    assert_error(
        &text,
        "<parent link=\"c\"",
        "joint 'j'",
        "more than one <parent>",
    );
    let text = robot("  <link name=\"m\"><inertial/><inertial/></link>");
    assert_error_at(
        &text,
        "<inertial/><inertial/>",
        11,
        "link 'm'",
        "more than one <inertial>",
    );
}

#[test]
fn zero_axis() {
    let text = joint("revolute", "<axis xyz=\"0 0 0\"/>");
    assert_error(
        &text,
        "0 0 0\"",
        "joint 'j'",
        "<axis> xyz: '0 0 0' has zero length (below 1e-6)",
    );
    let text = joint("prismatic", "<axis xyz=\"1e-9 0 -1e-9\"/>");
    assert_error(
        &text,
        "1e-9",
        "joint 'j'",
        "a prismatic joint needs a direction",
    );
    let text = joint("revolute", "<axis/>");
    assert_error(&text, "<axis", "joint 'j'", "<axis> has no 'xyz' attribute");
    // Tolerated where the axis is not used.
    for kind in ["fixed", "floating"] {
        let urdf = Urdf::parse(&joint(kind, "<axis xyz=\"0 0 0\"/>"), FILE).unwrap();
        assert_eq!(urdf.joints[0].axis.into_inner(), nalgebra::Vector3::x());
    }
}

#[test]
fn bad_inertial() {
    let link = |inertial: &str| {
        robot(&format!(
            "  <link name=\"m\">\n    <inertial>\n      {inertial}\n    </inertial>\n  </link>"
        ))
    };
    let inertia = "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>";
    let text = link(&format!("<mass value=\"-2.5\"/>{inertia}"));
    assert_error(
        &text,
        "-2.5",
        "link 'm'",
        "<mass> value: negative mass -2.5 kg",
    );
    let text = link(inertia);
    assert_error(
        &text,
        "<inertial>",
        "link 'm'",
        "<inertial> has no <mass> element",
    );
    let text = link(&format!("<mass/>{inertia}"));
    assert_error(
        &text,
        "<mass",
        "link 'm'",
        "<mass> has no 'value' attribute",
    );
    let text = link("<mass value=\"1\"/>");
    assert_error(
        &text,
        "<inertial>",
        "link 'm'",
        "<inertial> has no <inertia> element",
    );
    let text =
        link("<mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" izz=\"1\"/>");
    assert_error(
        &text,
        "<inertia ",
        "link 'm'",
        "<inertia> has no 'iyz' attribute",
    );
    let text = link("<mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"-0.1\" iyz=\"0\" izz=\"1\"/>");
    assert_error(
        &text,
        "-0.1",
        "link 'm'",
        "<inertia> iyy: negative moment of inertia",
    );
    let text = link(&format!(
        "<origin xyz=\"0 0\"/><mass value=\"1\"/>{inertia}"
    ));
    assert_error(
        &text,
        "0 0\"",
        "link 'm'",
        "<origin> xyz: expected 3 numbers",
    );
}

#[test]
fn limit_lower_above_upper() {
    let text = joint(
        "revolute",
        "<limit lower=\"1.2\" upper=\"-1.2\" effort=\"1\" velocity=\"1\"/>",
    );
    assert_error(
        &text,
        "1.2\"",
        "joint 'j'",
        "<limit>: lower (1.2) is greater than upper (-1.2)",
    );
    // Continuous joints have no bounds: not checked.
    assert!(Urdf::parse(
        &joint("continuous", "<limit lower=\"1\" upper=\"-1\"/>"),
        FILE
    )
    .is_ok());
}

#[test]
fn columns_count_characters_not_bytes() {
    let text = robot(
        "  <joint name=\"épaule\" type=\"hinge\"><parent link=\"a\"/><child link=\"b\"/></joint>",
    );
    assert_error(
        &text,
        "hinge",
        "joint 'épaule'",
        "unknown joint type 'hinge'",
    );
    assert!(error(&text).to_string().starts_with("bad.urdf:6:30:"));
}

#[test]
fn errors_in_files_name_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("arm.urdf");
    std::fs::write(&path, joint("revolute", "<origin xyz=\"1 2\"/>")).unwrap();
    let e = Urdf::from_file(&path).unwrap_err().to_string();
    assert!(
        e.starts_with(&format!("{}:9:18: joint 'j'", path.display())),
        "{e}"
    );
    let e = Urdf::from_file(&dir.path().join("missing.urdf")).unwrap_err();
    assert!(matches!(e, UrdfError::Io { .. }));
}
