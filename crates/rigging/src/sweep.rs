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
}

impl Plan<'_> {
    /// Writes row `index`; `scratch` holds the summed blade series and the
    /// last periodic `v_init` (a warm start) between rows of one task.
    fn row(&self, index: u64, out: &mut String, best: &mut Option<(u64, f64)>, scratch: &mut (Vec<f64>, f64)) -> bool {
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
        for (table, c) in self.tables.iter().zip(combo.iter()) {
            match &table.entries[*c].0 {
                Ok(s) => speed += s.speed_contribution_mps,
                Err(r) => {
                    reason = Some(r.clone());
                    break;
                }
            }
        }
        if reason.is_none() {
            for i in 1..rowers {
                let (bow, stern) = (self.tables[i - 1].entries[combo[i - 1]].1, self.tables[i].entries[combo[i]].1);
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
            for (table, c) in self.tables.iter().zip(combo.iter()) {
                for (t, x) in sum.iter_mut().zip(&table.series[*c]) {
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
        match reason {
            None => {
                let _ = write!(out, "true,{speed}");
                for (table, c) in self.tables.iter().zip(combo.iter()) {
                    if let Ok(s) = &table.entries[*c].0 {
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
pub fn run_sweep(model: &RiggingModel, grid: &Grid, threads: usize, writer: &mut impl Write) -> Result<SweepSummary, RiggingError> {
    run_sweep_with_progress(model, grid, threads, writer, &|_| {})
}

/// As [`run_sweep`], calling `progress(done, total)`-style with the number
/// of configurations written so far after every chunk (for a progress bar).
pub fn run_sweep_with_progress(
    model: &RiggingModel,
    grid: &Grid,
    threads: usize,
    writer: &mut impl Write,
    progress: &(dyn Fn(u64) + Sync),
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
    let plan = Plan { model, grid, axes, tables };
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
        progress(chunk_end);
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
