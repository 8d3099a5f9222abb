//! `urdfcal fk`: forward kinematics of joint vectors from a CSV file.

use crate::common::{write_or_stdout, CliResult, Files, RobotArgs, ToolArgs};
use crate::input::{read_joints, InputArgs};
use nalgebra::{UnitQuaternion, Vector3};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    tool: ToolArgs,
    /// CSV with a header naming the chain's joints (radians; any column order).
    #[arg(long, value_name = "Q.csv")]
    joints: PathBuf,
    #[command(flatten)]
    input: InputArgs,
    /// Output CSV (default: standard output): x,y,z (metres, tool point in the base
    /// frame), qx,qy,qz,qw (tip frame orientation, w >= 0).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    #[command(flatten)]
    compliance: crate::cmd::compliance::ApplyComplianceArgs,
}

pub fn run(a: Args) -> CliResult {
    Files::new()
        .input("--urdf", a.robot.urdf.as_deref())
        .input("--joints", Some(&a.joints))
        .input("--compliance", a.compliance.compliance.as_deref())
        .output("--out", a.out.as_deref())
        .check()?;
    let r = a.robot.load()?;
    let read = a.input.options(Some(&r.chain))?;
    let set = read_joints(&a.joints, "--joints", &r.chain, &read)?;
    let mut params = r.chain.nominal_params(a.tool.point());
    // With --compliance: the joint vectors as the joints stand under gravity.
    let set =
        crate::cmd::compliance::deflect(&a.compliance, None, &r.urdf, &r.chain, &mut params, set)?;
    let kin = r.chain.kinematics(params.as_slice());
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["x", "y", "z", "qx", "qy", "qz", "qw"])
        .map_err(anyhow::Error::from)?;
    for i in 0..set.len() {
        let q = set.joints(i);
        let tip = kin.world_from_tip(q);
        let p: Vector3<f64> = kin.tool_position(q);
        let mut quat: UnitQuaternion<f64> = tip.rotation;
        if quat.w < 0.0 {
            quat = UnitQuaternion::new_unchecked(-quat.into_inner());
        }
        let c = quat.coords; // (i, j, k, w)
        let rec: Vec<String> = [p.x, p.y, p.z, c[0], c[1], c[2], c[3]]
            .iter()
            .map(|v| format!("{v:?}"))
            .collect();
        w.write_record(&rec).map_err(anyhow::Error::from)?;
    }
    let bytes = w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?;
    write_or_stdout(a.out.as_deref(), &bytes)
}
