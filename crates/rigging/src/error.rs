//! Errors of the rigging crate.

use std::path::PathBuf;

use rowdyn_dynamics::{DynamicsError, Seat};
use rowdyn_session::SessionError;

use crate::param::Param;
use crate::rowers::RowerGroup;

/// Why one rigging configuration cannot be rowed (a row of a sweep keeps its
/// place and carries this as its `reason`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Infeasible {
    /// A validity check of thesis appendix C failed (docs/model.md §7).
    #[error("rower {seat}: {parameter} = {value} m {limit}")]
    Invalid {
        /// Seat of the rower.
        seat: Seat,
        /// The rigging parameter (or derived quantity) that failed.
        parameter: String,
        /// Its value after the change (m).
        value: f64,
        /// The limit it broke, in words with the number.
        limit: String,
    },
    /// A factor (blade area, power) that no rower can row with, or that
    /// the mode cannot use.
    #[error("rower {seat}: {parameter} = {value} {limit}")]
    InvalidFactor {
        /// Seat of the rower.
        seat: Seat,
        /// `blade_area`, `power` or `catch_shift_ms`.
        parameter: String,
        /// The factor.
        value: f64,
        /// What is wrong, in words.
        limit: String,
    },
    /// [`crate::Mode::Hydrodynamic`]: the forward simulation has no answer
    /// (a drive that never reaches the finish, no periodic state, …);
    /// the reason names the rower.
    #[error("{0}")]
    Simulation(rowdyn_dynamics::SimulationFailure),
    /// `|u_handle'/l_in*'| > 1`: the new oar cannot reach the kept handle path.
    #[error(
        "rower {seat}: handle out of reach at sample {sample} (t = {time_s:.3} s after the catch): |u_handle'/l_in*'| = {ratio:.4} > 1"
    )]
    HandleOutOfReach {
        /// Seat of the rower.
        seat: Seat,
        /// First sample index (0 = catch) where it happens.
        sample: usize,
        /// That sample's time after the catch (s).
        time_s: f64,
        /// `|u_handle'/l_in*'|` there.
        ratio: f64,
    },
    /// [`crate::Mode::PowerConstrained`]: her unscaled handle work is not
    /// positive, so no force scale can bring it to her baseline.
    #[error("rower {seat}: handle work {work_j:.3} J cannot be scaled to the baseline's {baseline_work_j:.3} J")]
    NoHandleWork {
        /// Seat of the rower.
        seat: Seat,
        /// Her unscaled handle work under the change (J).
        work_j: f64,
        /// Her baseline handle work (J).
        baseline_work_j: f64,
    },
    /// [`crate::Mode::PeriodicDrag`]: no periodic `v_init` was found.
    #[error("no periodic steady state after {iterations} Newton iterations (|v(T) − v(0)| = {residual_mps:e} m/s): {reason}")]
    NotPeriodic {
        /// Newton iterations done.
        iterations: usize,
        /// The last `v(T) − v(0)` (m/s).
        residual_mps: f64,
        /// Why, in words.
        reason: String,
    },
    /// A [`crate::Param::CatchShift`] that moves a rower's drive out of the
    /// stroke (past the next catch of the reference rower, or before her
    /// previous finish).
    #[error(
        "rower {seat}: a catch shift of {shift_ms} ms pushes her drive (catch {catch_ms:.1} ms, finish {finish_ms:.1} ms after the reference          catch) past the stroke: the shift must lie within ({lower_ms:.1}, {upper_ms:.1}) ms, so that her drive starts after the reference          rower's previous finish and ends before her next catch (period {period_ms:.1} ms)"
    )]
    DrivePastPeriod {
        /// Seat of the rower.
        seat: Seat,
        /// The shift asked for (ms).
        shift_ms: f64,
        /// Her catch in the averaged stroke, from the reference catch (ms).
        catch_ms: f64,
        /// Her finish (ms).
        finish_ms: f64,
        /// The smallest allowed shift (exclusive, ms).
        lower_ms: f64,
        /// The largest allowed shift (exclusive, ms).
        upper_ms: f64,
        /// The stroke's period (ms).
        period_ms: f64,
    },
    /// Neighbouring rowers' spaces overlap after their foot-stretcher shifts.
    #[error("rowers {bow_seat} and {stern_seat}: foot-stretcher shifts {bow_shift_m} m and {stern_shift_m} m close the space between them by {closing_m:.4} m, more than the {limit_m} m clearance")]
    SpacesOverlap {
        /// The bow-side rower's seat.
        bow_seat: Seat,
        /// The stern-side rower's seat (bow_seat + 1).
        stern_seat: Seat,
        /// The bow-side rower's shift (m, + towards the bow).
        bow_shift_m: f64,
        /// The stern-side rower's shift (m).
        stern_shift_m: f64,
        /// `stern_shift − bow_shift` (m).
        closing_m: f64,
        /// The allowed clearance (m).
        limit_m: f64,
    },
}

/// The name of a grid axis, `r{seat}_{param}` (docs/cli.md `sweep --out`),
/// or `{group}_{param}` for a group's (`all_inboard`, `port_inboard`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AxisName {
    /// The rower's seat (a group's bow-most).
    pub seat: Seat,
    /// The parameter.
    pub param: Param,
    /// The group the axis moves together, if any.
    pub group: Option<RowerGroup>,
}

impl AxisName {
    /// The name of one rower's axis.
    pub fn of_seat(seat: Seat, param: Param) -> AxisName {
        AxisName { seat, param, group: None }
    }
}

impl std::fmt::Display for AxisName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.group {
            Some(group) => write!(f, "{}_{}", group.column(), self.param.column()),
            None => write!(f, "r{}_{}", self.seat, self.param.column()),
        }
    }
}

/// Why a grid axis or a grid is not usable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GridError {
    /// An axis names a seat the crew does not have.
    #[error("axis {axis}: unknown rower {} (the crew has seats 1..={rowers})", .axis.seat)]
    UnknownSeat {
        /// The axis (for a group's, `seat` is the seat the crew lacks).
        axis: AxisName,
        /// How many rowers the crew has.
        rowers: usize,
    },
    /// A group axis whose group has no rower in the crew (a side of a sculling crew).
    #[error("axis {axis}: no rower of the crew is in {group:?} ({why})")]
    EmptyGroup {
        /// The axis.
        axis: AxisName,
        /// The group.
        group: RowerGroup,
        /// Why, in words.
        why: String,
    },
    /// The same rower's parameter on two axes.
    #[error("axis {axis} appears twice")]
    Duplicate {
        /// The axis.
        axis: AxisName,
    },
    /// An axis without values.
    #[error("axis {axis}: `values` is empty")]
    Empty {
        /// The axis.
        axis: AxisName,
    },
    /// `steps = 0`.
    #[error("axis {axis}: steps = 0; give at least 1")]
    ZeroSteps {
        /// The axis.
        axis: AxisName,
    },
    /// More `steps` on one axis than the grid may have configurations:
    /// refused before any value is made (docs/cli.md, "Sweep files").
    #[error("axis {axis}: steps = {steps}, more than the cap of {cap} configurations (set `max_configurations` to allow more)")]
    TooManySteps {
        /// The axis.
        axis: AxisName,
        /// Its `steps` as written.
        steps: u64,
        /// The cap.
        cap: u64,
    },
    /// `from` above `to`.
    #[error("axis {axis}: from = {from} is larger than to = {to}")]
    Reversed {
        /// The axis.
        axis: AxisName,
        /// Its `from` (m).
        from: f64,
        /// Its `to` (m).
        to: f64,
    },
    /// `steps = 1` with `from ≠ to`.
    #[error("axis {axis}: steps = 1 needs from = to (got {from} and {to})")]
    OneStep {
        /// The axis.
        axis: AxisName,
        /// Its `from` (m).
        from: f64,
        /// Its `to` (m).
        to: f64,
    },
    /// A value that is not finite.
    #[error("axis {axis}: value {value} is not finite")]
    NotFinite {
        /// The axis.
        axis: AxisName,
        /// The value.
        value: f64,
    },
    /// Both `values` and `from`/`to`/`steps`.
    #[error("axis {axis}: give either `values` or `from`, `to` and `steps`, not both")]
    Ambiguous {
        /// The axis.
        axis: AxisName,
    },
    /// Neither `values` nor all of `from`, `to`, `steps`.
    #[error("axis {axis}: give `from`, `to` and `steps` together, or `values`")]
    Incomplete {
        /// The axis.
        axis: AxisName,
    },
    /// No axes at all.
    #[error("no axes")]
    NoAxes,
    /// A `--columns` name that is neither a column nor a group.
    #[error("unknown column `{name}`: choose from {allowed}")]
    UnknownColumn {
        /// The name as given.
        name: String,
        /// The groups and columns of this sweep.
        allowed: String,
    },
    /// More configurations than the cap.
    #[error("the grid has {configurations} configurations, more than the cap of {cap} (set `max_configurations` to allow more)")]
    TooLarge {
        /// Configurations of the grid (saturated at `u64::MAX`).
        configurations: u64,
        /// The cap.
        cap: u64,
    },
    /// `refine_best` found no feasible configuration to start from.
    #[error("refine_best: no feasible configuration in the grid")]
    NothingFeasible,
    /// `refine_best`'s optimum became infeasible.
    #[error("refine_best: the optimum became infeasible: {0}")]
    RefinedInfeasible(Infeasible),
}

/// Why the blade law could not be fitted on the baseline (docs/model.md §8):
/// the energy audit then leaves out its blade-law ratio, and
/// [`crate::Mode::Hydrodynamic`] cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BladeFitError {
    /// The fit itself failed (no boat speed, no drive samples, …).
    #[error("{0}")]
    Fit(String),
    /// The forward simulation needs the crew's speed-matching factor, and
    /// it could not be found.
    #[error("the speed-matching factor: {0}")]
    NoSpeedMatch(String),
}

/// Errors of model building, sweep files and sweeps.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RiggingError {
    /// From the dynamic model (an impossible crew, a model that cannot be built, …).
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// From loading a session or reading a RON file (syntax with position, …).
    #[error(transparent)]
    Session(#[from] SessionError),
    /// A sweep file whose grid makes no sense (unknown rower, steps = 0, …).
    #[error("{path}: grid: {problem}")]
    SweepFile {
        /// The sweep file.
        path: PathBuf,
        /// What is wrong, naming the axis.
        problem: GridError,
    },
    /// A grid axis or grid that is not usable (not tied to a file).
    #[error(transparent)]
    Grid(#[from] GridError),
    /// A seat the crew does not have (in a change or a per-rower call).
    #[error("there is no seat {seat} in a crew of {rowers} (seats 1..={rowers} from the bow)")]
    UnknownSeat {
        /// The seat asked for.
        seat: Seat,
        /// How many rowers the crew has.
        rowers: usize,
    },
    /// The configuration cannot be rowed (see [`Infeasible`]).
    #[error(transparent)]
    Infeasible(#[from] Infeasible),
    /// The averaged stroke is too short to differentiate.
    #[error("the averaged stroke has {samples} samples; the rigging model needs at least 3")]
    TooFewSamples {
        /// Samples per stroke.
        samples: usize,
    },
    /// The drag coefficient is unusable.
    #[error("drag coefficient C1 = {c1} must be finite and ≥ 0")]
    BadDrag {
        /// `C1` (N·s²/m²).
        c1: f64,
    },
    /// The caller asked the sweep to stop (its stop flag was set, e.g. by
    /// Ctrl-C in Python) before every configuration was evaluated.
    #[error("stopped after {done} of {configurations} configurations")]
    Stopped {
        /// Configurations evaluated before it stopped.
        done: u64,
        /// Configurations in the grid.
        configurations: u64,
    },
    /// The worker thread pool could not be built.
    #[error("cannot start {threads} worker threads: {message}")]
    ThreadPool {
        /// Threads asked for.
        threads: usize,
        /// What rayon said.
        message: String,
    },
    /// [`crate::Mode::Hydrodynamic`] cannot be built on this session (the
    /// blade law cannot be fitted, the baseline has no periodic state).
    #[error("hydrodynamic model: {0}")]
    Hydro(String),
    /// A bounded search could not start: its starting configuration (the
    /// unchanged rigging within the axes' ranges) is infeasible.
    #[error("optimise: the starting configuration is infeasible: {0}")]
    StartInfeasible(Infeasible),
    /// The baseline rigging itself fails a check.
    #[error("the session's own rigging is not valid: {0}")]
    Baseline(Infeasible),
    /// A technique what-if that cannot be built for a rower (no drive to
    /// reshape, no work to keep).
    #[error("rower {seat}: {reason}")]
    Technique {
        /// Seat of the rower.
        seat: Seat,
        /// Why, with the numbers.
        reason: String,
    },
    /// Writing the output failed.
    #[error("writing the sweep output: {0}")]
    Io(#[from] std::io::Error),
}
