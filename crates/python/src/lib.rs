//! # rowdyn-python
//!
//! The native part of the `rowdyn` Python package (`rowdyn._native`, built
//! with maturin from `crates/python/pyproject.toml`). It calls the `rowdyn`
//! library crates, never the command line, and hands Python the command
//! line's own numbers: every result goes through the serde serialisation of
//! the library's structs that `--json` prints (`Analysis`, `Calibration`,
//! `SweepReport`…), the averaged curves and sweep columns as numpy arrays
//! that own the Rust buffers. Heavy work runs with the GIL released (rayon
//! then uses every core) and inside a panic guard; errors become `ValueError`
//! or `OSError` with the command line's message (`errors`).
//!
//! The Python-facing API, its documentation and type hints are in
//! `python/rowdyn/` (a thin layer over these functions).

mod calibrate;
mod convert;
mod errors;
mod interrupt;
mod lineup;
mod session;
mod sweep;
mod synth;

use pyo3::prelude::*;

/// The native functions and classes of the `rowdyn` package.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<session::PySession>()?;
    m.add_function(wrap_pyfunction!(calibrate::calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(calibrate::match_sessions_py, m)?)?;
    m.add_function(wrap_pyfunction!(lineup::lineup, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_file, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_session, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::optimise, m)?)?;
    m.add_function(wrap_pyfunction!(synth::synth, m)?)?;
    m.add_function(wrap_pyfunction!(limits, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

/// The default caps on work (`rowdyn::limits::WorkLimits`), the command
/// line's: `max_threads`, `max_resamples`, `max_samples`, `max_table_bytes`.
#[pyfunction]
fn limits() -> (usize, usize, u64, u64) {
    use rowdyn::limits::WorkLimits;
    let d = WorkLimits::default();
    (d.max_threads, d.max_resamples, d.max_samples, WorkLimits::DEFAULT_MAX_TABLE_BYTES)
}
