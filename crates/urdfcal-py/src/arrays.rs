//! numpy arrays in and out: any memory layout in (C, Fortran, strided views: copied
//! when not C-contiguous), float64 only (a clear `ValueError` otherwise), C-ordered
//! arrays out.

use numpy::{
    PyArray1, PyArray2, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A row-major copy (or borrow) of a 2-D float64 array with `cols` columns.
pub enum Rows<'py> {
    /// C-contiguous: read in place.
    Borrowed(numpy::PyReadonlyArray2<'py, f64>),
    /// Any other layout: copied.
    Owned(Vec<f64>),
}

impl Rows<'_> {
    /// The values, row after row.
    pub fn as_slice(&self) -> &[f64] {
        match self {
            Rows::Borrowed(a) => a.as_slice().expect("checked contiguous"),
            Rows::Owned(v) => v,
        }
    }
}

/// `obj` as an `(N, cols)` float64 array (`cols = None`: any width). Lists and other
/// array-likes go through `numpy.asarray(obj, dtype=float64)`; a numpy array must
/// already be float64 (no silent cast of integers or float32).
pub fn rows<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    cols: Option<usize>,
    what: &str,
) -> PyResult<(Rows<'py>, usize, usize)> {
    let py = obj.py();
    let arr = if obj.cast::<PyUntypedArray>().is_ok() {
        obj.clone()
    } else {
        let np = py.import("numpy")?;
        let kw = pyo3::types::PyDict::new(py);
        kw.set_item("dtype", np.getattr("float64")?)?;
        let tname = obj.get_type().name()?.to_string();
        np.call_method("asarray", (obj,), Some(&kw)).map_err(|e| {
            PyValueError::new_err(format!(
                "{name}: expected an (N, {}) float64 array, got {tname} that numpy cannot convert: {e}",
                cols.map_or("M".to_string(), |c| c.to_string()),
            ))
        })?
    };
    let untyped = arr.cast::<PyUntypedArray>()?;
    let shape: Vec<usize> = untyped.shape().to_vec();
    let want = cols.map_or("M".to_string(), |c| c.to_string());
    if shape.len() != 2 || cols.is_some_and(|c| shape[1] != c) {
        let fix = if shape.len() == 1 && cols == Some(shape[0]) {
            format!(" (one {what}: pass {name}[None, :] or {name}.reshape(1, -1))")
        } else {
            String::new()
        };
        return Err(PyValueError::new_err(format!(
            "{name}: expected shape (N, {want}) ({what}), got {shape:?}{fix}"
        )));
    }
    let dtype = untyped.dtype();
    let is_f64 = dtype.is_equiv_to(&numpy::dtype::<f64>(py));
    if !is_f64 {
        return Err(PyValueError::new_err(format!(
            "{name}: expected dtype float64, got {}; convert with {name}.astype(numpy.float64)",
            dtype
        )));
    }
    let typed = arr.cast::<PyArray2<f64>>()?.readonly();
    let (n, m) = (shape[0], shape[1]);
    let rows = if typed.is_c_contiguous() {
        Rows::Borrowed(typed)
    } else {
        Rows::Owned(typed.as_array().iter().copied().collect())
    };
    if rows.as_slice().iter().any(|v| !v.is_finite()) {
        let k = rows
            .as_slice()
            .iter()
            .position(|v| !v.is_finite())
            .unwrap_or(0);
        return Err(PyValueError::new_err(format!(
            "{name}[{}, {}]: {} is not a finite number",
            k / m.max(1),
            k % m.max(1),
            rows.as_slice()[k]
        )));
    }
    Ok((rows, n, m))
}

/// `obj` as a 1-D float64 vector of `len` values.
pub fn vector(obj: &Bound<'_, PyAny>, name: &str, len: usize) -> PyResult<Vec<f64>> {
    let py = obj.py();
    let np = py.import("numpy")?;
    let arr = np.call_method1("asarray", (obj,))?;
    let untyped = arr.cast::<PyUntypedArray>()?;
    if untyped.ndim() != 1 || untyped.shape()[0] != len {
        return Err(PyValueError::new_err(format!(
            "{name}: expected {len} values (shape ({len},)), got shape {:?}",
            untyped.shape()
        )));
    }
    if !untyped.dtype().is_equiv_to(&numpy::dtype::<f64>(py)) {
        let kind: String = untyped.dtype().getattr("kind")?.extract()?;
        if !matches!(kind.as_str(), "i" | "u" | "f") {
            return Err(PyValueError::new_err(format!(
                "{name}: expected numbers, got dtype {}",
                untyped.dtype()
            )));
        }
    }
    let v: Vec<f64> = arr
        .call_method1("astype", (np.getattr("float64")?,))?
        .extract()?;
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{name}: {x} is not a finite number"
        )));
    }
    Ok(v)
}

/// An owned row-major buffer as an `(n, m)` array.
pub fn matrix(
    py: Python<'_>,
    v: Vec<f64>,
    n: usize,
    m: usize,
) -> PyResult<Bound<'_, PyArray2<f64>>> {
    PyArray1::from_vec(py, v).reshape([n, m])
}
