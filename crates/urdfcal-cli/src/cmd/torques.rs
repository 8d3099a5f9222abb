//! `urdfcal torques`: gravity torques (generalized gravity) of joint vectors from a CSV
//! file, from the URDF's `<inertial>` masses.

use crate::common::{write_or_stdout, CliError, CliResult, Files};
use nalgebra::Vector3;
use std::path::PathBuf;
use urdfcal::model::gravity::{MassModel, Payload};
use urdfcal::model::Motion;

/// Most link names listed in a warning.
const MAX_LISTED: usize = 12;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    q: crate::cmd::joints_args::JointsArgs,
    /// Gravity in the base link frame, m/s².
    #[arg(long, value_name = "X,Y,Z", default_value = "0,0,-9.81",
          value_parser = crate::common::parse_vec3, allow_hyphen_values = true)]
    gravity: [f64; 3],
    /// Payload: a point mass of KG kilograms at the tool point (--tool), or at X,Y,Z
    /// (metres, tip link frame), e.g. `2.5` or `2.5@0,0,0.1`.
    #[arg(long, value_name = "KG[@X,Y,Z]", value_parser = parse_payload)]
    payload: Option<(f64, Option<[f64; 3]>)>,
    /// Output CSV (default: standard output): one column per movable chain joint, named
    /// after it, the torque that holds the pose (N·m; N for prismatic joints).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

/// `KG` or `KG@X,Y,Z`.
pub(crate) fn parse_payload(s: &str) -> Result<(f64, Option<[f64; 3]>), String> {
    let (kg, at) = match s.split_once('@') {
        Some((kg, at)) => (kg, Some(at)),
        None => (s, None),
    };
    let mass = kg
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|m| m.is_finite() && *m >= 0.0)
        .ok_or_else(|| {
            format!("'{kg}' is not a mass in kg (a finite number >= 0); expected KG or KG@X,Y,Z")
        })?;
    let point =
        match at {
            None => None,
            Some(at) => Some(crate::common::parse_tool(at).map_err(|e| {
                format!("the point after '@' (X,Y,Z in the tip frame, metres): {e}")
            })?),
        };
    Ok((mass, point))
}

fn listed(names: &[String]) -> String {
    let mut s: Vec<String> = names.iter().take(MAX_LISTED).cloned().collect();
    if names.len() > MAX_LISTED {
        s.push(format!("and {} more", names.len() - MAX_LISTED));
    }
    s.join(", ")
}

pub fn run(a: Args) -> CliResult {
    Files::new()
        .input("--urdf", a.q.robot.urdf.as_deref())
        .input("--joints", Some(&a.q.joints))
        .output("--out", a.out.as_deref())
        .check()?;
    let (r, set) = a.q.load()?;
    let model = MassModel::new(&r.urdf, &r.chain).map_err(|e| CliError::input(e.to_string()))?;
    let file = &r.urdf.file_name;
    if !model.massless_links().is_empty() {
        eprintln!(
            "warning: {file}: {} link(s) carried by the chain's joints have no <inertial> and \
             count as massless: {}",
            model.massless_links().len(),
            listed(model.massless_links())
        );
    }
    if model.masses().iter().all(|m| m.mass == 0.0) && a.payload.is_none() {
        eprintln!(
            "warning: {file}: no mass hangs on the chain {} -> {}: every torque is 0",
            r.chain.base_link(),
            r.chain.tip_link()
        );
    }
    if !model.held_joints().is_empty() {
        let held: Vec<String> = model
            .held_joints()
            .iter()
            .map(|(n, k)| format!("{n} ({})", k.as_str()))
            .collect();
        eprintln!(
            "note: joints off the chain that it carries are held at 0: {}",
            listed(&held)
        );
    }
    let payload = a.payload.map(|(mass, point)| Payload {
        mass,
        point: point.map(Vector3::from),
    });
    let params = r.chain.nominal_params(a.q.tool.single()?);
    let mut g = model
        .at(
            &r.chain,
            params.as_slice(),
            Vector3::from(a.gravity),
            payload,
        )
        .map_err(|e| CliError::input(e.to_string()))?;
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(r.chain.joint_names())
        .map_err(anyhow::Error::from)?;
    let mut tau = vec![0.0; r.chain.dof()];
    for i in 0..set.len() {
        g.torques(set.joints(i), &mut tau);
        // -0.0 (a joint that carries nothing, a vertical axis) is written as 0.0.
        let rec: Vec<String> = tau.iter().map(|v| format!("{:?}", v + 0.0)).collect();
        w.write_record(&rec).map_err(anyhow::Error::from)?;
    }
    let bytes = w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?;
    if r.chain
        .joints()
        .iter()
        .any(|j| j.motion == Motion::Prismatic)
    {
        eprintln!("note: prismatic joints' columns are forces (N)");
    }
    write_or_stdout(a.out.as_deref(), &bytes)
}
