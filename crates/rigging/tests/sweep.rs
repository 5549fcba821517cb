#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs)]
mod common;

use std::path::PathBuf;

use common::{by_seat, fixture, inboard_grid, lw2x, lw2x_correction, seat};
use rowdyn_rigging::{
    run_sweep, run_sweep_columns, Axis, CsvColumns, Grid, GridError, Param, RiggingChange, RiggingError, RiggingModel, SweepFile,
    SweepProgress,
};

fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_owned).collect();
    let rows = lines.map(|l| l.split(',').map(str::to_owned).collect()).collect();
    (header, rows)
}

#[test]
fn three_by_three_inboard_grid_rises_and_is_additive() {
    let crew = lw2x();
    let rig = RiggingModel::thesis(&crew, &lw2x_correction()).unwrap();
    let mut out = Vec::new();
    let summary = run_sweep(&rig, &inboard_grid(), 2, &mut out).unwrap();
    assert_eq!(summary.configurations, 9);
    assert_eq!(summary.feasible, 9);
    let text = String::from_utf8(out).unwrap();
    let (header, rows) = parse_csv(&text);
    // docs/cli.md's columns in their order, then the default's part of the
    // energy audit (docs/model.md §8) and the band.
    assert_eq!(header[..7], ["r1_inboard", "r2_inboard", "feasible", "mean_speed_mps", "work_r1_j", "work_r2_j", "reason"]);
    assert_eq!(header[7..9], ["closure_j", "creates_energy"]);
    assert_eq!(header[9..], rowdyn_rigging::BAND_COLUMNS);
    assert_eq!(rows.len(), 9);
    let v: Vec<f64> = rows.iter().map(|r| r[3].parse().unwrap()).collect();
    // Row-major: r1 slow, r2 fast. Rises along every row and column.
    for a in 0..3 {
        for b in 0..2 {
            assert!(v[3 * a + b + 1] > v[3 * a + b], "row {a}: {v:?}");
            assert!(v[3 * (b + 1) + a] > v[3 * b + a], "column {a}: {v:?}");
        }
    }
    // Additivity. In the force-constrained model the boat acceleration is
    // linear in the sum of the rowers' blade x-forces, and each rower's blade
    // force depends on her own rigging only; the mean speed is a linear
    // functional of the acceleration. So the corner is EXACTLY the sum of the
    // two single changes minus the baseline (up to rounding) — well inside
    // the 1e-3 m/s asked for. Checked here against the direct integration.
    let change = |d: f64| RiggingChange { inboard_m: d, ..RiggingChange::NONE };
    let base = rig.evaluate(&by_seat(&[])).unwrap().mean_speed_mps;
    let one = rig.evaluate(&by_seat(&[change(0.04), change(0.0)])).unwrap().mean_speed_mps;
    let two = rig.evaluate(&by_seat(&[change(0.0), change(0.04)])).unwrap().mean_speed_mps;
    let corner = rig.evaluate(&by_seat(&[change(0.04), change(0.04)])).unwrap().mean_speed_mps;
    assert!((corner - (one + two - base)).abs() < 1e-9, "{corner} vs {}", one + two - base);
    // The sweep's sum-of-scalars agrees with direct integration, to the
    // table's 6 decimals (rowdyn_rigging::precision).
    assert!((v[8] - corner).abs() <= 5e-7, "{} vs {corner}", v[8]);
    assert!((v[4] - rig.baseline_mean_speed_mps()).abs() <= 5e-7);
    let best = summary.best.unwrap();
    assert_eq!(best.index, 8);
    assert_eq!(best.values, vec![0.04, 0.04]);
}

#[test]
fn infeasible_rows_keep_their_place_with_a_reason() {
    let crew = lw2x();
    let rig = RiggingModel::thesis(&crew, &lw2x_correction()).unwrap();
    let grid = Grid::new(vec![Axis::new(seat(2), Param::FootStretcher, vec![-0.3, 0.0, 0.02])], &[seat(1), seat(2)], 100).unwrap();
    let mut out = Vec::new();
    let summary = run_sweep(&rig, &grid, 1, &mut out).unwrap();
    assert_eq!(summary.feasible, 2);
    let (header, rows) = parse_csv(&String::from_utf8(out).unwrap());
    assert_eq!(header[0], "r2_foot_stretcher");
    assert_eq!(rows[0][1], "false");
    assert!(rows[0][2].is_empty() && rows[0][3].is_empty() && rows[0][4].is_empty());
    assert!(rows[0][5].contains("rower 2") && rows[0][5].contains("out of reach"), "{:?}", rows[0]);
    assert_eq!(rows[1][1], "true");
    assert!(rows[1][5].is_empty());
    let (a, b): (f64, f64) = (rows[1][2].parse().unwrap(), rows[2][2].parse().unwrap());
    assert!(b > a);
}

fn write_sweep(name: &str, body: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rowdyn-rigging-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let session = fixture("lw2x_32").join("lw2x_32.ron");
    let path = dir.join(name);
    std::fs::write(&path, body.replace("SESSION", &session.display().to_string())).unwrap();
    path
}

fn grid_error(name: &str, grid: &str) -> String {
    let path = write_sweep(name, &format!("Sweep(session: \"SESSION\", calibrate: true, grid: [{grid}], mode: ForceConstrained)"));
    match SweepFile::load(&path).and_then(|f| f.grid(&[seat(1), seat(2)])) {
        Ok(g) => panic!("accepted {g:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn sweep_file_loads_and_runs() {
    let path = write_sweep(
        "ok.ron",
        "Sweep(\n session: \"SESSION\",\n calibrate: true,\n grid: [\n  Axis(rower: 1, param: Inboard, from: -0.04, to: 0.04, steps: 9),\n  Axis(rower: 1, param: FootStretcher, from: -0.05, to: 0.05, steps: 11),\n  Axis(rower: 2, param: Inboard, values: [-0.04, 0.0, 0.04]),\n ],\n mode: ForceConstrained,\n)\n",
    );
    let file = SweepFile::load(&path).unwrap();
    let crew = file.load_crew_model().unwrap();
    let grid = file.grid(&[seat(1), seat(2)]).unwrap();
    assert_eq!(grid.configurations(), 9 * 11 * 3);
    assert!((grid.axes[0].values[8] - 0.04).abs() < 1e-15);
    let rig = RiggingModel::thesis(&crew, &lw2x_correction()).unwrap();
    let mut out = Vec::new();
    let s = run_sweep(&rig, &grid, 2, &mut out).unwrap();
    assert_eq!(s.configurations, 297);
    assert_eq!(String::from_utf8(out).unwrap().lines().count(), 298);
}

#[test]
fn bad_sweep_files_give_clear_errors() {
    let e = grid_error("rower.ron", "Axis(rower: 3, param: Inboard, values: [0.0])");
    assert!(e.contains("unknown rower 3"), "{e}");
    let e = grid_error("steps.ron", "Axis(rower: 1, param: Inboard, from: 0.0, to: 0.1, steps: 0)");
    assert!(e.contains("steps = 0"), "{e}");
    let e = grid_error("order.ron", "Axis(rower: 1, param: Inboard, from: 0.1, to: 0.0, steps: 3)");
    assert!(e.contains("larger than to"), "{e}");
    let e = grid_error("twice.ron", "Axis(rower: 1, param: Inboard, values: [0.0]), Axis(rower: 1, param: Inboard, values: [0.1])");
    assert!(e.contains("twice"), "{e}");
    let e = grid_error(
        "cap.ron",
        "Axis(rower: 1, param: Inboard, from: 0.0, to: 0.1, steps: 10000), Axis(rower: 2, param: Inboard, from: 0.0, to: 0.1, steps: 10000)",
    );
    assert!(e.contains("100000000 configurations") && e.contains("cap"), "{e}");
    // Steps are checked before any value is made: no allocation, no overflow, no panic.
    let e = grid_error("huge.ron", "Axis(rower: 1, param: Inboard, from: 0.0, to: 0.1, steps: 1000000000)");
    assert!(e.contains("steps = 1000000000") && e.contains("cap of 50000000"), "{e}");
    let e = grid_error("max.ron", &format!("Axis(rower: 1, param: Inboard, from: 0.0, to: 0.1, steps: {})", u64::MAX));
    assert!(e.contains(&format!("steps = {}", u64::MAX)), "{e}");
    // Made up: four axes each within the cap whose product overflows u64 (saturated, refused before allocation).
    let e = grid_error(
        "product.ron",
        &[
            "Axis(rower: 1, param: Inboard, from: 0.0, to: 0.1, steps: 40000000)",
            "Axis(rower: 2, param: Inboard, from: 0.0, to: 0.1, steps: 40000000)",
            "Axis(rower: 1, param: FootStretcher, from: 0.0, to: 0.1, steps: 40000000)",
            "Axis(rower: 2, param: FootStretcher, from: 0.0, to: 0.1, steps: 40000000)",
        ]
        .join(", "),
    );
    assert!(e.contains(&format!("{} configurations", u64::MAX)), "{e}");
    // Unknown parameter: a RON error with line and column.
    let path = write_sweep(
        "param.ron",
        "Sweep(session: \"SESSION\", calibrate: true,\n grid: [Axis(rower: 1, param: Gearing, values: [0.0])], mode: ForceConstrained)",
    );
    let err = SweepFile::load(&path).unwrap_err();
    let e = err.to_string();
    assert!(matches!(err, RiggingError::Session(_)), "{err:?}");
    assert!(e.contains("Gearing") && e.contains(":2:"), "{e}");
    // Every mode of docs/formats.md is accepted now (docs/model.md §7, beyond the thesis).
    for mode in ["ForceConstrained", "PeriodicDrag", "PowerConstrained"] {
        let path = write_sweep(
            &format!("mode_{mode}.ron"),
            &format!("Sweep(session: \"SESSION\", grid: [Axis(rower: 1, param: Inboard, values: [0.0])], mode: {mode})"),
        );
        let file = SweepFile::load(&path).unwrap();
        assert_eq!(file.spec.mode.name(), mode);
    }
}

#[test]
fn for_sweep_takes_mode_and_options_from_the_file() {
    use rowdyn_rigging::{Mode, RiggingOptions};
    for (mode, name) in
        [(Mode::ForceConstrained, "ForceConstrained"), (Mode::PowerConstrained, "PowerConstrained"), (Mode::PeriodicDrag, "PeriodicDrag")]
    {
        let path = write_sweep(
            &format!("for_sweep_{name}.ron"),
            &format!("Sweep(session: \"SESSION\", grid: [Axis(rower: 1, param: Inboard, values: [-0.04, 0.0, 0.04]), Axis(rower: 2, param: Inboard, values: [-0.04, 0.0, 0.04])], mode: {name}, thesis_5_3: true)"),
        );
        let file = SweepFile::load(&path).unwrap();
        let crew = file.load_crew_model().unwrap();
        let rig = RiggingModel::for_sweep(&crew, &lw2x_correction(), &file).unwrap();
        assert_eq!(rig.mode(), mode);
        assert!(rig.options().thesis_5_3);
        // run_sweep honours the mode: the same rows as a model built by hand.
        let by_hand =
            RiggingModel::with_options(&crew, &lw2x_correction(), RiggingOptions { mode, thesis_5_3: true, ..Default::default() }).unwrap();
        let grid = file.grid(&rig.seats()).unwrap();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        run_sweep(&rig, &grid, 2, &mut a).unwrap();
        run_sweep(&by_hand, &grid, 2, &mut b).unwrap();
        assert_eq!(a, b);
        let c = RiggingChange { inboard_m: 0.04, ..RiggingChange::NONE };
        let v: f64 = parse_csv(&String::from_utf8(a).unwrap()).1[8][3].parse().unwrap();
        assert!((v - by_hand.evaluate(&by_seat(&[c, c])).unwrap().mean_speed_mps).abs() <= 5e-7, "{mode:?}");
    }
}

/// A double's four-axis grid (the README's lw2x_grid shape).
fn four_axis_grid(steps: usize) -> Grid {
    let axis = |s: usize, param: Param, lo: f64, hi: f64| {
        Axis::new(seat(s), param, (0..steps).map(|k| lo + (hi - lo) * k as f64 / (steps - 1) as f64).collect())
    };
    Grid {
        axes: vec![
            axis(1, Param::Inboard, -0.04, 0.04),
            axis(1, Param::FootStretcher, -0.05, 0.05),
            axis(2, Param::Inboard, -0.04, 0.04),
            axis(2, Param::FootStretcher, -0.05, 0.05),
        ],
    }
}

fn csv_of(rig: &RiggingModel, grid: &Grid, columns: &CsvColumns) -> String {
    let mut out = Vec::new();
    let progress = SweepProgress { tables: &|_, _| {}, rows: &|_| {} };
    run_sweep_columns(rig, grid, columns, 2, &mut out, &progress).unwrap();
    String::from_utf8(out).unwrap()
}

/// docs/cli.md `sweep --out`: the default row of a double's four axes is at
/// most 100 bytes, and each of its cells is the cell of the same name in
/// `--columns all`.
#[test]
fn the_default_columns_keep_a_row_short_and_equal_the_full_table() {
    let crew = lw2x();
    let rig = RiggingModel::thesis(&crew, &lw2x_correction()).unwrap();
    let grid = four_axis_grid(5);
    let seats = rig.seats();
    let default = CsvColumns::default_for(&grid, &seats);
    let mut out = Vec::new();
    run_sweep(&rig, &grid, 2, &mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    assert_eq!(text, csv_of(&rig, &grid, &default), "run_sweep writes the default columns");
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 625);
    // Feasible rows; an infeasible one carries its reason, a sentence.
    let longest = rows.iter().filter(|r| r.contains(",true,")).map(|r| r.len() + 1).max().unwrap();
    let mean = rows.iter().map(|r| r.len() + 1).sum::<usize>() as f64 / rows.len() as f64;
    assert!(longest <= 100 && mean <= 80.0, "longest feasible row {longest} B, mean {mean:.1} B");
    let (full_header, full_rows) = parse_csv(&csv_of(&rig, &grid, &CsvColumns::all(&grid, &seats)));
    let (header, rows) = parse_csv(&text);
    for (r, (row, full)) in rows.iter().zip(&full_rows).enumerate() {
        for (name, cell) in header.iter().zip(row) {
            let k = full_header.iter().position(|n| n == name).unwrap();
            assert_eq!(cell, &full[k], "row {r}, column {name}");
        }
    }
    // Numbers at the stated precision: 6 decimals of m/s, 2 of J.
    let feasible = rows.iter().find(|r| r[4] == "true").unwrap();
    assert_eq!(feasible[5].split('.').nth(1).map(str::len), Some(6), "{feasible:?}");
    assert_eq!(feasible[6].split('.').nth(1).map(str::len), Some(2), "{feasible:?}");
    assert_eq!(feasible[9].split('.').nth(1).map(str::len), Some(2), "{feasible:?}");
}

#[test]
fn columns_are_chosen_by_name_and_group_in_the_table_order() {
    let crew = lw2x();
    let rig = RiggingModel::thesis(&crew, &lw2x_correction()).unwrap();
    let grid = inboard_grid();
    let seats = rig.seats();
    let chosen = CsvColumns::parse("w_handle_j, mean_speed_mps,axes,mean_speed_mps", &grid, &seats).unwrap();
    assert_eq!(chosen.names(), ["r1_inboard", "r2_inboard", "mean_speed_mps", "w_handle_j"]);
    let text = csv_of(&rig, &grid, &chosen);
    let (header, rows) = parse_csv(&text);
    assert_eq!(header, chosen.names());
    assert!(rows.iter().all(|r| r.len() == 4 && r[3].parse::<f64>().unwrap() > 0.0), "{rows:?}");
    let work = CsvColumns::parse("work,band", &grid, &seats).unwrap();
    assert_eq!(work.names(), ["work_r1_j", "work_r2_j", "mean_speed_change_low_mps", "mean_speed_change_high_mps"]);
    let all = CsvColumns::parse("all", &grid, &seats).unwrap();
    assert_eq!(all, CsvColumns::all(&grid, &seats));
    assert_eq!(CsvColumns::parse("default,all", &grid, &seats).unwrap(), all);
    assert!(all.names().iter().any(|n| n == "rower_motion") && all.names().len() == 2 + 2 + 2 + 1 + 9 + 1 + 2);
    for bad in ["mean_speed", "", "axes,,work", "r3_inboard"] {
        match CsvColumns::parse(bad, &grid, &seats) {
            Err(GridError::UnknownColumn { name, allowed }) => {
                assert!(allowed.contains("default") && allowed.contains("w_handle_j"), "{allowed}");
                assert!(bad.split(',').any(|w| w.trim() == name), "{bad}: {name}");
            }
            other => panic!("{bad}: {other:?}"),
        }
    }
}
