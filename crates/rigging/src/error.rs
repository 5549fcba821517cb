//! Errors of the rigging crate.

use std::path::PathBuf;

use rowdyn_dynamics::DynamicsError;

/// Why one rigging configuration cannot be rowed (a row of a sweep keeps its
/// place and carries this as its `reason`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Infeasible {
    /// A validity check of thesis appendix C failed (MODEL.md §7).
    #[error("rower {seat}: {parameter} = {value} m {limit}")]
    Invalid {
        /// Seat of the rower.
        seat: usize,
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
        seat: usize,
        /// `blade_area` or `power`.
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
        seat: usize,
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
        seat: usize,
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
    /// Neighbouring rowers' spaces overlap after their foot-stretcher shifts.
    #[error("rowers {bow_seat} and {stern_seat}: foot-stretcher shifts {bow_shift_m} m and {stern_shift_m} m close the space between them by {closing_m:.4} m, more than the {limit_m} m clearance")]
    SpacesOverlap {
        /// The bow-side rower's seat.
        bow_seat: usize,
        /// The stern-side rower's seat (bow_seat + 1).
        stern_seat: usize,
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

/// Errors of model building, sweep files and sweeps.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RiggingError {
    /// From the dynamic model (session loading, RON syntax with position, …).
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// A sweep file that parses but makes no sense (unknown rower, steps = 0, …).
    #[error("{path}: {problem}")]
    SweepFile {
        /// The sweep file.
        path: PathBuf,
        /// What is wrong, naming the axis / field.
        problem: String,
    },
    /// A grid axis or change that is not usable (not tied to a file).
    #[error("{0}")]
    Grid(String),
    /// The model's own inputs are unusable (e.g. a rower count mismatch).
    #[error("{0}")]
    Model(String),
    /// [`crate::Mode::Hydrodynamic`] cannot be built on this session (the
    /// blade law cannot be fitted, the baseline has no periodic state).
    #[error("hydrodynamic model: {0}")]
    Hydro(String),
    /// A requested mode that is specified but not implemented yet.
    #[error("sweep mode `{0}` is not implemented")]
    NotImplemented(String),
    /// The baseline rigging itself fails a check.
    #[error("the session's own rigging is not valid: {0}")]
    Baseline(Infeasible),
    /// Writing the output failed.
    #[error("writing the sweep output: {0}")]
    Io(#[from] std::io::Error),
}
