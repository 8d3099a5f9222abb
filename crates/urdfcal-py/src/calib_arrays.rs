//! `calibrate`: a calibration from arrays (joint vectors and measured points), and the
//! pose sets made of arrays that `compare` uses too.

use crate::arrays::{rows, vector};
use crate::calib::Calibration;
use crate::errors::option;
use crate::flow::{run, Inputs};
use crate::options::{method as parse_method, options};
use crate::robot::Chain;
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use urdfcal::data::{PoseSet, SweepSet};
use urdfcal::model::Chain as LibChain;

/// Poses from arrays: `q` (N, dof), `x` (N, 3), `sigma` None / a number / (N,).
pub fn pose_set(
    py: Python<'_>,
    chain: &LibChain,
    name: &str,
    q: &Bound<'_, PyAny>,
    x: &Bound<'_, PyAny>,
    sigma: Option<&Bound<'_, PyAny>>,
) -> PyResult<PoseSet> {
    let (qs, n) = crate::checks::joint_rows(q, &format!("{name} q"), chain)?;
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

/// The `sweeps` argument: a sweeps CSV path, or a dict of arrays: ``joint`` (N names of
/// the swept joint), ``q`` ``(N, dof)``, ``x`` ``(N, 3)`` and optionally ``target`` (N
/// names). The arrays go through the CSV reader (as the file they would be written to,
/// named `<sweeps array>`: line `r + 2` is row `r`), so that both forms are grouped and
/// checked alike.
fn sweeps_arg(py: Python<'_>, chain: &LibChain, s: &Bound<'_, PyAny>) -> PyResult<SweepSet> {
    use std::fmt::Write;
    let read = urdfcal::data::ReadOptions::default();
    if let Ok(path) = s.extract::<PathBuf>() {
        return crate::calib_files::read_sweeps(py, "sweeps", &path, chain, &read);
    }
    let shape = || {
        option(
            py,
            "sweeps: expected a CSV path or a dict of arrays 'joint', 'q', 'x' (and 'target')",
            Some("e.g. sweeps={'joint': names, 'q': q, 'x': x}, one row per measured point".into()),
        )
    };
    let d = s.cast::<PyDict>().map_err(|_| shape())?;
    let item = |k: &str| d.get_item(k)?.ok_or_else(shape);
    let names = |k: &str, v: Bound<'_, PyAny>| -> PyResult<Vec<String>> {
        let v: Vec<String> = v.extract().map_err(|_| shape())?;
        if let Some(bad) = v.iter().find(|s| s.contains([',', '\n', '\r', '"'])) {
            return Err(option(
                py,
                format!("sweeps {k}: '{bad}' is not a joint or target name"),
                None,
            ));
        }
        Ok(v)
    };
    let joint = names("joint", item("joint")?)?;
    let target = d
        .get_item("target")?
        .map(|t| names("target", t))
        .transpose()?;
    let (qs, n) = crate::checks::joint_rows(&item("q")?, "sweeps q", chain)?;
    let (xs, nx, _) = rows(
        &item("x")?,
        "sweeps x",
        Some(3),
        "one measured x, y, z per row",
    )?;
    if nx != n || joint.len() != n || target.as_ref().is_some_and(|t| t.len() != n) {
        return Err(option(
            py,
            format!(
                "sweeps: q has {n} rows, x {nx}, joint {}{}: one of each per measured point",
                joint.len(),
                target
                    .as_ref()
                    .map_or(String::new(), |t| format!(", target {}", t.len()))
            ),
            None,
        ));
    }
    let cols = chain.joint_names();
    let mut csv = format!(
        "joint,{}{},x,y,z\n",
        if target.is_some() { "target," } else { "" },
        cols.join(",")
    );
    let (q, x, dof) = (qs.as_slice(), xs.as_slice(), cols.len());
    for i in 0..n {
        csv.push_str(&joint[i]);
        if let Some(t) = &target {
            let _ = write!(csv, ",{}", t[i]);
        }
        for v in q[i * dof..(i + 1) * dof].iter().chain(&x[3 * i..3 * i + 3]) {
            let _ = write!(csv, ",{v}");
        }
        csv.push('\n');
    }
    let set = SweepSet::read_with(csv.as_bytes(), "<sweeps array>", Some(&cols), &read)
        .map_err(|e| crate::calib_files::at_arg(py, "sweeps", e))?;
    crate::checks::sweeps_file(py, "sweeps", &set, chain)?;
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
/// path or a dict of arrays ``joint`` (N swept joint names), ``q`` ``(N, dof)``, ``x``
/// ``(N, 3)``, optionally ``target`` (the axis method; ``lm`` uses them as axis priors). ``validate``: held-out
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
    sweeps: Option<&Bound<'_, PyAny>>,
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
        .filter(|s| !s.is_none())
        .map(|s| sweeps_arg(py, lib, s))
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
