//! The catalogue's `compensate` cases: targets files written into the fixture folder,
//! bad flags, a report for another URDF, an unreachable target (exit 3, nothing
//! written).

use super::{case, Case};
use std::path::Path;

const JOINTS: &str = "left_s0,left_s1,left_e0,left_e1,left_w0,left_w1,left_w2";

/// Writes the targets files into the fixture folder `d`.
pub fn add_files(d: &Path) {
    let w = |n: &str, t: String| std::fs::write(d.join(n), t).unwrap();
    let pts = "target,x,y,z\npick,0.55,0.45,0.20\nplace,0.60,0.15,0.10\n";
    w("t_pts.csv", pts.to_string());
    w("t_far.csv", format!("{pts}far,3,0,0\n"));
    w(
        "t_joints.csv",
        format!("{JOINTS}\n0.1,-0.3,0.2,1.2,0.1,0.4,0\n"),
    );
    w(
        "t_both.csv",
        format!("{JOINTS},x,y,z\n0.1,-0.3,0.2,1.2,0.1,0.4,0,0.5,0.4,0.2\n"),
    );
    w("t_nox.csv", "target,a,b\np,1,2\n".into());
    w("t_noqw.csv", "x,y,z,qx,qy,qz\n0.5,0.4,0.2,0,0,0\n".into());
    w(
        "t_quat.csv",
        "x,y,z,qx,qy,qz,qw\n0.5,0.4,0.2,0,0,0,2\n".into(),
    );
    w("t_mm.csv", "x,y,z\n550,450,200\n".into());
    w("t_text.csv", "x,y,z\n0.5,abc,0.2\n".into());
    w("t_header.csv", "x,y,z\n".into());
    w("t_noname.csv", "target,x,y,z\n,0.5,0.4,0.2\n".into());
    w(
        "t_bigq.csv",
        format!("{JOINTS}\n0.1,-0.3,0.2,1e308,0.1,0.4,0\n"),
    );
}

pub fn compensate() -> Vec<Case> {
    let c = "compensate --urdf nominal.urdf --tip left_wrist --report r.json --targets";
    vec![
        case("point targets", &format!("{c} t_pts.csv --out cmd.csv"), 0, &[])
            .stdout(&["pick", "place", "2 reached", "wrote cmd.csv"]),
        case("joint targets", &format!("{c} t_joints.csv --json"), 0, &[])
            .stdout(&["\"n_refused\": 0", "\"kind\": \"joints\""]),
        case(
            "an unreachable target",
            &format!("{c} t_far.csv --out cmd.csv"),
            3,
            &[
                "1 of 3 targets of t_far.csv cannot be reached",
                "target 'far' (line 4)",
                "out of reach",
                "cmd.csv not written",
            ],
        ),
        case(
            "no targets file",
            &format!("{c} missing.csv"),
            2,
            &["missing.csv"],
        ),
        case(
            "--out over --targets",
            &format!("{c} t_pts.csv --out t_pts.csv"),
            2,
            &["--out", "--targets"],
        ),
        case(
            "--out over --report",
            &format!("{c} t_pts.csv --out r.json"),
            2,
            &["--out", "--report"],
        ),
        case(
            "joint columns and x,y,z",
            &format!("{c} t_both.csv"),
            2,
            &["t_both.csv", "both joint columns and x,y,z"],
        ),
        case(
            "neither joints nor x,y,z",
            &format!("{c} t_nox.csv"),
            2,
            &["t_nox.csv", "missing column 'x'", "hint:"],
        ),
        case(
            "a quaternion without qw",
            &format!("{c} t_noqw.csv"),
            2,
            &["t_noqw.csv", "missing column 'qw'"],
        ),
        case(
            "a quaternion of norm 2",
            &format!("{c} t_quat.csv"),
            2,
            &["t_quat.csv:2", "norm 2"],
        ),
        case(
            "millimetres",
            &format!("{c} t_mm.csv"),
            2,
            &["t_mm.csv:2", "millimetres", "divide by 1000"],
        ),
        case(
            "millimetres with --units mm",
            &format!("{c} t_mm.csv --units mm"),
            0,
            &[],
        ),
        case(
            "a word for a number",
            &format!("{c} t_text.csv"),
            2,
            &["t_text.csv:2", "column 'y'", "abc"],
        ),
        case(
            "a header only",
            &format!("{c} t_header.csv"),
            2,
            &["t_header.csv", "no data rows"],
        ),
        case(
            "an empty target name",
            &format!("{c} t_noname.csv"),
            2,
            &["t_noname.csv:2", "empty target name"],
        ),
        case(
            "a joint value of 1e308",
            &format!("{c} t_bigq.csv"),
            2,
            &["t_bigq.csv:2", "1e308"],
        ),
        case(
            "--tolerance-mm 0",
            &format!("{c} t_pts.csv --tolerance-mm 0"),
            2,
            &["--tolerance-mm 0", "must be positive"],
        ),
        case(
            "--tolerance-mrad NaN",
            &format!("{c} t_pts.csv --tolerance-mrad nan"),
            2,
            &["--tolerance-mrad NaN", "must be positive"],
        ),
        case(
            "--orientation on points",
            &format!("{c} t_pts.csv --orientation"),
            2,
            &["--orientation applies to joint targets only"],
        ),
        case(
            "--frame elsewhere",
            &format!("{c} t_pts.csv --frame world"),
            2,
            &["--frame", "world"],
        ),
        case(
            "a named --tool",
            &format!("{c} t_pts.csv --tool A=0,0,0.1"),
            2,
            &["--tool A=", "named tool point"],
        ),
        case(
            "the report of another URDF",
            "compensate --tip left_wrist --report r.json --targets t_pts.csv",
            2,
            &[
                "r.json",
                "fingerprints differ",
                "hint: pass the nominal --urdf the report was made for",
            ],
        ),
        case(
            "not a report",
            "compensate --urdf nominal.urdf --tip left_wrist --report t_pts.csv --targets t_pts.csv",
            2,
            &["t_pts.csv"],
        ),
    ]
}
