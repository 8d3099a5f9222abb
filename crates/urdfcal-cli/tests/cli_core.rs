//! End-to-end tests of `urdfcal info`, `fk` and `apply`, and of every command's outputs
//! (never over an input, `--in-place` backups, all or nothing): the built binary is run
//! on the embedded Baxter, `robots/baxter.urdf`, the library's test robot and simulated
//! data, and its exit code, stdout, stderr and output files are checked.
//!
//! Independent references: the Pinocchio golden forward kinematics
//! (`crates/urdfcal/tests/data/golden_fk_*.json`, see that folder's README) for `fk`,
//! Pinocchio's generalized gravity (`golden_gravity.json`) for `torques`,
//! and the URDF texts themselves (attributes read with plain string search) for `info`
//! and `apply`. Exit codes: 0 success, 2 bad usage or input, 1 internal failure.

#[path = "cli_core/apply.rs"]
mod apply;
#[path = "cli_core/export.rs"]
mod export;
#[path = "cli_core/fk.rs"]
mod fk;
#[path = "cli_core/helpers.rs"]
mod helpers;
#[path = "cli_core/html.rs"]
mod html;
#[path = "cli_core/info.rs"]
mod info;
#[path = "cli_core/outputs.rs"]
mod outputs;
#[path = "cli_core/torques.rs"]
mod torques;

use helpers::*;
use predicates::prelude::*;
use predicates::str::contains;
use std::path::Path;

#[test]
fn help_and_version_exit_0() {
    urdfcal().arg("--help").assert().success().stdout(
        contains("Usage")
            .and(contains("info"))
            .and(contains("apply")),
    );
    for cmd in ["info", "fk", "apply", "torques"] {
        urdfcal()
            .args([cmd, "--help"])
            .assert()
            .success()
            .stdout(contains("Usage").and(contains("--urdf")));
    }
    urdfcal()
        .args(["help", "fk"])
        .assert()
        .success()
        .stdout(contains("--joints"));
    urdfcal()
        .arg("--version")
        .assert()
        .success()
        .stdout(contains("urdfcal"));
}

#[test]
fn bad_usage_exits_2() {
    let cases: &[&[&str]] = &[
        &["--bogus"],
        &[],
        &["frobnicate"],
        &["info", "--bogus"],
        &["fk", "--bogus", "--joints", "q.csv"],
        &["fk"],                               // --joints is required
        &["apply", "--corrections", "c.json"], // --out is required
        &["apply", "--out", "x.urdf", "--bogus"],
        &["info", "--tool", "1,2"],
        &["info", "--tool", "1,2,NaN"],
    ];
    for args in cases {
        let a = urdfcal().args(*args).assert().code(2);
        let err = stderr_of(&a);
        assert!(err.contains("error"), "{args:?}: stderr {err}");
        assert!(
            a.get_output().stdout.is_empty(),
            "{args:?}: stdout not empty"
        );
    }
    urdfcal()
        .args(["info", "--bogus"])
        .assert()
        .code(2)
        .stderr(contains("--bogus"));
    urdfcal()
        .args(["info", "--tool", "1,2"])
        .assert()
        .code(2)
        .stderr(contains("three numbers"));
}

/// The README's poses-file example is a pose of the default chain: `validate` on it
/// (embedded Baxter, `base` -> `left_hand_link`, no tool) finds an error below the
/// example's 6-decimal rounding.
#[test]
fn readme_poses_example_fits_the_default_chain() {
    let readme = text(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md"));
    let section = &readme[readme.find("**Poses CSV**").expect("poses section")..];
    let start = section.find("```csv\n").expect("csv block") + "```csv\n".len();
    let block = &section[start..start + section[start..].find("```").expect("block end")];
    let dir = tempfile::tempdir().unwrap();
    let poses = dir.path().join("example.csv");
    std::fs::write(&poses, block).unwrap();
    let v = json_of(
        &urdfcal()
            .args(["validate", "--json", "--poses"])
            .arg(&poses)
            .assert()
            .success(),
    );
    let err = v["vs_measured"]["max_m"].as_f64().unwrap();
    assert!(
        err < 1e-6,
        "README example is {err} m off the default chain"
    );
}
