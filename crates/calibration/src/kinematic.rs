//! Fitting the `kinematic` rower model to the boat (docs/model.md §6.3; the
//! model itself is `rowdyn_dynamics::KinematicParameters`).
//!
//! For a fixed back-arms window the rowers' centres of mass are linear in
//! the four amplitudes of every rower, so the `m_sys` boat acceleration
//! (4.18) is affine in them and its residual is
//!
//! ```text
//! r(p) = ẍ_b,meas − (ΣF_blade,X − F_drag − F_air)/m_sys* + Σ_r (m_r*/m_sys*) Σ_j p_r,j·ü_r,j
//! ```
//!
//! with `ü_r,j` the acceleration of rower `r`'s basis motion `j`. The
//! amplitudes — one set for the crew, or one per rower — minimise `‖r‖²`
//! within their bounds, a bounded least-squares program solved by clarabel
//! ([`crate::bounded_least_squares`]); the window is chosen on a grid.
//!
//! A fit scores itself optimistically, so its skill is **cross-validated**:
//! the kept strokes are split into every other stroke, each half is averaged
//! on its own, the model is fitted on one half and scored on the other
//! (both ways), and the mean of the two out-of-sample skills is reported.

use std::sync::Mutex;

use rowdyn_dynamics::{
    rmse, skill, standard_deviation, ArmsKey, CrewModel, KinematicBasis, KinematicFold, KinematicModel, KinematicParameters,
    KinematicReport, KinematicShape, KinematicSolver, RowerMotion, KINEMATIC_PARAMETERS,
};
use serde::{Deserialize, Serialize};

use crate::active_set::active_set_least_squares;
use crate::{bounded_least_squares, CalibrationError, Interval, SolverSettings};

/// Whether the crew shares one set of amplitudes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum KinematicSharing {
    /// One set for the whole crew (default): four amplitudes, well
    /// determined, since the boat sees only the crew's total motion.
    #[default]
    Crew,
    /// One set per rower: `4N` amplitudes, which the boat acceleration
    /// separates only as far as the rowers' handle paths differ.
    PerRower,
}

impl KinematicSharing {
    /// `crew` or `per_rower`.
    pub fn name(self) -> &'static str {
        match self {
            KinematicSharing::Crew => "crew",
            KinematicSharing::PerRower => "per_rower",
        }
    }
}

/// Bounds of the four amplitudes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KinematicBounds {
    /// `share` (default `[0, 1.5]`).
    pub share: Interval,
    /// `early` (default `[−1, 1]`).
    pub early: Interval,
    /// `late` (default `[−1, 1]`).
    pub late: Interval,
    /// `arms_m` (default `[0, 0.8]` m).
    pub arms_m: Interval,
}

impl Default for KinematicBounds {
    fn default() -> Self {
        KinematicBounds {
            share: Interval::new(0.0, 1.5),
            early: Interval::new(-1.0, 1.0),
            late: Interval::new(-1.0, 1.0),
            arms_m: Interval::new(0.0, 0.8),
        }
    }
}

impl KinematicBounds {
    /// In the order of [`KINEMATIC_PARAMETERS`].
    pub fn as_array(&self) -> [Interval; 4] {
        [self.share, self.early, self.late, self.arms_m]
    }
}

/// Settings of the kinematic fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KinematicSettings {
    /// Shared or per-rower amplitudes.
    pub sharing: KinematicSharing,
    /// Back-arms window widenings tried (s), default 0, 0.05, …, 0.30.
    pub windows_s: Vec<f64>,
    /// Amplitude bounds.
    pub bounds: KinematicBounds,
    /// clarabel's tolerance and iteration limit.
    pub solver: SolverSettings,
    /// Fewest kept strokes in each half of the cross-validation (default 3).
    pub min_fold_strokes: usize,
    /// clarabel (default) or the exact active-set method.
    #[serde(default)]
    pub method: KinematicSolver,
}

impl Default for KinematicSettings {
    fn default() -> Self {
        KinematicSettings {
            sharing: KinematicSharing::Crew,
            windows_s: (0..=6).map(|k| 0.05 * k as f64).collect(),
            bounds: KinematicBounds::default(),
            solver: SolverSettings::default(),
            min_fold_strokes: 3,
            method: KinematicSolver::Clarabel,
        }
    }
}

/// One fit on one averaged stroke.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KinematicFit {
    /// The parameters (the window chosen and every rower's amplitudes).
    pub parameters: KinematicParameters,
    /// `m_sys` RMSE on the strokes fitted (m/s²).
    pub rmse_mps2: f64,
    /// Its skill, `1 − RMSE/SD`, in sample.
    pub skill: Option<f64>,
    /// Parameters on a bound, e.g. `crew arms_m` or `seat 3 share`.
    pub on_bounds: Vec<String>,
    /// Programs solved (one per window).
    pub programs: usize,
    /// clarabel iterations over all programs.
    pub iterations: u32,
    /// With [`KinematicSolver::ActiveSet`]: its least-squares solves over
    /// all programs, and the programs it left to clarabel.
    pub active_set: Option<(u32, usize)>,
}

/// What does not change with the amplitudes: `ẍ_meas − (ΣF_blade,X − F_drag − F_air)/m_sys*`.
fn fixed_residual(model: &CrewModel) -> Result<Vec<f64>, CalibrationError> {
    let blade = model.total_blade_x();
    let mut air = vec![0.0; model.samples()];
    for rower in &model.rowers {
        for (a, v) in air.iter_mut().zip(model.air_drag_n(rower.seat)?) {
            *a += v;
        }
    }
    let system = model.masses.system_star_kg;
    Ok(model.measured_boat_accel().iter().enumerate().map(|(k, a)| a - (blade[k] - model.drag_n[k] - air[k]) / system).collect())
}

fn validate(settings: &KinematicSettings) -> Result<(), CalibrationError> {
    for (b, name) in settings.bounds.as_array().iter().zip(KINEMATIC_PARAMETERS) {
        b.validate(name)?;
        if !(b.lo.is_finite() && b.hi.is_finite()) {
            return Err(CalibrationError::InvalidSetting {
                name: format!("kinematic bounds.{name}"),
                value: format!("[{}, {}]", b.lo, b.hi),
                limit: "both ends must be finite".to_owned(),
            });
        }
    }
    if settings.windows_s.is_empty() || settings.windows_s.iter().any(|w| !w.is_finite() || *w < 0.0) {
        return Err(CalibrationError::InvalidSetting {
            name: "kinematic windows_s".to_owned(),
            value: format!("{:?}", settings.windows_s),
            limit: "at least one finite window widening ≥ 0 s".to_owned(),
        });
    }
    Ok(())
}

/// Fits the kinematic rower model to `model`'s measured boat acceleration
/// (module docs): every window of the grid, the best one kept.
///
/// # Errors
/// Invalid settings or bounds, a low-pass that cannot be designed, a
/// program clarabel cannot solve.
pub fn fit_kinematic(model: &CrewModel, settings: &KinematicSettings) -> Result<KinematicFit, CalibrationError> {
    fit_kinematic_with(model, settings, &ArmsCache::default())
}

/// [`fit_kinematic`] with the arm motions of `cache`.
fn fit_kinematic_with(model: &CrewModel, settings: &KinematicSettings, cache: &ArmsCache) -> Result<KinematicFit, CalibrationError> {
    validate(settings)?;
    fit_on_bases(model, &bases(model)?, settings, cache)
}

/// Every rower's kinematic basis, built once for all the windows tried.
fn bases(model: &CrewModel) -> Result<Vec<KinematicBasis>, CalibrationError> {
    Ok((0..model.rowers.len()).map(|i| model.kinematic_basis_of(i)).collect::<Result<_, _>>()?)
}

/// Every rower's arm bend for the widening `window_s`.
/// The arm motions a fit has built, by what they depend on
/// ([`KinematicBasis::arms_key`]): the full fit and both folds of its
/// cross-validation try the same windows on strokes whose gate angles
/// often cross the perpendicular at the same samples, and equal keys give
/// the same motion, so each is low-passed once. Shared by threads; a motion
/// two of them build at once is the same either way.
#[derive(Default)]
struct ArmsCache(Mutex<Vec<(ArmsKey, RowerMotion)>>);

impl ArmsCache {
    /// Every basis's arm motion for `window_s`.
    fn arms(&self, bases: &[KinematicBasis], window_s: f64) -> Result<Vec<RowerMotion>, CalibrationError> {
        bases.iter().map(|b| self.arm(b, window_s)).collect()
    }

    fn arm(&self, basis: &KinematicBasis, window_s: f64) -> Result<RowerMotion, CalibrationError> {
        let key = basis.arms_key(window_s);
        let known = self.0.lock().ok().and_then(|built| built.iter().find(|(k, _)| *k == key).map(|(_, m)| m.clone()));
        if let Some(motion) = known {
            return Ok(motion);
        }
        let motion = basis.arms(window_s)?;
        if let Ok(mut built) = self.0.lock() {
            built.push((key, motion.clone()));
        }
        Ok(motion)
    }
}

/// [`fit_kinematic`] on `model`'s bases (validated settings).
fn fit_on_bases(
    model: &CrewModel,
    bases: &[KinematicBasis],
    settings: &KinematicSettings,
    cache: &ArmsCache,
) -> Result<KinematicFit, CalibrationError> {
    let fixed = fixed_residual(model)?;
    let system = model.masses.system_star_kg;
    let n = model.rowers.len();
    let bounds = settings.bounds.as_array();
    let measured_sd = standard_deviation(model.measured_boat_accel());
    let mut best: Option<KinematicFit> = None;
    let mut iterations = 0u32;
    let mut active_set = (0u32, 0usize);
    // The previous window's amplitudes per column: the active set's warm start.
    let mut previous: Option<Vec<f64>> = None;
    let mut scores = Vec::with_capacity(settings.windows_s.len());
    for &window in &settings.windows_s {
        // Per rower, the four basis motions' accelerations, weighted by m_r*/m_sys*.
        let arms = cache.arms(bases, window)?;
        let mut columns: Vec<Vec<f64>> = Vec::with_capacity(4 * n);
        for (i, mass) in model.masses.rower_star_kg.iter().enumerate() {
            for b in bases[i].columns(&arms[i]) {
                columns.push(b.accel_mps2.iter().map(|a| mass / system * a).collect());
            }
        }
        let (columns, owners): (Vec<Vec<f64>>, Vec<Owners>) = match settings.sharing {
            KinematicSharing::Crew => (0..4)
                .map(|j| {
                    let mut sum = vec![0.0; fixed.len()];
                    for i in 0..n {
                        for (s, v) in sum.iter_mut().zip(&columns[4 * i + j]) {
                            *s += v;
                        }
                    }
                    (sum, (0..n).map(|i| (i, j)).collect())
                })
                .unzip(),
            KinematicSharing::PerRower => columns.into_iter().enumerate().map(|(c, col)| (col, vec![(c / 4, c % 4)])).unzip(),
        };
        // A basis that does not move (no back-arms window when the oar never
        // passes the perpendicular) is held at 0 rather than left undetermined.
        let moving: Vec<bool> = columns.iter().map(|c| c.iter().any(|v| v.abs() > 1e-12)).collect();
        let used: Vec<usize> = (0..columns.len()).filter(|c| moving[*c]).collect();
        let kept_columns: Vec<Vec<f64>> = used.iter().map(|c| columns[*c].clone()).collect();
        let kept_bounds: Vec<Interval> = used.iter().map(|c| bounds[owners[*c][0].1]).collect();
        let exact = match settings.method {
            KinematicSolver::ActiveSet => {
                let start: Option<Vec<f64>> = previous.as_ref().map(|p| used.iter().map(|c| p[*c]).collect());
                active_set_least_squares(&kept_columns, &fixed, &kept_bounds, start.as_deref())
            }
            KinematicSolver::Clarabel => None,
        };
        let x = match exact {
            Some(solution) => {
                active_set.0 += solution.steps;
                solution.x
            }
            None => {
                let (x, report) = bounded_least_squares(&kept_columns, &fixed, &kept_bounds, &settings.solver)?;
                iterations += report.iterations;
                active_set.1 += usize::from(settings.method == KinematicSolver::ActiveSet);
                x
            }
        };
        let mut all = vec![0.0; columns.len()];
        used.iter().zip(&x).for_each(|(c, v)| all[*c] = *v);
        previous = Some(all);
        let mut amplitudes = vec![[0.0f64; 4]; n];
        for (value, c) in x.iter().zip(&used) {
            for (i, j) in &owners[*c] {
                amplitudes[*i][*j] = *value;
            }
        }
        let parameters = KinematicParameters { window_s: window, rowers: amplitudes.into_iter().map(KinematicShape::from_array).collect() };
        let rmse_mps2 = score_on(model, bases, &arms, &parameters)?;
        scores.push(rmse_mps2);
        if best.as_ref().is_none_or(|b| rmse_mps2 < b.rmse_mps2) {
            let on_bounds = used
                .iter()
                .zip(&x)
                .filter(|(c, v)| bounds[owners[**c][0].1].on_bound(**v, 1e-6))
                .map(|(c, _)| {
                    let (i, j) = owners[*c][0];
                    match settings.sharing {
                        KinematicSharing::Crew => format!("crew {}", KINEMATIC_PARAMETERS[j]),
                        KinematicSharing::PerRower => format!("seat {} {}", model.rowers[i].seat, KINEMATIC_PARAMETERS[j]),
                    }
                })
                .collect();
            best = Some(KinematicFit {
                parameters,
                rmse_mps2,
                skill: skill(rmse_mps2, measured_sd),
                on_bounds,
                programs: 0,
                iterations: 0,
                active_set: None,
            });
        }
    }
    let mut fit = best.ok_or_else(|| CalibrationError::InvalidSetting {
        name: "kinematic windows_s".to_owned(),
        value: "[]".to_owned(),
        limit: "at least one window".to_owned(),
    })?;
    if settings.method == KinematicSolver::ActiveSet && undecided(&scores, fit.rmse_mps2) {
        return fit_on_bases(model, bases, &KinematicSettings { method: KinematicSolver::Clarabel, ..settings.clone() }, cache);
    }
    fit.programs = settings.windows_s.len();
    fit.iterations = iterations;
    fit.active_set = (settings.method == KinematicSolver::ActiveSet).then_some(active_set);
    Ok(fit)
}

/// Whether a second window scores within [`WINDOW_TIE`] of the best: then
/// the windows differ by less than clarabel's tolerance (e.g. an arm
/// amplitude of 0, which no window changes), the exact solver cannot
/// reproduce the choice clarabel's rounding makes, and the fit is left to
/// clarabel so that every output shows the same window.
fn undecided(scores: &[f64], best: f64) -> bool {
    scores.iter().filter(|s| (**s - best).abs() <= WINDOW_TIE * best.abs()).count() > 1
}

/// Relative RMSE difference below which two windows count as tied.
const WINDOW_TIE: f64 = 1e-8;

/// The `m_sys` RMSE of `model` with the kinematic motion of `parameters` (m/s²).
///
/// # Errors
/// Parameters for another crew, a low-pass that cannot be designed.
pub fn score(model: &CrewModel, parameters: &KinematicParameters) -> Result<f64, CalibrationError> {
    let motions = (0..model.rowers.len()).map(|i| model.kinematic_motion_with(i, parameters)).collect::<Result<Vec<RowerMotion>, _>>()?;
    Ok(rmse(model.measured_boat_accel(), &model.boat_accel_m_sys(&motions)))
}

/// [`score`] on `model`'s bases with the arm bends `arms` of `parameters`' window.
fn score_on(
    model: &CrewModel,
    bases: &[KinematicBasis],
    arms: &[RowerMotion],
    parameters: &KinematicParameters,
) -> Result<f64, CalibrationError> {
    if parameters.rowers.len() != bases.len() {
        // Parameters of another crew: `score` names the mismatch.
        return score(model, parameters);
    }
    let motions: Vec<RowerMotion> = bases.iter().zip(arms).zip(&parameters.rowers).map(|((b, a), shape)| b.motion(*shape, a)).collect();
    Ok(rmse(model.measured_boat_accel(), &model.boat_accel_m_sys(&motions)))
}

/// The two halves of the cross-validation: every other kept stroke.
fn halves(model: &CrewModel) -> [Vec<rowdyn_signal::Stroke>; 2] {
    let kept = &model.stroke.strokes.kept;
    let pick = |parity: usize| kept.iter().enumerate().filter(|(k, _)| k % 2 == parity).map(|(_, s)| *s).collect();
    [pick(0), pick(1)]
}

/// The `(rower, basis)` pairs one fitted column stands for.
type Owners = Vec<(usize, usize)>;

/// A cross-validation: the folds, their mean skill, and why there is none
/// (too few strokes), if so.
pub type CrossValidation = (Vec<KinematicFold>, Option<f64>, Option<String>);

/// Cross-validates the fit (module docs): the folds, their mean skill, or
/// why there is none (fewer than `2·min_fold_strokes` kept strokes).
///
/// # Errors
/// As [`fit_kinematic`], and re-averaging a half that fails.
pub fn cross_validate_kinematic(model: &CrewModel, settings: &KinematicSettings) -> Result<CrossValidation, CalibrationError> {
    cross_validate_with(model, settings, &ArmsCache::default())
}

/// [`cross_validate_kinematic`] with the arm motions of `cache`.
fn cross_validate_with(model: &CrewModel, settings: &KinematicSettings, cache: &ArmsCache) -> Result<CrossValidation, CalibrationError> {
    let [a, b] = halves(model);
    if a.len().min(b.len()) < settings.min_fold_strokes.max(1) {
        let why = format!(
            "{} kept strokes: cross-validation needs {} in each half (every other stroke)",
            model.stroke.strokes.kept.len(),
            settings.min_fold_strokes.max(1)
        );
        return Ok((Vec::new(), None, Some(why)));
    }
    let samples = Some(model.samples());
    let half_model = |strokes: &[rowdyn_signal::Stroke]| -> Result<CrewModel, CalibrationError> {
        let stroke = model.stroke.with_strokes(&model.crew, strokes, samples)?;
        Ok(model.resampled(stroke)?)
    };
    // Each half is averaged and based on its own, each fold fitted on its
    // own: side by side, errors reported in the order of one after the other.
    let with_bases =
        |strokes: &[rowdyn_signal::Stroke]| -> Result<(CrewModel, Result<Vec<KinematicBasis>, CalibrationError>), CalibrationError> {
            let half = half_model(strokes)?;
            let bases = bases(&half);
            Ok((half, bases))
        };
    let (first, second) = rayon::join(|| with_bases(&a), || with_bases(&b));
    let (first, second) = (first?, second?);
    validate(settings)?;
    let model_bases = [first.1?, second.1?];
    let models = [first.0, second.0];
    let fold = |fit_on: usize, score_on: usize| -> Result<KinematicFold, CalibrationError> {
        let fit = fit_on_bases(&models[fit_on], &model_bases[fit_on], settings, cache)?;
        let scored = &model_bases[score_on];
        let rmse_mps2 = self::score_on(&models[score_on], scored, &cache.arms(scored, fit.parameters.window_s)?, &fit.parameters)?;
        Ok(KinematicFold {
            fit_strokes: [&a, &b][fit_on].len(),
            score_strokes: [&a, &b][score_on].len(),
            rmse_mps2,
            skill: skill(rmse_mps2, standard_deviation(models[score_on].measured_boat_accel())),
        })
    };
    let (one, other) = rayon::join(|| fold(0, 1), || fold(1, 0));
    let folds = vec![one?, other?];
    let skills: Vec<f64> = folds.iter().filter_map(|f| f.skill).collect();
    let mean = (skills.len() == folds.len()).then(|| skills.iter().sum::<f64>() / skills.len() as f64);
    Ok((folds, mean, None))
}

/// The fit on all kept strokes plus its cross-validation, as the
/// [`KinematicModel`] a crew model carries into the analysis.
///
/// # Errors
/// As [`fit_kinematic`] and [`cross_validate_kinematic`].
pub fn kinematic_model(model: &CrewModel, settings: &KinematicSettings) -> Result<KinematicModel, CalibrationError> {
    // The fit and its cross-validation are independent: side by side on
    // the machine's cores, errors reported in the same order as one after the other.
    let cache = ArmsCache::default();
    let (fit, cross_validation) =
        rayon::join(|| fit_kinematic_with(model, settings, &cache), || cross_validate_with(model, settings, &cache));
    let fit = fit?;
    let (folds, cross_validated_skill, cross_validation_skipped) = cross_validation?;
    let solver = solver_summary(&fit);
    Ok(KinematicModel {
        report: KinematicReport {
            sharing: settings.sharing.name().to_owned(),
            in_sample_skill: fit.skill,
            cross_validated_skill,
            folds,
            cross_validation_skipped,
            on_bounds: fit.on_bounds,
            windows_tried_s: settings.windows_s.clone(),
            solver,
        },
        parameters: fit.parameters,
    })
}

/// How the fit's programs were solved, for the report.
fn solver_summary(fit: &KinematicFit) -> String {
    match fit.active_set {
        None => format!("clarabel bounded least squares, {} programs, {} iterations", fit.programs, fit.iterations),
        Some((steps, 0)) => format!("exact active-set bounded least squares, {} programs, {steps} solves", fit.programs),
        Some((steps, by_clarabel)) => format!(
            "exact active-set bounded least squares, {} programs, {steps} solves; {by_clarabel} by clarabel, {} iterations",
            fit.programs, fit.iterations
        ),
    }
}
