#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs)]
//! The in-memory sweep table against the CSV: the same rows, bit for bit,
//! in every mode and on any number of threads.
mod common;

use common::{inboard_grid, lw2x, lw2x_correction, seat, wide_grid};
use rowdyn_rigging::{
    run_sweep_columns, run_sweep_table, Axis, CsvColumns, Grid, Mode, Param, RiggingModel, RiggingOptions, SweepProgress, SweepTable,
};

/// The table as the CSV writes it in every column (`--columns all`), at the
/// table's precision (`rowdyn_rigging::precision`); the band columns
/// (`BAND_COLUMNS`) are the CSV's alone and empty here: these sessions give
/// their mean speed.
fn as_csv(table: &SweepTable) -> String {
    use rowdyn_rigging::precision::{push_fixed, push_trimmed, AXIS_DECIMALS, RATIO_DECIMALS, SPEED_DECIMALS, WORK_DECIMALS};
    let mut out = table.columns.join(",");
    for column in rowdyn_rigging::BAND_COLUMNS {
        out.push_str(&format!(",{column}"));
    }
    out.push('\n');
    for k in 0..table.len() {
        for column in &table.axis_values {
            push_trimmed(&mut out, column[k], AXIS_DECIMALS);
            out.push(',');
        }
        if table.feasible[k] {
            out.push_str("true,");
            push_fixed(&mut out, table.mean_speed_mps[k], SPEED_DECIMALS);
            for w in &table.work_j {
                out.push(',');
                push_fixed(&mut out, w[k], WORK_DECIMALS);
            }
            out.push_str(",,");
            let a = &table.audit;
            for work in [a.w_handle_j[k], a.w_slip_j[k], a.w_prop_j[k], a.w_drag_j[k], a.w_crew_j[k], a.closure_j[k], a.implied_slip_j[k]] {
                push_fixed(&mut out, work, WORK_DECIMALS);
                out.push(',');
            }
            out.push_str(&format!("{},", a.creates_energy[k]));
            if !a.blade_law_ratio[k].is_nan() {
                push_fixed(&mut out, a.blade_law_ratio[k], RATIO_DECIMALS);
            }
            out.push_str(&format!(",{},,\n", table.rower_motion));
        } else {
            assert!(table.mean_speed_mps[k].is_nan() && table.work_j.iter().all(|w| w[k].is_nan()), "row {k}");
            out.push_str("false,");
            out.push_str(&",".repeat(table.work_j.len() + 1));
            let reason = table.reason(k).unwrap();
            if reason.contains([',', '"']) {
                out.push_str(&format!("\"{}\"", reason.replace('"', "\"\"")));
            } else {
                out.push_str(reason);
            }
            let a = &table.audit;
            assert!(a.w_handle_j[k].is_nan() && a.blade_law_ratio[k].is_nan() && !a.creates_energy[k], "row {k}");
            out.push_str(&",".repeat(rowdyn_rigging::AUDIT_COLUMNS.len()));
            out.push_str(&format!(",{},,\n", table.rower_motion));
        }
    }
    out
}

fn both(rig: &RiggingModel, grid: &Grid, threads: usize) -> (String, SweepTable) {
    let mut csv = Vec::new();
    let all = CsvColumns::all(grid, &rig.seats());
    let progress = SweepProgress { tables: &|_, _| {}, rows: &|_| {} };
    let summary = run_sweep_columns(rig, grid, &all, threads, &mut csv, &progress).unwrap();
    let table = run_sweep_table(rig, grid, threads, &|_| {}).unwrap();
    let (mut a, mut b) = (summary, table.summary.clone());
    a.elapsed_s = 0.0;
    b.elapsed_s = 0.0;
    assert_eq!(a, b);
    (String::from_utf8(csv).unwrap(), table)
}

#[test]
fn the_table_holds_the_csv_rows_in_every_mode() {
    let crew = lw2x();
    for mode in [Mode::ForceConstrained, Mode::PowerConstrained, Mode::PeriodicDrag, Mode::Hydrodynamic] {
        let rig = RiggingModel::with_options(&crew, &lw2x_correction(), RiggingOptions { mode, ..Default::default() }).unwrap();
        // A solve per configuration in `Hydrodynamic`: the small grid (still
        // more than one of its tasks, so the warm starts restart as in the CSV).
        let grids = if mode == Mode::Hydrodynamic { vec![inboard_grid(), wide_grid(3)] } else { vec![inboard_grid(), wide_grid(5)] };
        for grid in grids {
            let (csv, table) = both(&rig, &grid, 2);
            assert_eq!(as_csv(&table), csv, "{mode:?}");
        }
    }
}

#[test]
fn infeasible_rows_carry_their_reason_by_code() {
    let crew = lw2x();
    let rig = RiggingModel::thesis(&crew, &lw2x_correction()).unwrap();
    let table = run_sweep_table(&rig, &wide_grid(7), 1, &|_| {}).unwrap();
    let infeasible = table.feasible.iter().filter(|f| !**f).count();
    assert!(infeasible > 0 && infeasible < table.len(), "{infeasible} of {}", table.len());
    assert_eq!(table.summary.feasible as usize, table.len() - infeasible);
    assert_eq!(table.summary.energy_creating as usize, table.audit.creates_energy.iter().filter(|c| **c).count());
    assert_eq!(table.columns.len(), 4 + 2 + 2 + 1 + rowdyn_rigging::AUDIT_COLUMNS.len() + 1);
    assert_eq!(table.columns.last().map(String::as_str), Some("rower_motion"));
    assert!(!table.reasons.is_empty());
    for k in 0..table.len() {
        assert_eq!(table.feasible[k], table.reason_code[k] < 0, "row {k}");
    }
    // Codes index the distinct reasons in order of first appearance.
    let mut seen = Vec::new();
    for code in table.reason_code.iter().filter(|c| **c >= 0) {
        if !seen.contains(code) {
            assert_eq!(*code as usize, seen.len());
            seen.push(*code);
        }
    }
    assert_eq!(seen.len(), table.reasons.len());
    assert!(table.reasons.iter().any(|r| r.contains("rower 2")), "{:?}", table.reasons);
}

#[test]
fn threads_and_task_boundaries_do_not_change_the_table() {
    let crew = lw2x();
    let rig = RiggingModel::thesis(&crew, &lw2x_correction()).unwrap();
    // 9⁴ = 6561 rows: more than one task of rows, the last one partial.
    let grid = wide_grid(9);
    let one = run_sweep_table(&rig, &grid, 1, &|_| {}).unwrap();
    let two = run_sweep_table(&rig, &grid, 2, &|_| {}).unwrap();
    assert_eq!(as_csv(&one), as_csv(&two));
    assert_eq!(one.summary.best, two.summary.best);
    let (csv, _) = both(&rig, &grid, 2);
    assert_eq!(as_csv(&one), csv);
    let done = std::sync::atomic::AtomicU64::new(0);
    let _ = run_sweep_table(&rig, &grid, 2, &|n| {
        done.fetch_max(n, std::sync::atomic::Ordering::Relaxed);
    })
    .unwrap();
    assert_eq!(done.into_inner(), grid.configurations());
}

/// Hydrodynamic rows warm-start from their neighbours within a task; the
/// tasks do not depend on the thread count, so neither do the numbers.
#[test]
fn hydrodynamic_rows_do_not_depend_on_the_thread_count() {
    let crew = lw2x();
    let options = RiggingOptions { mode: Mode::Hydrodynamic, ..Default::default() };
    let rig = RiggingModel::with_options(&crew, &lw2x_correction(), options).unwrap();
    // 3⁴ = 81 rows: several tasks of rows.
    let grid = wide_grid(3);
    let one = run_sweep_table(&rig, &grid, 1, &|_| {}).unwrap();
    let two = run_sweep_table(&rig, &grid, 2, &|_| {}).unwrap();
    assert_eq!(as_csv(&one), as_csv(&two));
}

#[test]
fn a_seat_the_crew_lacks_is_an_error() {
    let crew = lw2x();
    let rig = RiggingModel::thesis(&crew, &lw2x_correction()).unwrap();
    let grid = Grid { axes: vec![Axis::new(seat(3), Param::Inboard, vec![0.0])] };
    let e = run_sweep_table(&rig, &grid, 1, &|_| {}).unwrap_err().to_string();
    assert!(e.contains("r3_inboard") || e.contains("rower 3"), "{e}");
}

/// A sweep audits each configuration from parts made once per rower
/// configuration; that must be the audit of the configuration evaluated on
/// its own (docs/model.md §8).
#[test]
fn a_sweep_row_audit_is_the_audit_of_its_configuration() {
    let crew = lw2x();
    let grid = wide_grid(3);
    for mode in [Mode::ForceConstrained, Mode::PowerConstrained, Mode::PeriodicDrag] {
        let rig = RiggingModel::with_options(&crew, &lw2x_correction(), RiggingOptions { mode, ..Default::default() }).unwrap();
        let table = run_sweep_table(&rig, &grid, 1, &|_| {}).unwrap();
        // PeriodicDrag solves each row's periodic speed from its neighbour's
        // (the sweep) or from scratch (`evaluate`): equal to the solver's tolerance.
        let tolerance = if mode == Mode::PeriodicDrag { 1e-7 } else { 1e-9 };
        let mut checked = 0;
        for k in (0..table.len()).filter(|&k| table.feasible[k]) {
            let values: Vec<f64> = table.axis_values.iter().map(|column| column[k]).collect();
            let own = rig.evaluate(&grid.change(&values)).unwrap().audit;
            let a = &table.audit;
            let close = |x: f64, y: f64| (x - y).abs() <= tolerance * own.w_handle_j.abs();
            assert!(close(a.w_prop_j[k], own.w_prop_j), "{mode:?} row {k}: {} vs {}", a.w_prop_j[k], own.w_prop_j);
            assert!(close(a.w_slip_j[k], own.w_slip_j) && close(a.w_drag_j[k], own.w_drag_j), "{mode:?} row {k}");
            assert!(close(a.w_crew_j[k], own.w_crew_j) && close(a.closure_j[k], own.closure_j), "{mode:?} row {k}");
            assert_eq!(a.creates_energy[k], own.creates_energy, "{mode:?} row {k}");
            let ratio = own.blade_law_ratio.unwrap();
            assert!((a.blade_law_ratio[k] - ratio).abs() <= tolerance * ratio, "{mode:?} row {k}: {} vs {ratio}", a.blade_law_ratio[k]);
            checked += 1;
        }
        assert!(checked > 20, "{mode:?}: {checked} rows");
    }
}

/// A stop flag set by another thread ends the sweep within a row's time
/// with `Stopped` (no partial table); one never set changes nothing.
#[test]
fn a_stop_flag_ends_the_sweep_early() {
    use std::sync::atomic::{AtomicBool, Ordering};
    let crew = lw2x();
    let rig =
        RiggingModel::with_options(&crew, &lw2x_correction(), RiggingOptions { mode: Mode::Hydrodynamic, ..RiggingOptions::default() })
            .unwrap();
    let grid = wide_grid(21);
    let set = AtomicBool::new(true);
    match rowdyn_rigging::run_sweep_table_until(&rig, &grid, 2, &|_| {}, &set) {
        Err(rowdyn_rigging::RiggingError::Stopped { done: 0, configurations }) => assert_eq!(configurations, grid.configurations()),
        other => panic!("{:?}", other.map(|t| t.len())),
    }
    let stop = AtomicBool::new(false);
    let started = std::time::Instant::now();
    let result = std::thread::scope(|scope| {
        scope.spawn(|| {
            std::thread::sleep(std::time::Duration::from_millis(200));
            stop.store(true, Ordering::Relaxed);
        });
        rowdyn_rigging::run_sweep_table_until(&rig, &grid, 2, &|_| {}, &stop)
    });
    let e = result.map(|t| t.len()).unwrap_err();
    assert!(matches!(e, rowdyn_rigging::RiggingError::Stopped { done, configurations } if done < configurations), "{e}");
    assert!(e.to_string().starts_with("stopped after "), "{e}");
    assert!(started.elapsed().as_secs_f64() < 5.0, "{:?}", started.elapsed());
    let small = wide_grid(3);
    let never = AtomicBool::new(false);
    let (until, plain) = (
        rowdyn_rigging::run_sweep_table_until(&rig, &small, 1, &|_| {}, &never).unwrap(),
        run_sweep_table(&rig, &small, 1, &|_| {}).unwrap(),
    );
    let bits = |t: &SweepTable| t.mean_speed_mps.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&until), bits(&plain));
    assert_eq!(until.feasible, plain.feasible);
}
