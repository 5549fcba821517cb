//! The loaded session behind `rowdyn serve`: opened, analysed and
//! calibrated once through the facade, one rigging model per mode, and the
//! what-ifs answered by the library's own [`RiggingModel::evaluate`] (no
//! second implementation of the physics).

use std::path::{Path, PathBuf};

use rowdyn::dynamics::{BladeLaw, CrewModel, FootCorrection, RowerMotionMethod, Seat, Side};
use rowdyn::rigging::{AxisSpec, CrewChange, Mode, Outcome, Param, RiggingError, RiggingModel, RiggingOptions, SweepSpec};
use rowdyn::{OpenOptions, Session};

use crate::api::{
    ApiError, BoatInfo, CalibrationInfo, EvaluateRequest, EvaluateResponse, ParameterInfo, Reason, RowerCurves, RowerInfo, SeatChange,
    SessionInfo, SpeedBandInfo, MAX_BODY_BYTES, MAX_CHANGE_M,
};
use crate::ExplorerError;

/// Every rigging mode the library has, in the order the page lists them:
/// the default ([`Mode::default`], `Hydrodynamic`, docs/model.md §8) first,
/// then the §7 modes, which the page and the API give only when asked for.
/// `Hydrodynamic` is offered when the session's blades can be fitted (it
/// needs the boat speed); the others always are.
pub const MODES: [Mode; 4] = [Mode::Hydrodynamic, Mode::ForceConstrained, Mode::PowerConstrained, Mode::PeriodicDrag];

/// The mode the session's baseline is prepared (calibrated and checked) in
/// first, which every session can build; a request that names no mode gets
/// [`Mode::default`] when the session offers it.
pub const BASELINE_MODE: Mode = Mode::ForceConstrained;

/// Slider ranges of the changes: ±10 cm of inboard, oar length and span,
/// ±10 cm of foot-stretcher, in mm steps; ±20 % of blade area and ±10 % of
/// power (factors, in 0.1 % steps). The numeric fields take any value.
const PARAMETERS: [(Param, &str, f64, f64); 6] = [
    (Param::Inboard, "inboard", -0.10, 0.10),
    (Param::OarLength, "oar length", -0.10, 0.10),
    (Param::Span, "span / spread", -0.10, 0.10),
    (Param::FootStretcher, "foot-stretcher", -0.10, 0.10),
    (Param::BladeArea, "blade area", -0.20, 0.20),
    (Param::Power, "power", -0.10, 0.10),
];

/// One rigging model and its no-change outcome.
struct ModeModel {
    mode: Mode,
    rigging: RiggingModel,
    /// `None` when the mode has no baseline on this session (e.g. no
    /// periodic state): then no changes from the baseline are given.
    baseline: Option<Outcome>,
}

/// A session loaded, analysed and calibrated once, answering rigging what-ifs.
pub struct Explorer {
    session_path: PathBuf,
    model: CrewModel,
    correction: FootCorrection,
    models: Vec<ModeModel>,
    /// The mode of a request that names none: [`Mode::default`] when offered.
    default_mode: Mode,
    info: SessionInfo,
    session_json: Vec<u8>,
    notes: Vec<String>,
    /// The line-up panel's candidates (`rowdyn serve --candidates`), if given.
    seat_racing: Option<rowdyn::SeatRacing>,
}

/// The options of a mode's rigging model, as a sweep file in that mode gives them.
fn options(mode: Mode) -> RiggingOptions {
    RiggingOptions { mode, ..RiggingOptions::default() }
}

impl Explorer {
    /// Opens `session`, builds the crew model on its averaged stroke,
    /// calibrates the foot forces (the balanced objective, as `rowdyn sweep`
    /// does for `calibrate: true`, through the same code) and one rigging
    /// model per mode. A crew with gate sensors only has nothing to
    /// calibrate: every mode then takes the rowers' motion from the `crew`
    /// method, as `rowdyn sweep` does.
    ///
    /// # Errors
    ///
    /// The session cannot be read or modelled (file, line, field, rower), the
    /// calibration fails, or the session's own rigging fails a check.
    pub fn open(session: &Path) -> Result<Explorer, ExplorerError> {
        let session_path = std::fs::canonicalize(session).map_err(|source| ExplorerError::Open { path: session.to_owned(), source })?;
        let session = Session::open(&session_path, &OpenOptions::default())?;
        // The baseline is prepared in the thesis' mode, which every session
        // can build (the default needs the boat speed); every mode is then
        // built on that one baseline, its rower motion included.
        let prepared = session.prepare_rigging(options(BASELINE_MODE), true)?;
        let mut notes = prepared.notes.clone();
        let mut models = Vec::with_capacity(MODES.len());
        for mode in MODES {
            let rigging = if mode == BASELINE_MODE {
                prepared.rigging.clone()
            } else {
                match session.rigging_like(&prepared, options(mode)) {
                    Ok(r) => r,
                    // Said, not hidden: the page lists the modes it has.
                    Err(e) if mode == Mode::Hydrodynamic => {
                        notes.push(format!("{}: mode Hydrodynamic is not offered: {e}", session_path.display()));
                        continue;
                    }
                    Err(source) => return Err(ExplorerError::Mode { path: session_path, mode, source: Box::new(source) }),
                }
            };
            let baseline = rigging.evaluate(&CrewChange::none()).ok();
            models.push(ModeModel { mode, rigging, baseline });
        }
        let default_mode = if models.iter().any(|m| m.mode == Mode::default()) {
            Mode::default()
        } else {
            let first = models.first().map_or(BASELINE_MODE, |m| m.mode);
            notes.push(format!(
                "{}: the page starts in mode {} (the default, {}, is not offered on this session)",
                session_path.display(),
                first.name(),
                Mode::default().name()
            ));
            first
        };
        let (correction, rower_motion) = (prepared.correction, prepared.rower_motion);
        let model = session.model()?.clone();
        let info = session_info(session.name().to_owned(), &session_path, &model, &correction, rower_motion, &models, default_mode);
        let session_json = serde_json::to_vec(&info).map_err(ExplorerError::Encode)?;
        Ok(Explorer { session_path, model, correction, models, default_mode, info, session_json, notes, seat_racing: None })
    }

    /// The explorer with a line-up panel on `racing`'s candidates
    /// (`GET`/`POST /api/lineup`); their sessions' notes join
    /// [`Explorer::notes`].
    pub fn with_seat_racing(mut self, racing: rowdyn::SeatRacing) -> Explorer {
        self.notes.extend(racing.notes().iter().cloned());
        self.seat_racing = Some(racing);
        self
    }

    /// The line-up panel's candidates, if the explorer has them.
    pub fn seat_racing(&self) -> Option<&rowdyn::SeatRacing> {
        self.seat_racing.as_ref()
    }

    /// What a user should know about the session (its baseline's notes, a
    /// mode not offered and why, the mode the page starts in).
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// The session manifest (absolute path).
    pub fn session_path(&self) -> &Path {
        &self.session_path
    }

    /// The crew model of the averaged stroke.
    pub fn crew_model(&self) -> &CrewModel {
        &self.model
    }

    /// The foot-force correction the baseline uses.
    pub fn correction(&self) -> &FootCorrection {
        &self.correction
    }

    /// What `GET /api/session` answers.
    pub fn info(&self) -> &SessionInfo {
        &self.info
    }

    /// [`Explorer::info`] as JSON, encoded once.
    pub fn session_json(&self) -> &[u8] {
        &self.session_json
    }

    /// The rigging model of `mode`, if the explorer has it.
    pub fn rigging(&self, mode: Mode) -> Option<&RiggingModel> {
        self.models.iter().find(|m| m.mode == mode).map(|m| &m.rigging)
    }

    /// The mode and the library's changes (one per rower, bow first) a
    /// request asks for.
    ///
    /// # Errors
    ///
    /// 400 naming the field: more changes than rowers, an unknown or
    /// repeated seat, a non-finite change or one beyond ±[`MAX_CHANGE_M`].
    pub fn changes(&self, request: &EvaluateRequest) -> Result<(Mode, CrewChange), ApiError> {
        let mode = request.mode.unwrap_or(self.default_mode);
        if self.rigging(mode).is_none() {
            return Err(ApiError::bad("mode", format!("mode: `{}` is not offered by this explorer", mode.name())));
        }
        let seats = self.model.crew.seats();
        if request.changes.len() > seats.len() {
            return Err(ApiError::bad(
                "changes",
                format!(
                    "changes: {} entries, but the crew has {} rowers (at most one change per seat)",
                    request.changes.len(),
                    seats.len()
                ),
            ));
        }
        let mut changes = CrewChange::none();
        for (k, c) in request.changes.iter().enumerate() {
            if !seats.contains(&c.seat) {
                return Err(ApiError::bad(
                    format!("changes[{k}].seat"),
                    format!("changes[{k}].seat: no seat {} in this crew (seats {})", c.seat, list(&seats)),
                ));
            }
            let change = c.rigging();
            for p in Param::ALL {
                let v = change.get(p);
                let key = SeatChange::key(p);
                if p.is_factor() {
                    // The model refuses a factor ≤ 0 with its reason; this bounds the rest.
                    if !v.is_finite() || v.abs() > MAX_FACTOR {
                        return Err(ApiError::bad(
                            format!("changes[{k}].{key}"),
                            format!("changes[{k}].{key} = {v}: a factor must be finite and within ±{MAX_FACTOR}"),
                        ));
                    }
                } else if !v.is_finite() || v.abs() > MAX_CHANGE_M {
                    return Err(ApiError::bad(
                        format!("changes[{k}].{key}"),
                        format!("changes[{k}].{key} = {v}: a change must be finite and within ±{MAX_CHANGE_M} m"),
                    ));
                }
            }
            if changes.insert(c.seat, change).is_some() {
                return Err(ApiError::bad(format!("changes[{k}].seat"), format!("changes[{k}].seat: seat {} is changed twice", c.seat)));
            }
        }
        Ok((mode, changes))
    }

    /// Answers `POST /api/evaluate`: the library's evaluation of the
    /// request's changes, every validity limit crossed, and the changes from
    /// the same mode with no change.
    ///
    /// # Errors
    ///
    /// As [`Explorer::changes`].
    pub fn evaluate(&self, request: &EvaluateRequest) -> Result<EvaluateResponse, ApiError> {
        let (mode, changes) = self.changes(request)?;
        let m = self.models.iter().find(|m| m.mode == mode).ok_or_else(|| ApiError::bad("mode", "mode: not offered"))?;
        let understood = self.model.crew.seats().into_iter().map(|s| SeatChange::from_rigging(s, &changes.get(s))).collect();
        // Seats were checked above; an unknown one here would be a bug, reported as such.
        let unknown = |e: RiggingError| ApiError { status: 500, field: None, error: format!("evaluating the changes: {e}") };
        let mut failed = m.rigging.violations(&changes).map_err(unknown)?;
        let outcome = match m.rigging.evaluate(&changes) {
            Ok(o) if failed.is_empty() => Some(o),
            Ok(_) => None,
            Err(RiggingError::Infeasible(e)) => {
                if !failed.contains(&e) {
                    failed.push(e);
                }
                None
            }
            Err(e) => return Err(unknown(e)),
        };
        let mut reasons: Vec<Reason> = failed.iter().map(Reason::from_infeasible).collect();
        let base_speed = m.baseline.as_ref().map(|b| b.mean_speed_mps);
        let infeasible = |reasons, changes| EvaluateResponse {
            mode,
            feasible: false,
            mean_speed_mps: None,
            baseline_mean_speed_mps: base_speed,
            mean_speed_change_mps: None,
            mean_speed_change_band: None,
            resolved: None,
            handle_work_j: None,
            handle_work_change_j: None,
            v_init_mps: None,
            periodic_residual_mps: None,
            boat_velocity_mps: None,
            rowers: Vec::new(),
            reasons,
            changes,
            audit: None,
        };
        let Some(o) = outcome else {
            return Ok(infeasible(reasons, understood));
        };
        let mut answer = feasible(mode, o, m.baseline.as_ref(), understood.clone());
        // Where the speed is estimated, the change at the band's ends (docs/model.md §9).
        answer.mean_speed_change_band = m.rigging.change_band(&changes);
        answer.resolved = answer.mean_speed_change_band.map(|b| b.resolved());
        // The command line's exit-0 rule, here per answer: never a non-finite number.
        if rowdyn::finite::check_finite(&answer).is_err() {
            reasons.push(Reason {
                seats: Vec::new(),
                field: None,
                parameter: None,
                value: None,
                limit: None,
                message: "the model gave a non-finite result for this set-up".to_owned(),
            });
            return Ok(infeasible(reasons, understood));
        }
        Ok(answer)
    }

    /// Answers `POST /api/sweep-file`: the request's rigging as a
    /// `Sweep(...)` file (docs/formats.md) that `rowdyn sweep` runs as one
    /// configuration: every rower's every parameter as a one-value axis,
    /// the session by its absolute path, `calibrate: true`, the mode.
    ///
    /// # Errors
    ///
    /// As [`Explorer::changes`].
    pub fn sweep_file(&self, request: &EvaluateRequest) -> Result<String, ApiError> {
        let (mode, changes) = self.changes(request)?;
        let crew = &self.model.crew;
        let mut comments = vec![
            format!("Rigging saved by `rowdyn serve` from {} ({} mode).", self.info.name, mode.name()),
            "Changes from the session's rigging (m); run it with `rowdyn sweep THIS_FILE.ron`.".to_owned(),
        ];
        let mut grid = Vec::new();
        for r in &crew.rowers {
            let c = changes.get(r.seat);
            comments.push(format!(
                "  seat {} ({}): inboard {:.3} m, oar {:.3} m, {} {:.3} m, foot-stretcher {:+.3} m",
                r.seat,
                r.name.replace(['\n', '\r'], " "),
                r.rigging.inboard_m + c.inboard_m,
                crew.oar_length_m(r) + c.oar_length_m,
                if r.side.is_some() { "spread" } else { "span" },
                r.rigging.span_m + c.span_m,
                r.rigging.foot_stretcher_m + c.foot_stretcher_m,
            ));
            let axis =
                |param| AxisSpec { rower: r.seat.into(), param, from: None, to: None, steps: None, values: Some(vec![c.get(param)]) };
            grid.extend([Param::Inboard, Param::OarLength, Param::Span, Param::FootStretcher].map(axis));
            // The factors where they change something (the §7 modes refuse them otherwise).
            grid.extend([Param::BladeArea, Param::Power].into_iter().filter(|p| (c.get(*p) - 1.0).abs() > 1e-12).map(axis));
        }
        let spec = SweepSpec {
            session: self.session_path.clone(),
            calibrate: true,
            grid,
            mode,
            thesis_5_3: false,
            blade_law: BladeLaw::default(),
            max_configurations: None,
        };
        sweep_text(&spec, &comments)
    }
}

/// A sweep file's text (docs/formats.md) under `comments`, written by
/// [`SweepSpec::to_ron`], the counterpart of the reader `rowdyn sweep` uses.
fn sweep_text(spec: &SweepSpec, comments: &[String]) -> Result<String, ApiError> {
    let body = spec.to_ron().map_err(|e| ApiError { status: 500, field: None, error: format!("writing the sweep file: {e}") })?;
    let mut out: String = comments.iter().map(|line| format!("// {line}\n")).collect();
    out.push_str(&body);
    out.push('\n');
    Ok(out)
}

/// Largest factor (blade area, power) a request may carry.
const MAX_FACTOR: f64 = 10.0;

/// The answer of a feasible set-up: its curves and scalars, and their
/// changes from the same mode with no change.
fn feasible(mode: Mode, o: Outcome, base: Option<&Outcome>, changes: Vec<SeatChange>) -> EvaluateResponse {
    let base_speed = base.map(|b| b.mean_speed_mps);
    let work: Vec<f64> = o.rowers.iter().map(|r| r.work_j).collect();
    let work_change = base.map(|b| work.iter().zip(&b.rowers).map(|(w, r)| w - r.work_j).collect());
    let rowers = o
        .rowers
        .into_iter()
        .map(|r| {
            let finish_index = rowdyn::signal::find_finish(&r.angle_rad, 0, r.angle_rad.len());
            RowerCurves {
                seat: r.seat,
                angle_rad: r.angle_rad,
                handle_force_n: r.handle_force_n,
                work_j: r.work_j,
                peak_power_w: r.peak_power_w,
                catch_rad: r.catch_rad,
                finish_rad: r.finish_rad,
                finish_index,
                force_scale: r.force_scale,
            }
        })
        .collect();
    EvaluateResponse {
        mode,
        feasible: true,
        mean_speed_mps: Some(o.mean_speed_mps),
        baseline_mean_speed_mps: base_speed,
        mean_speed_change_mps: base_speed.map(|b| o.mean_speed_mps - b),
        mean_speed_change_band: None,
        resolved: None,
        handle_work_j: Some(work),
        handle_work_change_j: work_change,
        v_init_mps: Some(o.v_init_mps),
        periodic_residual_mps: Some(o.periodic_residual_mps),
        boat_velocity_mps: Some(o.boat_velocity),
        rowers,
        reasons: Vec::new(),
        changes,
        audit: Some(o.audit),
    }
}

/// The speed band of the default mode's model, as the session's page shows it.
fn speed_band(models: &[ModeModel], default_mode: Mode) -> Option<SpeedBandInfo> {
    let m = models.iter().find(|m| m.mode == default_mode).or(models.first())?;
    Some(match m.rigging.speed_band()? {
        Ok(band) => SpeedBandInfo { low_mps: Some(band.low_mps), high_mps: Some(band.high_mps), skipped: None },
        Err(why) => SpeedBandInfo { low_mps: None, high_mps: None, skipped: Some(why.to_owned()) },
    })
}

fn list(seats: &[Seat]) -> String {
    seats.iter().map(ToString::to_string).collect::<Vec<_>>().join(", ")
}

fn session_info(
    name: String,
    path: &Path,
    model: &CrewModel,
    correction: &FootCorrection,
    rower_motion: RowerMotionMethod,
    models: &[ModeModel],
    default_mode: Mode,
) -> SessionInfo {
    let gates_only = rower_motion == RowerMotionMethod::Crew;
    let rigging = &models[0].rigging;
    let crew = &model.crew;
    let dt_s = model.dt_s();
    let samples = model.samples();
    let period_s = dt_s * samples as f64;
    let limits = rigging.options().limits.clone();
    let hull_width_m = limits.hull_width_m.or(crew.boat.width_m).unwrap_or(0.40);
    let class = &crew.boat.class;
    SessionInfo {
        name,
        session: path.to_string_lossy().into_owned(),
        boat: BoatInfo {
            class: format!(
                "{}{}{}",
                class.rowers,
                if class.sculling { "x" } else { "" },
                match (class.sculling, class.coxed) {
                    (_, true) => "+",
                    (true, false) => "",
                    (false, false) => "-",
                }
            ),
            sculling: class.sculling,
            length_m: crew.boat.length_m,
            hull_width_m,
        },
        rowers: crew
            .rowers
            .iter()
            .map(|r| RowerInfo {
                seat: r.seat,
                name: r.name.clone(),
                mass_kg: r.mass_kg,
                side: r.side.map(|s| match s {
                    Side::Port => "Port",
                    Side::Starboard => "Starboard",
                }),
                inboard_m: r.rigging.inboard_m,
                oar_length_m: crew.oar_length_m(r),
                span_m: r.rigging.span_m,
                spread_m: r.side.map(|_| r.rigging.span_m),
                foot_stretcher_m: r.rigging.foot_stretcher_m,
                handle_center_m: crew.oar.handle_center_m,
                blade_center_m: crew.oar.blade_center_m,
            })
            .collect(),
        samples,
        dt_s,
        period_s,
        rate_spm: 60.0 / period_s,
        rower_motion: if gates_only { "crew" } else { "forces" },
        calibration: CalibrationInfo {
            // A gate-only crew has no foot-force sensors to calibrate.
            objective: if gates_only { "none" } else { "balanced" },
            gain: correction.rowers().iter().map(|r| r.gain).collect(),
            offset_n: correction.rowers().iter().map(|r| r.offset_n).collect(),
        },
        baseline_mean_speed_mps: rigging.baseline_mean_speed_mps(),
        speed_band: speed_band(models, default_mode),
        modes: models.iter().map(|m| m.mode).collect(),
        default_mode,
        parameters: PARAMETERS
            .iter()
            .map(|(param, label, lo, hi)| ParameterInfo {
                key: SeatChange::key(*param),
                param: *param,
                label,
                unit: if param.is_factor() { "factor" } else { "m" },
                min_change_m: *lo,
                max_change_m: *hi,
                step_m: 0.001,
            })
            .collect(),
        limits,
        max_body_bytes: MAX_BODY_BYTES,
        max_change_m: MAX_CHANGE_M,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_saved_sweep_reads_back_as_the_same_sweep() {
        let seat = Seat::new(2).expect("seat 2");
        let axis = |param, v| AxisSpec { rower: seat.into(), param, from: None, to: None, steps: None, values: Some(vec![v]) };
        let spec = SweepSpec {
            session: PathBuf::from("/data/a \"b\".ron"),
            calibrate: true,
            grid: vec![axis(Param::Inboard, 0.02), axis(Param::Power, 1.03)],
            mode: Mode::PeriodicDrag,
            thesis_5_3: false,
            blade_law: BladeLaw::default(),
            max_configurations: None,
        };
        let text = sweep_text(&spec, &["saved".to_owned()]).expect("text");
        assert!(text.starts_with("// saved\n") && text.contains("Axis(rower: 2, param: Inboard, values: [0.02])"), "{text}");
        let back: SweepSpec = rowdyn::session::parse_ron(Path::new("saved.ron"), &text).expect("parses");
        assert_eq!(back, spec);
    }
}
