//! Fit of the model parameters `%rb, %added, C1, v_avg` (docs/model.md §6.2):
//! a bounded Gauss–Newton / trust-region method whose steps are bounded
//! least-squares programs solved by clarabel.

use rowdyn_dynamics::{CrewModel, FootCorrection, ModelConstants};
use serde::{Deserialize, Serialize};

use crate::{bounded_least_squares, solve, AffineResiduals, CalibrationError, CalibrationSettings, Interval, SolverReport, SolverSettings};

/// Names of the fitted parameters, in order.
pub const PARAMETER_NAMES: [&str; 4] = ["rower_boat_fraction", "added_mass_fraction", "drag_c1", "v_avg"];

/// Bounds of the fitted parameters (docs/model.md §6.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ParameterBounds {
    /// `%rb` (default `[0.01, 0.5]`).
    pub rower_boat_fraction: Interval,
    /// `%added` (default `[0.001, 0.5]`).
    pub added_mass_fraction: Interval,
    /// `C1` in N/(m/s)² (default `[1, 10]`).
    pub drag_c1: Interval,
    /// `v_avg` in m/s (default `[1, 6]`).
    pub v_avg: Interval,
}

impl Default for ParameterBounds {
    fn default() -> Self {
        ParameterBounds {
            rower_boat_fraction: Interval::new(0.01, 0.5),
            added_mass_fraction: Interval::new(0.001, 0.5),
            drag_c1: Interval::new(1.0, 10.0),
            v_avg: Interval::new(1.0, 6.0),
        }
    }
}

impl ParameterBounds {
    /// The bounds in the order of [`PARAMETER_NAMES`].
    pub fn as_array(&self) -> [Interval; 4] {
        [self.rower_boat_fraction, self.added_mass_fraction, self.drag_c1, self.v_avg]
    }
}

/// Which foot forces drive the model while its parameters are fitted.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub enum FootForces {
    /// Re-calibrate the foot-force gains and offsets at every parameter
    /// value (the calibrated best model; default).
    #[default]
    Calibrated,
    /// The measured foot forces, gain 1 and offset 0.
    Uncorrected,
    /// A given correction.
    Fixed(FootCorrection),
}

/// Settings of the parameter fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParameterFitSettings {
    /// Parameter bounds.
    pub bounds: ParameterBounds,
    /// Foot forces during the fit.
    pub foot_forces: FootForces,
    /// The foot-force calibration (with `Calibrated`) and the variant (always).
    pub calibration: CalibrationSettings,
    /// Largest number of Gauss–Newton iterations (default 50).
    pub max_iterations: usize,
    /// Stop when the predicted relative reduction of `RMSE²` falls below this (default 1e-10).
    pub tolerance: f64,
    /// Initial trust-region radius, as a share of every bound's width (default 0.25).
    pub initial_radius: f64,
    /// Finite-difference step of the Jacobian, as a share of every bound's width (default 1e-4).
    pub fd_step: f64,
}

impl Default for ParameterFitSettings {
    fn default() -> Self {
        ParameterFitSettings {
            bounds: ParameterBounds::default(),
            foot_forces: FootForces::Calibrated,
            calibration: CalibrationSettings::default(),
            max_iterations: 50,
            tolerance: 1e-10,
            initial_radius: 0.25,
            fd_step: 1e-4,
        }
    }
}

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FittedParameter {
    /// Its name, see [`PARAMETER_NAMES`].
    pub name: String,
    /// Starting value (the model's, clipped into the bounds).
    pub initial: f64,
    /// Fitted value.
    pub value: f64,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
    /// Whether the fit ended on a bound (within 1e-6 of the bound's width).
    pub at_bound: bool,
}

/// The result of the parameter fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParameterFit {
    /// `%rb, %added, C1, v_avg`, in that order.
    pub parameters: Vec<FittedParameter>,
    /// Names of the parameters that ended on a bound.
    pub on_bounds: Vec<String>,
    /// Boat-acceleration RMSE at the starting parameters (m/s²).
    pub rmse_mps2_before: f64,
    /// Boat-acceleration RMSE at the fitted parameters (m/s²).
    pub rmse_mps2_after: f64,
    /// Gauss–Newton iterations made.
    pub iterations: usize,
    /// Whether a stopping test (not the iteration limit) ended the fit.
    pub converged: bool,
    /// Model evaluations made (each one a foot-force calibration with `Calibrated`).
    pub evaluations: usize,
    /// The foot-force correction at the fitted parameters.
    pub correction: FootCorrection,
    /// The fitted constants.
    pub constants: ModelConstants,
    /// The last step program's report; `iterations` totals all step programs.
    pub solver: SolverReport,
}

struct Problem<'a> {
    model: &'a CrewModel,
    settings: &'a ParameterFitSettings,
    bounds: [Interval; 4],
    evaluations: usize,
}

impl Problem<'_> {
    fn constants(&self, x: &[f64]) -> ModelConstants {
        let mut c = self.model.constants.clone();
        let v: Vec<f64> = x.iter().zip(&self.bounds).map(|(s, b)| b.clip(b.lo + s * (b.hi - b.lo))).collect();
        c.rower_boat_fraction = v[0];
        c.added_mass_fraction = v[1];
        c.drag_c1 = v[2];
        c.v_avg = v[3];
        c
    }

    /// `r_acc/√M` (so `‖r‖ = RMSE`) at scaled parameters `x`, and the correction used.
    fn residual(&mut self, x: &[f64]) -> Result<(Vec<f64>, FootCorrection), CalibrationError> {
        self.evaluations += 1;
        let model = self.model.with_constants(&self.constants(x));
        let variant = self.settings.calibration.variant;
        let correction = match &self.settings.foot_forces {
            FootForces::Uncorrected => FootCorrection::identity(&model.crew),
            FootForces::Fixed(c) => c.clone(),
            FootForces::Calibrated => {
                let map = AffineResiduals::from_model(&model, variant, "session")?;
                FootCorrection::from_parameters(&model.crew, &solve(&[map], &self.settings.calibration)?.parameters)?
            }
        };
        let e = model.evaluate(&correction, variant)?;
        let root = (model.samples() as f64).sqrt();
        let r: Vec<f64> = model.measured_boat_accel().iter().zip(&e.boat_accel).map(|(m, x)| (m - x) / root).collect();
        if r.iter().any(|v| !v.is_finite()) {
            return Err(CalibrationError::NonFinite {
                session: "session".to_owned(),
                what: "boat-acceleration residual of the parameter fit".to_owned(),
            });
        }
        Ok((r, correction))
    }

    /// The Jacobian of [`Problem::residual`] at `x` (residual `r`), column by
    /// column: central differences of step `fd_step` where both sides fit in
    /// `[0, 1]`, else one-sided; zero for a parameter held fixed (`!free`).
    fn jacobian(&mut self, x: &[f64], r: &[f64], free: &[bool]) -> Result<Vec<Vec<f64>>, CalibrationError> {
        let h = self.settings.fd_step;
        let mut columns = Vec::with_capacity(4);
        for j in 0..4 {
            if !free[j] {
                columns.push(vec![0.0; r.len()]);
                continue;
            }
            let (up, down) = ((x[j] + h).min(1.0), (x[j] - h).max(0.0));
            let mut xu = x.to_vec();
            xu[j] = up;
            let mut xd = x.to_vec();
            xd[j] = down;
            let ru = if up > x[j] { self.residual(&xu)?.0 } else { r.to_vec() };
            let rd = if down < x[j] { self.residual(&xd)?.0 } else { r.to_vec() };
            columns.push(ru.iter().zip(&rd).map(|(a, b)| (a - b) / (up - down)).collect());
        }
        Ok(columns)
    }
}

/// The settings' bounds (each finite and ordered), after checking every setting.
fn check_settings(settings: &ParameterFitSettings) -> Result<[Interval; 4], CalibrationError> {
    let bounds = settings.bounds.as_array();
    for (b, name) in bounds.iter().zip(PARAMETER_NAMES) {
        b.validate(name)?;
        if !(b.lo.is_finite() && b.hi.is_finite()) {
            return Err(CalibrationError::InvalidSetting {
                name: format!("bounds.{name}"),
                value: format!("[{}, {}]", b.lo, b.hi),
                limit: "both ends must be finite".to_owned(),
            });
        }
    }
    settings.calibration.validate()?;
    let positive = |name: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(CalibrationError::InvalidSetting {
                name: name.to_owned(),
                value: format!("{v}"),
                limit: "must be a finite number > 0".to_owned(),
            })
        }
    };
    positive("tolerance", settings.tolerance)?;
    positive("initial_radius", settings.initial_radius)?;
    positive("fd_step", settings.fd_step)?;
    Ok(bounds)
}

fn squared(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// Fits `%rb, %added, C1, v_avg` to minimise the boat-acceleration RMSE of
/// the best model (calibrated, uncorrected or with a fixed correction, see
/// [`FootForces`]), starting from the model's constants.
///
/// Parameters are scaled to `[0, 1]` by their bounds. Each iteration takes a
/// central-difference Jacobian `J` of the residual `r` and solves the
/// bounded least-squares step `min ‖J δ + r‖²` inside the bounds and the
/// trust region `|δ_j| ≤ Δ` with clarabel; the step is accepted when it
/// reduces `RMSE²`, and `Δ` shrinks or grows with the ratio of actual to
/// predicted reduction. Parameters that end on a bound are flagged.
///
/// # Errors
/// Invalid bounds, a missing foot force, a failed step program, or a non-finite residual.
pub fn fit_parameters(model: &CrewModel, settings: &ParameterFitSettings) -> Result<ParameterFit, CalibrationError> {
    let bounds = check_settings(settings)?;
    let start = [model.constants.rower_boat_fraction, model.constants.added_mass_fraction, model.constants.drag_c1, model.constants.v_avg];
    let scaled = |v: f64, b: &Interval| if b.hi > b.lo { ((b.clip(v) - b.lo) / (b.hi - b.lo)).clamp(0.0, 1.0) } else { 0.0 };
    let mut x: Vec<f64> = start.iter().zip(&bounds).map(|(v, b)| scaled(*v, b)).collect();
    let free: Vec<bool> = bounds.iter().map(|b| b.hi > b.lo).collect();
    let mut problem = Problem { model, settings, bounds, evaluations: 0 };
    let (mut r, mut correction) = problem.residual(&x)?;
    let mut f = squared(&r);
    let rmse_before = f.sqrt();
    let mut radius = settings.initial_radius.min(1.0);
    let step_solver =
        SolverSettings { tolerance: settings.calibration.solver.tolerance, max_iterations: settings.calibration.solver.max_iterations };
    let mut solver =
        SolverReport { name: "clarabel".to_owned(), status: crate::SolveStatus::Solved, iterations: 0, tolerance: step_solver.tolerance };
    let mut total_iterations = 0u32;
    let (mut iterations, mut converged) = (0, false);
    while iterations < settings.max_iterations {
        iterations += 1;
        let columns = problem.jacobian(&x, &r, &free)?;
        let step_bounds: Vec<Interval> = (0..4)
            .map(|j| if free[j] { Interval::new((-radius).max(-x[j]), radius.min(1.0 - x[j])) } else { Interval::new(0.0, 0.0) })
            .collect();
        let (delta, report) = bounded_least_squares(&columns, &r, &step_bounds, &step_solver)?;
        total_iterations += report.iterations;
        solver = report;
        let model_r: Vec<f64> = (0..r.len()).map(|i| r[i] + (0..4).map(|j| columns[j][i] * delta[j]).sum::<f64>()).collect();
        let predicted = f - squared(&model_r);
        let step = delta.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        if predicted <= settings.tolerance * f || step <= 1e-12 {
            converged = true;
            break;
        }
        // Within 1e-7 of a bound (in units of its width) counts as on it: the
        // interior-point step stops just short of an active bound.
        let snap = |v: f64| {
            if v < 1e-7 {
                0.0
            } else if v > 1.0 - 1e-7 {
                1.0
            } else {
                v
            }
        };
        let trial: Vec<f64> = x.iter().zip(&delta).map(|(a, d)| snap((a + d).clamp(0.0, 1.0))).collect();
        let (r_trial, c_trial) = problem.residual(&trial)?;
        let f_trial = squared(&r_trial);
        let ratio = (f - f_trial) / predicted;
        if ratio > 1e-4 {
            let relative = (f - f_trial) / f.max(f64::MIN_POSITIVE);
            x = trial;
            r = r_trial;
            f = f_trial;
            correction = c_trial;
            if ratio > 0.75 && step >= 0.99 * radius {
                radius = (2.0 * radius).min(1.0);
            }
            if relative <= settings.tolerance {
                converged = true;
                break;
            }
        }
        if ratio < 0.25 {
            radius = 0.25 * step.min(radius);
            if radius < 1e-10 {
                converged = true;
                break;
            }
        }
    }
    solver.iterations = total_iterations;
    let constants = problem.constants(&x);
    let values = [constants.rower_boat_fraction, constants.added_mass_fraction, constants.drag_c1, constants.v_avg];
    let parameters: Vec<FittedParameter> = (0..4)
        .map(|j| FittedParameter {
            name: PARAMETER_NAMES[j].to_owned(),
            initial: bounds[j].clip(start[j]),
            value: values[j],
            lo: bounds[j].lo,
            hi: bounds[j].hi,
            at_bound: bounds[j].on_bound(values[j], 1e-6),
        })
        .collect();
    Ok(ParameterFit {
        on_bounds: parameters.iter().filter(|p| p.at_bound).map(|p| p.name.clone()).collect(),
        parameters,
        rmse_mps2_before: rmse_before,
        rmse_mps2_after: f.sqrt(),
        iterations,
        converged,
        evaluations: problem.evaluations,
        correction,
        constants,
        solver,
    })
}
