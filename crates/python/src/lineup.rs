//! `rowdyn.lineup(...)`: virtual seat racing, as `rowdyn lineup --json`.

use std::path::PathBuf;

use pyo3::prelude::*;
use rowdyn::dynamics::Seat;
use rowdyn::rigging::lineup::{rank_lineups, CommonRate, FixedSeat, LineupOptions, Squad, TargetBoat};

use crate::convert::{json_value, to_python};
use crate::errors::IntoPyResult;
use crate::interrupt::interruptible;

/// The line-ups of the rowers of `sessions` (and of the squad files
/// `squads`) in a `class` boat ranked by the speed the forward model
/// predicts (`rowdyn lineup … --json`), with the facade's notes on the
/// sessions' rigging models.
#[pyfunction]
#[pyo3(signature = (sessions, squads, class, rate_spm = None, fixed = Vec::new(), keep_timing = false, max_rate_difference_spm = 4.0, own_rigging = false, top = 5, progress = None))]
#[allow(clippy::too_many_arguments)] // the keyword arguments of `rowdyn.lineup`
pub fn lineup<'py>(
    py: Python<'py>,
    sessions: Vec<PathBuf>,
    squads: Vec<PathBuf>,
    class: String,
    rate_spm: Option<f64>,
    fixed: Vec<(usize, String)>,
    keep_timing: bool,
    max_rate_difference_spm: f64,
    own_rigging: bool,
    top: usize,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyAny>, Vec<String>)> {
    if sessions.is_empty() && squads.is_empty() {
        return Err(pyo3::exceptions::PyValueError::new_err("lineup: give sessions or squads: the candidates"));
    }
    let fixed = fixed
        .into_iter()
        .map(|(seat, rower)| {
            let seat = Seat::new(seat)
                .ok_or_else(|| pyo3::exceptions::PyValueError::new_err(format!("fixed: seat {seat} (seats count from 1, bow)")))?;
            Ok(FixedSeat { seat, rower })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let (json, notes) = interruptible(py, progress, move |_| {
        // As `rowdyn lineup` assembles its candidates.
        let (mut squad, notes) =
            if sessions.is_empty() { (Squad { rowers: Vec::new() }, Vec::new()) } else { rowdyn::squad_of_sessions(&sessions).py()? };
        for path in &squads {
            squad.rowers.extend(Squad::load(path).py()?.rowers);
        }
        let squad = squad.with_unique_names();
        let mut boat = TargetBoat::of_class(&class).py()?;
        boat.own_rigging = own_rigging;
        let options = LineupOptions {
            rate: rate_spm.map_or(CommonRate::StrokeSeat, CommonRate::Given),
            max_rate_difference_spm,
            keep_timing,
            fixed,
            top,
            ..LineupOptions::default()
        };
        Ok((json_value(&rank_lineups(&squad.rowers, &boat, &options).py()?)?, notes))
    })?;
    Ok((to_python(py, &json)?, notes))
}
