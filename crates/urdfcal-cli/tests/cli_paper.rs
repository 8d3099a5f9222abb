//! End-to-end tests of the paper's commands: `params`, `axes`, `simulate`, `calibrate`,
//! `validate`, `demo` (and `apply` reading a calibration report).
//!
//! The built binary runs on simulated data it writes itself (`urdfcal simulate`); the
//! references are the library (parameters in memory, forward kinematics), the files'
//! own contents (CSV columns, URDF lines) and the commands' agreement with each other.

#[path = "cli_core/helpers.rs"]
#[allow(dead_code)]
mod helpers;

#[path = "cli_paper/axes.rs"]
mod axes;
#[path = "cli_paper/calibrate.rs"]
mod calibrate;
#[path = "cli_paper/demo.rs"]
mod demo;
#[path = "cli_paper/errors.rs"]
mod errors;
#[path = "cli_paper/fixture.rs"]
mod fixture;
#[path = "cli_paper/params.rs"]
mod params;
#[path = "cli_paper/relin.rs"]
mod relin;
#[path = "cli_paper/simulate.rs"]
mod simulate;
#[path = "cli_paper/twin.rs"]
mod twin;
#[path = "cli_paper/twin_setup.rs"]
mod twin_setup;
#[path = "cli_paper/twin_study.rs"]
mod twin_study;
