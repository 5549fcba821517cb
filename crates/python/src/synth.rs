//! `rowdyn.synth("twin.ron")`: a synthetic twin crew written as a session
//! (as `rowdyn synth`), loaded back, with its truth.

use std::path::PathBuf;

use pyo3::prelude::*;
use rowdyn::signal::{Channel, ChannelKind};
use rowdyn_twin::{Truth, Twin, TwinSpec};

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
        let (manifest, truth) = if gates_only {
            // A boat with gate sensors only: no foot-stretcher or seat channels (no truth.json, as the CLI).
            let (mut recording, truth) = twin.record_outing().py()?;
            for rower in &twin.crew.rowers {
                for kind in ChannelKind::ROWER {
                    recording.remove(&Channel::rower(kind, rower.seat));
                }
            }
            let manifest = if powerline {
                twin.write_powerline_recording(&out, &recording, truth.mean_speed_mps)
            } else {
                twin.write_csv_recording(&out, &recording, truth.mean_speed_mps)
            }
            .py()?;
            (manifest, truth)
        } else {
            let manifest = if powerline { twin.write_powerline_session(&out) } else { twin.write_session(&out) }.py()?;
            let path = out.join("truth.json");
            let text =
                std::fs::read_to_string(&path).map_err(|source| rowdyn_twin::TwinError::Write { path: path.clone(), source }).py()?;
            let truth: Truth = serde_json::from_str(&text).py()?;
            (manifest, truth)
        };
        let session = rowdyn::load(&manifest).py()?;
        Ok((session, truth, manifest))
    })?;
    Ok((PySession::plain(session), to_python(py, &truth)?, manifest))
}
