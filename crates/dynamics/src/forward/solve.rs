//! The periodic steady state of the forward simulation (docs/model.md §8):
//! Newton/Broyden shooting on the start speed, every rower's effort and,
//! for the speed matching, a crew-wide blade factor.

use rayon::prelude::*;
use serde::Serialize;

use super::step::drive_step_s;
use super::{simulate_period, Effort, ForwardCrew, ForwardRower, ForwardSettings, PeriodResult, SimulationFailure};

/// Options of [`solve_periodic`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SolveOptions {
    /// Solve also for a crew-wide factor on every blade coefficient that
    /// makes the mean speed this (m/s): the speed matching of docs/model.md §8.
    pub speed_target_mps: Option<f64>,
    /// The blade factor (fixed, or the first guess with a speed target); 0 = 1.
    pub blade_factor: f64,
    /// First guess of the boat speed at the first catch (m/s); `None`:
    /// from the crew's work and drag.
    pub start_speed_mps: Option<f64>,
    /// First guess of every rower's effort `λ` (`None`: 1 for a kept force,
    /// the geometric estimate for a kept work).
    pub efforts: Option<Vec<f64>>,
    /// A Jacobian to start Broyden's method from (row-major, the unknowns'
    /// order of [`PeriodicState::jacobian`]), e.g. the baseline's.
    pub jacobian: Option<Vec<f64>>,
    /// Keep the converged stroke's trajectory.
    pub keep_trajectory: bool,
    /// Every rower's [`super::ForwardRower::geometric_work_j`] (J), when the
    /// caller has it already (`None`: computed here). It sets the drive's
    /// step and the first guesses of the efforts.
    pub geometric_work_j: Option<Vec<f64>>,
    /// The drive's integration step (s), e.g. the step of the baseline's
    /// solve, so that an unchanged crew repeats its stroke exactly and a
    /// sweep's configurations share one discretisation. It is used unless the
    /// crew is so much stiffer that it needs a step below 0.7 of it.
    pub step_s: Option<f64>,
}

/// A converged periodic stroke.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PeriodicState {
    /// Boat speed at the first catch, `v_b(0) = v_b(T)` (m/s).
    pub start_speed_mps: f64,
    /// Every rower's effort `λ_i`.
    pub efforts: Vec<f64>,
    /// The crew-wide blade factor (1 unless solved for).
    pub blade_factor: f64,
    /// Simulated strokes used (Jacobian columns included).
    pub iterations: usize,
    /// `|v(T) − v(0)|` at the solution (m/s).
    pub residual_mps: f64,
    /// Worst `|W_i − W_i,target|/W_i,target` at the solution.
    pub work_residual: f64,
    /// `|v̄ − v̄_target|/v̄_target` (0 without a target).
    pub speed_residual: f64,
    /// The converged stroke.
    pub result: PeriodResult,
    /// The last Jacobian of the residuals in the unknowns `[v0, λ_i of the
    /// rowers who keep their work…, blade factor (with a target)]`, row-major.
    #[serde(skip)]
    pub jacobian: Vec<f64>,
    /// The drive's integration step (s).
    pub step_s: f64,
}

/// The layout of the unknowns.
struct Layout {
    work_rowers: Vec<usize>,
    with_factor: bool,
}

impl Layout {
    fn size(&self) -> usize {
        1 + self.work_rowers.len() + usize::from(self.with_factor)
    }
}

/// Finds the periodic steady state of `crew` (docs/model.md §8): `v_b(T) = v_b(0)`,
/// each rower with [`Effort::Work`] at her target work per stroke, and with
/// [`SolveOptions::speed_target_mps`] the mean speed at the target, by
/// Broyden's method from a forward-difference (or given) Jacobian, with
/// absolute tolerances ([`ForwardSettings::tolerance_mps`],
/// [`ForwardSettings::tolerance_relative`]). The drive's step is fixed for
/// the whole solve, so the residuals are smooth in the unknowns down to
/// the event location's accuracy; a solve that can get no closer stops at
/// the looser [`ForwardSettings::rough_tolerance_mps`] and
/// [`ForwardSettings::rough_tolerance_relative`], and the residuals it
/// reached are in the [`PeriodicState`].
///
/// # Errors
/// A [`SimulationFailure`]: the crew is invalid, a stroke fails (naming the
/// rower and why), or no convergence within
/// [`ForwardSettings::max_iterations`] ([`SimulationFailure::NotPeriodic`]).
pub fn solve_periodic(crew: &ForwardCrew, settings: &ForwardSettings, options: &SolveOptions) -> Result<PeriodicState, SimulationFailure> {
    crew.validate(settings)?;
    let factor0 = if options.blade_factor > 0.0 { options.blade_factor } else { 1.0 };
    // The step from the crew alone (not from the first guess), so that
    // one crew always gives the same discrete stroke.
    let geometric: Vec<f64> = match &options.geometric_work_j {
        Some(g) if g.len() == crew.rowers.len() => g.clone(),
        _ => crew.rowers.iter().map(ForwardRower::geometric_work_j).collect(),
    };
    let nominal: Vec<f64> = crew
        .rowers
        .iter()
        .zip(&geometric)
        .map(|(r, g)| match r.effort {
            Effort::Force(l) => l,
            Effort::Work(w) => w / g.max(1e-9),
        })
        .collect();
    let nominal_speed = speed_estimate(crew, &nominal, &geometric);
    let guess = FirstGuess { efforts: &nominal, geometric_work_j: &geometric };
    let step_for = |factor: f64| {
        let h = drive_step_s(crew, settings, &nominal, factor, nominal_speed);
        match options.step_s.filter(|m| *m > 0.0) {
            Some(given) if h >= 0.7 * given => given,
            _ => h,
        }
    };
    let mut step_s = step_for(factor0);
    let mut state = solve_with_step(crew, settings, options, step_s, &guess)?;
    // A fitted blade factor may make the oar stiffer than the first guess
    // did: solve again, from the solution, with the step it needs.
    for _ in 0..3 {
        if options.speed_target_mps.is_none() || options.step_s.is_some() {
            break;
        }
        let needed = step_for(state.blade_factor);
        if needed >= 0.99 * step_s {
            break;
        }
        step_s = needed;
        let warm = SolveOptions {
            start_speed_mps: Some(state.start_speed_mps),
            efforts: Some(state.efforts.clone()),
            blade_factor: state.blade_factor,
            jacobian: Some(state.jacobian.clone()),
            ..options.clone()
        };
        let used = state.iterations;
        state = solve_with_step(crew, settings, &warm, step_s, &guess)?;
        state.iterations += used;
    }
    Ok(state)
}

/// The crew's own first guesses: every rower's effort from her kept force
/// or work and geometric work, and the geometric works (J).
struct FirstGuess<'a> {
    efforts: &'a [f64],
    geometric_work_j: &'a [f64],
}

/// [`solve_periodic`] with a given drive step: Newton/Broyden on the
/// shooting residuals, backtracking on failed or worse strokes.
fn solve_with_step(
    crew: &ForwardCrew,
    settings: &ForwardSettings,
    options: &SolveOptions,
    step_s: f64,
    guess: &FirstGuess,
) -> Result<PeriodicState, SimulationFailure> {
    let (mut shooting, mut x) = Shooting::new(crew, settings, options, step_s, guess)?;
    let n = x.len();
    let (mut r, mut result) = shooting.evaluate(&x, false)?;
    let mut jacobian = match &options.jacobian {
        Some(j) if j.len() == n * n && j.iter().all(|v| v.is_finite()) => j.clone(),
        _ => shooting.jacobian(&x, &r, DIFFERENCE)?,
    };
    let mut since_reset = 0usize;
    let mut wide_done = false;
    let mut reason = String::new();
    while shooting.strokes < settings.max_iterations {
        if shooting.converged(&r) {
            break;
        }
        let dx = match lu_solve(&jacobian, &r, n) {
            Some(d) => d,
            None => {
                reason = "the Jacobian is singular".to_owned();
                jacobian = shooting.jacobian(&x, &r, DIFFERENCE)?;
                match lu_solve(&jacobian, &r, n) {
                    Some(d) => d,
                    None => break,
                }
            }
        };
        reason.clear();
        let Some((trial, rt, res)) = shooting.line_search(&x, &dx, &r, wide_done, &mut reason) else {
            // Broyden's updates may have spoiled the Jacobian, or the root
            // lies past a kink of the discrete stroke (where a step size
            // meets its bound) that a one-sided derivative cannot see: once,
            // a secant Jacobian over a hundred times the usual difference.
            if wide_done || shooting.strokes + n >= settings.max_iterations {
                break;
            }
            wide_done = true;
            match shooting.jacobian(&x, &r, WIDE_DIFFERENCE) {
                Ok(j) => jacobian = j,
                Err(e) => {
                    reason = format!("a stroke of the Jacobian failed: {e}");
                    break;
                }
            }
            since_reset = 0;
            continue;
        };
        let s: Vec<f64> = trial.iter().zip(&x).map(|(a, b)| a - b).collect();
        since_reset += 1;
        if since_reset > 8 {
            jacobian = shooting.jacobian(&trial, &rt, DIFFERENCE)?;
            since_reset = 0;
        } else {
            broyden_update(&mut jacobian, &s, &rt, &r);
        }
        x = trial;
        r = rt;
        result = res;
    }
    shooting.state(x, r, result, jacobian, reason)
}

/// `‖r‖₂`.
fn norm(r: &[f64]) -> f64 {
    r.iter().map(|e| e * e).sum::<f64>().sqrt()
}

/// Broyden's ("good") rank-one update after the step `s` took the
/// residuals from `r` to `rt`: `J += (Δr − J·s)·sᵀ/(sᵀs)`.
fn broyden_update(jacobian: &mut [f64], s: &[f64], rt: &[f64], r: &[f64]) {
    let n = s.len();
    let ss: f64 = s.iter().map(|v| v * v).sum();
    if !(ss > 0.0) {
        return;
    }
    for row in 0..n {
        let js: f64 = (0..n).map(|c| jacobian[row * n + c] * s[c]).sum();
        let y = rt[row] - r[row];
        let f = (y - js) / ss;
        for c in 0..n {
            jacobian[row * n + c] += f * s[c];
        }
    }
}

/// An accepted trial of the line search: the unknowns, their residuals and the stroke.
type Trial = (Vec<f64>, Vec<f64>, PeriodResult);

/// The shooting problem at one drive step: the unknowns
/// `[v_b(0), efforts of the rowers who keep their work…, blade factor]`
/// and their residuals `[v_b(T) − v_b(0), relative work errors…, relative
/// speed error]`, one simulated stroke each.
struct Shooting<'a> {
    crew: &'a ForwardCrew,
    settings: &'a ForwardSettings,
    options: &'a SolveOptions,
    layout: Layout,
    /// Every rower's effort; those of the rowers who keep their work are unknowns.
    efforts: Vec<f64>,
    /// The blade factor when it is no unknown.
    factor0: f64,
    step_s: f64,
    /// Strokes simulated so far.
    strokes: usize,
}

impl<'a> Shooting<'a> {
    /// The problem and its first unknowns: the given start speed, efforts
    /// and blade factor, else the crew's own guesses.
    fn new(
        crew: &'a ForwardCrew,
        settings: &'a ForwardSettings,
        options: &'a SolveOptions,
        step_s: f64,
        guess: &FirstGuess,
    ) -> Result<(Shooting<'a>, Vec<f64>), SimulationFailure> {
        let layout = Layout {
            work_rowers: crew.rowers.iter().enumerate().filter(|(_, r)| matches!(r.effort, Effort::Work(_))).map(|(i, _)| i).collect(),
            with_factor: options.speed_target_mps.is_some(),
        };
        if let Some(target) = options.speed_target_mps {
            if !(target > 0.0 && target.is_finite()) {
                return Err(SimulationFailure::Invalid(format!("speed target {target} m/s must be > 0")));
            }
        }
        let n = layout.size();
        let factor0 = if options.blade_factor > 0.0 { options.blade_factor } else { 1.0 };
        let mut efforts: Vec<f64> = match &options.efforts {
            Some(e) if e.len() == crew.rowers.len() => e.clone(),
            _ => guess.efforts.to_vec(),
        };
        for (e, r) in efforts.iter_mut().zip(&crew.rowers) {
            if let Effort::Force(l) = r.effort {
                *e = l;
            }
        }
        let v0 = options
            .start_speed_mps
            .filter(|v| v.is_finite() && *v > 0.0)
            .unwrap_or_else(|| speed_estimate(crew, &efforts, guess.geometric_work_j));
        let mut x = vec![0.0; n];
        x[0] = v0;
        for (k, &i) in layout.work_rowers.iter().enumerate() {
            x[1 + k] = efforts[i];
        }
        if layout.with_factor {
            x[n - 1] = factor0;
        }
        Ok((Shooting { crew, settings, options, layout, efforts, factor0, step_s, strokes: 0 }, x))
    }

    /// Every rower's effort at the unknowns `x`.
    fn efforts_at(&self, x: &[f64]) -> Vec<f64> {
        let mut e = self.efforts.clone();
        for (k, &i) in self.layout.work_rowers.iter().enumerate() {
            e[i] = x[1 + k];
        }
        e
    }

    /// The blade factor at the unknowns `x`.
    fn factor_at(&self, x: &[f64]) -> f64 {
        if self.layout.with_factor {
            x[x.len() - 1]
        } else {
            self.factor0
        }
    }

    /// The residuals at `x` and the stroke they come from (its trajectory when `keep`).
    fn evaluate(&mut self, x: &[f64], keep: bool) -> Result<(Vec<f64>, PeriodResult), SimulationFailure> {
        self.strokes += 1;
        self.residuals(x, keep)
    }

    /// [`Shooting::evaluate`] without counting the stroke.
    fn residuals(&self, x: &[f64], keep: bool) -> Result<(Vec<f64>, PeriodResult), SimulationFailure> {
        let n = x.len();
        let e = self.efforts_at(x);
        let factor = self.factor_at(x);
        if !(factor > 0.0) {
            return Err(SimulationFailure::NotPeriodic {
                iterations: 0,
                residual_mps: f64::NAN,
                work_residual: f64::NAN,
                reason: format!("the blade factor went to {factor}"),
            });
        }
        let result = simulate_period(self.crew, self.settings, x[0], &e, factor, self.step_s, keep)?;
        let mut r = vec![0.0; n];
        r[0] = result.end_speed_mps - x[0];
        for (k, &i) in self.layout.work_rowers.iter().enumerate() {
            let Effort::Work(target) = self.crew.rowers[i].effort else { continue };
            r[1 + k] = (result.rowers[i].handle_j - target) / target;
        }
        if let Some(target) = self.options.speed_target_mps {
            r[n - 1] = (result.mean_speed_mps - target) / target;
        }
        Ok((r, result))
    }

    /// The forward-difference Jacobian at `x` (residuals `r`).
    fn jacobian(&mut self, x: &[f64], r: &[f64], relative_step: f64) -> Result<Vec<f64>, SimulationFailure> {
        let (jacobian, strokes) = fd_jacobian(&|x: &[f64]| self.residuals(x, false).map(|(r, _)| r), x, r, relative_step);
        self.strokes += strokes;
        jacobian
    }

    fn converged(&self, r: &[f64]) -> bool {
        r[0].abs() <= self.settings.tolerance_mps && r[1..].iter().all(|e| e.abs() <= self.settings.tolerance_relative)
    }

    fn rough(&self, r: &[f64]) -> bool {
        r[0].abs() <= self.settings.rough_tolerance_mps && r[1..].iter().all(|e| e.abs() <= self.settings.rough_tolerance_relative)
    }

    /// Along the Newton step `−dx` from `x`, the first trial (halving the
    /// step) whose residual is smaller, or any below a tenth of the step;
    /// `None` when none is, `reason` saying why.
    fn line_search(&mut self, x: &[f64], dx: &[f64], r: &[f64], wide_done: bool, reason: &mut String) -> Option<Trial> {
        let mut scale = 1.0;
        for _ in 0..8 {
            if scale < 0.1 && !wide_done && !reason.starts_with("a trial stroke failed") {
                // No descent along this direction: a better Jacobian first.
                break;
            }
            let trial: Vec<f64> = x.iter().zip(dx).map(|(a, d)| a - scale * d).collect();
            match self.evaluate(&trial, false) {
                Ok((rt, res)) if norm(&rt) < norm(r) || scale < 0.1 => return Some((trial, rt, res)),
                Ok(_) => *reason = "the residual did not fall along the Newton step".to_owned(),
                Err(e) => *reason = format!("a trial stroke failed: {e}"),
            }
            scale *= 0.5;
        }
        None
    }

    /// The state the solve reached at `x`, or why it is none.
    fn state(
        mut self,
        x: Vec<f64>,
        r: Vec<f64>,
        mut result: PeriodResult,
        jacobian: Vec<f64>,
        mut reason: String,
    ) -> Result<PeriodicState, SimulationFailure> {
        let (settings, layout, n) = (self.settings, &self.layout, x.len());
        let work_residual =
            if layout.work_rowers.is_empty() { 0.0 } else { r[1..1 + layout.work_rowers.len()].iter().fold(0.0f64, |m, e| m.max(e.abs())) };
        if !self.converged(&r) && !self.rough(&r) {
            if reason.is_empty() {
                reason = format!("not converged within {} strokes", settings.max_iterations);
            }
            if layout.with_factor {
                reason =
                    format!("{reason}; the blade factor reached {:.3}, the mean speed {:+.2} % off its target", x[n - 1], 100.0 * r[n - 1]);
            }
            return Err(SimulationFailure::NotPeriodic { iterations: self.strokes, residual_mps: r[0], work_residual, reason });
        }
        for &i in &layout.work_rowers {
            let a = &result.rowers[i];
            if !(a.effort > 0.0) {
                let Effort::Work(target) = self.crew.rowers[i].effort else { continue };
                return Err(SimulationFailure::NoWork { seat: a.seat, work_j: a.handle_j, target_j: target, effort: a.effort });
            }
        }
        if self.options.keep_trajectory {
            result = self.evaluate(&x, true)?.1;
        }
        let with_factor = self.layout.with_factor;
        Ok(PeriodicState {
            start_speed_mps: x[0],
            efforts: self.efforts_at(&x),
            blade_factor: self.factor_at(&x),
            iterations: self.strokes,
            residual_mps: r[0].abs(),
            work_residual,
            speed_residual: if with_factor { r[n - 1].abs() } else { 0.0 },
            result,
            jacobian,
            step_s: self.step_s,
        })
    }
}

/// The forward difference of the Jacobian, relative to each unknown.
const DIFFERENCE: f64 = 1e-6;
/// The wide one, after a failed line search.
const WIDE_DIFFERENCE: f64 = 1e-4;

/// The forward-difference Jacobian of `residuals` at `x` (residuals `r`),
/// row-major, and the strokes it simulated. The columns are independent
/// strokes, simulated side by side on the machine's cores; a failure is
/// the first failing column's, with the strokes up to it counted, as if
/// the columns had been simulated one after the other.
fn fd_jacobian(
    residuals: &(impl Fn(&[f64]) -> Result<Vec<f64>, SimulationFailure> + Sync),
    x: &[f64],
    r: &[f64],
    relative_step: f64,
) -> (Result<Vec<f64>, SimulationFailure>, usize) {
    let n = x.len();
    let steps: Vec<f64> = x.iter().map(|v| relative_step * v.abs().max(1e-3)).collect();
    let columns: Vec<Result<Vec<f64>, SimulationFailure>> = (0..n)
        .into_par_iter()
        .map(|c| {
            let mut xp = x.to_vec();
            xp[c] += steps[c];
            residuals(&xp)
        })
        .collect();
    let mut j = vec![0.0; n * n];
    for (c, column) in columns.into_iter().enumerate() {
        match column {
            Ok(rp) => {
                for row in 0..n {
                    j[row * n + c] = (rp[row] - r[row]) / steps[c];
                }
            }
            Err(e) => return (Err(e), c + 1),
        }
    }
    (Ok(j), n)
}

/// Solves `A x = b` (dense, row-major, `n × n`) by Gaussian elimination with
/// partial pivoting; `None` when singular.
fn lu_solve(a: &[f64], b: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut m = a.to_vec();
    let mut x = b.to_vec();
    for col in 0..n {
        let pivot = (col..n).max_by(|&p, &q| m[p * n + col].abs().total_cmp(&m[q * n + col].abs()))?;
        if !(m[pivot * n + col].abs() > 1e-300) {
            return None;
        }
        if pivot != col {
            for c in 0..n {
                m.swap(col * n + c, pivot * n + c);
            }
            x.swap(col, pivot);
        }
        for row in col + 1..n {
            let f = m[row * n + col] / m[col * n + col];
            if f != 0.0 {
                for c in col..n {
                    m[row * n + c] -= f * m[col * n + c];
                }
                x[row] -= f * x[col];
            }
        }
    }
    for row in (0..n).rev() {
        let mut s = x[row];
        for c in row + 1..n {
            s -= m[row * n + c] * x[c];
        }
        x[row] = s / m[row * n + row];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// A first guess of the steady speed: drag balances ~75 % of the crew's
/// handle power, `C1·v³ = 0.75·ΣW/T`.
fn speed_estimate(crew: &ForwardCrew, efforts: &[f64], geometric_work_j: &[f64]) -> f64 {
    let work: f64 = crew
        .rowers
        .iter()
        .zip(efforts.iter().zip(geometric_work_j))
        .map(|(r, (e, g))| match r.effort {
            Effort::Work(w) => w,
            Effort::Force(_) => e * g,
        })
        .sum();
    let v = (0.75 * work / crew.period_s / crew.drag_c1.max(1e-9)).cbrt();
    if v.is_finite() && v > 0.5 {
        v
    } else {
        4.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Jacobian's columns, simulated side by side, are the forward
    /// differences column by column; a failing column is the first in
    /// column order, with the strokes up to it counted, as one after the other.
    #[test]
    fn jacobian_columns_side_by_side_are_counted_as_one_after_the_other() {
        let linear = |x: &[f64]| -> Result<Vec<f64>, SimulationFailure> { Ok(vec![2.0 * x[0] + x[2], x[1] - 3.0 * x[2], x[0] * 0.5]) };
        let x = [1.0, 2.0, 4.0];
        let r = linear(&x).expect("residuals");
        let (jacobian, strokes) = fd_jacobian(&linear, &x, &r, 1e-6);
        let expected = [2.0, 0.0, 1.0, 0.0, 1.0, -3.0, 0.5, 0.0, 0.0];
        let jacobian = jacobian.expect("jacobian");
        assert_eq!(strokes, 3);
        for (a, b) in jacobian.iter().zip(expected) {
            assert!((a - b).abs() < 1e-6, "{jacobian:?}");
        }
        // Columns 1 and 2 fail: column 1's failure, two strokes counted.
        let failing = |x: &[f64]| -> Result<Vec<f64>, SimulationFailure> {
            match (x[1] > 2.0, x[2] > 4.0) {
                (true, _) => Err(SimulationFailure::Invalid("column 1".to_owned())),
                (_, true) => Err(SimulationFailure::Invalid("column 2".to_owned())),
                _ => linear(x),
            }
        };
        let (jacobian, strokes) = fd_jacobian(&failing, &x, &r, 1e-6);
        assert_eq!(strokes, 2);
        assert!(matches!(jacobian, Err(SimulationFailure::Invalid(ref m)) if m == "column 1"), "{jacobian:?}");
    }
}
