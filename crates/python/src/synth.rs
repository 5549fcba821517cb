//! `rowdyn.synth("twin.ron")`: a synthetic twin crew written as a session
//! (as `rowdyn synth`), loaded back, with its truth.

use std::path::PathBuf;

use pyo3::prelude::*;
use rowdyn_twin::{SessionLayout, Truth, Twin, TwinSpec};

use crate::convert::to_python;
use crate::errors::{bad_choice, heavy, IntoPyResult};
use crate::session::PySession;

/// Simulates the twin crew file `crew` to its periodic steady state, writes
/// it into `out` as `rowdyn synth --out out [--format …] [--gates-only]`
/// does, loads the written session back and returns it with the truth
/// (`truth.json`'s contents) and the manifest's path.
#[pyfunction]
#[pyo3(signature = (crew, out, format = "csv", gates_only = false))]
pub fn synth<'py>(
    py: Python<'py>,
    crew: PathBuf,
    out: PathBuf,
    format: &str,
    gates_only: bool,
) -> PyResult<(PySession, Bound<'py, PyAny>, PathBuf)> {
    let powerline = match format {
        "csv" => false,
        "powerline" => true,
        other => return Err(bad_choice("format", other, &["csv", "powerline"])),
    };
    let (session, truth, manifest) = heavy(py, move || {
        let twin = Twin::new(TwinSpec::load(&crew).py()?).py()?;
        // The twin's own writers, as `rowdyn synth` calls them (a gate-only
        // boat: no foot-stretcher or seat channels); each writes truth.json.
        let manifest = match (gates_only, powerline) {
            (true, false) => twin.write_gates_only_session(&out, SessionLayout::Csv),
            (true, true) => twin.write_gates_only_session(&out, SessionLayout::PowerLineTrace),
            (false, false) => twin.write_session(&out),
            (false, true) => twin.write_powerline_session(&out),
        }
        .py()?;
        let path = out.join("truth.json");
        let text = std::fs::read_to_string(&path).map_err(|source| rowdyn_twin::TwinError::Write { path: path.clone(), source }).py()?;
        let truth: Truth = serde_json::from_str(&text).py()?;
        let session = rowdyn::Session::open(&manifest, &rowdyn::OpenOptions::default()).py()?;
        Ok((session, truth, manifest))
    })?;
    Ok((PySession::new(session, manifest.clone(), rowdyn::OpenOptions::default()), to_python(py, &truth)?, manifest))
}
