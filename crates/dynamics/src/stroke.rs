//! From a session's recording to the crew's averaged stroke (MODEL.md §2).
//!
//! This is the one place where the dynamics reads the signal chain: filter,
//! cut at the reference rower's catches, average, and name the result by rower.

use rowdyn_signal::{
    average_strokes, velocity_from_acceleration, AveragedStroke, ChannelSpec, FilterSettings, Recording, StrokeSet, StrokeSettings,
};
use serde::{Deserialize, Serialize};

use crate::{Crew, DynamicsError, Rower};

/// Which channels the low-pass filter is applied to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum FilterScope {
    /// Every channel the model uses (gate forces, angles, foot forces, seat, boat acceleration).
    #[default]
    All,
    /// Only the gate angles (always filtered: MODEL.md §2.2).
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
    pub reference_seat: Option<usize>,
    /// Fewest kept strokes to analyse.
    pub min_strokes: usize,
}

impl Default for ProcessSettings {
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
    /// Seat number.
    pub seat: usize,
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
    /// Measured boat velocity minus its mean trend, `v_meas` (MODEL.md §2.8) (m/s).
    pub boat_velocity: Vec<f64>,
    /// The filtered recording the strokes were cut from.
    pub filtered: Recording,
    /// Seat of the reference rower.
    pub reference_seat: usize,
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

    /// Filters, cuts and averages `recording` for `crew` (MODEL.md §2.2–2.8).
    pub fn from_recording(crew: &Crew, recording: &Recording, settings: &ProcessSettings) -> Result<CrewStroke, DynamicsError> {
        let filtered = filter_recording(crew, recording, settings)?;
        let reference = reference_rower(crew, settings)?;
        let reference_angle = format!("{}_angle", reference.gate_prefixes()[0]);
        let strokes = rowdyn_signal::segment_strokes(filtered.channel(&reference_angle)?, filtered.sample_rate_hz, &settings.strokes);
        if strokes.kept.len() < settings.min_strokes {
            return Err(rowdyn_signal::SignalError::TooFewStrokes {
                found: strokes.kept.len(),
                needed: settings.min_strokes,
                detail: format!(
                    "{} catches detected on `{reference_angle}` in {:.1} s, {} strokes dropped by the duration filter",
                    strokes.catches.len(),
                    filtered.len() as f64 / filtered.sample_rate_hz,
                    strokes.dropped.len()
                ),
            }
            .into());
        }
        let mut with_velocity = filtered;
        let velocity = velocity_from_acceleration(with_velocity.channel("boat_accel")?, with_velocity.dt_s());
        with_velocity.insert("boat_velocity", velocity)?;
        let specs = channel_specs(crew, &with_velocity);
        let averaged = average_strokes(&with_velocity, &strokes, &specs, settings.samples)?;
        let take = |name: &str| averaged.mean(name).map(<[f64]>::to_vec);
        let rowers = crew
            .rowers
            .iter()
            .map(|r| {
                let seat = r.seat;
                Ok(RowerStroke {
                    seat,
                    gate_fx: take(&format!("r{seat}_gate_fx"))?,
                    gate_fy: take(&format!("r{seat}_gate_fy"))?,
                    angle_rad: take(&format!("r{seat}_angle"))?,
                    foot_fx: take(&format!("r{seat}_foot_fx")).ok(),
                    seat_pos: take(&format!("r{seat}_seat_pos")).ok(),
                })
            })
            .collect::<Result<Vec<_>, rowdyn_signal::SignalError>>()?;
        Ok(CrewStroke {
            boat_accel: take("boat_accel")?,
            boat_velocity: take("boat_velocity")?,
            rowers,
            strokes,
            averaged,
            filtered: with_velocity,
            reference_seat: reference.seat,
        })
    }

    /// Re-averages the already-filtered recording over another set of kept
    /// strokes — e.g. a bootstrap resample, in which strokes may repeat —
    /// with `samples` points per stroke (`None`: the median length of `kept`).
    /// Filtering, catch detection and `v_meas` are not redone; `strokes.kept`
    /// of the result is `kept`, the detected catches and dropped strokes stay.
    pub fn with_strokes(&self, crew: &Crew, kept: &[rowdyn_signal::Stroke], samples: Option<usize>) -> Result<CrewStroke, DynamicsError> {
        let strokes = StrokeSet { kept: kept.to_vec(), ..self.strokes.clone() };
        let specs = channel_specs(crew, &self.filtered);
        let averaged = average_strokes(&self.filtered, &strokes, &specs, samples)?;
        let take = |name: &str| averaged.mean(name).map(<[f64]>::to_vec);
        let rowers = crew
            .rowers
            .iter()
            .map(|r| {
                let seat = r.seat;
                Ok(RowerStroke {
                    seat,
                    gate_fx: take(&format!("r{seat}_gate_fx"))?,
                    gate_fy: take(&format!("r{seat}_gate_fy"))?,
                    angle_rad: take(&format!("r{seat}_angle"))?,
                    foot_fx: take(&format!("r{seat}_foot_fx")).ok(),
                    seat_pos: take(&format!("r{seat}_seat_pos")).ok(),
                })
            })
            .collect::<Result<Vec<_>, rowdyn_signal::SignalError>>()?;
        Ok(CrewStroke {
            boat_accel: take("boat_accel")?,
            boat_velocity: take("boat_velocity")?,
            rowers,
            strokes,
            averaged,
            filtered: self.filtered.clone(),
            reference_seat: self.reference_seat,
        })
    }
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
    let mut specs = vec![ChannelSpec::single("boat_accel"), ChannelSpec::single("boat_velocity")];
    for rower in &crew.rowers {
        let prefixes = rower.gate_prefixes();
        for quantity in ["gate_fx", "gate_fy", "angle"] {
            specs.push(ChannelSpec {
                name: format!("r{}_{quantity}", rower.seat),
                sources: prefixes.iter().map(|p| format!("{p}_{quantity}")).collect(),
            });
        }
        for quantity in ["foot_fx", "seat_pos"] {
            let name = format!("r{}_{quantity}", rower.seat);
            if recording.has(&name) {
                specs.push(ChannelSpec::single(&name));
            }
        }
    }
    specs
}

/// Low-pass filters the channels the model uses (MODEL.md §2.2).
fn filter_recording(crew: &Crew, recording: &Recording, settings: &ProcessSettings) -> Result<Recording, DynamicsError> {
    let filter = rowdyn_signal::Butterworth::design(
        settings.filter.order,
        settings.filter.cutoff_hz,
        recording.sample_rate_hz,
        rowdyn_signal::FilterKind::LowPass,
    )?;
    let mut out = recording.clone();
    let mut names: Vec<String> = Vec::new();
    for rower in &crew.rowers {
        for prefix in rower.gate_prefixes() {
            names.push(format!("{prefix}_angle"));
            if settings.filter_scope == FilterScope::All {
                names.push(format!("{prefix}_gate_fx"));
                names.push(format!("{prefix}_gate_fy"));
            }
        }
        if settings.filter_scope == FilterScope::All {
            names.push(format!("r{}_foot_fx", rower.seat));
            names.push(format!("r{}_seat_pos", rower.seat));
        }
    }
    if settings.filter_scope == FilterScope::All {
        names.push("boat_accel".to_owned());
    }
    for name in names {
        if !out.has(&name) {
            continue;
        }
        let smoothed = filter.filtfilt(out.channel(&name)?)?;
        *out.channel_mut(&name)? = smoothed;
    }
    Ok(out)
}
