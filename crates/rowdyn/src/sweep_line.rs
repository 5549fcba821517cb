//! A one-axis sweep as a line: the mean-speed change against the axis'
//! value in every mode asked for, with the band of the uncertain mean speed
//! where the model has one (docs/model.md §9, "Rigging answers with a
//! band"). What `rowdyn sweep --plots` and the report draw for a sweep of
//! one axis, where a heat map needs two.

use rowdyn_rigging::{Axis, ChangeBand, Mode};
use serde::Serialize;

use crate::{Error, PreparedSweep};

/// One mode's line.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeLine {
    /// The mode.
    pub mode: Mode,
    /// Its baseline mean speed (m/s): the change is from it.
    pub baseline_mean_speed_mps: Option<f64>,
    /// Mean-speed change at every axis value (m/s), `None` where infeasible.
    pub change_mps: Vec<Option<f64>>,
    /// The change's band at every axis value, `None` without a band or where
    /// an end cannot solve it.
    pub band: Vec<Option<ChangeBand>>,
    /// Why the mode could not be built on this session (then no values).
    pub skipped: Option<String>,
}

/// The line of a one-axis sweep: its axis and one [`ModeLine`] per mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepLine {
    /// The axis.
    pub axis: Axis,
    /// Per mode asked for, in order.
    pub modes: Vec<ModeLine>,
}

impl PreparedSweep {
    /// The line of this sweep's one axis in each of `modes` (the file's own
    /// mode when empty), every other mode built on the same baseline as
    /// [`PreparedSweep::rigging_in`] builds it.
    ///
    /// # Errors
    /// [`Error::LineNeedsOneAxis`] for a grid of more than one axis.
    pub fn line(&self, modes: &[Mode]) -> Result<SweepLine, Error> {
        let [axis] = self.grid.axes.as_slice() else {
            return Err(Error::LineNeedsOneAxis { axes: self.grid.axes.len() });
        };
        let own = [self.rigging.mode()];
        let modes = if modes.is_empty() { &own[..] } else { modes };
        let lines = modes.iter().map(|mode| self.mode_line(axis, *mode)).collect();
        Ok(SweepLine { axis: axis.clone(), modes: lines })
    }

    fn mode_line(&self, axis: &Axis, mode: Mode) -> ModeLine {
        let rigging = match self.rigging_in(mode) {
            Ok(r) => r,
            Err(e) => {
                return ModeLine {
                    mode,
                    baseline_mean_speed_mps: None,
                    change_mps: Vec::new(),
                    band: Vec::new(),
                    skipped: Some(e.to_string()),
                }
            }
        };
        let baseline = rigging.baseline_mean_speed_mps();
        let (change_mps, band) = axis
            .values
            .iter()
            .map(|v| {
                let change = self.grid.change(&[*v]);
                let speed = rigging.evaluate(&change).ok().map(|o| o.mean_speed_mps - baseline);
                (speed, speed.and_then(|_| rigging.change_band(&change)))
            })
            .unzip();
        ModeLine { mode, baseline_mean_speed_mps: Some(baseline), change_mps, band, skipped: None }
    }
}
