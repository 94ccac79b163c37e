//! NumPy arrays on the way in: 1-D, real, finite. A C-contiguous float64 (or, for the Allan
//! estimators, float32 or integer) array is read in place, without a copy; anything else
//! array-like goes through `numpy.asarray` (and `ascontiguousarray` for strided views) once.

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// A rate record for the estimators, in the dtype it came in.
pub enum Rate<'py> {
    /// float64 (also what bool and float16 become).
    F64(PyReadonlyArray1<'py, f64>),
    /// float32, read as such (the θ build widens each sample exactly).
    F32(PyReadonlyArray1<'py, f32>),
    /// Integers: the exact integer path, as `sagnac allan` takes for integer `.npy` files.
    I64(PyReadonlyArray1<'py, i64>),
}

/// The samples of a [`Rate`], as plain slices (these may cross into a GIL-free section).
pub enum RateSlice<'a> {
    /// float64 samples.
    F64(&'a [f64]),
    /// float32 samples.
    F32(&'a [f32]),
    /// Integer codes.
    I64(&'a [i64]),
}

impl Rate<'_> {
    /// The samples (every `Rate` is C-contiguous by construction).
    pub fn slice(&self) -> PyResult<RateSlice<'_>> {
        Ok(match self {
            Rate::F64(a) => RateSlice::F64(a.as_slice()?),
            Rate::F32(a) => RateSlice::F32(a.as_slice()?),
            Rate::I64(a) => RateSlice::I64(a.as_slice()?),
        })
    }

    /// Address of the first sample the Rust side reads (for the no-copy test).
    pub fn pointer(&self) -> usize {
        match self {
            Rate::F64(a) => a.as_slice().map_or(0, |s| s.as_ptr() as usize),
            Rate::F32(a) => a.as_slice().map_or(0, |s| s.as_ptr() as usize),
            Rate::I64(a) => a.as_slice().map_or(0, |s| s.as_ptr() as usize),
        }
    }
}

/// `numpy.asarray(obj)`, refusing anything but a 1-D array.
fn one_d<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    let np = obj.py().import("numpy")?;
    let arr = np.call_method1("asarray", (obj,))?;
    let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
    if shape.len() != 1 {
        return Err(PyValueError::new_err(format!(
            "{name} must be a 1-D array, got shape {}; pass one column (e.g. a[:, 0]) or a.ravel()",
            shape_text(&shape)
        )));
    }
    Ok(arr)
}

fn shape_text(shape: &[usize]) -> String {
    match shape {
        [a] => format!("({a},)"),
        s => format!(
            "({})",
            s.iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// `arr` as a contiguous array of `dtype` (no copy when it already is one), borrowed.
fn typed<'py, T: numpy::Element>(
    arr: &Bound<'py, PyAny>,
    dtype: &str,
) -> PyResult<PyReadonlyArray1<'py, T>> {
    let np = arr.py().import("numpy")?;
    let c = np.call_method1("ascontiguousarray", (arr, dtype))?;
    Ok(c.cast_into::<PyArray1<T>>()?.readonly())
}

fn kind(arr: &Bound<'_, PyAny>) -> PyResult<(char, usize)> {
    let dt = arr.getattr("dtype")?;
    let k: String = dt.getattr("kind")?.extract()?;
    Ok((
        k.chars().next().unwrap_or('?'),
        dt.getattr("itemsize")?.extract()?,
    ))
}

fn not_real(name: &str, arr: &Bound<'_, PyAny>) -> PyErr {
    let dt = arr
        .getattr("dtype")
        .map(|d| d.to_string())
        .unwrap_or_default();
    PyTypeError::new_err(format!(
        "{name} must hold real numbers (float or integer dtype), got dtype {dt}"
    ))
}

/// A rate record for the Allan estimators: float64 and float32 read in place, integers on
/// the exact path (uint64, which may not fit an int64, as float64).
pub fn rate<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Rate<'py>> {
    let arr = one_d(obj, name)?;
    match kind(&arr)? {
        ('f', 8) => Ok(Rate::F64(typed(&arr, "float64")?)),
        ('f', 4) => Ok(Rate::F32(typed(&arr, "float32")?)),
        ('i', _) | ('u', 1..=4) => Ok(Rate::I64(typed(&arr, "int64")?)),
        ('f' | 'u' | 'b', _) => Ok(Rate::F64(typed(&arr, "float64")?)),
        _ => Err(not_real(name, &arr)),
    }
}

/// A 1-D float64 array (read in place when it is one), every sample finite.
pub fn f64s<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<PyReadonlyArray1<'py, f64>> {
    let arr = one_d(obj, name)?;
    match kind(&arr)? {
        ('f' | 'i' | 'u' | 'b', _) => {}
        _ => return Err(not_real(name, &arr)),
    }
    let a = typed::<f64>(&arr, "float64")?;
    finite(name, a.as_slice()?)?;
    Ok(a)
}

/// A float64 input of a batch call: an array (read in place) or a scalar for every sample.
pub enum F64s<'py> {
    /// The caller's array.
    Array(PyReadonlyArray1<'py, f64>),
    /// A scalar, repeated.
    Scalar(Vec<f64>),
}

impl F64s<'_> {
    /// The samples.
    pub fn as_slice(&self) -> &[f64] {
        match self {
            // `f64s` only returns contiguous arrays.
            F64s::Array(a) => a.as_slice().unwrap_or(&[]),
            F64s::Scalar(v) => v,
        }
    }
}

/// A float64 array of `n` samples (`None`: the array's own length), or a scalar repeated.
pub fn f64s_or_scalar<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    n: Option<usize>,
) -> PyResult<F64s<'py>> {
    if let Ok(v) = obj.extract::<f64>() {
        finite(name, &[v])?;
        return Ok(F64s::Scalar(vec![v; n.unwrap_or(1)]));
    }
    let a = f64s(obj, name)?;
    if let Some(n) = n.filter(|&n| n != a.len()) {
        return Err(PyValueError::new_err(format!(
            "{name} has {} samples, expected {n} (or a scalar)",
            a.len()
        )));
    }
    Ok(F64s::Array(a))
}

/// Refuse NaN and ±inf with the first offending index.
pub fn finite(name: &str, y: &[f64]) -> PyResult<()> {
    match y.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(PyValueError::new_err(format!(
            "{name}[{i}] is {}; NaN and inf are not allowed (drop or interpolate them first)",
            y[i]
        ))),
    }
}
