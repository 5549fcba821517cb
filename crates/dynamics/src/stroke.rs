//! From a session's recording to the crew's averaged stroke (docs/model.md §2).
//!
//! This is the one place where the dynamics reads the signal chain: filter,
//! cut at the reference rower's catches, average, and name the result by rower.

use std::sync::Arc;

use rowdyn_signal::{
    average_strokes, filter_durations, steady_segments, velocity_from_acceleration, AveragedStroke, Channel, ChannelKind, ChannelSpec,
    DropReason, DroppedStroke, FilterSettings, Recording, Seat, SteadySegment, SteadySettings, Stroke, StrokeSet, StrokeSettings,
};
use serde::{Deserialize, Serialize};

use crate::{Crew, DynamicsError, Rower};

/// Which channels the low-pass filter is applied to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum FilterScope {
    /// Every channel the model uses (gate forces, angles, foot forces, seat, boat acceleration).
    #[default]
    All,
    /// Only the gate angles (always filtered: docs/model.md §2.2).
    AnglesOnly,
}

/// Settings of the signal chain as the dynamics uses it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProcessSettings {
    /// The low-pass filter (default 4th order, 5 Hz).
    pub filter: FilterSettings,
    /// Which channels are filtered.
    pub filter_scope: FilterScope,
    /// Catch detection and stroke quality.
    pub strokes: StrokeSettings,
    /// Samples per averaged stroke `M` (default: the median stroke length).
    pub samples: Option<usize>,
    /// Seat of the reference rower (default: the stroke seat).
    pub reference_seat: Option<Seat>,
    /// Fewest kept strokes to analyse.
    pub min_strokes: usize,
}

impl Default for ProcessSettings {
    /// The thesis' signal chain (docs/model.md §2): filter and stroke defaults
    /// (see theirs), every used channel filtered, `M` = the median stroke
    /// length (no resampling loss at the typical stroke), the stroke seat as
    /// the reference rower (§2.3), and at least 2 kept strokes (an average
    /// of one is no average).
    fn default() -> Self {
        ProcessSettings {
            filter: FilterSettings::default(),
            filter_scope: FilterScope::All,
            strokes: StrokeSettings::default(),
            samples: None,
            reference_seat: None,
            min_strokes: 2,
        }
    }
}

/// One rower's averaged channels: per-oar gate forces and angle (port and
/// starboard averaged for a sculler), foot force and seat position where fitted.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowerStroke {
    /// Her seat.
    pub seat: Seat,
    /// Gate force along the hull of one oar (N).
    pub gate_fx: Vec<f64>,
    /// Gate force across the hull of one oar (N).
    pub gate_fy: Vec<f64>,
    /// Filtered gate angle (rad).
    pub angle_rad: Vec<f64>,
    /// Foot-stretcher force (N), if measured.
    pub foot_fx: Option<Vec<f64>>,
    /// Seat position along the slide (m), if measured.
    pub seat_pos: Option<Vec<f64>>,
}

/// The crew's averaged stroke, the strokes it came from and the filtered recording.
#[derive(Debug, Clone)]
pub struct CrewStroke {
    /// Everything averaged, by channel name (with standard deviations).
    pub averaged: AveragedStroke,
    /// The detected, kept and dropped strokes.
    pub strokes: StrokeSet,
    /// Per rower, bow first.
    pub rowers: Vec<RowerStroke>,
    /// Measured boat acceleration (m/s²).
    pub boat_accel: Vec<f64>,
    /// Measured boat velocity minus its mean trend, `v_meas` (docs/model.md §2.8) (m/s).
    pub boat_velocity: Vec<f64>,
    /// The filtered recording the strokes were cut from (shared: resampled
    /// strokes of a bootstrap reuse it).
    pub filtered: Arc<Recording>,
    /// Mean of the logger's `Speed` channel over the kept strokes (m/s), if recorded.
    pub measured_speed: Option<f64>,
    /// Seat of the reference rower.
    pub reference_seat: Seat,
}

impl CrewStroke {
    /// Samples per stroke `M`.
    pub fn samples(&self) -> usize {
        self.averaged.samples
    }

    /// Sample interval `T/M` (s).
    pub fn dt_s(&self) -> f64 {
        self.averaged.dt_s()
    }

    /// Period `T` (s).
    pub fn period_s(&self) -> f64 {
        self.averaged.period_s
    }

    /// Whether every rower has a foot-stretcher force.
    pub fn has_all_foot_forces(&self) -> bool {
        self.rowers.iter().all(|r| r.foot_fx.is_some())
    }

    /// Whether every rower has a seat position.
    pub fn has_all_seat_positions(&self) -> bool {
        self.rowers.iter().all(|r| r.seat_pos.is_some())
    }

    /// Filters, cuts and averages `recording` for `crew` (docs/model.md §2.2–2.8).
    ///
    /// # Errors
    /// A missing channel, too few strokes, or a filter that cannot be designed at the sample rate.
    pub fn from_recording(crew: &Crew, recording: &Recording, settings: &ProcessSettings) -> Result<CrewStroke, DynamicsError> {
        let filtered = filter_recording(crew, recording, settings)?;
        let reference = reference_rower(crew, settings)?;
        let strokes = detect_strokes(&filtered, reference, settings)?;
        require_strokes(&strokes, settings, &filtered, reference)?;
        require_live_gates(crew, &filtered)?;
        average(crew, Arc::new(with_velocity(filtered)?), strokes, settings.samples, reference.seat)
    }

    /// Splits the whole `recording` into steady-pace segments (docs/model.md §2.9)
    /// and averages each on its own: the recording is filtered once, catches
    /// are found once, and each segment's `v_meas` is integrated and detrended
    /// over that segment only (§2.8). Segments with too few kept strokes are
    /// returned with their error.
    ///
    /// # Errors
    /// A missing channel or a filter that cannot be designed (a segment's own failure is kept with it).
    pub fn segments(
        crew: &Crew,
        recording: &Recording,
        settings: &ProcessSettings,
        steady: &SteadySettings,
    ) -> Result<Segmentation, DynamicsError> {
        let filtered = filter_recording(crew, recording, settings)?;
        let reference = reference_rower(crew, settings)?;
        let strokes = detect_strokes(&filtered, reference, settings)?;
        let found = steady_segments(&strokes.catches, filtered.sample_rate_hz, steady);
        let mut segments = Vec::with_capacity(found.len());
        for segment in found {
            let (start, end) = (segment.start_sample, segment.end_sample);
            let slice = filtered.slice(start, end + 1);
            let inside = |c: usize| c >= start && c <= end;
            let shift = |s: &Stroke| Stroke { catch: s.catch - start, finish: s.finish - start, next_catch: s.next_catch - start, ..*s };
            // Every stroke of the segment, re-filtered against the segment's own
            // median; strokes dropped for another reason than their duration stay dropped.
            let mut members: Vec<Stroke> = strokes
                .kept
                .iter()
                .chain(strokes.dropped.iter().filter(|d| d.reason == DropReason::Duration).map(|d| &d.stroke))
                .filter(|s| inside(s.catch) && inside(s.next_catch))
                .map(shift)
                .collect();
            members.sort_by_key(|s| s.catch);
            let (kept, mut dropped) = filter_durations(members, strokes.sample_rate_hz, settings.strokes.max_duration_dev);
            dropped.extend(
                strokes
                    .dropped
                    .iter()
                    .filter(|d| d.reason != DropReason::Duration && inside(d.stroke.catch) && inside(d.stroke.next_catch))
                    .map(|d| DroppedStroke { stroke: shift(&d.stroke), ..d.clone() }),
            );
            dropped.sort_by_key(|d| d.stroke.catch);
            let local = StrokeSet {
                catches: strokes.catches.iter().filter(|c| inside(**c)).map(|c| c - start).collect(),
                kept,
                dropped,
                sample_rate_hz: strokes.sample_rate_hz,
            };
            let stroke = require_strokes(&local, settings, &slice, reference)
                .and_then(|()| average(crew, Arc::new(with_velocity(slice)?), local, settings.samples, reference.seat));
            segments.push((segment, stroke));
        }
        Ok(Segmentation { strokes, segments })
    }

    /// Re-averages the already-filtered recording over another set of kept
    /// strokes — e.g. a bootstrap resample, in which strokes may repeat —
    /// with `samples` points per stroke (`None`: the median length of `kept`).
    /// Filtering, catch detection and `v_meas` are not redone; `strokes.kept`
    /// of the result is `kept`, the detected catches and dropped strokes stay.
    ///
    /// # Errors
    /// When the strokes cannot be averaged (none kept, or reaching past the recording).
    pub fn with_strokes(&self, crew: &Crew, kept: &[Stroke], samples: Option<usize>) -> Result<CrewStroke, DynamicsError> {
        let strokes = StrokeSet { kept: kept.to_vec(), ..self.strokes.clone() };
        average(crew, Arc::clone(&self.filtered), strokes, samples, self.reference_seat)
    }

    /// One stroke of the already-filtered recording averaged on its own
    /// (`M` = its own length), for stroke-by-stroke evaluation: only its two
    /// catches are kept as detected, nothing as dropped.
    pub(crate) fn single(&self, crew: &Crew, stroke: Stroke) -> Result<CrewStroke, DynamicsError> {
        let strokes = StrokeSet {
            catches: vec![stroke.catch, stroke.next_catch],
            kept: vec![stroke],
            dropped: Vec::new(),
            sample_rate_hz: self.strokes.sample_rate_hz,
        };
        average(crew, Arc::clone(&self.filtered), strokes, None, self.reference_seat)
    }
}

/// A whole recording split into steady-pace segments.
#[derive(Debug)]
pub struct Segmentation {
    /// Every stroke of the whole recording.
    pub strokes: StrokeSet,
    /// Each steady segment with its averaged stroke (or why it could not be averaged).
    pub segments: Vec<(SteadySegment, Result<CrewStroke, DynamicsError>)>,
}

/// The angle catches are found on: the reference rower's port oar when
/// sculling, her only oar when sweeping (docs/model.md §2.3).
fn reference_angle(reference: &Rower) -> Channel {
    Channel::gate(ChannelKind::GateAngle, reference.seat, Some(reference.gate_sides()[0]))
}

fn detect_strokes(filtered: &Recording, reference: &Rower, settings: &ProcessSettings) -> Result<StrokeSet, DynamicsError> {
    let mut set =
        rowdyn_signal::segment_strokes(filtered.channel(&reference_angle(reference))?, filtered.sample_rate_hz, &settings.strokes);
    exclude_strokes(&mut set, filtered);
    Ok(set)
}

/// Moves every kept stroke that contains an excluded sample (an implausible
/// value, a hole in the time axis: [`Recording::excluded`]) to the dropped
/// ones, with the reason.
fn exclude_strokes(set: &mut StrokeSet, recording: &Recording) {
    if recording.excluded.is_empty() {
        return;
    }
    let median_s = set.median_samples().unwrap_or(0) as f64 / set.sample_rate_hz;
    let fs = set.sample_rate_hz;
    let (kept, excluded): (Vec<Stroke>, Vec<Stroke>) = std::mem::take(&mut set.kept).into_iter().partition(|s| {
        // A stroke spans samples catch..=next_catch (the next catch closes it).
        !recording.excluded.iter().any(|x| x.start <= s.next_catch && x.end > s.catch)
    });
    set.kept = kept;
    for stroke in excluded {
        let reason = recording
            .excluded
            .iter()
            .find(|x| x.start <= stroke.next_catch && x.end > stroke.catch)
            .map_or_else(String::new, |x| x.reason.clone());
        set.dropped.push(DroppedStroke { stroke, duration_s: stroke.duration_s(fs), median_s, reason: DropReason::Excluded(reason) });
    }
    set.dropped.sort_by_key(|d| d.stroke.catch);
}

/// Every gate channel must carry a signal: every method needs the gate
/// forces and angles.
fn require_live_gates(crew: &Crew, filtered: &Recording) -> Result<(), DynamicsError> {
    for rower in &crew.rowers {
        for kind in [ChannelKind::GateForceX, ChannelKind::GateForceY, ChannelKind::GateAngle] {
            for channel in rower.gate_channels(kind) {
                if let Some(reason) = filtered.dead_channels.get(&channel) {
                    return Err(rowdyn_signal::SignalError::DeadChannel {
                        path: filtered.source.clone(),
                        channel: channel.to_string(),
                        reason: reason.clone(),
                        needed: format!("every method needs the gate forces and angles of {}", rower.label()),
                    }
                    .into());
                }
            }
        }
    }
    Ok(())
}

fn require_strokes(strokes: &StrokeSet, settings: &ProcessSettings, filtered: &Recording, reference: &Rower) -> Result<(), DynamicsError> {
    if strokes.kept.len() >= settings.min_strokes {
        return Ok(());
    }
    if strokes.catches.len() < 2 {
        // Not a stroke in the whole recording: say what the angle did.
        let channel = reference_angle(reference);
        let angle = filtered.channel(&channel)?;
        let (lo, hi) = angle.iter().filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        let range_deg = if hi >= lo { (hi - lo).to_degrees() } else { 0.0 };
        return Err(rowdyn_signal::SignalError::NoStrokes {
            channel: channel.to_string(),
            range_deg,
            detail: format!(
                " over {:.1} s (a stroke needs a catch followed by a rise of at least {:.0}°, at {}–60 str/min)",
                filtered.len() as f64 / filtered.sample_rate_hz,
                settings.strokes.min_arc_rad.to_degrees(),
                settings.strokes.min_rate_spm
            ),
        }
        .into());
    }
    Err(rowdyn_signal::SignalError::TooFewStrokes {
        found: strokes.kept.len(),
        needed: settings.min_strokes,
        detail: format!(
            "{} catches detected on `{}` in {:.1} s, {} strokes dropped by the duration filter",
            strokes.catches.len(),
            reference_angle(reference),
            filtered.len() as f64 / filtered.sample_rate_hz,
            strokes.dropped.len()
        ),
    }
    .into())
}

/// Adds `boat_velocity`, `v_meas` of docs/model.md §2.8, integrated over the whole of `recording`.
fn with_velocity(mut recording: Recording) -> Result<Recording, DynamicsError> {
    let velocity = velocity_from_acceleration(recording.channel(&Channel::BOAT_ACCEL)?, recording.dt_s());
    recording.insert(Channel::BOAT_VELOCITY, velocity)?;
    Ok(recording)
}

/// Averages `strokes` of `filtered` into the crew's stroke.
fn average(
    crew: &Crew,
    filtered: Arc<Recording>,
    strokes: StrokeSet,
    samples: Option<usize>,
    reference_seat: Seat,
) -> Result<CrewStroke, DynamicsError> {
    let specs = channel_specs(crew, &filtered);
    let averaged = average_strokes(&filtered, &strokes, &specs, samples)?;
    let take = |channel: Channel| averaged.mean(&channel).map(<[f64]>::to_vec);
    let rowers = crew
        .rowers
        .iter()
        .map(|r| {
            let seat = r.seat;
            // Her gates averaged into one (docs/model.md §2.5): no side.
            let gate = |kind| take(Channel::gate(kind, seat, None));
            Ok(RowerStroke {
                seat,
                gate_fx: gate(ChannelKind::GateForceX)?,
                gate_fy: gate(ChannelKind::GateForceY)?,
                angle_rad: gate(ChannelKind::GateAngle)?,
                foot_fx: take(Channel::foot_force(seat)).ok(),
                seat_pos: take(Channel::seat_position(seat)).ok(),
            })
        })
        .collect::<Result<Vec<_>, rowdyn_signal::SignalError>>()?;
    Ok(CrewStroke {
        boat_accel: take(Channel::BOAT_ACCEL)?,
        boat_velocity: take(Channel::BOAT_VELOCITY)?,
        measured_speed: filtered.get(&Channel::BOAT_SPEED).map(|speed| {
            let (sum, n) = strokes
                .kept
                .iter()
                .flat_map(|s| &speed[s.catch.min(speed.len())..s.next_catch.min(speed.len())])
                .fold((0.0, 0usize), |(sum, n), v| (sum + v, n + 1));
            sum / n.max(1) as f64
        }),
        rowers,
        strokes,
        averaged,
        filtered,
        reference_seat,
    })
}

fn reference_rower<'a>(crew: &'a Crew, settings: &ProcessSettings) -> Result<&'a Rower, DynamicsError> {
    let found = match settings.reference_seat {
        Some(seat) => crew.rowers.iter().find(|r| r.seat == seat),
        None => crew.stroke_seat(),
    };
    found.ok_or_else(|| DynamicsError::InvalidValue {
        context: "process settings".to_owned(),
        field: "reference_seat".to_owned(),
        value: format!("{:?}", settings.reference_seat),
        limit: format!("must be a seat of the crew (1..={})", crew.rowers.len()),
    })
}

/// The channels the model uses, per rower, with their source channels.
fn channel_specs(crew: &Crew, recording: &Recording) -> Vec<ChannelSpec> {
    let mut specs = vec![ChannelSpec::single(Channel::BOAT_ACCEL), ChannelSpec::single(Channel::BOAT_VELOCITY)];
    for rower in &crew.rowers {
        for kind in [ChannelKind::GateForceX, ChannelKind::GateForceY, ChannelKind::GateAngle] {
            specs.push(ChannelSpec::over_sides(Channel::gate(kind, rower.seat, None), rower.gate_sides()));
        }
        for channel in [Channel::foot_force(rower.seat), Channel::seat_position(rower.seat)] {
            // A dead sensor is no sensor: the methods that need it are skipped (with the reason).
            if recording.has(&channel) && !recording.dead_channels.contains_key(&channel) {
                specs.push(ChannelSpec::single(channel));
            }
        }
    }
    specs
}

/// Low-pass filters the channels the model uses (docs/model.md §2.2).
fn filter_recording(crew: &Crew, recording: &Recording, settings: &ProcessSettings) -> Result<Recording, DynamicsError> {
    let filter = rowdyn_signal::Butterworth::design(
        settings.filter.order,
        settings.filter.cutoff_hz,
        recording.sample_rate_hz,
        rowdyn_signal::FilterKind::LowPass,
    )?;
    let all = settings.filter_scope == FilterScope::All;
    // (channel, filtered?) for every channel the model reads; the rest of the
    // recording (roll, pitch, …) stays in the session, not copied here.
    let mut names: Vec<(Channel, bool)> = Vec::new();
    for rower in &crew.rowers {
        names.extend(rower.gate_channels(ChannelKind::GateAngle).map(|c| (c, true)));
        names.extend(rower.gate_channels(ChannelKind::GateForceX).map(|c| (c, all)));
        names.extend(rower.gate_channels(ChannelKind::GateForceY).map(|c| (c, all)));
        names.push((Channel::foot_force(rower.seat), all));
        names.push((Channel::seat_position(rower.seat), all));
    }
    names.push((Channel::BOAT_ACCEL, all));
    names.push((Channel::BOAT_SPEED, false));
    // The distance as logged (fixes held between updates): its slope over
    // the kept strokes is a mean speed (speed_choice.rs).
    names.push((Channel::BOAT_DISTANCE, false));
    // Pitch (degrees) gives the accelerometer bias a cross-check (bias.rs).
    names.push((Channel::BOAT_PITCH, false));
    let present: Vec<(Channel, bool, &[f64])> =
        names.into_iter().filter_map(|(name, filtered)| recording.get(&name).map(|values| (name, filtered, values))).collect();
    // All channels through one call: two at a time (bit-identical to one by one).
    let to_filter: Vec<&[f64]> = present.iter().filter(|(_, filtered, _)| *filtered).map(|(_, _, values)| *values).collect();
    let mut smoothed = filter.filtfilt_many(&to_filter)?.into_iter();
    let mut out = recording.without_channels();
    for (name, filtered, values) in present {
        // `filtfilt_many` returns one output per filtered channel, in order.
        let values = if filtered { smoothed.next() } else { None }.unwrap_or_else(|| values.to_vec());
        out.insert(name, values)?;
    }
    Ok(out)
}
