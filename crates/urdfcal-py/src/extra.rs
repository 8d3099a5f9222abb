//! `simulate`, `compare`, `plan` and `torques`: the library functions behind the CLI
//! commands of those names, on arrays, and `study` (seeded simulation trials, in
//! parallel with rayon as `urdfcal study`). The GIL is released while they run.

use crate::arrays::matrix;
use crate::calib_arrays::pose_set;
use crate::errors::{option, raise, LibError};
use crate::robot::{chain_ends, Chain, Robot};
use nalgebra::Vector3;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;
use urdfcal::calibrate::compare::{
    all_methods, compare as lib_compare, paper_methods, CompareData,
};
use urdfcal::data::PoseSet;
use urdfcal::sim::{paper_robot, random_robot, simulate as lib_simulate, SimOptions};
use urdfcal::urdf::Urdf;

/// Registers the functions of this module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(torques, m)?)?;
    m.add_function(wrap_pyfunction!(study, m)?)?;
    Ok(())
}

/// A simulation scenario (`simulate`, `study`).
enum Scenario {
    /// The paper's Baxter left arm (`paper-table3`, or `paper-table1` with its truth).
    Paper {
        /// Table 1's truth.
        table1: bool,
    },
    /// A random truth around the chain `base -> tip`.
    Random {
        /// The chain's base link.
        base: String,
        /// Its tip link.
        tip: String,
    },
}

impl Scenario {
    /// The robot (default: the embedded Baxter) and the scenario named `name`: the paper
    /// scenarios only on the embedded Baxter's default chain; `random` on the chain
    /// `base -> tip` (the CLI's defaults).
    fn parse(
        py: Python<'_>,
        name: &str,
        robot: Option<&Robot>,
        base: Option<String>,
        tip: Option<String>,
    ) -> PyResult<(Arc<Urdf>, Scenario)> {
        let urdf: Arc<Urdf> = robot.map_or_else(|| Arc::new(Urdf::baxter()), |r| r.urdf.clone());
        let embedded = robot.is_none_or(|r| r.embedded);
        let scenario = match name {
            "paper-table3" | "paper-table1" => {
                if !embedded || base.is_some() || tip.is_some() {
                    return Err(raise(
                        py,
                        "SimulationError",
                        "the paper scenarios use the embedded Baxter's left arm (base -> left_wrist, tool of Table 3)",
                        Some("use scenario='random' to simulate another robot or chain".into()),
                    ));
                }
                Scenario::Paper {
                    table1: name == "paper-table1",
                }
            }
            "random" => {
                let (base, tip) =
                    chain_ends(&urdf, embedded, base, tip).map_err(|e| e.into_py(py))?;
                Scenario::Random { base, tip }
            }
            s => {
                return Err(option(
                    py,
                    format!("scenario: unknown value '{s}'"),
                    Some("choose one of: paper-table3, paper-table1, random".into()),
                ))
            }
        };
        Ok((urdf, scenario))
    }
}

/// A pose set as a dict of arrays: ``q``, ``x`` and, when known, ``x_true``.
fn poses_dict<'py>(py: Python<'py>, p: &PoseSet) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let n = p.len();
    d.set_item("q", matrix(py, p.q().to_vec(), n, p.dof())?)?;
    let flat = |v: &[Vector3<f64>]| v.iter().flat_map(|x| [x.x, x.y, x.z]).collect::<Vec<f64>>();
    d.set_item("x", matrix(py, flat(p.measured()), n, 3)?)?;
    if let Some(t) = p.truth() {
        d.set_item("x_true", matrix(py, flat(t), n, 3)?)?;
    }
    Ok(d)
}

/// The random robot's orientation σ: finite, 0 to 1 rad (`simulate` and `study`).
fn check_sigma_rot(py: Python<'_>, sigma_rot: f64) -> PyResult<()> {
    if sigma_rot.is_finite() && (0.0..=1.0).contains(&sigma_rot) {
        return Ok(());
    }
    Err(option(
        py,
        format!("sigma_rot must be between 0 and 1 rad, got {sigma_rot}"),
        None,
    ))
}

/// Simulates a robot and its measurements (``urdfcal simulate``).
///
/// ``scenario``: ``paper-table3`` (the paper's Baxter left arm, base -> left_wrist with the
/// Table 3 tool), ``paper-table1`` (with the Table 1 truth) or ``random`` (a random
/// truth around ``robot``'s chain ``base -> tip`` with ``tool``: origin and tool errors
/// of σ ``sigma_pos`` metres, orientation errors of σ ``sigma_rot`` radians).
/// ``noise`` is the measurement σ per axis (metres), ``tracker_noise`` the sweep points'.
///
/// Returns a dict: ``chain`` (the nominal :class:`Chain`), ``identify`` and
/// ``validate`` (dicts of ``q``, ``x``, ``x_true`` arrays), ``nominal_parameters``,
/// ``true_parameters`` (arrays in ``chain.parameter_names`` order), ``actual_urdf`` (the
/// true robot as URDF text) and ``sweeps_csv`` (the sweeps file's text).
#[pyfunction]
#[pyo3(signature = (scenario = "paper-table3", robot = None, base = None, tip = None, tool = (0.0, 0.0, 0.0), n_identify = 150, n_validate = 150, noise = 1e-3, tracker_noise = 2e-5, sweep_points = 60, sigma_pos = 2e-3, sigma_rot = 5e-3, seed = 0))]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: &str,
    robot: Option<&Robot>,
    base: Option<String>,
    tip: Option<String>,
    tool: (f64, f64, f64),
    n_identify: usize,
    n_validate: usize,
    noise: f64,
    tracker_noise: f64,
    sweep_points: usize,
    sigma_pos: f64,
    sigma_rot: f64,
    seed: u64,
) -> PyResult<Bound<'py, PyDict>> {
    for (k, v) in [
        ("noise", noise),
        ("tracker_noise", tracker_noise),
        ("sigma_pos", sigma_pos),
    ] {
        crate::options::sigma_m(py, k, v)?;
    }
    check_sigma_rot(py, sigma_rot)?;
    let opts = SimOptions {
        n_identify,
        n_validate,
        noise_m: noise,
        tracker_noise_m: tracker_noise,
        sweep_points,
        seed,
        ..SimOptions::default()
    };
    let (urdf, scenario) = Scenario::parse(py, scenario, robot, base, tip)?;
    let sim = match scenario {
        Scenario::Paper { table1 } => {
            py.detach(|| paper_robot(&urdf, table1).and_then(|r| lib_simulate(r, &opts)))
        }
        Scenario::Random { base, tip } => {
            let tool = Vector3::new(tool.0, tool.1, tool.2);
            py.detach(|| {
                random_robot(&urdf, &base, &tip, tool, sigma_pos, sigma_rot, seed)
                    .and_then(|r| lib_simulate(r, &opts))
            })
        }
    }
    .map_err(|e| LibError::from(e).into_py(py))?;
    let d = PyDict::new(py);
    let nominal = Arc::new(sim.robot.nominal.clone());
    let chain = Chain::new(
        py,
        nominal,
        Arc::new(sim.robot.chain.clone()),
        sim.robot.nominal_params.tool(),
    )?;
    d.set_item("chain", Py::new(py, chain)?)?;
    d.set_item("identify", poses_dict(py, &sim.identify)?)?;
    d.set_item("validate", poses_dict(py, &sim.validate)?)?;
    d.set_item(
        "nominal_parameters",
        PyArray1::from_slice(py, sim.robot.nominal_params.as_slice()),
    )?;
    d.set_item(
        "true_parameters",
        PyArray1::from_slice(py, sim.robot.true_params.as_slice()),
    )?;
    d.set_item("actual_urdf", &sim.robot.actual_text)?;
    let mut csv = Vec::new();
    urdfcal::data::write_sweeps(&mut csv, &sim.sweeps)
        .map_err(|e| raise(py, "InternalError", e, None))?;
    d.set_item("sweeps_csv", String::from_utf8_lossy(&csv).into_owned())?;
    Ok(d)
}

/// Runs every method on one data set (``urdfcal compare``): identification poses
/// ``(q, x)``, validation poses ``(validate_q, validate_x)``, optional sweeps CSV path.
///
/// ``methods``: ``all`` or ``paper``. Returns a dict: ``before`` (the nominal model's
/// errors on the validation poses) and ``methods``: one dict per method with ``name``
/// and either ``validate`` (error statistics after, metres) and ``parameters`` (the
/// full vector), or ``error`` (why it could not run).
#[pyfunction]
#[pyo3(signature = (chain, q, x, validate_q, validate_x, sigma = 1e-3, sweeps = None, methods = "all"))]
#[allow(clippy::too_many_arguments)]
pub fn compare<'py>(
    py: Python<'py>,
    chain: &Chain,
    q: &Bound<'py, PyAny>,
    x: &Bound<'py, PyAny>,
    validate_q: &Bound<'py, PyAny>,
    validate_x: &Bound<'py, PyAny>,
    sigma: f64,
    sweeps: Option<std::path::PathBuf>,
    methods: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let sigma = urdfcal::data::sigma_floored(crate::options::sigma_m(py, "sigma", sigma)?);
    let identify = pose_set(py, &chain.chain, "poses", q, x, None)?;
    let validate = pose_set(py, &chain.chain, "validate", validate_q, validate_x, None)?;
    let sweeps = sweeps
        .map(|p| {
            crate::calib_files::read_sweeps(
                py,
                "sweeps",
                &p,
                &chain.chain,
                &urdfcal::data::ReadOptions::default(),
            )
        })
        .transpose()?;
    let specs = match methods {
        "all" => all_methods(sigma),
        "paper" => paper_methods(sigma),
        s => {
            return Err(option(
                py,
                format!("methods: unknown value '{s}'"),
                Some("choose all or paper".into()),
            ));
        }
    };
    let data = CompareData {
        identify: &identify,
        validate: &validate,
        sweeps: sweeps.as_ref(),
        truth: None,
        sigma_m: sigma,
    };
    let lib = &chain.chain;
    let nominal = &chain.nominal;
    let cmp = py.detach(|| lib_compare(lib, nominal, &data, &specs));
    let json = py.import("json")?;
    let to_py = |v: &urdfcal::report::ErrorSummary| -> PyResult<Bound<'py, PyAny>> {
        json.call_method1("loads", (serde_json::to_string(v).expect("serialises"),))
    };
    let d = PyDict::new(py);
    d.set_item("before", to_py(&cmp.before)?)?;
    let list = pyo3::types::PyList::empty(py);
    for m in &cmp.methods {
        let md = PyDict::new(py);
        md.set_item("name", &m.name)?;
        match &m.result {
            Ok((cal, summary)) => {
                md.set_item("validate", to_py(summary)?)?;
                md.set_item(
                    "parameters",
                    PyArray1::from_slice(py, cal.params.as_slice()),
                )?;
                md.set_item("estimated", cal.estimated.len())?;
            }
            Err(e) => md.set_item("error", e.to_string())?,
        }
        list.append(md)?;
    }
    d.set_item("methods", list)?;
    d.set_item("skipped", cmp.skipped.clone())?;
    Ok(d)
}

/// Plans ``poses`` joint vectors that identify the parameter groups ``params`` best
/// (D-optimal, ``urdfcal plan``), chosen from ``candidates`` random joint vectors
/// within the joint limits less ``margin`` radians. Returns a ``(poses, dof)`` array.
#[pyfunction]
#[pyo3(signature = (chain, poses = 40, candidates = 2000, params = None, margin = 0.0, seed = 0))]
pub fn plan<'py>(
    py: Python<'py>,
    chain: &Chain,
    poses: usize,
    candidates: usize,
    params: Option<&Bound<'py, PyAny>>,
    margin: f64,
    seed: u64,
) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
    let cal = crate::options::options(py, urdfcal::Method::Lm, 1e-3, params, None)?;
    let opts = urdfcal::plan::PlanOptions {
        poses,
        candidates,
        limit_margin_rad: margin,
        seed,
        ..Default::default()
    };
    let (lib, nominal) = (&chain.chain, &chain.nominal);
    let p = py
        .detach(|| urdfcal::plan::plan(lib, nominal, &opts, &cal))
        .map_err(|e| LibError::from(e).into_py(py))?;
    matrix(py, p.poses.q().to_vec(), p.poses.len(), lib.dof())
}

/// Gravity torques (N·m, or N for prismatic joints) at every row of ``q`` (``urdfcal
/// torques``): the URDF's link masses, ``gravity`` in the base frame (m/s²) and an
/// optional payload of ``payload_mass`` kg at ``payload_point`` (tip frame, metres;
/// default the tool point). Returns ``(N, dof)``.
#[pyfunction]
#[pyo3(signature = (chain, q, gravity = (0.0, 0.0, -9.81), payload_mass = None, payload_point = None))]
pub fn torques<'py>(
    py: Python<'py>,
    chain: &Chain,
    q: &Bound<'py, PyAny>,
    gravity: (f64, f64, f64),
    payload_mass: Option<f64>,
    payload_point: Option<(f64, f64, f64)>,
) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
    let dof = chain.chain.dof();
    let (qs, n) = crate::checks::joint_rows(q, "q", &chain.chain)?;
    if let Some(m) = payload_mass.filter(|m| !(m.is_finite() && *m >= 0.0)) {
        return Err(option(
            py,
            format!("payload_mass must be a non-negative number of kg, got {m}"),
            None,
        ));
    }
    let payload = payload_mass.map(|mass| urdfcal::model::Payload {
        mass,
        point: payload_point.map(|p| Vector3::new(p.0, p.1, p.2)),
    });
    let g = Vector3::new(gravity.0, gravity.1, gravity.2);
    let (urdf, lib, params) = (&chain.urdf, &chain.chain, chain.nominal.as_slice());
    let slice = qs.as_slice();
    let out = py
        .detach(|| -> Result<Vec<f64>, urdfcal::model::GravityError> {
            let model = urdfcal::model::MassModel::new(urdf, lib)?;
            let mut gt = model.at(lib, params, g, payload)?;
            let mut out = vec![0.0; n * dof];
            for (qr, o) in slice
                .chunks_exact(dof.max(1))
                .zip(out.chunks_exact_mut(dof.max(1)))
            {
                gt.torques(qr, o);
            }
            Ok(out)
        })
        .map_err(|e| raise(py, "UrdfError", e, None))?;
    matrix(py, out, n, dof)
}

/// Runs ``trials`` seeded simulation trials (seeds ``seed, seed + 1, ...``) in parallel,
/// every method on each (``urdfcal study``); the scenario and simulation arguments as
/// :func:`simulate`.
///
/// Returns a dict: ``trials`` (per trial: ``seed``, ``before``, per method ``name``
/// with ``validate`` error statistics or ``error``, and the estimation bounds
/// ``bound`` and ``lm_bound``: ``vs_measured_mean_m``, ``vs_truth_mean_m`` and
/// ``parameters``, or None) and ``rows``, the CLI's table (the nominal model's row,
/// one per method, then the estimation bounds' rows: ``name``, ``vs_measured_mean_m``
/// and ``vs_truth_mean_m`` as ``(median, p5, p95)`` over the trials, ``failed``: how
/// many trials it could not run, ``error``: the first failure's reason or None).
#[pyfunction]
#[pyo3(signature = (scenario = "paper-table3", robot = None, base = None, tip = None, tool = (0.0, 0.0, 0.0), trials = 100, n_identify = 150, n_validate = 150, noise = 1e-3, sigma_pos = 2e-3, sigma_rot = 5e-3, seed = 0))]
#[allow(clippy::too_many_arguments)]
pub fn study<'py>(
    py: Python<'py>,
    scenario: &str,
    robot: Option<&Robot>,
    base: Option<String>,
    tip: Option<String>,
    tool: (f64, f64, f64),
    trials: usize,
    n_identify: usize,
    n_validate: usize,
    noise: f64,
    sigma_pos: f64,
    sigma_rot: f64,
    seed: u64,
) -> PyResult<Bound<'py, PyDict>> {
    use urdfcal::calibrate::study::run_trials;
    if trials == 0 {
        return Err(option(py, "trials must be at least 1, got 0", None));
    }
    for (k, v) in [("noise", noise), ("sigma_pos", sigma_pos)] {
        crate::options::sigma_m(py, k, v)?;
    }
    check_sigma_rot(py, sigma_rot)?;
    let opts = SimOptions {
        n_identify,
        n_validate,
        noise_m: noise,
        seed,
        ..SimOptions::default()
    };
    let methods = all_methods(urdfcal::data::sigma_floored(noise));
    let (urdf, scenario) = Scenario::parse(py, scenario, robot, base, tip)?;
    let tool = Vector3::new(tool.0, tool.1, tool.2);
    let result = match scenario {
        Scenario::Paper { table1 } => py.detach(|| {
            run_trials(
                |_| paper_robot(&urdf, table1),
                &opts,
                &methods,
                seed,
                trials,
                || {},
            )
        }),
        Scenario::Random { base, tip } => py.detach(|| {
            run_trials(
                |s| random_robot(&urdf, &base, &tip, tool, sigma_pos, sigma_rot, s),
                &opts,
                &methods,
                seed,
                trials,
                || {},
            )
        }),
    }
    .map_err(|e| LibError::from(e).into_py(py))?;
    let json = py.import("json")?;
    let to_py = |v: &urdfcal::report::ErrorSummary| -> PyResult<Bound<'py, PyAny>> {
        json.call_method1("loads", (serde_json::to_string(v).expect("serialises"),))
    };
    let list = pyo3::types::PyList::empty(py);
    for t in &result {
        let td = PyDict::new(py);
        td.set_item("seed", t.seed)?;
        td.set_item("before", to_py(&t.before)?)?;
        let ms = pyo3::types::PyList::empty(py);
        for m in &t.methods {
            let md = PyDict::new(py);
            md.set_item("name", &m.name)?;
            match &m.result {
                Ok((_, summary)) => md.set_item("validate", to_py(summary)?)?,
                Err(e) => md.set_item("error", e.to_string())?,
            }
            ms.append(md)?;
        }
        td.set_item("methods", ms)?;
        for (key, bound, k) in [
            ("bound", t.bound, Some(t.bound_params)),
            ("lm_bound", t.nonlinear_bound, t.nonlinear_bound_params),
        ] {
            let b = bound
                .map(|b| -> PyResult<_> {
                    let bd = PyDict::new(py);
                    bd.set_item("vs_measured_mean_m", b.vs_measured_mean_m)?;
                    bd.set_item("vs_truth_mean_m", b.vs_truth_mean_m)?;
                    bd.set_item("parameters", k)?;
                    Ok(bd)
                })
                .transpose()?;
            td.set_item(key, b)?;
        }
        list.append(td)?;
    }
    // The CLI's table (urdfcal::calibrate::study_rows): the nominal model, the methods
    // and the estimation bounds.
    let rows = pyo3::types::PyList::empty(py);
    for r in urdfcal::calibrate::study_rows::study_rows(&result) {
        let rd = PyDict::new(py);
        rd.set_item("name", &r.name)?;
        rd.set_item("vs_measured_mean_m", r.meas)?;
        rd.set_item("vs_truth_mean_m", r.truth)?;
        rd.set_item("failed", r.failed)?;
        rd.set_item("error", r.error)?;
        rows.append(rd)?;
    }
    let d = PyDict::new(py);
    d.set_item("trials", list)?;
    d.set_item("rows", rows)?;
    Ok(d)
}
