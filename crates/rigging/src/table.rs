//! A sweep's per-rower tables (docs/model.md §7, sweeps): every combination
//! of one rower's own axes evaluated once, then combined with the other
//! rowers' into every configuration of the grid. What an entry holds is the
//! engine's; how the tables are built, bounded and read is the same for all.

use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use crate::baseline::Baseline;
use crate::change::RiggingChange;
use crate::grid::{GridIndex, PerRower};
use crate::outcome::EnergyAudit;

/// One rower's entry for one combination of her axes.
pub(crate) struct Entry<E> {
    /// Her change.
    pub(crate) change: RiggingChange,
    /// The engine's part of her, or why her change is infeasible.
    pub(crate) result: Result<E, String>,
}

/// How an engine's rower entry is made: rower index and her change.
pub(crate) type Compute<'a, E> = dyn Fn(usize, &RiggingChange) -> Result<E, String> + Sync + 'a;

/// How a sweep's tables are built: on which threads, reporting to whom,
/// within which memory budget.
pub(crate) struct TableBuild<'p> {
    /// The sweep's thread pool.
    pub(crate) pool: &'p rayon::ThreadPool,
    /// Told `(entries done, entries in all)` now and then.
    pub(crate) progress: &'p (dyn Fn(u64, u64) + Sync),
    /// The most memory the tables may take (bytes).
    pub(crate) table_bytes: usize,
}

/// One rower's entries over her own sub-grid.
struct RowerTable<E> {
    entries: Vec<Entry<E>>,
    /// The table was too large to hold: her entries are computed per
    /// configuration instead (a single rower's grid is all hers, so nothing
    /// would be reused anyway).
    on_demand: bool,
}

/// Every rower's table of one sweep.
pub(crate) struct Tables<E> {
    tables: Vec<RowerTable<E>>,
    /// Whether any rower is evaluated per configuration.
    any_on_demand: bool,
}

impl<E: Send + Sync> Tables<E> {
    /// Per rower, every combination of her own axes, computed on the pool.
    /// A rower whose table would take more than the budget at `entry_bytes`
    /// an entry is evaluated per configuration instead, so that the memory
    /// of a sweep stays bounded for any grid (a single rower's 8 M grid
    /// streams like a double's 41⁴ one).
    pub(crate) fn new(index: &GridIndex<'_>, build: &TableBuild<'_>, entry_bytes: usize, compute: &Compute<'_, E>) -> Tables<E> {
        let held: Vec<bool> = index.combinations.iter().map(|&count| count.saturating_mul(entry_bytes) <= build.table_bytes).collect();
        let total: u64 = index.combinations.iter().zip(&held).filter(|(_, h)| **h).map(|(c, _)| *c as u64).sum();
        let done = AtomicU64::new(0);
        let tables: Vec<RowerTable<E>> = build.pool.install(|| {
            (0..index.rowers())
                .map(|i| {
                    if !held[i] {
                        return RowerTable { entries: Vec::new(), on_demand: true };
                    }
                    let count = index.combinations[i];
                    let every = (count / 100).max(1);
                    let entries: Vec<Entry<E>> = (0..count)
                        .into_par_iter()
                        .map(|c| {
                            let e = entry(index, compute, i, c);
                            let so_far = done.fetch_add(1, Ordering::Relaxed) + 1;
                            if so_far.is_multiple_of(every as u64) {
                                (build.progress)(so_far, total);
                            }
                            e
                        })
                        .collect();
                    RowerTable { entries, on_demand: false }
                })
                .collect()
        });
        (build.progress)(total, total);
        let any_on_demand = tables.iter().any(|t| t.on_demand);
        Tables { tables, any_on_demand }
    }

    /// Configuration `index`: its rowers' entries (bow first; those not held
    /// computed now by `compute`) handed to `row` when every rower's change
    /// is feasible and no neighbours' spaces overlap; else the first reason.
    pub(crate) fn row<R>(
        &self,
        base: &Baseline,
        grid: &GridIndex<'_>,
        index: u64,
        compute: &Compute<'_, E>,
        row: impl FnOnce(&[&Entry<E>], &[&E]) -> Result<R, String>,
    ) -> Result<R, String> {
        let rowers = self.tables.len();
        let combo = grid.combination(index);
        let computed: PerRower<Option<Entry<E>>> = if self.any_on_demand {
            (0..rowers).map(|i| self.tables[i].on_demand.then(|| entry(grid, compute, i, combo[i]))).collect()
        } else {
            PerRower::new()
        };
        let entries: PerRower<&Entry<E>> = (0..rowers)
            .map(|i| match computed.get(i) {
                Some(Some(e)) => e,
                _ => &self.tables[i].entries[combo[i]],
            })
            .collect();
        let mut parts: PerRower<&E> = PerRower::new();
        for e in &entries {
            match &e.result {
                Ok(p) => parts.push(p),
                Err(r) => return Err(r.clone()),
            }
        }
        for i in 1..rowers {
            base.validate_pair(i - 1, entries[i - 1].change.foot_stretcher_m, entries[i].change.foot_stretcher_m)
                .map_err(|e| e.to_string())?;
        }
        row(&entries, &parts)
    }
}

/// Rower `i`'s entry for her sub-grid combination `c`.
fn entry<E>(index: &GridIndex<'_>, compute: &Compute<'_, E>, i: usize, c: usize) -> Entry<E> {
    let change = index.rower_change(i, c);
    Entry { result: compute(i, &change), change }
}

/// The outcome of one feasible row: what the CSV writes and the column table holds.
pub(crate) struct Row {
    /// Mean boat speed (m/s).
    pub(crate) speed: f64,
    /// Handle work per rower, bow first (J).
    pub(crate) work: PerRower<f64>,
    /// Its energy audit (docs/model.md §8).
    pub(crate) audit: EnergyAudit,
}

impl Row {
    /// Whether every number the row writes is finite.
    pub(crate) fn is_finite(&self) -> bool {
        let a = &self.audit;
        self.speed.is_finite()
            && self.work.iter().all(|w| w.is_finite())
            && [a.w_handle_j, a.w_slip_j, a.w_prop_j, a.w_drag_j, a.w_crew_j, a.closure_j, a.implied_slip_j].iter().all(|x| x.is_finite())
            && a.blade_law_ratio.is_none_or(f64::is_finite)
    }
}

/// A sweep's rows in one engine: the tables it built and how it combines them.
pub(crate) trait Sweeper: Sync {
    /// Configurations per parallel task. Warm starts restart at every task,
    /// so the size must not depend on the thread count: a sweep's numbers
    /// are then the same on any number of threads.
    fn task(&self) -> u64;

    /// A task's evaluator of rows, carrying what it reuses from row to row.
    fn rows(&self) -> Box<dyn RowSolver + '_>;
}

/// One task's rows, in grid order.
pub(crate) trait RowSolver {
    /// Row `index`: its speed, work and audit, or why it is infeasible.
    fn row(&mut self, index: u64) -> Result<Row, String>;
}
