//! A rigging answer's band from an uncertain mean speed (docs/model.md §9,
//! "Rigging answers with a band"): when the session's `v̄` is estimated (or
//! measured with a stated uncertainty), the same rigging model is built
//! again at each end of the speed band and every change is solved there too.
//!
//! At a band end the crew's blade forces are the recorded ones, so the mean
//! drag they balance is too: the end keeps `C1·mean(v_b²)` and moves `C1`
//! with `v̄` (`C1_end = C1·mean(v_b²)/mean(v_b,end²)`). That is the momentum
//! balance's own trade (`v̄ ∝ sqrt(F/C1)`): the band of `v̄` is mostly the
//! band of `C1` or of the gate-force scale, which act through this ratio.
//!
//! The models at the ends are a [`crate::SpeedBand`], which lives beside the
//! [`crate::RiggingModel`] it holds (each holds the other).

use rowdyn_dynamics::{CrewModel, ModelConstants};
use serde::Serialize;

/// A change's band: the least and the most it gains over the band's ends
/// and the central value (m/s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ChangeBand {
    /// The least mean-speed change (m/s).
    pub low_mps: f64,
    /// The most (m/s).
    pub high_mps: f64,
}

impl ChangeBand {
    /// The band of `central` and the changes at the band's ends.
    pub fn of(central: f64, ends: [f64; 2]) -> ChangeBand {
        let low_mps = ends.iter().fold(central, |a, b| a.min(*b));
        let high_mps = ends.iter().fold(central, |a, b| a.max(*b));
        ChangeBand { low_mps, high_mps }
    }

    /// Whether the sign of the change is known: a band that spans zero is
    /// "not resolved".
    pub fn resolved(&self) -> bool {
        self.low_mps > 0.0 || self.high_mps < 0.0
    }
}

/// `model` with its mean speed moved to `v_end_mps` and `C1` moved with it
/// so the recorded blade forces still balance the mean drag (module docs).
pub fn at_band_end(model: &CrewModel, v_end_mps: f64) -> CrewModel {
    let shift = v_end_mps - model.constants.v_avg;
    let (now, then) = model.boat_speed_mps.iter().fold((0.0, 0.0), |(a, b), v| (a + v * v, b + (v + shift) * (v + shift)));
    let drag_c1 = if then > 0.0 && now > 0.0 { model.constants.drag_c1 * now / then } else { model.constants.drag_c1 };
    model.with_constants(&ModelConstants { v_avg: v_end_mps, drag_c1, ..model.constants.clone() })
}
