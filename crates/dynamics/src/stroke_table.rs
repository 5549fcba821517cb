//! rowdyn's own metrics stroke by stroke — each gate's catch and finish
//! angle, drive and recovery time, each rower's mean handle power — and
//! their comparison with a logger's per-stroke table (PowerLine's
//! `Aperiodic 0x800A`), so that a user can see the two agree before
//! trusting the model.
//!
//! The angles and times come from [`rowdyn_signal::gate_strokes`] on the
//! filtered gate angle; the power is docs/model.md (5.1), `P = l_in*·F_handle,v·θ̇`
//! summed over the rower's oars, with `F_handle,v` from the gate force by the
//! oar mechanics of §3 (3.9) sample by sample, `θ̇`, `θ̈` by central
//! differences of the filtered angle, averaged over the stroke.

use rowdyn_signal::{gate_strokes, match_stroke_times, Channel, ChannelKind, GateStroke, PowerLineStrokeTable, Recording, Seat, Side};
use serde::Serialize;

use crate::handle_power::handle_power_w;
use crate::{Crew, CrewStroke, DynamicsError, OarGeometry};

/// One gate's stroke as rowdyn measures it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GateStrokeMetrics {
    /// `port` or `stbd`.
    pub side: Side,
    /// The gate's own catch and finish; `None` where it has no clear catch.
    pub stroke: Option<GateStroke>,
}

/// One rower in one stroke.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowerStrokeMetrics {
    /// Seat.
    pub seat: Seat,
    /// Her gates (two for a sculler).
    pub gates: Vec<GateStrokeMetrics>,
    /// Mean handle power of all her oars over the stroke (W), (5.1).
    pub handle_power_w: f64,
}

/// One kept stroke of the reference rower, every rower measured in it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StrokeMetrics {
    /// Index among the kept strokes.
    pub stroke: usize,
    /// The reference rower's catch on the recording's time axis (s).
    pub catch_time_s: f64,
    /// The reference rower's next catch (s).
    pub next_catch_time_s: f64,
    /// `60 / duration` of the reference rower's stroke, from her first gate's own refined catches (strokes/min).
    pub rate_spm: f64,
    /// Per rower, bow first.
    pub rowers: Vec<RowerStrokeMetrics>,
}

/// Measures every kept stroke of `stroke` for `crew`.
///
/// # Errors
///
/// A channel the crew needs is missing from the filtered recording.
pub fn stroke_metrics(crew: &Crew, stroke: &CrewStroke) -> Result<Vec<StrokeMetrics>, DynamicsError> {
    let recording: &Recording = &stroke.filtered;
    let time = &recording.time_s;
    let dt = recording.dt_s();
    let kept = &stroke.strokes.kept;
    let boat_accel = recording.channel(&Channel::BOAT_ACCEL)?;
    let at = |k: usize, offset: f64| time.get(k).copied().unwrap_or(k as f64 * dt) + offset * dt;
    let mut rowers: Vec<(Seat, Vec<GateStrokeMetrics>, Vec<f64>)> = Vec::with_capacity(crew.rowers.len());
    for rower in &crew.rowers {
        let geometry = OarGeometry::of(crew, rower);
        let mut gates = Vec::new();
        let mut power = vec![0.0; kept.len()];
        for &side in rower.gate_sides() {
            let channel = |kind| Channel::gate(kind, rower.seat, Some(side));
            let angle = recording.channel(&channel(ChannelKind::GateAngle))?;
            let fx = recording.channel(&channel(ChannelKind::GateForceX))?;
            let fy = recording.channel(&channel(ChannelKind::GateForceY))?;
            let samples = handle_power_w(&geometry, angle, fx, fy, boat_accel, dt);
            for (k, s) in kept.iter().enumerate() {
                let (from, to) = (s.catch, s.next_catch.min(angle.len()));
                let sum: f64 = samples.get(from..to).map_or(0.0, |s| s.iter().sum());
                power[k] += sum / (to - from).max(1) as f64;
            }
            for (k, own) in gate_strokes(angle, time, kept).into_iter().enumerate() {
                if gates.len() <= k {
                    gates.push(Vec::new());
                }
                gates[k].push(GateStrokeMetrics { side, stroke: own });
            }
        }
        rowers.push((rower.seat, gates.into_iter().flatten().collect(), power));
    }
    let per_rower_gates: Vec<usize> = crew.rowers.iter().map(|r| if r.side.is_none() { 2 } else { 1 }).collect();
    let reference = crew.rowers.iter().position(|r| r.seat == stroke.reference_seat);
    Ok(kept
        .iter()
        .enumerate()
        .map(|(k, s)| StrokeMetrics {
            stroke: k,
            catch_time_s: at(s.catch, s.catch_offset),
            next_catch_time_s: at(s.next_catch, s.next_catch_offset),
            // The reference rower's own refined catches where she has them.
            rate_spm: reference
                .and_then(|i| rowers[i].1.get(k * per_rower_gates[i]).and_then(|g| g.stroke))
                .map_or(60.0 / (s.exact_samples() * dt), |g| g.rate_spm()),
            rowers: rowers
                .iter()
                .zip(&per_rower_gates)
                .map(|((seat, gates, power), &n)| RowerStrokeMetrics {
                    seat: *seat,
                    gates: gates[k * n..(k + 1) * n].to_vec(),
                    handle_power_w: power[k],
                })
                .collect(),
        })
        .collect())
}

/// rowdyn − the logger for one metric over the matched strokes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MetricDifference {
    /// Strokes with both values.
    pub strokes: usize,
    /// rowdyn's mean.
    pub rowdyn_mean: f64,
    /// The logger's mean.
    pub logger_mean: f64,
    /// Mean of rowdyn − logger.
    pub mean_difference: f64,
    /// Largest |rowdyn − logger|.
    pub max_abs_difference: f64,
}

impl MetricDifference {
    fn of(pairs: &[(f64, f64)]) -> Option<MetricDifference> {
        if pairs.is_empty() {
            return None;
        }
        let n = pairs.len() as f64;
        Some(MetricDifference {
            strokes: pairs.len(),
            rowdyn_mean: pairs.iter().map(|p| p.0).sum::<f64>() / n,
            logger_mean: pairs.iter().map(|p| p.1).sum::<f64>() / n,
            mean_difference: pairs.iter().map(|p| p.0 - p.1).sum::<f64>() / n,
            max_abs_difference: pairs.iter().map(|p| (p.0 - p.1).abs()).fold(0.0, f64::max),
        })
    }

    /// `mean_difference / logger_mean`, where the logger's mean is not 0.
    pub fn relative_mean_difference(&self) -> Option<f64> {
        (self.logger_mean.abs() > 0.0).then(|| self.mean_difference / self.logger_mean)
    }
}

/// One gate's agreement over the matched strokes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GateComparison {
    /// Seat.
    pub seat: Seat,
    /// `port` or `stbd`.
    pub side: Side,
    /// Catch angle (deg): rowdyn's own minimum against `MinAngle`.
    pub catch_angle_deg: Option<MetricDifference>,
    /// Finish angle (deg) against `MaxAngle`.
    pub finish_angle_deg: Option<MetricDifference>,
    /// Drive time (s) against `DriveTime`.
    pub drive_time_s: Option<MetricDifference>,
    /// Recovery time (s) against `RecoveryTime`.
    pub recovery_time_s: Option<MetricDifference>,
}

/// One rower's power agreement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowerPowerComparison {
    /// Seat.
    pub seat: Seat,
    /// rowdyn's mean handle power (5.1) against PowerLine's `SwivelPower`
    /// (summed over a sculler's two gates) (W).
    pub power_w: Option<MetricDifference>,
    /// `mean_difference / logger_mean` of the power.
    pub power_relative: Option<f64>,
}

/// One matched stroke: both sides' values, rowdyn's first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StrokeComparison {
    /// 1-based line of the logger's row.
    pub line: u64,
    /// The logger's time of the stroke (s).
    pub logger_time_s: f64,
    /// rowdyn's kept stroke index.
    pub stroke: usize,
    /// `[rowdyn, logger]` rate (strokes/min); the logger's may be missing.
    pub rate_spm: [Option<f64>; 2],
    /// Per gate `[rowdyn, logger]`: catch and finish angle (deg), drive and recovery time (s).
    pub gates: Vec<StrokeGateComparison>,
    /// Per rower `[rowdyn, logger]` power (W), bow first.
    pub power_w: Vec<[Option<f64>; 2]>,
}

/// One gate in one matched stroke, `[rowdyn, logger]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StrokeGateComparison {
    /// Seat.
    pub seat: Seat,
    /// `port` or `stbd`.
    pub side: Side,
    /// Catch angle (deg).
    pub catch_angle_deg: [Option<f64>; 2],
    /// Finish angle (deg).
    pub finish_angle_deg: [Option<f64>; 2],
    /// Drive time (s).
    pub drive_time_s: [Option<f64>; 2],
    /// Recovery time (s).
    pub recovery_time_s: [Option<f64>; 2],
}

/// rowdyn against PowerLine, stroke by stroke ("rowdyn vs PowerLine").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoggerComparison {
    /// 1-based line of the logger's table.
    pub table_line: u64,
    /// Logger rows inside the analysed strokes' time span.
    pub logger_strokes: usize,
    /// Logger rows outside it (other pieces, the warm-up), not compared.
    pub logger_strokes_outside: usize,
    /// rowdyn's kept strokes.
    pub rowdyn_strokes: usize,
    /// Strokes found in both.
    pub matched: usize,
    /// Rate (strokes/min) against `Rating`.
    pub rate_spm: Option<MetricDifference>,
    /// Per gate.
    pub gates: Vec<GateComparison>,
    /// Per rower.
    pub rowers: Vec<RowerPowerComparison>,
    /// Every matched stroke.
    pub strokes: Vec<StrokeComparison>,
}

/// The logger's gate of `seat`: a sweep rower's unprefixed columns, or the `side`'s.
fn logger_gate(row: &rowdyn_signal::PowerLineStroke, seat: Seat, side: Side, sweep: bool) -> Option<&rowdyn_signal::PowerLineGateStroke> {
    if sweep {
        row.gate(seat, None).or_else(|| row.gate(seat, Some(side)))
    } else {
        row.gate(seat, Some(side))
    }
}

/// Compares rowdyn's `metrics` (of `crew`) with the logger's `table`.
///
/// The logger's rows are matched with rowdyn's strokes by time
/// ([`match_stroke_times`]); only rows within the span of rowdyn's strokes
/// take part. A sweep rower's logger columns carry no side and are taken
/// as her one gate; a sculler's `P `/`S ` columns as her port and starboard
/// gates, their powers summed.
pub fn compare_with_logger(crew: &Crew, metrics: &[StrokeMetrics], table: &PowerLineStrokeTable) -> LoggerComparison {
    let (first, last) = match (metrics.first(), metrics.last()) {
        (Some(a), Some(b)) => (a.catch_time_s, b.next_catch_time_s),
        _ => (0.0, -1.0),
    };
    let inside: Vec<_> = table.strokes.iter().filter(|s| s.time_ms / 1e3 >= first - 0.5 && s.time_ms / 1e3 <= last).collect();
    let catches: Vec<f64> = metrics.iter().map(|m| m.catch_time_s).collect();
    let next: Vec<f64> = metrics.iter().map(|m| m.next_catch_time_s).collect();
    let times: Vec<f64> = inside.iter().map(|s| s.time_ms / 1e3).collect();
    let matched = match_stroke_times(&times, &catches, &next);
    let deg = f64::to_degrees;
    let mut strokes = Vec::new();
    for (row, m) in inside.iter().zip(&matched) {
        let Some(j) = *m else {
            continue;
        };
        let ours = &metrics[j];
        let mut gates = Vec::new();
        let mut power = Vec::new();
        for (rower, theirs) in crew.rowers.iter().zip(&ours.rowers) {
            let sweep = rower.side.is_some();
            let mut logger_power: Option<f64> = None;
            for gate in &theirs.gates {
                let logged = logger_gate(row, rower.seat, gate.side, sweep);
                if let Some(p) = logged.and_then(|g| g.swivel_power_w) {
                    logger_power = Some(logger_power.unwrap_or(0.0) + p);
                }
                gates.push(StrokeGateComparison {
                    seat: rower.seat,
                    side: gate.side,
                    catch_angle_deg: [gate.stroke.map(|s| deg(s.catch_angle_rad)), logged.and_then(|g| g.min_angle_deg)],
                    finish_angle_deg: [gate.stroke.map(|s| deg(s.finish_angle_rad)), logged.and_then(|g| g.max_angle_deg)],
                    drive_time_s: [gate.stroke.map(|s| s.drive_time_s()), logged.and_then(|g| g.drive_time_s)],
                    recovery_time_s: [gate.stroke.map(|s| s.recovery_time_s()), logged.and_then(|g| g.recovery_time_s)],
                });
            }
            power.push([Some(theirs.handle_power_w), logger_power]);
        }
        strokes.push(StrokeComparison {
            line: row.line,
            logger_time_s: row.time_ms / 1e3,
            stroke: j,
            rate_spm: [Some(ours.rate_spm), row.rating_spm],
            gates,
            power_w: power,
        });
    }
    let pairs =
        |values: &mut dyn Iterator<Item = [Option<f64>; 2]>| -> Vec<(f64, f64)> { values.filter_map(|[a, b]| Some((a?, b?))).collect() };
    let mut gates: Vec<GateComparison> = Vec::new();
    if let Some(first) = strokes.first() {
        for (g, gate) in first.gates.iter().enumerate() {
            let column = |pick: fn(&StrokeGateComparison) -> [Option<f64>; 2]| {
                MetricDifference::of(&pairs(&mut strokes.iter().filter_map(|s| s.gates.get(g)).map(pick)))
            };
            gates.push(GateComparison {
                seat: gate.seat,
                side: gate.side,
                catch_angle_deg: column(|x| x.catch_angle_deg),
                finish_angle_deg: column(|x| x.finish_angle_deg),
                drive_time_s: column(|x| x.drive_time_s),
                recovery_time_s: column(|x| x.recovery_time_s),
            });
        }
    }
    let rowers = crew
        .rowers
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let power_w = MetricDifference::of(&pairs(&mut strokes.iter().filter_map(|s| s.power_w.get(i).copied())));
            RowerPowerComparison { seat: r.seat, power_relative: power_w.and_then(|p| p.relative_mean_difference()), power_w }
        })
        .collect();
    LoggerComparison {
        table_line: table.line,
        logger_strokes: inside.len(),
        logger_strokes_outside: table.strokes.len() - inside.len(),
        rowdyn_strokes: metrics.len(),
        matched: strokes.len(),
        rate_spm: MetricDifference::of(&pairs(&mut strokes.iter().map(|s| s.rate_spm))),
        gates,
        rowers,
        strokes,
    }
}
