//! Measurement files in and out.
//!
//! Two CSV formats (a header row, then one row per measurement; SI units):
//!
//! * **poses** ([`PoseSet`]): one row per pose; the chain's joint names as columns
//!   (radians, or metres for prismatic joints), `x,y,z` (metres, the measured tool point
//!   in the measurement frame), optional `sigma` (metres, per row) and optional
//!   `x_true,y_true,z_true` (the noise-free position, written by the simulator);
//!   optional `target` (with an optional `pose`: several targets per pose) and
//!   `qx,qy,qz,qw,sigma_rot` (the measured tip orientation), see [`extra`].
//! * **sweeps** ([`SweepSet`]): the screw-axis measurement; a `joint` column naming the
//!   joint that moves, the joint columns (the full recorded joint vector), `x,y,z`, and an
//!   optional `target` column naming the reflector when several are measured at once.
//!
//! Columns that are neither joints nor known names are ignored, and listed in
//! [`PoseSet::ignored_columns`] so that the caller can report them once.
//! Readers reject NaN or non-numeric cells (naming the line and column), missing
//! columns, and coordinates that look like millimetres where metres are expected.
//! Files with other column names, joint names, units or coupled joints are read with
//! [`ReadOptions`] ([`mapping`] states the rules); [`check_joint_values`] compares the
//! joint values with the URDF limits.
//!
//! Poses are read into flat arrays (`f64` joint values and coordinates, no per-row
//! allocation): reading a file takes the file's bytes once plus the arrays.

pub mod extra;
pub mod import;
mod limits;
pub mod mapping;
mod poses;
mod sweeps;
mod table;
pub mod target_set;

pub use extra::PoseExtra;
pub use limits::{
    check_joint_values, JointRangeReport, LimitExcess, DEGREES_LIMIT_RAD, LIMIT_TOLERANCE_RAD,
};
pub use mapping::{AngleUnit, Coupling, LengthUnit, MappingError, ReadOptions};
pub use poses::{write_poses, PoseSet};
pub use sweeps::{write_sweeps, Sweep, SweepSet};
pub use target_set::{TargetRows, TargetSet};

/// Largest plausible coordinate, in metres. A measured coordinate beyond this is almost
/// certainly in millimetres.
pub const MAX_PLAUSIBLE_COORDINATE_M: f64 = 20.0;

/// The smallest σ used for weighting (metres): a stated σ of 0 means "noise-free" and
/// is raised to this floor (1 µm), so that noise-free data get finite, equal weights.
pub const SIGMA_FLOOR_M: f64 = 1e-6;

/// `sigma` in `[0, SIGMA_FLOOR_M)` raised to [`SIGMA_FLOOR_M`]; a negative or NaN
/// value is returned as it is, for the callers' checks to refuse.
pub fn sigma_floored(sigma: f64) -> f64 {
    if (0.0..SIGMA_FLOOR_M).contains(&sigma) {
        SIGMA_FLOOR_M
    } else {
        sigma
    }
}

/// A joint moving by more than this (radians or metres) counts as moving.
pub const MOVING_TOLERANCE: f64 = 1e-6;

/// Everything that can be wrong with a measurement file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DataError {
    /// The file cannot be opened or read, or is not valid CSV (e.g. a row with the
    /// wrong number of cells).
    #[error("{file}: {message}")]
    Io {
        /// The file, with `:line` appended when the CSV reader knows the line.
        file: String,
        /// The operating system's or CSV reader's error.
        message: String,
    },
    /// A required column is not in the header.
    #[error("{file}: missing column '{column}'{}", hint_suffix(.hint))]
    MissingColumn {
        /// The file.
        file: String,
        /// Header name of the missing column, e.g. `x` or a joint name.
        column: String,
        /// What the column is for, or how to fix it, when there is something to say.
        hint: Option<String>,
    },
    /// Two header cells have the same name.
    #[error("{file}: column '{column}' appears twice in the header")]
    DuplicateColumn {
        /// The file.
        file: String,
        /// The repeated header name.
        column: String,
    },
    /// One cell is wrong: empty, not a finite number, implausible (millimetres where
    /// metres are expected, a non-positive `sigma`), an unknown joint name, or a joint
    /// other than the swept one moving during a sweep.
    #[error("{file}:{line}: column '{column}': {message}{}", hint_suffix(.hint))]
    BadCell {
        /// The file.
        file: String,
        /// Line of the row in the file (1-based).
        line: usize,
        /// Header name of the cell's column.
        column: String,
        /// What is wrong with the value.
        message: String,
        /// How to fix it, when that is known (e.g. `divide by 1000`).
        hint: Option<String>,
    },
    /// A mapping of [`ReadOptions`] names a column the file lacks, or a joint the chain
    /// lacks.
    #[error("{file}: {option} '{entry}': {message}")]
    Mapping {
        /// The file.
        file: String,
        /// The option: `columns`, `joint_map` or `couple`.
        option: &'static str,
        /// The mapping entry, as written (`joint_1=j1`).
        entry: String,
        /// What is wrong, with the closest names.
        message: String,
    },
    /// A joint value no URDF joint can take: a revolute, non-continuous joint beyond
    /// ±[`DEGREES_LIMIT_RAD`] (angles in degrees?).
    #[error("{file}:{line}: joint '{joint}': {message}{}", hint_suffix(.hint))]
    JointValue {
        /// The file.
        file: String,
        /// Line of the first such row (1-based).
        line: usize,
        /// The URDF joint.
        joint: String,
        /// What is wrong.
        message: String,
        /// How to fix it.
        hint: Option<String>,
    },
    /// The file as a whole is unusable (empty, no data rows, ...).
    #[error("{file}: {message}")]
    Invalid {
        /// The file.
        file: String,
        /// What is wrong.
        message: String,
    },
}

fn hint_suffix(hint: &Option<String>) -> String {
    match hint {
        Some(h) => format!(" ({h})"),
        None => String::new(),
    }
}
