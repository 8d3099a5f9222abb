//! The CLI's plausibility checks (`urdfcal::plausible`, `urdfcal-cli/src/checks.rs`),
//! with the CLI's messages: where the CLI refuses, a `UrdfError` or `DataError`; where
//! it warns, a Python warning (`warnings.warn`, a `UserWarning`).
//!
//! * a URDF: a joint origin coordinate beyond 100 m or an origin angle beyond 1e4 rad is
//!   refused; `xacro:` elements and revolute joints without `<limit>` are warned about;
//! * joint values (arrays and files): beyond ±1e4 (rad, or m) refused; in a file,
//!   values beyond the URDF limits warned about, values no revolute joint reaches
//!   (degrees read as radians?) refused.

use crate::arrays::{rows, Rows};
use crate::errors::raise;
use pyo3::prelude::*;
use urdfcal::data::{JointRangeReport, PoseSet, SweepSet};
use urdfcal::model::Chain;
use urdfcal::plausible::{self, JointValue};
use urdfcal::urdf::Urdf;

/// Issues a Python warning (`UserWarning`) with `message`.
pub fn warn(py: Python<'_>, message: &str) -> PyResult<()> {
    py.import("warnings")?.call_method1("warn", (message,))?;
    Ok(())
}

/// Refuses implausible joint origins (`UrdfError`); warns about `xacro:` elements and
/// revolute joints without `<limit>`.
pub fn urdf(py: Python<'_>, urdf: &Urdf) -> PyResult<()> {
    plausible::urdf_origins(urdf).map_err(|f| raise(py, "UrdfError", f.message, f.hint))?;
    for w in plausible::urdf_warnings(urdf) {
        warn(py, &w.message)?;
    }
    Ok(())
}

/// A joint value beyond the limit as a `DataError`, its hint naming `what`.
fn joint_value(py: Python<'_>, e: JointValue, what: &str) -> PyErr {
    let f = e.finding(what);
    raise(py, "DataError", f.message, f.hint)
}

/// `q` as `(N, chain.dof())` joint vectors (`ValueError` for a bad shape or dtype),
/// each value within ±1e4 (`DataError` naming the row and joint). `name` names the
/// array in messages (`q`, `poses q`).
pub fn joint_rows<'py>(
    q: &Bound<'py, PyAny>,
    name: &str,
    chain: &Chain,
) -> PyResult<(Rows<'py>, usize)> {
    let (qs, n, _) = rows(q, name, Some(chain.dof()), "one joint vector per row")?;
    let names: Vec<String> = chain.joint_names().into_iter().map(String::from).collect();
    plausible::array_joint_values(name, qs.as_slice(), &names)
        .map_err(|e| joint_value(q.py(), e, name))?;
    Ok((qs, n))
}

/// The URDF-limits report of a file read through argument `arg`: a warning when values
/// are beyond the limits.
fn limits(
    py: Python<'_>,
    arg: &str,
    r: Result<JointRangeReport, urdfcal::data::DataError>,
) -> PyResult<()> {
    let r = r.map_err(|e| crate::calib_files::at_arg(py, arg, e))?;
    if !r.is_empty() {
        warn(py, &r.to_string())?;
    }
    Ok(())
}

/// The CLI's checks of a poses file read through argument `arg` (`poses`, `validate`).
pub fn poses_file(py: Python<'_>, arg: &str, p: &PoseSet, chain: &Chain) -> PyResult<()> {
    plausible::pose_joint_values(p)
        .map_err(|e| joint_value(py, e, &format!("the file given with {arg}=")))?;
    limits(py, arg, p.check_limits(chain))
}

/// The CLI's checks of a sweeps file read through argument `arg`.
pub fn sweeps_file(py: Python<'_>, arg: &str, s: &SweepSet, chain: &Chain) -> PyResult<()> {
    plausible::sweep_joint_values(s)
        .map_err(|e| joint_value(py, e, &format!("the file given with {arg}=")))?;
    limits(py, arg, s.check_limits(chain))
}
