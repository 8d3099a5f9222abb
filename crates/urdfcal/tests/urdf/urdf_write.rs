//! Golden tests of the URDF writer on real text: `tests/data/write_fixture.urdf` (comments,
//! CDATA, gazebo and transmission tags, single quotes, rpy before xyz, an origin with
//! only xyz, joints without origin, multi-line tags, tabs), also with CRLF line endings.
//!
//! `write_fixture.expected.urdf` is made by `tests/data/make_write_golden.py` with
//! literal text replacements written by hand from `golden_edits()` below.
#![allow(clippy::approx_constant)] // Baxter's URDF writes π/2 as 1.57079632679.

use nalgebra::{UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::FRAC_PI_2;
use std::ops::Range;
use urdfcal::urdf::rpy::rotation_from_rpy;
use urdfcal::urdf::write::KEEP_TOLERANCE;
use urdfcal::urdf::{format_number, patch, Corrections, Origin, OriginEdit, Urdf};

fn data(name: &str) -> String {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn fixture() -> Urdf {
    Urdf::parse(&data("write_fixture.urdf"), "write_fixture.urdf").unwrap()
}

fn o(xyz: [f64; 3], rpy: [f64; 3]) -> Origin {
    Origin {
        xyz: Vector3::from(xyz),
        rpy: Vector3::from(rpy),
    }
}

fn edit(joint: &str, origin: Origin) -> OriginEdit {
    OriginEdit {
        joint: joint.into(),
        origin,
    }
}

/// The edits behind `write_fixture.expected.urdf` (see `make_write_golden.py`).
fn golden_edits() -> Vec<OriginEdit> {
    let h = 1.57079632679;
    vec![
        edit(
            "mount_joint",
            o([0.024645, 0.2197, 0.118588], [0.0, 0.0, 0.7854]),
        ),
        edit("s0", o([0.0557, 0.0001, 0.011038], [0.0, 0.0, 0.0005])),
        edit(
            "s1",
            o([0.069, 6e-10, 0.27035 + 2.0], [-FRAC_PI_2, 0.1 + 0.2, 0.0]),
        ),
        edit("e0", o([0.1021, 0.0, 0.0], [0.001, -0.002, 0.0])),
        edit("e1", o([0.069, 0.0, 0.2625], [-h, -h, 0.003])),
        edit("w0", o([0.10359, 0.0, 0.0], [FRAC_PI_2 + 1e-9, 0.0, 0.0])),
        edit("w2", o([0.0, 0.0, 0.0001], [0.0; 3])),
        edit("hand_joint", o([0.0, 0.0, -0.1], [0.0; 3])),
        edit(
            "camera_joint",
            o([0.03825, 0.012, 0.015355], [0.0, 0.0, -h]),
        ),
        // A change below the written precision: the original tokens stay.
        edit("torso_t0", o([1e-12, 0.0, 0.0], [0.0, -1e-12, 0.0])),
    ]
}

/// Byte ranges that an edit may change, in `before` (whose joints carry the old
/// origins) and in `after` (the re-parsed output): the values of changed attributes,
/// an inserted attribute with its leading space, an inserted `<origin/>` with the line
/// break and indentation after it.
fn edited_regions(
    before: &Urdf,
    after: &Urdf,
    edits: &[OriginEdit],
) -> (Vec<Range<usize>>, Vec<Range<usize>>) {
    let (mut rb, mut ra) = (Vec::new(), Vec::new());
    for e in edits {
        let jb = before.joint(&e.joint).unwrap();
        let ja = after.joint(&e.joint).unwrap();
        let (lb, la) = (&jb.origin_loc, &ja.origin_loc);
        let changed = |old: &Vector3<f64>, new: &Vector3<f64>| {
            (old - new).iter().any(|d| d.abs() > KEEP_TOLERANCE)
        };
        let xyz_changed = changed(&jb.origin.xyz, &e.origin.xyz);
        let rpy_changed = changed(&jb.origin.rpy, &e.origin.rpy);
        if !xyz_changed && !rpy_changed {
            continue;
        }
        if lb.element().is_none() {
            let at = lb.first_child().unwrap();
            rb.push(at..at);
            let el = la.element().clone().unwrap();
            let rest = &after.source()[el.end..];
            let ws = rest.len() - rest.trim_start_matches([' ', '\t', '\r', '\n']).len();
            let ws = if rest[..ws].contains('\n') { ws } else { 0 };
            ra.push(el.start..el.end + ws);
            continue;
        }
        for (ch, vb, va) in [
            (xyz_changed, &lb.xyz_value(), &la.xyz_value()),
            (rpy_changed, &lb.rpy_value(), &la.rpy_value()),
        ] {
            if !ch {
                continue;
            }
            let va = va.clone().unwrap();
            match vb {
                Some(vb) => {
                    rb.push(vb.clone());
                    ra.push(va);
                }
                None => {
                    let at = lb.after_tag_name().unwrap();
                    rb.push(at..at);
                    let start = la.after_tag_name().unwrap();
                    assert!(after.source()[start..va.start].starts_with(' '));
                    ra.push(start..va.end + 1);
                }
            }
        }
    }
    (rb, ra)
}

/// `text` without `regions`.
fn cut(text: &str, regions: &[Range<usize>]) -> String {
    let mut r = regions.to_vec();
    r.sort_by_key(|r| r.start);
    let mut out = String::new();
    let mut cursor = 0;
    for r in r {
        assert!(r.start >= cursor, "overlapping regions");
        out.push_str(&text[cursor..r.start]);
        cursor = r.end;
    }
    out.push_str(&text[cursor..]);
    out
}

/// Line numbers (0-based) removed from `a` and added in `b` by a longest-common-
/// subsequence line diff.
fn line_diff(a: &str, b: &str) -> (Vec<usize>, Vec<usize>) {
    let a: Vec<&str> = a.split_inclusive('\n').collect();
    let b: Vec<&str> = b.split_inclusive('\n').collect();
    let (n, m) = (a.len(), b.len());
    let mut lcs = vec![vec![0usize; m + 1]; n + 1];
    for i in (0..n).rev() {
        for j in (0..m).rev() {
            lcs[i][j] = if a[i] == b[j] {
                lcs[i + 1][j + 1] + 1
            } else {
                lcs[i + 1][j].max(lcs[i][j + 1])
            };
        }
    }
    let (mut removed, mut added) = (Vec::new(), Vec::new());
    let (mut i, mut j) = (0, 0);
    while i < n || j < m {
        if i < n && j < m && a[i] == b[j] {
            i += 1;
            j += 1;
        } else if j < m && (i == n || lcs[i][j + 1] >= lcs[i + 1][j]) {
            added.push(j);
            j += 1;
        } else {
            removed.push(i);
            i += 1;
        }
    }
    (removed, added)
}

/// Lines (0-based) that the `<origin>` elements of `joints` occupy (or would).
fn origin_lines(u: &Urdf, joints: &[&str]) -> Vec<usize> {
    let mut lines = Vec::new();
    for name in joints {
        let loc = &u.joint(name).unwrap().origin_loc;
        // Without an element: the line where one would be inserted.
        let el = loc.element().clone().unwrap_or_else(|| {
            let at = loc.first_child().unwrap();
            at..at
        });
        let first = u.source()[..el.start].matches('\n').count();
        let last = u.source()[..el.end].matches('\n').count();
        lines.extend(first..=last);
    }
    lines
}

/// Checks (a) re-parse, (b) bytes and lines outside the edits, (f) number format.
/// Returns the numbers of removed and added lines.
fn check_patch(before: &Urdf, edits: &[OriginEdit], out: &str) -> (usize, usize) {
    let after = Urdf::parse(out, "out.urdf").expect("output parses");
    // (a) Edited joints have the new origins, all else is as before.
    assert_eq!(after.joints.len(), before.joints.len());
    for (jb, ja) in before.joints.iter().zip(&after.joints) {
        assert_eq!(
            (&jb.name, jb.kind, &jb.parent, &jb.child),
            (&ja.name, ja.kind, &ja.parent, &ja.child)
        );
        assert_eq!(jb.axis, ja.axis);
        assert_eq!(jb.limit, ja.limit);
        match edits.iter().find(|e| e.joint == jb.name) {
            Some(e) => {
                let err = (ja.origin.xyz - e.origin.xyz)
                    .amax()
                    .max((ja.origin.rpy - e.origin.rpy).amax());
                assert!(err <= 5e-10 + 1e-15, "{}: {err:e}", jb.name);
            }
            None => assert_eq!(ja.origin, jb.origin, "{}", jb.name),
        }
    }
    for (lb, la) in before.links.iter().zip(&after.links) {
        assert_eq!((&lb.name, &lb.inertial), (&la.name, &la.inertial));
    }
    // (b) Bytes outside the edited values are identical.
    let (rb, ra) = edited_regions(before, &after, edits);
    assert_eq!(
        cut(before.source(), &rb),
        cut(out, &ra),
        "text outside the edits differs"
    );
    // (b) Line diff only on the edited origins' lines.
    let names: Vec<&str> = edits.iter().map(|e| e.joint.as_str()).collect();
    let (removed, added) = line_diff(before.source(), out);
    let (lb, la) = (origin_lines(before, &names), origin_lines(&after, &names));
    for i in &removed {
        assert!(
            lb.contains(i),
            "line {} removed: {:?}",
            i + 1,
            before.source().lines().nth(*i)
        );
    }
    for i in &added {
        assert!(
            la.contains(i),
            "line {} added: {:?}",
            i + 1,
            out.lines().nth(*i)
        );
    }
    // (f) Each token is the original one (unchanged component) or format_number's.
    for e in edits {
        let (jb, ja) = (
            before.joint(&e.joint).unwrap(),
            after.joint(&e.joint).unwrap(),
        );
        for (vb, va, old, new) in [
            (
                &jb.origin_loc.xyz_value(),
                &ja.origin_loc.xyz_value(),
                jb.origin.xyz,
                e.origin.xyz,
            ),
            (
                &jb.origin_loc.rpy_value(),
                &ja.origin_loc.rpy_value(),
                jb.origin.rpy,
                e.origin.rpy,
            ),
        ] {
            let Some(va) = va else { continue };
            let ta: Vec<&str> = out[va.clone()].split_whitespace().collect();
            let tb: Vec<&str> = match vb {
                Some(vb) => before.source()[vb.clone()].split_whitespace().collect(),
                None => vec!["0"; 3],
            };
            for i in 0..3 {
                let want = if (new[i] - old[i]).abs() <= KEEP_TOLERANCE && vb.is_some() {
                    tb[i].to_string()
                } else {
                    format_number(new[i])
                };
                assert_eq!(ta[i], want, "{} component {i}", e.joint);
                if ta[i] != tb[i] {
                    let t = ta[i];
                    assert!(
                        !t.contains(['e', 'E']) && t != "-0" && !t.ends_with('.'),
                        "{t}"
                    );
                    if let Some((_, dec)) = t.split_once('.') {
                        assert!(dec.len() <= 9 && !dec.ends_with('0'), "{t}");
                    }
                }
            }
        }
    }
    (removed.len(), added.len())
}

#[test]
fn golden_edits_match_expected_file_byte_for_byte() {
    let u = fixture();
    let out = patch(&u, &golden_edits()).unwrap();
    let expected = data("write_fixture.expected.urdf");
    if out != expected {
        let (removed, added) = line_diff(&expected, &out);
        panic!("output differs from the golden file: expected lines {removed:?}, output lines {added:?}");
    }
    let (removed, added) = check_patch(&u, &golden_edits(), &out);
    // 6 origins rewritten on 7 lines (e1's spans 2); w2's origin on a new line;
    // hand_joint's line changed; camera_joint and torso_t0 untouched.
    assert_eq!((removed, added), (7 + 1, 7 + 1 + 1));
}

#[test]
fn golden_edits_on_crlf_text_keep_crlf() {
    let text = data("write_fixture.urdf").replace('\n', "\r\n");
    let u = Urdf::parse(&text, "crlf.urdf").unwrap();
    let out = patch(&u, &golden_edits()).unwrap();
    let expected = data("write_fixture.expected.urdf").replace('\n', "\r\n");
    assert!(out == expected, "CRLF output differs from the golden file");
    assert_eq!(out.matches('\n').count(), out.matches("\r\n").count());
    check_patch(&u, &golden_edits(), &out);
}

#[test]
fn no_edits_or_current_values_are_byte_identical() {
    let u = fixture();
    assert_eq!(patch(&u, &[]).unwrap(), u.source());
    let same: Vec<_> = u.joints.iter().map(|j| edit(&j.name, j.origin)).collect();
    assert_eq!(patch(&u, &same).unwrap(), u.source());
    // The same via an empty corrections file and one that repeats the values.
    let c: Corrections = serde_json::from_str(r#"{"origins": {}}"#).unwrap();
    assert_eq!(patch(&u, &c.edits(&u).unwrap()).unwrap(), u.source());
    let c = Corrections::from_edits(&same);
    assert_eq!(patch(&u, &c.edits(&u).unwrap()).unwrap(), u.source());
}

#[test]
fn changing_all_joint_origins_changes_only_origin_lines() {
    let u = fixture();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let edits: Vec<_> = u
        .joints
        .iter()
        .map(|j| {
            let mut o = j.origin;
            for v in o.xyz.iter_mut().chain(o.rpy.iter_mut()) {
                *v += rng.random_range(-1e-3..1e-3);
            }
            edit(&j.name, o)
        })
        .collect();
    for text in [u.source().to_string(), u.source().replace('\n', "\r\n")] {
        let u = Urdf::parse(&text, "all.urdf").unwrap();
        let out = patch(&u, &edits).unwrap();
        let (removed, added) = check_patch(&u, &edits, &out);
        // 11 joints: 8 origins on 9 lines (e1's on 2) rewritten; 3 origins inserted:
        // 2 on new lines, 1 inside hand_joint's line (1 line removed, 1 added).
        assert_eq!(
            (removed, added),
            (9 + 1, 9 + 2 + 1),
            "CRLF: {}",
            text.contains('\r')
        );
    }
}

#[test]
fn gimbal_lock_rpy_is_written_nearest_the_original() {
    let u = fixture();
    let w1 = u.joint("w1").unwrap();
    let base = w1.origin.isometry();
    // (1) A rotation about the body x axis: at pitch −π/2 only roll + yaw is
    // determined, and the writer keeps the original split: both move by half.
    let turned = base * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.002);
    let e1 = OriginEdit::from_isometry(w1, &turned);
    // (2) A rotation about the joint axis (body z) changes only the pitch here.
    let e1b = u.joint("e1").unwrap();
    let tilted = e1b.origin.isometry() * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.01);
    let e2 = OriginEdit::from_isometry(e1b, &tilted);
    let out = patch(&u, &[e1.clone(), e2.clone()]).unwrap();
    check_patch(&u, &[e1, e2], &out);
    let after = Urdf::parse(&out, "out.urdf").unwrap();
    let text = |name: &str| {
        let r = after
            .joint(name)
            .unwrap()
            .origin_loc
            .rpy_value()
            .clone()
            .unwrap();
        out[r].to_string()
    };
    assert_eq!(text("w1"), "-1.569796327 -1.57079632679 0.001");
    assert_eq!(text("e1"), "-1.57079632679 -1.560796327 0");
    // The written numbers reproduce the rotations to the written precision.
    for (name, want) in [("w1", turned), ("e1", tilted)] {
        let got = rotation_from_rpy(&after.joint(name).unwrap().origin.rpy);
        let err = (got.matrix() - want.rotation.to_rotation_matrix().matrix()).norm();
        assert!(err < 2e-9, "{name}: {err:e}");
    }
}

#[test]
fn corrections_file_applies_like_edits() {
    let u = fixture();
    let json = r#"{
        "origins": {
            "e0": {"rpy": [0.001, -0.002, 0]},
            "w2": {"xyz": [0, 0, 0.0001]}
        }
    }"#;
    let c: Corrections = serde_json::from_str(json).unwrap();
    let out = patch(&u, &c.edits(&u).unwrap()).unwrap();
    let expected = u
        .source()
        .replace(
            "<origin xyz=\"0.102 0 0\"/>",
            "<origin rpy=\"0.001 -0.002 0\" xyz=\"0.102 0 0\"/>",
        )
        .replace(
            "continuous\">\n    <axis",
            "continuous\">\n    <origin xyz=\"0 0 0.0001\" rpy=\"0 0 0\"/>\n    <axis",
        );
    assert_ne!(expected, u.source());
    assert_eq!(out, expected);
    let bad: Corrections = serde_json::from_str(r#"{"origins": {"w3": {}}}"#).unwrap();
    let err = bad.edits(&u).unwrap_err().to_string();
    assert_eq!(
        err,
        "write_fixture.urdf: no joint named 'w3' (did you mean 'w0'?)"
    );
}

#[test]
fn unknown_joint_in_patch_names_it() {
    let u = fixture();
    let err = patch(&u, &[edit("left_e1", Origin::default())])
        .unwrap_err()
        .to_string();
    assert_eq!(
        err,
        "write_fixture.urdf: no joint named 'left_e1' (did you mean 'e1'?)"
    );
}

#[test]
fn write_atomic_then_reparse() {
    let u = fixture();
    let out = patch(&u, &golden_edits()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("calibrated.urdf");
    std::fs::write(&path, "stale").unwrap();
    urdfcal::urdf::write_atomic(&path, out.as_bytes()).unwrap();
    let back = Urdf::from_file(&path).unwrap();
    assert_eq!(back.source(), data("write_fixture.expected.urdf"));
}
