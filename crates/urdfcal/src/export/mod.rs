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

pub use description::{
    property_base, property_names, xacro_properties, yaml_properties, ExportError,
};
pub use markdown::{
    calibration_markdown, comparison_markdown, comparison_verdict_line, verdict_line,
    CompareSummaryInput,
};
