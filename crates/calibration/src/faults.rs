//! Calibration refuses to move healthy rowers to absorb one rower's fault
//! (docs/model.md §2.10, "Calibration and sensor faults").
//!
//! The boat's acceleration pins the crew's *total* foot-force correction
//! (lib.rs, "Telling the rowers of a crew boat apart"), so a crew whose
//! one rower's gate force reads ×2.5 is "explained" by moving every other
//! rower's gain (five healthy rowers to 1.12–1.19 where the truth is
//! 0.96–1.02) — a confident, wrong correction. So:
//!
//! * before any solve, every session's model goes through the sensor-fault
//!   checks of `rowdyn_dynamics::faults`; a fault stops the calibration with
//!   the fault named first ([`check_sensors`]);
//! * a solved calibration whose gains lie more than [`GAIN_FLAG`] from 1 for
//!   more than half of the crew is flagged ([`gain_warnings`]): a healthy
//!   crew's sensors are each off by a few per cent (0.94–1.04 on every
//!   twin), and many far off at once is a common cause — a gate-force or
//!   accelerometer scale, the boat's mass, `v_avg` — or one rower's fault
//!   the checks did not see.

use rowdyn_dynamics::CrewModel;

use crate::{Calibration, CalibrationError};

/// A gain this far from 1 is far (0.94–1.04 on every twin; the bounds are 0.8–1.2).
pub const GAIN_FLAG: f64 = 0.10;

/// Refuses sessions whose sensors contradict each other, naming the first fault.
///
/// # Errors
/// [`CalibrationError::SensorFault`] with the session and the fault.
pub fn check_sensors(sessions: &[(&str, &CrewModel)]) -> Result<(), CalibrationError> {
    for (name, model) in sessions {
        let mut found = rowdyn_dynamics::faults::model_faults(model);
        if found.is_empty() {
            continue;
        }
        let fault = found.remove(0);
        let more = if found.is_empty() { String::new() } else { format!(" ({} more faults)", found.len()) };
        return Err(CalibrationError::SensorFault { session: (*name).to_owned(), fault: Box::new(fault), more });
    }
    Ok(())
}

/// The warning of a calibration whose gains are far from 1 for most of the crew, if it is one.
pub fn gain_warnings(result: &Calibration) -> Vec<String> {
    let far: Vec<String> =
        result.rowers.iter().filter(|r| (r.gain - 1.0).abs() > GAIN_FLAG).map(|r| format!("seat {} {:.3}", r.seat, r.gain)).collect();
    if far.len() * 2 <= result.rowers.len() {
        return Vec::new();
    }
    vec![format!(
        "{} of {} gains lie more than {GAIN_FLAG} from 1 ({}): a healthy crew's foot sensors are each off by a few per cent; many \
         far off at once suggests a common cause (a gate-force or accelerometer scale, the boat's mass, v_avg) or one rower's \
         fault absorbed by the others — check the gate forces rower by rower before using this correction",
        far.len(),
        result.rowers.len(),
        far.join(", ")
    )]
}
