//! The arguments that name the arm and its tool point (`--urdf`, `--base`, `--tip`,
//! `--tool`), shared by the commands that evaluate a calibration on it: `compare`,
//! `validate` and `compensate` (each keeps its own `--report`, whose help differs).

use crate::common::{RobotArgs, ToolArgs};

/// [`RobotArgs`] and [`ToolArgs`], flattened into one command's arguments (the flags,
/// defaults and help texts are theirs).
#[derive(clap::Args)]
pub struct ArmArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    #[command(flatten)]
    pub tool: ToolArgs,
}
