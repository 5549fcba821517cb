//! A sweep held in memory, one buffer per column: what a notebook wants
//! (the Python package hands the buffers to numpy without a copy), with the
//! same rows as the CSV of [`crate::run_sweep`] because both come from one
//! row evaluation.

use std::time::Instant;

use rayon::prelude::*;

use crate::sweep::{pool, sweep_columns, Best, Plan, Scratch, TABLE_BYTES};
use crate::{Grid, GridError, RiggingError, RiggingModel, SweepSummary};

/// Rows evaluated per parallel task.
const TASK: usize = 4096;

/// A whole sweep table in column buffers (the columns of CLI.md
/// `sweep --out`), in grid order: row `k` is configuration `k`, last axis
/// fastest. Infeasible rows hold `NaN` speed and work and a reason code.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTable {
    /// The column names, as in the CSV header ([`sweep_columns`]).
    pub columns: Vec<String>,
    /// Per axis, its value at every row (m, in axis order).
    pub axis_values: Vec<Vec<f64>>,
    /// Whether the configuration passes every validity check.
    pub feasible: Vec<bool>,
    /// Mean boat speed (m/s); `NaN` when infeasible.
    pub mean_speed_mps: Vec<f64>,
    /// Per rower (bow first), her handle work per stroke (J); `NaN` when infeasible.
    pub work_j: Vec<Vec<f64>>,
    /// Per row, the index into [`SweepTable::reasons`] of why it is
    /// infeasible, `-1` when feasible.
    pub reason_code: Vec<i32>,
    /// The distinct reasons, in order of first appearance in the grid.
    pub reasons: Vec<String>,
    /// What the sweep did (as [`crate::run_sweep`] reports it).
    pub summary: SweepSummary,
}

impl SweepTable {
    /// Number of rows (configurations).
    pub fn len(&self) -> usize {
        self.feasible.len()
    }

    /// Whether the table has no rows (a grid has at least one configuration, so never).
    pub fn is_empty(&self) -> bool {
        self.feasible.is_empty()
    }

    /// Row `k`'s reason (`None` when feasible).
    pub fn reason(&self, k: usize) -> Option<&str> {
        let code = *self.reason_code.get(k)?;
        usize::try_from(code).ok().and_then(|c| self.reasons.get(c)).map(String::as_str)
    }
}

/// One task's rows: its slices of every column and its local reasons.
struct Part<'b> {
    first: u64,
    axis_values: Vec<&'b mut [f64]>,
    feasible: &'b mut [bool],
    speed: &'b mut [f64],
    work: Vec<&'b mut [f64]>,
    reason: &'b mut [i32],
}

/// What a task found besides the rows it filled.
struct Found {
    feasible: u64,
    best: Best,
    /// The task's distinct reasons; its rows' codes index this list until merged.
    reasons: Vec<String>,
}

impl Part<'_> {
    fn fill(&mut self, plan: &Plan<'_>) -> Found {
        let mut found = Found { feasible: 0, best: Best::default(), reasons: Vec::new() };
        let mut scratch = Scratch::default();
        let mut combo = vec![0; plan.rowers()];
        for k in 0..self.speed.len() {
            let index = self.first + k as u64;
            for (column, (digit, axis)) in self.axis_values.iter_mut().zip(plan.digits(index).zip(&plan.grid.axes)) {
                column[k] = axis.values[digit];
            }
            match plan.evaluate(index, &mut combo, &mut scratch) {
                Ok(speed) => {
                    self.feasible[k] = true;
                    self.speed[k] = speed;
                    for (column, w) in self.work.iter_mut().zip(plan.work_j(&combo, &scratch)) {
                        column[k] = w;
                    }
                    self.reason[k] = -1;
                    found.feasible += 1;
                    found.best.offer(index, speed);
                }
                Err(reason) => {
                    self.feasible[k] = false;
                    self.speed[k] = f64::NAN;
                    for column in &mut self.work {
                        column[k] = f64::NAN;
                    }
                    // Few distinct reasons per task: a linear search beats hashing.
                    let code = match found.reasons.iter().position(|r| *r == *reason) {
                        Some(c) => c,
                        None => {
                            found.reasons.push(reason.into_owned());
                            found.reasons.len() - 1
                        }
                    };
                    self.reason[k] = i32::try_from(code).unwrap_or(i32::MAX);
                }
            }
        }
        found
    }
}

/// Splits `column` into consecutive slices of `TASK` rows.
fn split<T>(column: &mut [T]) -> Vec<&mut [T]> {
    column.chunks_mut(TASK).collect()
}

/// Runs the grid on `threads` threads (0 = all cores) into column buffers.
/// The rows are those [`crate::run_sweep`] writes as CSV (one evaluation
/// serves both); `progress` is told how many rows are done, now and then.
///
/// # Errors
/// An axis of a seat the model lacks, a grid too large for memory on this
/// platform, or a thread pool that cannot start.
pub fn run_sweep_table(
    model: &RiggingModel,
    grid: &Grid,
    threads: usize,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<SweepTable, RiggingError> {
    let start = Instant::now();
    let pool = pool(threads)?;
    let plan = Plan::new(model, grid, &pool, &|_, _| {}, TABLE_BYTES)?;
    let total = plan.configurations();
    let rows = usize::try_from(total).map_err(|_| GridError::TooLarge { configurations: total, cap: usize::MAX as u64 })?;
    let mut axis_values = vec![vec![0.0; rows]; grid.axes.len()];
    let mut feasible = vec![false; rows];
    let mut speed = vec![0.0; rows];
    let mut work = vec![vec![0.0; rows]; plan.rowers()];
    let mut reason = vec![-1i32; rows];
    let found: Vec<Found> = {
        let mut axis_parts: Vec<std::vec::IntoIter<&mut [f64]>> = axis_values.iter_mut().map(|c| split(c).into_iter()).collect();
        let mut work_parts: Vec<std::vec::IntoIter<&mut [f64]>> = work.iter_mut().map(|c| split(c).into_iter()).collect();
        let mut parts = Vec::with_capacity(rows.div_ceil(TASK));
        for (k, ((f, s), r)) in split(&mut feasible).into_iter().zip(split(&mut speed)).zip(split(&mut reason)).enumerate() {
            parts.push(Part {
                first: (k * TASK) as u64,
                axis_values: axis_parts.iter_mut().filter_map(Iterator::next).collect(),
                feasible: f,
                speed: s,
                work: work_parts.iter_mut().filter_map(Iterator::next).collect(),
                reason: r,
            });
        }
        let done = std::sync::atomic::AtomicU64::new(0);
        pool.install(|| {
            parts
                .par_iter_mut()
                .map(|part| {
                    let found = part.fill(&plan);
                    let n = part.speed.len() as u64;
                    let so_far = done.fetch_add(n, std::sync::atomic::Ordering::Relaxed) + n;
                    if so_far % (64 * TASK as u64) < n || so_far == total {
                        progress(so_far);
                    }
                    found
                })
                .collect()
        })
    };
    // One list of reasons for the whole table, in grid order of first appearance.
    let mut reasons: Vec<String> = Vec::new();
    let mut feasible_rows = 0u64;
    let mut best = Best::default();
    for (k, part) in found.into_iter().enumerate() {
        feasible_rows += part.feasible;
        best.merge(part.best);
        if part.reasons.is_empty() {
            continue;
        }
        let map: Vec<i32> = part
            .reasons
            .into_iter()
            .map(|r| {
                let code = match reasons.iter().position(|known| *known == r) {
                    Some(c) => c,
                    None => {
                        reasons.push(r);
                        reasons.len() - 1
                    }
                };
                i32::try_from(code).unwrap_or(i32::MAX)
            })
            .collect();
        let end = ((k + 1) * TASK).min(rows);
        for code in &mut reason[k * TASK..end] {
            if let Ok(local) = usize::try_from(*code) {
                *code = map[local];
            }
        }
    }
    let summary = plan.summary(feasible_rows, best, start);
    Ok(SweepTable {
        columns: sweep_columns(grid, &model.seats()),
        axis_values,
        feasible,
        mean_speed_mps: speed,
        work_j: work,
        reason_code: reason,
        reasons,
        summary,
    })
}
