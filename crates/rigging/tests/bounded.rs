#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs)]
//! Bounded memory: a rower whose table would not fit is evaluated per
//! configuration, with the very same rows; both phases report progress.
mod common;

use std::sync::atomic::{AtomicU64, Ordering};

use common::{lw2x, lw2x_correction, seat};
use rowdyn_rigging::{sweep_with_budget, Axis, Grid, Mode, Param, RiggingModel, RiggingOptions, SweepProgress};

fn grid() -> Grid {
    let axis = |rower, param, n: usize| Axis::new(seat(rower), param, (0..n).map(|k| -0.03 + 0.06 * k as f64 / (n - 1) as f64).collect());
    Grid::new(
        vec![axis(1, Param::Inboard, 5), axis(1, Param::FootStretcher, 4), axis(2, Param::Inboard, 3), axis(2, Param::FootStretcher, 5)],
        &[seat(1), seat(2)],
        10_000,
    )
    .unwrap()
}

fn run(rig: &RiggingModel, budget: usize) -> (Vec<u8>, u64, u64) {
    let tables = AtomicU64::new(0);
    let rows = AtomicU64::new(0);
    let progress = SweepProgress {
        tables: &|done, _| {
            tables.fetch_max(done, Ordering::Relaxed);
        },
        rows: &|done| {
            rows.fetch_max(done, Ordering::Relaxed);
        },
    };
    let mut out = Vec::new();
    sweep_with_budget(rig, &grid(), 2, &mut out, &progress, budget).unwrap();
    (out, tables.load(Ordering::Relaxed), rows.load(Ordering::Relaxed))
}

#[test]
fn streaming_every_rower_gives_the_same_rows_as_the_tables() {
    let crew = lw2x();
    for mode in [Mode::ForceConstrained, Mode::PeriodicDrag] {
        let rig = RiggingModel::with_options(&crew, &lw2x_correction(), RiggingOptions { mode, ..RiggingOptions::default() }).unwrap();
        let (held, table_entries, rows) = run(&rig, usize::MAX);
        let (streamed, no_tables, rows_streamed) = run(&rig, 0);
        assert_eq!(held, streamed, "{mode:?}");
        assert_eq!(table_entries, 20 + 15, "every table entry reported");
        assert_eq!(no_tables, 0);
        assert_eq!((rows, rows_streamed), (300, 300));
    }
}
