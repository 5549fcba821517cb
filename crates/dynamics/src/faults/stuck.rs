//! Stuck channels (docs/model.md §2.10, "Stuck stretches"): a used channel
//! that holds one value — frozen at its last sample, or reading exactly
//! zero — for longer than a stroke and a half while the crew rows.
//!
//! Every channel the model uses varies within every stroke (a gate force by
//! hundreds of newtons, an angle by tens of degrees, the hull's acceleration
//! by metres per second squared, a seat by decimetres), so a stretch that
//! stays within the channel's dead floor (§1.1: 2 N, 0.2°, 0.02 m/s², 2 mm;
//! 1 mm/s for the speed) for [`STUCK_STROKES`] strokes cannot be a working
//! sensor — provided the crew is rowing then (a pause at the easy, when
//! forces rest at zero, is no fault; nor is a logger that holds every
//! channel at once). The crew rows in a half stroke of the stretch when
//! *most* of the crew's other gate angles (more than half of them) each
//! sweep at least [`ROWING_ARC_DEG`] within it; the stretch is a fault when
//! such half strokes add up to the minimum length. One angle is not enough:
//! a stretch that ends as the crew takes up rowing again sees every angle
//! step once at its edge, and one sensor can be the odd one. A channel that
//! holds one value over the whole recording is dead (§1.1) and named there.

use rayon::prelude::*;
use rowdyn_signal::{Channel, ChannelKind, Exclusion, Quantity, Recording};

use super::stats::fundamental_period_s;
use super::{FaultKind, FaultSpan, SensorFault};
use crate::Crew;

/// A stretch is stuck when it lasts longer than this many of the crew's strokes.
pub const STUCK_STROKES: f64 = 1.5;

/// …and at least this long (s), whatever the rate.
pub const STUCK_MIN_S: f64 = 2.0;

/// Without a period to go by (no periodic angle): one stroke at the
/// slowest rate rowdyn keeps (10 str/min, §2.4), times [`STUCK_STROKES`].
const FALLBACK_STROKE_S: f64 = 6.0;

/// The crew rows in a half stroke when most of its other gate angles each sweep
/// this much (°) within it, the stroke-sized excursion of §2.3.
pub const ROWING_ARC_DEG: f64 = 20.0;

/// The windows in which "the crew rows" is judged, as a share of a stroke:
/// any half stroke of rowing holds most of a drive or of a recovery.
const ROWING_WINDOW_STROKES: f64 = 0.5;

/// The range within which a channel of `quantity` counts as holding one
/// value (SI): the dead floors of §1.1.
fn flat_range(quantity: Quantity) -> Option<f64> {
    match quantity {
        Quantity::Force => Some(2.0),
        Quantity::Angle => Some(0.2_f64.to_radians()),
        Quantity::Acceleration => Some(0.02),
        Quantity::Length => Some(0.002),
        Quantity::Speed => Some(1e-3),
        _ => None,
    }
}

/// The channels of `crew` the model reads, in the recording.
pub(crate) fn used_channels(crew: &Crew, recording: &Recording) -> Vec<Channel> {
    let mut used = Vec::new();
    for rower in &crew.rowers {
        for kind in [ChannelKind::GateAngle, ChannelKind::GateForceX, ChannelKind::GateForceY] {
            used.extend(rower.gate_channels(kind));
        }
        used.push(Channel::foot_force(rower.seat));
        used.push(Channel::seat_position(rower.seat));
    }
    used.push(Channel::BOAT_ACCEL);
    used.push(Channel::BOAT_SPEED);
    used.retain(|c| recording.has(c) && !recording.dead_channels.contains_key(c));
    used
}

/// The crew's stroke period from the stroke seat's first gate angle (s), if it is periodic.
pub(crate) fn crew_period_s(crew: &Crew, recording: &Recording) -> Option<f64> {
    let reference = crew.stroke_seat()?;
    let channel = reference.gate_channels(ChannelKind::GateAngle).next()?;
    let angle = recording.get(&channel)?;
    fundamental_period_s(angle, recording.sample_rate_hz, super::rate::PERIOD_SEARCH_S, super::rate::MIN_PERIODICITY).map(|(p, _)| p)
}

/// Every stuck stretch of every used channel of `crew` in `recording`.
pub fn stuck_stretches(crew: &Crew, recording: &Recording) -> Vec<SensorFault> {
    let fs = recording.sample_rate_hz;
    if fs.is_nan() || fs <= 0.0 || recording.len() < 3 {
        return Vec::new();
    }
    let period = crew_period_s(crew, recording);
    let stroke_s = period.unwrap_or(FALLBACK_STROKE_S);
    let min_s = (STUCK_STROKES * stroke_s).max(STUCK_MIN_S);
    let min_samples = (min_s * fs).ceil() as usize;
    let window = ((ROWING_WINDOW_STROKES * stroke_s * fs).ceil() as usize).max(2);
    let used = used_channels(crew, recording);
    let angles: Vec<Channel> = used.iter().copied().filter(|c| c.kind() == ChannelKind::GateAngle).collect();
    let of_channel = |&channel: &Channel| -> Vec<SensorFault> {
        let (Some(range), Some(values)) = (flat_range(channel.quantity()), recording.get(&channel)) else { return Vec::new() };
        let mut faults = Vec::new();
        for (start, end) in flat_runs(values, range, min_samples) {
            if end - start >= values.len() {
                continue; // the whole recording: dead, named by §1.1
            }
            let rowing = rowing_in(recording, &angles, channel, start, end, window);
            if rowing.windows * window < min_samples {
                continue;
            }
            faults.push(describe(recording, channel, values, (start, end), min_s, period, &rowing));
        }
        faults
    };
    // Channel by channel on the cores when there is enough to share, in channel order.
    if super::worth_sharing(used.len() * recording.len()) {
        used.par_iter().flat_map_iter(of_channel).collect()
    } else {
        used.iter().flat_map(of_channel).collect()
    }
}

/// Maximal runs `start..end` of at least `min_samples` samples over which
/// `values` stay within `range` (max − min), in one pass.
fn flat_runs(values: &[f64], range: f64, min_samples: usize) -> Vec<(usize, usize)> {
    let mut runs = Vec::new();
    let mut start = 0;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (k, &v) in values.iter().enumerate() {
        let (l, h) = (lo.min(v), hi.max(v));
        if h - l <= range {
            (lo, hi) = (l, h);
            continue;
        }
        if k - start >= min_samples {
            runs.push((start, k));
        }
        start = k;
        (lo, hi) = (v, v);
    }
    if values.len() - start >= min_samples {
        runs.push((start, values.len()));
    }
    runs
}

/// How much of a stretch the crew rows in.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rowing {
    /// Half-stroke windows of the stretch in which most of the other angles sweep.
    windows: usize,
    /// Complete windows in the stretch.
    of: usize,
    /// The other gate angles of the crew.
    angles: usize,
    /// The window's length (s).
    window_s: f64,
}

/// The complete windows of `window` samples in `start..end` in which more
/// than half of the crew's gate angles other than `channel` each sweep at
/// least [`ROWING_ARC_DEG`]: the crew rows then. No other angle: none.
fn rowing_in(recording: &Recording, angles: &[Channel], channel: Channel, start: usize, end: usize, window: usize) -> Rowing {
    let others: Vec<&[f64]> = angles.iter().filter(|&&a| a != channel).filter_map(|a| recording.get(a)).collect();
    let arc_rad = ROWING_ARC_DEG.to_radians();
    let mut rowing = Rowing { windows: 0, of: 0, angles: others.len(), window_s: window as f64 / recording.sample_rate_hz };
    if others.is_empty() {
        return rowing;
    }
    let mut w = start;
    while w + window <= end {
        let sweeping = others
            .iter()
            .filter(|v| {
                let (lo, hi) = v[w..w + window].iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| (l.min(x), h.max(x)));
                hi - lo >= arc_rad
            })
            .count();
        rowing.of += 1;
        if 2 * sweeping > others.len() {
            rowing.windows += 1;
        }
        w += window;
    }
    rowing
}

fn describe(
    recording: &Recording,
    channel: Channel,
    values: &[f64],
    (start, end): (usize, usize),
    min_s: f64,
    period: Option<f64>,
    rowing: &Rowing,
) -> SensorFault {
    let span = FaultSpan::of(recording, start, end);
    let (unit, show) = match channel.quantity() {
        Quantity::Force => ("N", 1.0),
        Quantity::Angle => ("°", 1.0_f64.to_degrees()),
        Quantity::Acceleration => ("m/s²", 1.0),
        Quantity::Length => ("m", 1.0),
        _ => ("m/s", 1.0),
    };
    let value = values[start];
    let zero = values[start..end].iter().all(|v| *v == 0.0);
    let column = recording.columns.get(&channel).map(|c| format!(" (column `{}`)", c.header)).unwrap_or_default();
    let what = if zero { "reads exactly 0".to_owned() } else { format!("holds {:.4} {unit}", value * show) };
    let strokes = match period {
        Some(p) => format!("{STUCK_STROKES} strokes ({min_s:.2} s at {:.1} str/min)", 60.0 / p),
        None => format!("{min_s:.1} s"),
    };
    let cause = if zero {
        "likely a sensor or cable that stopped reading (stuck at zero)".to_owned()
    } else {
        "likely a logger that repeats the sensor's last sample (frozen)".to_owned()
    };
    let bias = if channel == Channel::BOAT_ACCEL { "; a frozen accelerometer is not a bias and is not removed as one" } else { "" };
    SensorFault {
        kind: FaultKind::StuckChannel,
        subject: format!("channel `{channel}`{column}"),
        channels: vec![channel.to_string()],
        measured: format!(
            "{what} from {:.2} s to {:.2} s ({:.2} s, {} samples) while the crew rows (in {} of its {} windows of {:.2} s more \
             than half of the crew's {} other gate angles sweep {ROWING_ARC_DEG}° or more)",
            span.start_s,
            span.end_s,
            span.length_s,
            end - start,
            rowing.windows,
            rowing.of,
            rowing.window_s,
            rowing.angles
        ),
        limit: format!("longer than {strokes}, while a working sensor varies within every stroke (docs/model.md §2.10)"),
        cause: format!("{cause}{bias}"),
        span: Some(span),
    }
}

/// Excludes a stuck stretch (under `bad_data: DropStrokes`): its samples are
/// replaced — the accelerometer's by its mean elsewhere, so that the speed
/// integrated from it (§2.8) gains no ramp; any other channel's by the line
/// between its neighbours — and every stroke over it is dropped with the
/// fault as its reason.
pub(crate) fn exclude(recording: &mut Recording, fault: &SensorFault) {
    let Some(span) = fault.span else { return };
    let Some(channel) = fault.channels.first().and_then(|c| c.parse::<Channel>().ok()) else { return };
    let reason = format!("`{channel}` stuck");
    if let Ok(values) = recording.channel_mut(&channel) {
        let (start, end) = (span.start, span.end.min(values.len()));
        if channel == Channel::BOAT_ACCEL {
            let rest = values.len() - (end - start);
            let mean = (values[..start].iter().sum::<f64>() + values[end..].iter().sum::<f64>()) / rest.max(1) as f64;
            values[start..end].iter_mut().for_each(|v| *v = mean);
        } else {
            let (a, b) = (start.checked_sub(1).map(|i| values[i]), values.get(end).copied());
            let run = end - start;
            for (step, v) in values[start..end].iter_mut().enumerate() {
                *v = match (a, b) {
                    (Some(a), Some(b)) => a + (b - a) * (step + 1) as f64 / (run + 1) as f64,
                    (Some(a), None) => a,
                    (None, Some(b)) => b,
                    (None, None) => *v,
                };
            }
        }
    }
    recording.excluded.push(Exclusion { start: span.start, end: span.end, reason });
    recording.excluded.sort_by_key(|x| (x.start, x.end));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_are_maximal_and_at_least_the_minimum() {
        let mut v: Vec<f64> = (0..100).map(|k| (k as f64).sin() * 100.0).collect();
        v[20..60].iter_mut().for_each(|x| *x = 0.0);
        assert_eq!(flat_runs(&v, 2.0, 30), vec![(20, 60)]);
        assert!(flat_runs(&v, 2.0, 41).is_empty());
    }
}
