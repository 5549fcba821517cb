//! `rowdyn.calibrate([...])`: foot-force gain and offset per rower, as `rowdyn calibrate --json`.

use pyo3::prelude::*;
use rowdyn::calibration::{BootstrapSettings, CalibrationSettings, Objective};
use rowdyn::dynamics::{CorrectionProfile, CrewModel, DataReport};
use serde::Serialize;

use crate::convert::{json_value, to_python};
use crate::errors::{bad_choice, heavy, IntoPyResult};
use crate::session::{parse_variant, PySession};

/// `calibrate --json`: the calibration and how the correction is spread over the stroke.
#[derive(Serialize)]
struct CalibrationJson<'a> {
    correction_profile: CorrectionProfile,
    #[serde(flatten)]
    result: &'a rowdyn::calibration::Calibration,
    /// Per session: gaps filled, strokes dropped and why, dead channels.
    data: Vec<SessionData<'a>>,
}

/// One session's `data` entry of `calibrate --json`.
#[derive(Serialize)]
struct SessionData<'a> {
    session: &'a str,
    #[serde(flatten)]
    report: DataReport,
}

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
    let boot = BootstrapSettings { resamples: bootstrap, seed, ..BootstrapSettings::default() };
    let json = heavy(py, move || {
        let models = sessions
            .iter()
            .map(|s| {
                let mut model = rowdyn::model(s).py()?;
                // A gate-only boat: "nothing to calibrate", as `rowdyn calibrate` says it.
                rowdyn::check_calibratable(s, &model).py()?;
                if smart_compensation {
                    model.correction_profile = CorrectionProfile::Descending;
                }
                Ok((s.name.as_str(), model))
            })
            .collect::<PyResult<Vec<(&str, CrewModel)>>>()?;
        let pairs: Vec<(&str, &CrewModel)> = models.iter().map(|(n, m)| (*n, m)).collect();
        let result = rowdyn::calibrate(&pairs, &settings, Some(&boot)).py()?;
        let data = models.iter().map(|(name, model)| SessionData { session: name, report: DataReport::of(&model.stroke) }).collect();
        json_value(&CalibrationJson { correction_profile: models[0].1.correction_profile, result: &result, data })
    })?;
    to_python(py, &json)
}
