//! Strokes at a multiple of the angle's own period (docs/model.md §2.10,
//! "Harmonic strokes").
//!
//! Catches are at least `min_stroke_s` (1 s) apart (§2.3). A crew faster
//! than 60 str/min — none is: race starts reach about 50 — or a recording
//! whose declared sample rate is too high (50 Hz read as 100 Hz shows a crew
//! at 32 str/min rowing 64) has its catches closer than that, so every
//! other one is skipped: every "stroke" holds two real strokes, at half the
//! rate and with twice the work. The gate angle itself says how often it
//! repeats: the first peak of its autocorrelation ([`PERIOD_SEARCH_S`],
//! above [`MIN_PERIODICITY`]) is the real stroke period. Kept strokes whose
//! median duration is more than [`HARMONIC_RATIO`] times that period (or
//! less than its inverse) are not strokes.

use rowdyn_signal::Channel;

use super::stats::{fundamental_period_s, median};
use super::{FaultKind, SensorFault};
use crate::CrewModel;

/// Lags searched for the angle's period (s): 100 str/min down to below 9 str/min.
pub const PERIOD_SEARCH_S: (f64, f64) = (0.6, 7.0);

/// The autocorrelation a period's peak must reach to count (a rowing angle: 0.9 and more).
pub const MIN_PERIODICITY: f64 = 0.5;

/// Strokes this many times the angle's period (or less than its inverse) are not strokes.
pub const HARMONIC_RATIO: f64 = 1.5;

/// Plausible stroke rates (str/min): below, a pause (§2.4); above, no crew.
pub const PLAUSIBLE_RATE_SPM: (f64, f64) = (10.0, 60.0);

/// The reference angle's own period against the kept strokes' median duration.
pub fn harmonic_strokes(model: &CrewModel) -> Vec<SensorFault> {
    let stroke = &model.stroke;
    let filtered = &stroke.filtered;
    let Some(reference) = model.crew.rowers.iter().find(|r| r.seat == stroke.reference_seat) else { return Vec::new() };
    let Some(channel) = reference.gate_channels(rowdyn_signal::ChannelKind::GateAngle).next() else { return Vec::new() };
    let Some(angle) = filtered.get(&channel) else { return Vec::new() };
    let fs = filtered.sample_rate_hz;
    let durations: Vec<f64> = stroke.strokes.kept.iter().map(|s| s.duration_s(fs)).collect();
    let Some(duration_s) = median(&durations) else { return Vec::new() };
    // The angle over the kept strokes only: a pause or a warm-up elsewhere has its own rhythm.
    let (start, end) = match super::stats::kept_span(&stroke.strokes.kept, angle.len()) {
        Some(span) => span,
        None => return Vec::new(),
    };
    let Some((period_s, peak)) = fundamental_period_s(&angle[start..end], fs, PERIOD_SEARCH_S, MIN_PERIODICITY) else {
        return Vec::new();
    };
    let ratio = duration_s / period_s;
    if (1.0 / HARMONIC_RATIO..=HARMONIC_RATIO).contains(&ratio) {
        return Vec::new();
    }
    vec![describe(channel, period_s, peak, duration_s, ratio)]
}

fn describe(channel: Channel, period_s: f64, peak: f64, duration_s: f64, ratio: f64) -> SensorFault {
    let (lo, hi) = PLAUSIBLE_RATE_SPM;
    let angle_rate = 60.0 / period_s;
    let beyond = if angle_rate > hi {
        format!("; {angle_rate:.0} str/min is beyond the {lo:.0}–{hi:.0} str/min any crew rows")
    } else {
        String::new()
    };
    let (what, cause) = if ratio > 1.0 {
        (
            format!("every stroke holds {:.0} real strokes", ratio.round()),
            format!(
                "likely a sample rate declared too high (50 Hz read as 100 Hz doubles every rate) or a crew faster than \
                 `min_stroke_s` allows{beyond}; check `sample_rate_hz` against the time column and the rate"
            ),
        )
    } else {
        (
            format!("every real stroke is cut into {:.0}", (1.0 / ratio).round()),
            "likely a sample rate declared too low, or a reference angle with two dips per stroke; check `sample_rate_hz`".to_owned(),
        )
    };
    SensorFault {
        kind: FaultKind::HarmonicStrokes,
        subject: format!("the strokes cut at `{channel}`"),
        channels: vec![channel.to_string()],
        measured: format!(
            "the angle repeats every {period_s:.3} s ({angle_rate:.1} str/min; autocorrelation {peak:.2}) but the kept strokes last \
             {duration_s:.3} s ({:.1} str/min), {ratio:.2} × its period: {what}",
            60.0 / duration_s
        ),
        limit: format!("a stroke lasts one period of its own angle (within ×{HARMONIC_RATIO})"),
        cause,
        span: None,
    }
}
