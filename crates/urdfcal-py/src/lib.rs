//! Python bindings of urdfcal (`import urdfcal`): robots, chains, forward kinematics
//! and Jacobians on numpy arrays, calibration from arrays or files, simulation,
//! comparison, planning and gravity torques.
//!
//! The compiled module is `urdfcal._urdfcal`; the Python package `urdfcal`
//! (`python/urdfcal`) re-exports it with the exception classes and the type stubs.
//! Every long computation runs with the GIL released (`Python::detach`).

// Errors carry the context a user needs; returned once per failed call (as the library).
#![allow(clippy::result_large_err)]

mod arrays;
mod calib;
mod calib_arrays;
mod calib_files;
mod checks;
mod errors;
mod extra;
mod flow;
mod options;
mod robot;

use pyo3::prelude::*;

/// The compiled part of urdfcal.
#[pymodule]
fn _urdfcal(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<robot::Robot>()?;
    m.add_class::<robot::Chain>()?;
    m.add_class::<calib::Calibration>()?;
    m.add_function(wrap_pyfunction!(calib_arrays::calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(calib_files::calibrate_files, m)?)?;
    extra::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
