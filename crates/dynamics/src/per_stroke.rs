//! Stroke by stroke: every kept stroke evaluated on its own, not only their
//! average (`rowdyn strokes`).
//!
//! Each kept stroke is resampled on its own (docs/model.md §2.5 with one stroke,
//! `M` = its own length in samples) and modelled as if it were the period
//! (§3–5): its rate, mean boat speed, each rower's handle work (5.2) and
//! peak handle force, and the `m_sys` boat acceleration (4.18) against the
//! measured one — RMSE (6.1) and skill `1 − RMSE/SD` ([`crate::skill`]).
//!
//! The mean speed of a stroke comes from a calibrated `Speed` channel when
//! the recording has one (the session's `v_avg` is then measured too), else
//! from the integrated acceleration: `v_avg + v̄_meas,stroke − v̄_meas,kept`
//! (§2.8). The integral is detrended over the whole recording, so without a
//! speed channel a real slow-down over the piece cannot be told from sensor
//! drift and is removed with it; stroke-to-stroke changes remain.

use rayon::prelude::*;
use rowdyn_signal::{Channel, Seat, Stroke};
use serde::Serialize;

use crate::motion::{rmse, skill, standard_deviation};
use crate::{CrewModel, DynamicsError, FootCorrection, Provenance, RowerMotionMethod, Synchrony};

/// A stroke needs at least this many samples to be modelled on its own
/// (periodic second differences and a drive and recovery of a few samples each).
pub const MIN_STROKE_SAMPLES: usize = 8;

/// One kept stroke, evaluated on its own (a row of `rowdyn strokes`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StrokeRow {
    /// Its number among the kept strokes (1 = first).
    pub stroke: usize,
    /// File-wide data-row index of its catch (as `catch_indices` in `analyze`).
    pub catch_index: usize,
    /// Time of its catch on the recording's own time axis (s).
    pub start_s: f64,
    /// Duration, catch to next catch with sub-sample catches (s).
    pub duration_s: f64,
    /// `60 / duration` (strokes/min).
    pub rate_spm: f64,
    /// Mean boat speed over the stroke (m/s).
    pub mean_speed_mps: f64,
    /// Handle work of each rower, bow first (J), (5.2).
    pub work_j: Vec<f64>,
    /// Peak handle force ⊥ the oar of each rower, over her oars (N).
    pub peak_force_n: Vec<f64>,
    /// Peak gate force ⊥ the oar of each rower, `F_pin` (3.5), over her oars
    /// (N): the force a PowerLine shows, larger than the handle's by the
    /// lever `(l_in* + l_out*)/l_out*` (3.9).
    pub peak_gate_force_n: Vec<f64>,
    /// RMSE of the `m_sys` boat acceleration against the measured one (m/s²), (6.1).
    pub m_sys_rmse_mps2: Option<f64>,
    /// `1 − RMSE/SD(measured ẍ_b)` of the `m_sys` model.
    pub skill: Option<f64>,
    /// Each rower's catch relative to the stroke seat's, bow first (ms;
    /// `null` where her catch could not be timed).
    pub catch_ms: Vec<Option<f64>>,
}

/// The peak over the stroke of one force of a rower's oar, over her oars.
fn peak(rower: &crate::RowerKinetics, force: impl Fn(&crate::OarForces) -> f64) -> f64 {
    rower.per_oar.iter().map(force).fold(f64::NEG_INFINITY, f64::max) * rower.oars as f64
}

/// A kept stroke that could not be evaluated, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SkippedStroke {
    /// Its number among the kept strokes (1 = first).
    pub stroke: usize,
    /// File-wide data-row index of its catch.
    pub catch_index: usize,
    /// Time of its catch (s).
    pub start_s: f64,
    /// Why.
    pub reason: String,
}

/// A straight line through a quantity over the piece, `value ≈ intercept + slope·t`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Trend {
    /// Change per second of the piece (unit of the quantity per s).
    pub slope_per_s: f64,
    /// Value at `t = 0` of the recording's time axis.
    pub intercept: f64,
}

impl Trend {
    /// Least-squares line through `(t, y)`; `None` with fewer than two
    /// distinct times or a non-finite value.
    pub fn fit(t: &[f64], y: &[f64]) -> Option<Trend> {
        let n = t.len().min(y.len());
        if n < 2 || t[..n].iter().chain(&y[..n]).any(|v| !v.is_finite()) {
            return None;
        }
        let (mt, my) = (t[..n].iter().sum::<f64>() / n as f64, y[..n].iter().sum::<f64>() / n as f64);
        let (mut stt, mut sty) = (0.0, 0.0);
        for (a, b) in t.iter().zip(y) {
            stt += (a - mt) * (a - mt);
            sty += (a - mt) * (b - my);
        }
        (stt > 0.0).then(|| Trend { slope_per_s: sty / stt, intercept: my - sty / stt * mt })
    }

    /// The line's value at `t`.
    pub fn at(&self, t: f64) -> f64 {
        self.intercept + self.slope_per_s * t
    }
}

/// Every kept stroke evaluated on its own (`rowdyn strokes --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StrokeByStroke {
    /// Complete strokes detected.
    pub detected: usize,
    /// Strokes kept by the duration filter (rows + skipped).
    pub kept: usize,
    /// Strokes dropped by the duration filter (no row).
    pub dropped: usize,
    /// The seats, bow first (the order of every per-rower list).
    pub seats: Vec<Seat>,
    /// The stroke seat (`catch_ms` is relative to hers).
    pub stroke_seat: Seat,
    /// Which rower motion feeds `m_sys` (`forces`, `seat` or `handle`, as in `analyze`).
    pub rower_motion: &'static str,
    /// Where each stroke's mean speed comes from.
    pub speed_source: &'static str,
    /// One row per evaluated stroke.
    pub rows: Vec<StrokeRow>,
    /// Kept strokes that could not be evaluated.
    pub skipped: Vec<SkippedStroke>,
    /// Trend of the mean speed over the piece (m/s per s).
    pub speed_trend: Option<Trend>,
    /// Trend of each rower's handle work over the piece (J per s), bow first.
    pub work_trend: Vec<Option<Trend>>,
}

/// The speed channel's reading, when it is calibrated.
const SPEED_CHANNEL: &str = "the boat_speed channel (calibrated)";
/// The integrated acceleration.
const SPEED_INTEGRATED: &str = "v_avg + the integrated boat acceleration (detrended over the recording)";

impl StrokeByStroke {
    /// Evaluates every kept stroke of `model` with the foot-force `correction`.
    ///
    /// # Errors
    /// A correction of another crew.
    pub fn run(model: &CrewModel, correction: &FootCorrection) -> Result<StrokeByStroke, DynamicsError> {
        StrokeByStroke::run_strokes(model, correction, &model.stroke.strokes.kept)
    }

    /// Evaluates `strokes` (cut on `model`'s filtered recording) one by one.
    /// A stroke that cannot be modelled on its own — fewer than
    /// [`MIN_STROKE_SAMPLES`] samples, reaching past the recording — becomes a
    /// [`SkippedStroke`] naming why; the others are rows.
    ///
    /// # Errors
    /// A correction of another crew.
    pub fn run_strokes(model: &CrewModel, correction: &FootCorrection, strokes: &[Stroke]) -> Result<StrokeByStroke, DynamicsError> {
        correction.check_crew(&model.crew)?;
        let crew = &model.crew;
        let whole = &model.stroke;
        let recording = &whole.filtered;
        let fs = recording.sample_rate_hz;
        let method = if whole.has_all_foot_forces() {
            RowerMotionMethod::Forces
        } else if whole.has_all_seat_positions() {
            RowerMotionMethod::Seat
        } else {
            RowerMotionMethod::Handle
        };
        // Per-stroke speed: the calibrated channel, else v_avg plus the
        // stroke's deviation of the detrended integral from its mean over the kept strokes.
        let calibrated_speed = model.constants.v_avg_source == Provenance::Measured && recording.has(&Channel::BOAT_SPEED);
        let velocity = recording.get(&Channel::BOAT_VELOCITY);
        let stroke_mean = |x: &[f64], s: &Stroke| {
            let part = &x[s.catch.min(x.len())..s.next_catch.min(x.len())];
            part.iter().sum::<f64>() / part.len().max(1) as f64
        };
        let kept_mean_velocity = velocity.map(|v| {
            let (sum, n) = whole.strokes.kept.iter().fold((0.0, 0usize), |(sum, n), s| {
                let part = &v[s.catch.min(v.len())..s.next_catch.min(v.len())];
                (sum + part.iter().sum::<f64>(), n + part.len())
            });
            sum / n.max(1) as f64
        });
        let synchrony = Synchrony::of_strokes(recording, strokes, crew);
        let reference = crew.rowers.iter().position(|r| r.seat == synchrony.stroke_seat).unwrap_or(0);
        let time = |k: usize| recording.time_s.get(k).copied().unwrap_or(k as f64 / fs);
        // Every stroke is modelled on its own, so they are evaluated in
        // parallel (rayon's pool: `RAYON_NUM_THREADS` or the caller's
        // `install`); `collect` keeps the stroke order, and each stroke's
        // arithmetic is the serial one, so the result does not depend on the
        // number of threads (tests/per_stroke_parallel.rs).
        let evaluate = |k: usize, s: &Stroke| -> Result<StrokeRow, SkippedStroke> {
            let skip = |reason: String| SkippedStroke {
                stroke: k + 1,
                catch_index: s.catch + recording.first_row,
                start_s: time(s.catch),
                reason,
            };
            if s.samples() < MIN_STROKE_SAMPLES {
                return Err(skip(format!(
                    "too short to evaluate: {} samples ({:.3} s), at least {MIN_STROKE_SAMPLES} needed",
                    s.samples(),
                    s.samples() as f64 / fs
                )));
            }
            if s.next_catch > recording.len() {
                return Err(skip(format!("reaches past the recording ({} samples)", recording.len())));
            }
            let single = whole.single(crew, *s).map_err(|e| skip(e.to_string()))?;
            let speed = match (calibrated_speed, single.measured_speed, velocity, kept_mean_velocity) {
                (true, Some(v), _, _) => v,
                (_, _, Some(v), Some(mean)) => model.constants.v_avg + stroke_mean(v, s) - mean,
                _ => model.constants.v_avg,
            };
            let constants = crate::ModelConstants { v_avg: speed, ..model.constants.clone() };
            let one = CrewModel::new(crew, &constants, single).map_err(|e| skip(e.to_string()))?;
            let dt = one.dt_s();
            let measured = one.measured_boat_accel();
            let m_sys = one.crew_motion(method, correction, measured).ok().map(|motions| one.boat_accel_m_sys(&motions));
            let timing = &synchrony.per_stroke[k];
            Ok(StrokeRow {
                stroke: k + 1,
                catch_index: s.catch + recording.first_row,
                start_s: time(s.catch),
                duration_s: s.exact_samples() / fs,
                rate_spm: 60.0 * fs / s.exact_samples(),
                mean_speed_mps: speed,
                work_j: one.rowers.iter().map(|r| r.handle_work_j(dt)).collect(),
                peak_force_n: one.rowers.iter().map(|r| peak(r, |f| f.handle_perpendicular)).collect(),
                peak_gate_force_n: one.rowers.iter().map(|r| peak(r, |f| f.pin)).collect(),
                m_sys_rmse_mps2: m_sys.as_ref().map(|series| rmse(measured, series)),
                skill: m_sys.as_ref().and_then(|series| skill(rmse(measured, series), standard_deviation(measured))),
                catch_ms: timing
                    .iter()
                    .map(|t| Some((t.as_ref()?.catch_time_s - timing[reference].as_ref()?.catch_time_s) * 1000.0))
                    .collect(),
            })
        };
        let evaluated: Vec<Result<StrokeRow, SkippedStroke>> = strokes.par_iter().enumerate().map(|(k, s)| evaluate(k, s)).collect();
        let mut rows = Vec::with_capacity(evaluated.len());
        let mut skipped = Vec::new();
        for outcome in evaluated {
            match outcome {
                Ok(row) => rows.push(row),
                Err(skip) => skipped.push(skip),
            }
        }
        let t: Vec<f64> = rows.iter().map(|r| r.start_s).collect();
        let speed_trend = Trend::fit(&t, &rows.iter().map(|r| r.mean_speed_mps).collect::<Vec<_>>());
        let work_trend = (0..crew.rowers.len()).map(|i| Trend::fit(&t, &rows.iter().map(|r| r.work_j[i]).collect::<Vec<_>>())).collect();
        Ok(StrokeByStroke {
            detected: whole.strokes.detected(),
            kept: strokes.len(),
            dropped: whole.strokes.dropped.len(),
            seats: crew.seats(),
            stroke_seat: synchrony.stroke_seat,
            rower_motion: method.name(),
            speed_source: if calibrated_speed { SPEED_CHANNEL } else { SPEED_INTEGRATED },
            rows,
            skipped,
            speed_trend,
            work_trend,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trend_of_a_line_and_of_too_little() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let trend = Trend::fit(&t, &[1.0, 3.0, 5.0, 7.0]).expect("a line");
        assert!((trend.slope_per_s - 2.0).abs() < 1e-12 && (trend.intercept - 1.0).abs() < 1e-12);
        assert!((trend.at(10.0) - 21.0).abs() < 1e-12);
        assert_eq!(Trend::fit(&[1.0], &[2.0]), None);
        assert_eq!(Trend::fit(&[1.0, 1.0], &[2.0, 3.0]), None);
        assert_eq!(Trend::fit(&t, &[1.0, f64::NAN, 2.0, 3.0]), None);
    }
}
