//! Argument checks shared by the bindings: numpy arrays of the right dtype, shape and
//! memory layout, finite values, and the errors that go with them.
//!
//! Every check raises `ValueError` with a message naming the argument; the Python facade
//! converts array-likes with `np.require(x, dtype, ["C", "A"])` before calling in, so a
//! user only sees these errors for wrong shapes or values.

use numpy::{Element, PyArrayDyn, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PySlice};

/// A `ValueError` with a message.
pub(crate) fn value_error(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// An `OSError` (`FileNotFoundError` for a missing file) for an I/O failure on `path`.
pub(crate) fn io_error(path: &std::path::Path, e: &std::io::Error) -> PyErr {
    let msg = format!("{}: {e}", path.display());
    if e.kind() == std::io::ErrorKind::NotFound {
        PyFileNotFoundError::new_err(msg)
    } else {
        PyOSError::new_err(msg)
    }
}

/// What `obj` is, for error messages (`an array of dtype int64`, `a list`).
fn describe(obj: &Bound<'_, PyAny>) -> String {
    match obj.cast::<PyUntypedArray>() {
        Ok(a) => format!("an array of dtype {}", a.dtype()),
        Err(_) => obj
            .get_type()
            .name()
            .map_or_else(|_| "an object".to_string(), |n| format!("a {n}")),
    }
}

/// The shape and a row-major copy of a C-contiguous numpy array of element type `T`
/// (`dtype` names it in messages, `shape` the expected shape, e.g. ` of shape (53,)`).
fn array_of<T: Element + Copy>(
    obj: &Bound<'_, PyAny>,
    what: &str,
    dtype: &str,
    shape: &str,
) -> PyResult<(Vec<usize>, Vec<T>)> {
    let arr = obj.cast::<PyArrayDyn<T>>().map_err(|_| {
        value_error(format!(
            "{what} must be a numpy {dtype} array (native byte order){shape}, got {}",
            describe(obj)
        ))
    })?;
    if !arr.is_c_contiguous() {
        return Err(value_error(format!(
            "{what} must be a C-contiguous array (pass it through np.ascontiguousarray)"
        )));
    }
    let ro = arr
        .try_readonly()
        .map_err(|e| value_error(format!("{what} cannot be borrowed: {e}")))?;
    let s = ro
        .as_slice()
        .map_err(|e| value_error(format!("{what} is not contiguous and aligned: {e}")))?;
    Ok((arr.shape().to_vec(), s.to_vec()))
}

/// Position and value of the first non-finite entry of `values`, as an error.
fn check_finite(values: &[f64], cols: usize, what: &str) -> PyResult<()> {
    match values.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(k) if cols > 0 => Err(value_error(format!(
            "{what}[{}, {}] = {} is not finite",
            k / cols,
            k % cols,
            values[k]
        ))),
        Some(k) => Err(value_error(format!(
            "{what}[{k}] = {} is not finite",
            values[k]
        ))),
    }
}

/// A 1-D `float64` array (of length `len` when given); non-finite values are an error
/// unless `allow_non_finite`.
pub(crate) fn f64_vector(
    obj: &Bound<'_, PyAny>,
    len: Option<usize>,
    what: &str,
    allow_non_finite: bool,
) -> PyResult<Vec<f64>> {
    let want = len.map_or("(n,)".to_string(), |n| format!("({n},)"));
    let (shape, v) = array_of::<f64>(obj, what, "float64", &format!(" of shape {want}"))?;
    let ok = shape.len() == 1 && len.is_none_or(|n| shape[0] == n);
    if !ok {
        return Err(value_error(format!(
            "{what} must have shape {want}, got shape {shape:?}"
        )));
    }
    if !allow_non_finite {
        check_finite(&v, 0, what)?;
    }
    Ok(v)
}

/// A 2-D `float64` array of shape (n, `cols`) with finite values, as rows.
pub(crate) fn f64_rows(obj: &Bound<'_, PyAny>, cols: usize, what: &str) -> PyResult<Vec<Vec<f64>>> {
    let (shape, v) = array_of::<f64>(obj, what, "float64", &format!(" of shape (n, {cols})"))?;
    if shape.len() != 2 || shape[1] != cols {
        return Err(value_error(format!(
            "{what} must have shape (n, {cols}), got shape {shape:?}"
        )));
    }
    check_finite(&v, cols, what)?;
    Ok(v.chunks(cols).map(<[f64]>::to_vec).collect())
}

/// A 1-D `int64` array.
pub(crate) fn i64_vector(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<i64>> {
    let (shape, v) = array_of::<i64>(obj, what, "int64", "")?;
    if shape.len() != 1 {
        return Err(value_error(format!(
            "{what} must be 1-D, got shape {shape:?}"
        )));
    }
    Ok(v)
}

/// A 1-D `bool` array of length `len`.
pub(crate) fn bool_vector(obj: &Bound<'_, PyAny>, len: usize, what: &str) -> PyResult<Vec<bool>> {
    let (shape, v) = array_of::<bool>(obj, what, "bool", "")?;
    if shape != [len] {
        return Err(value_error(format!(
            "{what} must have shape ({len},), got shape {shape:?}"
        )));
    }
    Ok(v)
}

/// A list of optional strings of length `len`.
pub(crate) fn optional_strings(
    obj: &Bound<'_, PyAny>,
    len: usize,
    what: &str,
) -> PyResult<Vec<Option<String>>> {
    let v: Vec<Option<String>> = obj.extract().map_err(|_| {
        value_error(format!(
            "{what} must be a sequence of str or None, got {}",
            describe(obj)
        ))
    })?;
    if v.len() != len {
        return Err(value_error(format!(
            "{what} must have {len} entries, got {}",
            v.len()
        )));
    }
    Ok(v)
}

/// A `(rows, cols)` `float64` numpy array from rows (each of length `cols`).
pub(crate) fn rows_out<'py>(
    py: Python<'py>,
    rows: &[Vec<f64>],
    cols: usize,
) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
    use numpy::IntoPyArray;
    let mut data = Vec::with_capacity(rows.len() * cols);
    for (i, r) in rows.iter().enumerate() {
        if r.len() != cols {
            return Err(value_error(format!(
                "internal: row {i} has {} values, expected {cols}",
                r.len()
            )));
        }
        data.extend_from_slice(r);
    }
    let a = numpy::ndarray::Array2::from_shape_vec((rows.len(), cols), data)
        .map_err(|e| value_error(format!("internal: {e}")))?;
    Ok(a.into_pyarray(py))
}

/// A `(rows, N)` `float64` numpy array from fixed-size rows.
pub(crate) fn fixed_rows_out<'py, const N: usize>(
    py: Python<'py>,
    rows: &[[f64; N]],
) -> Bound<'py, numpy::PyArray2<f64>> {
    use numpy::IntoPyArray;
    let data: Vec<f64> = rows.iter().flatten().copied().collect();
    numpy::ndarray::Array2::from_shape_vec((rows.len(), N), data)
        .expect("rows × N values")
        .into_pyarray(py)
}

/// `obj` through `numpy.require(obj, dtype, ["C", "A"])`: a C-contiguous, aligned array of
/// `dtype`, copied only when needed (what lets the checks above take any array-like).
pub(crate) fn require<'py>(
    obj: &Bound<'py, PyAny>,
    dtype: &str,
    what: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let py = obj.py();
    py.import("numpy")?
        .call_method1("require", (obj, dtype, ["C", "A"]))
        .map_err(|e| value_error(format!("{what} must be an array of numbers: {e}")))
}

/// An optional non-negative integer argument (`None` stays `None`); booleans, negative
/// numbers and non-integers are a `ValueError` naming `what`.
pub(crate) fn count(obj: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Option<u64>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(None);
    };
    let bad = || {
        let repr = obj.repr().map_or_else(|_| "?".into(), |r| r.to_string());
        value_error(format!("{what} must be a non-negative integer, got {repr}"))
    };
    if obj.is_instance_of::<pyo3::types::PyBool>() {
        return Err(bad());
    }
    let index = obj.call_method0("__index__").map_err(|_| bad())?;
    index.extract::<u64>().map(Some).map_err(|_| bad())
}

/// A 1-D numpy array of str (dtype `<U…`).
pub(crate) fn str_array<'py>(py: Python<'py>, items: &[&str]) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", np.getattr("str_")?)?;
    np.call_method("array", (PyList::new(py, items)?,), Some(&kwargs))
}

/// A 1-D numpy object array of str or None.
pub(crate) fn object_array<'py>(
    py: Python<'py>,
    items: &[Option<&str>],
) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "object")?;
    let a = np.call_method("empty", (items.len(),), Some(&kwargs))?;
    a.set_item(PySlice::full(py), PyList::new(py, items)?)?;
    Ok(a)
}

/// A new 1-D numpy array of the values of `items`.
pub(crate) fn column<'py, T, E: Element>(
    py: Python<'py>,
    items: &[T],
    f: impl Fn(&T) -> E,
) -> Bound<'py, numpy::PyArray1<E>> {
    numpy::PyArray1::from_vec(py, items.iter().map(f).collect())
}
