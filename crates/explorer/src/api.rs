//! The JSON API of `rowdyn serve` (docs/cli.md, "`serve`: the explorer's HTTP API"): request
//! and answer types, the bounds on a request, and errors that name the field.

use rowdyn::dynamics::Seat;
use rowdyn::rigging::{ChangeBand, EnergyAudit, Infeasible, Limits, Mode, Param, RiggingChange};
use serde::{Deserialize, Serialize};

/// Largest request body accepted (bytes); larger ones get 413.
pub const MAX_BODY_BYTES: usize = 64 * 1024;

/// Largest change of one rigging parameter accepted (m): a sanity bound that
/// keeps every derived number finite; the model's own checks (thesis
/// appendix C) reject far smaller changes with a reason.
pub const MAX_CHANGE_M: f64 = 10.0;

/// `POST /api/evaluate` (and `POST /api/sweep-file`): a rigging what-if.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluateRequest {
    /// The rigging model (docs/model.md §7); omitted: the explorer's default.
    #[serde(default)]
    pub mode: Option<Mode>,
    /// Changes from the session's rigging, at most one per seat; seats not
    /// named are unchanged.
    #[serde(default)]
    pub changes: Vec<SeatChange>,
}

/// One rower's changes from the session's rigging (m); omitted fields are 0,
/// the two factors (docs/model.md §8, mode `Hydrodynamic`) 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeatChange {
    /// Seat number, 1 = bow.
    pub seat: Seat,
    /// `Δl_in`, oar length fixed.
    #[serde(default)]
    pub inboard_m: f64,
    /// Change of oar length, inboard fixed.
    #[serde(default)]
    pub oar_length_m: f64,
    /// Change of span (sculling) or spread (sweep); also read as `spread_m`.
    #[serde(default, alias = "spread_m")]
    pub span_m: f64,
    /// Foot-stretcher shift, + towards the bow.
    #[serde(default)]
    pub foot_stretcher_m: f64,
    /// Blade area as a factor of the session's (scales `C2`; 1 = as recorded).
    #[serde(default = "one")]
    pub blade_area: f64,
    /// Handle work per stroke as a factor of the session's (1 = as recorded).
    #[serde(default = "one")]
    pub power: f64,
}

fn one() -> f64 {
    1.0
}

impl SeatChange {
    /// The API key of a rigging parameter (`inboard_m`, …).
    pub fn key(param: Param) -> &'static str {
        match param {
            Param::Inboard => "inboard_m",
            Param::OarLength => "oar_length_m",
            Param::Span => "span_m",
            Param::FootStretcher => "foot_stretcher_m",
            Param::BladeArea => "blade_area",
            Param::Power => "power",
            // Technique, not rigging: not offered by the explorer, never changed by a request.
            Param::CatchShift => "catch_shift_ms",
        }
    }

    /// The library's change.
    pub fn rigging(&self) -> RiggingChange {
        RiggingChange {
            inboard_m: self.inboard_m,
            foot_stretcher_m: self.foot_stretcher_m,
            span_m: self.span_m,
            oar_length_m: self.oar_length_m,
            blade_area: self.blade_area,
            power: self.power,
            catch_shift_ms: 0.0,
        }
    }

    /// No change for `seat`.
    pub fn none(seat: Seat) -> SeatChange {
        SeatChange { seat, inboard_m: 0.0, oar_length_m: 0.0, span_m: 0.0, foot_stretcher_m: 0.0, blade_area: 1.0, power: 1.0 }
    }

    /// From the library's change.
    pub fn from_rigging(seat: Seat, change: &RiggingChange) -> SeatChange {
        SeatChange {
            seat,
            inboard_m: change.inboard_m,
            oar_length_m: change.oar_length_m,
            span_m: change.span_m,
            foot_stretcher_m: change.foot_stretcher_m,
            blade_area: change.blade_area,
            power: change.power,
        }
    }
}

/// A refused request: HTTP status and a message naming the field.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ApiError {
    /// HTTP status (4xx).
    #[serde(skip)]
    pub status: u16,
    /// The field at fault as a path into the request (`changes[0].inboard_m`), if one is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
    /// What is wrong, naming the field and the limit.
    pub error: String,
}

impl ApiError {
    /// 400 for `field`.
    pub fn bad(field: impl Into<String>, error: impl Into<String>) -> ApiError {
        ApiError { status: 400, field: Some(field.into()), error: error.into() }
    }
}

impl std::fmt::Display for ApiError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.error)
    }
}

impl std::error::Error for ApiError {}

/// Parses a request body: strict JSON, unknown fields refused, errors name
/// the path of the field (`changes[1].seat: invalid type: …`) with the line
/// and column.
///
/// # Errors
///
/// 400 with the field for malformed JSON, a wrong type, an unknown field or
/// mode, trailing characters; 413 for a body over [`MAX_BODY_BYTES`].
pub fn parse_request(body: &[u8]) -> Result<EvaluateRequest, ApiError> {
    parse_json(body, "{\"changes\": [{\"seat\": 1, \"inboard_m\": 0.02}]}")
}

/// Parses a request body of type `T` as [`parse_request`] does; `example`
/// is a valid body, shown when the body is no JSON object.
///
/// # Errors
///
/// As [`parse_request`].
pub fn parse_json<T: serde::de::DeserializeOwned>(body: &[u8], example: &str) -> Result<T, ApiError> {
    if body.len() > MAX_BODY_BYTES {
        return Err(ApiError {
            status: 413,
            field: None,
            error: format!("the request body has {} bytes, more than the limit of {MAX_BODY_BYTES}", body.len()),
        });
    }
    // serde would also take a struct from an array (`[]` as the default
    // request): only an object is a request.
    if body.iter().find(|b| !b.is_ascii_whitespace()) != Some(&b'{') {
        return Err(ApiError { status: 400, field: None, error: format!("the request body must be a JSON object such as {example}") });
    }
    let mut json = serde_json::Deserializer::from_slice(body);
    let parsed: Result<T, _> = serde_path_to_error::deserialize(&mut json);
    let request = parsed.map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let field = if path == "." { None } else { Some(path.clone()) };
        let error = match &field {
            Some(f) => format!("{f}: {inner}"),
            None => format!("the request body is not a valid request: {inner}"),
        };
        ApiError { status: 400, field, error }
    })?;
    json.end().map_err(|e| ApiError {
        status: 400,
        field: None,
        error: format!("the request body has more after the JSON object: {e}"),
    })?;
    Ok(request)
}

/// An answer as the JSON the API sends.
///
/// # Errors
///
/// 500 if it cannot be encoded (it always can: no maps with non-string keys).
pub fn encode(answer: &EvaluateResponse) -> Result<Vec<u8>, ApiError> {
    serde_json::to_vec(answer).map_err(|e| ApiError { status: 500, field: None, error: format!("encoding the answer: {e}") })
}

/// `GET /api/session`: what the page needs to draw the crew and its sliders.
#[derive(Debug, Clone, Serialize)]
pub struct SessionInfo {
    /// The session's name.
    pub name: String,
    /// The session manifest (absolute path).
    pub session: String,
    /// The hull.
    pub boat: BoatInfo,
    /// The rowers, bow first, with their session rigging.
    pub rowers: Vec<RowerInfo>,
    /// Samples per averaged stroke `M`.
    pub samples: usize,
    /// Sample interval of the averaged stroke (s).
    pub dt_s: f64,
    /// Stroke period `T = M·dt` (s).
    pub period_s: f64,
    /// Stroke rate (strokes/min).
    pub rate_spm: f64,
    /// Where the baseline's rower motion comes from: `forces` (foot-force
    /// sensors, calibrated) or `crew` (gate sensors only: the crew's motion
    /// from the boat, docs/model.md §5).
    pub rower_motion: &'static str,
    /// The foot-force calibration the baseline uses.
    pub calibration: CalibrationInfo,
    /// The calibrated `m_sys` baseline's mean speed (m/s).
    pub baseline_mean_speed_mps: f64,
    /// The band of the session's mean speed where it is estimated (or
    /// measured with a stated uncertainty), of the default mode's model;
    /// every answer then carries its change's band. `null` otherwise.
    pub speed_band: Option<SpeedBandInfo>,
    /// The rigging modes the explorer answers in.
    pub modes: Vec<Mode>,
    /// The mode used when a request names none.
    pub default_mode: Mode,
    /// The rigging parameters a change can carry, with slider ranges.
    pub parameters: Vec<ParameterInfo>,
    /// The limits of the validity checks.
    pub limits: Limits,
    /// Request bounds.
    pub max_body_bytes: usize,
    /// Largest change of one parameter a request may carry (m).
    pub max_change_m: f64,
}

/// The band of the session's mean speed (docs/model.md §9).
#[derive(Debug, Clone, Serialize)]
pub struct SpeedBandInfo {
    /// Its low end (m/s); `null` when `skipped`.
    pub low_mps: Option<f64>,
    /// Its high end (m/s); `null` when `skipped`.
    pub high_mps: Option<f64>,
    /// Why no change can be re-solved at the band's ends, if so.
    pub skipped: Option<String>,
}

/// The hull, for the schematic.
#[derive(Debug, Clone, Serialize)]
pub struct BoatInfo {
    /// Boat class as written, e.g. `2x`.
    pub class: String,
    /// Sculling (two oars per rower) or sweep.
    pub sculling: bool,
    /// Hull length (m).
    pub length_m: f64,
    /// Hull width at the riggers the checks use (m).
    pub hull_width_m: f64,
}

/// One rower and her session rigging.
#[derive(Debug, Clone, Serialize)]
pub struct RowerInfo {
    /// Seat, 1 = bow.
    pub seat: Seat,
    /// Name.
    pub name: String,
    /// Body mass (kg).
    pub mass_kg: f64,
    /// `Port` or `Starboard` for a sweep rower; absent for a sculler.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub side: Option<&'static str>,
    /// Inboard `l_in` (m).
    pub inboard_m: f64,
    /// Oar length (m).
    pub oar_length_m: f64,
    /// Span (sculling) or spread (sweep) (m).
    pub span_m: f64,
    /// A sweep rower's spread (m): `span_m` by the name rowers use; absent for a sculler.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spread_m: Option<f64>,
    /// Foot-stretcher position as recorded (m, + towards the bow).
    pub foot_stretcher_m: f64,
    /// Handle tip to handle centre (m).
    pub handle_center_m: f64,
    /// Blade tip to blade centre (m).
    pub blade_center_m: f64,
}

/// The foot-force correction of the baseline.
#[derive(Debug, Clone, Serialize)]
pub struct CalibrationInfo {
    /// `balanced` (what `rowdyn sweep` uses for `calibrate: true`), or `none`
    /// for a gate-only crew (gains 1, offsets 0: nothing to calibrate).
    pub objective: &'static str,
    /// Gain per rower, bow first.
    pub gain: Vec<f64>,
    /// Offset per rower (N).
    pub offset_n: Vec<f64>,
}

/// A rigging parameter of a change.
#[derive(Debug, Clone, Serialize)]
pub struct ParameterInfo {
    /// The key in a change (`inboard_m`).
    pub key: &'static str,
    /// The sweep-file name (`Inboard`).
    pub param: Param,
    /// For people.
    pub label: &'static str,
    /// `m` for a length, `factor` for a factor of the session's value
    /// (`blade_area`, `power`): then the range and step are changes of the
    /// factor from 1.
    pub unit: &'static str,
    /// Slider range of the change (m); the numeric field takes any value.
    pub min_change_m: f64,
    /// Upper end of the slider (m).
    pub max_change_m: f64,
    /// Slider step (m).
    pub step_m: f64,
}

/// `POST /api/evaluate`: the crew under the changed rigging.
#[derive(Debug, Clone, Serialize)]
pub struct EvaluateResponse {
    /// The mode evaluated in.
    pub mode: Mode,
    /// Whether the set-up can be rowed; if not, `reasons` says why and no
    /// speed, work or curves are given.
    pub feasible: bool,
    /// Mean boat speed over the stroke (m/s).
    pub mean_speed_mps: Option<f64>,
    /// The same mode's mean speed with no change (m/s): what the changes
    /// are measured from.
    pub baseline_mean_speed_mps: Option<f64>,
    /// `mean_speed_mps − baseline_mean_speed_mps` (m/s).
    pub mean_speed_change_mps: Option<f64>,
    /// Where the session's mean speed is estimated: the change re-solved at
    /// the speed band's ends, `{low_mps, high_mps}` (m/s, the central value
    /// within); `null` without a band or where an end cannot row the change.
    pub mean_speed_change_band: Option<ChangeBand>,
    /// Whether the band leaves the change's sign known (`false`: "not
    /// resolved", the band spans zero); `null` without a band.
    pub resolved: Option<bool>,
    /// Handle work per stroke per rower, bow first (J).
    pub handle_work_j: Option<Vec<f64>>,
    /// Its change from the same mode with no change (J).
    pub handle_work_change_j: Option<Vec<f64>>,
    /// The start speed used (m/s).
    pub v_init_mps: Option<f64>,
    /// `|v'(T) − v'(0)|` (m/s).
    pub periodic_residual_mps: Option<f64>,
    /// Boat speed through the stroke (m/s), `M + 1` samples from the catch.
    pub boat_velocity_mps: Option<Vec<f64>>,
    /// Per rower, bow first: angles, forces and scalars.
    pub rowers: Vec<RowerCurves>,
    /// Every validity limit crossed and why the set-up cannot be rowed.
    pub reasons: Vec<Reason>,
    /// The changes as understood: one per rower, bow first, zeros included.
    pub changes: Vec<SeatChange>,
    /// The energy audit per stroke (docs/model.md §8) of a feasible set-up: in
    /// `Hydrodynamic` its closure is the solver's tolerance; in the other
    /// modes the implied slip and the blade-law ratio say whether the water
    /// could deliver it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub audit: Option<EnergyAudit>,
}

/// One rower's curves under the changed rigging.
#[derive(Debug, Clone, Serialize)]
pub struct RowerCurves {
    /// Seat.
    pub seat: Seat,
    /// Oar angle `θ'` (rad), `M` samples from the catch.
    pub angle_rad: Vec<f64>,
    /// One oar's handle force ⊥ the oar `F_handle,v'` (N): the force–angle curve.
    pub handle_force_n: Vec<f64>,
    /// Handle work per stroke (J).
    pub work_j: f64,
    /// Peak handle power (W).
    pub peak_power_w: f64,
    /// Catch angle (rad).
    pub catch_rad: f64,
    /// Finish angle (rad).
    pub finish_rad: f64,
    /// Sample index of the finish (the end of the drive).
    pub finish_index: usize,
    /// Handle-force scale `s_i` (1 but in `PowerConstrained`).
    pub force_scale: f64,
}

/// A crossed validity limit or another reason a set-up cannot be rowed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reason {
    /// The rowers it concerns (two for neighbouring rowers; none for the crew).
    pub seats: Vec<Seat>,
    /// The change key where the page shows it (`inboard_m`, …), if one is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub field: Option<&'static str>,
    /// The parameter or derived quantity that failed, as the model names it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parameter: Option<String>,
    /// Its value after the change.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// The limit it crossed, in words with the number.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub limit: Option<String>,
    /// The whole message (rower, parameter, value, limit).
    pub message: String,
}

impl Reason {
    /// The model's reason, placed at the field it concerns.
    pub fn from_infeasible(e: &Infeasible) -> Reason {
        let message = e.to_string();
        let (seats, field, parameter, value, limit) = match e {
            Infeasible::Invalid { seat, parameter, value, limit } => {
                (vec![*seat], field_of(parameter), Some(parameter.clone()), Some(*value), Some(limit.clone()))
            }
            Infeasible::HandleOutOfReach { seat, ratio, .. } => (
                vec![*seat],
                None,
                Some("handle reach |u_handle'/l_in*'|".to_owned()),
                Some(*ratio),
                Some("must not exceed 1: the oar cannot follow the handle path".to_owned()),
            ),
            Infeasible::SpacesOverlap { bow_seat, stern_seat, closing_m, limit_m, .. } => (
                vec![*bow_seat, *stern_seat],
                Some("foot_stretcher_m"),
                Some("closing of the space between neighbours".to_owned()),
                Some(*closing_m),
                Some(format!("must not exceed the {limit_m} m clearance")),
            ),
            Infeasible::NoHandleWork { seat, work_j, baseline_work_j } => (
                vec![*seat],
                None,
                Some("handle work".to_owned()),
                Some(*work_j),
                Some(format!("must be positive to be scaled to the baseline's {baseline_work_j:.3} J")),
            ),
            Infeasible::InvalidFactor { seat, parameter, value, limit } => {
                (vec![*seat], field_of(parameter), Some(parameter.clone()), Some(*value), Some(limit.clone()))
            }
            Infeasible::NotPeriodic { residual_mps, .. } => (
                Vec::new(),
                None,
                Some("periodic steady state |v(T) − v(0)|".to_owned()),
                Some(*residual_mps),
                Some("no periodic solution found".to_owned()),
            ),
            _ => (Vec::new(), None, None, None, None),
        };
        // JSON has no NaN or infinity: a non-finite value is left out, the message keeps it.
        let value = value.filter(|v| v.is_finite());
        Reason { seats, field, parameter, value, limit, message }
    }
}

/// The change key of a parameter name in the model's checks.
fn field_of(parameter: &str) -> Option<&'static str> {
    match parameter {
        "inboard" => Some("inboard_m"),
        "oar_length" => Some("oar_length_m"),
        "foot_stretcher" => Some("foot_stretcher_m"),
        "blade_area" => Some("blade_area"),
        "power" => Some("power"),
        "span" | "spread" | "2·spread" | "handle overlap 2·inboard − span" => Some("span_m"),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn omitted_fields_are_zero_and_mode_optional() {
        let r = parse_request(br#"{"changes": [{"seat": 1, "inboard_m": 0.02}]}"#).expect("parses");
        assert_eq!(r.mode, None);
        assert_eq!(r.changes, vec![SeatChange { inboard_m: 0.02, ..SeatChange::none(Seat::BOW) }]);
        let r = parse_request(br#"{"mode": "PeriodicDrag"}"#).expect("parses");
        assert_eq!(r.mode, Some(Mode::PeriodicDrag));
        assert!(r.changes.is_empty());
    }

    #[test]
    fn errors_name_the_field() {
        let cases: [(&[u8], &str, &str); 8] = [
            (br#"{"changes": [{"seat": 1, "inboard": 0.02}]}"#, "changes[0]", "unknown field `inboard`"),
            (br#"{"changes": [{"seat": 1}, {"seat": "/etc/passwd"}]}"#, "changes[1].seat", "invalid type"),
            (br#"{"mode": "../../etc/passwd"}"#, "mode", "unknown variant"),
            (br#"{"changes": [{"seat": 1, "span_m": NaN}]}"#, "changes[0].span_m", "expected value"),
            (br#"{"changes": [{"seat": 1, "span_m": 1e999}]}"#, "changes[0].span_m", "number out of range"),
            (br#"{"changes": [{"seat": -1}]}"#, "changes[0].seat", "invalid value"),
            (br#"{"rowers": 1000000000}"#, "rowers", "unknown field `rowers`"),
            (br#"{"changes": [{"inboard_m": 0.01}]}"#, "changes[0]", "missing field `seat`"),
        ];
        for (body, field, text) in cases {
            let e = parse_request(body).expect_err("refused");
            assert_eq!(e.status, 400);
            assert!(e.error.starts_with(field) && e.error.contains(text), "{}: {}", String::from_utf8_lossy(body), e.error);
        }
    }

    #[test]
    fn malformed_and_trailing_json_are_refused() {
        for body in [&b"{\"changes\": ["[..], b"", b"[]", b"{} {}", b"null", b"\xff\xfe"] {
            let e = parse_request(body).expect_err("refused");
            assert_eq!(e.status, 400, "{}", e.error);
            assert!(!e.error.is_empty());
        }
        let big = vec![b' '; MAX_BODY_BYTES + 1];
        assert_eq!(parse_request(&big).expect_err("too big").status, 413);
    }

    #[test]
    fn every_check_of_the_model_is_placed_at_its_field() {
        for (parameter, field) in [
            ("inboard", "inboard_m"),
            ("oar_length", "oar_length_m"),
            ("span", "span_m"),
            ("2·spread", "span_m"),
            ("handle overlap 2·inboard − span", "span_m"),
            ("foot_stretcher", "foot_stretcher_m"),
        ] {
            let two = Seat::new(2).expect("seat 2");
            let e = Infeasible::Invalid { seat: two, parameter: parameter.to_owned(), value: 1.0, limit: "x".to_owned() };
            let r = Reason::from_infeasible(&e);
            assert_eq!(r.field, Some(field), "{parameter}");
            assert_eq!(r.seats, vec![two]);
            assert!(r.message.contains("rower 2"));
        }
    }
}
