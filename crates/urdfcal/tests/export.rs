//! The xacro and YAML forms of joint origins ([`urdfcal::export`]): awkward joint
//! names give well-formed XML and valid identifiers, collisions are refused, and the
//! values equal the edits to the URDF writer's 9 decimals. The Markdown and the CLI
//! round trips are tested in `crates/urdfcal-cli/tests/cli_core/export.rs`.

use nalgebra::Vector3;
use urdfcal::export::{property_names, xacro_properties, yaml_properties, ExportError};
use urdfcal::urdf::write::OriginEdit;
use urdfcal::urdf::Origin;

fn edit(joint: &str, xyz: [f64; 3], rpy: [f64; 3]) -> OriginEdit {
    OriginEdit {
        joint: joint.into(),
        origin: Origin {
            xyz: Vector3::from(xyz),
            rpy: Vector3::from(rpy),
        },
    }
}

#[test]
fn awkward_names_give_well_formed_xml_with_the_values() {
    let edits = [
        edit(
            "a--b-",
            [0.1, -2e-10, 1.0 / 3.0],
            [std::f64::consts::PI, 0.0, -1e-7],
        ),
        edit("__init__", [1.0, 2.0, 3.0], [0.0, 0.0, 0.0]),
        edit("if", [0.0; 3], [0.5; 3]),
    ];
    let x = xacro_properties(&edits, "my--file.urdf").unwrap();
    let doc = roxmltree::Document::parse(&x).expect(&x);
    let props: Vec<(String, String)> = doc
        .descendants()
        .filter(|n| n.has_tag_name(("http://www.ros.org/wiki/xacro", "property")))
        .map(|n| {
            (
                n.attribute("name").unwrap().to_string(),
                n.attribute("value").unwrap().to_string(),
            )
        })
        .collect();
    let names: Vec<&str> = props.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "a__b__xyz",
            "a__b__rpy",
            "j___init___xyz",
            "j___init___rpy",
            "if_xyz",
            "if_rpy"
        ]
    );
    for ((_, v), (k, e)) in props.iter().zip((0..6).map(|k| (k, &edits[k / 2]))) {
        let want = if k % 2 == 0 {
            e.origin.xyz
        } else {
            e.origin.rpy
        };
        let got: Vec<f64> = v.split(' ').map(|t| t.parse().unwrap()).collect();
        for i in 0..3 {
            assert!((got[i] - want[i]).abs() <= 5e-10, "{v} vs {want:?}");
        }
    }
    assert!(
        props[0].1.starts_with("0.1 0 0.333333333"),
        "{}",
        props[0].1
    );
    let y = yaml_properties(&edits, "f").unwrap();
    assert!(y.contains("\nif_rpy: \"0.5 0.5 0.5\"\n"), "{y}");
    assert!(y.contains("\na__b__xyz: \"0.1 0 0.333333333\"\n"), "{y}");
}

#[test]
fn two_joints_with_one_name_are_refused() {
    let e = [
        edit("arm.1", [0.0; 3], [0.0; 3]),
        edit("arm-1", [0.0; 3], [0.0; 3]),
    ];
    let err = property_names(&e).unwrap_err();
    assert_eq!(
        err,
        ExportError::NameCollision {
            first: "arm.1".into(),
            second: "arm-1".into(),
            name: "arm_1".into()
        }
    );
    assert!(xacro_properties(&e, "f").is_err() && yaml_properties(&e, "f").is_err());
    // No edits: a valid, empty file.
    let x = xacro_properties(&[], "f").unwrap();
    roxmltree::Document::parse(&x).unwrap();
    assert!(yaml_properties(&[], "f").unwrap().ends_with("{}\n"));
}
