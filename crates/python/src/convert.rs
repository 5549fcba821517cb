//! Rust results as Python objects.
//!
//! The numbers go through the very serde serialisation the command line's
//! `--json` uses (`serde_json::Value`, then Python objects), so Python and
//! the CLI cannot drift: same keys, same values, `null` (→ `None`) where the
//! JSON has `null`. Curves become numpy arrays that own the Rust buffers
//! (no copy).

use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde::Serialize;
use serde_json::Value;

use crate::errors::IntoPyResult;

/// `value` as the command line's JSON would hold it, as Python objects.
pub fn to_python<'py>(py: Python<'py>, value: &impl Serialize) -> PyResult<Bound<'py, PyAny>> {
    let json = serde_json::to_value(value).py()?;
    json_to_python(py, &json)
}

/// A result as the JSON the command line prints, after the command line's
/// last guard ([`rowdyn::finite::check_finite`]): a non-finite number is a
/// `ValueError` naming its key, never a silent `None`. Runs without the GIL.
pub fn json_value(value: &impl Serialize) -> PyResult<Value> {
    rowdyn::finite::check_finite(value).py()?;
    serde_json::to_value(value).py()
}

/// A JSON value as Python objects (`dict`, `list`, `int`, `float`, `str`, `bool`, `None`).
pub fn json_to_python<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => {
            if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(json_to_python(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, json_to_python(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// A 1-D float array owning `values`.
pub fn array1(py: Python<'_>, values: Vec<f64>) -> Bound<'_, PyAny> {
    PyArray1::from_vec(py, values).into_any()
}

/// A 2-D float array, one row per entry of `rows` (all of length `width`;
/// a missing row is `NaN`s).
pub fn array2<'py>(py: Python<'py>, rows: &[Option<&[f64]>], width: usize) -> PyResult<Bound<'py, PyAny>> {
    let mut flat = Vec::with_capacity(rows.len() * width);
    for row in rows {
        match row {
            Some(r) if r.len() == width => flat.extend_from_slice(r),
            Some(r) => {
                return Err(pyo3::exceptions::PyRuntimeError::new_err(format!(
                    "rowdyn internal error: a curve of {} samples where {width} were expected",
                    r.len()
                )))
            }
            None => flat.extend(std::iter::repeat_n(f64::NAN, width)),
        }
    }
    Ok(PyArray1::from_vec(py, flat).reshape([rows.len(), width])?.into_any())
}
