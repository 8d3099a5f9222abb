//! The estimation options of `calibrate` and `calibrate_files` as keyword arguments:
//! the CLI's flags (`calibrate --help`) with `_` for `-`, SI units (`sigma` in metres
//! where the CLI has `--sigma-mm`), checked as the CLI checks them.

use crate::errors::option;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::str::FromStr;
use urdfcal::axis::PlaneMethod;
use urdfcal::calibrate::{
    CalibrateOptions, CvOptions, EkfPreset, GroupPriors, KfConfig, KfPreset, Method,
};
use urdfcal::estimate::lm::Loss;

/// The groups `lm` and `ekf` estimate by default (the CLI's `DEFAULT_GROUPS`).
pub const DEFAULT_GROUPS: &str = "positions,orientations,tool";

/// The option keywords, for the message of an unknown one.
pub const KEYS: [&str; 17] = [
    "kf_preset",
    "kf_p0",
    "kf_q",
    "kf_r",
    "sigma_fixed",
    "plane_fit",
    "robust",
    "max_iterations",
    "axis_priors",
    "ekf_preset",
    "ekf_passes",
    "keep_weak",
    "fix",
    "free",
    "prior",
    "select",
    "axis_sigma",
];

/// One of an option enum's spellings.
fn choice<T: Copy + FromStr>(
    py: Python<'_>,
    key: &str,
    s: &str,
    all: &[T],
    name: fn(T) -> &'static str,
) -> PyResult<T> {
    s.parse::<T>().map_err(|_| {
        let names: Vec<&str> = all.iter().map(|&v| name(v)).collect();
        option(
            py,
            format!("{key}: unknown value '{s}'"),
            Some(format!("choose one of: {}", names.join(", "))),
        )
    })
}

/// The method (`None`: lm, as the CLI).
pub fn method(py: Python<'_>, m: Option<&str>) -> PyResult<Method> {
    match m {
        None => Ok(Method::Lm),
        Some(s) => choice(py, "method", s, &Method::ALL, Method::as_str),
    }
}

/// A list of names given as a list or a comma-separated string.
fn names(v: &Bound<'_, PyAny>) -> PyResult<Vec<String>> {
    let list: Vec<String> = match v.extract::<String>() {
        Ok(s) => s.split(',').map(str::to_string).collect(),
        Err(_) => v.extract()?,
    };
    Ok(list
        .into_iter()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect())
}

/// A per-axis σ in metres: finite, 0 <= σ <= 1 m (the CLI's `--sigma-mm` rule).
pub fn sigma_m(py: Python<'_>, key: &str, s: f64) -> PyResult<f64> {
    if !(s.is_finite() && s >= 0.0) {
        return Err(option(
            py,
            format!("{key} must be a non-negative number, got {s} (0 means noise-free)"),
            Some(format!("give {key} in metres, e.g. {key}=0.001 for 1 mm")),
        ));
    }
    if s > 1.0 {
        return Err(option(
            py,
            format!("{key} {s} m is beyond the plausibility limit of 1 m"),
            Some(format!("{key} is in metres, e.g. {key}=0.001 for 1 mm")),
        ));
    }
    Ok(s)
}

/// The library options from the method, the stated σ (metres), the groups and the
/// keyword options; also whether `params` was given (the frame check adds `base` only
/// when not).
pub fn options(
    py: Python<'_>,
    method: Method,
    sigma: f64,
    params: Option<&Bound<'_, PyAny>>,
    kw: Option<&Bound<'_, PyDict>>,
) -> PyResult<CalibrateOptions> {
    let get = |k: &str| -> PyResult<Option<Bound<'_, PyAny>>> {
        match kw {
            Some(d) => Ok(d.get_item(k)?.filter(|v| !v.is_none())),
            None => Ok(None),
        }
    };
    if let Some(d) = kw {
        for k in d.keys() {
            let k: String = k.extract()?;
            if !KEYS.contains(&k.as_str()) {
                return Err(option(
                    py,
                    format!("unknown option '{k}'"),
                    Some(format!("the options are: {}", KEYS.join(", "))),
                ));
            }
        }
    }
    let f = |k: &str| -> PyResult<Option<f64>> { get(k)?.map(|v| v.extract()).transpose() };
    let b = |k: &str| -> PyResult<Option<bool>> { get(k)?.map(|v| v.extract()).transpose() };
    let u = |k: &str| -> PyResult<Option<usize>> { get(k)?.map(|v| v.extract()).transpose() };
    let s = |k: &str| -> PyResult<Option<String>> { get(k)?.map(|v| v.extract()).transpose() };
    let kf = KfConfig {
        preset: match s("kf_preset")? {
            Some(p) => choice(py, "kf_preset", &p, &KfPreset::ALL, KfPreset::as_str)?,
            None => KfPreset::Statistical,
        },
        p0: f("kf_p0")?,
        q: f("kf_q")?,
        r: f("kf_r")?,
    };
    for (name, v) in [("kf_p0", kf.p0), ("kf_q", kf.q), ("kf_r", kf.r)] {
        if let Some(v) = v {
            if !(v.is_finite() && v >= 0.0) {
                return Err(option(
                    py,
                    format!("{name} must be a non-negative number (m²), got {v}"),
                    None,
                ));
            }
            if name == "kf_r" && v == 0.0 {
                return Err(option(
                    py,
                    "kf_r must be positive (m²), got 0: the filter needs a measurement covariance R > 0",
                    Some("kf_r is the filter's R in m² (1e-6 for 1 mm per axis); leave kf_r out to use R = σ² from sigma".into()),
                ));
            }
        }
    }
    let mut opts = CalibrateOptions {
        method,
        kf,
        sigma_m: urdfcal::data::sigma_floored(sigma_m(py, "sigma", sigma)?),
        sigma_fixed: b("sigma_fixed")?.unwrap_or(false),
        ..CalibrateOptions::default()
    };
    if let Some(p) = s("plane_fit")? {
        opts.axis.plane_method =
            choice(py, "plane_fit", &p, &PlaneMethod::ALL, PlaneMethod::as_str)?;
    }
    if let Some(a) = f("axis_sigma")? {
        if !(a.is_finite() && a > 0.0 && a <= 1.0) {
            return Err(option(
                py,
                format!("axis_sigma must be positive and at most 1 m, got {a}"),
                None,
            ));
        }
        opts.axis.sigma = Some(a);
    }
    let groups: Vec<String> = match params {
        Some(p) if !p.is_none() => names(p)?,
        _ => DEFAULT_GROUPS.split(',').map(String::from).collect(),
    };
    let nl = &mut opts.nonlinear;
    nl.groups = groups
        .iter()
        .map(|g| g.parse())
        .collect::<Result<_, _>>()
        .map_err(|e| {
            option(
                py,
                format!("params: {e}"),
                Some("e.g. params=['positions', 'orientations', 'tool']".into()),
            )
        })?;
    if let Some(r) = s("robust")? {
        nl.loss = r
            .parse::<Loss>()
            .map_err(|e| option(py, format!("robust {e}"), None))?;
    }
    let max_iterations = u("max_iterations")?.unwrap_or(100);
    let passes = u("ekf_passes")?.unwrap_or(1);
    if max_iterations == 0 || passes == 0 {
        return Err(option(
            py,
            "max_iterations and ekf_passes must be at least 1",
            None,
        ));
    }
    nl.max_iterations = max_iterations;
    nl.use_sweeps = b("axis_priors")?.unwrap_or(true);
    nl.ekf.passes = passes;
    if let Some(p) = s("ekf_preset")? {
        nl.ekf.preset = choice(py, "ekf_preset", &p, &EkfPreset::ALL, EkfPreset::as_str)?;
    }
    nl.weak.keep = b("keep_weak")?.unwrap_or(false);
    for (key, target) in [("fix", &mut nl.fix), ("free", &mut nl.free)] {
        if let Some(v) = get(key)? {
            *target = names(&v)?;
            if target.is_empty() {
                return Err(option(
                    py,
                    format!("{key}: no parameter named"),
                    Some(format!("e.g. {key}=['left_w2.dphi.*', 'tool.z']")),
                ));
            }
        }
    }
    if let Some(p) = s("prior")? {
        nl.priors = Some(p.parse::<GroupPriors>().map_err(|e| {
            option(
                py,
                format!("prior: {e}"),
                Some("e.g. prior='positions=5mm,orientations=10mrad,tool=5mm'".into()),
            )
        })?);
    }
    if let Some(c) = s("select")? {
        nl.select = Some(c.parse::<CvOptions>().map_err(|e| {
            option(
                py,
                format!("select: {e}"),
                Some("e.g. select='cv' or select='cv:10'".into()),
            )
        })?);
    }
    Ok(opts)
}
