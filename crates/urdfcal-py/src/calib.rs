//! `calibrate` (arrays) and `calibrate_files` (files, as `urdfcal calibrate`), and the
//! `Calibration` they return.
//!
//! Both run the CLI's sequence (`urdfcal-cli/src/cmd/calibrate.rs`) on library calls:
//! the tracker-frame check (which adds the group `base` when `params` is not given), the
//! calibration, the byte-exact URDF patch, the JSON report, the usability verdict (a fit
//! that is not usable raises `UnusableFitError` unless `force=True`) and the
//! fingerprints. The GIL is released for all of it.

use crate::arrays::{matrix, rows, vector};
use crate::errors::{option, raise, unusable, LibError};
use crate::options::{method as parse_method, options};
use crate::robot::{positions, Chain};
use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Arc;
use urdfcal::calibrate::fingerprint::Fingerprints;
use urdfcal::calibrate::frame::{check_frame, FrameCheck, NOISE_MULTIPLE, REGISTERED_FRACTION};
use urdfcal::calibrate::report::CalibrationReport;
use urdfcal::calibrate::verdict::Usability;
use urdfcal::calibrate::{
    calibrate as lib_calibrate, CalibrateOptions, Calibration as LibCalibration, Method,
};
use urdfcal::data::{PoseSet, SweepSet};
use urdfcal::model::patch::origin_edits;
use urdfcal::model::{Chain as LibChain, Kinematics};
use urdfcal::params::Group;
use urdfcal::urdf::write::patch;
use urdfcal::urdf::Urdf;

/// The result of a calibration: the estimate, the report, the corrected URDF.
#[pyclass(module = "urdfcal", frozen)]
pub struct Calibration {
    chain: Arc<LibChain>,
    cal: LibCalibration,
    kin: Kinematics,
    report_json: String,
    report: CalibrationReport,
    edits: Vec<urdfcal::urdf::write::OriginEdit>,
    source: String,
    urdf_text: String,
    usable: bool,
    notes: Vec<String>,
}

/// What the flow needs of the input.
pub struct Inputs {
    pub urdf: Arc<Urdf>,
    pub chain: Arc<LibChain>,
    pub tool: Vector3<f64>,
    pub poses: Option<PoseSet>,
    pub sweeps: Option<SweepSet>,
    pub validate: Option<PoseSet>,
    pub params_given: bool,
    pub out_file: Option<String>,
}

/// The CLI's `measurement_frame`: the default fit estimates the base frame; the notes
/// and warnings it prints are returned.
fn measurement_frame(
    f: &FrameCheck,
    opts: &mut CalibrateOptions,
    params_given: bool,
    chain: &LibChain,
) -> Vec<String> {
    let what = format!(
        "the measurements look like they are in another frame than the base link '{}': a rigid \
         registration of the nominal model removes {:.1} % of the RMS error ({:.3} mm -> {:.3} mm; \
         the rule: at most {:.0} % left, from at least {} times the noise)",
        chain.base_link(),
        f.removed_fraction() * 100.0,
        f.rms_nominal_m * 1e3,
        f.rms_registered_m * 1e3,
        REGISTERED_FRACTION * 100.0,
        NOISE_MULTIPLE
    );
    let groups = &mut opts.nonlinear.groups;
    match opts.method {
        Method::Lm | Method::Ekf if groups.contains(&Group::Base) => vec![],
        Method::Lm | Method::Ekf if !params_given => {
            groups.push(Group::Base);
            vec![format!(
                "note: {what}; estimating the base frame too (group 'base'): it goes into the report, not the URDF"
            )]
        }
        Method::Lm | Method::Ekf => vec![format!(
            "warning: {what}; params has no 'base', so the URDF will absorb that frame (hint: add base to params)"
        )],
        m => vec![format!(
            "warning: {what}; '{}' cannot estimate a base frame (hint: use method='lm')",
            m.as_str()
        )],
    }
}

/// Everything after the inputs are read, without the GIL.
fn flow(inp: &Inputs, mut opts: CalibrateOptions, force: bool) -> Result<Flow, LibError> {
    let chain = &inp.chain;
    let method = opts.method;
    if method.needs_poses() && inp.poses.is_none() {
        return Err(LibError::Other(
            "CalibrationError",
            format!("method '{}' needs measured poses", method.as_str()),
            Some("pass poses (or method='axis' with sweeps)".into()),
        ));
    }
    if method.needs_sweeps() && inp.sweeps.is_none() {
        return Err(LibError::Other(
            "CalibrationError",
            format!("method '{}' needs sweeps", method.as_str()),
            Some("pass sweeps, or use method='lm'".into()),
        ));
    }
    let nominal = chain.nominal_params(inp.tool);
    let frame = inp
        .poses
        .as_ref()
        .and_then(|p| check_frame(chain, &nominal, p, opts.sigma_m));
    let mut notes = vec![];
    if let Some(f) = frame.as_ref().filter(|f| f.another_frame) {
        notes = measurement_frame(f, &mut opts, inp.params_given, chain);
    }
    let cal = lib_calibrate(
        chain,
        &nominal,
        inp.poses.as_ref(),
        inp.sweeps.as_ref(),
        &opts,
    )?;
    let edits = origin_edits(chain, &cal.nominal, &cal.params);
    let text = patch(&inp.urdf, &edits)?;
    let kf = method.uses_kf().then_some(opts.kf);
    let mut report = CalibrationReport::new(
        chain,
        &cal,
        kf,
        opts.sigma_m,
        inp.poses.as_ref(),
        inp.validate.as_ref(),
    );
    let verdict = Usability::of(
        chain,
        &cal,
        inp.poses.as_ref(),
        inp.validate.as_ref(),
        opts.sigma_m,
        frame.as_ref(),
    );
    // As the CLI: the outputs are written for a usable fit or with --force, and the
    // report says which.
    let refused = !verdict.usable;
    let writes = !refused || force;
    report.usability = Some(Usability {
        forced: refused && force,
        ..verdict.clone()
    });
    report.frame_check = frame;
    report.urdf_file = Some(inp.urdf.file_name.clone());
    report.out_file = inp.out_file.clone().filter(|_| writes);
    report.fingerprint = Some(Fingerprints::new(
        inp.urdf.source(),
        chain,
        &inp.tool,
        writes.then_some(text.as_str()),
    ));
    let json = serde_json::to_string_pretty(&report).expect("report serialises");
    Ok(Flow {
        cal,
        text,
        report,
        json,
        verdict,
        notes,
        edits,
    })
}

/// What [`flow`] produced.
struct Flow {
    cal: LibCalibration,
    text: String,
    report: CalibrationReport,
    json: String,
    verdict: Usability,
    notes: Vec<String>,
    edits: Vec<urdfcal::urdf::write::OriginEdit>,
}

/// Runs the flow and applies the verdict (`force`).
fn run(py: Python<'_>, inp: Inputs, opts: CalibrateOptions, force: bool) -> PyResult<Calibration> {
    let method = opts.method;
    let Flow {
        cal,
        text,
        report,
        json,
        verdict,
        notes,
        edits,
    } = py
        .detach(|| flow(&inp, opts, force))
        .map_err(|e| e.into_py(py))?;
    if !verdict.usable && !force {
        let mut hint = vec!["likely causes, most likely first:".to_string()];
        for (k, c) in verdict.causes.iter().enumerate() {
            hint.push(format!("  {}. {c}", k + 1));
        }
        hint.push("force=True returns the calibration anyway".into());
        return Err(unusable(
            py,
            format!(
                "the fit ({}) is not usable: {}",
                method.as_str(),
                verdict.reasons.join("; ")
            ),
            hint.join("\n"),
            verdict.causes.clone(),
        ));
    }
    let warnings = py.import("warnings")?;
    for n in &notes {
        warnings.call_method1("warn", (n.as_str(),))?;
    }
    let kin = inp.chain.kinematics(cal.params.as_slice());
    Ok(Calibration {
        chain: inp.chain,
        cal,
        kin,
        report_json: json,
        report,
        edits,
        source: inp.urdf.file_name.clone(),
        urdf_text: text,
        usable: verdict.usable,
        notes,
    })
}

/// Poses from arrays: `q` (N, dof), `x` (N, 3), `sigma` None / a number / (N,).
fn pose_set(
    py: Python<'_>,
    chain: &LibChain,
    name: &str,
    q: &Bound<'_, PyAny>,
    x: &Bound<'_, PyAny>,
    sigma: Option<&Bound<'_, PyAny>>,
) -> PyResult<PoseSet> {
    let (qs, n, _) = rows(
        q,
        &format!("{name} q"),
        Some(chain.dof()),
        "one joint vector per row",
    )?;
    let (xs, nx, _) = rows(
        x,
        &format!("{name} x"),
        Some(3),
        "one measured x, y, z per row",
    )?;
    if nx != n {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{name}: q has {n} rows but x has {nx}: one measured point per joint vector"
        )));
    }
    let names: Vec<String> = chain.joint_names().into_iter().map(String::from).collect();
    let mut set = PoseSet::unmeasured(&format!("<{name} array>"), names, qs.as_slice().to_vec());
    for (m, p) in set
        .measured_mut()
        .iter_mut()
        .zip(xs.as_slice().chunks_exact(3))
    {
        *m = Vector3::new(p[0], p[1], p[2]);
    }
    if let Some(s) = sigma.filter(|s| !s.is_none()) {
        let v = match s.extract::<f64>() {
            Ok(one) => vec![one; n],
            Err(_) => vector(s, "sigma", n)?,
        };
        for &s in &v {
            crate::options::sigma_m(py, "sigma", s)?;
        }
        set.set_sigma(Some(v));
    }
    Ok(set)
}

/// The stated σ from a `sigma` argument that is a number (default 1 mm).
fn stated_sigma(sigma: Option<&Bound<'_, PyAny>>) -> f64 {
    sigma.and_then(|s| s.extract::<f64>().ok()).unwrap_or(1e-3)
}

/// Calibrates ``chain`` from measured poses: joint vectors ``q`` ``(N, dof)`` and
/// measured tool points ``x`` ``(N, 3)`` (metres, in the measurement frame).
///
/// ``sigma``: the measurement σ per axis in metres (a number, or one per pose), default
/// 1 mm. ``method``: ``lm`` (default), ``ekf``, ``lsq``, ``kf``, ``axis``, ``axis+kf``.
/// ``params``: the groups ``lm`` and ``ekf`` estimate (list or comma-separated:
/// positions, orientations, offsets, base, tool; default positions, orientations, tool,
/// plus base when the measurements look like another frame). ``sweeps``: a sweeps CSV
/// path (the axis method; ``lm`` uses them as axis priors). ``validate``: held-out
/// ``(q, x)``. ``force``: return a fit that is not usable instead of raising
/// :class:`UnusableFitError`. Further keyword options as the CLI's flags (``kf_preset``,
/// ``kf_p0``, ``kf_q``, ``kf_r``, ``sigma_fixed``, ``plane_fit``, ``robust``,
/// ``max_iterations``, ``axis_priors``, ``ekf_preset``, ``ekf_passes``, ``keep_weak``,
/// ``fix``, ``free``, ``prior``, ``select``, ``axis_sigma``).
#[pyfunction]
#[pyo3(signature = (chain, q, x, sigma = None, method = None, params = None, sweeps = None, validate = None, force = false, **options_kw))]
#[allow(clippy::too_many_arguments)]
pub fn calibrate(
    py: Python<'_>,
    chain: &Chain,
    q: &Bound<'_, PyAny>,
    x: &Bound<'_, PyAny>,
    sigma: Option<&Bound<'_, PyAny>>,
    method: Option<&str>,
    params: Option<&Bound<'_, PyAny>>,
    sweeps: Option<PathBuf>,
    validate: Option<(Bound<'_, PyAny>, Bound<'_, PyAny>)>,
    force: bool,
    options_kw: Option<&Bound<'_, PyDict>>,
) -> PyResult<Calibration> {
    let m = parse_method(py, method)?;
    let opts = options(py, m, stated_sigma(sigma), params, options_kw)?;
    let lib = &chain.chain;
    let poses = pose_set(py, lib, "poses", q, x, sigma)?;
    let validate = validate
        .map(|(vq, vx)| pose_set(py, lib, "validate", &vq, &vx, None))
        .transpose()?;
    let sweeps = sweeps
        .map(|p| {
            read_sweeps(
                py,
                "sweeps",
                &p,
                lib,
                &urdfcal::data::ReadOptions::default(),
            )
        })
        .transpose()?;
    let inp = Inputs {
        urdf: chain.urdf.clone(),
        chain: chain.chain.clone(),
        tool: chain.tool,
        poses: Some(poses),
        sweeps,
        validate,
        params_given: params.is_some_and(|p| !p.is_none()),
        out_file: None,
    };
    run(py, inp, opts, force)
}

/// A data error with its hint naming the argument that gave the file (the CLI's
/// `at_flag`: `... (in the file of poses)`).
fn at_arg(py: Python<'_>, arg: &str, e: urdfcal::data::DataError) -> PyErr {
    let (message, hint) = crate::errors::data_message(e);
    raise(
        py,
        "DataError",
        message,
        hint.map(|h| format!("{h} (in the file of {arg})")),
    )
}

/// Reads a sweeps file of `chain`'s joints.
fn read_sweeps(
    py: Python<'_>,
    arg: &str,
    path: &std::path::Path,
    chain: &LibChain,
    read: &urdfcal::data::ReadOptions,
) -> PyResult<SweepSet> {
    let names = chain.joint_names();
    py.detach(|| SweepSet::from_path_with(path, Some(&names), read))
        .map_err(|e| at_arg(py, arg, e))
}

/// Reads a poses file (with measured positions) of `chain`'s joints.
fn read_poses(
    py: Python<'_>,
    arg: &str,
    path: &std::path::Path,
    chain: &LibChain,
    read: &urdfcal::data::ReadOptions,
) -> PyResult<PoseSet> {
    let names = chain.joint_names();
    py.detach(|| PoseSet::from_path_with(path, &names, read))
        .map_err(|e| at_arg(py, arg, e))
}

/// The CLI's mapping options (`--columns`, `--joint-map`, `--angles`, `--units`,
/// `--couple`) for `chain`.
fn read_options(
    py: Python<'_>,
    chain: &LibChain,
    columns: Option<&str>,
    joint_map: Option<&str>,
    angles: &str,
    units: &str,
    couple: Vec<String>,
) -> PyResult<urdfcal::data::ReadOptions> {
    use urdfcal::data::{Coupling, MappingError, ReadOptions};
    let err = |e: MappingError| {
        let example = match e.option {
            "columns" => "e.g. columns='x=x1,y=y1,z=z1,sigma=s'",
            "joint_map" => "e.g. joint_map='joint_1=j1,joint_2=j2'",
            "couple" => "e.g. couple=['joint_3=j3+j2']",
            "angles" => "angles='rad' or angles='deg'",
            _ => "units='m' or units='mm'",
        };
        option(
            py,
            format!("{} '{}': {}", e.option, e.entry, e.message),
            Some(example.into()),
        )
    };
    let mut o = ReadOptions {
        angles: angles.parse().map_err(err)?,
        lengths: units.parse().map_err(err)?,
        ..ReadOptions::default()
    };
    if let Some(c) = columns {
        o.columns = ReadOptions::parse_columns(c).map_err(err)?;
    }
    if let Some(j) = joint_map {
        o.joint_map = ReadOptions::parse_joint_map(j).map_err(err)?;
    }
    for c in &couple {
        o.couplings.push(c.parse::<Coupling>().map_err(err)?);
    }
    Ok(o.for_chain(chain))
}

/// Calibrates from files, as ``urdfcal calibrate`` does: the same defaults, checks,
/// messages and report (``calibrate --json``).
///
/// ``urdf`` (default: the embedded Baxter), ``base``, ``tip``, ``tool`` choose the
/// chain; ``poses``, ``sweeps``, ``validate`` are CSV paths read with the mapping
/// options ``columns``, ``joint_map``, ``angles``, ``units``, ``couple``. ``sigma`` is
/// the CLI's ``--sigma-mm`` in metres (default 1 mm). With ``out`` the corrected URDF is
/// written there (and the JSON report to ``report``), as the CLI writes them, unless
/// the fit is refused. Other arguments as :func:`calibrate`.
#[pyfunction]
#[pyo3(signature = (urdf = None, poses = None, sweeps = None, validate = None, base = None, tip = None, tool = (0.0, 0.0, 0.0), method = None, params = None, sigma = 1e-3, columns = None, joint_map = None, angles = "rad", units = "m", couple = vec![], out = None, report = None, force = false, **options_kw))]
#[allow(clippy::too_many_arguments)]
pub fn calibrate_files(
    py: Python<'_>,
    urdf: Option<PathBuf>,
    poses: Option<PathBuf>,
    sweeps: Option<PathBuf>,
    validate: Option<PathBuf>,
    base: Option<String>,
    tip: Option<String>,
    tool: (f64, f64, f64),
    method: Option<&str>,
    params: Option<&Bound<'_, PyAny>>,
    sigma: f64,
    columns: Option<&str>,
    joint_map: Option<&str>,
    angles: &str,
    units: &str,
    couple: Vec<String>,
    out: Option<PathBuf>,
    report: Option<PathBuf>,
    force: bool,
    options_kw: Option<&Bound<'_, PyDict>>,
) -> PyResult<Calibration> {
    let inputs: Vec<&PathBuf> = [&urdf, &poses, &sweeps, &validate]
        .into_iter()
        .flatten()
        .collect();
    for o in [&out, &report].into_iter().flatten() {
        let same = |p: &PathBuf| match (std::fs::canonicalize(p), std::fs::canonicalize(o)) {
            (Ok(a), Ok(b)) => a == b,
            _ => p == o,
        };
        if inputs.iter().any(|p| same(p)) {
            return Err(option(
                py,
                format!(
                    "{}: is an input: urdfcal never overwrites an input",
                    o.display()
                ),
                Some("write the corrected URDF to another file".into()),
            ));
        }
    }
    let robot = match &urdf {
        None => crate::robot::Robot {
            urdf: Arc::new(Urdf::baxter()),
            embedded: true,
        },
        Some(p) => {
            let u = py
                .detach(|| Urdf::from_file(p))
                .map_err(|e| LibError::from(e).into_py(py))?;
            crate::checks::urdf(&u).map_err(|e| e.into_py(py))?;
            crate::robot::Robot {
                urdf: Arc::new(u),
                embedded: false,
            }
        }
    };
    let (b, t) = crate::robot::chain_ends(&robot.urdf, robot.embedded, base, tip)
        .map_err(|e| e.into_py(py))?;
    let lib = urdfcal::model::Chain::new(&robot.urdf, &b, &t)
        .map_err(|e| LibError::Chain(e, None).into_py(py))?;
    if lib.dof() == 0 {
        return Err(raise(
            py,
            "ChainError",
            format!(
                "{}: the chain {} -> {} has no movable joint: there is nothing to calibrate (every joint column of the data would be ignored)",
                robot.urdf.file_name,
                lib.base_link(),
                lib.tip_link()
            ),
            Some("choose a chain with movable joints (base=, tip=)".into()),
        ));
    }
    let chain = Chain::new(
        py,
        robot.urdf.clone(),
        Arc::new(lib),
        Vector3::new(tool.0, tool.1, tool.2),
    )?;
    let m = parse_method(py, method)?;
    let opts = options(py, m, sigma, params, options_kw)?;
    let read = read_options(py, &chain.chain, columns, joint_map, angles, units, couple)?;
    let poses = poses
        .map(|p| read_poses(py, "poses", &p, &chain.chain, &read))
        .transpose()?;
    if m.needs_poses() && poses.is_none() {
        return Err(raise(
            py,
            "CalibrationError",
            format!("method '{}' needs measured poses", m.as_str()),
            Some("pass poses='P.csv' (or method='axis' with sweeps)".into()),
        ));
    }
    if m.needs_sweeps() && sweeps.is_none() {
        return Err(raise(
            py,
            "CalibrationError",
            format!("method '{}' needs sweeps", m.as_str()),
            Some("pass sweeps='S.csv', or use method='lm'".into()),
        ));
    }
    let sweeps = sweeps
        .map(|p| read_sweeps(py, "sweeps", &p, &chain.chain, &read))
        .transpose()?;
    let validate = validate
        .map(|p| read_poses(py, "validate", &p, &chain.chain, &read))
        .transpose()?;
    let inp = Inputs {
        urdf: chain.urdf.clone(),
        chain: chain.chain.clone(),
        tool: chain.tool,
        poses,
        sweeps,
        validate,
        params_given: params.is_some_and(|p| !p.is_none()),
        out_file: out.as_ref().map(|p| p.display().to_string()),
    };
    let cal = run(py, inp, opts, force)?;
    if let Some(o) = &out {
        write_file(py, o, cal.urdf_text.as_bytes())?;
        if let Some(r) = &report {
            write_file(py, r, cal.report_json.as_bytes())?;
        }
    }
    Ok(cal)
}

/// Writes `bytes` to `path` atomically (the library's `write_atomic`, as the CLI).
fn write_file(py: Python<'_>, path: &std::path::Path, bytes: &[u8]) -> PyResult<()> {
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
        let dof = self.chain.dof();
        let (qs, n, _) = rows(q, "q", Some(dof), "one joint vector per row")?;
        let mut out = vec![0.0; 3 * n];
        let slice = qs.as_slice();
        let kin = &self.kin;
        py.detach(|| positions(kin, slice, dof, &mut out));
        matrix(py, out, n, 3)
    }

    /// Position errors ``|predict(q) - x|`` per pose (metres): ``(N,)``.
    fn errors<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let dof = self.chain.dof();
        let (qs, n, _) = rows(q, "q", Some(dof), "one joint vector per row")?;
        let (xs, nx, _) = rows(x, "x", Some(3), "one measured x, y, z per row")?;
        if nx != n {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "q has {n} rows but x has {nx}: one measured point per joint vector"
            )));
        }
        let mut out = vec![0.0; 3 * n];
        let (slice, xsl) = (qs.as_slice(), xs.as_slice());
        let kin = &self.kin;
        let e: Vec<f64> = py.detach(|| {
            positions(kin, slice, dof, &mut out);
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
