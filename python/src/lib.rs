//! `sagnac._sagnac`, the extension module of the `sagnac` Python package: thin bindings over
//! the compiler (checking specs), the runtime (simulation, Allan analysis) and the CLI's
//! library parts (the loop's steps, the Monte-Carlo campaign engine). The pure-Python package
//! around it (`python/sagnac/`) adds the Dask runner and re-exports this module's names.
//!
//! Conventions: arrays come in as NumPy arrays and are read in place when they already are
//! C-contiguous float64 (`input`); results go out as NumPy arrays that own the Rust buffers
//! (`PyArray1::from_vec`). Long calls release the GIL and look at Ctrl-C between chunks.

mod allan;
mod error;
mod input;
mod mc;
mod spec;
mod steps;

use pyo3::prelude::*;

#[pymodule]
fn _sagnac(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("SpecError", m.py().get_type::<error::SpecError>())?;
    m.add("ONE_SIGMA", sagnac_runtime::analysis::ONE_SIGMA)?;
    m.add_class::<spec::Spec>()?;
    m.add_class::<spec::Simulator>()?;
    m.add_class::<spec::Compensator>()?;
    m.add_class::<allan::AllanResult>()?;
    m.add_class::<mc::Shard>()?;
    m.add_class::<mc::Campaign>()?;
    m.add_function(wrap_pyfunction!(spec::check, m)?)?;
    m.add_class::<steps::NoiseFit>()?;
    m.add_class::<steps::Calibration>()?;
    m.add_function(wrap_pyfunction!(steps::identify, m)?)?;
    m.add_function(wrap_pyfunction!(steps::calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(steps::compensate, m)?)?;
    m.add_function(wrap_pyfunction!(steps::plan, m)?)?;
    m.add_function(wrap_pyfunction!(steps::compare, m)?)?;
    m.add_function(wrap_pyfunction!(mc::mc, m)?)?;
    m.add_function(wrap_pyfunction!(mc::merge, m)?)?;
    m.add_function(wrap_pyfunction!(allan::allan, m)?)?;
    m.add_function(wrap_pyfunction!(allan::_input_pointer, m)?)?;
    Ok(())
}
