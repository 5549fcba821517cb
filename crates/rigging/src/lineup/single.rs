//! One line-up, rower by rower in its seats, evaluated as `rowdyn lineup`
//! evaluates each of its line-ups (docs/model.md §8, "A crew from rowers
//! recorded apart"): the explorer's line-up panel asks for it. Every seat
//! is checked first (her kind, the seat's side, her rate, her data); a rower
//! who cannot row in her seat is named with the reason and the line-up gets
//! no speed, never a silently scaled one.

use rowdyn_dynamics::{Seat, Side};
use serde::Serialize;

use super::{rank_lineups, CommonRate, Excluded, FixedSeat, LineupError, LineupOptions, LineupRower, RankedLineup, TargetBoat};

/// A seat of the line-up asked for, and whether its rower can row there.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeatCheck {
    /// The seat (1 = bow).
    pub seat: Seat,
    /// The seat's side in a sweep boat ([`TargetBoat::seat_side`]); `None` sculling.
    pub side: Option<Side>,
    /// The rower asked for.
    pub rower: String,
    /// Why she cannot row in this seat; `None` when she can.
    pub problem: Option<String>,
}

/// One line-up evaluated ([`evaluate_lineup`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LineupEvaluation {
    /// The target class.
    pub class: String,
    /// The common rate (str/min).
    pub rate_spm: f64,
    /// Whether every rower kept her measured timing.
    pub keep_timing: bool,
    /// Every seat, bow first, with its rower and her problem if any.
    pub seats: Vec<SeatCheck>,
    /// The line-up's predicted speed, band, work and contributions (as
    /// `rowdyn lineup` ranks it); `None` when a seat has a problem or the
    /// line-up has no periodic stroke (`problem`).
    pub lineup: Option<RankedLineup>,
    /// Why there is no speed, in words; `None` when there is one.
    pub problem: Option<String>,
    /// Candidates left out of the squad's average rowers (of another kind
    /// than the boat, their rate too far, their data unusable), with why.
    pub excluded: Vec<Excluded>,
}

/// Evaluates the line-up `seats` (candidate names, bow first) of `boat`
/// from `squad` at `options`' rate and timing: the line-up `rowdyn lineup`
/// gives for the same squad with every seat fixed (`--fix`), its
/// contributions against the same average rowers. `options.fixed` is
/// replaced by `seats`.
///
/// # Errors
/// [`LineupError::Invalid`] for a request that names no line-up: not one
/// name per seat, a name that is no candidate's or one given twice; the
/// boat's own checks. A rower who cannot row in her seat is no error: her
/// [`SeatCheck::problem`] says why.
pub fn evaluate_lineup(
    squad: &[LineupRower],
    boat: &TargetBoat,
    seats: &[String],
    options: &LineupOptions,
) -> Result<LineupEvaluation, LineupError> {
    boat.validate()?;
    let indices = seat_indices(squad, boat, seats)?;
    let rate_spm = match options.rate {
        CommonRate::Given(r) if r > 0.0 && r.is_finite() => r,
        CommonRate::Given(r) => {
            let limit = "must be > 0 str/min".to_owned();
            return Err(LineupError::Invalid {
                context: format!("line-up of a {}", boat.class.name()),
                field: "rate_spm".to_owned(),
                value: r.to_string(),
                limit,
            });
        }
        CommonRate::StrokeSeat => indices.last().map_or(f64::NAN, |&i| squad[i].rate_spm),
    };
    let checks: Vec<SeatCheck> = indices
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let seat = Seat::new(k + 1).unwrap_or(Seat::BOW);
            SeatCheck {
                seat,
                side: boat.seat_side(seat),
                rower: squad[i].name.clone(),
                problem: seat_problem(&squad[i], boat, seat, rate_spm, options),
            }
        })
        .collect();
    // The squad of the boat's kind with usable data: who the average rowers are made of.
    let mut excluded = Vec::new();
    let usable: Vec<LineupRower> = squad
        .iter()
        .filter(|r| match kind_problem(r, boat).or_else(|| r.validate().err().map(|e| e.to_string())) {
            Some(reason) => {
                excluded.push(Excluded { name: r.name.clone(), reason });
                false
            }
            None => true,
        })
        .cloned()
        .collect();
    let mut evaluation = LineupEvaluation {
        class: boat.class.name(),
        rate_spm,
        keep_timing: options.keep_timing,
        seats: checks,
        lineup: None,
        problem: None,
        excluded,
    };
    let bad = evaluation.seats.iter().filter(|s| s.problem.is_some()).count();
    if bad > 0 {
        evaluation.problem = Some(format!("{bad} of the {} seats cannot be rowed as asked: no speed is predicted", seats.len()));
        return Ok(evaluation);
    }
    let fixed = evaluation.seats.iter().map(|s| FixedSeat { seat: s.seat, rower: s.rower.clone() }).collect();
    let one = LineupOptions { fixed, top: 1, ..options.clone() };
    match rank_lineups(&usable, boat, &one) {
        Ok(ranking) => {
            evaluation.rate_spm = ranking.rate_spm;
            evaluation.excluded.extend(ranking.excluded);
            evaluation.lineup = ranking.lineups.into_iter().next();
        }
        Err(LineupError::NoneRowable { first, .. }) => evaluation.problem = Some(format!("the line-up has no periodic stroke: {first}")),
        Err(e) => return Err(e),
    }
    Ok(evaluation)
}

/// The squad index of every seat's rower: one known name per seat, each once.
fn seat_indices(squad: &[LineupRower], boat: &TargetBoat, seats: &[String]) -> Result<Vec<usize>, LineupError> {
    let n = boat.class.rowers;
    let class = boat.class.name();
    let invalid = |field: String, value: String, limit: String| LineupError::Invalid {
        context: format!("line-up of a {class}"),
        field,
        value,
        limit,
    };
    if seats.len() != n {
        return Err(invalid(
            "seats".to_owned(),
            format!("{} names", seats.len()),
            format!("must name one rower for each of its {n} seats, bow first"),
        ));
    }
    let mut indices = Vec::with_capacity(n);
    for (k, name) in seats.iter().enumerate() {
        let Some(i) = squad.iter().position(|r| r.name == *name) else {
            let names: Vec<&str> = squad.iter().map(|r| r.name.as_str()).collect();
            return Err(invalid(
                format!("seats[{k}]"),
                format!("`{name}`"),
                format!("is no candidate's name (the candidates: {})", names.join(", ")),
            ));
        };
        if let Some(first) = indices.iter().position(|&j| j == i) {
            return Err(invalid(
                format!("seats[{k}]"),
                format!("`{name}`"),
                format!("is already in seat {}: a rower rows in one seat", first + 1),
            ));
        }
        indices.push(i);
    }
    Ok(indices)
}

/// A sculler in a sweep boat or the reverse.
fn kind_problem(r: &LineupRower, boat: &TargetBoat) -> Option<String> {
    ((r.oars == 2) != boat.class.sculling).then(|| {
        let kind = if r.oars == 2 { "sculling" } else { "sweep" };
        LineupError::WrongKind { rower: r.name.clone(), kind, class: boat.class.name() }.to_string()
    })
}

/// Why `r` cannot row in `seat` at `rate_spm`: her kind, the seat's side, her data, her rate.
fn seat_problem(r: &LineupRower, boat: &TargetBoat, seat: Seat, rate_spm: f64, options: &LineupOptions) -> Option<String> {
    if let Some(p) = kind_problem(r, boat) {
        return Some(p);
    }
    if let (Some(want), Some(has)) = (boat.seat_side(seat), r.side) {
        if want != has {
            return Some(format!(
                "{}: seat {seat} of the {} is a {} seat (the standard rig: bow starboard, then alternating), she rows {}",
                r.name,
                boat.class.name(),
                side_name(want),
                side_name(has)
            ));
        }
    }
    if let Err(e) = r.validate() {
        return Some(e.to_string());
    }
    ((r.rate_spm - rate_spm).abs() > options.max_rate_difference_spm).then(|| {
        LineupError::RateTooFar {
            rower: r.name.clone(),
            rate_spm: r.rate_spm,
            common_spm: rate_spm,
            limit_spm: options.max_rate_difference_spm,
        }
        .to_string()
    })
}

fn side_name(side: Side) -> &'static str {
    match side {
        Side::Port => "port",
        Side::Starboard => "starboard",
    }
}
