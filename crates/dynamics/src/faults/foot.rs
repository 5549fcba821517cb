//! A foot force that is not its rower's (docs/model.md §2.10, "Foot forces").
//!
//! A rower pushes on her stretcher to pull on her handle: through her drive
//! the foot force rises and falls with her gate force, a little ahead of it
//! (the legs lead). Over the averaged stroke, her foot force lagged against
//! her own `ΣF_gate,X` correlates best at a lag of a few tens of
//! milliseconds (correlation 0.8 and more on the shipped crews). A foot
//! force whose best correlation with her gate force is below
//! [`MIN_FOOT_CORRELATION`], or whose lag differs from the crew's median lag
//! by more than [`MAX_FOOT_LAG_S`] (crews of three or more), is another
//! rower's foot force or a sensor that does not read her push. When the
//! foot force *negated* lines up with her gate force (correlation at least
//! [`MIN_FOOT_CORRELATION`], and better than as it reads) the sensor reads
//! inverted — mounted the wrong way round, or a sign in the logger's set-up
//! — and the finding says so (a foot force negative over most of her drive,
//! [`crate::CrewModel::inverted_foot_sensors`], is the same sensor).

use rowdyn_signal::{Channel, Seat};

use super::stats::{correlation, median};
use super::{FaultKind, SensorFault};
use crate::CrewModel;

/// Smallest best correlation of a rower's foot force with her gate force.
pub const MIN_FOOT_CORRELATION: f64 = 0.5;

/// Largest difference of a rower's foot-to-gate lag from the crew's median (s).
pub const MAX_FOOT_LAG_S: f64 = 0.1;

/// Lags searched, as a share of the stroke either way.
const LAG_SHARE: f64 = 0.25;

/// How one rower's foot force lines up with her gate force over the
/// averaged stroke (periodic shifts within a quarter stroke either way).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootLag {
    /// Her seat.
    pub seat: Seat,
    /// The lag of the foot force behind the gate force at the best correlation (s).
    pub lag_s: f64,
    /// The best correlation.
    pub correlation: f64,
    /// The lag (s) and correlation at which the foot force *negated* lines up best.
    pub negated: (f64, f64),
}

/// [`FootLag`] per rower with a foot force.
pub fn foot_lags(model: &CrewModel) -> Vec<FootLag> {
    let m = model.samples();
    let dt = model.dt_s();
    let max_shift = ((m as f64) * LAG_SHARE) as isize;
    let mut out = Vec::new();
    for rower in &model.rowers {
        let Some(foot) = rower.foot_n.as_ref() else { continue };
        if foot.len() < m || rower.gate_x_n.len() < m {
            continue;
        }
        let by_shift: Vec<(isize, f64)> = (-max_shift..=max_shift)
            .filter_map(|shift| {
                let shifted: Vec<f64> = (0..m).map(|k| foot[(k as isize + shift).rem_euclid(m as isize) as usize]).collect();
                correlation(&rower.gate_x_n[..m], &shifted).map(|r| (shift, r))
            })
            .collect();
        let best = by_shift.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1));
        let worst = by_shift.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1));
        if let (Some((shift, r)), Some((neg_shift, neg_r))) = (best, worst) {
            out.push(FootLag { seat: rower.seat, lag_s: shift as f64 * dt, correlation: r, negated: (neg_shift as f64 * dt, -neg_r) });
        }
    }
    out
}

/// Rowers whose foot force does not line up with their gate force; `named` are left out.
pub fn foot_faults(model: &CrewModel, named: &[Seat]) -> Vec<SensorFault> {
    let lags: Vec<FootLag> = foot_lags(model).into_iter().filter(|l| !named.contains(&l.seat)).collect();
    let mut faults = Vec::new();
    for (i, lag) in lags.iter().enumerate() {
        let others: Vec<f64> = lags.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, l)| l.lag_s).collect();
        let crew_lag = if others.len() >= 2 { median(&others) } else { None };
        let off_lag = crew_lag.filter(|c| (lag.lag_s - c).abs() > MAX_FOOT_LAG_S);
        let r = lag.correlation;
        if r >= MIN_FOOT_CORRELATION && off_lag.is_none() {
            continue;
        }
        let (neg_lag_s, neg_r) = lag.negated;
        let in_line = |l: f64| crew_lag.is_none_or(|c| (l - c).abs() <= MAX_FOOT_LAG_S);
        let inverted = neg_r >= MIN_FOOT_CORRELATION && neg_r > r && in_line(neg_lag_s);
        let label = model.crew.rower(lag.seat).map(|r| r.label()).unwrap_or_else(|_| format!("rower {}", lag.seat));
        let channel = Channel::foot_force(lag.seat);
        let measured = match (inverted, off_lag) {
            (true, _) => format!(
                "her foot force correlates at best {r:.2} with her gate force over the stroke (at {:.0} ms), but negated {neg_r:.2} \
                 (at {:.0} ms)",
                lag.lag_s * 1e3,
                neg_lag_s * 1e3
            ),
            (false, Some(c)) => format!(
                "her foot force lines up best with her gate force {:.0} ms after it (correlation {r:.2}); the crew's median is \
                 {:.0} ms",
                lag.lag_s * 1e3,
                c * 1e3
            ),
            (false, None) => {
                format!("her foot force correlates at best {r:.2} with her gate force over the stroke (at {:.0} ms)", lag.lag_s * 1e3)
            }
        };
        let cause = if inverted {
            format!(
                "likely a foot sensor that reads inverted (mounted the wrong way round, or a sign in the logger's set-up): negate \
                 `{channel}`"
            )
        } else {
            format!(
                "likely another rower's foot force (check `{channel}` in the manifest's `columns`) or a sensor that does not read her push"
            )
        };
        faults.push(SensorFault {
            kind: FaultKind::FootForceMismatch,
            subject: format!("{label}, channel `{channel}`"),
            channels: vec![channel.to_string()],
            measured,
            limit: format!(
                "a rower's foot force rises and falls with her own gate force: a correlation of at least {MIN_FOOT_CORRELATION} \
                 within {:.0} ms of the crew's lag",
                MAX_FOOT_LAG_S * 1e3
            ),
            cause,
            span: None,
        });
    }
    faults
}
