//! `urdfcal fk`: forward kinematics of joint vectors from a CSV file.

use crate::common::{write_or_stdout, CliResult, Files};
use nalgebra::{UnitQuaternion, Vector3};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    q: crate::cmd::joints_args::JointsArgs,
    /// Output CSV (default: standard output): x,y,z (metres, tool point in the base
    /// frame), qx,qy,qz,qw (tip frame orientation, w >= 0); with named tool points
    /// (`--tool A=X,Y,Z --tool B=X,Y,Z`) x_A,y_A,z_A,x_B,... instead of x,y,z.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    #[command(flatten)]
    compliance: crate::cmd::compliance::ApplyComplianceArgs,
}

pub fn run(a: Args) -> CliResult {
    Files::new()
        .input("--urdf", a.q.robot.urdf.as_deref())
        .input("--joints", Some(&a.q.joints))
        .input("--compliance", a.compliance.compliance.as_deref())
        .output("--out", a.out.as_deref())
        .check()?;
    let (r, set) = a.q.load()?;
    // Named tool points (`--tool A=X,Y,Z --tool B=...`, several targets): the columns
    // x_A,y_A,z_A,x_B,... instead of x,y,z, in the order given.
    let names: Vec<String> =
        a.q.tool
            .tool
            .iter()
            .filter_map(|t| t.name.clone())
            .collect();
    let (chain, mut params) = if names.is_empty() {
        let c = r.chain.clone();
        let p = c.nominal_params(a.q.tool.single()?);
        (c, p)
    } else {
        let c = r.chain.with_targets(&names);
        let p = c.nominal_params_targets(&a.q.tool.for_targets(&names)?);
        (c, p)
    };
    // With --compliance: the joint vectors as the joints stand under gravity.
    let set =
        crate::cmd::compliance::deflect(&a.compliance, None, &r.urdf, &chain, &mut params, set)?;
    let kin = chain.kinematics(params.as_slice());
    let mut header: Vec<String> = if names.is_empty() {
        vec!["x".into(), "y".into(), "z".into()]
    } else {
        names
            .iter()
            .flat_map(|n| ["x", "y", "z"].map(|a| format!("{a}_{n}")))
            .collect()
    };
    header.extend(["qx", "qy", "qz", "qw"].map(String::from));
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&header).map_err(anyhow::Error::from)?;
    for i in 0..set.len() {
        let q = set.joints(i);
        let tip = kin.world_from_tip(q);
        let mut rec: Vec<String> = Vec::with_capacity(header.len());
        for k in 0..names.len().max(1) {
            let p: Vector3<f64> = kin.target_position(q, k);
            rec.extend([p.x, p.y, p.z].iter().map(|v| format!("{v:?}")));
        }
        let mut quat: UnitQuaternion<f64> = tip.rotation;
        if quat.w < 0.0 {
            quat = UnitQuaternion::new_unchecked(-quat.into_inner());
        }
        let c = quat.coords; // (i, j, k, w)
        rec.extend([c[0], c[1], c[2], c[3]].iter().map(|v| format!("{v:?}")));
        w.write_record(&rec).map_err(anyhow::Error::from)?;
    }
    let bytes = w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?;
    write_or_stdout(a.out.as_deref(), &bytes)
}
