//! Parallel grid sweeps streamed to CSV (docs/cli.md `sweep --out`), with the
//! energy audit of every configuration (docs/model.md §8) appended to each row.

use std::io::Write;
use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use crate::band::ChangeBand;
use crate::change::CrewChange;
use crate::csv_columns::{CsvColumn, CsvColumns, AUDIT_COLUMNS};
use crate::error::RiggingError;
use crate::grid::{Axis, Grid, GridIndex};
use crate::mode::Mode;
use crate::model::RiggingModel;
use crate::outcome::EnergyAudit;
use crate::precision::{push_fixed, push_trimmed, AXIS_DECIMALS, RATIO_DECIMALS, SPEED_DECIMALS, WORK_DECIMALS};
use crate::table::{Row, RowSolver, Sweeper, TableBuild};

/// Configurations evaluated and written per chunk (in order).
pub(crate) const CHUNK: u64 = 1 << 16;

/// The best feasible configuration of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BestConfiguration {
    /// Row index (0 = first data row).
    pub index: u64,
    /// Its axis values (m, or factors), in axis order.
    pub values: Vec<f64>,
    /// Its mean speed (m/s).
    pub mean_speed_mps: f64,
    /// Handle work per rower, bow first (J).
    pub work_j: Vec<f64>,
    /// Its energy audit.
    pub audit: Option<EnergyAudit>,
    /// [`Mode::Hydrodynamic`]: its gain over the baseline with the forward
    /// simulation's steps halved (m/s, [`RiggingModel::gain_at_half_step`]);
    /// `mean_speed_mps − baseline_mean_speed_mps` minus this is the
    /// discretisation's share of the answer.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gain_at_half_step_mps: Option<f64>,
    /// Its mean-speed change at the speed band's ends and centre (m/s),
    /// when the session's speed has a band (docs/model.md §9).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean_speed_change_band: Option<ChangeBand>,
    /// Whether the sign of its change is known over the band (`false`:
    /// "not resolved", the band spans zero).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub resolved: Option<bool>,
}

/// The mean speed's band a sweep was solved over (docs/model.md §9).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedBandSummary {
    /// Its low end (m/s).
    pub low_mps: f64,
    /// Its high end (m/s).
    pub high_mps: f64,
    /// Why the model could not be built at an end (the band columns are then empty).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skipped: Option<String>,
}

/// What a sweep did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepSummary {
    /// Configurations evaluated (= rows written).
    pub configurations: u64,
    /// Of which feasible.
    pub feasible: u64,
    /// Feasible configurations whose energy audit says they create energy
    /// (implied slip below zero, docs/model.md §8).
    pub energy_creating: u64,
    /// The fastest feasible one, if any.
    pub best: Option<BestConfiguration>,
    /// The baseline (no change) mean speed (m/s).
    pub baseline_mean_speed_mps: f64,
    /// The baseline's energy audit.
    pub baseline_audit: Option<EnergyAudit>,
    /// The mode.
    pub mode: Mode,
    /// Where the baseline's rower motion came from: `forces` (calibrated
    /// foot forces) or `crew` (a gate-only crew's motion from the boat).
    pub rower_motion: &'static str,
    /// The mean speed's band every row was also solved at, when the
    /// session's speed has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed_band: Option<SpeedBandSummary>,
    /// Wall time (s).
    pub elapsed_s: f64,
}

/// The most memory the per-rower tables may take; a rower whose table
/// would be larger is evaluated per configuration, so that the memory of a
/// sweep stays bounded for any grid (a single rower's 8 M grid streams like
/// a double's 41⁴ one).
pub(crate) const TABLE_BYTES: usize = 64 << 20;

/// Reports the two phases of a sweep: the per-rower tables (`tables(done,
/// total)` in entries) and the rows (`rows(done)` configurations written).
pub struct SweepProgress<'a> {
    /// Called as table entries are computed.
    pub tables: &'a (dyn Fn(u64, u64) + Sync),
    /// Called after every chunk of rows written.
    pub rows: &'a (dyn Fn(u64) + Sync),
}

/// A sweep over one grid in one model: the grid's index and the engine's
/// tables; every output (the CSV, the column table) reads its rows.
pub(crate) struct Plan<'a> {
    model: &'a RiggingModel,
    pub(crate) index: &'a GridIndex<'a>,
    sweeper: Box<dyn Sweeper + 'a>,
    /// The baseline's mean speed (m/s), what a row's change is measured from.
    pub(crate) baseline_mps: f64,
    /// The same grid in the models at the speed band's ends, low first
    /// (docs/model.md §9); empty without a band.
    ends: Vec<Plan<'a>>,
}

impl<'a> Plan<'a> {
    /// The engine's per-rower tables over `index`, built on `pool` within
    /// `table_bytes` of memory, reporting `progress(done, total)` in entries.
    pub(crate) fn new(
        model: &'a RiggingModel,
        index: &'a GridIndex<'a>,
        pool: &rayon::ThreadPool,
        progress: &(dyn Fn(u64, u64) + Sync),
        table_bytes: usize,
    ) -> Plan<'a> {
        let build = TableBuild { pool, progress, table_bytes };
        let ends = match model.speed_band() {
            Some(Ok(band)) => band.ends().into_iter().map(|end| Plan::new(end, index, pool, progress, table_bytes)).collect(),
            _ => Vec::new(),
        };
        let baseline_mps = model.baseline_mean_speed_mps();
        Plan { model, index, sweeper: model.engine.sweeper(&model.base, index, &build), baseline_mps, ends }
    }

    /// Whether every row is also solved at the speed band's ends.
    pub(crate) fn has_band(&self) -> bool {
        !self.ends.is_empty()
    }

    /// Each band end's evaluator of rows (empty without a band).
    pub(crate) fn end_rows(&self) -> Vec<Box<dyn RowSolver + '_>> {
        self.ends.iter().map(Plan::rows).collect()
    }

    /// Row `index`'s mean-speed change band over the band's ends and
    /// `central` (m/s); `None` without a band or where an end is infeasible.
    pub(crate) fn change_band(&self, index: u64, central: f64, ends: &mut [Box<dyn RowSolver + '_>]) -> Option<ChangeBand> {
        if self.ends.is_empty() {
            return None;
        }
        let mut changes = [0.0; 2];
        for ((plan, rows), change) in self.ends.iter().zip(ends.iter_mut()).zip(&mut changes) {
            *change = plan.evaluate_row(index, rows.as_mut()).ok()?.speed - plan.baseline_mps;
        }
        Some(ChangeBand::of(central, changes))
    }

    /// Configurations per parallel task (the engine's: the same on any
    /// number of threads, so a sweep's numbers are too).
    pub(crate) fn task(&self) -> u64 {
        self.sweeper.task()
    }

    /// A task's evaluator of rows.
    pub(crate) fn rows(&self) -> Box<dyn RowSolver + '_> {
        self.sweeper.rows()
    }

    /// Where the baseline's rower motion came from (`forces` or `crew`).
    pub(crate) fn rower_motion(&self) -> &'static str {
        self.model.rower_motion().name()
    }

    /// Row `index`: its speed, work and audit, or why it is infeasible.
    /// `rows` carries the warm starts between rows of one task. The one
    /// evaluation behind every sweep output (the CSV and the column table),
    /// with the last guard before any of them: a non-finite number is never
    /// written.
    pub(crate) fn evaluate_row(&self, index: u64, rows: &mut dyn RowSolver) -> Result<Row, String> {
        let row = rows.row(index)?;
        if row.is_finite() {
            Ok(row)
        } else {
            Err(format!("the model gave a non-finite result (mean speed {} m/s)", row.speed))
        }
    }

    /// Writes row `index` as CSV in `csv`'s columns; returns whether it is
    /// feasible and whether it creates energy. The band's two extra solves
    /// are made only when a band column is chosen.
    fn row(
        &self,
        index: u64,
        csv: &CsvText<'_>,
        out: &mut String,
        best: &mut Best,
        rows: &mut dyn RowSolver,
        ends: &mut [Box<dyn RowSolver + '_>],
    ) -> (bool, bool) {
        let result = self.evaluate_row(index, rows);
        let band = match &result {
            Ok(row) if csv.columns.has_band() => self.change_band(index, row.speed - self.baseline_mps, ends),
            _ => None,
        };
        for (k, column) in csv.columns.columns().iter().enumerate() {
            if k > 0 {
                out.push(',');
            }
            self.cell(*column, index, &result, band.as_ref(), csv, out);
        }
        out.push('\n');
        match result {
            Ok(row) => {
                best.offer(index, row.speed);
                (true, row.audit.creates_energy)
            }
            Err(_) => (false, false),
        }
    }

    /// One cell of row `index` at the table's precision (crate::precision);
    /// an infeasible row keeps its axes, `feasible`, `reason` and
    /// `rower_motion` and leaves every number empty.
    fn cell(
        &self,
        column: CsvColumn,
        index: u64,
        result: &Result<Row, String>,
        band: Option<&ChangeBand>,
        csv: &CsvText<'_>,
        out: &mut String,
    ) {
        match (column, result) {
            (CsvColumn::Axis(a), _) => out.push_str(&csv.axis_values[a][self.index.digit(index, a)]),
            (CsvColumn::Feasible, r) => out.push_str(if r.is_ok() { "true" } else { "false" }),
            (CsvColumn::Reason, Err(reason)) => push_csv_field(out, reason),
            (CsvColumn::RowerMotion, _) => out.push_str(self.rower_motion()),
            (_, Err(_)) | (CsvColumn::Reason, Ok(_)) => {}
            (CsvColumn::MeanSpeed, Ok(row)) => push_fixed(out, row.speed, SPEED_DECIMALS),
            (CsvColumn::Work(r), Ok(row)) => push_fixed(out, row.work[r], WORK_DECIMALS),
            (CsvColumn::Audit(k), Ok(row)) => push_audit(out, k, &row.audit),
            (CsvColumn::Band(k), Ok(_)) => {
                if let Some(b) = band {
                    push_fixed(out, if k == 0 { b.low_mps } else { b.high_mps }, SPEED_DECIMALS);
                }
            }
        }
    }

    /// The summary of a finished sweep.
    pub(crate) fn summary(&self, feasible: u64, energy_creating: u64, best: Best, start: Instant) -> SweepSummary {
        let (model, grid) = (self.model, self.index.grid);
        let best = best.0.map(|(index, mean_speed_mps)| {
            let values = grid.values(index);
            let outcome = model.evaluate(&grid.change(&values)).ok();
            let work_j = match &outcome {
                Some(o) => o.rowers.iter().map(|r| r.work_j).collect(),
                None => vec![f64::NAN; self.index.rowers()],
            };
            let gain_at_half_step_mps = model.gain_at_half_step(&grid.change(&values));
            let mean_speed_change_band = model.change_band(&grid.change(&values));
            let resolved = mean_speed_change_band.map(|b| b.resolved());
            BestConfiguration {
                index,
                values,
                mean_speed_mps,
                work_j,
                audit: outcome.map(|o| o.audit),
                gain_at_half_step_mps,
                mean_speed_change_band,
                resolved,
            }
        });
        SweepSummary {
            configurations: self.index.configurations(),
            feasible,
            energy_creating,
            best,
            baseline_mean_speed_mps: model.baseline_mean_speed_mps(),
            baseline_audit: model.evaluate(&CrewChange::none()).ok().map(|o| o.audit),
            mode: model.mode(),
            rower_motion: self.rower_motion(),
            speed_band: match model.speed_band() {
                Some(Ok(band)) => Some(SpeedBandSummary { low_mps: band.low_mps, high_mps: band.high_mps, skipped: None }),
                Some(Err(why)) => Some(SpeedBandSummary { low_mps: f64::NAN, high_mps: f64::NAN, skipped: Some(why.to_owned()) }),
                None => None,
            },
            elapsed_s: start.elapsed().as_secs_f64(),
        }
    }
}

/// What a sweep's CSV writes: its columns, and every axis value as text
/// once (an axis has a few dozen values and the table millions of rows).
struct CsvText<'c> {
    columns: &'c CsvColumns,
    /// Per axis, each of its values at [`AXIS_DECIMALS`], trimmed.
    axis_values: Vec<Vec<String>>,
}

impl<'c> CsvText<'c> {
    fn new(columns: &'c CsvColumns, grid: &Grid) -> CsvText<'c> {
        let text = |v: &f64| {
            let mut s = String::new();
            push_trimmed(&mut s, *v, AXIS_DECIMALS);
            s
        };
        CsvText { columns, axis_values: grid.axes.iter().map(|a| a.values.iter().map(text).collect()).collect() }
    }
}

/// The fastest feasible row so far: (index, mean speed); the first of equals.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Best(pub(crate) Option<(u64, f64)>);

impl Best {
    /// Row `index` with `speed`, in grid order.
    pub(crate) fn offer(&mut self, index: u64, speed: f64) {
        if self.0.is_none_or(|(_, b)| speed > b) {
            self.0 = Some((index, speed));
        }
    }

    /// Another task's best (tasks merged in grid order).
    pub(crate) fn merge(&mut self, other: Best) {
        if let Some((i, v)) = other.0 {
            self.offer(i, v);
        }
    }
}

/// The thread pool of a sweep.
pub(crate) fn pool(threads: usize) -> Result<rayon::ThreadPool, RiggingError> {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| RiggingError::ThreadPool { threads, message: e.to_string() })
}

fn push_csv_field(out: &mut String, field: &str) {
    if field.contains([',', '"', '\n', '\r']) {
        out.push('"');
        out.push_str(&field.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(field);
    }
}

/// Audit column `k` of [`AUDIT_COLUMNS`]: works in J at
/// [`WORK_DECIMALS`], the flag, the ratio at [`RATIO_DECIMALS`] (empty
/// without a fitted blade law).
fn push_audit(out: &mut String, k: usize, a: &EnergyAudit) {
    let work = [a.w_handle_j, a.w_slip_j, a.w_prop_j, a.w_drag_j, a.w_crew_j, a.closure_j, a.implied_slip_j];
    match k {
        k if k < work.len() => push_fixed(out, work[k], WORK_DECIMALS),
        7 => out.push_str(if a.creates_energy { "true" } else { "false" }),
        _ => {
            if let Some(r) = a.blade_law_ratio {
                push_fixed(out, r, RATIO_DECIMALS);
            }
        }
    }
}

/// The sweep table's column names (docs/cli.md `sweep --out`): the axes
/// `r{seat}_{param}`, `feasible`, `mean_speed_mps`, `work_r{seat}_j` per
/// rower, `reason`, the audit columns of docs/model.md §8 ([`AUDIT_COLUMNS`])
/// and `rower_motion` (where the baseline's rower motion came from).
pub fn sweep_columns(grid: &Grid, seats: &[rowdyn_dynamics::Seat]) -> Vec<String> {
    let mut columns: Vec<String> = grid.axes.iter().map(Axis::column).collect();
    columns.push("feasible".to_owned());
    columns.push("mean_speed_mps".to_owned());
    columns.extend(seats.iter().map(|s| format!("work_r{s}_j")));
    columns.push("reason".to_owned());
    columns.extend(AUDIT_COLUMNS.iter().map(|c| (*c).to_owned()));
    columns.push("rower_motion".to_owned());
    columns
}

/// The CSV header of a sweep of `grid` over a crew with `seats` in the
/// default columns ([`CsvColumns::default_for`]), with its newline.
pub fn csv_header(grid: &Grid, seats: &[rowdyn_dynamics::Seat]) -> String {
    CsvColumns::default_for(grid, seats).header()
}

/// Runs the grid on `threads` threads (0 = all cores), writing CSV rows to
/// `writer` in grid order, chunk by chunk (the table is never held whole).
///
/// # Errors
/// As [`run_sweep_with_progress`].
pub fn run_sweep(model: &RiggingModel, grid: &Grid, threads: usize, writer: &mut impl Write) -> Result<SweepSummary, RiggingError> {
    run_sweep_with_progress(model, grid, threads, writer, &|_| {})
}

/// As [`run_sweep`], calling `progress(done, total)`-style with the number
/// of configurations written so far after every chunk (for a progress bar).
///
/// # Errors
/// An axis of a seat the model lacks, a thread pool that cannot start, or a failed write.
pub fn run_sweep_with_progress(
    model: &RiggingModel,
    grid: &Grid,
    threads: usize,
    writer: &mut impl Write,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<SweepSummary, RiggingError> {
    run_sweep_observed(model, grid, threads, writer, &SweepProgress { tables: &|_, _| {}, rows: progress })
}

/// As [`run_sweep`], reporting both phases to `progress`: the per-rower
/// tables (in entries; a single rower's table can be most of the work) and
/// the rows. Rowers whose table would exceed a fixed memory budget are
/// evaluated per configuration instead, so memory stays bounded.
///
/// # Errors
///
/// As [`run_sweep`].
pub fn run_sweep_observed(
    model: &RiggingModel,
    grid: &Grid,
    threads: usize,
    writer: &mut impl Write,
    progress: &SweepProgress<'_>,
) -> Result<SweepSummary, RiggingError> {
    sweep_with_budget(model, grid, threads, writer, progress, TABLE_BYTES)
}

/// As [`run_sweep_observed`], writing the chosen `columns`
/// ([`CsvColumns::parse`], docs/cli.md `--columns`) instead of the default.
///
/// # Errors
///
/// As [`run_sweep`].
pub fn run_sweep_columns(
    model: &RiggingModel,
    grid: &Grid,
    columns: &CsvColumns,
    threads: usize,
    writer: &mut impl Write,
    progress: &SweepProgress<'_>,
) -> Result<SweepSummary, RiggingError> {
    sweep_csv(model, grid, Some(columns), threads, writer, progress, TABLE_BYTES)
}

/// [`run_sweep_observed`] with a memory budget for the tables (tests use 0
/// to evaluate every rower per configuration).
#[doc(hidden)]
pub fn sweep_with_budget(
    model: &RiggingModel,
    grid: &Grid,
    threads: usize,
    writer: &mut impl Write,
    progress: &SweepProgress<'_>,
    table_bytes: usize,
) -> Result<SweepSummary, RiggingError> {
    sweep_csv(model, grid, None, threads, writer, progress, table_bytes)
}

/// One chunk of rows `chunk_start..chunk_end` as CSV text, in the plan's
/// tasks (evaluated in parallel, in order): per task its text, feasible and
/// energy-creating counts and best row.
fn csv_chunk(
    plan: &Plan<'_>,
    pool: &rayon::ThreadPool,
    csv: &CsvText<'_>,
    chunk_start: u64,
    chunk_end: u64,
) -> Vec<(String, u64, u64, Best)> {
    let task = plan.task();
    let tasks: Vec<u64> = (chunk_start..chunk_end).step_by(task as usize).collect();
    pool.install(|| {
        tasks
            .par_iter()
            .map(|&s| {
                let mut out = String::with_capacity(96 * task as usize);
                let (mut ok, mut creating) = (0, 0);
                let mut b = Best::default();
                let mut rows = plan.rows();
                let mut ends = plan.end_rows();
                for index in s..(s + task).min(chunk_end) {
                    let (f, c) = plan.row(index, csv, &mut out, &mut b, rows.as_mut(), &mut ends);
                    ok += u64::from(f);
                    creating += u64::from(c);
                }
                (out, ok, creating, b)
            })
            .collect()
    })
}

/// The one CSV sweep: `columns` or the default ones.
fn sweep_csv(
    model: &RiggingModel,
    grid: &Grid,
    columns: Option<&CsvColumns>,
    threads: usize,
    writer: &mut impl Write,
    progress: &SweepProgress<'_>,
    table_bytes: usize,
) -> Result<SweepSummary, RiggingError> {
    let start = Instant::now();
    let pool = pool(threads)?;
    let index = GridIndex::new(grid, &model.seats())?;
    let plan = Plan::new(model, &index, &pool, progress.tables, table_bytes);
    let total = index.configurations();
    let default_columns;
    let columns = match columns {
        Some(c) => c,
        None => {
            default_columns = CsvColumns::default_for(grid, &model.seats());
            &default_columns
        }
    };
    writer.write_all(columns.header().as_bytes())?;
    let csv = CsvText::new(columns, grid);
    let chunk = |chunk_start: u64| csv_chunk(&plan, &pool, &csv, chunk_start, (chunk_start + CHUNK).min(total));
    let mut feasible = 0u64;
    let mut energy_creating = 0u64;
    let mut best = Best::default();
    let mut chunk_start = 0u64;
    let mut next = (total > 0).then(|| chunk(0));
    // Chunk `k + 1` is evaluated on the pool while chunk `k` is written.
    while let Some(parts) = next.take() {
        let chunk_end = (chunk_start + CHUNK).min(total);
        // The writer stays on this thread (it need not be `Send`); the
        // next chunk runs on the pool meanwhile.
        let mut computed = None;
        let written = pool.in_place_scope(|scope| {
            if chunk_end < total {
                scope.spawn(|_| computed = Some(chunk(chunk_end)));
            }
            parts.iter().try_for_each(|(text, ..)| writer.write_all(text.as_bytes()))
        });
        written?;
        for (_, ok, creating, b) in parts {
            feasible += ok;
            energy_creating += creating;
            best.merge(b);
        }
        (progress.rows)(chunk_end);
        chunk_start = chunk_end;
        next = computed;
    }
    writer.flush()?;
    Ok(plan.summary(feasible, energy_creating, best, start))
}
