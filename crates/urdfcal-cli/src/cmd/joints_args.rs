//! The arguments of the commands that evaluate the chain at the joint vectors of a CSV
//! file (`fk`, `torques`): the arm, its tool point, `--joints` and the input mapping
//! (each command keeps its own `--out`, whose help differs).

use crate::common::{CliResult, Robot, RobotArgs, ToolArgs};
use crate::input::{read_joints, InputArgs};
use std::path::PathBuf;
use urdfcal::data::PoseSet;

/// `--urdf/--base/--tip`, `--tool`, `--joints` and the input mapping, flattened into one
/// command's arguments.
#[derive(clap::Args)]
pub struct JointsArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    #[command(flatten)]
    pub tool: ToolArgs,
    /// CSV with a header naming the chain's joints (radians; any column order).
    #[arg(long, value_name = "Q.csv")]
    pub joints: PathBuf,
    #[command(flatten)]
    pub input: InputArgs,
}

impl JointsArgs {
    /// The robot, and the joint vectors of `--joints` read through the input mapping
    /// (after the caller's check of the files).
    pub fn load(&self) -> CliResult<(Robot, PoseSet)> {
        let r = self.robot.load()?;
        let read = self.input.options(Some(&r.chain))?;
        let set = read_joints(&self.joints, "--joints", &r.chain, &read)?;
        Ok((r, set))
    }
}
