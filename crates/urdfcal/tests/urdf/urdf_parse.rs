//! URDF reader: values, defaults, tolerated content, and the exact source positions the
//! writer relies on. Error cases are in `urdf_parse_errors.rs`.

// The fixture's numbers (1.57079632679, 3.14159, ...) are compared as written.
#![allow(clippy::approx_constant)]

use approx::assert_relative_eq;
use nalgebra::Vector3;
use proptest::prelude::*;
use urdfcal::urdf::{JointKind, Origin, Urdf};

fn fixture(name: &str) -> String {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn realistic() -> (String, Urdf) {
    let text = fixture("realistic.urdf");
    let urdf = Urdf::parse(&text, "realistic.urdf").unwrap_or_else(|e| panic!("{e}"));
    (text, urdf)
}

/// 1-based line and column (in characters) of byte `byte`, computed independently of
/// the parser.
fn line_col(text: &str, byte: usize) -> (u32, u32) {
    let before = &text[..byte];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let col = text[line_start..byte].chars().count() + 1;
    (line as u32, col as u32)
}

fn find(text: &str, needle: &str) -> usize {
    text.find(needle)
        .unwrap_or_else(|| panic!("'{needle}' not in text"))
}

#[test]
fn realistic_file_reads_every_link_and_joint_in_order() {
    let (text, urdf) = realistic();
    assert_eq!(urdf.name, "test_arm");
    assert_eq!(urdf.file_name, "realistic.urdf");
    assert_eq!(urdf.source(), text);
    let links: Vec<&str> = urdf.links.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(
        links,
        [
            "world",
            "base_link",
            "shoulder_link",
            "upper_arm_link",
            "forearm_link",
            "wrist_link",
            "slider_link",
            "finger_left",
            "finger_right",
            "tool0",
            "camera_link",
            "free_body",
            "table_top"
        ]
    );
    // The <joint> inside <transmission> and the one in the CDATA are not joints.
    let joints: Vec<(&str, JointKind)> = urdf
        .joints
        .iter()
        .map(|j| (j.name.as_str(), j.kind))
        .collect();
    use JointKind::*;
    assert_eq!(
        joints,
        [
            ("world_joint", Fixed),
            ("shoulder_pan", Revolute),
            ("shoulder_lift", Revolute),
            ("elbow", Continuous),
            ("wrist", Revolute),
            ("slider", Prismatic),
            ("finger_left_joint", Prismatic),
            ("finger_right_joint", Prismatic),
            ("tool_joint", Fixed),
            ("camera_joint", Fixed),
            ("free_joint", Floating),
            ("table_joint", Planar),
        ]
    );
    assert_eq!(urdf.root_links(), ["world"]);
    let lift = urdf.joint("shoulder_lift").unwrap();
    assert_eq!(
        (lift.parent.as_str(), lift.child.as_str()),
        ("shoulder_link", "upper_arm_link")
    );
    assert_eq!(urdf.parent_joint("tool0").unwrap().name, "tool_joint");
}

#[test]
fn realistic_file_values() {
    let (_, urdf) = realistic();
    let pan = urdf.joint("shoulder_pan").unwrap();
    assert_eq!(pan.origin.xyz, Vector3::new(0.0, 0.0, 0.1));
    assert_eq!(pan.origin.rpy, Vector3::new(0.0, 0.0, 1.57079632679));
    assert_eq!(pan.axis.into_inner(), Vector3::z());
    let l = pan.limit.unwrap();
    assert_eq!(
        (l.lower, l.upper, l.effort, l.velocity),
        (-3.05, 3.05, 150.0, 2.16)
    );
    assert_eq!(pan.bounds(), Some((-3.05, 3.05)));
    assert!(pan.mimic.is_none());

    let lift = urdf.joint("shoulder_lift").unwrap();
    assert_eq!(lift.origin.xyz, Vector3::new(0.0, 0.136, 0.0));
    assert!(lift.origin.rpy.y == 0.0 && lift.origin.rpy.y.is_sign_negative());
    assert_eq!(lift.limit.unwrap().lower, -3.14159);

    // Tabs, newlines, a leading '+' and an exponent inside one attribute value.
    let wrist = urdf.joint("wrist").unwrap();
    assert_eq!(wrist.origin.xyz, Vector3::new(1e-3, -0.1193, 0.39225));
    assert_eq!(wrist.origin.rpy, Vector3::zeros());
    // "-0 0.6 0.8" is already unit length; "0 2 0" is normalised.
    assert_relative_eq!(
        wrist.axis.into_inner(),
        Vector3::new(0.0, 0.6, 0.8),
        epsilon = 1e-15
    );
    let elbow = urdf.joint("elbow").unwrap();
    assert_eq!(elbow.axis.into_inner(), Vector3::y());

    let slider = urdf.joint("slider").unwrap();
    assert_eq!(
        slider.origin.rpy,
        Vector3::new(3.14159265359, 0.0, -1.5707963268)
    );
    assert_eq!(slider.bounds(), Some((0.0, 0.04)));

    let right = urdf.joint("finger_right_joint").unwrap();
    let m = right.mimic.as_ref().unwrap();
    assert_eq!(
        (m.joint.as_str(), m.multiplier, m.offset),
        ("finger_left_joint", 1.0, 0.0)
    );
    assert_eq!(right.axis.into_inner(), -Vector3::x());
    let table = urdf.joint("table_joint").unwrap();
    let m = table.mimic.as_ref().unwrap();
    assert_eq!(
        (m.joint.as_str(), m.multiplier, m.offset),
        ("elbow", -0.5, 0.25)
    );

    let base = urdf.link("base_link").unwrap().inertial.as_ref().unwrap();
    assert_eq!(base.mass, 4.0);
    assert_eq!(base.origin.xyz, Vector3::new(0.0, 0.0, 0.05));
    assert_eq!(base.inertia, [0.0097, 0.0, 0.0, 0.0097, 0.0, 0.0128]);
    // Odd attribute order: the array is still [ixx, ixy, ixz, iyy, iyz, izz].
    let shoulder = urdf
        .link("shoulder_link")
        .unwrap()
        .inertial
        .as_ref()
        .unwrap();
    assert_eq!(
        shoulder.inertia,
        [0.006, 0.0002, -0.0001, 0.005, 0.0, 0.004]
    );
    assert_eq!(shoulder.origin, Origin::default());
    let upper = urdf
        .link("upper_arm_link")
        .unwrap()
        .inertial
        .as_ref()
        .unwrap();
    assert_eq!(upper.origin.xyz, Vector3::new(0.0, 0.0, 0.2));
    assert!(urdf.link("world").unwrap().inertial.is_none());
}

#[test]
fn defaults_for_absent_elements_and_attributes() {
    let (_, urdf) = realistic();
    // No <origin>: identity.
    let elbow = urdf.joint("elbow").unwrap();
    assert_eq!(elbow.origin, Origin::default());
    // No <axis>: (1, 0, 0).
    let left = urdf.joint("finger_left_joint").unwrap();
    assert_eq!(left.axis.into_inner(), Vector3::x());
    assert_eq!(left.origin, Origin::default());
    // Fixed joint with the exporters' <axis xyz="0 0 0"/>: tolerated, default axis.
    assert_eq!(
        urdf.joint("tool_joint").unwrap().axis.into_inner(),
        Vector3::x()
    );
    // <limit> without lower/upper: 0; continuous joints have no bounds.
    let l = elbow.limit.unwrap();
    assert_eq!(
        (l.lower, l.upper, l.effort, l.velocity),
        (0.0, 0.0, 28.0, 3.2)
    );
    assert_eq!(elbow.bounds(), None);
    // No <limit> at all.
    assert!(urdf.joint("free_joint").unwrap().limit.is_none());

    let text = r#"<robot name="r"><link name="a"/><link name="b"/>
        <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
        <origin/><limit/><mimic joint="j2"/></joint>
        <link name="c"/>
        <joint name="j2" type="revolute"><parent link="b"/><child link="c"/></joint>
        </robot>"#;
    let urdf = Urdf::parse(text, "t.urdf").unwrap();
    let j = urdf.joint("j").unwrap();
    assert_eq!(j.origin, Origin::default());
    let l = j.limit.unwrap();
    assert_eq!(
        (l.lower, l.upper, l.effort, l.velocity),
        (0.0, 0.0, 0.0, 0.0)
    );
    let m = j.mimic.as_ref().unwrap();
    assert_eq!((m.multiplier, m.offset), (1.0, 0.0));
    // A revolute joint without <limit> is accepted (the spec requires one): no bounds.
    let j2 = urdf.joint("j2").unwrap();
    assert!(j2.limit.is_none());
    assert_eq!(j2.bounds(), None);
}

#[test]
fn numbers_in_every_form_ros_accepts() {
    let text = "<robot name='r'><link name='a'/><link name='b'/>\
        <joint name='j' type='prismatic'><parent link='a'/><child link='b'/>\
        <origin xyz=' +1.5e+0\t-0\n.25 ' rpy='1.57079632679 -1E-3 3.'/>\
        <limit lower=' -1e-3 ' upper='+2' effort='1' velocity='0.5'/></joint></robot>";
    let urdf = Urdf::parse(text, "t.urdf").unwrap();
    let j = &urdf.joints[0];
    assert_eq!(j.origin.xyz, Vector3::new(1.5, 0.0, 0.25));
    assert!(j.origin.xyz.y.is_sign_negative());
    assert_eq!(j.origin.rpy, Vector3::new(1.57079632679, -1e-3, 3.0));
    assert_eq!(j.bounds(), Some((-1e-3, 2.0)));
}

#[test]
fn element_locations_are_line_col_and_byte_range() {
    let (text, urdf) = realistic();
    for link in &urdf.links {
        let s = &text[link.loc.bytes().clone()];
        assert!(s.starts_with("<link"), "{s}");
        assert!(s.ends_with("/>") || s.ends_with("</link>"), "{s}");
        assert!(s.contains(&link.name));
        assert_eq!(
            (link.loc.line(), link.loc.col()),
            line_col(&text, link.loc.bytes().start)
        );
    }
    for joint in &urdf.joints {
        let s = &text[joint.loc.bytes().clone()];
        assert!(s.starts_with("<joint") && s.ends_with("</joint>"), "{s}");
        assert_eq!(
            (joint.loc.line(), joint.loc.col()),
            line_col(&text, joint.loc.bytes().start)
        );
    }
    // Hand-checked against the fixture.
    let world = &urdf.link("world").unwrap().loc;
    assert_eq!((world.line(), world.col()), (12, 3));
    assert_eq!(&text[world.bytes().clone()], r#"<link name="world"/>"#);
    let wrist = &urdf.joint("wrist").unwrap().loc;
    assert_eq!((wrist.line(), wrist.col()), (85, 3));
    assert_eq!(
        wrist.bytes().start,
        find(&text, "<joint\n      name=\"wrist\"")
    );
}

/// Expected origin positions for one joint of the fixture.
struct Expected {
    joint: &'static str,
    xyz: Option<&'static str>,
    rpy: Option<&'static str>,
    /// Start of the text of the first child element.
    first_child: &'static str,
}

#[test]
fn origin_loc_ranges_are_exact() {
    let (text, urdf) = realistic();
    let cases = [
        Expected {
            joint: "world_joint",
            xyz: Some("0 0 0.8"),
            rpy: Some("0 0 0"),
            first_child: "<parent link=\"world\"/>\n    <child link=\"base_link\"/>",
        },
        Expected {
            joint: "shoulder_pan",
            xyz: Some("0 0 0.1"),
            rpy: Some("0 0 1.57079632679"),
            first_child: "<origin rpy=\"0 0 1.57079632679\"",
        },
        Expected {
            joint: "shoulder_lift",
            xyz: Some("0.0 0.136 0"),
            rpy: Some("0 -0 0"),
            first_child: "<parent link='shoulder_link'/>",
        },
        Expected {
            joint: "elbow",
            xyz: None,
            rpy: None,
            first_child: "<parent link=\"upper_arm_link\"/>",
        },
        Expected {
            joint: "wrist",
            xyz: Some("  1e-3\t-0.1193\n               +0.39225 "),
            rpy: None,
            first_child: "<parent link=\"forearm_link\"/>",
        },
        Expected {
            joint: "slider",
            xyz: Some("0 0 0.05"),
            rpy: Some("3.14159265359 0 -1.5707963268"),
            first_child: "<parent link=\"wrist_link\"/>",
        },
        Expected {
            joint: "finger_left_joint",
            xyz: None,
            rpy: None,
            first_child: "<parent link=\"slider_link\"/>\n    <child link=\"finger_left\"/>",
        },
        Expected {
            joint: "tool_joint",
            xyz: Some("0 0 0.1"),
            rpy: Some("0 0 0"),
            first_child: "<origin rpy=\"0 0 0\" xyz=\"0 0 0.1\"/><parent",
        },
        Expected {
            // The comment before <parent> is not an element.
            joint: "camera_joint",
            xyz: Some("0.05 0 0"),
            rpy: Some("-1.5707963 0 -1.5707963"),
            first_child: "<parent link=\"tool0\"/>",
        },
    ];
    for case in &cases {
        let j = urdf.joint(case.joint).unwrap();
        let loc = &j.origin_loc;
        let slice = |r: &Option<std::ops::Range<usize>>| r.clone().map(|r| &text[r]);
        assert_eq!(slice(&loc.xyz_value()), case.xyz, "{}", case.joint);
        assert_eq!(slice(&loc.rpy_value()), case.rpy, "{}", case.joint);
        let first = loc.first_child().unwrap();
        assert!(
            text[first..].starts_with(case.first_child),
            "{}",
            case.joint
        );
        // first_child lies inside the joint element, after its start tag.
        assert!(j.loc.bytes().start < first && first < j.loc.bytes().end);
        match &loc.element() {
            None => {
                assert!(case.xyz.is_none() && case.rpy.is_none());
                assert_eq!(loc.after_tag_name(), None);
            }
            Some(e) => {
                let element = &text[e.clone()];
                assert!(element.starts_with("<origin"), "{element}");
                assert!(element.ends_with("/>") || element.ends_with("</origin>"));
                assert_eq!(&text[e.start..loc.after_tag_name().unwrap()], "<origin");
                for r in [&loc.xyz_value(), &loc.rpy_value()].into_iter().flatten() {
                    assert!(e.start < r.start && r.end < e.end);
                }
            }
        }
    }
    // Multi-line tag: the insertion point is just before the line break.
    let wrist = &urdf.joint("wrist").unwrap().origin_loc;
    assert_eq!(&text[wrist.after_tag_name().unwrap()..][..1], "\n");
    // <origin ...></origin>
    let slider = &urdf.joint("slider").unwrap().origin_loc;
    assert!(text[slider.element().clone().unwrap()].ends_with("\"></origin>"));
}

/// What the writer does with `OriginLoc`: replace values, insert missing attributes and
/// missing elements, from the end of the text backwards. Reparsing must give the new
/// origins and leave everything else as it was.
#[test]
fn splicing_at_origin_loc_gives_the_new_origins() {
    let (text, urdf) = realistic();
    let new_origin = |k: usize| Origin {
        xyz: Vector3::new(k as f64, 0.5, -0.25),
        rpy: Vector3::new(0.125, -(k as f64), 1.0),
    };
    let fmt = |v: &Vector3<f64>| format!("{} {} {}", v.x, v.y, v.z);
    let mut edits: Vec<(std::ops::Range<usize>, String)> = Vec::new();
    for (k, j) in urdf.joints.iter().enumerate() {
        let o = new_origin(k);
        let loc = &j.origin_loc;
        match loc.element() {
            None => {
                let at = loc.first_child().unwrap();
                let s = format!("<origin xyz=\"{}\" rpy=\"{}\"/>", fmt(&o.xyz), fmt(&o.rpy));
                edits.push((at..at, s));
            }
            Some(_) => {
                let after = loc.after_tag_name().unwrap();
                for (value, v, name) in [
                    (&loc.xyz_value(), &o.xyz, "xyz"),
                    (&loc.rpy_value(), &o.rpy, "rpy"),
                ] {
                    match value {
                        Some(r) => edits.push((r.clone(), fmt(v))),
                        None => edits.push((after..after, format!(" {name}=\"{}\"", fmt(v)))),
                    }
                }
            }
        }
    }
    edits.sort_by_key(|(r, _)| std::cmp::Reverse(r.start));
    let mut patched = text.clone();
    for (r, s) in &edits {
        patched.replace_range(r.clone(), s);
    }
    let again = Urdf::parse(&patched, "patched.urdf").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(again.joints.len(), urdf.joints.len());
    for (k, (a, b)) in urdf.joints.iter().zip(&again.joints).enumerate() {
        assert_eq!(b.origin, new_origin(k), "{}", a.name);
        assert_eq!(
            (&a.name, a.kind, &a.parent, &a.child),
            (&b.name, b.kind, &b.parent, &b.child)
        );
        assert_eq!((a.axis, a.limit, &a.mimic), (b.axis, b.limit, &b.mimic));
    }
    for (a, b) in urdf.links.iter().zip(&again.links) {
        assert_eq!((&a.name, &a.inertial), (&b.name, &b.inertial));
    }
}

#[test]
fn crlf_bom_doctype_and_default_namespace_are_tolerated() {
    let text = "\u{feff}<?xml version=\"1.0\"?>\r\n<!DOCTYPE robot>\r\n\
        <robot name=\"r\" xmlns=\"http://drake.mit.edu\">\r\n  <link name=\"a\"/>\r\n  \
        <link name=\"b\"/>\r\n  <joint name=\"j\" type=\"fixed\">\r\n    \
        <parent link=\"a\"/><child link=\"b\"/>\r\n    <origin xyz=\"1 2 3\"/>\r\n  \
        </joint>\r\n</robot>\r\n";
    let urdf = Urdf::parse(text, "t.urdf").unwrap_or_else(|e| panic!("{e}"));
    let j = &urdf.joints[0];
    assert_eq!(j.origin.xyz, Vector3::new(1.0, 2.0, 3.0));
    assert_eq!((j.loc.line(), j.loc.col()), (6, 3));
    assert_eq!(&text[j.origin_loc.xyz_value().clone().unwrap()], "1 2 3");
}

#[test]
fn xacro_elements_and_other_namespaces_are_ignored() {
    let text = r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
        <xacro:property name="l" value="0.5"/>
        <xacro:macro name="m"><link name="inside_macro"/></xacro:macro>
        <xacro:link name="not_a_link"/>
        <link name="a"><xacro:inertial/></link>
        </robot>"#;
    let urdf = Urdf::parse(text, "t.urdf").unwrap();
    let links: Vec<&str> = urdf.links.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(links, ["a"]);
    assert!(urdf.links[0].inertial.is_none());
}

#[test]
fn long_chain_parses_without_recursion() {
    // 5000 joints in one chain, listed child-first so that every lookup is by name.
    let n = 5000;
    let mut text = String::from("<robot name=\"long\">\n");
    for k in 0..=n {
        text.push_str(&format!("  <link name=\"l{k}\"/>\n"));
    }
    for k in (0..n).rev() {
        text.push_str(&format!(
            "  <joint name=\"j{k}\" type=\"revolute\"><parent link=\"l{k}\"/>\
             <child link=\"l{}\"/><origin xyz=\"0 0 {k}\"/><limit lower=\"-1\" upper=\"1\"/></joint>\n",
            k + 1
        ));
    }
    text.push_str("</robot>\n");
    let urdf = Urdf::parse(&text, "long.urdf").unwrap();
    assert_eq!(urdf.joints.len(), n);
    assert_eq!(urdf.root_links(), ["l0"]);
    assert_eq!(urdf.joints[0].origin.xyz.z, (n - 1) as f64);
}

/// One `<origin>` written in a random style: which attributes, their order, quotes,
/// spacing around `=`, and separators between numbers.
#[derive(Debug, Clone)]
struct Style {
    xyz: Option<[f64; 3]>,
    rpy: Option<[f64; 3]>,
    rpy_first: bool,
    single_quotes: bool,
    eq: &'static str,
    sep: &'static str,
    gap: &'static str,
    close: bool,
}

fn style() -> impl Strategy<Value = Style> {
    let v3 = || proptest::option::of(prop::array::uniform3(-10.0f64..10.0));
    (
        v3(),
        v3(),
        any::<bool>(),
        any::<bool>(),
        prop::sample::select(vec!["=", " = ", "=\n  "]),
        prop::sample::select(vec![" ", "  ", "\t", "\n      "]),
        prop::sample::select(vec![" ", "\n    ", "\t"]),
        any::<bool>(),
    )
        .prop_map(
            |(xyz, rpy, rpy_first, single_quotes, eq, sep, gap, close)| Style {
                xyz,
                rpy,
                rpy_first,
                single_quotes,
                eq,
                sep,
                gap,
                close,
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The ranges are checked against positions recorded while writing the text.
    #[test]
    fn origin_loc_matches_the_text_written(s in style()) {
        let q = if s.single_quotes { '\'' } else { '"' };
        let mut text = String::from("<robot name='r'>\n  <link name='a'/><link name='b'/>\n  \
            <joint name='j' type='revolute'>\n    <parent link='a'/>\n    ");
        let element_start = text.len();
        text.push_str("<origin");
        let after_tag_name = text.len();
        let mut ranges = [None, None];
        let mut attrs = vec![(0, "xyz", s.xyz), (1, "rpy", s.rpy)];
        if s.rpy_first {
            attrs.reverse();
        }
        for (slot, name, value) in attrs {
            if let Some(v) = value {
                let value = format!("{}{}{}{}{}", v[0], s.sep, v[1], s.sep, v[2]);
                text.push_str(&format!("{}{name}{}{q}", s.gap, s.eq));
                ranges[slot] = Some(text.len()..text.len() + value.len());
                text.push_str(&value);
                text.push(q);
            }
        }
        text.push_str(if s.close { "></origin>" } else { "/>" });
        let element_end = text.len();
        text.push_str("\n    <child link='b'/>\n  </joint>\n</robot>\n");

        let urdf = Urdf::parse(&text, "t.urdf").map_err(|e| TestCaseError::fail(e.to_string()))?;
        let j = &urdf.joints[0];
        let loc = &j.origin_loc;
        prop_assert_eq!(loc.element().clone(), Some(element_start..element_end));
        prop_assert_eq!(loc.after_tag_name(), Some(after_tag_name));
        prop_assert_eq!(loc.first_child(), Some(find(&text, "<parent")));
        prop_assert_eq!(loc.xyz_value().clone(), ranges[0].clone());
        prop_assert_eq!(loc.rpy_value().clone(), ranges[1].clone());
        prop_assert_eq!(j.origin.xyz, Vector3::from(s.xyz.unwrap_or([0.0; 3])));
        prop_assert_eq!(j.origin.rpy, Vector3::from(s.rpy.unwrap_or([0.0; 3])));
    }
}
