//! Sensor faults that look like data (docs/model.md §2.10, rowdyn's addition).
//!
//! Every channel of a faulty recording can pass its own plausibility range
//! (§1.1): a gate force ×2.5 from a wrong calibration constant, an angle
//! wired with the wrong sign, X and Y columns swapped, an accelerometer
//! mounted backwards, a channel frozen at its last value. What gives them
//! away is how the channels agree with each other and with the physics of a
//! boat. Each check here measures one such agreement and, when it is
//! broken, returns a [`SensorFault`]: which rower, gate or channel, what was
//! measured, the limit crossed and the likely cause.
//!
//! Two passes:
//!
//! * [`screen_faults`] on the raw recording as it is loaded (next to the
//!   plausibility screen, `rowdyn_signal::screen_recording`): stretches where
//!   a used channel is stuck ([`stuck`]) and channels that hold the same
//!   values as another ([`duplicate`]). A stuck stretch is what
//!   `bad_data: DropStrokes` can exclude: it becomes an exclusion and every
//!   stroke over it is dropped and counted.
//! * [`check_model`] on the averaged crew model: the stroke period against
//!   the gate angle's own period ([`rate`]), every gate's force components
//!   and angle sign ([`gates`]), a sculler's two gates against each other, the
//!   rowers against the crew's spread ([`spread`]), the accelerometer's sign
//!   ([`accel`]) and each foot force against her gate force ([`foot`]). These
//!   concern a sensor over the whole recording: nothing can be dropped, so
//!   they stop the command under either policy.
//!
//! The checks cost a few passes over the recording each (the lag searches
//! run on a copy decimated to at most 100 Hz), so they run on every load.

pub mod accel;
pub mod duplicate;
pub mod foot;
pub mod gates;
pub mod rate;
pub mod spread;
mod stats;
pub mod stuck;

use rowdyn_signal::{BadDataPolicy, Recording};
use serde::Serialize;

use crate::{Crew, CrewModel, DynamicsError};

/// Whether checks over `samples` samples in all are worth sharing out over
/// the cores: below this, waking a second thread costs more than the half
/// it saves (one gate of a 40 s recording, 2000 samples, is ~0.4 M instructions).
pub(crate) fn worth_sharing(samples: usize) -> bool {
    samples >= 8 * 1024
}

/// What kind of fault a check found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum FaultKind {
    /// A used channel holds one value (or nothing but zero) for longer than
    /// the crew takes for a stroke and a half while the crew rows.
    StuckChannel,
    /// Two channels hold the same values: one sensor read into two places.
    DuplicateChannel,
    /// The catches are a multiple of the gate angle's own period (or a
    /// fraction of it): every "stroke" is several real strokes.
    HarmonicStrokes,
    /// A gate's `F_Y` is out of proportion with its `F_X` for an oar.
    GateForceComponents,
    /// A gate's force does work against its angle: the angle (or the
    /// force) reads with the wrong sign.
    GateAngleSign,
    /// A sculler's two gates are out of step with each other.
    ScullerGatesOutOfStep,
    /// A sculler's two gates do clearly different work.
    ScullerGatesWork,
    /// A rower's work or peak force is far outside the crew's spread.
    CrewSpread,
    /// The accelerometer reads against the speed channel or the gate forces.
    AccelSign,
    /// A foot force that does not line up with its rower's gate force:
    /// another rower's, or a sensor that reads inverted.
    FootForceMismatch,
}

impl FaultKind {
    /// A short name, for messages and dropped-stroke reasons.
    pub fn name(self) -> &'static str {
        match self {
            FaultKind::StuckChannel => "a stuck channel",
            FaultKind::DuplicateChannel => "a duplicated channel",
            FaultKind::HarmonicStrokes => "strokes at a multiple of the angle's period",
            FaultKind::GateForceComponents => "gate force components out of proportion",
            FaultKind::GateAngleSign => "a gate angle against its force",
            FaultKind::ScullerGatesOutOfStep => "a sculler's gates out of step",
            FaultKind::ScullerGatesWork => "a sculler's gates of different work",
            FaultKind::CrewSpread => "a rower outside the crew's spread",
            FaultKind::AccelSign => "an accelerometer against the boat",
            FaultKind::FootForceMismatch => "a foot force out of line with her gate force",
        }
    }
}

impl std::fmt::Display for FaultKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A stretch of the recording a fault covers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FaultSpan {
    /// First sample (index into the recording).
    pub start: usize,
    /// One past the last sample.
    pub end: usize,
    /// Time of the first sample (s, on the recording's time axis).
    pub start_s: f64,
    /// Time of the last sample (s).
    pub end_s: f64,
    /// Its length, samples over the sample rate (s).
    pub length_s: f64,
}

impl FaultSpan {
    /// The span `start..end` of `recording`, with its times.
    pub(crate) fn of(recording: &Recording, start: usize, end: usize) -> FaultSpan {
        let time = |k: usize| recording.time_s.get(k).copied().unwrap_or(k as f64 / recording.sample_rate_hz);
        let length_s = end.saturating_sub(start) as f64 / recording.sample_rate_hz;
        FaultSpan { start, end, start_s: time(start), end_s: time(end.saturating_sub(1).max(start)), length_s }
    }
}

/// One finding: which sensor, what was measured, the limit it crossed and
/// the likely cause, in words (docs/model.md §2.10).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SensorFault {
    /// The kind of fault.
    pub kind: FaultKind,
    /// Who or what: `rower 3 (three), gate r3_port`, or a channel.
    pub subject: String,
    /// The channels involved, by canonical name.
    pub channels: Vec<String>,
    /// What was measured, with its number and unit.
    pub measured: String,
    /// The limit crossed and the setting or reason behind it.
    pub limit: String,
    /// The likely cause and what to check.
    pub cause: String,
    /// The stretch of the recording, when the fault covers only part of it.
    pub span: Option<FaultSpan>,
}

impl std::fmt::Display for SensorFault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({}): {}; the limit: {}; {}", self.subject, self.kind, self.measured, self.limit, self.cause)
    }
}

/// What [`screen_faults`] found and did.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct FaultReport {
    /// Faults excluded as stretches under `bad_data: DropStrokes`.
    pub excluded: Vec<SensorFault>,
}

/// The error of a recording with a fault: the first one found, and how many more.
pub(crate) fn fault_error(context: &str, mut faults: Vec<SensorFault>, policy: BadDataPolicy) -> DynamicsError {
    let first = faults.remove(0);
    let mut also = String::new();
    if !faults.is_empty() {
        let names: Vec<String> = faults.iter().take(3).map(|f| format!("{} ({})", f.subject, f.kind)).collect();
        let more = if faults.len() > 3 { format!(" and {} more", faults.len() - 3) } else { String::new() };
        also = format!(" (also: {}{more})", names.join("; "));
    }
    let remedy = match (first.span.is_some(), policy) {
        (true, BadDataPolicy::Reject) => {
            "; `bad_data: DropStrokes` in the manifest (or `--drop-bad-strokes`) drops the strokes over it".to_owned()
        }
        _ => String::new(),
    };
    DynamicsError::SensorFault { context: context.to_owned(), fault: Box::new(first), remedy, also }
}

/// The raw-recording checks of a freshly loaded (and screened) recording:
/// stuck stretches in every used channel of `crew` ([`stuck`]) and
/// duplicated channels ([`duplicate`]). Under [`BadDataPolicy::DropStrokes`]
/// a stuck stretch is excluded (its samples replaced so that no filter or
/// integral spreads it, every stroke over it dropped with the fault as its
/// reason); under `Reject` it is an error. `context` names the file.
///
/// # Errors
/// [`DynamicsError::SensorFault`] naming the first fault (and how many more).
pub fn screen_faults(crew: &Crew, recording: &mut Recording, policy: BadDataPolicy, context: &str) -> Result<FaultReport, DynamicsError> {
    let mut errors = duplicate::duplicated_channels(crew, recording);
    let stretches = stuck::stuck_stretches(crew, recording);
    let mut report = FaultReport::default();
    match policy {
        BadDataPolicy::Reject => errors.extend(stretches),
        BadDataPolicy::DropStrokes => {
            for fault in stretches {
                stuck::exclude(recording, &fault);
                report.excluded.push(fault);
            }
        }
    }
    if errors.is_empty() {
        Ok(report)
    } else {
        Err(fault_error(context, errors, policy))
    }
}

/// The checks of the averaged model (see the module documentation), in the
/// order a cause explains its consequences: the stroke period first (a
/// wrong one makes every other number wrong), then each gate's own
/// channels, a sculler's pair, the crew's spread, the accelerometer and the
/// foot forces. `context` names the file.
///
/// # Errors
/// [`DynamicsError::SensorFault`] naming the first fault (and how many more).
pub fn check_model(model: &CrewModel, context: &str) -> Result<(), DynamicsError> {
    let faults = model_faults(model);
    if faults.is_empty() {
        Ok(())
    } else {
        Err(fault_error(context, faults, BadDataPolicy::Reject))
    }
}

/// Every fault [`check_model`] would name, most fundamental first.
pub fn model_faults(model: &CrewModel) -> Vec<SensorFault> {
    let mut faults = Vec::new();
    faults.extend(rate::harmonic_strokes(model));
    if !faults.is_empty() {
        // Every average below mixes two strokes: what they say is noise.
        return faults;
    }
    let gates = gates::GateMeasures::of(model);
    faults.extend(gates::component_faults(model, &gates));
    faults.extend(gates::sign_faults(model, &gates));
    faults.extend(gates::sculler_faults(model, &gates));
    // A rower already named for her own gate needs no spread finding on top.
    let named: Vec<rowdyn_signal::Seat> = gates.faulty_seats(&faults);
    faults.extend(spread::spread_faults(model, &named));
    faults.extend(accel::accel_faults(model));
    faults.extend(foot::foot_faults(model, &named));
    faults
}
