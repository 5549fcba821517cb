//! `rowdyn.calibrate([...])`: foot-force gain and offset per rower, as `rowdyn calibrate --json`.

use pyo3::prelude::*;
use rowdyn::calibration::{BootstrapSettings, CalibrationSettings};
use rowdyn::dynamics::CorrectionProfile;
use rowdyn::CalibrateOptions;

use crate::convert::{json_value, to_python};
use crate::errors::{heavy, IntoPyResult};
use crate::interrupt::interruptible;
use crate::session::{parse_objective, parse_variant, PySession};

/// One joint calibration over `sessions` of one crew, with bootstrap
/// intervals from `bootstrap` resamples (0: none); the JSON of
/// `rowdyn calibrate --json` as Python objects.
#[pyfunction]
#[pyo3(signature = (sessions, objective = "balanced", variant = "measured", bootstrap = 1000, seed = 0, smart_compensation = false, max_resamples = None, progress = None))]
#[allow(clippy::too_many_arguments)] // the keyword arguments of `rowdyn.calibrate`
pub fn calibrate<'py>(
    py: Python<'py>,
    sessions: Vec<Bound<'py, PySession>>,
    objective: &str,
    variant: &str,
    bootstrap: usize,
    seed: u64,
    smart_compensation: bool,
    max_resamples: Option<usize>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    if sessions.is_empty() {
        return Err(pyo3::exceptions::PyValueError::new_err("calibrate needs at least one session"));
    }
    let limit = max_resamples.unwrap_or(rowdyn::limits::WorkLimits::DEFAULT_MAX_RESAMPLES);
    if bootstrap > limit {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "bootstrap={bootstrap}: more than the limit of {limit} resamples (raise it with rowdyn.set_limits(max_resamples=N))"
        )));
    }
    // As `rowdyn calibrate --bootstrap N` checks it.
    let min = BootstrapSettings::min_resamples_for_intervals(0.95);
    if bootstrap > 0 && bootstrap < min {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "bootstrap {bootstrap}: a 95 % percentile interval needs at least {min} resamples (one draw beyond each end); give 0 for none"
        )));
    }
    let settings = CalibrationSettings { objective: parse_objective(objective)?, variant: parse_variant(variant)?, ..Default::default() };
    let sessions: Vec<_> = sessions.iter().map(|s| std::sync::Arc::clone(&s.get().inner)).collect();
    let options = CalibrateOptions {
        settings,
        bootstrap: Some(BootstrapSettings { resamples: bootstrap, seed, ..BootstrapSettings::default() }),
        profile: if smart_compensation { CorrectionProfile::Descending } else { CorrectionProfile::Constant },
    };
    let json = interruptible(py, progress, move |watch| {
        watch.total.store(bootstrap as u64, std::sync::atomic::Ordering::Relaxed);
        let sessions: Vec<&rowdyn::Session> = sessions.iter().map(|s| s.as_ref()).collect();
        // A gate-only boat: "nothing to calibrate", as `rowdyn calibrate` says it.
        json_value(&rowdyn::calibrate_jointly_until(&sessions, &options, &|done| watch.done(done as u64), &watch.stop).py()?)
    })?;
    to_python(py, &json)
}

/// The line-ups of rowers from `sessions` whose force-curve signatures are
/// closest (`rowdyn match --json`), in the sessions' own class or `class`.
#[pyfunction]
#[pyo3(name = "match_sessions", signature = (sessions, class = None, top = 5))]
pub fn match_sessions_py<'py>(
    py: Python<'py>,
    sessions: Vec<std::path::PathBuf>,
    class: Option<String>,
    top: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let json = heavy(py, move || json_value(&rowdyn::match_sessions(&sessions, class.as_deref(), top).py()?))?;
    to_python(py, &json)
}
