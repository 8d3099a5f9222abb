//! Data errors reach the user: `calibrate` exits 2 with a message that names the file,
//! line, column or joint, and a hint where the fix is known.

use crate::fixture::{col, rows, write_rows, Sim};
use crate::helpers::*;
use predicates::prelude::*;
use predicates::str::contains;

/// `calibrate` on the simulated robot with extra arguments; output into the folder.
fn calibrate(sim: &Sim, args: &[&str]) -> assert_cmd::assert::Assert {
    urdfcal()
        .arg("calibrate")
        .args(sim.robot())
        .args(args)
        .arg("--out")
        .arg(sim.path("out.urdf"))
        .assert()
}

fn edited_poses(sim: &Sim, name: &str, edit: impl FnOnce(&mut Vec<Vec<String>>)) -> String {
    let mut r = rows(&sim.path("identify.csv"));
    edit(&mut r);
    write_rows(&sim.path(name), &r);
    sim.s(name)
}

#[test]
fn missing_joint_column() {
    let sim = Sim::new(&[]);
    let p = edited_poses(&sim, "p.csv", |r| {
        let c = col(r, "left_e1");
        for row in r.iter_mut() {
            row.remove(c);
        }
    });
    calibrate(&sim, &["--method", "lsq", "--poses", &p])
        .code(2)
        .stderr(contains("p.csv: missing column 'left_e1'"))
        .stderr(contains(
            "left_s0, left_s1, left_e0, left_e1, left_w0, left_w1, left_w2",
        ));
    assert!(!sim.path("out.urdf").exists(), "nothing written on error");
}

#[test]
fn nan_cell_names_line_and_column() {
    let sim = Sim::new(&[]);
    let p = edited_poses(&sim, "p.csv", |r| {
        let c = col(r, "y");
        r[4][c] = "NaN".into();
    });
    // Row 4 after the header is file line 5.
    calibrate(&sim, &["--method", "lsq", "--poses", &p])
        .code(2)
        .stderr(contains(
            "p.csv:5: column 'y': 'NaN' is not a finite number",
        ));
}

#[test]
fn too_few_poses_says_how_many() {
    let sim = Sim::new(&[]);
    // 5 poses: 15 equations for 17 parameters.
    let p = edited_poses(&sim, "p5.csv", |r| r.truncate(6));
    for method in ["lsq", "kf"] {
        calibrate(&sim, &["--method", method, "--poses", &p])
            .code(2)
            .stderr(contains(
                "p5.csv: 5 poses give 15 equations for 17 parameters: at least 6 poses are needed",
            ));
    }
    // 6 poses (18 equations) are the minimum the tool accepts: the problem is then
    // determined (with one equation to spare), and the fit follows the noise.
    let p = edited_poses(&sim, "p6.csv", |r| r.truncate(7));
    calibrate(&sim, &["--method", "lsq", "--poses", &p]).success();
}

#[test]
fn millimetres_instead_of_metres() {
    let sim = Sim::new(&[]);
    let p = edited_poses(&sim, "mm.csv", |r| {
        let cs = [col(r, "x"), col(r, "y"), col(r, "z")];
        for row in r.iter_mut().skip(1) {
            for &c in &cs {
                row[c] = (row[c].parse::<f64>().unwrap() * 1e3).to_string();
            }
        }
    });
    calibrate(&sim, &["--method", "lsq", "--poses", &p])
        .code(2)
        .stderr(contains("mm.csv:2: column 'x'"))
        .stderr(contains("millimetres"))
        // The fix on the `hint:` line the exit-code paragraph of the README promises.
        .stderr(contains("\nhint: divide by 1000"));
}

#[test]
fn a_sweep_in_which_another_joint_moves() {
    let sim = Sim::new(&[]);
    let mut r = rows(&sim.path("sweeps.csv"));
    let c = col(&r, "left_e1");
    // Line 12 is the 11th point of the s0 sweep.
    assert_eq!(r[11][0], "left_s0");
    r[11][c] = "0.01".into();
    write_rows(&sim.path("s.csv"), &r);
    calibrate(
        &sim,
        &[
            "--poses",
            &sim.s("identify.csv"),
            "--sweeps",
            &sim.s("s.csv"),
        ],
    )
    // The group is skipped with a warning naming it and why; the others are used.
    .success()
    .stderr(contains("warning: "))
    .stderr(contains(
        "the sweep of 'left_s0' (lines 2..61, 60 points) is skipped",
    ))
    .stderr(contains(
        "joint 'left_e1' moved from 0 (line 2) to 0.01 (line 12): only the swept joint may move",
    ))
    .stderr(contains("the other sweeps are used"));
}

#[test]
fn a_sweep_with_collinear_points() {
    let sim = Sim::new(&[]);
    let mut r = rows(&sim.path("sweeps.csv"));
    let (x, y, z) = (col(&r, "x"), col(&r, "y"), col(&r, "z"));
    let mut k = 0.0;
    for row in r.iter_mut().skip(1).filter(|row| row[0] == "left_w1") {
        row[x] = format!("{}", 0.4 + 0.001 * k);
        row[y] = format!("{}", 0.1 - 0.002 * k);
        row[z] = format!("{}", 0.3 + 0.0005 * k);
        k += 1.0;
    }
    write_rows(&sim.path("s.csv"), &r);
    calibrate(
        &sim,
        &[
            "--poses",
            &sim.s("identify.csv"),
            "--sweeps",
            &sim.s("s.csv"),
        ],
    )
    .success()
    .stderr(contains("the sweep of 'left_w1' (lines").and(contains("collinear")));
    urdfcal()
        .args(["axes", "--sweeps"])
        .arg(sim.path("s.csv"))
        .assert()
        .success()
        .stderr(
            contains("the sweep of 'left_w1' (lines")
                .and(contains("is skipped: the 60 points are collinear")),
        );
}

#[test]
fn axis_without_sweeps_has_a_hint() {
    let sim = Sim::new(&[]);
    for method in ["axis", "axis+kf"] {
        calibrate(
            &sim,
            &["--method", method, "--poses", &sim.s("identify.csv")],
        )
        .code(2)
        .stderr(contains(format!("error: method '{method}' needs sweeps")))
        .stderr(contains("hint: pass --sweeps S.csv"));
    }
    calibrate(&sim, &["--method", "kf"])
        .code(2)
        .stderr(contains("needs measured poses").and(contains("hint: pass --poses")));
}

#[test]
fn the_default_method_is_lm_with_the_sweeps_as_axis_priors() {
    let sim = Sim::new(&[]);
    let a = calibrate(
        &sim,
        &[
            "--json",
            "--poses",
            &sim.s("identify.csv"),
            "--sweeps",
            &sim.s("sweeps.csv"),
        ],
    )
    .success();
    let v = json_of(&a);
    assert_eq!(v["method"], "lm");
    assert_eq!(v["sweeps"].as_array().unwrap().len(), 7);
    assert_eq!(v["lm"]["axis_priors"].as_array().unwrap().len(), 7);
    assert!(v["kf"].is_null());
    let a = calibrate(&sim, &["--json", "--poses", &sim.s("identify.csv")]).success();
    let v = json_of(&a);
    assert_eq!(v["method"], "lm");
    assert!(v["sweeps"].as_array().unwrap().is_empty());
    assert!(v["lm"]["axis_priors"].as_array().unwrap().is_empty());
    // positions, orientations and the tool point; no base (the data are in the base
    // frame) and no offsets.
    let groups: std::collections::BTreeSet<&str> = v["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["estimated"] == true)
        .map(|p| p["group"].as_str().unwrap())
        .collect();
    assert_eq!(
        groups.into_iter().collect::<Vec<_>>(),
        ["orientations", "positions", "tool"]
    );
    assert_eq!(v["frame_check"]["another_frame"], false);
    // The paper's two-step method by name.
    let a = calibrate(
        &sim,
        &[
            "--json",
            "--method",
            "axis+kf",
            "--poses",
            &sim.s("identify.csv"),
            "--sweeps",
            &sim.s("sweeps.csv"),
        ],
    )
    .success();
    assert_eq!(json_of(&a)["method"], "axis+kf");
}
