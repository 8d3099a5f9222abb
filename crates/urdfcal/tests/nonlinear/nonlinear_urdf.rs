//! Joint offsets end up in the written URDF: `Chain::origins` turns a revolute joint's
//! offset into a rotation of its origin about the axis (a prismatic one into a shift
//! along it), so the patched file, re-parsed, with zero offsets has the forward
//! kinematics of the estimate.
use crate::nonlinear_common::*;
use urdfcal::calibrate::identifiability;
use urdfcal::model::Chain;
use urdfcal::params::Group;
use urdfcal::urdf::write::{patch, OriginEdit};
use urdfcal::urdf::Urdf;

fn round_trip(
    urdf: &Urdf,
    base: &str,
    tip: &str,
    groups: &[Group],
    seed: u64,
) -> (f64, Vec<String>) {
    let chain = Chain::new(urdf, base, tip).unwrap();
    let nominal = chain.nominal_params(v3(0.03, -0.02, 0.1));
    let opts = lm_options(groups, false);
    let probe = sim(
        robot_with_truth(urdf, chain.clone(), nominal.clone(), nominal.clone()),
        0.0,
        100,
        seed,
    );
    let sel = identifiability(&chain, &nominal, &probe.identify, &[], &opts).unwrap();
    let truth = perturbed(&chain, &nominal, &sel.kept, 0.005, 0.03, seed + 1);
    let s = sim(
        robot_with_truth(urdf, chain.clone(), nominal.clone(), truth.clone()),
        0.0,
        100,
        seed + 2,
    );
    let cal = run(&s, &opts);
    let lay = chain.layout();
    let offsets: Vec<String> = (0..chain.dof())
        .filter(|&j| cal.estimated.contains(&lay.offset(j)))
        .map(|j| chain.joints()[j].name.clone())
        .collect();
    let (w, name) = worst(&chain, &cal.params, &truth, &cal.estimated);
    assert!(w < 1e-9, "{name}: {w:e}");
    // Write, re-parse, and compare with zero offsets.
    let edits: Vec<OriginEdit> = chain
        .origins(cal.params.as_slice())
        .into_iter()
        .map(|(joint, origin)| OriginEdit { joint, origin })
        .collect();
    let text = patch(urdf, &edits).unwrap();
    let written = Urdf::parse(&text, "calibrated.urdf").unwrap();
    let rebuilt = Chain::new(&written, base, tip).unwrap();
    let t = lay.tool();
    let mut p = rebuilt.nominal_params(v3(cal.params[t], cal.params[t + 1], cal.params[t + 2]));
    for j in 0..chain.dof() {
        assert_eq!(p[lay.offset(j)], 0.0);
    }
    for k in 0..6 {
        p[lay.base_xyz() + k] = cal.params[lay.base_xyz() + k];
    }
    let (ka, kb) = (
        chain.kinematics(cal.params.as_slice()),
        rebuilt.kinematics(p.as_slice()),
    );
    let mut worst_fk: f64 = 0.0;
    for i in 0..s.validate.len() {
        let q = s.validate.joints(i);
        worst_fk = worst_fk.max((ka.tool_position(q) - kb.tool_position(q)).norm());
        let (a, b) = (ka.world_from_tip(q), kb.world_from_tip(q));
        worst_fk = worst_fk.max(a.rotation.angle_to(&b.rotation));
    }
    (worst_fk, offsets)
}

#[test]
fn revolute_offsets_are_written_as_origin_rotations() {
    let (fk, offsets) = round_trip(
        &Urdf::baxter(),
        "base",
        "left_hand_link",
        &[Group::Orientations, Group::Offsets, Group::Tool],
        10,
    );
    // The last joint's offset turns the tool point about its axis: the free tool point
    // absorbs it, so six of the seven offsets are estimated.
    assert_eq!(offsets.len(), 6);
    assert!(!offsets.contains(&"left_w2".to_string()));
    // The file holds 9 decimals: rpy within 5e-10 rad, a metre of arm.
    assert!(fk < 1e-8, "{fk:e}");
}

#[test]
fn prismatic_offset_is_written_as_an_origin_shift() {
    let (fk, offsets) = round_trip(
        &test_robot(),
        "world",
        "tool_link",
        &[Group::Offsets, Group::Tool],
        20,
    );
    // j1 ... j5 (j6's offset turns the tool point: fixed); j3 is the prismatic one.
    assert_eq!(offsets, ["j1", "j2", "j3", "j4", "j5"]);
    assert!(fk < 1e-8, "{fk:e}");
}
