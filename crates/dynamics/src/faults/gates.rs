//! Each gate's own channels, and a sculler's two gates against each other
//! (docs/model.md §2.10, "Gate force components", "Gate angle sign",
//! "A sculler's two gates").
//!
//! Measured per gate on the filtered recording over the kept strokes:
//!
//! * **Components.** The pin pushes the oar across itself, towards the bow,
//!   so the gate force leans with the oar: `F_Y ≈ s·F_X·tan θ` over the
//!   drive with `|s|` below 1 (0.3–0.4 on the twins; the sign of `F_Y` is
//!   the logger's convention, docs/model.md §9), and `|F_Y|` stays well below
//!   `|F_X|`. The magnitude ratio `Σ|F_Y| / Σ|F_X|` over the drive (samples
//!   whose resultant exceeds [`DRIVE_SHARE`] of the gate's typical peak,
//!   which does not depend on which column is which) above
//!   [`MAX_Y_TO_X`], or an informative lean (|correlation| ≥ 0.5) steeper
//!   than [`MAX_LEAN`], is a gate whose X and Y are swapped or mis-scaled.
//!   The lean is the measure the gate-frame check of docs/model.md §9
//!   (`crate::GateFrameCheck`) takes the sign of; this check needs only its
//!   magnitude, which that check's sign correction leaves unchanged.
//! * **Angle sign.** Over a stroke the gate force does work on the oar while
//!   the angle rises (the drive): `Σ F_X·Δθ` over the strokes is positive,
//!   nearly all of `Σ |F_X·Δθ|`. A share below [`MIN_WORK_SHARE`] means the
//!   force pushes while the angle falls: the angle (or the force) reads with
//!   the wrong sign, or the two belong to different gates.
//! * **A sculler's pair.** Her hands are joined through her body, so both
//!   oars move and pull together: the lag between her port and starboard
//!   angles, and between their forces, found by cross-correlation, must be
//!   within [`MAX_PAIR_LAG_S`]; the work per stroke and the peak force of
//!   the two gates within a factor [`MAX_PAIR_RATIO`].

use rayon::prelude::*;
use rowdyn_signal::{Channel, ChannelKind, Seat, Side};

use super::stats::{best_lag, correlation, decimate, decimation, kept_span, median, over_strokes};
use super::{FaultKind, SensorFault};
use crate::CrewModel;

/// Drive samples: the resultant gate force above this share of the gate's typical peak.
pub const DRIVE_SHARE: f64 = 0.3;

/// Largest `Σ|F_Y| / Σ|F_X|` over the drive (0.1–0.3 on real and twin gates).
pub const MAX_Y_TO_X: f64 = 1.0;

/// Largest |lean| of `F_Y` on `F_X·tan θ` when the two correlate (0.3–0.4 on the twins).
pub const MAX_LEAN: f64 = 1.5;

/// The lean says something only when `F_Y` and `F_X·tan θ` correlate this well.
const LEAN_CORRELATION: f64 = 0.5;

/// Gate angles beyond this (rad) are left out of the lean (`tan θ` grows without bound).
const LEAN_MAX_ANGLE_RAD: f64 = 1.2;

/// Smallest share of a gate's `Σ F_X·Δθ` in `Σ |F_X·Δθ|` (0.9 and more on every shipped crew).
pub const MIN_WORK_SHARE: f64 = 0.3;

/// Largest lag between a sculler's two gates (s).
pub const MAX_PAIR_LAG_S: f64 = 0.020;

/// Largest ratio of a sculler's two gates' work per stroke, or peak force.
pub const MAX_PAIR_RATIO: f64 = 1.5;

/// The lag search runs at no more than this rate (Hz), over lags of at most ±[`PAIR_LAG_SEARCH_S`].
const LAG_RATE_HZ: f64 = 100.0;
const PAIR_LAG_SEARCH_S: f64 = 0.12;

/// What one gate's channels say.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GateMeasure {
    /// Her seat.
    pub seat: Seat,
    /// The gate's side.
    pub side: Side,
    /// `Σ|F_Y| / Σ|F_X|` over the drive samples.
    pub y_to_x: f64,
    /// Least-squares slope of `F_Y` on `F_X·tan θ` over the drive, and their correlation.
    pub lean: Option<(f64, f64)>,
    /// `Σ F_X·Δθ / Σ |F_X·Δθ|` over the kept strokes.
    pub work_share: f64,
    /// `Σ F_X·Δθ` per kept stroke (N·rad): the gate's work up to the inboard's lever.
    pub work_n_rad: f64,
    /// Median over the kept strokes of the gate's peak `F_X` (N).
    pub peak_fx_n: f64,
    /// Median over the kept strokes of the gate's least `F_X` (N): far below
    /// zero only when the force reads with the wrong sign (a pull is `+`).
    pub trough_fx_n: f64,
}

/// Every gate's measures, bow first, port first.
#[derive(Debug, Clone, PartialEq)]
pub struct GateMeasures {
    /// The gates.
    pub gates: Vec<GateMeasure>,
}

impl GateMeasures {
    /// Measures every gate of `model`'s crew on its filtered recording.
    pub fn of(model: &CrewModel) -> GateMeasures {
        let filtered = &model.stroke.filtered;
        let kept = &model.stroke.strokes.kept;
        let mut found = Vec::new();
        for rower in &model.crew.rowers {
            for &side in rower.gate_sides() {
                let channel = |kind| filtered.get(&Channel::gate(kind, rower.seat, Some(side)));
                if let (Some(angle), Some(fx), Some(fy)) =
                    (channel(ChannelKind::GateAngle), channel(ChannelKind::GateForceX), channel(ChannelKind::GateForceY))
                {
                    found.push((rower.seat, side, angle, fx, fy));
                }
            }
        }
        let of = |&(seat, side, angle, fx, fy): &(Seat, Side, &[f64], &[f64], &[f64])| measure(seat, side, angle, fx, fy, kept);
        // Gate by gate on the cores when there is enough to share (the order is kept).
        let gates = if super::worth_sharing(found.len() * filtered.len()) {
            found.par_iter().filter_map(of).collect()
        } else {
            found.iter().filter_map(of).collect()
        };
        GateMeasures { gates }
    }

    /// The gate of `seat` on `side`.
    pub fn gate(&self, seat: Seat, side: Side) -> Option<&GateMeasure> {
        self.gates.iter().find(|g| g.seat == seat && g.side == side)
    }

    /// Seats whose channels `faults` name.
    pub(crate) fn faulty_seats(&self, faults: &[SensorFault]) -> Vec<Seat> {
        let mut seats: Vec<Seat> =
            faults.iter().flat_map(|f| &f.channels).filter_map(|c| c.parse::<Channel>().ok().and_then(|c| c.seat())).collect();
        seats.sort();
        seats.dedup();
        seats
    }
}

fn measure(seat: Seat, side: Side, angle: &[f64], fx: &[f64], fy: &[f64], kept: &[rowdyn_signal::Stroke]) -> Option<GateMeasure> {
    let n = angle.len().min(fx.len()).min(fy.len());
    let strokes: Vec<_> = kept.iter().filter(|s| s.next_catch < n && s.catch < s.next_catch).copied().collect();
    if strokes.is_empty() {
        return None;
    }
    // The resultant of every stroke sample, once (`hypot` is most of the cost), strokes in order.
    let resultants: Vec<f64> = strokes.iter().flat_map(|s| s.catch..s.next_catch).map(|k| fx[k].hypot(fy[k])).collect();
    let mut at = 0;
    let peaks: Vec<f64> = strokes
        .iter()
        .map(|s| {
            let len = s.next_catch - s.catch;
            at += len;
            resultants[at - len..at].iter().copied().fold(0.0, f64::max)
        })
        .collect();
    let peak = median(&peaks)?;
    let fx_peaks: Vec<f64> = over_strokes(&fx[..n], &strokes).map(|v| v.iter().copied().fold(f64::NEG_INFINITY, f64::max)).collect();
    let fx_troughs: Vec<f64> = over_strokes(&fx[..n], &strokes).map(|v| v.iter().copied().fold(f64::INFINITY, f64::min)).collect();
    let (mut sum_y, mut sum_x) = (0.0, 0.0);
    let (mut lean_x, mut lean_y) = (Vec::new(), Vec::new());
    let (mut work, mut work_abs) = (0.0, 0.0);
    let stroke_samples = strokes.iter().flat_map(|s| s.catch..s.next_catch);
    for (k, resultant) in stroke_samples.zip(&resultants) {
        let dw = fx[k] * (angle[k + 1] - angle[k]);
        work += dw;
        work_abs += dw.abs();
        if *resultant > DRIVE_SHARE * peak {
            sum_x += fx[k].abs();
            sum_y += fy[k].abs();
            if angle[k].abs() < LEAN_MAX_ANGLE_RAD {
                lean_x.push(fx[k] * angle[k].tan());
                lean_y.push(fy[k]);
            }
        }
    }
    let lean = correlation(&lean_x, &lean_y).map(|r| {
        let (mx, my) = (mean(&lean_x), mean(&lean_y));
        let sxy: f64 = lean_x.iter().zip(&lean_y).map(|(x, y)| (x - mx) * (y - my)).sum();
        let sxx: f64 = lean_x.iter().map(|x| (x - mx) * (x - mx)).sum();
        (sxy / sxx, r)
    });
    Some(GateMeasure {
        seat,
        side,
        y_to_x: if sum_x > 0.0 { sum_y / sum_x } else { f64::INFINITY },
        lean,
        work_share: if work_abs > 0.0 { work / work_abs } else { 0.0 },
        work_n_rad: work / strokes.len() as f64,
        peak_fx_n: median(&fx_peaks).unwrap_or(0.0),
        trough_fx_n: median(&fx_troughs).unwrap_or(0.0),
    })
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

fn gate_name(seat: Seat, side: Side) -> String {
    format!("r{}_{}", seat.number(), side.tag())
}

fn rower_label(model: &CrewModel, seat: Seat) -> String {
    model.crew.rower(seat).map(|r| r.label()).unwrap_or_else(|_| format!("rower {seat}"))
}

/// Gates whose force components are out of proportion for an oar.
pub fn component_faults(model: &CrewModel, gates: &GateMeasures) -> Vec<SensorFault> {
    let mut faults = Vec::new();
    for g in &gates.gates {
        let steep = g.lean.filter(|(slope, r)| r.abs() >= LEAN_CORRELATION && slope.abs() > MAX_LEAN);
        if g.y_to_x <= MAX_Y_TO_X && steep.is_none() {
            continue;
        }
        let gate = gate_name(g.seat, g.side);
        let lean = match g.lean {
            Some((slope, r)) => format!("; F_Y leans {slope:.2} × F_X·tan θ (correlation {r:.2})"),
            None => String::new(),
        };
        faults.push(SensorFault {
            kind: FaultKind::GateForceComponents,
            subject: format!("{}, gate {gate}", rower_label(model, g.seat)),
            channels: vec![format!("{gate}_gate_fx"), format!("{gate}_gate_fy")],
            measured: format!("over the drive |F_Y| is {:.2} × |F_X|{lean}", g.y_to_x),
            limit: format!(
                "an oar's gate force leans with the oar: |F_Y| at most {MAX_Y_TO_X} × |F_X| and a lean within ±{MAX_LEAN} \
                 (0.3–0.4 on a working gate)"
            ),
            cause: format!(
                "likely the X and Y columns swapped (or one of them scaled wrong): check `{gate}_gate_fx` and `{gate}_gate_fy` \
                 in the manifest's `columns`"
            ),
            span: None,
        });
    }
    faults
}

/// Gates whose force does its work while the angle falls.
pub fn sign_faults(model: &CrewModel, gates: &GateMeasures) -> Vec<SensorFault> {
    // A gate whose components are out of proportion is named for that; its F_X is not its force.
    gates
        .gates
        .iter()
        .filter(|g| g.work_share < MIN_WORK_SHARE)
        .filter(|g| g.y_to_x <= MAX_Y_TO_X)
        .map(|g| {
            let gate = gate_name(g.seat, g.side);
            SensorFault {
                kind: FaultKind::GateAngleSign,
                subject: format!("{}, gate {gate}", rower_label(model, g.seat)),
                channels: vec![format!("{gate}_angle"), format!("{gate}_gate_fx")],
                measured: format!(
                    "only {:.0} % of the force's work on the angle (Σ F_X·Δθ over Σ |F_X·Δθ|) is done while the angle rises",
                    (g.work_share * 100.0).max(-100.0)
                ),
                limit: format!(
                    "a gate pulls while its angle rises from catch to finish: at least {:.0} % (over 90 % on a working gate)",
                    MIN_WORK_SHARE * 100.0
                ),
                // Which of the two: a pull is + F_X (docs/formats.md), so a force whose strokes reach further below
                // zero than above it reads negated; otherwise the angle does.
                cause: if -g.trough_fx_n > g.peak_fx_n {
                    format!(
                        "likely `{gate}_gate_fx` with its sign inverted (its strokes reach {:.0} N but only {:.0} N: a pull is + \
                         towards the bow, docs/formats.md), or the angle and the force of different gates",
                        g.trough_fx_n, g.peak_fx_n
                    )
                } else {
                    format!(
                        "likely `{gate}_angle` with its sign inverted (0 ⊥ hull, + towards the finish, docs/formats.md), or the \
                         angle and the force of different gates"
                    )
                },
                span: None,
            }
        })
        .collect()
}

/// A sculler's two gates out of step or of clearly different work.
pub fn sculler_faults(model: &CrewModel, gates: &GateMeasures) -> Vec<SensorFault> {
    let filtered = &model.stroke.filtered;
    let kept = &model.stroke.strokes.kept;
    // A sculler's two gates, unless one is named for its sign already.
    let pair = |seat: Seat| match (gates.gate(seat, Side::Port), gates.gate(seat, Side::Starboard)) {
        (Some(port), Some(stbd)) if port.work_share >= MIN_WORK_SHARE && stbd.work_share >= MIN_WORK_SHARE => Some((port, stbd)),
        _ => None,
    };
    let scullers: Vec<_> = model.crew.rowers.iter().filter(|r| r.side.is_none()).filter_map(|r| pair(r.seat).map(|g| (r, g))).collect();
    // Every lag first (on the cores when there is enough to share), then the findings in order.
    let mut pairs = Vec::new();
    for (rower, _) in &scullers {
        for kind in [ChannelKind::GateAngle, ChannelKind::GateForceX] {
            let channel = |side| filtered.get(&Channel::gate(kind, rower.seat, Some(side)));
            if let (Some(a), Some(b)) = (channel(Side::Port), channel(Side::Starboard)) {
                pairs.push((rower.seat, kind, a, b));
            }
        }
    }
    let lag_of = |&(_, _, a, b): &(Seat, ChannelKind, &[f64], &[f64])| pair_lag_s(a, b, kept, filtered.sample_rate_hz);
    let lags: Vec<Option<f64>> = if super::worth_sharing(pairs.len() * filtered.len()) {
        pairs.par_iter().map(lag_of).collect()
    } else {
        pairs.iter().map(lag_of).collect()
    };
    let lag =
        |seat: Seat, kind: ChannelKind| pairs.iter().zip(&lags).find(|((s, k, ..), _)| *s == seat && *k == kind).and_then(|(_, l)| *l);
    let mut faults = Vec::new();
    for (rower, (port, stbd)) in scullers {
        let seat = rower.seat;
        let (p, s) = (gate_name(seat, Side::Port), gate_name(seat, Side::Starboard));
        for (kind, suffix, what) in [(ChannelKind::GateAngle, "angle", "angles"), (ChannelKind::GateForceX, "gate_fx", "forces")] {
            let Some(lag_s) = lag(seat, kind) else { continue };
            if lag_s.abs() <= MAX_PAIR_LAG_S {
                continue;
            }
            let (late, early) = if lag_s > 0.0 { (&s, &p) } else { (&p, &s) };
            faults.push(SensorFault {
                kind: FaultKind::ScullerGatesOutOfStep,
                subject: format!("{}, gates {p} and {s}", rower.label()),
                channels: vec![format!("{p}_{suffix}"), format!("{s}_{suffix}")],
                measured: format!(
                    "her {what} are {:.0} ms apart every stroke (`{late}_{suffix}` after `{early}_{suffix}`)",
                    lag_s.abs() * 1e3
                ),
                limit: format!(
                    "a sculler's hands move together: her two gates within {:.0} ms (a few ms on a working pair)",
                    MAX_PAIR_LAG_S * 1e3
                ),
                cause: "likely one of the two channels wired to (or mapped from) another seat's gate: check the manifest's `columns` \
                        and the logger's channel assignment; her synchrony is not hers"
                    .to_owned(),
                span: None,
            });
        }
        for (what, unit, a, b) in [
            ("work per stroke (Σ F_X·Δθ)", "N·rad", port.work_n_rad, stbd.work_n_rad),
            ("peak force F_X", "N", port.peak_fx_n, stbd.peak_fx_n),
        ] {
            if !(a > 0.0 && b > 0.0) {
                continue;
            }
            let ratio = a.max(b) / a.min(b);
            if ratio <= MAX_PAIR_RATIO {
                continue;
            }
            let (big, small) = if a > b { (&p, &s) } else { (&s, &p) };
            faults.push(SensorFault {
                kind: FaultKind::ScullerGatesWork,
                subject: format!("{}, gates {p} and {s}", rower.label()),
                channels: vec![format!("{p}_gate_fx"), format!("{s}_gate_fx")],
                measured: format!(
                    "her gate {big}'s {what} is {ratio:.2} × gate {small}'s ({:.0} against {:.0} {unit})",
                    a.max(b),
                    a.min(b)
                ),
                limit: format!("a sculler's two oars pull alike: within a factor {MAX_PAIR_RATIO} (within 15 % on a real sculler)"),
                cause: format!(
                    "likely a wrong calibration constant (or force unit) of one gate's force sensor: check `{big}_gate_fx` \
                     and `{small}_gate_fx`"
                ),
                span: None,
            });
            break;
        }
    }
    faults
}

/// The lag of `b` after `a` (s) over the kept strokes, searched on a copy at no more than 100 Hz.
fn pair_lag_s(a: &[f64], b: &[f64], kept: &[rowdyn_signal::Stroke], sample_rate_hz: f64) -> Option<f64> {
    let (start, end) = kept_span(kept, a.len().min(b.len()))?;
    let factor = decimation(sample_rate_hz, LAG_RATE_HZ);
    let (a, b) = (decimate(&a[start..end], factor), decimate(&b[start..end], factor));
    let fs = sample_rate_hz / factor as f64;
    let max_lag = (PAIR_LAG_SEARCH_S * fs).ceil() as usize;
    let (lag, r) = best_lag(&a, &b, max_lag)?;
    // Two gates that do not correlate at any lag say nothing of their timing.
    (r > 0.5).then_some(lag / fs)
}
