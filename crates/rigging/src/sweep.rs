//! Parallel grid sweeps streamed to CSV (CLI.md `sweep --out`).

use std::borrow::Cow;
use std::fmt::Write as _;
use std::io::Write;
use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use rowdyn_dynamics::Seat;

use crate::{Grid, GridError, Mode, RiggingChange, RiggingError, RiggingModel, RowerSummary};

/// Configurations evaluated and written per chunk (in order).
const CHUNK: u64 = 1 << 16;
/// Configurations per parallel task inside a chunk.
const TASK: u64 = 2048;

/// The best feasible configuration of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BestConfiguration {
    /// Row index (0 = first data row).
    pub index: u64,
    /// Its axis values (m), in axis order.
    pub values: Vec<f64>,
    /// Its mean speed (m/s).
    pub mean_speed_mps: f64,
    /// Handle work per rower, bow first (J).
    pub work_j: Vec<f64>,
}

/// What a sweep did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepSummary {
    /// Configurations evaluated (= rows written).
    pub configurations: u64,
    /// Of which feasible.
    pub feasible: u64,
    /// The fastest feasible one, if any.
    pub best: Option<BestConfiguration>,
    /// The baseline (no change) mean speed (m/s).
    pub baseline_mean_speed_mps: f64,
    /// Wall time (s).
    pub elapsed_s: f64,
}

/// One rower's precomputed results over her own sub-grid.
struct RowerTable {
    entries: Vec<(Result<RowerSummary, String>, f64)>,
    /// [`Mode::PeriodicDrag`] only: her blade x-force series per entry (empty
    /// when infeasible), summed per configuration before the periodic solve.
    series: Vec<Vec<f64>>,
    /// The table was too large to hold ([`TABLE_BYTES`]): her results are
    /// computed per configuration instead (a single rower's grid is all hers,
    /// so nothing would be reused anyway).
    on_demand: bool,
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

/// One rower's entry for a configuration: from her table, or computed.
type Entry = (Result<RowerSummary, String>, f64, Vec<f64>);

/// The entry of rower `i` for her sub-grid combination `c`.
fn compute_entry(model: &RiggingModel, own: &[(usize, &crate::Axis)], i: usize, c: usize) -> Entry {
    let mut change = RiggingChange::NONE;
    for (rower_stride, a) in own {
        change.set(a.param, a.values[(c / rower_stride) % a.values.len()]);
    }
    let shift = change.foot_stretcher_m;
    if model.mode() == Mode::PeriodicDrag {
        match model.rower_outcome_at(i, &change) {
            Ok(o) => {
                let summary = model.summarise(&o);
                (Ok(summary), shift, o.blade_x_n)
            }
            Err(e) => (Err(e.to_string()), shift, Vec::new()),
        }
    } else {
        (model.rower_summary_at(i, &change).map_err(|e| e.to_string()), shift, Vec::new())
    }
}

/// Per grid axis: its stride in the full grid, size, rower index, stride in her sub-grid.
struct AxisIndex {
    stride: u64,
    size: u64,
    rower: usize,
    rower_stride: usize,
}

pub(crate) struct Plan<'a> {
    model: &'a RiggingModel,
    pub(crate) grid: &'a Grid,
    axes: Vec<AxisIndex>,
    tables: Vec<RowerTable>,
    /// Per rower: `(her sub-grid stride, axis)` of her own axes.
    own: Vec<Vec<(usize, &'a crate::Axis)>>,
    /// Whether any rower is evaluated per configuration.
    any_on_demand: bool,
}

/// What one task carries from row to row: the summed blade series and the
/// last periodic `v_init` ([`Mode::PeriodicDrag`], a warm start), and the
/// current row's entries of the rowers evaluated per configuration.
pub(crate) struct Scratch {
    blade: Vec<f64>,
    guess: f64,
    computed: Vec<Option<Entry>>,
}

impl Default for Scratch {
    fn default() -> Scratch {
        Scratch { blade: Vec::new(), guess: f64::NAN, computed: Vec::new() }
    }
}

/// Rower `i`'s entry for her combination `c`: computed for this row, or from her table.
fn entry<'s>(
    tables: &'s [RowerTable],
    computed: &'s [Option<Entry>],
    i: usize,
    c: usize,
) -> (&'s Result<RowerSummary, String>, f64, &'s [f64]) {
    match computed.get(i).and_then(Option::as_ref) {
        Some(e) => (&e.0, e.1, e.2.as_slice()),
        None => {
            let table = &tables[i];
            (&table.entries[c].0, table.entries[c].1, table.series.get(c).map_or(&[][..], Vec::as_slice))
        }
    }
}

impl<'a> Plan<'a> {
    /// Per rower, every combination of her own axes, precomputed on `pool`
    /// (the blade series of different rowers add, so the mean speed is a sum
    /// of per-rower scalars; MODEL.md §7). A rower whose table would take
    /// more than `table_bytes` is evaluated per configuration instead.
    pub(crate) fn new(
        model: &'a RiggingModel,
        grid: &'a Grid,
        pool: &rayon::ThreadPool,
        progress: &(dyn Fn(u64, u64) + Sync),
        table_bytes: usize,
    ) -> Result<Plan<'a>, RiggingError> {
        let seats = model.seats();
        for a in &grid.axes {
            if !seats.contains(&a.seat) {
                return Err(GridError::UnknownSeat { axis: a.name(), rowers: seats.len() }.into());
            }
        }
        // Strides: last axis fastest, in the full grid and in each rower's sub-grid.
        let mut axes = Vec::with_capacity(grid.axes.len());
        let mut stride = 1u64;
        let mut rower_stride = vec![1usize; seats.len()];
        for a in grid.axes.iter().rev() {
            let rower = seats.iter().position(|s| *s == a.seat).unwrap_or(0);
            axes.push(AxisIndex { stride, size: a.values.len() as u64, rower, rower_stride: rower_stride[rower] });
            stride *= a.values.len() as u64;
            rower_stride[rower] *= a.values.len();
        }
        axes.reverse();
        let own: Vec<Vec<(usize, &crate::Axis)>> = (0..seats.len())
            .map(|i| axes.iter().zip(&grid.axes).filter(|(x, _)| x.rower == i).map(|(x, a)| (x.rower_stride, a)).collect())
            .collect();
        let periodic = model.mode() == Mode::PeriodicDrag;
        let entry_bytes = 96 + if periodic { 8 * model.samples() } else { 0 };
        let held: Vec<bool> = rower_stride.iter().map(|&count| count.saturating_mul(entry_bytes) <= table_bytes).collect();
        let table_total: u64 = rower_stride.iter().zip(&held).filter(|(_, h)| **h).map(|(c, _)| *c as u64).sum();
        let table_done = std::sync::atomic::AtomicU64::new(0);
        let tables: Vec<RowerTable> = pool.install(|| {
            (0..seats.len())
                .map(|i| {
                    if !held[i] {
                        return RowerTable { entries: Vec::new(), series: Vec::new(), on_demand: true };
                    }
                    let count = rower_stride[i];
                    let every = (count / 100).max(1);
                    let rows: Vec<Entry> = (0..count)
                        .into_par_iter()
                        .map(|c| {
                            let e = compute_entry(model, &own[i], i, c);
                            let done = table_done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                            if done.is_multiple_of(every as u64) {
                                progress(done, table_total);
                            }
                            e
                        })
                        .collect();
                    let mut entries = Vec::with_capacity(rows.len());
                    let mut series = Vec::with_capacity(if periodic { rows.len() } else { 0 });
                    for (result, shift, s) in rows {
                        entries.push((result, shift));
                        if periodic {
                            series.push(s);
                        }
                    }
                    RowerTable { entries, series, on_demand: false }
                })
                .collect()
        });
        progress(table_total, table_total);
        let any_on_demand = tables.iter().any(|t| t.on_demand);
        Ok(Plan { model, grid, axes, tables, own, any_on_demand })
    }

    /// Number of configurations.
    pub(crate) fn configurations(&self) -> u64 {
        self.axes.first().map_or(1, |a| a.stride * a.size)
    }

    /// Number of rowers.
    pub(crate) fn rowers(&self) -> usize {
        self.tables.len()
    }

    /// The digit (value index) of row `index` on every axis, in axis order.
    pub(crate) fn digits(&self, index: u64) -> impl Iterator<Item = usize> + '_ {
        self.axes.iter().map(move |a| ((index / a.stride) % a.size) as usize)
    }

    /// Row `index`'s entry in every rower's sub-grid table, into `combo`.
    fn combo(&self, index: u64, combo: &mut [usize]) {
        combo.fill(0);
        for a in &self.axes {
            combo[a.rower] += ((index / a.stride) % a.size) as usize * a.rower_stride;
        }
    }

    /// The mean speed of row `index`, or why it is infeasible; its sub-grid
    /// entries are left in `combo` and `scratch` (for [`Plan::work_j`]).
    /// `scratch` carries the periodic warm start between rows of one task.
    /// The one evaluation behind every sweep output.
    pub(crate) fn evaluate(&self, index: u64, combo: &mut [usize], scratch: &mut Scratch) -> Result<f64, Cow<'_, str>> {
        self.combo(index, combo);
        let Scratch { blade, guess, computed } = scratch;
        if self.any_on_demand {
            computed.resize_with(self.tables.len(), || None);
            for (i, slot) in computed.iter_mut().enumerate() {
                *slot = self.tables[i].on_demand.then(|| compute_entry(self.model, &self.own[i], i, combo[i]));
            }
        }
        let mut speed = self.model.fixed_mean_speed_mps();
        for (i, c) in combo.iter().enumerate() {
            match computed.get(i).and_then(Option::as_ref) {
                Some((Err(r), ..)) => return Err(Cow::Owned(r.clone())),
                Some((Ok(s), ..)) => speed += s.speed_contribution_mps,
                None => match &self.tables[i].entries[*c].0 {
                    Err(r) => return Err(Cow::Borrowed(r)),
                    Ok(s) => speed += s.speed_contribution_mps,
                },
            }
        }
        for i in 1..self.tables.len() {
            let (bow, stern) = (entry(&self.tables, computed, i - 1, combo[i - 1]).1, entry(&self.tables, computed, i, combo[i]).1);
            self.model.validate_pair(i - 1, bow, stern).map_err(|e| Cow::Owned(e.to_string()))?;
        }
        if self.model.mode() == Mode::PeriodicDrag {
            // Not additive (the drag is quadratic in the speed): sum the
            // rowers' blade series, then solve the periodic speed (MODEL.md §7).
            blade.clear();
            blade.resize(self.model.samples(), 0.0);
            for (i, c) in combo.iter().enumerate() {
                for (t, x) in blade.iter_mut().zip(entry(&self.tables, computed, i, *c).2) {
                    *t += x;
                }
            }
            let p = self.model.periodic_speed_from(blade, *guess, None).map_err(|e| Cow::Owned(e.to_string()))?;
            speed = p.mean_speed_mps;
            *guess = p.v_init_mps;
        }
        // The last guard before any output: a non-finite number is never written.
        let work_finite =
            combo.iter().enumerate().all(|(i, c)| entry(&self.tables, computed, i, *c).0.as_ref().is_ok_and(|s| s.work_j.is_finite()));
        if !speed.is_finite() || !work_finite {
            return Err(Cow::Owned(format!("the model gave a non-finite result (mean speed {speed} m/s)")));
        }
        Ok(speed)
    }

    /// Handle work per rower (J), bow first, of a feasible row's `combo`
    /// and `scratch` (as [`Plan::evaluate`] left them).
    pub(crate) fn work_j<'c>(&'c self, combo: &'c [usize], scratch: &'c Scratch) -> impl Iterator<Item = f64> + 'c {
        combo.iter().enumerate().map(|(i, c)| entry(&self.tables, &scratch.computed, i, *c).0.as_ref().map_or(f64::NAN, |s| s.work_j))
    }

    /// Writes row `index` as CSV; whether it is feasible.
    fn row(&self, index: u64, out: &mut String, best: &mut Best, scratch: &mut Scratch, combo: &mut [usize]) -> bool {
        for (digit, axis) in self.digits(index).zip(&self.grid.axes) {
            let _ = write!(out, "{},", axis.values[digit]);
        }
        match self.evaluate(index, combo, scratch) {
            Ok(speed) => {
                let _ = write!(out, "true,{speed}");
                for w in self.work_j(combo, scratch) {
                    let _ = write!(out, ",{w}");
                }
                out.push_str(",\n");
                best.offer(index, speed);
                true
            }
            Err(r) => {
                out.push_str("false,");
                for _ in 0..self.rowers() {
                    out.push(',');
                }
                out.push(',');
                push_csv_field(out, &r);
                out.push('\n');
                false
            }
        }
    }

    /// The summary of a finished sweep.
    pub(crate) fn summary(&self, feasible: u64, best: Best, start: Instant) -> SweepSummary {
        let seats = self.model.seats();
        let best = best.0.map(|(index, mean_speed_mps)| {
            let values = self.grid.values(index);
            let change = self.grid.change(&values);
            let work_j =
                seats.iter().map(|s| self.model.rower_summary(*s, &change.get(*s)).map(|s| s.work_j).unwrap_or(f64::NAN)).collect();
            BestConfiguration { index, values, mean_speed_mps, work_j }
        });
        SweepSummary {
            configurations: self.configurations(),
            feasible,
            best,
            baseline_mean_speed_mps: self.model.baseline_mean_speed_mps(),
            elapsed_s: start.elapsed().as_secs_f64(),
        }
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

/// The sweep table's column names (CLI.md `sweep --out`): the axes
/// `r{seat}_{param}`, `feasible`, `mean_speed_mps`, `work_r{seat}_j` per
/// rower and `reason`.
pub fn sweep_columns(grid: &Grid, seats: &[Seat]) -> Vec<String> {
    let mut columns: Vec<String> = grid.axes.iter().map(crate::Axis::column).collect();
    columns.push("feasible".to_owned());
    columns.push("mean_speed_mps".to_owned());
    columns.extend(seats.iter().map(|s| format!("work_r{s}_j")));
    columns.push("reason".to_owned());
    columns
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
    let start = Instant::now();
    let pool = pool(threads)?;
    let plan = Plan::new(model, grid, &pool, progress.tables, table_bytes)?;
    let total = plan.configurations();
    let mut header = sweep_columns(grid, &model.seats()).join(",");
    header.push('\n');
    writer.write_all(header.as_bytes())?;
    let mut feasible = 0u64;
    let mut best = Best::default();
    let mut chunk_start = 0u64;
    while chunk_start < total {
        let chunk_end = (chunk_start + CHUNK).min(total);
        let tasks: Vec<u64> = (chunk_start..chunk_end).step_by(TASK as usize).collect();
        let parts: Vec<(String, u64, Best)> = pool.install(|| {
            tasks
                .par_iter()
                .map(|&s| {
                    let mut out = String::with_capacity(64 * TASK as usize);
                    let mut ok = 0;
                    let mut b = Best::default();
                    let mut scratch = Scratch::default();
                    let mut combo = vec![0; plan.rowers()];
                    for index in s..(s + TASK).min(chunk_end) {
                        if plan.row(index, &mut out, &mut b, &mut scratch, &mut combo) {
                            ok += 1;
                        }
                    }
                    (out, ok, b)
                })
                .collect()
        });
        for (text, ok, b) in parts {
            writer.write_all(text.as_bytes())?;
            feasible += ok;
            best.merge(b);
        }
        (progress.rows)(chunk_end);
        chunk_start = chunk_end;
    }
    writer.flush()?;
    Ok(plan.summary(feasible, best, start))
}
