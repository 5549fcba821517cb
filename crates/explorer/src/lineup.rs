//! The line-up panel's API (docs/cli.md, "`serve`: the explorer's HTTP
//! API"): `GET /api/lineup` lists the candidates and the target boat's
//! seats, `POST /api/lineup` evaluates one line-up of them through the
//! facade ([`rowdyn::SeatRacing::evaluate`], the engine of `rowdyn
//! lineup`). Nothing here computes a speed.

use rowdyn::dynamics::{Seat, Side};
use rowdyn::rigging::lineup::{CommonRate, Excluded, LineupError, LineupEvaluation};
use rowdyn::PanelCandidate;
use serde::{Deserialize, Serialize};

use crate::api::{parse_json, ApiError};
use crate::Explorer;

/// Most names a line-up request may carry (an eight has 8; the request is refused above this).
pub const MAX_SEATS: usize = 64;

/// `POST /api/lineup`: one line-up to evaluate.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineupRequest {
    /// The candidates' names, bow first, one per seat of the target boat.
    pub seats: Vec<String>,
    /// The common rate (str/min); omitted: `serve`'s `--lineup-rate`, or the stroke seat's rate.
    #[serde(default)]
    pub rate_spm: Option<f64>,
    /// Each rower keeps her measured catch offset; omitted: everyone in time with the stroke seat.
    #[serde(default)]
    pub keep_timing: Option<bool>,
}

/// A seat of the target boat.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PanelSeat {
    /// The seat (1 = bow).
    pub seat: Seat,
    /// Its side in a sweep boat (the standard rig); `null` sculling.
    pub side: Option<Side>,
}

/// `GET /api/lineup`: what the panel lists.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LineupPanelInfo {
    /// Whether `serve` was given candidates (`--candidates`).
    pub enabled: bool,
    /// How to give candidates, when not enabled.
    pub note: Option<String>,
    /// The target class, e.g. `8+`.
    pub class: Option<String>,
    /// Whether the target boat is sculled.
    pub sculling: Option<bool>,
    /// Its seats, bow first.
    pub seats: Vec<PanelSeat>,
    /// Every candidate: `name`, `session`, `seat`, `side`, `rate_spm`,
    /// `mass_kg`, `work_j`, and `unavailable` (why she cannot row in this boat at all).
    pub candidates: Vec<PanelCandidate>,
    /// Sessions whose rowers could not be taken out (`name` = the path), and why.
    pub unavailable_sessions: Vec<Excluded>,
    /// The common rate given to `serve` (str/min); `null`: the stroke seat's.
    pub rate_spm: Option<f64>,
    /// Rowers whose rate differs from the common one by more than this (str/min) cannot row.
    pub max_rate_difference_spm: f64,
}

impl Explorer {
    /// Answers `GET /api/lineup`.
    pub fn lineup_info(&self) -> LineupPanelInfo {
        let Some(racing) = self.seat_racing() else {
            return LineupPanelInfo {
                enabled: false,
                note: Some("no candidates: start `rowdyn serve SESSION --candidates FILE_OR_SESSION...` to fill a boat".to_owned()),
                class: None,
                sculling: None,
                seats: Vec::new(),
                candidates: Vec::new(),
                unavailable_sessions: Vec::new(),
                rate_spm: None,
                max_rate_difference_spm: 0.0,
            };
        };
        let boat = racing.boat();
        let seats = (1..=boat.class.rowers).filter_map(Seat::new).map(|seat| PanelSeat { seat, side: boat.seat_side(seat) }).collect();
        LineupPanelInfo {
            enabled: true,
            note: None,
            class: Some(boat.class.name()),
            sculling: Some(boat.class.sculling),
            seats,
            candidates: racing.candidates(),
            unavailable_sessions: racing.unavailable_sessions().to_vec(),
            rate_spm: match racing.options().rate {
                CommonRate::Given(r) => Some(r),
                CommonRate::StrokeSeat => None,
            },
            max_rate_difference_spm: racing.options().max_rate_difference_spm,
        }
    }

    /// Answers `POST /api/lineup`: the line-up evaluated, or why it cannot
    /// be (a seat's [`rowdyn::rigging::lineup::SeatCheck::problem`]).
    ///
    /// # Errors
    /// 404 without candidates; 400 naming the field for a request that
    /// names no line-up (not one name per seat, an unknown name, one twice,
    /// a rate that is not one).
    pub fn lineup(&self, request: &LineupRequest) -> Result<LineupEvaluation, ApiError> {
        let Some(racing) = self.seat_racing() else {
            let error = "the line-up panel has no candidates: start `rowdyn serve SESSION --candidates FILE_OR_SESSION...`".to_owned();
            return Err(ApiError { status: 404, field: None, error });
        };
        if request.seats.len() > MAX_SEATS {
            return Err(ApiError::bad(
                "seats",
                format!("seats: {} names, more than any boat has (at most {MAX_SEATS})", request.seats.len()),
            ));
        }
        let mut answer = racing.evaluate(&request.seats, request.rate_spm, request.keep_timing).map_err(|e| match e {
            LineupError::Invalid { ref field, .. } => ApiError::bad(field.clone(), e.to_string()),
            e => ApiError { status: 422, field: None, error: e.to_string() },
        })?;
        // The command line's exit-0 rule, here per answer: never a non-finite number.
        if rowdyn::finite::check_finite(&answer).is_err() {
            answer.lineup = None;
            answer.problem = Some("the model gave a non-finite result for this line-up: no speed is predicted".to_owned());
        }
        Ok(answer)
    }
}

/// A line-up request's body.
///
/// # Errors
/// As [`parse_json`].
pub fn parse_lineup_request(body: &[u8]) -> Result<LineupRequest, ApiError> {
    parse_json(body, "{\"seats\": [\"Ada\", \"Bea\"], \"rate_spm\": 32}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_up_request_is_strict_json() {
        let r = parse_lineup_request(br#"{"seats": ["a", "b"]}"#).expect("parses");
        assert_eq!(r, LineupRequest { seats: vec!["a".to_owned(), "b".to_owned()], rate_spm: None, keep_timing: None });
        let r = parse_lineup_request(br#"{"seats": [], "rate_spm": 31.5, "keep_timing": true}"#).expect("parses");
        assert_eq!((r.rate_spm, r.keep_timing), (Some(31.5), Some(true)));
        for (body, says) in [
            (&br#"{"seats": ["a"], "rowers": 3}"#[..], "unknown field `rowers`"),
            (br#"{"seats": [1, 2]}"#, "seats[0]: invalid type"),
            (br#"{"rate_spm": 30}"#, "missing field `seats`"),
            (br#"["a", "b"]"#, "must be a JSON object"),
            (br#"{"seats": ["a"]"#, "EOF"),
        ] {
            let e = parse_lineup_request(body).expect_err("refused");
            assert_eq!(e.status, 400);
            assert!(e.error.contains(says), "{}: {}", String::from_utf8_lossy(body), e.error);
        }
    }
}
