//! `rowdyn.calibrate([...])`: foot-force gain and offset per rower, as `rowdyn calibrate --json`.

use pyo3::prelude::*;
use rowdyn::calibration::{BootstrapSettings, CalibrationSettings, Objective};
use rowdyn::dynamics::CorrectionProfile;
use rowdyn::CalibrateOptions;

use crate::convert::{json_value, to_python};
use crate::errors::{bad_choice, heavy, IntoPyResult};
use crate::session::{parse_variant, PySession};

fn parse_objective(objective: &str) -> PyResult<Objective> {
    match objective {
        "balanced" => Ok(Objective::Balanced),
        "thesis" => Ok(Objective::Thesis),
        "lsq" => Ok(Objective::LeastSquares),
        other => Err(bad_choice("objective", other, &["balanced", "thesis", "lsq"])),
    }
}

/// One joint calibration over `sessions` of one crew, with bootstrap
/// intervals from `bootstrap` resamples (0: none); the JSON of
/// `rowdyn calibrate --json` as Python objects.
#[pyfunction]
#[pyo3(signature = (sessions, objective = "balanced", variant = "measured", bootstrap = 1000, seed = 0, smart_compensation = false))]
pub fn calibrate<'py>(
    py: Python<'py>,
    sessions: Vec<Bound<'py, PySession>>,
    objective: &str,
    variant: &str,
    bootstrap: usize,
    seed: u64,
    smart_compensation: bool,
) -> PyResult<Bound<'py, PyAny>> {
    if sessions.is_empty() {
        return Err(pyo3::exceptions::PyValueError::new_err("calibrate needs at least one session"));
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
    let json = heavy(py, move || {
        let sessions: Vec<&rowdyn::Session> = sessions.iter().map(|s| s.as_ref()).collect();
        // A gate-only boat: "nothing to calibrate", as `rowdyn calibrate` says it.
        json_value(&rowdyn::calibrate_jointly(&sessions, &options, &|_| {}).py()?)
    })?;
    to_python(py, &json)
}
