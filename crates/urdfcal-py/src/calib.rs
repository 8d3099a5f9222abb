//! The `Calibration` that `calibrate` (arrays, `calib_arrays.rs`) and `calibrate_files`
//! (files, as `urdfcal calibrate`, `calib_files.rs`) return; both run the CLI's
//! sequence of `flow.rs`.

use crate::arrays::rows;
use crate::errors::raise;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Arc;
use urdfcal::calibrate::report::CalibrationReport;
use urdfcal::calibrate::Calibration as LibCalibration;
use urdfcal::model::{Chain as LibChain, Kinematics};

/// The result of a calibration: the estimate, the report, the corrected URDF.
#[pyclass(module = "urdfcal", frozen)]
pub struct Calibration {
    pub(crate) chain: Arc<LibChain>,
    pub(crate) cal: LibCalibration,
    pub(crate) kin: Kinematics,
    pub(crate) report_json: String,
    pub(crate) report: CalibrationReport,
    pub(crate) edits: Vec<urdfcal::urdf::write::OriginEdit>,
    pub(crate) source: String,
    pub(crate) urdf_text: String,
    pub(crate) usable: bool,
    pub(crate) notes: Vec<String>,
}

/// Writes `bytes` to `path` atomically (the library's `write_atomic`, as the CLI).
pub fn write_file(py: Python<'_>, path: &std::path::Path, bytes: &[u8]) -> PyResult<()> {
    py.detach(|| urdfcal::urdf::write_atomic(path, bytes))
        .map_err(|e| {
            raise(
                py,
                "Error",
                format!("{}: cannot write: {e}", path.display()),
                None,
            )
        })
}

#[pymethods]
impl Calibration {
    /// The method that ran.
    #[getter]
    fn method(&self) -> &'static str {
        self.cal.method.as_str()
    }

    /// Every parameter: name -> (estimate, standard error or None), SI units. The
    /// parameters that were not estimated have their nominal value and no error.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let se = self.cal.std_errors();
        let names = self.cal.registry.names();
        for (i, name) in names.iter().enumerate() {
            let s = self
                .cal
                .estimated
                .iter()
                .position(|&e| e == i)
                .and_then(|k| se.as_ref().map(|s| s[k]));
            d.set_item(*name, (self.cal.params.as_slice()[i], s))?;
        }
        Ok(d)
    }

    /// Names of the estimated parameters.
    #[getter]
    fn estimated(&self) -> Vec<String> {
        let names = self.cal.registry.names();
        self.cal
            .estimated
            .iter()
            .map(|&i| names[i].to_string())
            .collect()
    }

    /// The full parameter vector after the fit (``Chain.parameter_names`` order).
    #[getter]
    fn parameter_vector<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.cal.params.as_slice())
    }

    /// The JSON report (``urdfcal calibrate --json``) as a dict (a fresh copy).
    #[getter]
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?
            .call_method1("loads", (self.report_json.as_str(),))
    }

    /// The JSON report as text, as ``calibrate --report`` writes it.
    #[getter]
    fn report_json(&self) -> &str {
        &self.report_json
    }

    /// The corrections ``urdfcal apply --corrections`` reads:
    /// ``{"origins": {joint: {"xyz": [...], "rpy": [...]}}}``.
    #[getter]
    fn corrections<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("origins", self.report(py)?.get_item("origins")?)?;
        Ok(d)
    }

    /// A Markdown summary for issues and pull requests (``calibrate --markdown``): the
    /// verdict in one line, the error table and the changed parameters (mm, mrad).
    fn markdown(&self) -> String {
        urdfcal::export::calibration_markdown(&self.report)
    }

    /// The corrected origins as xacro properties (``calibrate --xacro-properties``).
    fn xacro_properties(&self, py: Python<'_>) -> PyResult<String> {
        urdfcal::export::xacro_properties(&self.edits, &self.source).map_err(|e| {
            raise(
                py,
                "UrdfError",
                format!("xacro_properties: {e}"),
                Some("rename one of the joints in the URDF".into()),
            )
        })
    }

    /// The corrected origins as YAML (``calibrate --yaml``).
    fn yaml_properties(&self, py: Python<'_>) -> PyResult<String> {
        urdfcal::export::yaml_properties(&self.edits, &self.source).map_err(|e| {
            raise(
                py,
                "UrdfError",
                format!("yaml: {e}"),
                Some("rename one of the joints in the URDF".into()),
            )
        })
    }

    /// Whether the fit passed the usability verdict (False only with ``force=True``).
    #[getter]
    fn usable(&self) -> bool {
        self.usable
    }

    /// The notes and warnings the CLI prints on stderr (also issued as Python warnings).
    #[getter]
    fn notes(&self) -> Vec<String> {
        self.notes.clone()
    }

    /// The corrected URDF text: the input with only the changed origins rewritten.
    #[getter]
    fn urdf(&self) -> &str {
        &self.urdf_text
    }

    /// Writes the corrected URDF (byte-exact patch of the input) to ``path``.
    fn write_urdf(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        write_file(py, &path, self.urdf_text.as_bytes())
    }

    /// Predicted tool positions with the calibrated parameters: ``q`` ``(N, dof)`` ->
    /// ``(N, 3)``.
    fn predict<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        crate::robot::tool_array(py, &self.kin, &self.chain, q)
    }

    /// Position errors ``|predict(q) - x|`` per pose (metres): ``(N,)``.
    fn errors<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (out, n) = crate::robot::tool_positions(py, &self.kin, &self.chain, q)?;
        let (xs, nx, _) = rows(x, "x", Some(3), "one measured x, y, z per row")?;
        if nx != n {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "q has {n} rows but x has {nx}: one measured point per joint vector"
            )));
        }
        let xsl = xs.as_slice();
        let e: Vec<f64> = py.detach(|| {
            out.chunks_exact(3)
                .zip(xsl.chunks_exact(3))
                .map(|(p, x)| {
                    ((p[0] - x[0]).powi(2) + (p[1] - x[1]).powi(2) + (p[2] - x[2]).powi(2)).sqrt()
                })
                .collect()
        });
        Ok(PyArray1::from_vec(py, e))
    }

    fn __repr__(&self) -> String {
        format!(
            "<urdfcal.Calibration {} on {} -> {}: {} parameters estimated{}>",
            self.cal.method.as_str(),
            self.chain.base_link(),
            self.chain.tip_link(),
            self.cal.estimated.len(),
            if self.usable {
                ""
            } else {
                " (NOT usable, forced)"
            }
        )
    }
}
