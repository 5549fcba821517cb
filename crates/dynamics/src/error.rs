//! The error type of the dynamics crate.

use rowdyn_signal::{Channel, Seat};

use crate::method::Method;

/// Everything that can go wrong while building or evaluating a crew model.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// Reading or processing the recording failed.
    #[error(transparent)]
    Signal(#[from] rowdyn_signal::SignalError),
    /// The crew's handle power and the hull's drag power at the measured
    /// speed disagree beyond any boat's efficiency ([`crate::CrewLimits::check_power`]).
    #[error(
        "{context}: the crew's handle power, {handle_w:.0} W, is {ratio:.2} × the hull's drag power at the measured mean speed \
         ({drag_w:.0} W at {speed_mps:.2} m/s with drag_c1 = {drag_c1:.3}): outside the plausible {low}–{high} (crew_limits.power_balance){hint}; \
         check the manifest's `units.force`, `v_avg` and `drag_c1`"
    )]
    ImplausiblePower {
        /// The file.
        context: String,
        /// `ΣW_handle/T` over the averaged stroke (W).
        handle_w: f64,
        /// `mean(C1·|v|³)` over the averaged stroke (W).
        drag_w: f64,
        /// `handle_w/drag_w`.
        ratio: f64,
        /// The mean boat speed (m/s).
        speed_mps: f64,
        /// `C1` (N/(m/s)²).
        drag_c1: f64,
        /// The plausible range of the ratio.
        low: f64,
        /// Its upper end.
        high: f64,
        /// The force unit that would fit, if one does.
        hint: String,
    },
    /// The accelerometer's speed swing and the speed channel's disagree
    /// beyond a smoothed or noisy speed sensor ([`crate::CrewLimits::check_accel`]).
    #[error(
        "{context}: within a stroke the speed channel `boat_speed` swings by {speed_swing_mps:.3} m/s (SD), {ratio:.2} × the swing of \
         the speed integrated from `boat_accel` ({accel_swing_mps:.3} m/s): outside the plausible {low}–{high} \
         (crew_limits.speed_swing_ratio){hint}; check the accelerometer's unit (docs/formats.md: m/s²), or drop a speed column that is noise"
    )]
    ImplausibleAccel {
        /// The file.
        context: String,
        /// SD of the averaged stroke's boat speed from the accelerometer (m/s).
        accel_swing_mps: f64,
        /// The speed channel's SD within the strokes (m/s).
        speed_swing_mps: f64,
        /// `speed_swing_mps/accel_swing_mps`.
        ratio: f64,
        /// The plausible range of the ratio.
        low: f64,
        /// Its upper end.
        high: f64,
        /// The unit that would fit, if one does.
        hint: String,
    },
    /// A sensor whose channels disagree with each other or with the boat's
    /// physics (docs/model.md §2.10; [`crate::faults`]).
    #[error("{context}: a sensor fault: {fault}{remedy}{also}")]
    SensorFault {
        /// The file.
        context: String,
        /// The first fault found.
        fault: Box<crate::faults::SensorFault>,
        /// What the bad-data policy could do about it, if anything.
        remedy: String,
        /// The other faults found, briefly.
        also: String,
    },
    /// A crew, rigging or model value is impossible.
    #[error("{context}: `{field}` = {value}: {limit}")]
    InvalidValue {
        /// Where: the file and rower, e.g. `session.ron: rower 2 (stroke)`.
        context: String,
        /// The field.
        field: String,
        /// Its value, as text.
        value: String,
        /// The limit it crossed.
        limit: String,
    },
    /// The boat class is not one rowdyn knows.
    #[error("{context}: unknown boat class `{class}` (known: 1x 2x 4x 8x 2- 2+ 4- 4+ 8+)")]
    UnknownBoatClass {
        /// Where.
        context: String,
        /// The class as written.
        class: String,
    },
    /// A method needs a channel the recording lacks.
    #[error("method `{method}` needs channel `{channel}`, which the recording does not have")]
    MissingChannel {
        /// The method.
        method: Method,
        /// The channel.
        channel: Channel,
    },
    /// A method whose parameters must be fitted first.
    #[error("method `{method}` has no fitted parameters: {how}")]
    NotFitted {
        /// The method.
        method: Method,
        /// How to fit it.
        how: &'static str,
    },
    /// A seat the crew does not have.
    #[error("there is no seat {seat} in a crew of {rowers} (seats 1..{rowers} from the bow)")]
    UnknownSeat {
        /// The seat asked for.
        seat: Seat,
        /// How many rowers the crew has.
        rowers: usize,
    },
    /// A foot-force correction built for another crew.
    #[error("the foot-force correction is for seats {}, the crew has seats {}", seat_list(.correction), seat_list(.crew))]
    CorrectionMismatch {
        /// The correction's seats.
        correction: Vec<Seat>,
        /// The crew's seats.
        crew: Vec<Seat>,
    },
}

fn seat_list(seats: &[Seat]) -> String {
    let numbers: Vec<String> = seats.iter().map(Seat::to_string).collect();
    format!("[{}]", numbers.join(", "))
}
