//! Several targets per pose on the command line: `--tool NAME=X,Y,Z` per target, and
//! the chain and nominal parameters of a poses file with a `target` column
//! (`urdfcal::model::targets`).

use crate::common::{CliError, CliResult, ToolArgs};
use nalgebra::Vector3;
use urdfcal::data::PoseSet;
use urdfcal::model::{Chain, Params};

/// One `--tool` value: `X,Y,Z` or `NAME=X,Y,Z`.
#[derive(Debug, Clone, PartialEq)]
pub struct ToolSpec {
    /// The target it belongs to (`None`: the tool point, or the default of targets).
    pub name: Option<String>,
    /// The point in the tip link frame (m).
    pub point: [f64; 3],
}

/// Parses `X,Y,Z` or `NAME=X,Y,Z` (within the plausibility limit).
pub fn parse_tool_spec(s: &str) -> Result<ToolSpec, String> {
    match s.split_once('=') {
        Some((name, v)) => {
            let name = name.trim();
            if name.is_empty() {
                return Err(format!("'{s}': the target name before '=' is empty"));
            }
            Ok(ToolSpec {
                name: Some(name.to_string()),
                point: crate::common::parse_tool(v)?,
            })
        }
        None => Ok(ToolSpec {
            name: None,
            point: crate::common::parse_tool(s)?,
        }),
    }
}

impl ToolArgs {
    /// The one tool point of a command without targets: refuses named tool points
    /// and a repeated unnamed one.
    pub fn single(&self) -> CliResult<Vector3<f64>> {
        self.check_unnamed()?;
        if let Some(t) = self.tool.iter().find(|t| t.name.is_some()) {
            return Err(CliError::with_hint(
                format!(
                    "--tool {}=...: a named tool point is for a poses file with a target column",
                    t.name.as_deref().unwrap_or_default()
                ),
                "give the tool point as --tool X,Y,Z",
            ));
        }
        Ok(self.point())
    }

    fn check_unnamed(&self) -> CliResult {
        if self.tool.iter().filter(|t| t.name.is_none()).count() > 1 {
            return Err(CliError::with_hint(
                "--tool X,Y,Z is given more than once",
                "name each target's tool point: --tool A=X,Y,Z --tool B=X,Y,Z",
            ));
        }
        Ok(())
    }

    /// One tool point per target of `targets` (the single tool point without targets):
    /// the named one, else the unnamed `--tool`, else 0,0,0. A name that is not a
    /// target is refused with the targets.
    pub fn for_targets(&self, targets: &[String]) -> CliResult<Vec<Vector3<f64>>> {
        if targets.is_empty() {
            return Ok(vec![self.single()?]);
        }
        self.check_unnamed()?;
        for t in &self.tool {
            if let Some(n) = &t.name {
                if !targets.contains(n) {
                    return Err(CliError::with_hint(
                        format!("--tool {n}=...: no target '{n}' in the poses file"),
                        format!("its targets: {}", targets.join(", ")),
                    ));
                }
                if self
                    .tool
                    .iter()
                    .filter(|u| u.name.as_ref() == Some(n))
                    .count()
                    > 1
                {
                    return Err(CliError::input(format!(
                        "--tool {n}=... is given more than once"
                    )));
                }
            }
        }
        Ok(targets
            .iter()
            .map(|n| {
                self.tool
                    .iter()
                    .find(|t| t.name.as_ref() == Some(n))
                    .map_or_else(|| self.point(), |t| Vector3::from(t.point))
            })
            .collect())
    }
}

/// The chain with the targets of `poses` (unchanged without), its nominal parameters
/// from `tool`, and every other pose set in `others` renumbered to those targets.
pub fn targeted(
    chain: &Chain,
    tool: &ToolArgs,
    poses: Option<&PoseSet>,
    others: &mut [(&str, &mut PoseSet)],
) -> CliResult<(Chain, Params)> {
    let targets: Vec<String> = poses.map(|p| p.targets().to_vec()).unwrap_or_default();
    let tools = tool.for_targets(&targets)?;
    for (flag, p) in others.iter_mut() {
        p.align_targets(&targets).map_err(|m| {
            CliError::with_hint(
                format!("{flag}: {m}"),
                "the validation poses must measure the same targets as --poses",
            )
        })?;
    }
    let chain = chain.with_targets(&targets);
    let params = chain.nominal_params_targets(&tools);
    Ok((chain, params))
}

/// `simulate`'s options for several targets per pose and 6-D measurements.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct MultiArgs {
    /// Measure several targets at each pose: `A=X,Y,Z,B=X,Y,Z,...` (nominal tool points
    /// in the tip link frame, metres). Each target's true point is its nominal one plus
    /// the scenario's tool error (true minus nominal tool point).
    #[arg(long, value_name = "NAME=X,Y,Z,...", allow_hyphen_values = true)]
    pub targets: Option<String>,
    /// Also measure the tip orientation (qx,qy,qz,qw) with this σ per axis,
    /// milliradians (0: noise-free).
    #[arg(long, value_name = "SIGMA_MRAD")]
    pub orientations: Option<f64>,
    /// With --targets: every N-th pose lacks one target (a file with gaps).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub missing_every: usize,
}

/// Parses `A=X,Y,Z,B=X,Y,Z`: a cell with `=` starts a target.
pub fn parse_targets(s: &str) -> CliResult<Vec<(String, Vector3<f64>)>> {
    let bad = |m: String| {
        CliError::with_hint(
            format!("--targets '{s}': {m}"),
            "give NAME=X,Y,Z for each target, e.g. A=0.02,0,0.1,B=-0.03,0.04,0.08",
        )
    };
    let mut out: Vec<(String, Vec<&str>)> = Vec::new();
    for cell in s.split(',') {
        match cell.split_once('=') {
            Some((n, v)) => out.push((n.trim().to_string(), vec![v])),
            None => match out.last_mut() {
                Some(t) => t.1.push(cell),
                None => return Err(bad("the first cell has no NAME=".into())),
            },
        }
    }
    let mut targets = Vec::new();
    for (name, cells) in out {
        if name.is_empty() {
            return Err(bad("an empty target name".into()));
        }
        if targets.iter().any(|(n, _): &(String, _)| *n == name) {
            return Err(bad(format!("target '{name}' is given twice")));
        }
        let v = crate::common::parse_tool(&cells.join(","))
            .map_err(|m| bad(format!("target '{name}': {m}")))?;
        targets.push((name, Vector3::from(v)));
    }
    if targets.len() < 2 {
        return Err(bad("give at least two targets".into()));
    }
    Ok(targets)
}

impl MultiArgs {
    /// The simulation with its poses measured as these options say (unchanged when
    /// none is given).
    pub fn apply(
        &self,
        mut s: urdfcal::sim::Simulation,
        args: &crate::cmd::simulate::SimArgs,
    ) -> CliResult<urdfcal::sim::Simulation> {
        if self.targets.is_none() && self.orientations.is_none() {
            if self.missing_every > 0 {
                return Err(CliError::input("--missing-every needs --targets"));
            }
            return Ok(s);
        }
        if let Some(t) = self.orientations {
            crate::checks::sigma_mrad("--orientations", t)?;
        }
        if let Some(spec) = &self.targets {
            let targets = parse_targets(spec)?;
            let error = s.robot.true_params.tool() - s.robot.nominal_params.tool();
            let t: Vec<(String, Vector3<f64>, Vector3<f64>)> = targets
                .into_iter()
                .map(|(n, p)| (n, p, p + error))
                .collect();
            s.robot = urdfcal::sim::targets::with_targets(s.robot, &t);
        } else if self.missing_every > 0 {
            return Err(CliError::input("--missing-every needs --targets"));
        }
        let opts = args.options()?;
        let multi = urdfcal::sim::targets::MultiOptions {
            sigma_m: opts.noise_m,
            sigma_rot: self.orientations.map(|m| m * 1e-3),
            missing_every: self.missing_every,
        };
        let truth = s.robot.chain.kinematics(s.robot.true_params.as_slice());
        let sample = |n, stream, file| {
            urdfcal::sim::targets::sample_multi(
                &s.robot.chain,
                &truth,
                n,
                &multi,
                opts.seed,
                stream,
                file,
            )
        };
        let identify = sample(opts.n_identify, 1, "identify.csv");
        let validate = sample(opts.n_validate, 2, "validate.csv");
        s.identify = identify;
        s.validate = validate;
        Ok(s)
    }
}

/// Prints the position errors per target (when `poses` have targets) and the
/// orientation errors (when they carry orientations), mm and mrad.
pub fn print_per_target(
    kin: &urdfcal::model::Kinematics,
    poses: &PoseSet,
    errs: &urdfcal::report::PoseErrors,
) {
    let per = urdfcal::report::per_target(poses, errs);
    if !per.is_empty() {
        let mut t = crate::table::Table::new([
            "target",
            "rows",
            "mean [mm]",
            "max [mm]",
            "rms [mm]",
            "mean vs truth [mm]",
        ]);
        for p in &per {
            let m = p.summary.vs_measured;
            t.row([
                p.target.clone(),
                p.rows.to_string(),
                format!("{:.3}", m.mean_m * 1e3),
                format!("{:.3}", m.max_m * 1e3),
                format!("{:.3}", m.rms_m * 1e3),
                p.summary
                    .vs_truth
                    .map_or("-".into(), |s| format!("{:.3}", s.mean_m * 1e3)),
            ]);
        }
        print!("{}", t.render());
    }
    if let Some(s) = urdfcal::report::orientation_stats(kin, poses) {
        println!(
            "orientation error: mean {:.3} mrad, max {:.3} mrad, rms {:.3} mrad ({} rows)",
            s.mean_m * 1e3,
            s.max_m * 1e3,
            s.rms_m * 1e3,
            s.n
        );
    }
}
