//! The error type of the pipeline: each crate's error, with the file and the
//! step it happened in.

use std::path::PathBuf;

use rowdyn_calibration::CalibrationError;
use rowdyn_dynamics::DynamicsError;
use rowdyn_rigging::RiggingError;
use rowdyn_session::SessionError;

/// Everything that can go wrong along the pipeline (the crates' errors are
/// boxed: they carry paths and messages, and a `Result` stays small).
/// The step variants name
/// the file and what was being done; their source is the crate's own error,
/// which names the line, column, field, channel or rower.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Loading a session (manifest or data file).
    #[error(transparent)]
    Load(Box<SessionError>),
    /// Filtering, cutting, averaging and modelling a session's recording.
    #[error("{path}: analysing the recording")]
    Analyse {
        /// The session manifest.
        path: PathBuf,
        /// Why.
        #[source]
        source: Box<DynamicsError>,
    },
    /// Splitting a whole recording into steady-pace segments.
    #[error("{path}: splitting the recording into steady segments")]
    Segment {
        /// The session manifest.
        path: PathBuf,
        /// Why.
        #[source]
        source: Box<DynamicsError>,
    },
    /// Calibrating the foot forces of a session.
    #[error("{path}: calibrating the foot forces")]
    Calibrate {
        /// The session manifest.
        path: PathBuf,
        /// Why.
        #[source]
        source: Box<CalibrationError>,
    },
    /// Calibrating the session of a sweep file.
    #[error("{sweep}: calibrating the foot forces of {session}")]
    CalibrateSweep {
        /// The sweep file.
        sweep: PathBuf,
        /// Its session manifest.
        session: PathBuf,
        /// Why.
        #[source]
        source: Box<CalibrationError>,
    },
    /// A session with nothing to calibrate: no foot-stretcher force channel.
    #[error("{}: nothing to calibrate: the recording has no foot-stretcher force {} (a boat with gate sensors only); \
             the crew's motion comes from the boat instead, see `rowdyn analyze` (methods `crew` and `kinematic`)", .path.display(), channels_named(.missing))]
    NothingToCalibrate {
        /// The session manifest.
        path: PathBuf,
        /// The foot-force channels it lacks.
        missing: Vec<rowdyn_signal::Channel>,
    },
    /// A calibration problem without a file (several sessions, settings).
    #[error(transparent)]
    Calibration(Box<CalibrationError>),
    /// The model itself (a wrong seat, a correction for another crew, …).
    #[error(transparent)]
    Dynamics(Box<DynamicsError>),
    /// The rigging model, a sweep file or a sweep.
    #[error(transparent)]
    Rigging(Box<RiggingError>),
    /// A piece asked of a session that is not a PowerLine CSV export.
    #[error("{}: --piece needs a PowerLine CSV export (or a manifest with `format: PowerLineExport`)", .path.display())]
    PieceOfManifest {
        /// The session.
        path: PathBuf,
    },
    /// A whole recording none of whose parts could be analysed.
    #[error("{}: {problem}", .path.display())]
    Segments {
        /// The session.
        path: PathBuf,
        /// What was found instead.
        problem: String,
    },
    /// A sweep axis asked for by name that the sweep does not have.
    #[error("no sweep axis `{column}` (the axes are: {})", .axes.join(", "))]
    NoAxis {
        /// The name asked for.
        column: String,
        /// The sweep's axes.
        axes: Vec<String>,
    },
    /// A line plot of a sweep of more (or fewer) axes than one.
    #[error("a line of the mean speed needs a sweep of one axis; this one has {axes} (a heat map shows two)")]
    LineNeedsOneAxis {
        /// The sweep's number of axes.
        axes: usize,
    },
    /// The bounded optimiser of a sweep file.
    #[error("{}: optimising within the axes' ranges", .path.display())]
    Optimise {
        /// The sweep file.
        path: PathBuf,
        /// Why.
        #[source]
        source: Box<RiggingError>,
    },
    /// `match` over sessions that cannot share a boat, or a line-up that cannot be formed.
    #[error("{path}: {problem}")]
    Match {
        /// The session (or the first one) concerned.
        path: PathBuf,
        /// What is wrong, naming the classes, seat counts or sides.
        problem: String,
    },
    /// A squad file or a line-up of virtual seat racing (it names the file, rower or seat).
    #[error(transparent)]
    Lineup(#[from] rowdyn_rigging::lineup::LineupError),
}

/// The error and its causes on one line, `error: cause: cause`.
pub(crate) fn chain(error: &(dyn std::error::Error + 'static)) -> String {
    let mut text = error.to_string();
    let mut cause = error.source();
    while let Some(c) = cause {
        text.push_str(": ");
        text.push_str(&c.to_string());
        cause = c.source();
    }
    text
}

fn channels_named(channels: &[rowdyn_signal::Channel]) -> String {
    match channels {
        [] => "channel".to_owned(),
        [one] => format!("channel `{one}`"),
        [first, .., last] => format!("channels `{first}` … `{last}` ({} of them)", channels.len()),
    }
}

impl From<CalibrationError> for Error {
    fn from(e: CalibrationError) -> Error {
        Error::Calibration(Box::new(e))
    }
}

impl From<SessionError> for Error {
    fn from(e: SessionError) -> Error {
        Error::Load(Box::new(e))
    }
}

impl From<DynamicsError> for Error {
    fn from(e: DynamicsError) -> Error {
        Error::Dynamics(Box::new(e))
    }
}

impl From<RiggingError> for Error {
    fn from(e: RiggingError) -> Error {
        Error::Rigging(Box::new(e))
    }
}
