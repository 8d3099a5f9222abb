//! Library errors as Python exceptions (`urdfcal._errors`), with the command line's
//! message and `hint:` line.
//!
//! The classes are defined in Python (so they carry `.message` and `.hint`); this module
//! instantiates them. The mapping follows the CLI's `CliError` conversions: a
//! [`urdfcal::CalibError`] of kind `Internal` is an `InternalError`, every other
//! library error an input error of its own class; a data error's hint goes to `.hint`
//! (the CLI's own `hint:` line), not into the message.

use pyo3::prelude::*;
use pyo3::types::PyTuple;
use urdfcal::data::DataError;

/// The exception `class` of `urdfcal._errors` with `message` and `hint`.
pub fn raise(py: Python<'_>, class: &str, message: impl ToString, hint: Option<String>) -> PyErr {
    let make = || -> PyResult<PyErr> {
        let cls = py.import("urdfcal._errors")?.getattr(class)?;
        let value = cls.call1((message.to_string(), hint.clone()))?;
        Ok(PyErr::from_value(value))
    };
    make().unwrap_or_else(|e| e)
}

/// An `UnusableFitError` with its causes.
pub fn unusable(py: Python<'_>, message: String, hint: String, causes: Vec<String>) -> PyErr {
    let make = || -> PyResult<PyErr> {
        let cls = py.import("urdfcal._errors")?.getattr("UnusableFitError")?;
        let args = PyTuple::new(
            py,
            [
                message.into_pyobject(py)?.into_any(),
                hint.into_pyobject(py)?.into_any(),
            ],
        )?;
        let kwargs = pyo3::types::PyDict::new(py);
        kwargs.set_item("causes", causes)?;
        Ok(PyErr::from_value(cls.call(args, Some(&kwargs))?))
    };
    make().unwrap_or_else(|e| e)
}

/// A bad option value (`OptionError`, also a `ValueError`).
pub fn option(py: Python<'_>, message: impl ToString, hint: Option<String>) -> PyErr {
    raise(py, "OptionError", message, hint)
}

/// A library error, converted as the CLI converts it.
pub enum LibError {
    /// Reading or patching a URDF.
    Urdf(urdfcal::urdf::UrdfError),
    /// Building a chain.
    Chain(urdfcal::model::ChainError, Option<String>),
    /// A measurement file.
    Data(DataError),
    /// A calibration.
    Calib(urdfcal::CalibError),
    /// A simulation.
    Sim(urdfcal::sim::SimError),
    /// A sweep fit.
    Sweep(urdfcal::axis::SweepError),
    /// Any other input error: message and hint, and the class.
    Other(&'static str, String, Option<String>),
}

impl LibError {
    /// The Python exception.
    pub fn into_py(self, py: Python<'_>) -> PyErr {
        match self {
            LibError::Urdf(e) => raise(py, "UrdfError", e, None),
            LibError::Chain(e, hint) => raise(py, "ChainError", e, hint),
            LibError::Data(e) => {
                let (message, hint) = data_message(e);
                raise(py, "DataError", message, hint)
            }
            LibError::Calib(e) => match e.kind() {
                urdfcal::ErrorKind::Input => raise(py, "CalibrationError", e, None),
                urdfcal::ErrorKind::Internal => raise(
                    py,
                    "InternalError",
                    e,
                    Some("this is a bug in urdfcal; please report it with the call".into()),
                ),
            },
            LibError::Sim(e) => raise(py, "SimulationError", e, None),
            LibError::Sweep(e) => raise(py, "DataError", e, None),
            LibError::Other(class, message, hint) => raise(py, class, message, hint),
        }
    }
}

macro_rules! from_lib {
    ($($t:ty => $v:ident),*) => {$(
        impl From<$t> for LibError {
            fn from(e: $t) -> Self { LibError::$v(e) }
        }
    )*};
}
from_lib!(
    urdfcal::urdf::UrdfError => Urdf,
    DataError => Data,
    urdfcal::CalibError => Calib,
    urdfcal::sim::SimError => Sim,
    urdfcal::axis::SweepError => Sweep
);

/// A data error's message and hint as the CLI prints them (`common.rs`,
/// `input.rs::data_error`): the hint of a missing column, a bad cell or a joint value
/// on its own line.
pub fn data_message(e: DataError) -> (String, Option<String>) {
    match e {
        DataError::MissingColumn {
            file,
            column,
            hint: Some(hint),
        } => (format!("{file}: missing column '{column}'"), Some(hint)),
        DataError::BadCell {
            file,
            line,
            column,
            message,
            hint: Some(hint),
        } => (
            format!("{file}:{line}: column '{column}': {message}"),
            Some(hint),
        ),
        DataError::JointValue {
            file,
            line,
            joint,
            message,
            hint: Some(hint),
        } => (
            format!("{file}:{line}: joint '{joint}': {message}"),
            Some(hint),
        ),
        DataError::Mapping {
            file,
            option,
            entry,
            message,
        } => (
            format!("{file}: {option} '{entry}': {message}"),
            Some(format!(
                "each mapping of {option} is urdfcal-name=file-name: the name before '=' is \
                 urdfcal's (a URDF joint, or x, y, z, sigma, ...), the one after it the \
                 file's column"
            )),
        ),
        e => (e.to_string(), None),
    }
}
