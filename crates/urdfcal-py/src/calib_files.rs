//! `calibrate_files`: a calibration from files, as `urdfcal calibrate` reads them (the
//! same mapping options, checks and messages).

use crate::calib::{write_file, Calibration};
use crate::errors::{option, raise, LibError};
use crate::flow::{run, Inputs};
use crate::options::{method as parse_method, options};
use crate::robot::Chain;
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Arc;
use urdfcal::data::{PoseSet, SweepSet};
use urdfcal::model::Chain as LibChain;
use urdfcal::urdf::Urdf;

/// A data error with its hint naming the argument that gave the file (the CLI's
/// `at_flag`: `... (in the file of poses)`).
pub fn at_arg(py: Python<'_>, arg: &str, e: urdfcal::data::DataError) -> PyErr {
    let (message, hint) = crate::errors::data_message(e);
    raise(
        py,
        "DataError",
        message,
        hint.map(|h| format!("{h} (in the file of {arg})")),
    )
}

/// Reads a sweeps file of `chain`'s joints, with the CLI's checks of its joint values.
pub fn read_sweeps(
    py: Python<'_>,
    arg: &str,
    path: &std::path::Path,
    chain: &LibChain,
    read: &urdfcal::data::ReadOptions,
) -> PyResult<SweepSet> {
    let names = chain.joint_names();
    let s = py
        .detach(|| SweepSet::from_path_with(path, Some(&names), read))
        .map_err(|e| at_arg(py, arg, e))?;
    crate::checks::sweeps_file(py, arg, &s, chain)?;
    Ok(s)
}

/// Reads a poses file (with measured positions) of `chain`'s joints, with the CLI's
/// checks of its joint values.
fn read_poses(
    py: Python<'_>,
    arg: &str,
    path: &std::path::Path,
    chain: &LibChain,
    read: &urdfcal::data::ReadOptions,
) -> PyResult<PoseSet> {
    let names = chain.joint_names();
    let p = py
        .detach(|| PoseSet::from_path_with(path, &names, read))
        .map_err(|e| at_arg(py, arg, e))?;
    crate::checks::poses_file(py, arg, &p, chain)?;
    Ok(p)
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
            crate::checks::urdf(py, &u)?;
            crate::robot::Robot {
                urdf: Arc::new(u),
                embedded: false,
            }
        }
    };
    let (b, t) = crate::robot::chain_ends(&robot.urdf, robot.embedded, base, tip)
        .map_err(|e| e.into_py(py))?;
    let lib = urdfcal::model::Chain::new(&robot.urdf, &b, &t)
        .map_err(|e| crate::robot::chain_error(&robot.urdf, &b, e).into_py(py))?;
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
