//! A sweep held in memory, one buffer per column: what a notebook wants
//! (the Python package hands the buffers to numpy without a copy), with the
//! same rows as the CSV of [`crate::run_sweep`] because both come from one
//! row evaluation.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

use rayon::prelude::*;

use crate::error::{GridError, RiggingError};
use crate::grid::{Grid, GridIndex};
use crate::model::RiggingModel;
use crate::outcome::EnergyAudit;
use crate::sweep::{pool, sweep_columns, Best, Plan, SweepSummary, TABLE_BYTES};

/// A whole sweep table in column buffers (the columns of docs/cli.md
/// `sweep --out`), in grid order: row `k` is configuration `k`, last axis
/// fastest. Infeasible rows hold `NaN` speed, work and audit numbers,
/// `false` for `creates_energy` and a reason code; `blade_law_ratio` is
/// `NaN` also where the CSV leaves it empty (no fitted blade law).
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
    /// The energy audit of every row (docs/model.md §8; the CSV's audit columns).
    pub audit: AuditColumns,
    /// Where the baseline's rower motion came from, `forces` or `crew`: the
    /// CSV's `rower_motion` column, the same on every row.
    pub rower_motion: &'static str,
    /// The mean-speed change of every row re-solved at the low and the high
    /// end of the session's speed band (docs/model.md §9; the CSV's
    /// [`crate::BAND_COLUMNS`], m/s), `NaN` where the row or an end is
    /// infeasible; `None` when the session's speed has no band.
    pub band: Option<[Vec<f64>; 2]>,
    /// What the sweep did (as [`crate::run_sweep`] reports it).
    pub summary: SweepSummary,
}

/// The energy-audit columns of a [`SweepTable`], one value per row, named
/// as [`crate::AUDIT_COLUMNS`] (J, except the flag and the ratio).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AuditColumns {
    /// `w_handle_j`: the rowers' handle work per stroke.
    pub w_handle_j: Vec<f64>,
    /// `w_slip_j`: work lost to blade slip.
    pub w_slip_j: Vec<f64>,
    /// `w_prop_j`: propulsive work.
    pub w_prop_j: Vec<f64>,
    /// `w_drag_j`: work against the hull drag.
    pub w_drag_j: Vec<f64>,
    /// `w_crew_j`: the change of the crew's kinetic energy over the stroke.
    pub w_crew_j: Vec<f64>,
    /// `closure_j`: the balance's residual.
    pub closure_j: Vec<f64>,
    /// `implied_slip_j`: the slip the balance implies.
    pub implied_slip_j: Vec<f64>,
    /// `creates_energy`: the implied slip is below zero.
    pub creates_energy: Vec<bool>,
    /// `blade_law_ratio`: `NaN` where the CSV leaves it empty.
    pub blade_law_ratio: Vec<f64>,
}

impl AuditColumns {
    fn with_rows(rows: usize) -> AuditColumns {
        let nan = || vec![f64::NAN; rows];
        AuditColumns {
            w_handle_j: nan(),
            w_slip_j: nan(),
            w_prop_j: nan(),
            w_drag_j: nan(),
            w_crew_j: nan(),
            closure_j: nan(),
            implied_slip_j: nan(),
            creates_energy: vec![false; rows],
            blade_law_ratio: nan(),
        }
    }

    /// Consecutive slices of `task` rows of every column.
    fn split(&mut self, task: usize) -> Vec<AuditPart<'_>> {
        let AuditColumns { w_handle_j, w_slip_j, w_prop_j, w_drag_j, w_crew_j, closure_j, implied_slip_j, creates_energy, blade_law_ratio } =
            self;
        let mut numbers: Vec<std::vec::IntoIter<&mut [f64]>> =
            [w_handle_j, w_slip_j, w_prop_j, w_drag_j, w_crew_j, closure_j, implied_slip_j, blade_law_ratio]
                .into_iter()
                .map(|c| split(c, task).into_iter())
                .collect();
        split(creates_energy, task)
            .into_iter()
            .map(|creates_energy| {
                let mut next = || numbers.iter_mut().map(|c| c.next().unwrap_or_default()).collect::<Vec<_>>();
                let n = next();
                let mut n = n.into_iter();
                let mut take = || n.next().unwrap_or_default();
                AuditPart {
                    w_handle_j: take(),
                    w_slip_j: take(),
                    w_prop_j: take(),
                    w_drag_j: take(),
                    w_crew_j: take(),
                    closure_j: take(),
                    implied_slip_j: take(),
                    blade_law_ratio: take(),
                    creates_energy,
                }
            })
            .collect()
    }
}

/// One task's slices of the audit columns.
struct AuditPart<'b> {
    w_handle_j: &'b mut [f64],
    w_slip_j: &'b mut [f64],
    w_prop_j: &'b mut [f64],
    w_drag_j: &'b mut [f64],
    w_crew_j: &'b mut [f64],
    closure_j: &'b mut [f64],
    implied_slip_j: &'b mut [f64],
    creates_energy: &'b mut [bool],
    blade_law_ratio: &'b mut [f64],
}

impl AuditPart<'_> {
    fn set(&mut self, k: usize, a: &EnergyAudit) {
        self.w_handle_j[k] = a.w_handle_j;
        self.w_slip_j[k] = a.w_slip_j;
        self.w_prop_j[k] = a.w_prop_j;
        self.w_drag_j[k] = a.w_drag_j;
        self.w_crew_j[k] = a.w_crew_j;
        self.closure_j[k] = a.closure_j;
        self.implied_slip_j[k] = a.implied_slip_j;
        self.creates_energy[k] = a.creates_energy;
        self.blade_law_ratio[k] = a.blade_law_ratio.unwrap_or(f64::NAN);
    }
}

impl SweepTable {
    /// Bytes a table of `rows` rows over `axes` axes and `rowers` rowers
    /// takes in memory, with the band's two columns when `band`: what a
    /// caller checks against its limit before [`run_sweep_table`] allocates
    /// it (the reasons' texts, a few per table, aside).
    pub fn bytes_for(rows: u64, axes: usize, rowers: usize, band: bool) -> u64 {
        // Per row: f64 axes, speed, works, 8 audit numbers (7 works and the
        // ratio) and the band; the i32 reason; the two bool flags.
        let floats = axes + 1 + rowers + 8 + if band { 2 } else { 0 };
        rows.saturating_mul(floats as u64 * 8 + 4 + 2)
    }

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
    audit: AuditPart<'b>,
    /// The band's low and high columns (empty slices without a band).
    band: [&'b mut [f64]; 2],
}

/// What a task found besides the rows it filled.
struct Found {
    feasible: u64,
    energy_creating: u64,
    best: Best,
    /// The task's distinct reasons; its rows' codes index this list until merged.
    reasons: Vec<String>,
    /// Rows evaluated (fewer than the part's when the sweep was stopped).
    filled: u64,
}

impl Part<'_> {
    /// Fills the part's rows; stops early (leaving the rest unfilled) once
    /// `stop` is set.
    fn fill(&mut self, plan: &Plan<'_>, stop: &AtomicBool) -> Found {
        let mut found = Found { feasible: 0, energy_creating: 0, best: Best::default(), reasons: Vec::new(), filled: 0 };
        let mut rows = plan.rows();
        let mut ends = plan.end_rows();
        for k in 0..self.speed.len() {
            if stop.load(Ordering::Relaxed) {
                break;
            }
            found.filled += 1;
            let index = self.first + k as u64;
            for (column, (digit, axis)) in self.axis_values.iter_mut().zip(plan.index.digits(index).zip(&plan.index.grid.axes)) {
                column[k] = axis.values[digit];
            }
            match plan.evaluate_row(index, rows.as_mut()) {
                Ok(row) => {
                    self.feasible[k] = true;
                    self.speed[k] = row.speed;
                    for (column, w) in self.work.iter_mut().zip(&row.work) {
                        column[k] = *w;
                    }
                    self.reason[k] = -1;
                    self.audit.set(k, &row.audit);
                    if plan.has_band() {
                        let band = plan.change_band(index, row.speed - plan.baseline_mps, &mut ends);
                        let [low, high] = &mut self.band;
                        low[k] = band.map_or(f64::NAN, |b| b.low_mps);
                        high[k] = band.map_or(f64::NAN, |b| b.high_mps);
                    }
                    found.feasible += 1;
                    found.energy_creating += u64::from(row.audit.creates_energy);
                    found.best.offer(index, row.speed);
                }
                Err(reason) => {
                    self.feasible[k] = false;
                    self.speed[k] = f64::NAN;
                    for column in &mut self.work {
                        column[k] = f64::NAN;
                    }
                    self.reason[k] = code_of(&mut found.reasons, reason);
                }
            }
        }
        found
    }
}

/// The code of `reason` in `reasons`, added at the end when it is new. Few
/// distinct reasons per table: a linear search beats hashing.
fn code_of(reasons: &mut Vec<String>, reason: String) -> i32 {
    let code = match reasons.iter().position(|known| *known == reason) {
        Some(c) => c,
        None => {
            reasons.push(reason);
            reasons.len() - 1
        }
    };
    i32::try_from(code).unwrap_or(i32::MAX)
}

/// Splits `column` into consecutive slices of `task` rows.
fn split<T>(column: &mut [T], task: usize) -> Vec<&mut [T]> {
    column.chunks_mut(task).collect()
}

/// Runs the grid on `threads` threads (0 = all cores) into column buffers.
/// The rows are those [`crate::run_sweep`] writes as CSV (one evaluation
/// serves both); `progress` is told how many rows are done after every task.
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
    run_sweep_table_until(model, grid, threads, progress, &AtomicBool::new(false))
}

/// As [`run_sweep_table`], stopping as soon as another thread sets `stop`
/// (every worker checks it before each row): an interrupt (Ctrl-C in a
/// notebook) ends the sweep within a row's time instead of the grid's.
///
/// # Errors
/// As [`run_sweep_table`], and [`RiggingError::Stopped`] when `stop` was set
/// before the last row (no partial table is returned).
pub fn run_sweep_table_until(
    model: &RiggingModel,
    grid: &Grid,
    threads: usize,
    progress: &(dyn Fn(u64) + Sync),
    stop: &AtomicBool,
) -> Result<SweepTable, RiggingError> {
    let start = Instant::now();
    let pool = pool(threads)?;
    let index = GridIndex::new(grid, &model.seats())?;
    let plan = Plan::new(model, &index, &pool, &|_, _| {}, TABLE_BYTES);
    let total = index.configurations();
    let rows = usize::try_from(total).map_err(|_| GridError::TooLarge { configurations: total, cap: usize::MAX as u64 })?;
    let done = AtomicU64::new(0);
    let on_task = |n: u64| progress(done.fetch_add(n, Ordering::Relaxed) + n);
    let block = Block::fill(&plan, &pool, 0, rows, stop, &on_task);
    if block.filled < total {
        return Err(RiggingError::Stopped { done: block.filled, configurations: total });
    }
    let summary = plan.summary(block.feasible_rows, block.energy_creating, block.best, start);
    Ok(SweepTable {
        columns: sweep_columns(grid, &model.seats()),
        axis_values: block.axis_values,
        feasible: block.feasible,
        mean_speed_mps: block.speed,
        work_j: block.work,
        reason_code: block.reason,
        reasons: block.reasons,
        audit: block.audit,
        rower_motion: plan.rower_motion(),
        band: plan.has_band().then_some(block.band),
        summary,
    })
}

/// Consecutive rows of a sweep in column buffers: the whole table of
/// [`run_sweep_table`], or one row group of the Parquet file
/// (crate::sweep_parquet). Filled by the CSV's tasks (so the warm starts
/// restart on the same rows and every output holds the same numbers).
pub(crate) struct Block {
    /// Per axis, its value at every row.
    pub(crate) axis_values: Vec<Vec<f64>>,
    /// Whether the row is feasible.
    pub(crate) feasible: Vec<bool>,
    /// Mean speed (m/s); `NaN` when infeasible.
    pub(crate) speed: Vec<f64>,
    /// Per rower, her handle work (J); `NaN` when infeasible.
    pub(crate) work: Vec<Vec<f64>>,
    /// Per row, the index into `reasons`, `-1` when feasible.
    pub(crate) reason: Vec<i32>,
    /// The block's distinct reasons, in row order of first appearance.
    pub(crate) reasons: Vec<String>,
    /// The energy audit of every row.
    pub(crate) audit: AuditColumns,
    /// The band's low and high change (m/s, `NaN` where infeasible); empty without a band.
    pub(crate) band: [Vec<f64>; 2],
    /// Rows evaluated (fewer than the block's when stopped).
    pub(crate) filled: u64,
    /// Feasible rows.
    pub(crate) feasible_rows: u64,
    /// Feasible rows that create energy.
    pub(crate) energy_creating: u64,
    /// The block's fastest feasible row.
    pub(crate) best: Best,
}

impl Block {
    /// Rows `first..first + rows` of `plan`, evaluated on `pool` in tasks of
    /// the plan's size counted from `first`; `on_task(rows)` after each task.
    /// Stops early (leaving rows unfilled, `filled` says how many were) once
    /// `stop` is set.
    pub(crate) fn fill(
        plan: &Plan<'_>,
        pool: &rayon::ThreadPool,
        first: u64,
        rows: usize,
        stop: &AtomicBool,
        on_task: &(dyn Fn(u64) + Sync),
    ) -> Block {
        let task = usize::try_from(plan.task()).unwrap_or(usize::MAX);
        let mut axis_values = vec![vec![0.0; rows]; plan.index.grid.axes.len()];
        let mut feasible = vec![false; rows];
        let mut speed = vec![0.0; rows];
        let mut work = vec![vec![0.0; rows]; plan.index.rowers()];
        let mut reason = vec![-1i32; rows];
        let mut audit = AuditColumns::with_rows(rows);
        let band_rows = if plan.has_band() { rows } else { 0 };
        let mut band = [vec![f64::NAN; band_rows], vec![f64::NAN; band_rows]];
        let found: Vec<Found> = {
            let mut axis_parts: Vec<std::vec::IntoIter<&mut [f64]>> = axis_values.iter_mut().map(|c| split(c, task).into_iter()).collect();
            let mut work_parts: Vec<std::vec::IntoIter<&mut [f64]>> = work.iter_mut().map(|c| split(c, task).into_iter()).collect();
            let mut parts = Vec::with_capacity(rows.div_ceil(task));
            let audit_parts = audit.split(task);
            let [low, high] = &mut band;
            let (mut lows, mut highs) = (split(low, task).into_iter(), split(high, task).into_iter());
            for (k, (((f, s), r), a)) in split(&mut feasible, task)
                .into_iter()
                .zip(split(&mut speed, task))
                .zip(split(&mut reason, task))
                .zip(audit_parts)
                .enumerate()
            {
                parts.push(Part {
                    first: first + (k * task) as u64,
                    axis_values: axis_parts.iter_mut().filter_map(Iterator::next).collect(),
                    feasible: f,
                    speed: s,
                    work: work_parts.iter_mut().filter_map(Iterator::next).collect(),
                    reason: r,
                    audit: a,
                    band: [lows.next().unwrap_or_default(), highs.next().unwrap_or_default()],
                });
            }
            pool.install(|| {
                parts
                    .par_iter_mut()
                    .map(|part| {
                        let found = part.fill(plan, stop);
                        // After every task: a few hundred rows at most, so a
                        // front end's bar moves even when rows are slow.
                        on_task(part.speed.len() as u64);
                        found
                    })
                    .collect()
            })
        };
        let mut block = Block {
            axis_values,
            feasible,
            speed,
            work,
            reason,
            reasons: Vec::new(),
            audit,
            band,
            filled: 0,
            feasible_rows: 0,
            energy_creating: 0,
            best: Best::default(),
        };
        block.merge(found, task);
        block
    }

    /// The tasks' counts, bests and reasons merged in row order: one list of
    /// reasons for the block, in order of first appearance.
    fn merge(&mut self, found: Vec<Found>, task: usize) {
        let rows = self.reason.len();
        for (k, part) in found.into_iter().enumerate() {
            self.filled += part.filled;
            self.feasible_rows += part.feasible;
            self.energy_creating += part.energy_creating;
            self.best.merge(part.best);
            if part.reasons.is_empty() {
                continue;
            }
            let map: Vec<i32> = part.reasons.into_iter().map(|r| code_of(&mut self.reasons, r)).collect();
            let end = ((k + 1) * task).min(rows);
            for code in &mut self.reason[k * task..end] {
                if let Ok(local) = usize::try_from(*code) {
                    *code = map[local];
                }
            }
        }
    }

    /// Row `k`'s reason (`None` when feasible).
    #[cfg(feature = "parquet")]
    pub(crate) fn reason(&self, k: usize) -> Option<&str> {
        usize::try_from(*self.reason.get(k)?).ok().and_then(|c| self.reasons.get(c)).map(String::as_str)
    }
}
