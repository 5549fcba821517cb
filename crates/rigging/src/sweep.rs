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
}

impl<'a> Plan<'a> {
    /// Per rower, every combination of her own axes, precomputed on `pool`
    /// (the blade series of different rowers add, so the mean speed is a sum
    /// of per-rower scalars; MODEL.md §7).
    pub(crate) fn new(model: &'a RiggingModel, grid: &'a Grid, pool: &rayon::ThreadPool) -> Result<Plan<'a>, RiggingError> {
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
        let tables: Vec<RowerTable> = pool.install(|| {
            (0..seats.len())
                .map(|i| {
                    let own: Vec<(&AxisIndex, &crate::Axis)> = axes.iter().zip(&grid.axes).filter(|(x, _)| x.rower == i).collect();
                    let count = rower_stride[i];
                    let periodic = model.mode() == Mode::PeriodicDrag;
                    let rows: Vec<_> = (0..count)
                        .into_par_iter()
                        .map(|c| {
                            let mut change = RiggingChange::NONE;
                            for (x, a) in &own {
                                change.set(a.param, a.values[(c / x.rower_stride) % a.values.len()]);
                            }
                            let shift = change.foot_stretcher_m;
                            if periodic {
                                match model.rower_outcome_at(i, &change) {
                                    Ok(o) => {
                                        let summary = model.summarise(&o);
                                        ((Ok(summary), shift), o.blade_x_n)
                                    }
                                    Err(e) => ((Err(e.to_string()), shift), Vec::new()),
                                }
                            } else {
                                ((model.rower_summary_at(i, &change).map_err(|e| e.to_string()), shift), Vec::new())
                            }
                        })
                        .collect();
                    let (entries, series) = rows.into_iter().unzip();
                    RowerTable { entries, series }
                })
                .collect()
        });
        Ok(Plan { model, grid, axes, tables })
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
    /// entries are left in `combo` (for [`Plan::work_j`]). `scratch` holds
    /// the summed blade series and the last periodic `v_init` (a warm start)
    /// between rows of one task. The one evaluation behind every sweep output.
    pub(crate) fn evaluate(&self, index: u64, combo: &mut [usize], scratch: &mut Scratch) -> Result<f64, Cow<'_, str>> {
        self.combo(index, combo);
        let mut speed = self.model.fixed_mean_speed_mps();
        for (table, c) in self.tables.iter().zip(combo.iter()) {
            match &table.entries[*c].0 {
                Ok(s) => speed += s.speed_contribution_mps,
                Err(r) => return Err(Cow::Borrowed(r)),
            }
        }
        for i in 1..self.tables.len() {
            let (bow, stern) = (self.tables[i - 1].entries[combo[i - 1]].1, self.tables[i].entries[combo[i]].1);
            self.model.validate_pair(i - 1, bow, stern).map_err(|e| Cow::Owned(e.to_string()))?;
        }
        if self.model.mode() == Mode::PeriodicDrag {
            // Not additive (the drag is quadratic in the speed): sum the
            // rowers' blade series, then solve the periodic speed (MODEL.md §7).
            let Scratch { blade, guess } = scratch;
            blade.clear();
            blade.resize(self.model.samples(), 0.0);
            for (table, c) in self.tables.iter().zip(combo.iter()) {
                for (t, x) in blade.iter_mut().zip(&table.series[*c]) {
                    *t += x;
                }
            }
            let p = self.model.periodic_speed_from(blade, *guess, None).map_err(|e| Cow::Owned(e.to_string()))?;
            speed = p.mean_speed_mps;
            *guess = p.v_init_mps;
        }
        Ok(speed)
    }

    /// Handle work per rower (J), bow first, of a feasible row's `combo`.
    pub(crate) fn work_j<'c>(&'c self, combo: &'c [usize]) -> impl Iterator<Item = f64> + 'c {
        self.tables.iter().zip(combo).map(|(table, c)| table.entries[*c].0.as_ref().map_or(f64::NAN, |s| s.work_j))
    }

    /// Writes row `index` as CSV; whether it is feasible.
    fn row(&self, index: u64, out: &mut String, best: &mut Best, scratch: &mut Scratch, combo: &mut [usize]) -> bool {
        for (digit, axis) in self.digits(index).zip(&self.grid.axes) {
            let _ = write!(out, "{},", axis.values[digit]);
        }
        match self.evaluate(index, combo, scratch) {
            Ok(speed) => {
                let _ = write!(out, "true,{speed}");
                for w in self.work_j(combo) {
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

/// What one task carries from row to row: the summed blade series and the
/// last periodic `v_init` ([`Mode::PeriodicDrag`]).
pub(crate) struct Scratch {
    blade: Vec<f64>,
    guess: f64,
}

impl Default for Scratch {
    fn default() -> Scratch {
        Scratch { blade: Vec::new(), guess: f64::NAN }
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
    let start = Instant::now();
    let pool = pool(threads)?;
    let plan = Plan::new(model, grid, &pool)?;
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
        progress(chunk_end);
        chunk_start = chunk_end;
    }
    writer.flush()?;
    Ok(plan.summary(feasible, best, start))
}
