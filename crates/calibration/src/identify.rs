//! Refusing what the data cannot determine: never a confident wrong answer.
//!
//! A dead foot-stretcher sensor (all zeros) makes its rower's gain multiply
//! nothing: clarabel returns the starting value with a zero-width bootstrap
//! interval, `1.0000 [1.0000, 1.0000]`, which reads as certainty. A dead
//! accelerometer makes the boat-acceleration residual the model's own
//! acceleration, and the fit then "explains" a boat that never moved. Both
//! are refused where the affine map is built
//! ([`AffineResiduals::from_model`], `affine.rs`, beside the missing foot
//! force); here, before the solve, any parameter whose every residual column
//! is zero, and any session repeated in a joint fit. A fit that solves but
//! still explains the boat's acceleration worse than its mean (a foot sensor
//! mounted the wrong way round gives one, its gain and offset pinned on their
//! bounds) is refused after the solve (`check_plausible`, `foot.rs`).

use rowdyn_dynamics::CrewModel;

use crate::{AffineResiduals, CalibrationError};

/// Every parameter must move some residual: a column of zeros (over every
/// session) leaves it at whatever the solver starts from.
pub(crate) fn check_identifiable(sessions: &[(&str, &CrewModel)], maps: &[AffineResiduals]) -> Result<(), CalibrationError> {
    let Some(first) = maps.first() else { return Ok(()) };
    let n = first.parameters();
    let norm = |k: usize| -> f64 {
        maps.iter()
            .map(|m| {
                let sq = |c: &[f64]| c.iter().map(|v| v * v).sum::<f64>();
                sq(&m.acc_columns[k]) + sq(&m.return_columns[k]) + m.velocity_columns.get(k).map_or(0.0, |c| sq(c))
            })
            .sum::<f64>()
            .sqrt()
    };
    let norms: Vec<f64> = (0..n).map(norm).collect();
    // Gains and offsets have different units; compare each with its own kind.
    for k in 0..n {
        let same_kind_max = norms.iter().skip(k % 2).step_by(2).cloned().fold(0.0, f64::max);
        if norms[k] == 0.0 || norms[k] <= 1e-12 * same_kind_max {
            let (name, model) = sessions.first().map_or(("session", None), |(n, m)| (*n, Some(*m)));
            let rower = model.and_then(|m| m.crew.rowers.get(k / 2)).map_or_else(|| format!("rower {}", k / 2 + 1), |r| r.label());
            return Err(CalibrationError::Unidentifiable {
                session: name.to_owned(),
                parameter: format!("the {} of {rower}", if k % 2 == 0 { "gain" } else { "offset" }),
                reason: "no residual depends on it (its foot force is zero over the whole averaged stroke)".to_owned(),
            });
        }
    }
    Ok(())
}

/// The sessions of a joint fit must be different recordings: the same
/// averaged stroke twice, or overlapping samples of one data file, count
/// strokes twice.
pub(crate) fn check_distinct(sessions: &[(&str, &CrewModel)]) -> Result<(), CalibrationError> {
    for (i, (name_a, a)) in sessions.iter().enumerate() {
        for (name_b, b) in &sessions[i + 1..] {
            let duplicate = |detail: &str| CalibrationError::DuplicateSession {
                first: (*name_a).to_owned(),
                other: (*name_b).to_owned(),
                detail: detail.to_owned(),
            };
            let same_stroke = a.stroke.boat_accel.len() == b.stroke.boat_accel.len()
                && a.stroke.boat_accel.iter().zip(&b.stroke.boat_accel).all(|(x, y)| x.to_bits() == y.to_bits())
                && a.rowers.iter().zip(&b.rowers).all(|(x, y)| x.gate_x_n.iter().zip(&y.gate_x_n).all(|(p, q)| p.to_bits() == q.to_bits()));
            if same_stroke {
                return Err(duplicate("have the same averaged stroke (the same recording)"));
            }
            let (ra, rb) = (&a.stroke.filtered, &b.stroke.filtered);
            if let (Ok(pa), Ok(pb)) = (std::fs::canonicalize(&ra.source), std::fs::canonicalize(&rb.source)) {
                let overlap = ra.first_row < rb.first_row + rb.len() && rb.first_row < ra.first_row + ra.len();
                if pa == pb && overlap {
                    return Err(duplicate(&format!("read overlapping rows of `{}`", pa.display())));
                }
            }
        }
    }
    Ok(())
}
