//! Python objects ↔ TOML values, without a detour through JSON text (whose float parsing
//! in serde_json is not exactly round-trip by default): Python floats are IEEE doubles,
//! TOML floats too, and the `toml` crate writes and reads them exactly.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyMapping, PyString, PyTuple};

use crate::args::value_error;

/// `obj` (nested dicts or other mappings with str keys, lists/tuples, str, bool, int, float; numpy arrays
/// and scalars through `tolist()`/`item()`) as a TOML value. `path` is the dotted key of
/// `obj`, for error messages.
pub(crate) fn py_to_toml(obj: &Bound<'_, PyAny>, path: &str) -> PyResult<toml::Value> {
    let at = || {
        if path.is_empty() {
            "the value".to_string()
        } else {
            format!("`{path}`")
        }
    };
    if obj.is_none() {
        return Err(value_error(format!(
            "{}: None has no TOML representation (leave the key out to use its default)",
            at()
        )));
    }
    if obj.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        let v: i64 = obj
            .extract()
            .map_err(|_| value_error(format!("{}: integer out of the 64-bit range", at())))?;
        return Ok(toml::Value::Integer(v));
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(obj.extract()?));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(obj.extract()?));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in d.iter() {
            let key: String = k.extract().map_err(|_| {
                value_error(format!(
                    "{}: keys must be str, got {}",
                    at(),
                    k.repr().map_or_else(|_| "?".into(), |r| r.to_string())
                ))
            })?;
            let sub = if path.is_empty() {
                key.clone()
            } else {
                format!("{path}.{key}")
            };
            table.insert(key, py_to_toml(&v, &sub)?);
        }
        return Ok(toml::Value::Table(table));
    }
    if let Ok(m) = obj.cast::<PyMapping>() {
        let d = PyDict::new(obj.py());
        for item in m.items()? {
            let (k, v): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item.extract()?;
            d.set_item(k, v)?;
        }
        return py_to_toml(&d, path);
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, v) in obj.try_iter()?.enumerate() {
            out.push(py_to_toml(&v?, &format!("{path}[{i}]"))?);
        }
        return Ok(toml::Value::Array(out));
    }
    // numpy arrays (tolist) and numpy scalars (item).
    for method in ["tolist", "item"] {
        if obj.hasattr(method)? {
            let plain = obj.call_method0(method)?;
            if !plain.is(obj) {
                return py_to_toml(&plain, path);
            }
        }
    }
    Err(value_error(format!(
        "{}: cannot convert a {} to TOML (use dict, list, str, bool, int or float)",
        at(),
        obj.get_type().name()?
    )))
}

/// A TOML value as a Python object (tables → dict, arrays → list, datetimes → str).
pub(crate) fn toml_to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => f.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(a) => {
            let list = PyList::empty(py);
            for x in a {
                list.append(toml_to_py(py, x)?)?;
            }
            list.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, toml_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}
