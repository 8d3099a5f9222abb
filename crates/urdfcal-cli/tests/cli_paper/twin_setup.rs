//! What the twin's tests share: simulating the twin into a folder, and a command on its
//! files (the chain to `left_wrist` with the paper's tool point).

use super::helpers::*;
use std::path::Path;

/// `simulate --scenario paper-experiment --out dir` with the further flags `extra`.
pub fn simulate_twin_into(dir: &Path, extra: &[&str]) {
    urdfcal()
        .args(["simulate", "--scenario", "paper-experiment", "--out"])
        .arg(dir)
        .args(extra)
        .assert()
        .success();
}

/// `urdfcal COMMAND` (calibrate, compare) on the twin simulated into `d`: its nominal
/// URDF, the chain to `left_wrist` with the tool 0,0,0.1586, its identification and
/// validation poses.
pub fn on_twin(command: &str, d: &Path) -> assert_cmd::Command {
    let mut c = urdfcal();
    c.arg(command)
        .arg("--urdf")
        .arg(d.join("nominal.urdf"))
        .args(["--tip", "left_wrist", "--tool", "0,0,0.1586", "--poses"])
        .arg(d.join("identify.csv"))
        .arg("--validate")
        .arg(d.join("validate.csv"));
    c
}
