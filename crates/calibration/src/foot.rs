//! Foot-force gain and offset of every rower, one session or several jointly
//! (docs/model.md §6.1).

use rowdyn_dynamics::{standard_deviation, CrewModel, FootCorrection, Seat, Variant};
use serde::Serialize;

use crate::{solve, AffineResiduals, CalibrationError, CalibrationSettings, Objective, SolverReport};

/// One rower's calibrated correction `F' = gain·F + offset_n`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowerCalibration {
    /// Seat, 1 = bow.
    pub seat: Seat,
    /// Gain `g_i`.
    pub gain: f64,
    /// Offset `o_i` (N).
    pub offset_n: f64,
    /// Whether the gain ended on one of its bounds.
    pub gain_at_bound: bool,
    /// Whether the offset ended on one of its bounds.
    pub offset_at_bound: bool,
    /// How much the correction changes the foot force over the drive, in %:
    /// `100 · Σ_drive |F' − F| / Σ_drive |F|`, where the drive is every
    /// sample of the averaged stroke from the catch (sample 0) to the finish
    /// (the maximum of the rower's own averaged gate angle), inclusive; sums
    /// pooled over the sessions of a joint calibration.
    pub foot_force_change_pct: f64,
    /// Bootstrap percentile interval `[lo, hi]` of the gain (see `bootstrap`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gain_ci: Option<[f64; 2]>,
    /// Bootstrap percentile interval `[lo, hi]` of the offset (N).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub offset_n_ci: Option<[f64; 2]>,
}

/// One session's quality before and after a (joint) calibration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SessionCalibration {
    /// The session's name.
    pub name: String,
    /// Samples per averaged stroke `M`.
    pub samples: usize,
    /// Strokes averaged.
    pub strokes: usize,
    /// Stroke rate of the averaged stroke (strokes/min).
    pub rate_spm: f64,
    /// Boat-acceleration RMSE without correction (m/s²).
    pub rmse_mps2_before: f64,
    /// Boat-acceleration RMSE with the calibrated correction (m/s²).
    pub rmse_mps2_after: f64,
    /// Return errors without correction, bow first (m).
    pub return_error_m_before: Vec<f64>,
    /// Return errors with the calibrated correction, bow first (m).
    pub return_error_m_after: Vec<f64>,
    /// Final relative velocity `u̇_r,i(t_final)` per rower with the calibrated correction (m/s).
    pub return_velocity_mps_after: Vec<f64>,
    /// This session's thesis objective `RMSE + Σ|r_ret|` after calibration.
    pub thesis_objective_after: f64,
    /// Per rower, the foot-force change over the drive in this session (%).
    pub foot_force_change_pct: Vec<f64>,
}

/// Bootstrap details (present when the intervals were computed).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BootstrapSummary {
    /// Resamples drawn.
    pub resamples: usize,
    /// Resamples whose program failed (left out of the intervals).
    pub failed: usize,
    /// The first failure, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_failure: Option<String>,
    /// Seed of the ChaCha8 generator.
    pub seed: u64,
    /// Coverage of the intervals, e.g. 0.95 for the 2.5 %–97.5 % percentiles.
    pub level: f64,
    /// Bootstrap standard deviation of each gain, bow first.
    pub gain_std: Vec<f64>,
    /// Bootstrap standard deviation of each offset (N), bow first.
    pub offset_n_std: Vec<f64>,
    /// Wall time of the bootstrap (s).
    pub seconds: f64,
    /// How the intervals are read off the resamples: `percentile` (the
    /// `(1 − level)/2` and `(1 + level)/2` quantiles, linear between order statistics).
    pub method: &'static str,
    /// Parameters whose estimate lies outside its own interval (a biased or
    /// too small bootstrap; the interval then says little), e.g. `gain of seat 2`.
    pub estimate_outside_interval: Vec<String>,
}

/// The result of a foot-force calibration (docs/cli.md, `calibrate --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Calibration {
    /// The minimised objective's value at the solution (see [`crate::Solution::objective`]).
    pub objective: f64,
    /// Which objective: `balanced`, `thesis` or `lsq`.
    pub objective_kind: Objective,
    /// The same, as named on the command line (`balanced`, `thesis`, `lsq`).
    pub objective_name: &'static str,
    /// Measured or modelled variant.
    pub variant: Variant,
    /// Per rower, bow first.
    pub rowers: Vec<RowerCalibration>,
    /// Boat-acceleration RMSE without correction, pooled over all sessions' samples (m/s²).
    pub rmse_mps2_before: f64,
    /// Boat-acceleration RMSE after calibration, pooled over all sessions' samples (m/s²).
    pub rmse_mps2_after: f64,
    /// Return error per rower without correction (m); over several sessions the one of largest magnitude.
    pub return_error_m_before: Vec<f64>,
    /// Return error per rower after calibration (m); over several sessions the one of largest magnitude.
    pub return_error_m_after: Vec<f64>,
    /// Final relative velocity `u̇_r,i(t_final)` per rower after calibration (m/s); over several
    /// sessions the one of largest magnitude.
    pub return_velocity_mps_after: Vec<f64>,
    /// The solver's report.
    pub solver: SolverReport,
    /// Per session, in the order given (joint calibrations only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sessions: Option<Vec<SessionCalibration>>,
    /// Bootstrap details, when intervals were computed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bootstrap: Option<BootstrapSummary>,
    /// What a user should know about the result (a calibration whose gains
    /// are far from 1 for most of the crew, [`crate::faults::gain_warnings`]);
    /// only when present.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    /// The calibrated correction, for the crew it was fitted to.
    #[serde(skip)]
    pub(crate) correction: FootCorrection,
}

impl Calibration {
    /// The calibrated correction, ready for the crew it was fitted to.
    pub fn correction(&self) -> FootCorrection {
        self.correction.clone()
    }

    /// The parameter vector `[g_1, o_1, …, g_N, o_N]`.
    pub fn parameters(&self) -> Vec<f64> {
        self.correction().parameters()
    }
}

/// Calibrates every rower's foot-force gain and offset on one session.
///
/// The model must have every rower's foot-stretcher force. See
/// [`CalibrationSettings`] for the objective, the variant and the bounds.
///
/// # Errors
/// Invalid settings, a missing foot force, a program clarabel cannot solve
/// ([`CalibrationError::NotSolved`]), or a solution that explains the boat's
/// acceleration worse than a constant ([`CalibrationError::Implausible`]).
pub fn calibrate(model: &CrewModel, settings: &CalibrationSettings) -> Result<Calibration, CalibrationError> {
    let mut result = calibrate_joint(&[("session", model)], settings)?;
    result.sessions = None;
    Ok(result)
}

/// Calibrates one gain and offset per rower jointly over several sessions
/// (or steady segments) of the same crew, `(name, model)` in order.
///
/// The thesis objective is the sum of every session's own objective,
/// `Σ_s [RMSE(r_acc,s) + Σ_i |r_ret,i,s|]` (one second-order cone per
/// session); the least-squares objective sums every session's weighted
/// squares. The sessions must have the same rowers (seat numbers and masses).
///
/// # Errors
/// As [`calibrate`], and [`CalibrationError::CrewMismatch`] when the sessions' rowers differ.
/// [`CalibrationError::Implausible`] when the solved correction still
/// explains a session's boat acceleration worse than a constant.
pub fn calibrate_joint(sessions: &[(&str, &CrewModel)], settings: &CalibrationSettings) -> Result<Calibration, CalibrationError> {
    settings.validate()?;
    check_same_rowers(sessions)?;
    crate::identify::check_distinct(sessions)?;
    crate::faults::check_sensors(sessions)?;
    let maps =
        sessions.iter().map(|(name, model)| AffineResiduals::from_model(model, settings.variant, name)).collect::<Result<Vec<_>, _>>()?;
    crate::identify::check_identifiable(sessions, &maps)?;
    let solution = solve(&maps, settings).map_err(|e| name_sessions(e, sessions))?;
    let result = summarise(sessions, &maps, &solution.parameters, solution.objective, solution.solver, settings)?;
    check_plausible(sessions, &result)?;
    let mut result = result;
    result.warnings = crate::faults::gain_warnings(&result);
    Ok(result)
}

/// Refuses a solved calibration whose corrected model explains some
/// session's boat acceleration no better than a constant (skill
/// `1 − RMSE/SD ≤ 0`), naming what the data suggest.
fn check_plausible(sessions: &[(&str, &CrewModel)], result: &Calibration) -> Result<(), CalibrationError> {
    let Some(reports) = &result.sessions else { return Ok(()) };
    for ((name, model), report) in sessions.iter().zip(reports) {
        let sd = standard_deviation(model.measured_boat_accel());
        let rmse = report.rmse_mps2_after;
        if rmse < sd || sd.is_nan() || sd <= 0.0 {
            continue;
        }
        return Err(CalibrationError::Implausible {
            session: (*name).to_owned(),
            rmse_after_mps2: rmse,
            measured_sd_mps2: sd,
            detail: diagnosis(model, result),
        });
    }
    Ok(())
}

/// What a failed calibration's data suggest: foot forces negative through
/// the drive, gains and offsets on their bounds.
fn diagnosis(model: &CrewModel, result: &Calibration) -> String {
    let mut parts = model.inverted_foot_sensors();
    for (r, crew_rower) in result.rowers.iter().zip(&model.crew.rowers) {
        match (r.gain_at_bound, r.offset_at_bound) {
            (true, true) => {
                parts.push(format!("{}: gain {:.3} and offset {:.1} N both on their bounds", crew_rower.label(), r.gain, r.offset_n))
            }
            (true, false) => parts.push(format!("{}: gain {:.3} on its bound", crew_rower.label(), r.gain)),
            (false, true) => parts.push(format!("{}: offset {:.1} N on its bound", crew_rower.label(), r.offset_n)),
            (false, false) => {}
        }
    }
    if parts.is_empty() {
        "the foot forces do not describe this boat's motion (check the channels' seats, units and signs)".to_owned()
    } else {
        parts.join("; ")
    }
}

/// A solver failure with the sessions it was solving and what the status means.
fn name_sessions(error: CalibrationError, sessions: &[(&str, &CrewModel)]) -> CalibrationError {
    match error {
        CalibrationError::NotSolved { problem, status, iterations } => {
            let names: Vec<String> =
                sessions.iter().map(|(name, model)| format!("`{name}` ({})", model.stroke.filtered.source.display())).collect();
            use crate::SolveStatus as S;
            let cause = match status {
                S::PrimalInfeasible | S::AlmostPrimalInfeasible => {
                    "no correction within the bounds meets the constraints (a return-error limit too tight, or bounds too narrow)"
                }
                S::DualInfeasible | S::AlmostDualInfeasible => "the objective is unbounded: a parameter is not determined by the data",
                S::MaxIterations | S::MaxTime => {
                    "the solver ran out of iterations: the problem is badly scaled (check the data for implausible values)"
                }
                _ => "numerical trouble: the residuals are badly scaled (check the data for implausible values)",
            };
            CalibrationError::NotSolved { problem: format!("{problem} for {} — {cause} —", names.join(", ")), status, iterations }
        }
        other => other,
    }
}

/// Checks that every session has the first one's seats and rower masses.
///
/// # Errors
/// [`CalibrationError::NoSessions`], or [`CalibrationError::CrewMismatch`] naming the seat that differs.
pub fn check_same_rowers(sessions: &[(&str, &CrewModel)]) -> Result<(), CalibrationError> {
    let (first_name, first) = sessions.first().ok_or(CalibrationError::NoSessions)?;
    for (name, model) in &sessions[1..] {
        let mismatch =
            |detail: String| CalibrationError::CrewMismatch { first: (*first_name).to_owned(), other: (*name).to_owned(), detail };
        let (a, b) = (&first.crew.rowers, &model.crew.rowers);
        if a.len() != b.len() {
            return Err(mismatch(format!("{} rowers against {}", a.len(), b.len())));
        }
        for (ra, rb) in a.iter().zip(b) {
            if ra.seat != rb.seat {
                return Err(mismatch(format!("seat {} against seat {}", ra.seat, rb.seat)));
            }
            if (ra.mass_kg - rb.mass_kg).abs() > 1e-9 * ra.mass_kg.abs().max(1.0) {
                return Err(mismatch(format!("seat {}: mass {} kg against {} kg", ra.seat, ra.mass_kg, rb.mass_kg)));
            }
        }
    }
    Ok(())
}

/// `(Σ_drive |F' − F|, Σ_drive |F|)` of rower `i` in `model` under `correction`.
fn foot_change_sums(model: &CrewModel, i: usize, correction: &FootCorrection) -> (f64, f64) {
    let rower = &model.rowers[i];
    let own = &correction.rowers()[i];
    let Some(foot) = rower.foot_n.as_deref() else { return (0.0, 0.0) };
    let finish = rowdyn_signal::find_finish(&rower.angle_rad, 0, rower.angle_rad.len());
    foot.iter()
        .take(finish + 1)
        .enumerate()
        .fold((0.0, 0.0), |(d, f), (k, x)| (d + (model.corrected_foot(own, k, *x) - x).abs(), f + x.abs()))
}

fn percent(change: f64, total: f64) -> f64 {
    if total > 0.0 {
        100.0 * change / total
    } else {
        0.0
    }
}

/// Largest magnitude, keeping the sign.
fn largest_magnitude(values: impl Iterator<Item = f64>) -> f64 {
    values.fold(0.0, |best, v| if v.abs() > best.abs() { v } else { best })
}

/// The full report of a solution `p` over `sessions`.
pub(crate) fn summarise(
    sessions: &[(&str, &CrewModel)],
    maps: &[AffineResiduals],
    p: &[f64],
    objective: f64,
    solver: SolverReport,
    settings: &CalibrationSettings,
) -> Result<Calibration, CalibrationError> {
    let n_rowers = p.len() / 2;
    let crew = &sessions.first().ok_or(CalibrationError::NoSessions)?.1.crew;
    let identity = FootCorrection::identity(crew).parameters();
    let mut session_reports = Vec::with_capacity(sessions.len());
    let (mut sq_before, mut sq_after, mut samples) = (0.0, 0.0, 0usize);
    let mut change_sums = vec![(0.0, 0.0); n_rowers];
    let correction = FootCorrection::from_parameters(crew, p)?;
    for ((name, model), map) in sessions.iter().zip(maps) {
        sq_before += map.acc_sum_of_squares(&identity);
        sq_after += map.acc_sum_of_squares(p);
        samples += map.samples();
        let mut changes = Vec::with_capacity(n_rowers);
        for (i, sums) in change_sums.iter_mut().enumerate() {
            let (d, f) = foot_change_sums(model, i, &correction);
            sums.0 += d;
            sums.1 += f;
            changes.push(percent(d, f));
        }
        session_reports.push(SessionCalibration {
            name: (*name).to_owned(),
            samples: map.samples(),
            strokes: model.stroke.averaged.strokes,
            rate_spm: 60.0 / model.stroke.period_s(),
            rmse_mps2_before: map.rmse(&identity),
            rmse_mps2_after: map.rmse(p),
            return_error_m_before: map.return_residual(&identity),
            return_error_m_after: map.return_residual(p),
            return_velocity_mps_after: map.velocity_residual(p),
            thesis_objective_after: map.thesis_objective(p),
            foot_force_change_pct: changes,
        });
    }
    let pooled = |sq: f64| if samples > 0 { (sq / samples as f64).sqrt() } else { 0.0 };
    let rowers = correction
        .rowers()
        .iter()
        .enumerate()
        .map(|(i, own)| {
            let (gain, offset_n) = (own.gain, own.offset_n);
            RowerCalibration {
                seat: own.seat,
                gain,
                offset_n,
                gain_at_bound: settings.bounds.gain.on_bound(gain, 1e-7),
                offset_at_bound: settings.bounds.offset_n.on_bound(offset_n, 1e-7),
                foot_force_change_pct: percent(change_sums[i].0, change_sums[i].1),
                gain_ci: None,
                offset_n_ci: None,
            }
        })
        .collect();
    let worst = |pick: fn(&SessionCalibration) -> &Vec<f64>| -> Vec<f64> {
        (0..n_rowers).map(|i| largest_magnitude(session_reports.iter().filter_map(|s| pick(s).get(i).copied()))).collect()
    };
    Ok(Calibration {
        objective,
        objective_kind: settings.objective,
        objective_name: settings.objective.name(),
        variant: settings.variant,
        rowers,
        rmse_mps2_before: pooled(sq_before),
        rmse_mps2_after: pooled(sq_after),
        return_error_m_before: worst(|s| &s.return_error_m_before),
        return_error_m_after: worst(|s| &s.return_error_m_after),
        return_velocity_mps_after: worst(|s| &s.return_velocity_mps_after),
        solver,
        sessions: Some(session_reports),
        bootstrap: None,
        warnings: Vec::new(),
        correction,
    })
}
