//! End-to-end tests of full identification: `calibrate --method lm|ekf` with `--params`,
//! `--robust`, `--ekf-preset`, base frame registration, `apply`/`validate` re-deriving
//! its outputs, and `compare` and `study` with every method.
//!
//! The built binary runs on data `urdfcal simulate` writes (small sets, 60 + 60 poses,
//! to keep a debug build fast). References: the simulated truth (`x_true` columns,
//! `truth.json`, `actual.urdf`), the URDF text (joint axes and origins read by string
//! search), transforms applied here with nalgebra, the method list of
//! `urdfcal::calibrate::compare::all_methods`, and the commands' agreement with each other.

#[path = "cli_core/helpers.rs"]
#[allow(dead_code)]
mod helpers;

#[path = "cli_paper/fixture.rs"]
#[allow(dead_code)]
mod fixture;

#[path = "cli_full/base.rs"]
mod base;
#[path = "cli_full/common.rs"]
mod common;
#[path = "cli_full/compare.rs"]
mod compare;
#[path = "cli_full/inputs.rs"]
mod inputs;
#[path = "cli_full/lm.rs"]
mod lm;
#[path = "cli_full/refuse.rs"]
mod refuse;
#[path = "cli_full/robust.rs"]
mod robust;
#[path = "cli_full/select.rs"]
mod select;
#[path = "cli_full/study.rs"]
mod study;
