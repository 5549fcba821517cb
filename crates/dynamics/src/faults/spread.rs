//! A rower far outside the crew's spread (docs/model.md §2.10, "The crew's
//! spread").
//!
//! The rowers of one crew boat row at one rate and one boat speed; their
//! work per stroke and peak force differ by build and effort, but within
//! about a factor of 2 from the lightest to the heaviest (on the shipped
//! crews within 25 %). A gate force with a wrong calibration constant or
//! unit is outside that. The rule, robust to the faulty rower herself: each
//! rower's handle work per stroke (5.2) and peak gate force along the hull,
//! over the median of the *other* rowers (the other one in a pair or double,
//! where it cannot say which of the two is wrong), must lie within
//! [`SPREAD_RATIO`] and its inverse.

use rowdyn_signal::Seat;

use super::stats::median;
use super::{FaultKind, SensorFault};
use crate::CrewModel;

/// A rower's work or peak force within this factor of the others' median.
pub const SPREAD_RATIO: f64 = 2.0;

/// Rowers of `model` outside the crew's spread; `named` (already named for
/// their own gates) are left out as rowers and as part of the others' median.
pub fn spread_faults(model: &CrewModel, named: &[Seat]) -> Vec<SensorFault> {
    let dt = model.dt_s();
    let rowers: Vec<(Seat, f64, f64)> = model
        .rowers
        .iter()
        .filter(|r| !named.contains(&r.seat))
        .map(|r| (r.seat, r.handle_work_j(dt), r.gate_x_n.iter().copied().fold(f64::NEG_INFINITY, f64::max)))
        .collect();
    if rowers.len() < 2 {
        return Vec::new();
    }
    let mut faults = Vec::new();
    for (i, &(seat, work, peak)) in rowers.iter().enumerate() {
        let others: Vec<&(Seat, f64, f64)> = rowers.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, r)| r).collect();
        let pair = rowers.len() == 2;
        if pair && i == 1 {
            break; // a pair is one comparison
        }
        for (what, unit, value, reference) in [
            ("handle work per stroke", "J", work, median(&others.iter().map(|r| r.1).collect::<Vec<_>>())),
            ("peak gate force along the hull", "N", peak, median(&others.iter().map(|r| r.2).collect::<Vec<_>>())),
        ] {
            let Some(reference) = reference else { continue };
            if !(reference > 0.0 && value.is_finite()) {
                continue;
            }
            let ratio = value / reference;
            if (1.0 / SPREAD_RATIO..=SPREAD_RATIO).contains(&ratio) {
                continue;
            }
            let label = |s: Seat| model.crew.rower(s).map(|r| r.label()).unwrap_or_else(|_| format!("rower {s}"));
            let (subject, against) = if pair {
                (format!("{} and {}", label(seat), label(others[0].0)), format!("{}'s", label(others[0].0)))
            } else {
                (label(seat), format!("the median of the other {} rowers'", others.len()))
            };
            let channels = model
                .crew
                .rower(seat)
                .map(|r| r.gate_channels(rowdyn_signal::ChannelKind::GateForceX).map(|c| c.to_string()).collect())
                .unwrap_or_default();
            faults.push(SensorFault {
                kind: FaultKind::CrewSpread,
                subject,
                channels,
                measured: format!("{}'s {what} is {value:.0} {unit}, {ratio:.2} × {against} ({reference:.0} {unit})", label(seat)),
                limit: format!(
                    "a crew's rowers lie within a factor {SPREAD_RATIO} of each other (a real crew's spread is about 2 from the \
                     lightest to the heaviest)"
                ),
                cause: if ratio > 1.0 {
                    "likely a wrong calibration constant or force unit of her gate-force sensor (or of the others')".to_owned()
                } else {
                    "likely a gate-force sensor reading too little (a wrong calibration constant, a loose sensor), or a rower \
                     who is not rowing"
                        .to_owned()
                },
                span: None,
            });
            break;
        }
    }
    faults
}
