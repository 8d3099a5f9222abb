//! The embedded Baxter URDF parses and carries the source's numbers as written.

// The file writes 1.57079632679 and 0.7854, not the constants: that is what is tested.
#![allow(clippy::approx_constant)]

use urdfcal::urdf::{JointKind, Urdf};

#[test]
fn embedded_baxter_parses_with_the_source_numbers() {
    let b = Urdf::baxter();
    assert_eq!(b.name, "baxter");
    assert_eq!(b.links.len(), 57);
    assert_eq!(b.joints.len(), 56);
    assert_eq!(b.root_links(), vec!["base"]);
    let s1 = b.joint("left_s1").unwrap();
    assert_eq!(s1.kind, JointKind::Revolute);
    // Written as in the source (1.57079632679, not pi/2): the golden data depend on it.
    assert_eq!(s1.origin.rpy.x, -1.57079632679);
    assert_eq!(s1.origin.xyz.z, 0.27035);
    let text = &b.source()[s1.origin_loc.rpy_value().clone().unwrap()];
    assert_eq!(text, "-1.57079632679 0 0");
    let mount = b.joint("left_torso_arm_mount").unwrap();
    assert_eq!(mount.kind, JointKind::Fixed);
    assert_eq!(mount.origin.rpy.z, 0.7854);
    let lim = b.joint("left_e1").unwrap().limit.unwrap();
    assert_eq!((lim.lower, lim.upper), (-0.05, 2.618));
    assert!(b.source().contains("example-robot-data"));
    assert!(!b.source().contains("<mesh"));
}
