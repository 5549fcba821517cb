//! Best-configuration search within the ranges of a grid (docs/model.md §7,
//! sweeps): the best grid point, then successive refinement around it.

use serde::Serialize;

use crate::error::{GridError, RiggingError};
use crate::grid::{Axis, Grid};
use crate::model::RiggingModel;
use crate::optimise::{compass_search, OptimiseOptions};
use crate::search::{report, Found, RefinedBest};
use crate::sweep::run_sweep;

/// Axes up to which [`refine_best`] polls the full 3^d neighbourhood.
pub const FULL_STENCIL_AXES: usize = 4;

/// Options of [`refine_best`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RefineOptions {
    /// How many times the step is halved after the grid (default 6: the
    /// optimum is resolved to 1/64 of the grid spacing).
    pub halvings: usize,
    /// Moves allowed per step size before halving (default 50).
    pub max_moves: usize,
    /// Threads (0 = all cores).
    pub threads: usize,
}

impl Default for RefineOptions {
    /// 6 halvings (the step ends at 1/64 of the grid spacing: below a
    /// millimetre on a centimetre grid), at most 50 moves per step size
    /// (a bound that a convex speed surface never reaches), all cores.
    fn default() -> Self {
        RefineOptions { halvings: 6, max_moves: 50, threads: 0 }
    }
}

/// Finds the fastest feasible configuration within the ranges of `grid`'s
/// axes (each axis' smallest to largest value): evaluates the grid, then
/// around the best point evaluates the 3^d neighbourhood `x ± h` (clamped to
/// the ranges) with `h` the grid spacing halved, moves to a better point
/// while there is one, halves `h` again, `options.halvings` times. Every
/// evaluation is a parallel [`run_sweep`] in the model's mode (so
/// infeasible points are skipped with the same checks). With more than
/// [`FULL_STENCIL_AXES`] axes the 3^d neighbourhood would explode: the
/// refinement is then the projected compass search of
/// [`crate::optimise_bounded`] (2d polls per step) from the grid's best.
/// Errors if no grid point is feasible.
///
/// # Errors
/// No feasible configuration to start from, or a failed sweep.
pub fn refine_best(model: &RiggingModel, grid: &Grid, options: &RefineOptions) -> Result<RefinedBest, RiggingError> {
    let seats = model.seats();
    let mut sink = std::io::sink();
    let start = run_sweep(model, grid, options.threads, &mut sink)?;
    let mut evaluations = start.configurations;
    let grid_best = start.best.ok_or(GridError::NothingFeasible)?;
    let ranges = grid.ranges();
    // The grid spacing: the largest gap between neighbouring values.
    let mut step: Vec<f64> = grid
        .axes
        .iter()
        .map(|a| {
            let mut v = a.values.clone();
            v.sort_by(f64::total_cmp);
            v.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max)
        })
        .collect();
    if grid.axes.len() > FULL_STENCIL_AXES {
        // The compass search resolves each axis to the grid spacing / 2^(halvings + 1).
        let steps: Vec<f64> = step.iter().map(|h| h / 2.0).collect();
        let finest = step
            .iter()
            .zip(&ranges)
            .filter(|(h, (lo, hi))| **h > 0.0 && hi > lo)
            .map(|(h, (lo, hi))| h * 0.5f64.powi(options.halvings as i32 + 1) / (hi - lo))
            .fold(f64::INFINITY, f64::min);
        let opts = OptimiseOptions {
            resolution: if finest.is_finite() { finest.max(1e-9) } else { 1.0 },
            threads: options.threads,
            ..OptimiseOptions::default()
        };
        let found = compass_search(model, grid, &ranges, grid_best.values.clone(), steps, &opts)?;
        return report(model, grid, Found { evaluations: evaluations + found.evaluations, ..found }, grid_best);
    }
    let mut x = grid_best.values.clone();
    let mut speed = grid_best.mean_speed_mps;
    for _ in 0..options.halvings {
        for h in &mut step {
            *h /= 2.0;
        }
        for _ in 0..options.max_moves {
            let axes: Vec<Axis> = grid
                .axes
                .iter()
                .enumerate()
                .map(|(k, a)| {
                    let (lo, hi) = ranges[k];
                    let mut values = vec![x[k]];
                    if step[k] > 0.0 {
                        for v in [x[k] - step[k], x[k] + step[k]] {
                            let v = v.clamp(lo, hi);
                            if !values.contains(&v) {
                                values.push(v);
                            }
                        }
                    }
                    // The current point first, so that ties keep it.
                    Axis { values, ..a.clone() }
                })
                .collect();
            let local = Grid::new(axes, &seats, u64::MAX)?;
            let s = run_sweep(model, &local, options.threads, &mut sink)?;
            evaluations += s.configurations;
            match s.best {
                Some(b) if b.mean_speed_mps > speed + 1e-12 => {
                    x = b.values;
                    speed = b.mean_speed_mps;
                }
                _ => break,
            }
        }
    }
    report(model, grid, Found { values: x, speed, steps: step, evaluations }, grid_best)
}
