//! Reading poses files with targets and orientations: round trip, gaps, errors.
use urdfcal::data::{write_poses, PoseSet};

const J: [&str; 2] = ["a", "b"];

fn read(text: &str) -> Result<PoseSet, String> {
    PoseSet::read(text.as_bytes(), "p.csv", &J).map_err(|e| e.to_string())
}

#[test]
fn targets_group_rows_into_poses_with_gaps() {
    let p = read(
        "a,b,x,y,z,target\n\
         0.1,0.2,1,0,0,A\n0.1,0.2,1,1,0,B\n0.1,0.2,1,1,1,C\n\
         0.3,0.4,2,0,0,B\n0.3,0.4,2,1,0,C\n\
         0.5,0.6,3,0,0,A\n",
    )
    .unwrap();
    assert_eq!(p.targets(), &["A", "B", "C"]);
    assert_eq!(p.len(), 6);
    assert_eq!(p.n_poses(), 3);
    assert_eq!(
        (0..6).map(|i| p.target_of(i)).collect::<Vec<_>>(),
        [0, 1, 2, 1, 2, 0]
    );
    assert_eq!(
        (0..6).map(|i| p.pose_of(i)).collect::<Vec<_>>(),
        [0, 0, 0, 1, 1, 2]
    );
    let mut buf = Vec::new();
    write_poses(&mut buf, &p).unwrap();
    assert_eq!(PoseSet::read(buf.as_slice(), "p.csv", &J).unwrap(), p);
}

#[test]
fn pose_column_groups_rows_anywhere_and_checks_their_joints() {
    let p =
        read("pose,a,b,x,y,z,target\n1,0.1,0.2,1,0,0,A\n2,0.3,0.4,1,1,0,A\n1,0.1,0.2,1,1,1,B\n")
            .unwrap();
    assert_eq!(p.n_poses(), 2);
    assert_eq!(p.pose_of(2), 0);
    let e = read("pose,a,b,x,y,z,target\n1,0.1,0.2,1,0,0,A\n1,0.1,0.25,1,1,0,B\n").unwrap_err();
    assert!(
        e.contains("p.csv:3")
            && e.contains("'b'")
            && e.contains("pose '1'")
            && e.contains("line 2"),
        "{e}"
    );
}

#[test]
fn inconsistent_or_repeated_targets_are_refused_with_the_line() {
    let e = read("a,b,x,y,z,target\n0.1,0.2,1,0,0,A\n0.1,0.2000001,1,1,0,B\n").unwrap_err();
    assert!(
        e.contains("p.csv:3") && e.contains("'b'") && e.contains("line 2"),
        "{e}"
    );
    let e = read("a,b,x,y,z,target\n0.1,0.2,1,0,0,A\n0.1,0.2,1,1,0,A\n").unwrap_err();
    assert!(
        e.contains("p.csv:3") && e.contains("'A'") && e.contains("twice"),
        "{e}"
    );
    let e = read("a,b,x,y,z,target\n0.1,0.2,1,0,0,\n").unwrap_err();
    assert!(e.contains("p.csv:2") && e.contains("empty target"), "{e}");
}

#[test]
fn orientations_are_normalised_within_tolerance_and_checked() {
    let p = read("a,b,x,y,z,qx,qy,qz,qw,sigma_rot\n0,0,1,0,0,0,0,0.6,0.8004,0.001\n").unwrap();
    let q = p.orientations().unwrap()[0];
    assert!((q.into_inner().norm() - 1.0).abs() < 1e-15);
    assert_eq!(p.sigma_rot_of(0), Some(0.001));
    let e = read("a,b,x,y,z,qx,qy,qz,qw,sigma_rot\n0,0,1,0,0,0,0,0.6,0.9,0.001\n").unwrap_err();
    assert!(
        e.contains("p.csv:2") && e.contains("qx,qy,qz,qw") && e.contains("norm"),
        "{e}"
    );
    let e = read("a,b,x,y,z,qx,qy,qz,qw,sigma_rot\n0,0,1,0,0,0,0,0,1,2\n").unwrap_err();
    assert!(
        e.contains("p.csv:2") && e.contains("sigma_rot") && e.contains("radians"),
        "{e}"
    );
    let e = read("a,b,x,y,z,qx,qy,qz,qw,sigma_rot\n0,0,1,0,0,0,0,0,1,-0.1\n").unwrap_err();
    assert!(e.contains("sigma_rot"), "{e}");
    let e = read("a,b,x,y,z,qx,qy,qz,qw\n0,0,1,0,0,0,0,0,1\n").unwrap_err();
    assert!(e.contains("sigma_rot"), "{e}");
    let e = read("a,b,x,y,z,qx,qy,qw,sigma_rot\n0,0,1,0,0,0,0,1,0\n").unwrap_err();
    assert!(e.contains("'qz'"), "{e}");
    let e = read("a,b,x,y,z,qx,qy,qz,qw,sigma_rot\n0,0,1,0,0,0,0,x,1,0\n").unwrap_err();
    assert!(e.contains("p.csv:2") && e.contains("'qz'"), "{e}");
}
