//! The coach's per-seat table (docs/model.md §3.1, rowdyn's addition): the
//! numbers PowerLine, NK EmPower and BioRow users read per seat — catch and
//! finish angle, total arc, catch and release slip, effective arc, drive
//! time, rhythm, peak gate force and the angle at it, mean drive force,
//! work and mean power — for every kept stroke and averaged over them.
//!
//! Every gate is measured on its own stroke and its own force by
//! [`rowdyn_signal::drive_metrics`]: the force is the logger's gate force
//! perpendicular to the oar, `F_pin` (3.5), the work that of the handle
//! power (5.1) over the drive, its handle force from the gate force by the
//! oar mechanics (3.9). A sculler's two gates are combined stroke by stroke
//! as PowerLine and BioRow show a sculler: angles, slips, arcs, times and
//! forces are the mean of her gates (one gate's force), work and power
//! their sum (the rower's).

use rayon::prelude::*;
use rowdyn_signal::{drive_metrics, Channel, ChannelKind, DriveMetrics, Recording, Seat, Side};
use serde::ser::SerializeMap;
use serde::{Deserialize, Serialize};

use crate::handle_power::{handle_power_at_w, Gate};
use crate::{BoatClass, Crew, CrewGates, CrewStroke, DynamicsError, GateFrameCheck, GateTrace, OarGeometry, Rower, SideCheck, Spread};

/// Default slip threshold of a sculling boat at the gate (N), as NK and BioRow use.
pub const SCULLING_SLIP_THRESHOLD_N: f64 = 100.0;

/// Default slip threshold of a sweep boat at the gate (N), as NK and BioRow use.
pub const SWEEP_SLIP_THRESHOLD_N: f64 = 200.0;

/// How the coach's table is measured.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct CoachSettings {
    /// The gate force that starts and ends the effective drive (N); `None`:
    /// the class default, [`SCULLING_SLIP_THRESHOLD_N`] or [`SWEEP_SLIP_THRESHOLD_N`].
    pub slip_threshold_n: Option<f64>,
}

/// The slip threshold in use and where it came from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SlipThreshold {
    /// Gate force ⊥ the oar (N).
    pub force_n: f64,
    /// Where it came from: `sculling default`, `sweep default` or `set`.
    pub source: &'static str,
}

impl CoachSettings {
    /// The threshold for a boat of `class`.
    ///
    /// # Errors
    ///
    /// A set threshold that is not a finite force above 0.
    pub fn slip_threshold(&self, class: &BoatClass) -> Result<SlipThreshold, DynamicsError> {
        match self.slip_threshold_n {
            Some(force_n) if force_n.is_finite() && force_n > 0.0 => Ok(SlipThreshold { force_n, source: "set" }),
            Some(force_n) => Err(DynamicsError::InvalidValue {
                context: "the coach's table".to_owned(),
                field: "slip_threshold_n".to_owned(),
                value: format!("{force_n}"),
                limit: "must be a force above 0 N".to_owned(),
            }),
            None if class.sculling => Ok(SlipThreshold { force_n: SCULLING_SLIP_THRESHOLD_N, source: "sculling default" }),
            None => Ok(SlipThreshold { force_n: SWEEP_SLIP_THRESHOLD_N, source: "sweep default" }),
        }
    }
}

/// How a value of the table is shown: its SI unit in JSON and CSV, and
/// what a coach reads in text and HTML.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CoachUnit {
    /// rad in JSON, degrees in text.
    Angle,
    /// s.
    Time,
    /// %.
    Percent,
    /// N.
    Force,
    /// J.
    Work,
    /// W.
    Power,
}

impl CoachUnit {
    /// The value as shown to a coach (angles in degrees, the rest as is).
    pub fn shown(self, si: f64) -> f64 {
        match self {
            CoachUnit::Angle => si.to_degrees(),
            _ => si,
        }
    }

    /// The unit shown to a coach.
    pub fn shown_unit(self) -> &'static str {
        match self {
            CoachUnit::Angle => "°",
            CoachUnit::Time => "s",
            CoachUnit::Percent => "%",
            CoachUnit::Force => "N",
            CoachUnit::Work => "J",
            CoachUnit::Power => "W",
        }
    }

    /// Decimals shown to a coach.
    pub fn shown_decimals(self) -> usize {
        match self {
            CoachUnit::Angle | CoachUnit::Percent => 1,
            CoachUnit::Time => 3,
            CoachUnit::Force | CoachUnit::Work | CoachUnit::Power => 0,
        }
    }
}

/// One metric of the table: its JSON key (a field of [`DriveMetrics`]),
/// label and unit, and how it is read from one gate's (or seat's) stroke.
#[derive(Debug, Clone, Copy)]
pub struct CoachMetric {
    /// JSON key and CSV column stem (SI unit in the name).
    pub key: &'static str,
    /// What a coach calls it.
    pub label: &'static str,
    /// Its unit.
    pub unit: CoachUnit,
    /// Its value in one stroke.
    pub value: fn(&DriveMetrics) -> Option<f64>,
}

/// Every metric of the table, in the order the table shows them.
pub const COACH_METRICS: [CoachMetric; 14] = [
    CoachMetric { key: "catch_angle_rad", label: "catch angle", unit: CoachUnit::Angle, value: |m| Some(m.catch_angle_rad) },
    CoachMetric { key: "finish_angle_rad", label: "finish angle", unit: CoachUnit::Angle, value: |m| Some(m.finish_angle_rad) },
    CoachMetric { key: "total_arc_rad", label: "total arc", unit: CoachUnit::Angle, value: |m| Some(m.total_arc_rad) },
    CoachMetric { key: "catch_slip_rad", label: "catch slip", unit: CoachUnit::Angle, value: |m| m.catch_slip_rad },
    CoachMetric { key: "release_slip_rad", label: "release slip", unit: CoachUnit::Angle, value: |m| m.release_slip_rad },
    CoachMetric { key: "effective_arc_rad", label: "effective arc", unit: CoachUnit::Angle, value: |m| m.effective_arc_rad },
    CoachMetric { key: "drive_time_s", label: "drive time", unit: CoachUnit::Time, value: |m| Some(m.drive_time_s) },
    CoachMetric { key: "stroke_period_s", label: "stroke period", unit: CoachUnit::Time, value: |m| Some(m.stroke_period_s) },
    CoachMetric { key: "rhythm_pct", label: "rhythm", unit: CoachUnit::Percent, value: |m| Some(m.rhythm_pct) },
    CoachMetric { key: "peak_force_n", label: "peak force", unit: CoachUnit::Force, value: |m| Some(m.peak_force_n) },
    CoachMetric {
        key: "angle_at_peak_force_rad",
        label: "angle at peak",
        unit: CoachUnit::Angle,
        value: |m| Some(m.angle_at_peak_force_rad),
    },
    CoachMetric { key: "mean_drive_force_n", label: "mean drive force", unit: CoachUnit::Force, value: |m| Some(m.mean_drive_force_n) },
    CoachMetric { key: "work_j", label: "work", unit: CoachUnit::Work, value: |m| Some(m.work_j) },
    CoachMetric { key: "mean_power_w", label: "mean power", unit: CoachUnit::Power, value: |m| Some(m.mean_power_w) },
];

/// One seat over the kept strokes: every metric's mean and spread.
#[derive(Debug, Clone, PartialEq)]
pub struct SeatCoachSummary {
    /// Seat.
    pub seat: Seat,
    /// A sweep rower's side; `None` for a sculler.
    pub side: Option<Side>,
    /// Her gates (2 for a sculler).
    pub gates: usize,
    /// Whether her side was checked against her data.
    pub side_check: SideCheck,
    /// Kept strokes in which every one of her gates was measured.
    pub strokes: usize,
    /// Per metric of [`COACH_METRICS`], in its order: mean, SD, SE and the
    /// strokes it is taken over; `None` where no stroke has it.
    pub metrics: Vec<Option<Spread>>,
}

impl SeatCoachSummary {
    /// The spread of the metric with JSON key `key`.
    pub fn metric(&self, key: &str) -> Option<Spread> {
        COACH_METRICS.iter().position(|m| m.key == key).and_then(|i| self.metrics.get(i).copied().flatten())
    }
}

impl Serialize for SeatCoachSummary {
    /// `seat`, `side`, `gates`, `side_check`, `strokes`, then every metric by its key.
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(5 + COACH_METRICS.len()))?;
        map.serialize_entry("seat", &self.seat)?;
        map.serialize_entry("side", &self.side)?;
        map.serialize_entry("gates", &self.gates)?;
        map.serialize_entry("side_check", &self.side_check)?;
        map.serialize_entry("strokes", &self.strokes)?;
        for (metric, value) in COACH_METRICS.iter().zip(&self.metrics) {
            map.serialize_entry(metric.key, value)?;
        }
        map.end()
    }
}

/// One of a sculler's gates in one stroke.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GateCoachStroke {
    /// `port` or `stbd`.
    pub side: Side,
    /// Its metrics; `None` where it could not be measured.
    pub metrics: Option<DriveMetrics>,
}

/// One seat in one kept stroke.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeatCoachStroke {
    /// Seat.
    pub seat: Seat,
    /// Her metrics (a sculler's gates combined); `None` where a gate of hers could not be measured.
    pub metrics: Option<DriveMetrics>,
    /// A sculler's two gates on their own (empty for a sweep rower).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub gates: Vec<GateCoachStroke>,
}

/// One kept stroke, every seat measured in it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoachStroke {
    /// Its number among the kept strokes (1 = first, as `rowdyn strokes`).
    pub stroke: usize,
    /// The reference rower's catch on the recording's time axis (s).
    pub catch_time_s: f64,
    /// Per seat, bow first.
    pub seats: Vec<SeatCoachStroke>,
}

/// The coach's per-seat table (`analyze --json` and `strokes --json` key `coach`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoachTable {
    /// The slip threshold (N, gate force ⊥ the oar).
    pub slip_threshold_n: f64,
    /// Where it came from: `sculling default`, `sweep default` or `set`.
    pub slip_threshold_source: &'static str,
    /// Which force the forces are.
    pub force: &'static str,
    /// How a sculler's two gates are combined.
    pub sculler_gates: &'static str,
    /// Kept strokes.
    pub kept_strokes: usize,
    /// Per seat over the kept strokes, bow first.
    pub seats: Vec<SeatCoachSummary>,
    /// Every kept stroke.
    pub strokes: Vec<CoachStroke>,
}

/// What [`CoachTable::force`] says.
pub const COACH_FORCE: &str = "gate force perpendicular to the oar, F_pin (docs/model.md (3.5)), one gate";

/// What [`CoachTable::sculler_gates`] says.
pub const COACH_SCULLER_GATES: &str = "angles, slips, arcs, times and forces: the mean of her two gates; work and power: their sum";

impl CoachTable {
    /// The summary of `seat`.
    pub fn seat(&self, seat: Seat) -> Option<&SeatCoachSummary> {
        self.seats.iter().find(|s| s.seat == seat)
    }
}

/// One gate's side and its metrics in every kept stroke.
type GateStrokes = (Side, Vec<Option<DriveMetrics>>);

/// One rower's gates measured in every kept stroke: per gate, per stroke.
fn rower_gates(crew: &Crew, rower: &Rower, gates: &CrewGates, threshold_n: f64) -> Result<Vec<GateStrokes>, DynamicsError> {
    let recording = gates.recording;
    let boat_accel = recording.channel(&Channel::BOAT_ACCEL)?;
    let geometry = OarGeometry::of(crew, rower);
    rower
        .gate_sides()
        .iter()
        .map(|&side| {
            let channel = |kind| Channel::gate(kind, rower.seat, Some(side));
            let fx = recording.channel(&channel(ChannelKind::GateForceX))?;
            let fy = recording.channel(&channel(ChannelKind::GateForceY))?;
            let angle = recording.channel(&channel(ChannelKind::GateAngle))?;
            // The gate's three channels are there, so `gates` measured it
            // (the same recording); its own computation stands in otherwise.
            let own;
            let trace = match gates.gate(rower.seat, side) {
                Some(trace) => trace,
                None => {
                    own = GateTrace::of(recording, gates.strokes, rower.seat, side);
                    own.as_ref().ok_or_else(|| DynamicsError::InvalidValue {
                        context: format!("coach's table of {}", rower.label()),
                        field: format!("{side:?} gate"),
                        value: "missing".to_owned(),
                        limit: "needs the gate's angle and both force channels".to_owned(),
                    })?
                }
            };
            // The logger's gate force ⊥ the oar, F_pin (3.5): docs/model.md §3.1.
            let gate = Gate { angle, sin: &trace.sin, cos: &trace.cos, fx, fy };
            let power = handle_power_at_w(&geometry, gate, boat_accel, recording.dt_s());
            Ok((side, drive_metrics(angle, &trace.pin_force_n, &power, &recording.time_s, &trace.strokes, threshold_n)))
        })
        .collect()
}

/// A sculler's gates combined in one stroke (docs/model.md §3.1): the
/// mean of every value but work and power, which are summed; `None` when
/// a gate has none. One gate is itself.
pub fn combine_gates(gates: &[Option<DriveMetrics>]) -> Option<DriveMetrics> {
    let gates: Vec<DriveMetrics> = gates.iter().copied().collect::<Option<_>>()?;
    let first = *gates.first()?;
    if gates.len() == 1 {
        return Some(first);
    }
    let n = gates.len() as f64;
    let mean = |f: fn(&DriveMetrics) -> f64| gates.iter().map(f).sum::<f64>() / n;
    let sum = |f: fn(&DriveMetrics) -> f64| gates.iter().map(f).sum::<f64>();
    let mean_of = |f: fn(&DriveMetrics) -> Option<f64>| gates.iter().map(f).sum::<Option<f64>>().map(|s| s / n);
    Some(DriveMetrics {
        catch_angle_rad: mean(|m| m.catch_angle_rad),
        finish_angle_rad: mean(|m| m.finish_angle_rad),
        total_arc_rad: mean(|m| m.total_arc_rad),
        catch_slip_rad: mean_of(|m| m.catch_slip_rad),
        release_slip_rad: mean_of(|m| m.release_slip_rad),
        effective_arc_rad: mean_of(|m| m.effective_arc_rad),
        drive_time_s: mean(|m| m.drive_time_s),
        stroke_period_s: mean(|m| m.stroke_period_s),
        rhythm_pct: mean(|m| m.rhythm_pct),
        peak_force_n: mean(|m| m.peak_force_n),
        angle_at_peak_force_rad: mean(|m| m.angle_at_peak_force_rad),
        mean_drive_force_n: mean(|m| m.mean_drive_force_n),
        work_j: sum(|m| m.work_j),
        mean_power_w: sum(|m| m.mean_power_w),
    })
}

/// The coach's table of every kept stroke of `stroke` for `crew`, measured
/// on the filtered recording the strokes were cut from (docs/model.md §3.1).
///
/// # Errors
///
/// An invalid slip threshold, or a gate or boat-acceleration channel
/// missing from the recording.
pub fn coach_table(crew: &Crew, stroke: &CrewStroke, settings: &CoachSettings) -> Result<CoachTable, DynamicsError> {
    // A threshold that is not a force is refused before any gate is measured.
    settings.slip_threshold(&crew.boat.class)?;
    coach_table_of(crew, &CrewGates::of(stroke, crew), settings)
}

/// [`coach_table`] of the gates of a crew measured once for every section
/// (`gates` of [`CrewGates::of`] on the crew's stroke).
///
/// # Errors
///
/// As [`coach_table`].
pub fn coach_table_of(crew: &Crew, gates: &CrewGates, settings: &CoachSettings) -> Result<CoachTable, DynamicsError> {
    let threshold = settings.slip_threshold(&crew.boat.class)?;
    let recording: &Recording = gates.recording;
    let kept = gates.strokes;
    let dt = recording.dt_s();
    let time = &recording.time_s;
    // The rowers, and the side check beside them, measured side by side;
    // the first rower's error in seat order, as one after the other.
    let (per_rower, sides) = rayon::join(
        || crew.rowers.par_iter().map(|rower| rower_gates(crew, rower, gates, threshold.force_n)).collect::<Vec<_>>(),
        // A sweep rower's side is checked where one lateral axis for the boat
        // lets the gate forces tell (docs/model.md §9, the gate force's frame).
        || GateFrameCheck::of(crew, recording).sides,
    );
    let per_rower = per_rower.into_iter().collect::<Result<Vec<_>, _>>()?;
    let strokes: Vec<CoachStroke> = kept
        .iter()
        .enumerate()
        .map(|(k, s)| CoachStroke {
            stroke: k + 1,
            catch_time_s: time.get(s.catch).copied().unwrap_or(s.catch as f64 * dt) + s.catch_offset * dt,
            seats: crew
                .rowers
                .iter()
                .zip(&per_rower)
                .map(|(rower, gates)| {
                    let own: Vec<Option<DriveMetrics>> = gates.iter().map(|(_, g)| g.get(k).copied().flatten()).collect();
                    SeatCoachStroke {
                        seat: rower.seat,
                        metrics: combine_gates(&own),
                        gates: if gates.len() > 1 {
                            gates.iter().zip(&own).map(|((side, _), m)| GateCoachStroke { side: *side, metrics: *m }).collect()
                        } else {
                            Vec::new()
                        },
                    }
                })
                .collect(),
        })
        .collect();
    let seats = crew
        .rowers
        .iter()
        .enumerate()
        .map(|(i, rower)| {
            let measured: Vec<DriveMetrics> = strokes.iter().filter_map(|s| s.seats.get(i).and_then(|seat| seat.metrics)).collect();
            SeatCoachSummary {
                seat: rower.seat,
                side: rower.side,
                gates: rower.gate_sides().len(),
                side_check: sides.get(i).copied().unwrap_or(SideCheck::Unchecked),
                strokes: measured.len(),
                metrics: COACH_METRICS
                    .iter()
                    .map(|metric| Spread::of(&measured.iter().filter_map(|m| (metric.value)(m)).collect::<Vec<_>>()))
                    .collect(),
            }
        })
        .collect();
    Ok(CoachTable {
        slip_threshold_n: threshold.force_n,
        slip_threshold_source: threshold.source,
        force: COACH_FORCE,
        sculler_gates: COACH_SCULLER_GATES,
        kept_strokes: kept.len(),
        seats,
        strokes,
    })
}
