//! `urdfcal plan`: the joint vectors to measure (D-optimal or O4 over random
//! candidates), or with `--sweeps` the axis method's schedule.

use crate::common::{choices, write_one, CliError, CliResult, Files, RobotArgs, ToolArgs};
use std::path::PathBuf;
use urdfcal::calibrate::{CalibrateOptions, Method};
use urdfcal::plan::{
    draw_poses, plan, plan_ranges, summarize, sweep_schedule, write_joints, write_schedule,
    Criterion, PlanOptions,
};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    tool: ToolArgs,
    /// Poses to plan.
    #[arg(long, value_name = "N")]
    poses: Option<usize>,
    /// Parameter groups the poses should identify (positions, orientations, offsets,
    /// base, tool).
    #[arg(long, value_name = "GROUPS", default_value = super::calibrate::DEFAULT_GROUPS)]
    params: String,
    /// Random candidate joint vectors the poses are chosen from.
    #[arg(long, value_name = "M", default_value_t = 2000)]
    candidates: usize,
    /// Keep the tool point inside this box (base frame, metres).
    #[arg(
        long = "box",
        value_name = "XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX",
        allow_hyphen_values = true
    )]
    bounds: Option<String>,
    /// Distance kept from every joint limit, radians.
    #[arg(long, value_name = "RAD", default_value_t = 0.0)]
    limit_margin: f64,
    /// Seed of the candidates.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Design criterion.
    #[arg(long, default_value = "d", value_parser = choices(&Criterion::ALL, Criterion::as_str, Criterion::description))]
    criterion: Criterion,
    /// Measurement σ per axis in millimetres, for the printed bound.
    #[arg(long, default_value_t = 1.0)]
    sigma_mm: f64,
    /// Write the axis method's sweep schedule instead (one revolute joint at a time).
    #[arg(long)]
    sweeps: bool,
    /// --sweeps: points per sweep.
    #[arg(long, default_value_t = 60)]
    sweep_points: usize,
    /// --sweeps: step between points, degrees.
    #[arg(long, default_value_t = 1.0)]
    sweep_step_deg: f64,
    /// Output CSV: the joint columns (`fk --joints` reads it); with --sweeps a `joint`
    /// column naming the moving joint first.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
}

fn parse_box(s: &str) -> CliResult<[f64; 6]> {
    let v: Vec<f64> = s
        .split(',')
        .map(|p| p.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect::<Option<Vec<f64>>>()
        .filter(|v| v.len() == 6)
        .ok_or_else(|| {
            CliError::with_hint(
                format!("--box: expected six finite numbers, got '{s}'"),
                "--box XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX in metres, e.g. --box 0.3,-0.5,-0.2,1.0,0.8,0.6",
            )
        })?;
    let b = [v[0], v[1], v[2], v[3], v[4], v[5]];
    if let Some(k) = (0..3).find(|&k| b[k] >= b[k + 3]) {
        return Err(CliError::with_hint(
            format!(
                "--box: the {} range [{}, {}] is empty",
                ["x", "y", "z"][k],
                b[k],
                b[k + 3]
            ),
            "give the minima first, then the maxima",
        ));
    }
    Ok(b)
}

pub fn run(a: Args) -> CliResult {
    Files::new()
        .input("--urdf", a.robot.urdf.as_deref())
        .output("--out", Some(&a.out))
        .check()?;
    let r = a.robot.load()?;
    let chain = &r.chain;
    let nominal = chain.nominal_params(a.tool.single()?);
    if !(a.limit_margin.is_finite() && a.limit_margin >= 0.0) {
        return Err(CliError::with_hint(
            format!(
                "--limit-margin must be a non-negative number of radians, got {}",
                a.limit_margin
            ),
            "e.g. --limit-margin 0.05",
        ));
    }
    let mut bytes = Vec::new();
    if a.sweeps {
        if !(a.sweep_step_deg.is_finite() && a.sweep_step_deg > 0.0) {
            return Err(CliError::input(format!(
                "--sweep-step-deg must be positive, got {}",
                a.sweep_step_deg
            )));
        }
        let schedule = sweep_schedule(
            chain,
            a.sweep_points,
            a.sweep_step_deg.to_radians(),
            a.limit_margin,
        )?;
        write_schedule(&mut bytes, &schedule).map_err(anyhow::Error::from)?;
        println!(
            "{} sweeps of {} points ({} deg apart), {} rows",
            schedule.len(),
            a.sweep_points,
            a.sweep_step_deg,
            schedule.iter().map(|(_, s)| s.len()).sum::<usize>()
        );
    } else {
        let n = a.poses.ok_or_else(|| {
            CliError::with_hint(
                "plan: --poses N is required (or --sweeps)",
                "e.g. --poses 40",
            )
        })?;
        let sigma = crate::checks::sigma_mm("--sigma-mm", a.sigma_mm)?;
        let groups: Result<Vec<urdfcal::params::Group>, _> =
            a.params.split(',').map(|g| g.trim().parse()).collect();
        let mut cal = CalibrateOptions {
            method: Method::Lm,
            sigma_m: if sigma > 0.0 { sigma } else { 1e-3 },
            ..CalibrateOptions::default()
        };
        cal.nonlinear.groups = groups.map_err(|e| {
            CliError::with_hint(
                format!("--params: {e}"),
                "e.g. --params positions,orientations,tool",
            )
        })?;
        let opts = PlanOptions {
            poses: n,
            candidates: a.candidates,
            bounds: a.bounds.as_deref().map(parse_box).transpose()?,
            limit_margin_rad: a.limit_margin,
            seed: a.seed,
            criterion: a.criterion,
            ..PlanOptions::default()
        };
        let p = plan(chain, &nominal, &opts, &cal)?;
        let ranges = plan_ranges(chain, a.limit_margin)?;
        let random = draw_poses(chain, &nominal, &ranges, opts.bounds.as_ref(), n, a.seed, 1)?;
        let bound_sigma = cal.sigma_m;
        println!(
            "{} poses planned ({}) from {} candidates for {} identifiable parameters; \
             criterion {:.4} after greedy, {:.4} after {} exchange passes ({} swaps)",
            n,
            a.criterion.as_str(),
            p.candidates.len(),
            p.kept.len(),
            p.greedy_criterion,
            p.criterion,
            p.passes,
            p.swaps
        );
        println!(
            "bound: predicted validation error vs truth on the candidate poses, sigma {:.3} mm",
            bound_sigma * 1e3
        );
        println!(
            "{:<16} {:>6} {:>10} {:>10} {:>12} {:>10}",
            "design", "poses", "log det", "O4", "condition", "bound mm"
        );
        let mut planned_bound = f64::NAN;
        for (name, design) in [
            ("planned", &p.poses),
            ("random", &random),
            ("all candidates", &p.candidates),
        ] {
            let s = summarize(chain, &nominal, &p, design, &p.candidates, bound_sigma);
            let b = s.bound_m.unwrap_or(f64::NAN);
            if name == "planned" {
                planned_bound = b;
            }
            println!(
                "{:<16} {:>6} {:>10.3} {:>10.4} {:>12.1} {:>10.4}{}",
                name,
                s.poses,
                s.log_det,
                s.o4,
                s.condition,
                b * 1e3,
                if name == "planned" {
                    String::new()
                } else {
                    format!("  (planned/this {:.3})", planned_bound / b)
                }
            );
        }
        write_joints(&mut bytes, &p.poses).map_err(anyhow::Error::from)?;
    }
    write_one(&a.out, &bytes)
}
