//! Files as they come ([`ReadOptions`]): other column and joint names, degrees,
//! millimetres, coupled joints; joint values against the URDF limits. Each mapped file
//! is compared with the SI file it was made from (here, by formatting the same numbers
//! in other units), value by value.

use std::f64::consts::PI;
use urdfcal::data::{
    AngleUnit, Coupling, DataError, LengthUnit, PoseSet, ReadOptions, SweepSet, LIMIT_TOLERANCE_RAD,
};
use urdfcal::model::Chain;
use urdfcal::urdf::Urdf;

/// Revolute `a` (limits ±1), continuous `b`, prismatic `c` (-0.1..0.2 m), revolute `d`
/// (limits ±2.5).
const URDF: &str = r#"<robot name="r">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/>
  <joint name="a" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="b" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.2 0 0"/><axis xyz="0 1 0"/></joint>
  <joint name="c" type="prismatic"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.1 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.2" effort="1" velocity="1"/></joint>
  <joint name="d" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0 0 0.1"/><axis xyz="1 0 0"/>
    <limit lower="-2.5" upper="2.5" effort="1" velocity="1"/></joint>
</robot>"#;

fn chain() -> Chain {
    let u = Urdf::parse(URDF, "r.urdf").unwrap();
    Chain::new(&u, "base", "l4").unwrap()
}

const NAMES: [&str; 4] = ["a", "b", "c", "d"];

/// Rows of (a, b, c, d, x, y, z, sigma) in SI, with b beyond ±2π (continuous).
fn rows() -> Vec<[f64; 8]> {
    (0..7)
        .map(|k| {
            let t = f64::from(k);
            [
                -0.9 + 0.3 * t,
                -7.0 + 2.3 * t,
                -0.05 + 0.03 * t,
                2.0 - 0.6 * t,
                0.41 + 0.01 * t,
                -0.2 * t,
                1.3 - 0.1 * t,
                1e-4 * (1.0 + t),
            ]
        })
        .collect()
}

fn si_text() -> String {
    let mut s = String::from("a,b,c,d,x,y,z,sigma\n");
    for r in rows() {
        let cells: Vec<String> = r.iter().map(|v| format!("{v:?}")).collect();
        s += &(cells.join(",") + "\n");
    }
    s
}

fn read_with(text: &str, opts: &ReadOptions) -> Result<PoseSet, DataError> {
    PoseSet::read_with(text.as_bytes(), "p.csv", &NAMES, opts)
}

fn assert_close(a: &PoseSet, b: &PoseSet) {
    assert_eq!(a.len(), b.len());
    let rel = |x: f64, y: f64| (x - y).abs() <= 1e-15 * x.abs().max(y.abs()).max(1e-300);
    for (x, y) in a.q().iter().zip(b.q()) {
        assert!(rel(*x, *y), "{x} vs {y}");
    }
    for (x, y) in a.measured().iter().zip(b.measured()) {
        for k in 0..3 {
            assert!(rel(x[k], y[k]), "{x} vs {y}");
        }
    }
    for (x, y) in a.sigma().unwrap().iter().zip(b.sigma().unwrap()) {
        assert!(rel(*x, *y), "{x} vs {y}");
    }
}

#[test]
fn millimetres_degrees_and_other_names_read_as_the_si_file() {
    let chain = chain();
    let si = read_with(&si_text(), &ReadOptions::default()).unwrap();
    // Columns j1..j4 (d first), x1,y1,z1,s; revolute joints in degrees, the prismatic
    // joint and the positions in millimetres; one extra column.
    let mut text = String::from("j4,j1,j2,j3,x1,y1,z1,s,stamp\n");
    for r in rows() {
        let cells = [
            r[3] * 180.0 / PI,
            r[0] * 180.0 / PI,
            r[1] * 180.0 / PI,
            r[2] * 1e3,
            r[4] * 1e3,
            r[5] * 1e3,
            r[6] * 1e3,
            r[7] * 1e3,
            7.0,
        ];
        let cells: Vec<String> = cells.iter().map(|v| format!("{v:?}")).collect();
        text += &(cells.join(",") + "\n");
    }
    let opts = ReadOptions {
        columns: ReadOptions::parse_columns("x=x1,y=y1,z=z1,sigma=s").unwrap(),
        joint_map: ReadOptions::parse_joint_map("a=j1,b=j2,c=j3,d=j4").unwrap(),
        angles: AngleUnit::Deg,
        lengths: LengthUnit::Mm,
        ..Default::default()
    }
    .for_chain(&chain);
    assert_eq!(opts.linear_joints, vec!["c".to_string()]);
    let mapped = read_with(&text, &opts).unwrap();
    assert_close(&mapped, &si);
    assert_eq!(mapped.ignored_columns(), ["stamp".to_string()]);
    // Without `for_chain`, the prismatic joint would be read as an angle: not the same.
    let wrong = ReadOptions {
        linear_joints: vec![],
        ..opts
    };
    let w = read_with(&text, &wrong).unwrap();
    assert!((w.joints(0)[2] - si.joints(0)[2]).abs() > 0.1);
}

#[test]
fn a_coupled_joint_round_trips() {
    // A controller reporting d relative to a (d_file = d - a), and one reporting the
    // negative (m = a - d): both give the URDF's d back.
    let si = read_with(&si_text(), &ReadOptions::default()).unwrap();
    let mut text = String::from("a,b,c,d_rel,m,x,y,z,sigma\n");
    for r in rows() {
        let cells = [
            r[0],
            r[1],
            r[2],
            r[3] - r[0],
            r[0] - r[3],
            r[4],
            r[5],
            r[6],
            r[7],
        ];
        let cells: Vec<String> = cells.iter().map(|v| format!("{v:?}")).collect();
        text += &(cells.join(",") + "\n");
    }
    for c in ["d=d_rel+a", "d=a+d_rel", "d=a-m", "d=-m+a"] {
        let opts = ReadOptions {
            couplings: vec![c.parse::<Coupling>().unwrap()],
            ..Default::default()
        };
        let p = read_with(&text, &opts).unwrap();
        for i in 0..p.len() {
            assert!((p.joints(i)[3] - si.joints(i)[3]).abs() < 1e-15, "{c}");
            assert_eq!(&p.joints(i)[..3], &si.joints(i)[..3]);
        }
        // The unused column of the other form is ignored.
        assert_eq!(p.ignored_columns().len(), 1, "{c}");
    }
}

#[test]
fn a_bad_mapping_names_the_option_and_the_closest_name() {
    let text = si_text().replace("a,b,c,d,x", "j1,b,c,d,x");
    let map = |m: &str| ReadOptions {
        joint_map: ReadOptions::parse_joint_map(m).unwrap(),
        ..Default::default()
    };
    // A column the file lacks.
    let e = read_with(&text, &map("a=j11")).unwrap_err().to_string();
    assert!(
        e.starts_with("p.csv: joint_map 'a=j11': the file has no column 'j11'")
            && e.contains("did you mean 'j1'"),
        "{e}"
    );
    // A joint the URDF lacks.
    let e = read_with(&text, &map("aa=j1")).unwrap_err().to_string();
    assert!(
        e.contains("joint_map 'aa=j1': the chain has no joint 'aa'") && e.contains("'a'"),
        "{e}"
    );
    // Without a mapping, the missing column's hint suggests one.
    let e = read_with(&text, &ReadOptions::default()).unwrap_err();
    let DataError::MissingColumn { column, hint, .. } = e else {
        panic!("{e}")
    };
    assert_eq!(column, "a");
    assert!(hint.unwrap().contains("a=j1"));
    // A measured column under a name the file lacks, and a coupling term.
    let cols = ReadOptions {
        columns: ReadOptions::parse_columns("sigma=sigm").unwrap(),
        ..Default::default()
    };
    let e = read_with(&si_text(), &cols).unwrap_err().to_string();
    assert!(
        e.contains("columns 'sigma=sigm'") && e.contains("did you mean 'sigma'"),
        "{e}"
    );
    let couple = ReadOptions {
        couplings: vec!["d=d+aa".parse().unwrap()],
        ..Default::default()
    };
    let e = read_with(&si_text(), &couple).unwrap_err().to_string();
    assert!(
        e.contains("couple 'd=d+aa'") && e.contains("no column 'aa'"),
        "{e}"
    );
}

#[test]
fn values_beyond_the_limits_are_counted_and_degrees_are_refused() {
    let chain = chain();
    let p = read_with(&si_text(), &ReadOptions::default()).unwrap();
    let r = p.check_limits(&chain).unwrap();
    // a: -0.9..0.9 inside ±1; b continuous (beyond ±2π, not checked); c: -0.05..0.13
    // inside; d: 2.0, 1.4, ... -1.6: inside ±2.5.
    assert!(r.is_empty(), "{r}");
    // Rows beyond by more than the tolerance count; rows within it do not.
    let text = si_text();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for (k, v) in [
        (1, 1.0 + 2.0 * LIMIT_TOLERANCE_RAD),
        (2, 1.0 + 0.5 * LIMIT_TOLERANCE_RAD),
        (3, -1.5),
    ] {
        let mut cells: Vec<String> = lines[k].split(',').map(str::to_string).collect();
        cells[0] = format!("{v}");
        lines[k] = cells.join(",");
    }
    let p = read_with(&(lines.join("\n") + "\n"), &ReadOptions::default()).unwrap();
    let r = p.check_limits(&chain).unwrap();
    assert_eq!(r.excess.len(), 1);
    let e = &r.excess[0];
    assert_eq!(
        (e.joint.as_str(), e.count, e.worst, e.worst_line),
        ("a", 2, -1.5, 4)
    );
    let m = r.to_string();
    assert!(
        m.contains("a in 2 of 7 rows") && m.contains("line 4"),
        "{m}"
    );
    // The SI file read as if it were degrees is fine; degrees read as radians are not.
    let mut deg = String::from("a,b,c,d,x,y,z,sigma\n");
    for r in rows() {
        let mut c: Vec<String> = r.iter().map(|v| format!("{v:?}")).collect();
        c[3] = format!("{:?}", r[3].to_degrees());
        deg += &(c.join(",") + "\n");
    }
    let p = read_with(&deg, &ReadOptions::default()).unwrap();
    let e = p.check_limits(&chain).unwrap_err();
    let DataError::JointValue {
        line, joint, hint, ..
    } = &e
    else {
        panic!("{e}")
    };
    assert_eq!((*line, joint.as_str()), (2, "d"));
    assert_eq!(hint.as_deref(), Some("angles in degrees? use --angles deg"));
    let opts = ReadOptions {
        angles: AngleUnit::Deg,
        ..Default::default()
    }
    .for_chain(&chain);
    // With --angles deg every revolute column is converted, so a..b come out tiny, and d
    // right.
    let p = read_with(&deg, &opts).unwrap();
    assert!((p.joints(0)[3] - 2.0).abs() < 1e-15);
    assert!(p.check_limits(&chain).is_ok());
}

#[test]
fn sweeps_take_the_same_options() {
    let chain = chain();
    let text = "joint,j1,b,c,d,x1,y1,z1\nj1,0,0,10,0,1000,0,0\nj1,10,0,10,0,985,174,0\n";
    let opts = ReadOptions {
        columns: ReadOptions::parse_columns("x=x1,y=y1,z=z1").unwrap(),
        joint_map: ReadOptions::parse_joint_map("a=j1").unwrap(),
        angles: AngleUnit::Deg,
        lengths: LengthUnit::Mm,
        ..Default::default()
    }
    .for_chain(&chain);
    let s = SweepSet::read_with(text.as_bytes(), "s.csv", Some(&NAMES), &opts).unwrap();
    assert_eq!(s.sweeps[0].joint, "a");
    assert!((s.sweeps[0].angles[1] - 10f64.to_radians()).abs() < 1e-15);
    assert!((s.sweeps[0].q[2] - 0.01).abs() < 1e-15);
    assert!((s.sweeps[0].points[1].y - 0.174).abs() < 1e-15);
    assert!(s.check_limits(&chain).unwrap().is_empty());
}
