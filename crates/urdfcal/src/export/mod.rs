//! A calibration's result in the forms people read and keep robot descriptions in.
//!
//! * [`markdown`]: a short Markdown summary for issues and pull requests, built from a
//!   [`crate::calibrate::report::CalibrationReport`] (or a
//!   [`crate::calibrate::compare::Comparison`]): the verdict in one line, the error
//!   table and the changed parameters (mm, mrad).
//! * [`description`]: the corrected joint origins as xacro properties
//!   (`<xacro:property name="<joint>_xyz" value="x y z"/>`) and as YAML for launch
//!   files, beside the patched URDF ([`crate::urdf::write::patch`]) and the corrections
//!   JSON ([`crate::urdf::write::Corrections`]).
//! * [`html`]: one self-contained HTML page with inline SVG charts (`--html`).
//!
//! Everything here returns text; writing files is the caller's job.

pub mod description;
pub mod html;
pub mod markdown;

/// The columns of the tables of estimated parameters (the Markdown summary, the HTML
/// pages): the values are in the unit of the second column.
pub const PARAMETER_COLUMNS: [&str; 6] = [
    "parameter",
    "unit",
    "nominal",
    "estimate",
    "change",
    "std error",
];

/// The columns of the position-error tables (the Markdown summary, the CLI's
/// `calibrate`): the poses, what they are compared with, then the mean, the largest and
/// the standard deviation of the error before and after the calibration.
pub const POSITION_ERROR_COLUMNS: [&str; 8] = [
    "poses",
    "vs",
    "before mean",
    "before max",
    "before std",
    "after mean",
    "after max",
    "after std",
];

pub use description::{
    property_base, property_names, xacro_properties, yaml_properties, ExportError,
};
pub use markdown::{
    calibration_markdown, comparison_markdown, comparison_verdict_line, verdict_line,
    CompareSummaryInput,
};
