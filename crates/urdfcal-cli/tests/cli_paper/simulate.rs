//! `urdfcal simulate`: the six files, against the library's truth and forward
//! kinematics.

use crate::fixture::Sim;
use crate::helpers::*;
use nalgebra::Vector3;
use urdfcal::data::{PoseSet, SweepSet};
use urdfcal::model::Chain;
use urdfcal::params::Registry;
use urdfcal::sim::{paper_robot, simulate, SimOptions};
use urdfcal::urdf::Urdf;

const FILES: [&str; 6] = [
    "actual.urdf",
    "identify.csv",
    "nominal.urdf",
    "sweeps.csv",
    "truth.json",
    "validate.csv",
];

#[test]
fn writes_six_files_that_match_the_library() {
    for (scenario, table1) in [("paper-table3", false), ("paper-table1", true)] {
        let sim = Sim::new(&["--scenario", scenario, "--seed", "4"]);
        assert_eq!(files_in(sim.dir.path()), FILES);
        let stderr = stderr_of(
            &urdfcal()
                .arg("simulate")
                .arg("--out")
                .arg(sim.path("again"))
                .args(["--scenario", scenario, "--seed", "4"])
                .assert()
                .success(),
        );
        assert!(
            stderr.contains(
                "identify.csv (150 poses) validate.csv (150 poses) sweeps.csv (7 sweeps)"
            ),
            "{stderr}"
        );
        // The same simulation in memory.
        let mem = simulate(
            paper_robot(&Urdf::baxter(), table1).unwrap(),
            &SimOptions {
                seed: 4,
                ..SimOptions::default()
            },
        )
        .unwrap();
        let chain = &mem.robot.chain;
        let names = chain.joint_names();
        // identify.csv re-reads with its sigma and truth columns, every digit kept.
        let id = PoseSet::from_path(&sim.path("identify.csv"), &names).unwrap();
        assert_eq!(id.len(), 150);
        assert_eq!(id.sigma(), Some(&[1e-3; 150][..]));
        assert_eq!(id.q(), mem.identify.q());
        assert_eq!(id.measured(), mem.identify.measured());
        assert_eq!(id.truth(), mem.identify.truth());
        let va = PoseSet::from_path(&sim.path("validate.csv"), &names).unwrap();
        assert_eq!(va.measured(), mem.validate.measured());
        let sw = SweepSet::from_path(&sim.path("sweeps.csv"), Some(&names)).unwrap();
        assert_eq!(sw.sweeps.len(), 7);
        for (a, b) in sw.sweeps.iter().zip(&mem.sweeps.sweeps) {
            assert_eq!((&a.joint, &a.q, &a.points), (&b.joint, &b.q, &b.points));
        }
        // truth.json's parameters are the in-memory truth.
        let truth: serde_json::Value =
            serde_json::from_str(&text(&sim.path("truth.json"))).unwrap();
        let reg = Registry::new(chain);
        let params = truth["parameters"].as_object().unwrap();
        assert_eq!(params.len(), reg.len());
        for (p, v) in reg.params.iter().zip(mem.robot.true_params.iter()) {
            assert_eq!(params[&p.name].as_f64().unwrap(), *v, "{}", p.name);
        }
        assert_eq!(truth["tip"], "left_wrist");
        let tool = f64s(&truth["tool"]);
        assert_eq!(tool, [0.0, 0.0, 0.1586]);
        // FK of actual.urdf with its nominal parameters and the true tool point gives
        // the identify.csv truth columns (9-decimal URDF: 1e-8 m).
        let actual = Urdf::from_file(&sim.path("actual.urdf")).unwrap();
        let ac = Chain::new(&actual, "base", "left_wrist").unwrap();
        let kin = ac.kinematics(
            ac.nominal_params(Vector3::new(tool[0], tool[1], tool[2]))
                .as_slice(),
        );
        let mut worst: f64 = 0.0;
        for (i, t) in id.truth().as_ref().unwrap().iter().enumerate() {
            worst = worst.max((kin.tool_position(id.joints(i)) - t).norm());
        }
        assert!(worst < 1e-8, "{scenario}: {worst:e}");
        // ... and the nominal URDF does not (Table 3's errors are millimetres).
        let nominal = Urdf::from_file(&sim.path("nominal.urdf")).unwrap();
        let nc = Chain::new(&nominal, "base", "left_wrist").unwrap();
        let nk = nc.kinematics(
            nc.nominal_params(Vector3::new(tool[0], tool[1], tool[2]))
                .as_slice(),
        );
        let t0 = id.truth().as_ref().unwrap()[0];
        assert!((nk.tool_position(id.joints(0)) - t0).norm() > 1e-3);
        // truth.json's `origins` turn nominal.urdf into actual.urdf, byte for byte.
        let applied = sim.path("applied.urdf");
        urdfcal()
            .arg("apply")
            .arg("--urdf")
            .arg(sim.path("nominal.urdf"))
            .arg("--corrections")
            .arg(sim.path("truth.json"))
            .arg("--out")
            .arg(&applied)
            .assert()
            .success();
        assert!(
            read(&applied) == read(&sim.path("actual.urdf")),
            "{scenario}"
        );
    }
}

#[test]
fn seeds_reproduce_and_differ() {
    let a = Sim::new(&["--seed", "7"]);
    let b = Sim::new(&["--seed", "7"]);
    let c = Sim::new(&["--seed", "8"]);
    for f in FILES {
        assert!(
            read(&a.path(f)) == read(&b.path(f)),
            "{f}: same seed, same bytes"
        );
    }
    for f in ["identify.csv", "validate.csv", "sweeps.csv"] {
        assert!(read(&a.path(f)) != read(&c.path(f)), "{f}: another seed");
    }
    // The paper's truth does not depend on the seed.
    assert!(read(&a.path("actual.urdf")) == read(&c.path("actual.urdf")));
    // The random scenario's truth does.
    let r1 = Sim::new(&["--scenario", "random", "--seed", "1"]);
    let r2 = Sim::new(&["--scenario", "random", "--seed", "2"]);
    assert!(read(&r1.path("actual.urdf")) != read(&r2.path("actual.urdf")));
}
