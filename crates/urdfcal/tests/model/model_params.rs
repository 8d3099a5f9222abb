//! The parameter registry: names, groups, units, and group names.
use crate::common::*;
use urdfcal::model::Chain;
use urdfcal::params::{Group, ParamKind, Registry, Unit};

#[test]
fn baxter_registry_names_and_slots() {
    let chain = Chain::new(&baxter_by_hand(), "base", "left_hand_link").unwrap();
    let reg = Registry::new(&chain);
    assert_eq!(reg.len(), 66);
    let names = reg.names();
    assert_eq!(
        &names[..7],
        [
            "left_s0.origin.x",
            "left_s0.origin.y",
            "left_s0.origin.z",
            "left_s0.dphi.x",
            "left_s0.dphi.y",
            "left_s0.dphi.z",
            "left_s0.offset",
        ]
    );
    assert_eq!(
        &names[49..58],
        [
            "base.x", "base.y", "base.z", "base.rx", "base.ry", "base.rz", "tool.x", "tool.y",
            "tool.z",
        ]
    );
    assert_eq!(names[58], "left_s0.compliance");
    assert_eq!(names[65], "payload.mass");
    let l = chain.layout();
    assert_eq!(reg.index_of("left_e1.dphi.z"), Some(l.dphi(3) + 2));
    assert_eq!(reg.index_of("left_w2.offset"), Some(l.offset(6)));
    assert_eq!(reg.index_of("base.rx"), Some(l.base_rot()));
    assert_eq!(reg.index_of("tool.z"), Some(l.tool() + 2));
    assert_eq!(reg.index_of("left_e1.dphi.w"), None);
    for (i, p) in reg.params.iter().enumerate() {
        assert_eq!(reg.index_of_kind(p.kind), i);
        assert_eq!(reg.index_of(&p.name), Some(i));
        assert_eq!(p.group, p.kind.group());
        let expected_unit = match p.kind {
            ParamKind::Dphi { .. } | ParamKind::Offset { .. } | ParamKind::BaseRot { .. } => {
                Unit::Radian
            }
            ParamKind::Compliance { .. } => Unit::RadianPerNewtonMetre,
            ParamKind::PayloadMass => Unit::Kilogram,
            _ => Unit::Metre,
        };
        assert_eq!(p.unit, expected_unit, "{}", p.name);
    }
    assert_eq!(
        reg.params[l.dphi(3) + 2].kind,
        ParamKind::Dphi { joint: 3, axis: 2 }
    );
}

#[test]
fn groups_select_ascending_slots() {
    let chain = Chain::new(&baxter_by_hand(), "base", "left_hand_link").unwrap();
    let reg = Registry::new(&chain);
    let l = chain.layout();
    let positions = reg.groups(&[Group::Positions]);
    assert_eq!(positions.len(), 21);
    assert!(positions.iter().all(|&i| i % 7 < 3 && i < 49));
    assert_eq!(
        reg.groups(&[Group::Offsets]),
        (0..7).map(|j| l.offset(j)).collect::<Vec<_>>()
    );
    assert_eq!(reg.groups(&[Group::Orientations]).len(), 21);
    assert_eq!(reg.groups(&[Group::Base]), (49..55).collect::<Vec<_>>());
    let both = reg.groups(&[Group::Tool, Group::Positions]);
    let mut expected = positions.clone();
    expected.extend(55..58);
    assert_eq!(both, expected);
    assert_eq!(reg.groups(&Group::ALL), (0..58).collect::<Vec<_>>());
    assert!(reg.groups(&[]).is_empty());
}

#[test]
fn prismatic_offsets_are_in_metres() {
    let chain = Chain::new(&odd_robot(), "world", "tip").unwrap();
    let reg = Registry::new(&chain);
    let i = reg.index_of("j3.offset").unwrap();
    assert_eq!(reg.params[i].unit, Unit::Metre);
    assert_eq!(
        reg.params[reg.index_of("j4.offset").unwrap()].unit,
        Unit::Radian
    );
}

#[test]
fn group_names_parse_and_errors_list_the_valid_ones() {
    for g in Group::ALL {
        assert_eq!(g.as_str().parse::<Group>().unwrap(), g);
        assert_eq!(g.to_string(), g.as_str());
    }
    assert_eq!(" Positions ".parse::<Group>().unwrap(), Group::Positions);
    let err = "position".parse::<Group>().unwrap_err().to_string();
    assert!(err.contains("'position'"), "{err}");
    for name in ["positions", "orientations", "offsets", "base", "tool"] {
        assert!(err.contains(name), "{err}");
    }
}
