//! Unit tests of the writer on hand-built [`Urdf`] values (positions found with
//! `str::find`, independent of the parser). Golden tests on parsed text live in
//! `tests/urdf/urdf_write.rs`.
#![allow(clippy::approx_constant)] // Baxter's URDF writes π/2 as 1.57079632679.
use super::*;
use crate::urdf::{JointKind, Loc, OriginLoc};
use nalgebra::Unit;

#[test]
fn format_number_examples() {
    let cases = [
        (0.1, "0.1"),
        (1.5707963267948966, "1.570796327"),
        (-1.5707963267948966, "-1.570796327"),
        (-1e-12, "0"),
        (-0.0, "0"),
        (0.0, "0"),
        (2.0, "2"),
        (-2.0, "-2"),
        (123456.0000000004, "123456"),
        (1e-17, "0"),
        (0.1 + 0.2, "0.3"),
        (-4.9e-10, "0"),
        (5.1e-10, "0.000000001"),
        (-0.0000000016, "-0.000000002"),
        (0.069, "0.069"),
        (1e21, "1000000000000000000000"),
        (-1.57079632679, "-1.570796327"),
        (0.27035, "0.27035"),
        (10.5, "10.5"),
    ];
    for (x, want) in cases {
        assert_eq!(format_number(x), want, "format_number({x:e})");
    }
}

#[test]
fn format_number_round_trips_within_half_a_nanounit() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    for _ in 0..20000 {
        let x: f64 = rng.random_range(-10.0..10.0) * 10f64.powi(rng.random_range(-12..4));
        let s = format_number(x);
        assert!(!s.contains(['e', 'E']), "{s}");
        assert!(s != "-0" && !s.ends_with('.'), "{s}");
        if s.contains('.') {
            assert!(!s.ends_with('0'), "{s}");
            assert!(s.split('.').nth(1).unwrap().len() <= DECIMALS, "{s}");
        }
        let back: f64 = s.parse().unwrap();
        assert!(
            (back - x).abs() <= 5e-10 * (1.0 + 1e-6) + x.abs() * 1e-16,
            "{x:e} -> {s}"
        );
    }
}

/// A joint whose positions are found by searching `text` after `start`.
fn joint_at(text: &str, name: &str, origin: Origin) -> Joint {
    let start = text.find(&format!("name=\"{name}\"")).unwrap();
    let start = text[..start].rfind("<joint").unwrap();
    let open_end = start + text[start..].find('>').unwrap() + 1;
    let self_closing = text[..open_end].ends_with("/>");
    let end = if self_closing {
        open_end
    } else {
        start + text[start..].find("</joint>").unwrap() + "</joint>".len()
    };
    let el = &text[start..end];
    let origin_start = el.find("<origin").map(|i| start + i);
    let element = origin_start.map(|s| s..s + text[s..].find("/>").unwrap() + 2);
    let value = |attr: &str| {
        let e = element.clone()?;
        let i = text[e.clone()].find(&format!("{attr}="))? + e.start + attr.len() + 2;
        Some(i..i + text[i..].find(['"', '\'']).unwrap())
    };
    let first_child = if self_closing {
        end - 2
    } else {
        open_end + text[open_end..].find('<').unwrap()
    };
    Joint {
        name: name.into(),
        kind: JointKind::Fixed,
        parent: "a".into(),
        child: "b".into(),
        origin,
        axis: Unit::new_normalize(Vector3::x()),
        limit: None,
        mimic: None,
        loc: Loc {
            line: 1 + text[..start].matches('\n').count() as u32,
            col: 1,
            bytes: start..end,
        },
        origin_loc: OriginLoc {
            element: element.clone(),
            xyz_value: value("xyz"),
            rpy_value: value("rpy"),
            after_tag_name: origin_start.map(|s| s + "<origin".len()),
            first_child: Some(first_child),
        },
    }
}

fn o(xyz: [f64; 3], rpy: [f64; 3]) -> Origin {
    Origin {
        xyz: Vector3::from(xyz),
        rpy: Vector3::from(rpy),
    }
}

const TEXT: &str = r#"<robot name="r">
  <joint name="full" type="fixed">
    <origin rpy='-1.57079632679  0 0' xyz="0.1 0.2 0.3"/>
    <parent link="a"/><child link="b"/>
  </joint>
  <joint name="only_xyz" type="fixed">
    <origin xyz="1 2 3"/>
    <parent link="a"/><child link="b"/>
  </joint>
  <joint name="none" type="fixed">
		<parent link="a"/><child link="b"/>
  </joint>
  <joint name="empty" type="fixed" />
  <joint name="inline" type="fixed"><parent link="a"/><child link="b"/></joint>
</robot>
"#;

fn urdf() -> Urdf {
    Urdf {
        name: "r".into(),
        file_name: "t.urdf".into(),
        source: TEXT.into(),
        links: vec![],
        joints: vec![
            joint_at(TEXT, "full", o([0.1, 0.2, 0.3], [-1.57079632679, 0.0, 0.0])),
            joint_at(TEXT, "only_xyz", o([1.0, 2.0, 3.0], [0.0; 3])),
            joint_at(TEXT, "none", Origin::default()),
            joint_at(TEXT, "empty", Origin::default()),
            joint_at(TEXT, "inline", Origin::default()),
        ],
    }
}

fn edit(joint: &str, origin: Origin) -> OriginEdit {
    OriginEdit {
        joint: joint.into(),
        origin,
    }
}

#[test]
fn no_edits_and_unchanged_edits_are_byte_identical() {
    let u = urdf();
    assert_eq!(patch(&u, &[]).unwrap(), TEXT);
    let same: Vec<_> = u.joints.iter().map(|j| edit(&j.name, j.origin)).collect();
    assert_eq!(patch(&u, &same).unwrap(), TEXT);
    // Changes below the written precision keep the original tokens.
    let tiny: Vec<_> = u
        .joints
        .iter()
        .map(|j| {
            let mut o = j.origin;
            o.xyz.x += 4e-10;
            o.rpy.z -= 1e-16;
            edit(&j.name, o)
        })
        .collect();
    assert_eq!(patch(&u, &tiny).unwrap(), TEXT);
}

#[test]
fn changed_component_replaces_only_its_token() {
    let u = urdf();
    let new = o([0.1, 0.25, 0.3], [-1.57079632679, 0.0, 1e-3]);
    let out = patch(&u, &[edit("full", new)]).unwrap();
    let want = TEXT.replace(
        "<origin rpy='-1.57079632679  0 0' xyz=\"0.1 0.2 0.3\"/>",
        "<origin rpy='-1.57079632679  0 0.001' xyz=\"0.1 0.25 0.3\"/>",
    );
    assert_eq!(out, want);
}

#[test]
fn missing_rpy_is_inserted_after_tag_name() {
    let u = urdf();
    let out = patch(
        &u,
        &[edit("only_xyz", o([1.0, 2.0, 3.5], [0.0, 0.0, -0.5]))],
    )
    .unwrap();
    let want = TEXT.replace(
        "<origin xyz=\"1 2 3\"/>",
        "<origin rpy=\"0 0 -0.5\" xyz=\"1 2 3.5\"/>",
    );
    assert_eq!(out, want);
    // rpy stays zero: nothing inserted.
    let out = patch(&u, &[edit("only_xyz", o([1.0, 2.0, 4.0], [0.0; 3]))]).unwrap();
    assert_eq!(out, TEXT.replace("xyz=\"1 2 3\"", "xyz=\"1 2 4\""));
}

#[test]
fn missing_origin_is_inserted_with_childs_indentation() {
    let u = urdf();
    let out = patch(&u, &[edit("none", o([0.0, 0.0, 1.0], [0.0; 3]))]).unwrap();
    let want = TEXT.replace(
        "\t\t<parent link=\"a\"/><child link=\"b\"/>\n  </joint>\n  <joint name=\"empty\"",
        "\t\t<origin xyz=\"0 0 1\" rpy=\"0 0 0\"/>\n\t\t<parent link=\"a\"/><child link=\"b\"/>\n  </joint>\n  <joint name=\"empty\"",
    );
    assert_eq!(out, want);
}

#[test]
fn missing_origin_in_inline_joint_is_inserted_without_line_break() {
    let u = urdf();
    let out = patch(&u, &[edit("inline", o([0.5, 0.0, 0.0], [0.0; 3]))]).unwrap();
    let want = TEXT.replace(
        "type=\"fixed\"><parent",
        "type=\"fixed\"><origin xyz=\"0.5 0 0\" rpy=\"0 0 0\"/><parent",
    );
    assert_eq!(out, want);
}

#[test]
fn empty_joint_element_is_opened() {
    let u = urdf();
    let out = patch(&u, &[edit("empty", o([0.0; 3], [0.1, 0.0, 0.0]))]).unwrap();
    let want = TEXT.replace(
        "<joint name=\"empty\" type=\"fixed\" />",
        "<joint name=\"empty\" type=\"fixed\" ><origin xyz=\"0 0 0\" rpy=\"0.1 0 0\"/></joint>",
    );
    assert_eq!(out, want);
}

#[test]
fn crlf_text_gets_crlf_after_inserted_origin() {
    let text = TEXT.replace('\n', "\r\n");
    let mut u = urdf();
    u.source = text.clone();
    u.joints = vec![joint_at(&text, "none", Origin::default())];
    let out = patch(&u, &[edit("none", o([0.0, 0.0, 1.0], [0.0; 3]))]).unwrap();
    assert!(out.contains("\t\t<origin xyz=\"0 0 1\" rpy=\"0 0 0\"/>\r\n\t\t<parent"));
    assert_eq!(
        out.len(),
        text.len() + "<origin xyz=\"0 0 1\" rpy=\"0 0 0\"/>\r\n\t\t".len()
    );
}

#[test]
fn all_joints_at_once_in_any_order() {
    let u = urdf();
    let edits: Vec<_> = u
        .joints
        .iter()
        .rev()
        .map(|j| {
            let mut o = j.origin;
            o.xyz.z += 0.5;
            edit(&j.name, o)
        })
        .collect();
    let out = patch(&u, &edits).unwrap();
    assert!(out.contains("xyz=\"0.1 0.2 0.8\""));
    assert!(out.contains("xyz=\"1 2 3.5\""));
    assert_eq!(
        out.matches("<origin xyz=\"0 0 0.5\" rpy=\"0 0 0\"/>")
            .count(),
        3
    );
}

#[test]
fn unknown_joint_is_an_error_with_suggestion() {
    let u = urdf();
    let err = patch(&u, &[edit("ful", Origin::default())]).unwrap_err();
    assert_eq!(
        err,
        UrdfError::UnknownJoint {
            file: "t.urdf".into(),
            joint: "ful".into(),
            suggestion: Some("full".into()),
        }
    );
    assert_eq!(
        err.to_string(),
        "t.urdf: no joint named 'ful' (did you mean 'full'?)"
    );
    let err = patch(&u, &[edit("left_w2", Origin::default())]).unwrap_err();
    assert_eq!(err.to_string(), "t.urdf: no joint named 'left_w2'");
}

#[test]
fn non_finite_and_duplicate_edits_are_errors() {
    let u = urdf();
    let err = patch(&u, &[edit("full", o([f64::NAN, 0.0, 0.0], [0.0; 3]))]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "t.urdf:2:1: joint 'full': new origin: xyz[0] is NaN, not a finite number"
    );
    let err = patch(&u, &[edit("none", o([0.0; 3], [0.0, f64::INFINITY, 0.0]))]);
    assert!(err.unwrap_err().to_string().contains("rpy[1] is inf"));
    let e = edit("full", Origin::default());
    let err = patch(&u, &[e.clone(), e]).unwrap_err();
    assert!(err.to_string().contains("edited more than once"), "{err}");
}

#[test]
fn positions_outside_the_text_are_errors_not_panics() {
    let mut u = urdf();
    u.joints[0].origin_loc.xyz_value = Some(10_000..10_005);
    let err = patch(&u, &[edit("full", Origin::default())]).unwrap_err();
    assert!(err.to_string().contains("does not fit"), "{err}");
}

#[test]
fn corrections_json_round_trip_and_edits() {
    let u = urdf();
    let json = r#"{"origins": {"full": {"rpy": [0, 0, 0.5]}, "none": {"xyz": [1, 2, 3]}}}"#;
    let c: Corrections = serde_json::from_str(json).unwrap();
    let edits = c.edits(&u).unwrap();
    assert_eq!(
        edits,
        vec![
            edit("full", o([0.1, 0.2, 0.3], [0.0, 0.0, 0.5])),
            edit("none", o([1.0, 2.0, 3.0], [0.0; 3])),
        ]
    );
    let back: Corrections = serde_json::from_str(&serde_json::to_string(&c).unwrap()).unwrap();
    assert_eq!(back, c);
    assert_eq!(
        serde_json::to_string(&c).unwrap(),
        r#"{"origins":{"full":{"rpy":[0.0,0.0,0.5]},"none":{"xyz":[1.0,2.0,3.0]}}}"#
    );
    let from = Corrections::from_edits(&edits);
    assert_eq!(from.edits(&u).unwrap(), edits);
}

#[test]
fn corrections_reject_unknown_fields_joints_and_nan() {
    let u = urdf();
    for bad in [
        r#"{"origin": {}}"#,
        r#"{"origins": {"full": {"xyz": [1, 2, 3], "rpz": [0, 0, 0]}}}"#,
        r#"{"origins": {"full": {"xyz": [1, 2]}}}"#,
    ] {
        assert!(serde_json::from_str::<Corrections>(bad).is_err(), "{bad}");
    }
    let c: Corrections = serde_json::from_str(r#"{"origins": {"nonee": {}}}"#).unwrap();
    let err = c.edits(&u).unwrap_err();
    assert!(err.to_string().contains("did you mean 'none'"), "{err}");
    let mut c = Corrections::default();
    c.origins.insert(
        "full".into(),
        OriginCorrection {
            xyz: Some([0.0, f64::NAN, 0.0]),
            rpy: None,
        },
    );
    let err = c.edits(&u).unwrap_err();
    assert!(
        err.to_string().contains("correction: xyz[1] is NaN"),
        "{err}"
    );
}

#[test]
fn from_isometry_keeps_gimbal_lock_split() {
    let u = urdf();
    let mut j = u.joints[0].clone();
    j.origin.rpy = Vector3::new(-1.57079632679, -1.57079632679, 0.0);
    let iso = j.origin.isometry();
    let e = OriginEdit::from_isometry(&j, &iso);
    assert!(
        (e.origin.rpy - j.origin.rpy).norm() < 1e-14,
        "{:?}",
        e.origin.rpy
    );
    assert!((e.origin.xyz - j.origin.xyz).norm() == 0.0);
}

#[test]
fn write_atomic_replaces_file_and_leaves_no_temporary() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("robot.urdf");
    write_atomic(&path, b"old").unwrap();
    write_atomic(&path, b"new contents").unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), b"new contents");
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1);
    // A directory that does not exist is an error, not a panic.
    let err = write_atomic(&dir.path().join("no/such/dir/x.urdf"), b"x").unwrap_err();
    assert_eq!(err.kind(), std::io::ErrorKind::NotFound);
}

#[cfg(unix)]
#[test]
fn write_atomic_keeps_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("robot.urdf");
    std::fs::write(&path, b"old").unwrap();
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o640)).unwrap();
    write_atomic(&path, b"new").unwrap();
    let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o640);
}
