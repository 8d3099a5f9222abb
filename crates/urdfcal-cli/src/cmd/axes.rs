//! `urdfcal axes`: fit the joint axes of a sweeps file (the screw-axis method); with a
//! URDF, also the joint origins' rpy they imply.

use crate::common::{choices, CliResult, RobotArgs};
use crate::input::{read_sweeps, warn_skipped, AxisArgs, InputArgs};
use crate::table::Table;
use serde_json::json;
use std::path::PathBuf;
use urdfcal::axis::{fit_each_sweep, measure_axes, AxisFitOptions, PlaneMethod};

#[derive(clap::Args)]
pub struct Args {
    /// Sweeps CSV: `joint`, the joint columns, `x,y,z` (metres), optional `target`.
    #[arg(long, value_name = "S.csv")]
    sweeps: PathBuf,
    /// Also convert the axes to URDF rpy along this robot's chain (--base/--tip).
    #[command(flatten)]
    robot: RobotArgs,
    /// Plane fit.
    #[arg(long, default_value = "tls", value_parser = choices(&PlaneMethod::ALL, PlaneMethod::as_str, PlaneMethod::description))]
    plane_fit: PlaneMethod,
    #[command(flatten)]
    axis: AxisArgs,
    #[command(flatten)]
    input: InputArgs,
    /// Print JSON instead of tables.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> CliResult {
    let mut opts = AxisFitOptions {
        plane_method: a.plane_fit,
        ..AxisFitOptions::default()
    };
    a.axis.apply(&mut opts)?;
    let with_urdf = a.robot.urdf.is_some() || a.robot.base.is_some() || a.robot.tip.is_some();
    let robot = if with_urdf {
        Some(a.robot.load()?)
    } else {
        None
    };
    let chain = robot.as_ref().map(|r| &r.chain);
    let read = a.input.options(chain)?;
    let set = read_sweeps(&a.sweeps, "--sweeps", chain, &read)?;
    // Unusable groups are skipped (a warning each), the others fitted.
    let (fitted, skipped) = fit_each_sweep(&set, &opts)?;
    warn_skipped(&skipped, &set.file);
    let rows: Vec<_> = fitted
        .into_iter()
        .map(|(k, fit)| (&set.sweeps[k], fit))
        .collect();
    let rpy = match &robot {
        None => None,
        Some(r) => {
            let mut params = r.chain.nominal_params(nalgebra::Vector3::zeros());
            measure_axes(&r.chain, &mut params, &set, &opts)?;
            Some(r.chain.origins(params.as_slice()))
        }
    };
    let rpy_of = |joint: &str| {
        rpy.as_ref()
            .and_then(|o| o.iter().find(|(n, _)| n == joint).map(|(_, o)| o.rpy))
    };
    if a.json {
        let out: Vec<_> = rows
            .iter()
            .map(|(s, f)| {
                json!({
                    "joint": s.joint,
                    "target": s.target,
                    "n_points": f.n_points,
                    "direction": f.direction.as_slice(),
                    "point_on_axis": [f.point_on_axis.x, f.point_on_axis.y, f.point_on_axis.z],
                    "radius_m": f.radius,
                    "flatness_m": f.flatness,
                    "fit_rms_m": f.fit_rms,
                    "circle_rms_m": f.circle_rms,
                    "sweep_rad": f.sweep,
                    "direction_std_rad": f.covariance.trace().max(0.0).sqrt(),
                    "warnings": f.warnings,
                    "rpy": rpy_of(&s.joint).map(|v| [v.x, v.y, v.z]),
                })
            })
            .collect();
        println!("{}", serde_json::to_string_pretty(&out).expect("json"));
        return Ok(());
    }
    let mut header = vec![
        "joint",
        "target",
        "n",
        "axis x",
        "axis y",
        "axis z",
        "point on axis [mm]",
        "radius [mm]",
        "fit rms [mm]",
        "flatness [mm]",
        "std [mrad]",
    ];
    if rpy.is_some() {
        header.extend(["r [rad]", "p [rad]", "y [rad]"]);
    }
    let mut t = Table::new(header);
    for (s, f) in &rows {
        let mut row = vec![
            s.joint.clone(),
            s.target.clone().unwrap_or_else(|| "-".into()),
            f.n_points.to_string(),
            format!("{:.5}", f.direction.x),
            format!("{:.5}", f.direction.y),
            format!("{:.5}", f.direction.z),
            format!(
                "{:.2} {:.2} {:.2}",
                f.point_on_axis.x * 1e3,
                f.point_on_axis.y * 1e3,
                f.point_on_axis.z * 1e3
            ),
            format!("{:.3}", f.radius * 1e3),
            format!("{:.4}", f.fit_rms * 1e3),
            format!("{:.4}", f.flatness * 1e3),
            format!("{:.3}", f.covariance.trace().max(0.0).sqrt() * 1e3),
        ];
        if let Some(v) = rpy_of(&s.joint) {
            row.extend([
                format!("{:.5}", v.x),
                format!("{:.5}", v.y),
                format!("{:.5}", v.z),
            ]);
        }
        t.row(row);
    }
    print!("{}", t.render());
    for (s, f) in &rows {
        for w in &f.warnings {
            eprintln!(
                "warning: {}: the sweep of '{}'{}: {w}",
                set.file,
                s.joint,
                s.target
                    .as_deref()
                    .map(|t| format!(" (target '{t}')"))
                    .unwrap_or_default()
            );
        }
    }
    Ok(())
}
