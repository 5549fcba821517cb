//! Parallel grid sweeps streamed to CSV (CLI.md `sweep --out`), with the
//! energy audit of every configuration (MODEL.md §8) appended to each row.

use std::fmt::Write as _;
use std::io::Write;
use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use crate::audit::{section7, EnergyAudit};
use crate::{Grid, GridError, HydroSummary, Mode, RiggingChange, RiggingError, RiggingModel, RowerOutcome, RowerSummary};

/// Configurations evaluated and written per chunk (in order).
const CHUNK: u64 = 1 << 16;
/// Configurations per parallel task inside a chunk.
const TASK: u64 = 2048;
/// The same in [`Mode::Hydrodynamic`], where each configuration is a solve.
const HYDRO_TASK: u64 = 16;

/// The energy-audit columns appended to every row, after `reason` (MODEL.md §8).
pub const AUDIT_COLUMNS: [&str; 9] =
    ["w_handle_j", "w_slip_j", "w_prop_j", "w_drag_j", "w_crew_j", "closure_j", "implied_slip_j", "creates_energy", "blade_law_ratio"];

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
}

/// What a sweep did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepSummary {
    /// Configurations evaluated (= rows written).
    pub configurations: u64,
    /// Of which feasible.
    pub feasible: u64,
    /// Feasible configurations whose energy audit says they create energy
    /// (implied slip below zero, MODEL.md §8).
    pub energy_creating: u64,
    /// The fastest feasible one, if any.
    pub best: Option<BestConfiguration>,
    /// The baseline (no change) mean speed (m/s).
    pub baseline_mean_speed_mps: f64,
    /// The baseline's energy audit.
    pub baseline_audit: Option<EnergyAudit>,
    /// The mode.
    pub mode: Mode,
    /// Wall time (s).
    pub elapsed_s: f64,
}

/// One rower's precomputed results over her own sub-grid.
struct RowerTable {
    entries: Vec<(Result<RowerSummary, String>, f64)>,
    /// Her change per entry.
    changes: Vec<RiggingChange>,
    /// The §7 modes: her outcome per entry (`None` when infeasible).
    outcomes: Vec<Option<RowerOutcome>>,
    /// `ForceConstrained`, `PowerConstrained`: her part of the velocity per entry.
    velocity: Vec<Vec<f64>>,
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
    fixed_velocity: Vec<f64>,
}

/// What one task carries from row to row.
#[derive(Default)]
struct Scratch {
    blade: Vec<f64>,
    velocity: Vec<f64>,
    guess: Option<f64>,
    warm: Option<HydroSummary>,
}

/// The outcome of one row.
struct Row {
    speed: f64,
    work: Vec<f64>,
    audit: EnergyAudit,
}

impl Plan<'_> {
    /// Writes row `index`; returns whether it is feasible and whether it creates energy.
    fn row(&self, index: u64, out: &mut String, best: &mut Option<(u64, f64)>, scratch: &mut Scratch) -> (bool, bool) {
        let rowers = self.tables.len();
        let mut combo = vec![0usize; rowers];
        for (a, axis) in self.axes.iter().zip(&self.grid.axes) {
            let digit = (index / a.stride) % a.size;
            combo[a.rower] += digit as usize * a.rower_stride;
            let _ = write!(out, "{},", axis.values[digit as usize]);
        }
        let result = self.evaluate(&combo, scratch);
        match result {
            Ok(row) => {
                let _ = write!(out, "true,{}", row.speed);
                for w in &row.work {
                    let _ = write!(out, ",{w}");
                }
                out.push_str(",,");
                let a = &row.audit;
                let _ = write!(
                    out,
                    "{},{},{},{},{},{},{},{},",
                    a.w_handle_j, a.w_slip_j, a.w_prop_j, a.w_drag_j, a.w_crew_j, a.closure_j, a.implied_slip_j, a.creates_energy
                );
                if let Some(r) = a.blade_law_ratio {
                    let _ = write!(out, "{r}");
                }
                out.push('\n');
                if best.is_none_or(|(_, b)| row.speed > b) {
                    *best = Some((index, row.speed));
                }
                (true, a.creates_energy)
            }
            Err(r) => {
                out.push_str("false,");
                for _ in 0..rowers {
                    out.push(',');
                }
                out.push(',');
                push_csv_field(out, &r);
                for _ in 0..AUDIT_COLUMNS.len() {
                    out.push(',');
                }
                out.push('\n');
                (false, false)
            }
        }
    }

    /// The configuration of the rowers' sub-grid entries `combo`.
    fn evaluate(&self, combo: &[usize], scratch: &mut Scratch) -> Result<Row, String> {
        let rowers = self.tables.len();
        let mut speed = self.model.fixed_mean_speed_mps();
        for (table, c) in self.tables.iter().zip(combo) {
            match &table.entries[*c].0 {
                Ok(s) => speed += s.speed_contribution_mps,
                Err(r) => return Err(r.clone()),
            }
        }
        for i in 1..rowers {
            let (bow, stern) = (self.tables[i - 1].entries[combo[i - 1]].1, self.tables[i].entries[combo[i]].1);
            self.model.validate_pair(i - 1, bow, stern).map_err(|e| e.to_string())?;
        }
        let mode = self.model.mode();
        if mode == Mode::Hydrodynamic {
            let Some(hydro) = self.model.hydro() else { return Err("no hydrodynamic model".to_owned()) };
            let changes: Vec<RiggingChange> = self.tables.iter().zip(combo).map(|(t, c)| t.changes[*c]).collect();
            let summary = hydro.summary(&changes, scratch.warm.as_ref()).map_err(|e| e.to_string())?;
            let row = Row { speed: summary.mean_speed_mps, work: summary.work_j.clone(), audit: summary.audit };
            scratch.warm = Some(summary);
            return Ok(row);
        }
        let outcomes: Vec<&RowerOutcome> = self.tables.iter().zip(combo).filter_map(|(t, c)| t.outcomes[*c].as_ref()).collect();
        let m = self.model.samples();
        if mode == Mode::PeriodicDrag {
            // Not additive (the drag is quadratic in the speed): sum the
            // rowers' blade series, then solve the periodic speed (MODEL.md §7).
            scratch.blade.clear();
            scratch.blade.resize(m, 0.0);
            for o in &outcomes {
                for (t, x) in scratch.blade.iter_mut().zip(&o.blade_x_n) {
                    *t += x;
                }
            }
            let guess = scratch.guess.unwrap_or(f64::NAN);
            let p = self.model.periodic_speed_from(&scratch.blade, guess, Some(&mut scratch.velocity)).map_err(|e| e.to_string())?;
            speed = p.mean_speed_mps;
            scratch.guess = Some(p.v_init_mps);
        } else {
            scratch.velocity.clear();
            scratch.velocity.extend_from_slice(&self.fixed_velocity);
            for (table, c) in self.tables.iter().zip(combo) {
                for (v, x) in scratch.velocity.iter_mut().zip(&table.velocity[*c]) {
                    *v += x;
                }
            }
        }
        let audit = section7(&self.model.audit_inputs(), &outcomes, &scratch.velocity);
        let work = outcomes.iter().map(|o| o.work_j).collect();
        Ok(Row { speed, work, audit })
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

/// The CSV header of a sweep of `grid` over a crew with `seats` (CLI.md
/// `sweep --out`, then the audit columns of MODEL.md §8).
pub fn csv_header(grid: &Grid, seats: &[rowdyn_dynamics::Seat]) -> String {
    let mut header = String::new();
    for a in &grid.axes {
        let _ = write!(header, "{},", a.column());
    }
    header.push_str("feasible,mean_speed_mps");
    for s in seats {
        let _ = write!(header, ",work_r{s}_j");
    }
    header.push_str(",reason");
    for c in AUDIT_COLUMNS {
        header.push(',');
        header.push_str(c);
    }
    header.push('\n');
    header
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
    let mode = model.mode();
    // Per rower: every combination of her own axes (the blade series of
    // different rowers add, so in the §7 modes without recomputed drag the
    // mean speed is a sum of per-rower scalars).
    let tables: Vec<RowerTable> = pool.install(|| {
        (0..seats.len())
            .map(|i| {
                let own: Vec<(&AxisIndex, &crate::Axis)> = axes.iter().zip(&grid.axes).filter(|(x, _)| x.rower == i).collect();
                let count = rower_stride[i];
                type Entry = ((Result<RowerSummary, String>, f64), RiggingChange, Option<RowerOutcome>, Vec<f64>);
                let rows: Vec<Entry> = (0..count)
                    .into_par_iter()
                    .map(|c| {
                        let mut change = RiggingChange::NONE;
                        for (x, a) in &own {
                            change.set(a.param, a.values[(c / x.rower_stride) % a.values.len()]);
                        }
                        let shift = change.foot_stretcher_m;
                        if mode == Mode::Hydrodynamic {
                            let ok = model.validate_rower_at(i, &change).map(|()| RowerSummary::UNCHANGED).map_err(|e| e.to_string());
                            return ((ok, shift), change, None, Vec::new());
                        }
                        match model.rower_outcome_at(i, &change) {
                            Ok(o) => {
                                let summary = model.summarise(&o);
                                let velocity = if mode == Mode::PeriodicDrag { Vec::new() } else { model.velocity_part(&o.blade_x_n) };
                                ((Ok(summary), shift), change, Some(o), velocity)
                            }
                            Err(e) => ((Err(e.to_string()), shift), change, None, Vec::new()),
                        }
                    })
                    .collect();
                let mut table = RowerTable { entries: Vec::new(), changes: Vec::new(), outcomes: Vec::new(), velocity: Vec::new() };
                for (e, c, o, v) in rows {
                    table.entries.push(e);
                    table.changes.push(c);
                    table.outcomes.push(o);
                    table.velocity.push(v);
                }
                table
            })
            .collect()
    });
    let plan = Plan { model, grid, axes, tables, fixed_velocity: model.fixed_velocity() };
    writer.write_all(csv_header(grid, &seats).as_bytes())?;
    let task = if mode == Mode::Hydrodynamic { HYDRO_TASK } else { TASK };
    let mut feasible = 0u64;
    let mut energy_creating = 0u64;
    let mut best: Option<(u64, f64)> = None;
    let mut chunk_start = 0u64;
    while chunk_start < total {
        let chunk_end = (chunk_start + CHUNK).min(total);
        let tasks: Vec<u64> = (chunk_start..chunk_end).step_by(task as usize).collect();
        type Part = (String, u64, u64, Option<(u64, f64)>);
        let parts: Vec<Part> = pool.install(|| {
            tasks
                .par_iter()
                .map(|&s| {
                    let mut out = String::with_capacity(160 * task as usize);
                    let (mut ok, mut creating) = (0, 0);
                    let mut b = None;
                    let mut scratch = Scratch::default();
                    for index in s..(s + task).min(chunk_end) {
                        let (f, c) = plan.row(index, &mut out, &mut b, &mut scratch);
                        ok += u64::from(f);
                        creating += u64::from(c);
                    }
                    (out, ok, creating, b)
                })
                .collect()
        });
        for (text, ok, creating, b) in parts {
            writer.write_all(text.as_bytes())?;
            feasible += ok;
            energy_creating += creating;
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
        let outcome = model.evaluate(&grid.change(&values)).ok();
        let work_j = match &outcome {
            Some(o) => o.rowers.iter().map(|r| r.work_j).collect(),
            None => vec![f64::NAN; seats.len()],
        };
        BestConfiguration { index, values, mean_speed_mps, work_j, audit: outcome.map(|o| o.audit) }
    });
    Ok(SweepSummary {
        configurations: total,
        feasible,
        energy_creating,
        best,
        baseline_mean_speed_mps: model.baseline_mean_speed_mps(),
        baseline_audit: model.evaluate(&crate::CrewChange::none()).ok().map(|o| o.audit),
        mode,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}
