//! Inputs as they come: the mapping flags shared by `calibrate`, `validate`, `compare`,
//! `axes` and `fk` ([`InputArgs`], turned into the library's
//! [`urdfcal::data::ReadOptions`]), `--axis-sigma-mm` ([`AxisArgs`]), and the readers
//! that print the limits warning once per file.

use crate::common::{note_ignored, CliError, CliResult};
use std::path::Path;
use urdfcal::axis::AxisFitOptions;
use urdfcal::data::{Coupling, MappingError, PoseSet, ReadOptions, SweepSet};
use urdfcal::model::Chain;

/// `--columns`, `--joint-map`, `--angles`, `--units`, `--couple`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct InputArgs {
    /// Measured columns under other names, urdfcal-name=file-name: e.g.
    /// `x=x1,y=y1,z=z1,sigma=s` (names: x, y, z, sigma, x_true, y_true, z_true; for sweeps
    /// joint, target).
    #[arg(long, value_name = "NAME=COL,...")]
    pub columns: Option<String>,
    /// URDF joint names from the file's column names, urdf-joint=file-column: e.g.
    /// `joint_1=j1,joint_2=j2`. Unmapped joints are read under their own names.
    #[arg(long, value_name = "JOINT=COL,...")]
    pub joint_map: Option<String>,
    /// Unit of the revolute joints' values in the input files: rad or deg.
    #[arg(long, value_name = "UNIT", default_value = "rad")]
    pub angles: String,
    /// Unit of positions, sigma and prismatic joint values in the input files: m or mm
    /// (outputs stay SI).
    #[arg(long, value_name = "UNIT", default_value = "m")]
    pub units: String,
    /// A URDF joint's value as a sum or difference of the file's columns, e.g.
    /// `joint_3=j3+j2` or `joint_3=j3-j2` (more terms allowed); repeat the flag for
    /// several couplings. A coupled joint needs no --joint-map entry.
    #[arg(long, value_name = "JOINT=COL+COL", allow_hyphen_values = true)]
    pub couple: Vec<String>,
}

/// The command-line flag of a library mapping option.
fn flag(option: &str) -> &'static str {
    match option {
        "columns" => "--columns",
        "joint_map" => "--joint-map",
        "couple" => "--couple",
        "angles" => "--angles",
        "units" => "--units",
        _ => "--columns",
    }
}

fn mapping_error(e: MappingError) -> CliError {
    let example = match e.option {
        "columns" => "e.g. --columns x=x1,y=y1,z=z1,sigma=s",
        "joint_map" => "e.g. --joint-map joint_1=j1,joint_2=j2",
        "couple" => "e.g. --couple joint_3=j3+j2",
        "angles" => "--angles rad or --angles deg",
        _ => "--units m or --units mm",
    };
    CliError::with_hint(
        format!("{} '{}': {}", flag(e.option), e.entry, e.message),
        example,
    )
}

impl InputArgs {
    /// The library's read options; `chain` (when known) gives the prismatic joints,
    /// whose values are lengths.
    pub fn options(&self, chain: Option<&Chain>) -> CliResult<ReadOptions> {
        let mut o = ReadOptions {
            angles: self.angles.parse().map_err(mapping_error)?,
            lengths: self.units.parse().map_err(mapping_error)?,
            ..ReadOptions::default()
        };
        if let Some(c) = &self.columns {
            o.columns = ReadOptions::parse_columns(c).map_err(mapping_error)?;
        }
        if let Some(j) = &self.joint_map {
            o.joint_map = ReadOptions::parse_joint_map(j).map_err(mapping_error)?;
        }
        for c in &self.couple {
            o.couplings
                .push(c.parse::<Coupling>().map_err(mapping_error)?);
        }
        Ok(match chain {
            Some(c) => o.for_chain(c),
            None => o,
        })
    }
}

/// A library mapping error on a file as a CLI error naming the flag.
/// `e` with its hint naming the flag that gave the file (`... (the file of --poses)`).
pub fn at_flag(flag: &str, e: CliError) -> CliError {
    match e {
        CliError::Input {
            message,
            hint: Some(h),
        } => CliError::Input {
            message,
            hint: Some(format!("{h} (in the file of {flag})")),
        },
        e => e,
    }
}

pub fn data_error(e: urdfcal::data::DataError) -> CliError {
    use urdfcal::data::DataError;
    match e {
        DataError::Mapping {
            file,
            option,
            entry,
            message,
        } => CliError::with_hint(
            format!("{file}: {} '{entry}': {message}", flag(option)),
            format!(
                "each mapping of {} is urdfcal-name=file-name: the name before '=' is \
                 urdfcal's (a URDF joint, or x, y, z, sigma, ...), the one after it the \
                 file's column",
                flag(option)
            ),
        ),
        DataError::JointValue {
            file,
            line,
            joint,
            message,
            hint: Some(hint),
        } => CliError::with_hint(format!("{file}:{line}: joint '{joint}': {message}"), hint),
        e => CliError::from(e),
    }
}

/// Prints the joint-limits warning of a file, if any.
fn warn_limits(r: &urdfcal::data::JointRangeReport) {
    if !r.is_empty() {
        eprintln!("warning: {r}");
    }
}

/// What every poses or joints file gets once read: the note of its ignored columns, the
/// check of its joint values and the joint-limits warning.
fn checked(p: PoseSet, flag: &str, chain: &Chain) -> CliResult<PoseSet> {
    note_ignored(p.file(), p.ignored_columns());
    crate::checks::joint_values(&p, flag)?;
    warn_limits(
        &p.check_limits(chain)
            .map_err(|e| at_flag(flag, data_error(e)))?,
    );
    Ok(p)
}

/// Reads a poses file (with positions) through the mapping; notes the ignored columns
/// and warns about joint values beyond the URDF limits.
pub fn read_poses(
    path: &Path,
    flag: &str,
    chain: &Chain,
    opts: &ReadOptions,
) -> CliResult<PoseSet> {
    let names = chain.joint_names();
    let p =
        PoseSet::from_path_with(path, &names, opts).map_err(|e| at_flag(flag, data_error(e)))?;
    checked(p, flag, chain)
}

/// Reads the joint values of a file (for `fk`) through the mapping.
pub fn read_joints(
    path: &Path,
    flag: &str,
    chain: &Chain,
    opts: &ReadOptions,
) -> CliResult<PoseSet> {
    let names = chain.joint_names();
    let p = PoseSet::joints_from_path_with(path, &names, opts)
        .map_err(|e| at_flag(flag, data_error(e)))?;
    checked(p, flag, chain)
}

/// Reads a sweeps file through the mapping (with the chain's joints when known).
pub fn read_sweeps(
    path: &Path,
    flag: &str,
    chain: Option<&Chain>,
    opts: &ReadOptions,
) -> CliResult<SweepSet> {
    let names: Option<Vec<&str>> = chain.map(|c| c.joint_names());
    let s = SweepSet::from_path_with(path, names.as_deref(), opts)
        .map_err(|e| at_flag(flag, data_error(e)))?;
    note_ignored(&s.file, &s.ignored_columns);
    crate::checks::sweep_joint_values(&s, flag)?;
    if let Some(c) = chain {
        warn_limits(
            &s.check_limits(c)
                .map_err(|e| at_flag(flag, data_error(e)))?,
        );
    }
    Ok(s)
}

/// `--axis-sigma-mm`: the plane-fit noise of the axis method.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct AxisArgs {
    /// Noise σ per coordinate of the sweeps' points, millimetres, for the plane and
    /// circle fits of the axis method. Default: estimated from each sweep's distances
    /// to its plane (which needs at least 4 points per sweep).
    #[arg(long, value_name = "MM")]
    pub axis_sigma_mm: Option<f64>,
}

impl AxisArgs {
    /// Sets `opts.sigma` (metres) from the flag.
    pub fn apply(&self, opts: &mut AxisFitOptions) -> CliResult {
        if let Some(s) = self.axis_sigma_mm {
            if !(s.is_finite() && s > 0.0 && s <= 1000.0) {
                return Err(CliError::input(format!(
                    "--axis-sigma-mm must be positive and at most 1000 mm, got {s}"
                )));
            }
            opts.sigma = Some(s * 1e-3);
        }
        Ok(())
    }
}

/// Prints each skipped sweep group as a warning.
pub fn warn_skipped(skipped: &[urdfcal::axis::SkippedSweep], file: &str) {
    for s in skipped {
        eprintln!("warning: {file}: {s}; the other sweeps are used");
    }
}
