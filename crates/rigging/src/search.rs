//! What a best-configuration search finds within the ranges of a grid's axes
//! ([`crate::refine_best`], [`crate::optimise_bounded`]): the optimum, axis
//! by axis, and whether it sits on a bound.

use rowdyn_dynamics::Seat;
use serde::Serialize;

use crate::error::{GridError, RiggingError};
use crate::grid::Grid;
use crate::model::RiggingModel;
use crate::outcome::EnergyAudit;
use crate::param::Param;
use crate::sweep::BestConfiguration;

/// Where an axis' optimum sits in its range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Bound {
    /// Strictly inside the range.
    Interior,
    /// On the lower bound (the range's smallest value).
    Lower,
    /// On the upper bound (the range's largest value).
    Upper,
    /// The axis has a single value: nothing to refine.
    Fixed,
}

impl Bound {
    /// True for [`Bound::Lower`] and [`Bound::Upper`]: the optimum may lie
    /// outside the searched range (docs/model.md §6.2 asks the same of parameters).
    pub fn on_bound(self) -> bool {
        matches!(self, Bound::Lower | Bound::Upper)
    }

    /// Where `value` sits in `[lo, hi]`.
    fn of(value: f64, lo: f64, hi: f64) -> Bound {
        let tol = 1e-9 * (hi - lo).abs().max(1e-3);
        if hi - lo <= 0.0 {
            Bound::Fixed
        } else if (value - lo).abs() <= tol {
            Bound::Lower
        } else if (value - hi).abs() <= tol {
            Bound::Upper
        } else {
            Bound::Interior
        }
    }
}

/// One axis of the refined optimum.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RefinedAxis {
    /// The rower's seat (`rower` in JSON).
    #[serde(rename = "rower")]
    pub seat: Seat,
    /// The group the axis moves together (`all`, `port`, `starboard`; JSON
    /// `group`, only for a group's axis), `rower` then its bow-most seat.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub group: Option<crate::rowers::RowerGroup>,
    /// The parameter.
    pub param: Param,
    /// The optimum's value (change, m).
    pub value_m: f64,
    /// The range searched: the smallest and largest of the axis' values (m).
    pub min_m: f64,
    /// See [`RefinedAxis::min_m`].
    pub max_m: f64,
    /// Whether the optimum sits on a bound of the range.
    pub bound: Bound,
    /// The final step of the refinement (m): the optimum is resolved to it.
    pub step_m: f64,
}

impl RefinedAxis {
    /// The axis' name (its CSV column).
    pub fn name(&self) -> crate::AxisName {
        crate::AxisName { seat: self.seat, param: self.param, group: self.group }
    }
}

/// The refined best configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RefinedBest {
    /// The optimum's axis values (m), in axis order.
    pub values: Vec<f64>,
    /// Its mean speed (m/s), in the model's mode.
    pub mean_speed_mps: f64,
    /// Handle work per rower at the optimum, bow first (J).
    pub work_j: Vec<f64>,
    /// The optimum's energy audit (docs/model.md §8).
    pub audit: Option<EnergyAudit>,
    /// [`crate::Mode::Hydrodynamic`]: the optimum's gain over the baseline
    /// with the forward simulation's steps halved (m/s, see
    /// [`BestConfiguration::gain_at_half_step_mps`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gain_at_half_step_mps: Option<f64>,
    /// The optimum's mean-speed change over the speed band (m/s), when the
    /// session's speed has one (docs/model.md §9).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean_speed_change_band: Option<crate::ChangeBand>,
    /// Whether its sign is known over the band (`false`: "not resolved").
    #[serde(skip_serializing_if = "Option::is_none")]
    pub resolved: Option<bool>,
    /// Per axis: value, range, whether on a bound, final step.
    pub axes: Vec<RefinedAxis>,
    /// The best point of the original grid (the start).
    pub grid_best: BestConfiguration,
    /// Configurations evaluated in all (grid included).
    pub evaluations: u64,
}

/// Where a search stopped.
pub(crate) struct Found {
    /// The optimum's axis values.
    pub(crate) values: Vec<f64>,
    /// Its mean speed (m/s).
    pub(crate) speed: f64,
    /// The final step on every axis.
    pub(crate) steps: Vec<f64>,
    /// Configurations evaluated in all.
    pub(crate) evaluations: u64,
}

/// The optimum `found` within `grid`'s ranges, evaluated once more for its
/// work and audit, with its per-axis report; `grid_best` where it started.
///
/// # Errors
/// [`GridError::RefinedInfeasible`] when the optimum cannot be rowed.
pub(crate) fn report(model: &RiggingModel, grid: &Grid, found: Found, grid_best: BestConfiguration) -> Result<RefinedBest, RiggingError> {
    let Found { values: x, speed, steps, evaluations } = found;
    let outcome = match model.evaluate(&grid.change(&x)) {
        Ok(o) => o,
        Err(RiggingError::Infeasible(e)) => return Err(GridError::RefinedInfeasible(e).into()),
        Err(e) => return Err(e),
    };
    let axes = grid
        .axes
        .iter()
        .zip(grid.ranges())
        .enumerate()
        .map(|(k, (a, (lo, hi)))| RefinedAxis {
            seat: a.seat,
            group: a.group.as_ref().map(|g| g.group),
            param: a.param,
            value_m: x[k],
            min_m: lo,
            max_m: hi,
            bound: Bound::of(x[k], lo, hi),
            step_m: steps[k],
        })
        .collect();
    let gain_at_half_step_mps = model.gain_at_half_step(&grid.change(&x));
    let mean_speed_change_band = model.change_band(&grid.change(&x));
    Ok(RefinedBest {
        values: x,
        mean_speed_mps: speed,
        work_j: outcome.rowers.iter().map(|r| r.work_j).collect(),
        audit: Some(outcome.audit),
        gain_at_half_step_mps,
        mean_speed_change_band,
        resolved: mean_speed_change_band.map(|b| b.resolved()),
        axes,
        grid_best,
        evaluations,
    })
}
