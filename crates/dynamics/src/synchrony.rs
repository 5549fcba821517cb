//! Crew synchrony, stroke by stroke: when each rower catches, finishes and
//! pulls hardest, relative to the stroke seat (docs/model.md §2.3).
//!
//! The strokes are cut at the reference rower's catches (§2.3), but every
//! oar gets its *own* catch and finish — its own angle's minimum and
//! maximum near the reference's, refined between samples
//! ([`rowdyn_signal::gate_strokes`]) — and its own force timing over its own
//! drive ([`rowdyn_signal::drive_forces`]) on the gate force perpendicular to
//! the oar, `F_pin = F_gate,X·cos θ + F_gate,Y·sin θ` (docs/model.md (3.5)). A
//! sculler's two oars are averaged stroke by stroke. Each rower's times are
//! then taken relative to the stroke seat's in the same stroke (positive =
//! later than the stroke seat) and summarised as mean ± SD over the strokes,
//! with the standard error of the mean `SD/√n`, the band that narrows as
//! strokes are added.

use rayon::prelude::*;
use rowdyn_signal::{drive_forces, DriveForce, GateStroke, Recording, Seat, Stroke};
use serde::Serialize;

use crate::{Crew, CrewGates, CrewStroke, Rower};

/// Mean, standard deviation and standard error of a quantity over strokes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// Standard deviation over the strokes (sample, `n − 1`; 0 for one stroke).
    pub sd: f64,
    /// Standard error of the mean, `sd/√n`.
    pub sem: f64,
    /// Strokes it is taken over.
    pub n: usize,
}

impl Spread {
    /// The spread of `values`; `None` when there is none or one is not finite.
    pub fn of(values: &[f64]) -> Option<Spread> {
        let n = values.len();
        if n == 0 || values.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        let sd = if n > 1 { (values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1) as f64).sqrt() } else { 0.0 };
        Some(Spread { mean, sd, sem: sd / (n as f64).sqrt(), n })
    }

    fn scaled(self, factor: f64) -> Spread {
        Spread { mean: self.mean * factor, sd: self.sd * factor.abs(), sem: self.sem * factor.abs(), n: self.n }
    }
}

/// One rower's own timing in one stroke (her oars averaged), on the
/// recording's time axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RowerTiming {
    /// Her catch (s).
    pub catch_time_s: f64,
    /// Her finish (s).
    pub finish_time_s: f64,
    /// Her next catch (s).
    pub next_catch_time_s: f64,
    /// Gate angle at her catch (rad).
    pub catch_angle_rad: f64,
    /// Gate angle at her finish (rad).
    pub finish_angle_rad: f64,
    /// Time of her peak force (s).
    pub peak_force_time_s: f64,
    /// Her peak gate force ⊥ the oar, one oar (N).
    pub peak_force_n: f64,
    /// When her force first reaches 70 % of its peak (s).
    pub rise_time_s: f64,
    /// Gate angle at her peak force (rad).
    pub angle_at_peak_rad: f64,
}

impl RowerTiming {
    /// The mean of her oars' timings (`None` when any oar has none).
    fn of_oars(oars: &[(Option<GateStroke>, Option<DriveForce>)]) -> Option<RowerTiming> {
        let n = oars.len() as f64;
        if oars.is_empty() {
            return None;
        }
        let mut t = RowerTiming {
            catch_time_s: 0.0,
            finish_time_s: 0.0,
            next_catch_time_s: 0.0,
            catch_angle_rad: 0.0,
            finish_angle_rad: 0.0,
            peak_force_time_s: 0.0,
            peak_force_n: 0.0,
            rise_time_s: 0.0,
            angle_at_peak_rad: 0.0,
        };
        for (gate, force) in oars {
            let (g, f) = (gate.as_ref()?, force.as_ref()?);
            t.catch_time_s += g.catch_time_s / n;
            t.finish_time_s += g.finish_time_s / n;
            t.next_catch_time_s += g.next_catch_time_s / n;
            t.catch_angle_rad += g.catch_angle_rad / n;
            t.finish_angle_rad += g.finish_angle_rad / n;
            t.peak_force_time_s += f.peak_time_s / n;
            t.peak_force_n += f.peak_force_n / n;
            t.rise_time_s += f.rise_time_s / n;
            t.angle_at_peak_rad += f.angle_at_peak_rad / n;
        }
        Some(t)
    }

    /// Catch to 70 % of the peak force (s).
    pub fn rise_from_catch_s(&self) -> f64 {
        self.rise_time_s - self.catch_time_s
    }
}

/// One seat's synchrony with the stroke seat (`analyze --json` key
/// `synchrony`, one entry per seat). Times in ms, positive = later than the
/// stroke seat; `null` when no stroke could be timed (see `skipped`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeatSynchrony {
    /// The seat.
    pub seat: Seat,
    /// The seat the times are relative to (the stroke seat).
    pub relative_to_seat: Seat,
    /// Her catch − the stroke seat's catch (ms).
    pub catch_ms: Option<Spread>,
    /// Her finish − the stroke seat's finish (ms).
    pub finish_ms: Option<Spread>,
    /// Her peak force's time − the stroke seat's (ms).
    pub peak_force_ms: Option<Spread>,
    /// When she reaches 70 % of her peak force − when the stroke seat does (ms).
    pub force_70_ms: Option<Spread>,
    /// Her own catch → 70 % of her peak force (ms, not relative).
    pub rise_to_70_ms: Option<Spread>,
    /// Her gate angle at peak force (rad, not relative).
    pub angle_at_peak_rad: Option<Spread>,
    /// Her peak gate force ⊥ the oar, one oar (N, not relative).
    pub peak_force_n: Option<Spread>,
    /// Strokes timed (both she and the stroke seat).
    pub strokes: usize,
    /// Kept strokes that could not be timed, and why (counted, never dropped silently).
    pub skipped: usize,
    /// Why strokes were skipped, when any were.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skipped_reason: Option<String>,
}

/// The crew's synchrony over the kept strokes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Synchrony {
    /// The stroke seat (times are relative to hers).
    pub stroke_seat: Seat,
    /// One entry per seat, bow first (the stroke seat's own is 0 ± 0).
    pub seats: Vec<SeatSynchrony>,
    /// Per kept stroke, per rower (bow first): her own timing, when it
    /// could be found (not in JSON).
    #[serde(skip)]
    pub per_stroke: Vec<Vec<Option<RowerTiming>>>,
}

impl Synchrony {
    /// The synchrony of the kept strokes of `stroke` (cut on its filtered recording).
    pub fn of(stroke: &CrewStroke, crew: &Crew) -> Synchrony {
        Synchrony::of_strokes(&stroke.filtered, &stroke.strokes.kept, crew)
    }

    /// The synchrony of `strokes` of the (filtered) `recording`.
    pub fn of_strokes(recording: &Recording, strokes: &[Stroke], crew: &Crew) -> Synchrony {
        Synchrony::of_gates(&CrewGates::of_strokes(recording, strokes, crew), crew)
    }

    /// The synchrony of the strokes `gates` were measured over.
    pub fn of_gates(gates: &CrewGates, crew: &Crew) -> Synchrony {
        let strokes = gates.strokes;
        let stroke_seat = crew.stroke_seat().map_or(Seat::BOW, |r| r.seat);
        let timings: Vec<Vec<Option<RowerTiming>>> = {
            let by_rower: Vec<Vec<Option<RowerTiming>>> = crew.rowers.par_iter().map(|r| rower_timings(gates, r)).collect();
            (0..strokes.len()).map(|k| by_rower.iter().map(|r| r[k]).collect()).collect()
        };
        let reference = crew.rowers.iter().position(|r| r.seat == stroke_seat).unwrap_or(0);
        let seats = crew
            .rowers
            .iter()
            .enumerate()
            .map(|(i, rower)| {
                let pairs: Vec<(RowerTiming, RowerTiming)> = timings.iter().filter_map(|row| Some((row[i]?, row[reference]?))).collect();
                let relative = |pick: fn(&RowerTiming) -> f64| {
                    let values: Vec<f64> = pairs.iter().map(|(own, stroke)| pick(own) - pick(stroke)).collect();
                    Spread::of(&values).map(|s| s.scaled(1000.0))
                };
                let own = |pick: fn(&RowerTiming) -> f64| Spread::of(&pairs.iter().map(|(t, _)| pick(t)).collect::<Vec<_>>());
                let skipped = strokes.len() - pairs.len();
                SeatSynchrony {
                    seat: rower.seat,
                    relative_to_seat: stroke_seat,
                    catch_ms: relative(|t| t.catch_time_s),
                    finish_ms: relative(|t| t.finish_time_s),
                    peak_force_ms: relative(|t| t.peak_force_time_s),
                    force_70_ms: relative(|t| t.rise_time_s),
                    rise_to_70_ms: own(RowerTiming::rise_from_catch_s).map(|s| s.scaled(1000.0)),
                    angle_at_peak_rad: own(|t| t.angle_at_peak_rad),
                    peak_force_n: own(|t| t.peak_force_n),
                    strokes: pairs.len(),
                    skipped,
                    skipped_reason: (skipped > 0).then(|| {
                        format!(
                            "{skipped} of {} strokes: no own catch within a quarter stroke of the reference catch, a non-finite sample, \
                             or no pull in the drive, for seat {} or the stroke seat {stroke_seat}",
                            strokes.len(),
                            rower.seat
                        )
                    }),
                }
            })
            .collect();
        Synchrony { stroke_seat, seats, per_stroke: timings }
    }

    /// The entry of `seat`.
    pub fn seat(&self, seat: Seat) -> Option<&SeatSynchrony> {
        self.seats.iter().find(|s| s.seat == seat)
    }
}

/// One rower's timing in every one of the strokes `gates` were measured over (her oars averaged).
fn rower_timings(gates: &CrewGates, rower: &Rower) -> Vec<Option<RowerTiming>> {
    let strokes = gates.strokes.len();
    let time = &gates.recording.time_s;
    let per_oar: Vec<Vec<(Option<GateStroke>, Option<DriveForce>)>> = rower
        .gate_sides()
        .iter()
        .map(|side| match gates.gate(rower.seat, *side) {
            Some(gate) => {
                let forces = drive_forces(gate.angle, &gate.pin_force_n, time, &gate.strokes);
                gate.strokes.iter().copied().zip(forces).collect()
            }
            None => vec![(None, None); strokes],
        })
        .collect();
    (0..strokes)
        .map(|k| {
            let oars: Vec<(Option<GateStroke>, Option<DriveForce>)> = per_oar.iter().map(|o| o[k]).collect();
            RowerTiming::of_oars(&oars)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_of_known_values() {
        let s = Spread::of(&[1.0, 2.0, 3.0, 4.0]).expect("values");
        assert!((s.mean - 2.5).abs() < 1e-15);
        assert!((s.sd - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert!((s.sem - s.sd / 2.0).abs() < 1e-15);
        assert_eq!(s.n, 4);
        let one = Spread::of(&[7.0]).expect("one value");
        assert!(one.sd.abs() < 1e-15 && one.sem.abs() < 1e-15);
        assert_eq!(Spread::of(&[]), None);
        assert_eq!(Spread::of(&[1.0, f64::NAN]), None);
        let ms = s.scaled(1000.0);
        assert!((ms.mean - 2500.0).abs() < 1e-9 && (ms.sd - s.sd * 1000.0).abs() < 1e-9);
    }
}
