//! Python exceptions: `SpecError` (a spec that does not check, with its diagnostics as data)
//! and the mapping of the Rust side's error strings onto `ValueError` / `OSError`.

use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sagnac_compiler::Diagnostics;

pyo3::create_exception!(
    _sagnac,
    SpecError,
    PyValueError,
    "A spec that does not check. `str(e)` is the rendered diagnostic (file:line:col, the \
source line and a caret); `e.diagnostics` lists them as dicts with keys file, line, column, \
severity, message, notes, help."
);

/// Diagnostics as a list of dicts (line and column 1-based; `None` when the file is unknown).
pub fn diagnostics_list<'py>(py: Python<'py>, d: &Diagnostics) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for item in d.iter() {
        let (line, column) = match d.line_col(item) {
            Some((l, c)) => (Some(l), Some(c)),
            None => (None, None),
        };
        let x = PyDict::new(py);
        x.set_item("file", &item.file)?;
        x.set_item("line", line)?;
        x.set_item("column", column)?;
        x.set_item("severity", item.severity.to_string())?;
        x.set_item("message", &item.message)?;
        x.set_item("notes", &item.notes)?;
        x.set_item("help", &item.help)?;
        out.append(x)?;
    }
    Ok(out)
}

/// A `SpecError` whose message is the plain rendering and whose `.diagnostics` is the data.
pub fn spec_error(py: Python<'_>, d: &Diagnostics) -> PyErr {
    let err = SpecError::new_err(d.render_plain().trim_end().to_string());
    let attach = || -> PyResult<()> {
        err.value(py)
            .setattr("diagnostics", diagnostics_list(py, d)?)
    };
    match attach() {
        Ok(()) => err,
        Err(e) => e,
    }
}

/// The user's input is wrong (a bad recording, an option out of range): `ValueError`.
pub fn value_error(msg: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(msg.to_string())
}

/// The CLI library's error: input problems are `ValueError`, I/O ones `OSError`; a spec
/// that does not check was already turned into a `SpecError` before reaching here.
pub fn cli_error(e: sagnac_cli::Error) -> PyErr {
    match e.exit_code() {
        3 => PyOSError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}
