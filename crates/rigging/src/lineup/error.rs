//! Errors of line-up evaluation (docs/model.md §8, "A crew from rowers
//! recorded apart"): each names the rower, the session or the boat.

use std::path::PathBuf;

use rowdyn_dynamics::Seat;

/// Why a rower cannot be taken out of her session, or a line-up cannot be
/// evaluated. A rower who cannot row in the target boat is excluded by
/// name with one of these (`LineupRanking::excluded`); a squad that cannot
/// fill the boat is an error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LineupError {
    /// The session's blades could not be fitted, so its rowers have no
    /// blade law for the forward model (docs/model.md §8).
    #[error("session `{session}`: no blade fit, so its rowers cannot be simulated forward: {reason}")]
    NoBladeFit {
        /// The session.
        session: String,
        /// Why (the blade fit's or the hydrodynamic model's reason).
        reason: String,
    },
    /// The rower's session kept no strokes: there is no averaged stroke of hers.
    #[error("{rower} (session `{session}`): no kept strokes, so no stroke of hers to take into another boat")]
    NoKeptStrokes {
        /// The rower.
        rower: String,
        /// Her session.
        session: String,
    },
    /// Her rate differs from the common rate by more than the limit: her
    /// stroke would be stretched beyond what the rule of docs/model.md §8 is for.
    #[error("{rower}: rate {rate_spm:.1} str/min is {:.1} from the common {common_spm:.1} (limit ±{limit_spm:.1})", (rate_spm - common_spm).abs())]
    RateTooFar {
        /// The rower.
        rower: String,
        /// Her recorded rate (str/min).
        rate_spm: f64,
        /// The common rate (str/min).
        common_spm: f64,
        /// The largest difference taken (str/min).
        limit_spm: f64,
    },
    /// A sculler offered to a sweep boat or a sweep rower to a sculling one.
    #[error("{rower}: a {kind} rower cannot row in a {class}")]
    WrongKind {
        /// The rower.
        rower: String,
        /// `sculling` or `sweep`.
        kind: &'static str,
        /// The target class.
        class: String,
    },
    /// A sweep boat needs half its rowers on each side.
    #[error("a {class} needs {need} {side} rowers, the squad has {have}")]
    SideShort {
        /// The target class.
        class: String,
        /// `port` or `starboard`.
        side: &'static str,
        /// Eligible candidates on that side.
        have: usize,
        /// Seats on that side.
        need: usize,
    },
    /// More seats than (eligible) candidates.
    #[error("a {class} has {seats} seats, the squad {candidates} eligible candidates")]
    TooFewCandidates {
        /// The target class.
        class: String,
        /// Seats.
        seats: usize,
        /// Eligible candidates.
        candidates: usize,
    },
    /// The common rate is the stroke seat's, but no rower is fixed in the stroke seat.
    #[error("the common rate is the stroke seat's, but no rower is fixed in seat {seat} of the {class}: fix one or give the rate")]
    StrokeSeatNotFixed {
        /// The target class.
        class: String,
        /// The stroke seat.
        seat: Seat,
    },
    /// A fixed seat that cannot be honoured.
    #[error("fixed seat {seat} ({rower}): {problem}")]
    FixedSeat {
        /// The seat.
        seat: Seat,
        /// The rower asked for.
        rower: String,
        /// What is wrong.
        problem: String,
    },
    /// Two candidates with the same name.
    #[error("two candidates are called `{0}`: line-ups name rowers, so names must be unique")]
    DuplicateRower(String),
    /// A value out of its range.
    #[error("{context}: {field} = {value} {limit}")]
    Invalid {
        /// Where.
        context: String,
        /// Which value.
        field: String,
        /// Its value as written.
        value: String,
        /// The range, in words.
        limit: String,
    },
    /// No line-up could be simulated to a periodic stroke.
    #[error("none of the {tried} line-ups has a periodic stroke; the first: {first}")]
    NoneRowable {
        /// Line-ups tried.
        tried: usize,
        /// The first one's reason.
        first: String,
    },
    /// A rower file that cannot be read or written.
    #[error("{}: {problem}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        problem: String,
    },
}
