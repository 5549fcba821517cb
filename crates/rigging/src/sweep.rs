//! Parallel grid sweeps streamed to CSV (CLI.md `sweep --out`).

use std::fmt::Write as _;
use std::io::Write;
use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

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
    /// Where the baseline's rower motion came from: `forces` (calibrated
    /// foot forces) or `crew` (a gate-only crew's motion from the boat).
    pub rower_motion: &'static str,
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
const TABLE_BYTES: usize = 64 << 20;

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

struct Plan<'a> {
    model: &'a RiggingModel,
    grid: &'a Grid,
    axes: Vec<AxisIndex>,
    tables: Vec<RowerTable>,
    /// Per rower: `(her sub-grid stride, axis)` of her own axes.
    own: Vec<Vec<(usize, &'a crate::Axis)>>,
    /// Whether any rower is evaluated per configuration.
    any_on_demand: bool,
}

impl Plan<'_> {
    /// Writes row `index`; `scratch` holds the summed blade series and the
    /// last periodic `v_init` (a warm start) between rows of one task.
    fn row(&self, index: u64, out: &mut String, best: &mut Option<(u64, f64)>, scratch: &mut (Vec<f64>, f64)) -> bool {
        if self.any_on_demand {
            return self.row_on_demand(index, out, best, scratch);
        }
        self.row_with(index, out, best, scratch, |i, c| {
            let table = &self.tables[i];
            (&table.entries[c].0, table.entries[c].1, table.series.get(c).map_or(&[][..], Vec::as_slice))
        })
    }

    /// [`Plan::row`] with the rowers whose table is not held computed here.
    fn row_on_demand(&self, index: u64, out: &mut String, best: &mut Option<(u64, f64)>, scratch: &mut (Vec<f64>, f64)) -> bool {
        let rowers = self.tables.len();
        let mut combo = vec![0usize; rowers];
        for a in &self.axes {
            combo[a.rower] += ((index / a.stride) % a.size) as usize * a.rower_stride;
        }
        let computed: Vec<Option<Entry>> =
            (0..rowers).map(|i| self.tables[i].on_demand.then(|| compute_entry(self.model, &self.own[i], i, combo[i]))).collect();
        self.row_with(index, out, best, scratch, |i, c| match &computed[i] {
            Some(e) => (&e.0, e.1, e.2.as_slice()),
            None => {
                let table = &self.tables[i];
                (&table.entries[c].0, table.entries[c].1, table.series.get(c).map_or(&[][..], Vec::as_slice))
            }
        })
    }

    /// Writes row `index` with `entry(rower, her combination)` giving each
    /// rower's result, foot-stretcher shift and blade series.
    fn row_with<'e>(
        &self,
        index: u64,
        out: &mut String,
        best: &mut Option<(u64, f64)>,
        scratch: &mut (Vec<f64>, f64),
        entry: impl Fn(usize, usize) -> (&'e Result<RowerSummary, String>, f64, &'e [f64]),
    ) -> bool {
        let rowers = self.tables.len();
        let mut combo = [0usize; 16];
        let mut combos: Vec<usize>;
        let combo: &mut [usize] = if rowers <= 16 {
            &mut combo[..rowers]
        } else {
            combos = vec![0; rowers];
            &mut combos
        };
        for (a, axis) in self.axes.iter().zip(&self.grid.axes) {
            let digit = (index / a.stride) % a.size;
            combo[a.rower] += digit as usize * a.rower_stride;
            let _ = write!(out, "{},", axis.values[digit as usize]);
        }
        let mut reason: Option<String> = None;
        let mut speed = self.model.fixed_mean_speed_mps();
        for (i, c) in combo.iter().enumerate() {
            match entry(i, *c).0 {
                Ok(s) => speed += s.speed_contribution_mps,
                Err(r) => {
                    reason = Some(r.clone());
                    break;
                }
            }
        }
        if reason.is_none() {
            for i in 1..rowers {
                let (bow, stern) = (entry(i - 1, combo[i - 1]).1, entry(i, combo[i]).1);
                if let Err(e) = self.model.validate_pair(i - 1, bow, stern) {
                    reason = Some(e.to_string());
                    break;
                }
            }
        }
        if reason.is_none() && self.model.mode() == Mode::PeriodicDrag {
            // Not additive (the drag is quadratic in the speed): sum the
            // rowers' blade series, then solve the periodic speed (MODEL.md §7).
            let (sum, guess) = scratch;
            sum.clear();
            sum.resize(self.model.samples(), 0.0);
            for (i, c) in combo.iter().enumerate() {
                for (t, x) in sum.iter_mut().zip(entry(i, *c).2) {
                    *t += x;
                }
            }
            match self.model.periodic_speed_from(sum, *guess, None) {
                Ok(p) => {
                    speed = p.mean_speed_mps;
                    *guess = p.v_init_mps;
                }
                Err(e) => reason = Some(e.to_string()),
            }
        }
        // The last guard before the CSV: a non-finite number is never written.
        if reason.is_none() {
            let work_finite = combo.iter().enumerate().all(|(i, c)| entry(i, *c).0.as_ref().map_or(true, |s| s.work_j.is_finite()));
            if !speed.is_finite() || !work_finite {
                reason = Some(format!("the model gave a non-finite result (mean speed {speed} m/s)"));
            }
        }
        match reason {
            None => {
                let _ = write!(out, "true,{speed}");
                for (i, c) in combo.iter().enumerate() {
                    if let Ok(s) = entry(i, *c).0 {
                        let _ = write!(out, ",{}", s.work_j);
                    }
                }
                // An empty `reason`, then the rower-motion source.
                out.push_str(",,");
                out.push_str(self.model.rower_motion().name());
                out.push('\n');
                if best.is_none_or(|(_, b)| speed > b) {
                    *best = Some((index, speed));
                }
                true
            }
            Some(r) => {
                out.push_str("false,");
                for _ in 0..rowers {
                    out.push(',');
                }
                out.push(',');
                push_csv_field(out, &r);
                out.push(',');
                out.push_str(self.model.rower_motion().name());
                out.push('\n');
                false
            }
        }
    }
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
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| RiggingError::ThreadPool { threads, message: e.to_string() })?;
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
    let total = stride;
    // Per rower: every combination of her own axes (the blade series of
    // different rowers add, so the mean speed is a sum of per-rower scalars).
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
                            (progress.tables)(done, table_total);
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
    (progress.tables)(table_total, table_total);
    let any_on_demand = tables.iter().any(|t| t.on_demand);
    let plan = Plan { model, grid, axes, tables, own, any_on_demand };
    // Header.
    let mut header = String::new();
    for a in &grid.axes {
        let _ = write!(header, "{},", a.column());
    }
    header.push_str("feasible,mean_speed_mps");
    for s in &seats {
        let _ = write!(header, ",work_r{s}_j");
    }
    // `rower_motion` is appended (CLI.md: columns are only ever added at the end).
    header.push_str(",reason,rower_motion\n");
    writer.write_all(header.as_bytes())?;
    let mut feasible = 0u64;
    let mut best: Option<(u64, f64)> = None;
    let mut chunk_start = 0u64;
    while chunk_start < total {
        let chunk_end = (chunk_start + CHUNK).min(total);
        let tasks: Vec<u64> = (chunk_start..chunk_end).step_by(TASK as usize).collect();
        type Part = (String, u64, Option<(u64, f64)>);
        let parts: Vec<Part> = pool.install(|| {
            tasks
                .par_iter()
                .map(|&s| {
                    let mut out = String::with_capacity(64 * TASK as usize);
                    let mut ok = 0;
                    let mut b = None;
                    let mut scratch = (Vec::new(), f64::NAN);
                    for index in s..(s + TASK).min(chunk_end) {
                        if plan.row(index, &mut out, &mut b, &mut scratch) {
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
            if let Some((i, v)) = b {
                if best.is_none_or(|(_, bv)| v > bv) {
                    best = Some((i, v));
                }
            }
        }
        (progress.rows)(chunk_end);
        chunk_start = chunk_end;
    }
    writer.flush()?;
    let best = best.map(|(index, mean_speed_mps)| {
        let values = grid.values(index);
        let change = grid.change(&values);
        let work_j = seats.iter().map(|s| model.rower_summary(*s, &change.get(*s)).map(|s| s.work_j).unwrap_or(f64::NAN)).collect();
        BestConfiguration { index, values, mean_speed_mps, work_j }
    });
    Ok(SweepSummary {
        configurations: total,
        feasible,
        best,
        baseline_mean_speed_mps: model.baseline_mean_speed_mps(),
        rower_motion: model.rower_motion().name(),
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}
