//! The convex programs, solved with clarabel.
//!
//! clarabel solves `min ½xᵀPx + qᵀx  s.t.  A x + s = b,  s ∈ K`. The foot-force
//! calibration is either the thesis' second-order-cone program (docs/model.md §6.1)
//! or a weighted bounded least-squares problem written without squaring its
//! conditioning (unknowns `[p; ρ]`, `P = blkdiag(0, I)`, equality rows
//! `ρ = W(A p + b)`). The same least-squares program takes the steps of the
//! model-parameter fit.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use serde::Serialize;

use crate::status::{SolveStatus, SolverReport};
use crate::{AffineResiduals, CalibrationError, CalibrationSettings, Interval, Objective, SolverSettings};

/// The solution of a foot-force program.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Solution {
    /// `[g_1, o_1, …, g_N, o_N]`, offsets in N, clipped to the bounds.
    pub parameters: Vec<f64>,
    /// The objective at `parameters`, recomputed from the residual map:
    /// `Σ_s [RMSE_s + Σ_i |r_ret,i,s|]` for the thesis objective,
    /// `Σ_s ‖W_s r_s‖²` for least squares.
    pub objective: f64,
    /// The solver's report.
    pub solver: SolverReport,
}

/// The constraint rows of a clarabel program, cone by cone.
struct Rows {
    columns: usize,
    row_index: Vec<usize>,
    column_index: Vec<usize>,
    values: Vec<f64>,
    rhs: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
}

impl Rows {
    fn new(columns: usize) -> Rows {
        Rows { columns, row_index: Vec::new(), column_index: Vec::new(), values: Vec::new(), rhs: Vec::new(), cones: Vec::new() }
    }

    /// Appends one row `Σ v·x_j` with right-hand side `rhs` (zeros are skipped).
    fn push(&mut self, entries: impl IntoIterator<Item = (usize, f64)>, rhs: f64) {
        let row = self.rhs.len();
        for (j, v) in entries {
            if v != 0.0 {
                self.row_index.push(row);
                self.column_index.push(j);
                self.values.push(v);
            }
        }
        self.rhs.push(rhs);
    }

    /// Box bounds `lo ≤ x_j ≤ hi` as non-negative rows; infinite ends are left out.
    fn push_bounds(&mut self, bounds: &[(usize, Interval)]) {
        let start = self.rhs.len();
        for &(j, b) in bounds {
            if b.hi.is_finite() {
                self.push([(j, 1.0)], b.hi);
            }
            if b.lo.is_finite() {
                self.push([(j, -1.0)], -b.lo);
            }
        }
        self.close_nonnegative(start);
    }

    fn close_nonnegative(&mut self, start: usize) {
        let n = self.rhs.len() - start;
        if n > 0 {
            self.cones.push(SupportedConeT::NonnegativeConeT(n));
        }
    }
}

fn clarabel_settings(solver: &SolverSettings) -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        max_iter: solver.max_iterations,
        tol_gap_abs: solver.tolerance,
        tol_gap_rel: solver.tolerance,
        tol_feas: solver.tolerance,
        max_threads: 1,
        ..DefaultSettings::default()
    }
}

/// clarabel's default tolerance, the fallback when the tight one stalls.
const FALLBACK_TOLERANCE: f64 = 1e-8;

/// Solves `min ½ Σ_{j ∈ squares} x_j² + qᵀx` subject to `rows`; returns `x`.
///
/// When clarabel stalls just short of the requested tolerance (status
/// `AlmostSolved` or `InsufficientProgress`), the program is solved once more
/// at clarabel's default tolerance 1e-8; the report gives the tolerance that
/// was met. Any other status, or a second failure, is an error naming the status.
fn run(
    problem: &str,
    q: Vec<f64>,
    squares: std::ops::Range<usize>,
    rows: Rows,
    solver: &SolverSettings,
) -> Result<(Vec<f64>, SolverReport), CalibrationError> {
    let n = rows.columns;
    let p = CscMatrix::new_from_triplets(n, n, squares.clone().collect(), squares.clone().collect(), vec![1.0; squares.len()]);
    let a = CscMatrix::new_from_triplets(rows.rhs.len(), n, rows.row_index, rows.column_index, rows.values);
    let mut tolerance = solver.tolerance;
    let mut first_failure: Option<(SolveStatus, u32)> = None;
    let mut total_iterations = 0;
    loop {
        let attempt = SolverSettings { tolerance, ..*solver };
        let mut s = DefaultSolver::new(&p, &q, &a, &rows.rhs, &rows.cones, clarabel_settings(&attempt))
            .map_err(|e| CalibrationError::SolverSetup { problem: problem.to_owned(), message: e.to_string() })?;
        s.solve();
        let status = s.solution.status;
        total_iterations += s.solution.iterations;
        if status == SolverStatus::Solved && s.solution.x.iter().all(|v| v.is_finite()) {
            let report = SolverReport { name: "clarabel".to_owned(), status: SolveStatus::Solved, iterations: total_iterations, tolerance };
            return Ok((s.solution.x, report));
        }
        let name = if status == SolverStatus::Solved { SolveStatus::NonFiniteSolution } else { SolveStatus::of(status) };
        let stalled = matches!(status, SolverStatus::AlmostSolved | SolverStatus::InsufficientProgress);
        let (status, iterations) = *first_failure.get_or_insert((name, s.solution.iterations));
        if stalled && tolerance < FALLBACK_TOLERANCE {
            tolerance = FALLBACK_TOLERANCE;
            continue;
        }
        return Err(CalibrationError::NotSolved { problem: problem.to_owned(), status, iterations });
    }
}

/// Solves `min ‖J x + r‖²` subject to `bounds[j].lo ≤ x_j ≤ bounds[j].hi`.
///
/// `columns[j]` is column `j` of `J`; all columns and `r` have the same
/// length. Written as clarabel's QP with unknowns `[x; ρ]`, `ρ = J x + r`,
/// so the conditioning of `J` is not squared. The solution is clipped to the bounds.
///
/// # Errors
/// Mismatched dimensions, or a program clarabel cannot solve.
pub fn bounded_least_squares(
    columns: &[Vec<f64>],
    r: &[f64],
    bounds: &[Interval],
    solver: &SolverSettings,
) -> Result<(Vec<f64>, SolverReport), CalibrationError> {
    if columns.len() != bounds.len() || columns.iter().any(|c| c.len() != r.len()) {
        return Err(CalibrationError::Dimension {
            detail: format!("least squares with {} columns, {} bounds and {} rows", columns.len(), bounds.len(), r.len()),
        });
    }
    for (j, b) in bounds.iter().enumerate() {
        b.validate(&format!("x[{j}]"))?;
    }
    let n = columns.len();
    let m = r.len();
    let mut rows = Rows::new(n + m);
    for i in 0..m {
        rows.push(columns.iter().enumerate().map(|(j, c)| (j, c[i])).chain([(n + i, -1.0)]), -r[i]);
    }
    rows.cones.push(SupportedConeT::ZeroConeT(m));
    rows.push_bounds(&bounds.iter().copied().enumerate().collect::<Vec<_>>());
    let (x, report) = run("bounded least-squares program", vec![0.0; n + m], n..n + m, rows, solver)?;
    Ok((x[..n].iter().zip(bounds).map(|(v, b)| b.clip(*v)).collect(), report))
}

/// Solves the foot-force program of `settings.objective` for one or several
/// sessions' residual maps (one joint `p`), with the bounds and the optional
/// return-error limit of `settings`.
///
/// This is the lower-level entry point: [`crate::calibrate`] and
/// [`crate::calibrate_joint`] build the maps from crew models and call it.
/// Every map must have the same number of parameters, `2N` for `N` rowers.
///
/// If clarabel stalls just short of the requested tolerance (`AlmostSolved`),
/// the program is solved again at clarabel's default tolerance 1e-8 and
/// [`SolverReport::tolerance`] says so; the solution is clipped to the bounds.
///
/// # Errors
///
/// Invalid settings or bounds, mismatched maps, and any clarabel status
/// other than `Solved` (e.g. `PrimalInfeasible` when the return-error limit
/// cannot be met inside the bounds).
pub fn solve(sessions: &[AffineResiduals], settings: &CalibrationSettings) -> Result<Solution, CalibrationError> {
    settings.validate()?;
    let settings = &settings.program();
    let n = check_sessions(sessions, settings)?;
    // Internal unknowns z = p / scale: offsets in units of `offset_scale_n`.
    let scaled = Scaled { n, scale: (0..n).map(|k| if k.is_multiple_of(2) { 1.0 } else { settings.offset_scale_n }).collect() };
    let (x, report) = match settings.objective {
        Objective::Thesis => thesis_program(sessions, settings, &scaled)?,
        Objective::LeastSquares | Objective::Balanced => least_squares_program(sessions, settings, &scaled)?,
    };
    let parameters: Vec<f64> = (0..n).map(|k| settings.bounds.of_parameter(k).clip(x[k] * scaled.scale[k])).collect();
    let objective = objective_value(sessions, &parameters, settings);
    Ok(Solution { parameters, objective, solver: report })
}

/// Every session has the first one's `n = 2N` parameters `[g_1, o_1, …]`
/// (and a final-velocity map where the settings weigh it); returns `n`.
fn check_sessions(sessions: &[AffineResiduals], settings: &CalibrationSettings) -> Result<usize, CalibrationError> {
    let first = sessions.first().ok_or(CalibrationError::NoSessions)?;
    let n = first.parameters();
    if !n.is_multiple_of(2) {
        return Err(CalibrationError::Dimension { detail: format!("{n} parameters: expected [g_1, o_1, …, g_N, o_N]") });
    }
    for (s, block) in sessions.iter().enumerate() {
        block.check()?;
        if block.parameters() != n {
            return Err(CalibrationError::Dimension {
                detail: format!("session {s} has {} parameters, the first {n}", block.parameters()),
            });
        }
    }
    if settings.velocity_weight_s.is_some() {
        if let Some(s) = sessions.iter().position(|b| !b.has_velocity()) {
            return Err(CalibrationError::Dimension {
                detail: format!("session {s} has no final-velocity map, which `velocity_weight_s` needs"),
            });
        }
    }
    Ok(n)
}

/// The programs' unknowns `z = p / scale` (offsets in units of `offset_scale_n`).
struct Scaled {
    /// Parameters, `2N`.
    n: usize,
    /// `p_k / z_k`.
    scale: Vec<f64>,
}

impl Scaled {
    /// The bounds on `z`.
    fn bounds(&self, settings: &CalibrationSettings) -> Vec<(usize, Interval)> {
        (0..self.n)
            .map(|k| {
                let b = settings.bounds.of_parameter(k);
                (k, Interval::new(b.lo / self.scale[k], b.hi / self.scale[k]))
            })
            .collect()
    }

    /// Row `i` of `block`'s return map in `z`, times `factor`.
    fn return_row(&self, block: &AffineResiduals, i: usize, factor: f64) -> Vec<(usize, f64)> {
        (0..self.n).map(|k| (k, factor * block.return_columns[k][i] * self.scale[k])).collect()
    }

    /// Row `i` of `block`'s final-velocity map in `z`, times `factor`.
    fn velocity_row(&self, block: &AffineResiduals, i: usize, factor: f64) -> Vec<(usize, f64)> {
        (0..self.n).map(|k| (k, factor * block.velocity_columns[k][i] * self.scale[k])).collect()
    }
}

/// The thesis' second-order-cone program (docs/model.md §6.1):
/// `x = [z (n); t_0,s (S); t_i,s (Σ N_s); v_i,s (Σ N_s, with a velocity weight)]`,
/// `min Σ t_0,s + Σ t_i,s + w_v Σ v_i,s`.
fn thesis_program(
    sessions: &[AffineResiduals],
    settings: &CalibrationSettings,
    scaled: &Scaled,
) -> Result<(Vec<f64>, SolverReport), CalibrationError> {
    let n = scaled.n;
    let s_count = sessions.len();
    let returns: usize = sessions.iter().map(AffineResiduals::rowers).sum();
    let velocities = if settings.velocity_weight_s.is_some() { returns } else { 0 };
    let columns = n + s_count + returns + velocities;
    let mut rows = Rows::new(columns);
    let start = rows.rhs.len();
    let mut t = n + s_count;
    for block in sessions {
        for i in 0..block.rowers() {
            let c = block.return_constant[i];
            // t ≥ r  ⇔  t − a·z − c ≥ 0;   t ≥ −r  ⇔  t + a·z + c ≥ 0.
            rows.push(scaled.return_row(block, i, 1.0).into_iter().chain([(t, -1.0)]), -c);
            rows.push(scaled.return_row(block, i, -1.0).into_iter().chain([(t, -1.0)]), c);
            if let Some(limit) = settings.return_error_limit_m {
                rows.push(scaled.return_row(block, i, 1.0), limit - c);
                rows.push(scaled.return_row(block, i, -1.0), limit + c);
            }
            t += 1;
        }
    }
    if settings.velocity_weight_s.is_some() {
        for block in sessions {
            for i in 0..block.rowers() {
                let c = block.velocity_constant[i];
                rows.push(scaled.velocity_row(block, i, 1.0).into_iter().chain([(t, -1.0)]), -c);
                rows.push(scaled.velocity_row(block, i, -1.0).into_iter().chain([(t, -1.0)]), c);
                t += 1;
            }
        }
    }
    rows.close_nonnegative(start);
    rows.push_bounds(&scaled.bounds(settings));
    for (s, block) in sessions.iter().enumerate() {
        // ‖C z + d‖ ≤ t_0,s with ‖C z + d‖ = ‖(A z + b)/√M‖, the session's RMSE.
        let root = (block.samples() as f64).sqrt();
        let (c, d) = residual_rows(block, &scaled.scale, 1.0 / root, None, settings.compress);
        rows.push([(n + s, -1.0)], 0.0);
        for (row, constant) in c.iter().zip(&d) {
            rows.push(row.iter().enumerate().map(|(k, v)| (k, -v)), *constant);
        }
        rows.cones.push(SupportedConeT::SecondOrderConeT(1 + d.len()));
    }
    let w_v = settings.velocity_weight_s.unwrap_or(0.0);
    let q = (0..columns)
        .map(|j| {
            if j < n {
                0.0
            } else if j < n + s_count + returns {
                1.0
            } else {
                w_v
            }
        })
        .collect();
    run("thesis second-order-cone program", q, 0..0, rows, &settings.solver)
}

/// The weighted least-squares program: `x = [z (n); ρ (m)]` with
/// `ρ = C z + d`, `‖C z + d‖ = ‖W (A z + b)‖`, `min ½‖ρ‖²`.
fn least_squares_program(
    sessions: &[AffineResiduals],
    settings: &CalibrationSettings,
    scaled: &Scaled,
) -> Result<(Vec<f64>, SolverReport), CalibrationError> {
    let n = scaled.n;
    let blocks: Vec<(Vec<Vec<f64>>, Vec<f64>)> = sessions
        .iter()
        .map(|block| {
            let w_acc = settings.weights.acceleration_weight(block.samples());
            residual_rows(block, &scaled.scale, w_acc, Some((settings.weights.return_error, settings.velocity_weight_s)), settings.compress)
        })
        .collect();
    let m: usize = blocks.iter().map(|(_, d)| d.len()).sum();
    let mut rows = Rows::new(n + m);
    let mut j = n;
    for (c, d) in &blocks {
        for (row, constant) in c.iter().zip(d) {
            rows.push(row.iter().copied().enumerate().chain([(j, -1.0)]), -constant);
            j += 1;
        }
    }
    rows.cones.push(SupportedConeT::ZeroConeT(m));
    if let Some(limit) = settings.return_error_limit_m {
        let start = rows.rhs.len();
        for block in sessions {
            for i in 0..block.rowers() {
                let c = block.return_constant[i];
                rows.push(scaled.return_row(block, i, 1.0), limit - c);
                rows.push(scaled.return_row(block, i, -1.0), limit + c);
            }
        }
        rows.close_nonnegative(start);
    }
    rows.push_bounds(&scaled.bounds(settings));
    run("weighted least-squares program", vec![0.0; n + m], n..n + m, rows, &settings.solver)
}

/// The residual rows `(C, d)` of one session in the scaled unknowns `z = p / scale`:
/// `w_acc·(A_acc S z + b_acc)` stacked over `w_ret·(A_ret S z + b_ret)` when
/// `w_ret` is given (and over `w_vel·(A_vel S z + b_vel)` when `w_vel` is too). With `compress`, they are replaced by the rows of the R
/// factor of the QR factorisation of `[C | d]`, which has the same norm
/// `‖C z + d‖` for every `z` and only `n + 1` rows.
fn residual_rows(
    block: &AffineResiduals,
    scale: &[f64],
    w_acc: f64,
    w_ret: Option<(f64, Option<f64>)>,
    compress: bool,
) -> (Vec<Vec<f64>>, Vec<f64>) {
    let n = scale.len();
    let mut c: Vec<Vec<f64>> = (0..block.samples()).map(|i| (0..n).map(|k| w_acc * block.acc_columns[k][i] * scale[k]).collect()).collect();
    let mut d: Vec<f64> = block.acc_constant.iter().map(|b| w_acc * b).collect();
    if let Some((w, w_vel)) = w_ret {
        for i in 0..block.rowers() {
            c.push((0..n).map(|k| w * block.return_columns[k][i] * scale[k]).collect());
            d.push(w * block.return_constant[i]);
        }
        if let Some(w) = w_vel {
            for i in 0..block.rowers() {
                c.push((0..n).map(|k| w * block.velocity_columns[k][i] * scale[k]).collect());
                d.push(w * block.velocity_constant[i]);
            }
        }
    }
    if !compress || c.len() <= n + 1 {
        return (c, d);
    }
    let augmented = faer::Mat::<f64>::from_fn(c.len(), n + 1, |i, k| if k < n { c[i][k] } else { d[i] });
    let qr = augmented.qr();
    let r = qr.thin_R();
    let rows = (0..n + 1).map(|i| (0..n).map(|k| if k >= i { r[(i, k)] } else { 0.0 }).collect()).collect();
    let constants = (0..n + 1).map(|i| r[(i, n)]).collect();
    (rows, constants)
}

/// The objective of `settings.objective` at `p` over `sessions`.
pub fn objective_value(sessions: &[AffineResiduals], p: &[f64], settings: &CalibrationSettings) -> f64 {
    let settings = &settings.program();
    let w_v = settings.velocity_weight_s.unwrap_or(0.0);
    match settings.objective {
        Objective::Thesis => {
            sessions.iter().map(|b| b.thesis_objective(p) + w_v * b.velocity_residual(p).iter().map(|v| v.abs()).sum::<f64>()).sum()
        }
        Objective::LeastSquares | Objective::Balanced => sessions
            .iter()
            .map(|b| {
                let w_acc = settings.weights.acceleration_weight(b.samples());
                b.weighted_sum_of_squares(p, w_acc, settings.weights.return_error)
                    + w_v * w_v * b.velocity_residual(p).iter().map(|v| v * v).sum::<f64>()
            })
            .sum(),
    }
}
