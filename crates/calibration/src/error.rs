//! The error type of the calibration crate.

use rowdyn_dynamics::DynamicsError;
use rowdyn_signal::SignalError;

/// Everything that can go wrong while calibrating a crew model.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CalibrationError {
    /// Building or evaluating the crew model failed.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// Re-averaging the recording failed.
    #[error(transparent)]
    Signal(#[from] SignalError),
    /// A bound's lower end lies above its upper end (or is not a number).
    #[error("calibration bound `{name}`: lower bound {lo} is above upper bound {hi}")]
    InvalidBound {
        /// The bound, e.g. `gain` or `offset_n`.
        name: String,
        /// Its lower end.
        lo: f64,
        /// Its upper end.
        hi: f64,
    },
    /// A setting has an impossible value.
    #[error("calibration setting `{name}` = {value}: {limit}")]
    InvalidSetting {
        /// The setting.
        name: String,
        /// Its value, as text.
        value: String,
        /// What it must be.
        limit: String,
    },
    /// A sensor fault in a session: calibrating would move healthy rowers'
    /// gains to absorb it (docs/model.md §2.10).
    #[error(
        "session `{session}`: the foot forces are not calibrated, a sensor fault comes first: {fault}{more}; calibrating would move \
         the other rowers' gains to absorb it"
    )]
    SensorFault {
        /// The session.
        session: String,
        /// The first fault.
        fault: Box<rowdyn_dynamics::faults::SensorFault>,
        /// How many more, in words.
        more: String,
    },
    /// The foot-force calibration needs every rower's foot-stretcher force.
    #[error("session `{session}`: foot-force calibration needs channel `{channel}`, which the recording does not have")]
    MissingFootForce {
        /// The session.
        session: String,
        /// The missing channel, e.g. `r1_foot_fx`.
        channel: rowdyn_signal::Channel,
    },
    /// The residual vectors of a problem do not fit together.
    #[error("calibration problem: {detail}")]
    Dimension {
        /// What does not match.
        detail: String,
    },
    /// The model produced a non-finite number.
    #[error("session `{session}`: the {what} is not finite")]
    NonFinite {
        /// The session.
        session: String,
        /// Which quantity.
        what: String,
    },
    /// Sessions of a joint calibration do not have the same rowers.
    #[error("joint calibration: sessions `{first}` and `{other}` do not have the same rowers: {detail}")]
    CrewMismatch {
        /// The first session.
        first: String,
        /// The session that differs.
        other: String,
        /// Which seat or mass differs.
        detail: String,
    },
    /// A joint calibration needs at least one session.
    #[error("joint calibration: no sessions given")]
    NoSessions,
    /// clarabel did not accept the problem data.
    #[error("clarabel rejected the {problem}: {message}")]
    SolverSetup {
        /// Which program.
        problem: String,
        /// clarabel's message.
        message: String,
    },
    /// clarabel ended with a status other than `Solved`.
    #[error("clarabel could not solve the {problem}: status `{status}` after {iterations} iterations")]
    NotSolved {
        /// Which program.
        problem: String,
        /// clarabel's status, e.g. `PrimalInfeasible`.
        status: crate::status::SolveStatus,
        /// Interior-point iterations made.
        iterations: u32,
    },
    /// A rower's blade coefficient cannot be fitted (docs/model.md §8).
    #[error("rower {seat}: the blade coefficient C2 cannot be fitted: {reason}")]
    BladeFit {
        /// Seat.
        seat: rowdyn_dynamics::Seat,
        /// Why, in words.
        reason: String,
    },
    /// The caller stopped the bootstrap (its stop flag was set, e.g. by
    /// Ctrl-C in Python) before every resample was solved.
    #[error("bootstrap: stopped after {done} of {resamples} resamples")]
    Stopped {
        /// Resamples solved before it stopped.
        done: usize,
        /// Resamples asked for.
        resamples: usize,
    },
    /// Every bootstrap resample failed.
    #[error("bootstrap: all {resamples} resamples failed; the first: {first}")]
    BootstrapFailed {
        /// Resamples tried.
        resamples: usize,
        /// The first failure's message.
        first: String,
    },
    /// A parameter the data cannot determine (a dead sensor, a residual that
    /// does not depend on it): refused instead of a degenerate interval.
    #[error("session `{session}`: {parameter} cannot be calibrated: {reason}")]
    Unidentifiable {
        /// The session.
        session: String,
        /// Which parameter, e.g. `the gain and offset of rower 2 (stroke)`.
        parameter: String,
        /// Why.
        reason: String,
    },
    /// A solved calibration whose corrected foot forces still explain the
    /// boat's acceleration worse than its mean would: no correction is given
    /// (a gain and offset that fit nothing would pass for a calibration).
    #[error(
        "session `{session}`: the calibrated foot forces explain the boat's acceleration worse than a constant would \
         (RMSE {rmse_after_mps2:.3} m/s² after the calibration, against the measured acceleration's SD {measured_sd_mps2:.3} m/s²): {detail}; no calibration is given"
    )]
    Implausible {
        /// The session.
        session: String,
        /// The acceleration RMSE with the fitted correction (m/s²).
        rmse_after_mps2: f64,
        /// The SD of the measured averaged boat acceleration (m/s²).
        measured_sd_mps2: f64,
        /// What the data suggest: sensors that read inverted, parameters on their bounds.
        detail: String,
    },
    /// The same recording given twice (or overlapping pieces of one) to a joint fit.
    #[error("joint calibration: sessions `{first}` and `{other}` {detail}: a joint fit must not count strokes twice (it would narrow the intervals for nothing)")]
    DuplicateSession {
        /// The first session.
        first: String,
        /// The session that repeats it.
        other: String,
        /// What they share.
        detail: String,
    },
}
