//! What the fuzzer found, each as a named test with its minimised input.

use urdfcal::urdf::Urdf;

fn one_joint(axis: &str) -> String {
    format!(
        r#"<robot name="r"><link name="a"/><link name="b"/>
<joint name="j" type="revolute"><parent link="a"/><child link="b"/>
<axis xyz="{axis}"/><limit lower="-1" upper="1"/></joint></robot>"#
    )
}

/// `<axis xyz="1e308 1e308 1e308"/>`: the norm overflowed to infinity and the axis
/// became (0, 0, 0), accepted as a unit vector (fixed in `urdf/parse.rs`, `Cx::axis`).
#[test]
fn regression_axis_near_f64_max_is_normalised() {
    for (xyz, want) in [
        ("1e308 1e308 1e308", [1.0, 1.0, 1.0]),
        (
            "-1.7976931348623157e308 0 1.7976931348623157e308",
            [-1.0, 0.0, 1.0],
        ),
        ("0 0 -1e300", [0.0, 0.0, -1.0]),
        ("3e-6 4e-6 0", [3.0, 4.0, 0.0]),
    ] {
        let u = Urdf::parse(&one_joint(xyz), "t.urdf").unwrap();
        let axis = u.joints[0].axis;
        let want = nalgebra::Vector3::from(want).normalize();
        assert!((axis.into_inner() - want).amax() < 1e-15, "{xyz}: {axis:?}");
    }
    // Still refused: shorter than MIN_AXIS_NORM, subnormal, zero.
    for xyz in ["1e-7 0 0", "1e-310 1e-310 0", "0 0 0", "-0 0 0"] {
        let e = Urdf::parse(&one_joint(xyz), "t.urdf")
            .unwrap_err()
            .to_string();
        assert!(e.contains("zero length"), "{xyz}: {e}");
    }
}

/// Nested DTD entities ("billion laughs", 10^9 expansions) are refused at once, not
/// expanded (the DTD is allowed: exporters write one).
#[test]
fn nested_entities_are_refused_quickly() {
    let mut doc = String::from("<?xml version=\"1.0\"?>\n<!DOCTYPE robot [\n<!ENTITY a0 \"1 \">\n");
    for i in 1..10 {
        let refs = format!("&a{};", i - 1).repeat(10);
        doc.push_str(&format!("<!ENTITY a{i} \"{refs}\">\n"));
    }
    doc.push_str("]>\n<robot name=\"r\"><link name=\"a\" x=\"&a9;\"/></robot>\n");
    let t = std::time::Instant::now();
    let e = Urdf::parse(&doc, "t.urdf").unwrap_err().to_string();
    assert!(t.elapsed().as_secs_f64() < 1.0);
    assert!(e.starts_with("t.urdf:"), "{e}");
}

/// Found by the corrections fuzzer (seed 13, 40 s on a quiet machine): an rpy of
/// `1.5707963265` is written with 9 decimals as `1.570796327`, 5e-10 away, which the
/// invariant's tolerance refused by the f64 rounding of the difference. The file is in
/// the corpus (`rounding_ninth_decimal.json`); here its check must accept it.
#[test]
fn regression_rounding_at_the_ninth_decimal() {
    let bytes = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fuzz_corpus/corrections/rounding_ninth_decimal.json"
    ))
    .unwrap();
    let v = (super::targets::CORRECTIONS.check)(&bytes);
    assert!(matches!(v, Ok(super::engine::Verdict::Accepted)), "{v:?}");
}

/// An uncompressed MCAP chunk whose inner record is longer than the chunk: mcap 0.26's
/// linear reader subtracts the record's length from the chunk's remaining bytes and
/// overflows (a panic with overflow checks). The joint-state reader catches it as an
/// error of the file (`data/import/mcap_states.rs`, `read_into`).
#[test]
fn regression_mcap_chunk_record_longer_than_chunk_is_an_error() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/import/fuzz_mcap_chunk_underflow.mcap");
    let bytes = std::fs::read(path).unwrap();
    let names = [
        "left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2",
    ];
    let e = urdfcal::data::import::JointStates::read_mcap(
        &bytes,
        "f.mcap",
        &names,
        &Default::default(),
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("f.mcap: not a readable MCAP file"), "{e}");
}
