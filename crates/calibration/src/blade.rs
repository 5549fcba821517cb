//! The blade coefficient `C2` of every rower, fitted from the session
//! (docs/model.md §8): pointwise by bounded least squares with clarabel, then a
//! crew-wide factor that makes the forward simulation with no change
//! reproduce the measured mean speed; and the baseline's energy audit.

use rowdyn_dynamics::{
    blade_along_velocity, blade_normal_velocity, solve_periodic, Blade, BladeLaw, CrewModel, ForwardBaseline, ForwardSettings,
    PeriodicState, Provenance, RowerMotion, Seat, SolveOptions,
};
use rowdyn_signal::periodic_cumulative_trapezoid;
use serde::Serialize;

use crate::{bounded_least_squares, CalibrationError, Interval, SolverReport, SolverSettings};

/// Settings of [`fit_blades`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BladeFitSettings {
    /// The blade law (default Pope).
    pub law: BladeLaw,
    /// Only drive samples whose blade force exceeds this share of the
    /// rower's peak enter the pointwise fit (catch and release slip left out).
    pub threshold_share: f64,
    /// Fit the crew-wide speed-matching factor (the forward simulation).
    pub match_speed: bool,
    /// The forward simulation's settings.
    pub forward: ForwardSettings,
    /// clarabel's settings.
    pub solver: SolverSettings,
}

impl Default for BladeFitSettings {
    fn default() -> Self {
        BladeFitSettings {
            law: BladeLaw::Pope,
            threshold_share: 0.3,
            match_speed: true,
            forward: ForwardSettings::default(),
            solver: SolverSettings::default(),
        }
    }
}

/// One rower's blade fit and her part of the baseline's energy audit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowerBladeFit {
    /// Seat.
    pub seat: Seat,
    /// `C2` of the pointwise fit (N·s²/m², one blade).
    pub c2_pointwise_n_s2_per_m2: f64,
    /// Its standard error from the fit's residuals (N·s²/m²).
    pub c2_std_error_n_s2_per_m2: f64,
    /// `C2` times the crew's speed-matching factor: what the forward
    /// simulation uses (the pointwise one without a factor).
    pub c2_n_s2_per_m2: f64,
    /// R² of the pointwise fit.
    pub r_squared: f64,
    /// Drive samples in the fit.
    pub samples: usize,
    /// Mean blade slip `v_n` over her drive (catch to finish) (m/s).
    pub mean_slip_mps: f64,
    /// Blade efficiency `W_prop/W_handle` of the measured stroke.
    pub blade_efficiency: f64,
    /// Her handle work per stroke (J).
    pub w_handle_j: f64,
    /// `∫n·F_blade·cos θ·v_b` of the measured stroke (J).
    pub w_prop_j: f64,
    /// `∫n·C2·shape(v_n)·v_n` over her drive, with `c2_n_s2_per_m2` (J).
    pub w_slip_j: f64,
    /// `∫m_r*·ü_r·v_b` (J).
    pub w_crew_j: f64,
}

/// The crew-wide factor on the pointwise `C2`s (docs/model.md §8).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedMatch {
    /// The factor.
    pub factor: f64,
    /// The mean speed it reproduces (m/s).
    pub mean_speed_mps: f64,
    /// Strokes simulated to find it.
    pub iterations: usize,
    /// The forward simulation's profiles of the crew (not in JSON).
    #[serde(skip)]
    pub baseline: ForwardBaseline,
    /// The periodic stroke with no change (not in JSON).
    #[serde(skip)]
    pub state: PeriodicState,
}

/// The blade fit of a crew.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BladeFit {
    /// The law.
    pub law: BladeLaw,
    /// The threshold share of the pointwise fit.
    pub threshold_share: f64,
    /// Per rower, bow first.
    pub rowers: Vec<RowerBladeFit>,
    /// The speed-matching factor, when fitted.
    pub speed_match: Option<SpeedMatch>,
    /// Why it was not, if it was asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed_match_skipped: Option<String>,
    /// The measured stroke's energy audit (J): `W_handle`, `W_slip` (the
    /// fitted law), `W_prop`, `W_drag`, `W_crew`, and the closure
    /// `W_handle − W_slip − W_drag − W_crew`, a check of the data and the fit.
    pub w_handle_j: f64,
    /// See [`BladeFit::w_handle_j`].
    pub w_slip_j: f64,
    /// See [`BladeFit::w_handle_j`].
    pub w_prop_j: f64,
    /// See [`BladeFit::w_handle_j`].
    pub w_drag_j: f64,
    /// See [`BladeFit::w_handle_j`].
    pub w_crew_j: f64,
    /// See [`BladeFit::w_handle_j`].
    pub closure_j: f64,
    /// The pointwise program's solver report.
    pub solver: SolverReport,
    /// What a user should know before trusting the law (one line per rower
    /// kind of rower whose measured blade the law does not describe).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

impl BladeFit {
    /// The blades the forward simulation uses (matched `C2`), bow first.
    pub fn blades(&self) -> Vec<Blade> {
        self.rowers.iter().map(|r| Blade { law: self.law, c2_n_s2_per_m2: r.c2_n_s2_per_m2 }).collect()
    }
}

/// Fits every rower's `C2` (docs/model.md §8): on her drive samples whose blade
/// force (§3, from the gate force) exceeds `settings.threshold_share` of
/// her peak, `F_blade = C2·shape(v_n, v_w)` with `v_n` from the filtered
/// angle and the boat speed `v_b` (4.6), by one bounded least-squares
/// program (clarabel, `C2 > 0`; a sculler's two blades share it). Then,
/// with `settings.match_speed`, the crew-wide factor on the `C2`s that makes
/// the forward simulation with no change reproduce the measured mean speed
/// (one-dimensional shooting, inside the periodic solve), and the measured
/// stroke's energy audit with the rowers' relative motion `motions`.
///
/// # Errors
/// [`CalibrationError::BladeFit`] naming the rower when `C2` cannot be
/// fitted: no boat speed in the session (no calibrated speed channel and no
/// `v_avg`), no drive sample above the threshold, no sample with a blade
/// that pushes; clarabel failures. A failed speed match is not an error: it
/// is reported in [`BladeFit::speed_match_skipped`].
pub fn fit_blades(model: &CrewModel, motions: &[RowerMotion], settings: &BladeFitSettings) -> Result<BladeFit, CalibrationError> {
    check_inputs(model, motions, settings)?;
    let rows = drive_rows(model, settings)?;
    let (c2, solver) = pointwise_c2(model, &rows, &settings.solver)?;
    let mut rowers: Vec<RowerBladeFit> = rows.iter().map(|rows| rower_fit(model, rows, c2[rows.rower])).collect();
    let law = settings.law;
    let (speed_match, speed_match_skipped) =
        if settings.match_speed { speed_matched(model, motions, &rowers, settings) } else { (None, None) };
    if let Some(s) = &speed_match {
        for r in &mut rowers {
            r.c2_n_s2_per_m2 = r.c2_pointwise_n_s2_per_m2 * s.factor;
        }
    }
    let dt = model.dt_s();
    let m = model.samples();
    let speed = &model.boat_speed_mps;
    for (i, fit) in rowers.iter_mut().enumerate() {
        audit_rower(model, motions, i, law, fit);
    }
    let warnings = quality_warnings(&rowers, speed_match.is_some());
    let w_drag_j = period_integral((0..m).map(|j| model.constants.drag_c1 * speed[j].abs().powi(3)).collect(), dt);
    let sum = |f: fn(&RowerBladeFit) -> f64| rowers.iter().map(f).sum::<f64>();
    let (w_handle_j, w_slip_j, w_prop_j, w_crew_j) = (sum(|r| r.w_handle_j), sum(|r| r.w_slip_j), sum(|r| r.w_prop_j), sum(|r| r.w_crew_j));
    Ok(BladeFit {
        law,
        threshold_share: settings.threshold_share,
        rowers,
        speed_match,
        speed_match_skipped,
        w_handle_j,
        w_slip_j,
        w_prop_j,
        w_drag_j,
        w_crew_j,
        closure_j: w_handle_j - w_slip_j - w_drag_j - w_crew_j,
        solver,
        warnings,
    })
}

/// The settings, one motion per rower, and a boat speed to take the slip against.
fn check_inputs(model: &CrewModel, motions: &[RowerMotion], settings: &BladeFitSettings) -> Result<(), CalibrationError> {
    if !(settings.threshold_share >= 0.0 && settings.threshold_share < 1.0) {
        return Err(CalibrationError::InvalidSetting {
            name: "threshold_share".to_owned(),
            value: settings.threshold_share.to_string(),
            limit: "must lie in [0, 1)".to_owned(),
        });
    }
    if motions.len() != model.rowers.len() {
        return Err(CalibrationError::Dimension { detail: format!("{} rower motions for {} rowers", motions.len(), model.rowers.len()) });
    }
    if model.constants.v_avg_source == Provenance::Default {
        let seat = model.rowers.first().map_or(Seat::BOW, |r| r.seat);
        return Err(CalibrationError::BladeFit {
            seat,
            reason: "the session has no boat speed (no calibrated Speed channel and no v_avg in the manifest's Model block), and the blade slip v_n = l_out*·θ̇ − v_b·cos θ needs it".to_owned(),
        });
    }
    Ok(())
}

/// One rower's rows of the pointwise fit: the drive samples where her blade
/// force is above the threshold, and the law's shape of the slip at each.
struct DriveRows {
    /// The rower (index).
    rower: usize,
    /// The samples.
    samples: Vec<usize>,
    /// The law's shape `x` at each, so that `F_blade = C2·x`.
    shape: Vec<f64>,
}

/// Every rower's [`DriveRows`].
///
/// # Errors
/// [`CalibrationError::BladeFit`] for a rower whose blade never pushes, who
/// has no sample above the threshold, or whose blade never moves faster than the water.
fn drive_rows(model: &CrewModel, settings: &BladeFitSettings) -> Result<Vec<DriveRows>, CalibrationError> {
    let m = model.samples();
    let speed = &model.boat_speed_mps;
    let seat_error = |seat: Seat, reason: String| CalibrationError::BladeFit { seat, reason };
    let mut rows_of = Vec::new();
    for (i, k) in model.rowers.iter().enumerate() {
        let peak = k.per_oar.iter().map(|f| f.blade).fold(f64::NEG_INFINITY, f64::max);
        if peak.is_nan() || peak <= 0.0 {
            return Err(seat_error(k.seat, format!("her blade force never pushes (peak {peak:.1} N)")));
        }
        let threshold = settings.threshold_share * peak;
        let mut idx = Vec::new();
        let mut x = Vec::new();
        for (j, v) in speed.iter().enumerate().take(m) {
            if k.per_oar[j].blade > threshold {
                let vn = blade_normal_velocity(k.oar.outboard_star_m, k.angle_rad[j], k.angle_velocity[j], *v);
                let vw = blade_along_velocity(k.angle_rad[j], *v);
                idx.push(j);
                x.push(settings.law.shape(vn, vw));
            }
        }
        if idx.is_empty() {
            return Err(seat_error(
                k.seat,
                format!("no drive sample has a blade force above {:.0} % of its peak", 100.0 * settings.threshold_share),
            ));
        }
        if x.iter().all(|v| *v <= 0.0) {
            return Err(seat_error(
                k.seat,
                format!("in none of her {} drive samples does the blade move faster than the water (v_n ≤ 0)", idx.len()),
            ));
        }
        rows_of.push(DriveRows { rower: i, samples: idx, shape: x });
    }
    Ok(rows_of)
}

/// Every rower's pointwise `C2` by one bounded least-squares program: one
/// column per rower, non-zero on her rows only, `C2 ≥ 10⁻⁶`.
fn pointwise_c2(model: &CrewModel, rows_of: &[DriveRows], solver: &SolverSettings) -> Result<(Vec<f64>, SolverReport), CalibrationError> {
    let total_rows: usize = rows_of.iter().map(|rows| rows.samples.len()).sum();
    let mut columns = vec![vec![0.0; total_rows]; model.rowers.len()];
    let mut r = vec![0.0; total_rows];
    let mut offset = 0;
    for rows in rows_of {
        for (n, (&j, &xv)) in rows.samples.iter().zip(&rows.shape).enumerate() {
            columns[rows.rower][offset + n] = xv;
            r[offset + n] = -model.rowers[rows.rower].per_oar[j].blade;
        }
        offset += rows.samples.len();
    }
    let bounds = vec![Interval { lo: 1e-6, hi: f64::INFINITY }; model.rowers.len()];
    bounded_least_squares(&columns, &r, &bounds, solver)
}

/// One rower's pointwise fit `c2` over her rows: its standard error, `R²`,
/// and her mean slip over the drive (the audit is filled in later).
fn rower_fit(model: &CrewModel, rows: &DriveRows, c2: f64) -> RowerBladeFit {
    let m = model.samples();
    let speed = &model.boat_speed_mps;
    let k = &model.rowers[rows.rower];
    let (idx, x) = (&rows.samples, &rows.shape);
    let y: Vec<f64> = idx.iter().map(|&j| k.per_oar[j].blade).collect();
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let ss_res: f64 = y.iter().zip(x).map(|(y, x)| (y - c2 * x).powi(2)).sum();
    let ss_tot: f64 = y.iter().map(|y| (y - mean).powi(2)).sum();
    let sxx: f64 = x.iter().map(|x| x * x).sum();
    let dof = (y.len() as f64 - 1.0).max(1.0);
    // Her mean slip over the drive, before the speed matching: a failed
    // matching is explained by it.
    let drive = drive_mask(&k.handle_position_m);
    let (slip_sum, in_drive) = (0..m).filter(|j| drive[*j]).fold((0.0, 0usize), |(s, c), j| {
        (s + blade_normal_velocity(k.oar.outboard_star_m, k.angle_rad[j], k.angle_velocity[j], speed[j]), c + 1)
    });
    RowerBladeFit {
        seat: k.seat,
        c2_pointwise_n_s2_per_m2: c2,
        c2_std_error_n_s2_per_m2: (ss_res / dof / sxx).sqrt(),
        c2_n_s2_per_m2: c2,
        r_squared: if ss_tot > 0.0 { 1.0 - ss_res / ss_tot } else { 0.0 },
        samples: idx.len(),
        mean_slip_mps: slip_sum / in_drive.max(1) as f64,
        blade_efficiency: 0.0,
        w_handle_j: 0.0,
        w_prop_j: 0.0,
        w_slip_j: 0.0,
        w_crew_j: 0.0,
    }
}

/// The speed matching of the pointwise blades, or why it was skipped.
fn speed_matched(
    model: &CrewModel,
    motions: &[RowerMotion],
    rowers: &[RowerBladeFit],
    settings: &BladeFitSettings,
) -> (Option<SpeedMatch>, Option<String>) {
    let law = settings.law;
    let pointwise: Vec<Blade> = rowers.iter().map(|r| Blade { law, c2_n_s2_per_m2: r.c2_pointwise_n_s2_per_m2 }).collect();
    match match_speed(model, motions, &pointwise, &settings.forward) {
        Ok(s) => (Some(s), None),
        Err(e) => {
            // The likeliest cause first: a boat faster than its blades can push it.
            let data = quality_warnings(rowers, false);
            let reason = match data.first() {
                Some(w) if rowers.iter().any(|r| r.mean_slip_mps <= 0.0) => format!(
                    "the measured mean speed is more than this crew's handle forces can give with any blade, as the data say: {w} ({e})"
                ),
                _ => e,
            };
            (None, Some(reason))
        }
    }
}

/// `∫ p dt` over the closed period, by the trapezoid rule.
fn period_integral(p: Vec<f64>, dt: f64) -> f64 {
    periodic_cumulative_trapezoid(&p, dt).last().copied().unwrap_or(0.0)
}

/// The measured stroke's energy audit of rower `i` (docs/model.md §8) with
/// her final `C2`: handle work, propulsive work, slip loss, the work on her
/// own motion, and her blade efficiency.
fn audit_rower(model: &CrewModel, motions: &[RowerMotion], i: usize, law: BladeLaw, fit: &mut RowerBladeFit) {
    let m = model.samples();
    let dt = model.dt_s();
    let speed = &model.boat_speed_mps;
    let k = &model.rowers[i];
    let n = k.oars as f64;
    let drive = drive_mask(&k.handle_position_m);
    let slip: Vec<f64> =
        (0..m).map(|j| blade_normal_velocity(k.oar.outboard_star_m, k.angle_rad[j], k.angle_velocity[j], speed[j])).collect();
    let along: Vec<f64> = (0..m).map(|j| blade_along_velocity(k.angle_rad[j], speed[j])).collect();
    fit.w_handle_j = k.handle_work_j(dt);
    fit.w_prop_j = period_integral((0..m).map(|j| k.blade_x_n[j] * speed[j]).collect(), dt);
    fit.w_slip_j = period_integral(
        (0..m).map(|j| if drive[j] { n * fit.c2_n_s2_per_m2 * law.shape(slip[j], along[j]) * slip[j] } else { 0.0 }).collect(),
        dt,
    );
    fit.w_crew_j = period_integral((0..m).map(|j| model.masses.rower_star_kg[i] * motions[i].accel_mps2[j] * speed[j]).collect(), dt);
    fit.blade_efficiency = if fit.w_handle_j != 0.0 { fit.w_prop_j / fit.w_handle_j } else { 0.0 };
}

/// How far the law's slip loss may lie from the recorded oar's,
/// `|W_slip/(W_handle − W_prop) − 1|`, before a rower is named: 3.4 % and
/// 0.9 % on the shipped slip twins (the double, the gate-only eight), 22 %
/// and more on every twin whose blade force is the lever's, not the water's.
pub const SLIP_LOSS_TOLERANCE: f64 = 0.15;

/// Rowers whose measured blade the law does not describe, one line per kind:
/// a blade that on average moves slower than the water over the drive
/// cannot push the boat (no blade law fits it), an R² ≤ 0 means the law
/// explains none of the blade force, and (for the others) a slip loss by
/// the law more than [`SLIP_LOSS_TOLERANCE`] from the recorded oar's
/// (`W_handle − W_prop`: what her handle put in and her blade did not
/// deliver) means the law, with the speed matching's factor, does not
/// balance her stroke's energy. Their slip in the forward simulation then
/// comes from the speed matching alone, not from the recording.
fn quality_warnings(rowers: &[RowerBladeFit], speed_matched: bool) -> Vec<String> {
    let consequence =
        if speed_matched { "mode Hydrodynamic's C2 rests on the speed matching alone" } else { "the fitted C2 does not describe them" };
    let slower: Vec<&RowerBladeFit> = rowers.iter().filter(|r| r.mean_slip_mps <= 0.0).collect();
    let unexplained: Vec<&RowerBladeFit> = rowers.iter().filter(|r| r.mean_slip_mps > 0.0 && r.r_squared <= 0.0).collect();
    let mut warnings = Vec::new();
    if !slower.is_empty() {
        warnings.push(format!(
            "{}: the recorded blade moves slower than the water over the drive (mean slip {} m/s, R² {}), which no pushing blade can do: \
             the oar angles and the boat speed disagree (check v_avg or the piece distance, and the angle channel's unit and zero); {consequence}",
            seats(&slower),
            span(&slower, |r| r.mean_slip_mps),
            span(&slower, |r| r.r_squared)
        ));
    }
    if !unexplained.is_empty() {
        warnings.push(format!(
            "{}: the blade law explains none of the measured blade force (R² {}); {consequence}",
            seats(&unexplained),
            span(&unexplained, |r| r.r_squared)
        ));
    }
    let loss_ratio = |r: &RowerBladeFit| r.w_slip_j / (r.w_handle_j - r.w_prop_j);
    let unbalanced: Vec<&RowerBladeFit> = rowers
        .iter()
        .filter(|r| r.mean_slip_mps > 0.0 && r.r_squared > 0.0 && r.w_handle_j - r.w_prop_j > 0.0)
        .filter(|r| (loss_ratio(r) - 1.0).abs() > SLIP_LOSS_TOLERANCE)
        .collect();
    if !unbalanced.is_empty() {
        let times = range_text(unbalanced.iter().map(|r| loss_ratio(r)), false);
        warnings.push(format!(
            "{}: the law's slip loss over the measured drive is {times} × what the recorded oar loses (W_handle − W_prop), beyond \
             ±{:.0} % (R² {}): the blade does not slip by this law, or the boat speed or the oar angles are off; {consequence}",
            seats(&unbalanced),
            100.0 * SLIP_LOSS_TOLERANCE,
            span(&unbalanced, |r| r.r_squared)
        ));
    }
    warnings
}

/// "rower 3" or "rowers 1, 2, 5".
fn seats(rowers: &[&RowerBladeFit]) -> String {
    let list: Vec<String> = rowers.iter().map(|r| r.seat.to_string()).collect();
    if list.len() == 1 {
        format!("rower {}", list[0])
    } else {
        format!("rowers {}", list.join(", "))
    }
}

/// "+0.12" or "−0.93…−0.79" over `rowers`.
fn span(rowers: &[&RowerBladeFit], value: fn(&RowerBladeFit) -> f64) -> String {
    range_text(rowers.iter().map(|r| value(r)), true)
}

/// `values` as "1.36" when they agree to 0.005, else "1.33…1.39" (with a
/// sign when `signed`).
fn range_text(values: impl Iterator<Item = f64> + Clone, signed: bool) -> String {
    let lo = values.clone().fold(f64::INFINITY, f64::min);
    let hi = values.fold(f64::NEG_INFINITY, f64::max);
    match ((hi - lo).abs() < 0.005, signed) {
        (true, true) => format!("{lo:+.2}"),
        (true, false) => format!("{lo:.2}"),
        (false, true) => format!("{lo:+.2}…{hi:+.2}"),
        (false, false) => format!("{lo:.2}…{hi:.2}"),
    }
}

/// The crew-wide factor on `blades` that makes the forward simulation with
/// no change reproduce the measured mean speed.
fn match_speed(model: &CrewModel, motions: &[RowerMotion], blades: &[Blade], forward: &ForwardSettings) -> Result<SpeedMatch, String> {
    let baseline = ForwardBaseline::from_model(model, motions, blades).map_err(|e| e.to_string())?;
    let state = solve_periodic(
        &baseline.crew,
        forward,
        &SolveOptions {
            speed_target_mps: Some(baseline.mean_speed_mps),
            start_speed_mps: Some(baseline.start_speed_mps),
            ..SolveOptions::default()
        },
    )
    .map_err(|e| e.to_string())?;
    Ok(SpeedMatch {
        factor: state.blade_factor,
        mean_speed_mps: state.result.mean_speed_mps,
        iterations: state.iterations,
        baseline,
        state,
    })
}

/// The samples of the drive: from the handle path's minimum (the catch) to
/// its maximum (the finish), cyclically.
fn drive_mask(handle: &[f64]) -> Vec<bool> {
    let m = handle.len();
    let catch = (0..m).min_by(|a, b| handle[*a].total_cmp(&handle[*b])).unwrap_or(0);
    let finish = (0..m).max_by(|a, b| handle[*a].total_cmp(&handle[*b])).unwrap_or(0);
    let mut mask = vec![false; m];
    let mut j = catch;
    while j != finish {
        mask[j] = true;
        j = (j + 1) % m;
    }
    mask[finish] = true;
    mask
}
