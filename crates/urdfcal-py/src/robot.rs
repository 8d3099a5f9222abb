//! `Robot` (a URDF) and `Chain` (a serial chain of it with a tool point): forward
//! kinematics and Jacobians on `(N, dof)` arrays, computed with the GIL released and
//! without per-pose Python overhead (one call for all rows).

use crate::arrays::matrix;
use crate::errors::LibError;
use nalgebra::{Matrix3xX, Vector3};
use numpy::{PyArray2, PyArray3, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::sync::Arc;
use urdfcal::model::hint::{self, Naming};
use urdfcal::model::{Chain as LibChain, ChainError, Kinematics, Motion};
use urdfcal::params::Registry;
use urdfcal::urdf::Urdf;
use urdfcal::Params;

/// A robot description read from a URDF (expand xacro first).
///
/// Build it with :meth:`Robot.from_file`, :meth:`Robot.from_string` or
/// :meth:`Robot.baxter`; take a serial chain of it with :meth:`Robot.chain`.
#[pyclass(module = "urdfcal", frozen)]
pub struct Robot {
    pub(crate) urdf: Arc<Urdf>,
    /// The embedded Baxter (its default chain is `base -> left_hand_link`).
    pub(crate) embedded: bool,
}

#[pymethods]
impl Robot {
    /// Reads a URDF file. Raises :class:`UrdfError` naming the file, line and element
    /// (also for an origin beyond the CLI's plausibility limits: 100 m, 1e4 rad).
    #[staticmethod]
    fn from_file(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Robot> {
        let urdf = py
            .detach(|| Urdf::from_file(&path))
            .map_err(|e| LibError::from(e).into_py(py))?;
        crate::checks::urdf(py, &urdf)?;
        Ok(Robot {
            urdf: Arc::new(urdf),
            embedded: false,
        })
    }

    /// Parses URDF text; ``file_name`` is the name used in messages.
    #[staticmethod]
    #[pyo3(signature = (xml, file_name = "<string>"))]
    fn from_string(py: Python<'_>, xml: &str, file_name: &str) -> PyResult<Robot> {
        let urdf = Urdf::parse(xml, file_name).map_err(|e| LibError::from(e).into_py(py))?;
        crate::checks::urdf(py, &urdf)?;
        Ok(Robot {
            urdf: Arc::new(urdf),
            embedded: false,
        })
    }

    /// The embedded Baxter URDF (the command line's default robot).
    #[staticmethod]
    fn baxter() -> Robot {
        Robot {
            urdf: Arc::new(Urdf::baxter()),
            embedded: true,
        }
    }

    /// The URDF's robot name.
    #[getter]
    fn name(&self) -> String {
        self.urdf.name.clone()
    }

    /// The file name used in messages.
    #[getter]
    fn file_name(&self) -> String {
        self.urdf.file_name.clone()
    }

    /// The URDF text as read.
    #[getter]
    fn source(&self) -> String {
        self.urdf.source().to_string()
    }

    /// Names of the links without a parent joint.
    fn root_links(&self) -> Vec<String> {
        self.urdf
            .root_links()
            .into_iter()
            .map(String::from)
            .collect()
    }

    /// The serial chain from ``base`` to ``tip`` with the tool point ``tool`` (metres,
    /// in the tip link frame).
    ///
    /// Defaults as on the command line: for the embedded Baxter ``base`` and
    /// ``left_hand_link``; else the root link (below a floating or planar root joint)
    /// and the only leaf link below the base. Raises :class:`ChainError`.
    #[pyo3(signature = (base = None, tip = None, tool = (0.0, 0.0, 0.0)))]
    fn chain(
        &self,
        py: Python<'_>,
        base: Option<String>,
        tip: Option<String>,
        tool: (f64, f64, f64),
    ) -> PyResult<Chain> {
        let (base, tip) =
            chain_ends(&self.urdf, self.embedded, base, tip).map_err(|e| e.into_py(py))?;
        let chain = LibChain::new(&self.urdf, &base, &tip)
            .map_err(|e| chain_error(&self.urdf, &base, e).into_py(py))?;
        Chain::new(
            py,
            self.urdf.clone(),
            Arc::new(chain),
            Vector3::new(tool.0, tool.1, tool.2),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "<urdfcal.Robot '{}' from {}>",
            self.urdf.name, self.urdf.file_name
        )
    }
}

/// The base and tip links: given, or the CLI's defaults
/// ([`urdfcal::model::hint::chain_ends`]), the hint naming the keyword arguments.
pub fn chain_ends(
    urdf: &Urdf,
    embedded: bool,
    base: Option<String>,
    tip: Option<String>,
) -> Result<(String, String), LibError> {
    hint::chain_ends(urdf, embedded, base.as_deref(), tip.as_deref())
        .map(|e| (e.base, e.tip))
        .map_err(|e| {
            let h = e.hint(Naming::Keywords);
            LibError::Other("ChainError", e.to_string(), Some(h))
        })
}

/// A chain error with the CLI's hint ([`urdfcal::model::hint::chain_hint`]), naming the
/// keyword arguments instead of the flags.
pub fn chain_error(urdf: &Urdf, base: &str, e: ChainError) -> LibError {
    let h = hint::chain_hint(urdf, base, &e, Naming::Keywords);
    LibError::Chain(e, h)
}

/// A serial chain of a robot with a tool point: names, forward kinematics, Jacobians.
///
/// Joint arrays ``q`` are ``(N, dof)`` float64 (radians, or metres for prismatic
/// joints) in :attr:`joint_names` order; any memory layout is accepted.
#[pyclass(module = "urdfcal", frozen)]
pub struct Chain {
    pub(crate) urdf: Arc<Urdf>,
    pub(crate) chain: Arc<LibChain>,
    pub(crate) tool: Vector3<f64>,
    pub(crate) nominal: Params,
    pub(crate) kin: Kinematics,
}

impl Chain {
    pub fn new(
        py: Python<'_>,
        urdf: Arc<Urdf>,
        chain: Arc<LibChain>,
        tool: Vector3<f64>,
    ) -> PyResult<Chain> {
        if let Some(v) = urdfcal::plausible::beyond_coord(tool.as_slice()) {
            return Err(crate::errors::option(
                py,
                format!("tool: coordinate {v} m is beyond the plausibility limit of 100 m"),
                Some(
                    "the tool point is in metres, in the tip link frame, e.g. tool=(0, 0, 0.1)"
                        .into(),
                ),
            ));
        }
        let nominal = chain.nominal_params(tool);
        let kin = chain.kinematics(nominal.as_slice());
        Ok(Chain {
            urdf,
            chain,
            tool,
            nominal,
            kin,
        })
    }
}

/// Tool positions (x, y, z per row) with `kin` of the joint vectors `q` (an `(N, dof)`
/// array of `chain`'s joints, checked by [`crate::checks::joint_rows`]), computed
/// without the GIL; and N.
pub fn tool_positions(
    py: Python<'_>,
    kin: &Kinematics,
    chain: &LibChain,
    q: &Bound<'_, PyAny>,
) -> PyResult<(Vec<f64>, usize)> {
    let (qs, n) = crate::checks::joint_rows(q, "q", chain)?;
    let mut out = vec![0.0; 3 * n];
    let (slice, dof) = (qs.as_slice(), chain.dof());
    py.detach(|| positions(kin, slice, dof, &mut out));
    Ok((out, n))
}

/// [`tool_positions`] as an `(N, 3)` array.
pub fn tool_array<'py>(
    py: Python<'py>,
    kin: &Kinematics,
    chain: &LibChain,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (out, n) = tool_positions(py, kin, chain, q)?;
    matrix(py, out, n, 3)
}

/// Tool positions of all rows of `qs` (row-major, `dof` columns) into `out` (3 per row).
pub fn positions(kin: &Kinematics, qs: &[f64], dof: usize, out: &mut [f64]) {
    if dof == 0 {
        let p = kin.tool_position(&[]);
        for o in out.chunks_exact_mut(3) {
            o.copy_from_slice(p.as_slice());
        }
        return;
    }
    for (q, o) in qs.chunks_exact(dof).zip(out.chunks_exact_mut(3)) {
        let p = kin.tool_position(q);
        o.copy_from_slice(p.as_slice());
    }
}

/// Tool frames (x, y, z, qx, qy, qz, qw with qw >= 0) of all rows of `qs`.
fn frames(
    kin: &Kinematics,
    tool: &Vector3<f64>,
    qs: &[f64],
    n: usize,
    dof: usize,
    out: &mut [f64],
) {
    for (i, o) in out.chunks_exact_mut(7).enumerate().take(n) {
        let iso = kin.world_from_tip(&qs[i * dof..(i + 1) * dof]);
        let p = iso * nalgebra::Point3::from(*tool);
        let c = iso.rotation.quaternion().coords;
        let s = if c[3] < 0.0 { -1.0 } else { 1.0 };
        o[..3].copy_from_slice(p.coords.as_slice());
        for k in 0..4 {
            o[3 + k] = s * c[k];
        }
    }
}

#[pymethods]
impl Chain {
    /// Movable joint names, base to tip: the column order of ``q``.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.chain
            .joint_names()
            .into_iter()
            .map(String::from)
            .collect()
    }

    /// Names of every slot of the full parameter vector (``left_s1.origin.x``, ...,
    /// ``base.*``, ``tool.x``): the columns of :meth:`position_jacobian`.
    #[getter]
    fn parameter_names(&self) -> Vec<String> {
        Registry::new(&self.chain)
            .names()
            .into_iter()
            .map(String::from)
            .collect()
    }

    /// Number of movable joints.
    #[getter]
    fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// Base link name.
    #[getter]
    fn base(&self) -> String {
        self.chain.base_link().to_string()
    }

    /// Tip link name.
    #[getter]
    fn tip(&self) -> String {
        self.chain.tip_link().to_string()
    }

    /// The tool point in the tip link frame (metres).
    #[getter]
    fn tool(&self) -> (f64, f64, f64) {
        (self.tool.x, self.tool.y, self.tool.z)
    }

    /// The nominal full parameter vector (:attr:`parameter_names` order, SI units).
    #[getter]
    fn nominal_parameters<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_slice(py, self.nominal.as_slice())
    }

    /// The chain as a dict: file, base, tip, dof, tool, parameter count, the movable
    /// joints (name, type, axis, origin xyz/rpy, limits) and the fixed joints folded in.
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("file", self.chain.file_name())?;
        d.set_item("base", self.chain.base_link())?;
        d.set_item("tip", self.chain.tip_link())?;
        d.set_item("dof", self.chain.dof())?;
        d.set_item("tool", (self.tool.x, self.tool.y, self.tool.z))?;
        d.set_item("n_parameters", self.nominal.as_slice().len())?;
        let joints = PyList::empty(py);
        for j in self.chain.joints() {
            let jd = PyDict::new(py);
            jd.set_item("name", &j.name)?;
            let kind = match (j.motion, j.continuous) {
                (Motion::Prismatic, _) => "prismatic",
                (_, true) => "continuous",
                _ => "revolute",
            };
            jd.set_item("type", kind)?;
            jd.set_item("axis", (j.axis.x, j.axis.y, j.axis.z))?;
            jd.set_item("xyz", (j.origin.xyz.x, j.origin.xyz.y, j.origin.xyz.z))?;
            jd.set_item("rpy", (j.origin.rpy.x, j.origin.rpy.y, j.origin.rpy.z))?;
            jd.set_item(
                "limits",
                j.limit
                    .as_ref()
                    .filter(|_| !j.continuous)
                    .map(|l| (l.lower, l.upper)),
            )?;
            joints.append(jd)?;
        }
        d.set_item("joints", joints)?;
        d.set_item("fixed_joints", self.chain.fixed_joints().to_vec())?;
        Ok(d)
    }

    /// Tool positions: ``q`` ``(N, dof)`` -> ``(N, 3)`` metres in the base link frame.
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        tool_array(py, &self.kin, &self.chain, q)
    }

    /// Tool frames: ``q`` ``(N, dof)`` -> ``(N, 7)``: the tool point (x, y, z, metres)
    /// and the tip link's orientation as a unit quaternion (qx, qy, qz, qw) with qw >= 0.
    fn fk_frames<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let dof = self.chain.dof();
        let (qs, n) = crate::checks::joint_rows(q, "q", &self.chain)?;
        let mut out = vec![0.0; 7 * n];
        let slice = qs.as_slice();
        let (kin, tool) = (&self.kin, &self.tool);
        py.detach(|| frames(kin, tool, slice, n, dof, &mut out));
        matrix(py, out, n, 7)
    }

    /// Derivative of the tool position with respect to every parameter (analytic):
    /// ``q`` ``(N, dof)`` -> ``(N, 3, n_params)`` in :attr:`parameter_names` order.
    fn position_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let dof = self.chain.dof();
        let (qs, n) = crate::checks::joint_rows(q, "q", &self.chain)?;
        let p = self.kin.n_params();
        let mut out = vec![0.0; n * 3 * p];
        let slice = qs.as_slice();
        let kin = &self.kin;
        py.detach(|| {
            let mut jac = Matrix3xX::zeros(p);
            for (i, o) in out.chunks_exact_mut(3 * p).enumerate() {
                kin.position_jacobian(&slice[i * dof..(i + 1) * dof], &mut jac);
                for r in 0..3 {
                    for c in 0..p {
                        o[r * p + c] = jac[(r, c)];
                    }
                }
            }
        });
        numpy::PyArray1::from_vec(py, out).reshape([n, 3, p])
    }

    fn __repr__(&self) -> String {
        format!(
            "<urdfcal.Chain {} -> {} ({} joints, tool {:?})>",
            self.chain.base_link(),
            self.chain.tip_link(),
            self.chain.dof(),
            self.tool.as_slice()
        )
    }
}
