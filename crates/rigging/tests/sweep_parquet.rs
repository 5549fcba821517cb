#![cfg(feature = "parquet")]
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs)]
//! The Parquet sweep table against the in-memory one (and so the CSV,
//! tests/sweep_table.rs): the same columns by name, every number bit for
//! bit, nulls where the CSV is empty, streamed in row groups, with its
//! metadata.
mod common;

use common::{lw2x, lw2x_correction, wide_grid};
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;
use rowdyn_rigging::{
    run_sweep_parquet, run_sweep_table, CsvColumns, Grid, RiggingModel, SweepProgress, SweepTable, KEY_MODE, KEY_ROWER_MOTION, KEY_SUMMARY,
    KEY_VERSION,
};

fn write(rig: &RiggingModel, grid: &Grid, columns: &CsvColumns, name: &str) -> (std::path::PathBuf, u64) {
    let path = std::env::temp_dir().join(format!("rowdyn-test-{}-{name}.parquet", std::process::id()));
    let mut file = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
    let done = std::sync::atomic::AtomicU64::new(0);
    let rows = |n: u64| done.store(n, std::sync::atomic::Ordering::Relaxed);
    let progress = SweepProgress { tables: &|_, _| {}, rows: &rows };
    let extra = [("rowdyn.assumed".to_owned(), "[]".to_owned())];
    run_sweep_parquet(rig, grid, columns, 2, &mut file, &progress, &extra).unwrap();
    drop(file);
    (path, done.into_inner())
}

/// The table's cell of column `name` at row `k`, as the Parquet reader gives it.
fn expected(table: &SweepTable, name: &str, k: usize) -> Field {
    let number = |v: f64| if v.is_nan() { Field::Null } else { Field::Double(v) };
    let a = &table.audit;
    let position = table.columns.iter().position(|c| c == name);
    let axes = table.axis_values.len();
    let rowers = table.work_j.len();
    match (name, position) {
        ("feasible", _) => Field::Bool(table.feasible[k]),
        ("mean_speed_mps", _) => number(table.mean_speed_mps[k]),
        ("reason", _) => table.reason(k).map_or(Field::Null, |r| Field::Str(r.to_owned())),
        ("w_handle_j", _) => number(a.w_handle_j[k]),
        ("w_slip_j", _) => number(a.w_slip_j[k]),
        ("w_prop_j", _) => number(a.w_prop_j[k]),
        ("w_drag_j", _) => number(a.w_drag_j[k]),
        ("w_crew_j", _) => number(a.w_crew_j[k]),
        ("closure_j", _) => number(a.closure_j[k]),
        ("implied_slip_j", _) => number(a.implied_slip_j[k]),
        ("creates_energy", _) => {
            if table.feasible[k] {
                Field::Bool(a.creates_energy[k])
            } else {
                Field::Null
            }
        }
        ("blade_law_ratio", _) => number(a.blade_law_ratio[k]),
        ("rower_motion", _) => Field::Str(table.rower_motion.to_owned()),
        // These sessions give their mean speed: no band, the cells null.
        ("mean_speed_change_low_mps" | "mean_speed_change_high_mps", _) => Field::Null,
        (_, Some(p)) if p < axes => Field::Double(table.axis_values[p][k]),
        (_, Some(p)) if p >= axes + 2 && p < axes + 2 + rowers => number(table.work_j[p - axes - 2][k]),
        _ => panic!("unexpected column {name}"),
    }
}

#[test]
fn the_parquet_file_holds_the_tables_rows_in_row_groups() {
    let crew = lw2x();
    let rig = RiggingModel::thesis(&crew, &lw2x_correction()).unwrap();
    // 17⁴ = 83 521 rows: more than one chunk, so two row groups.
    let grid = wide_grid(17);
    let all = CsvColumns::all(&grid, &rig.seats());
    let (path, done) = write(&rig, &grid, &all, "all");
    assert_eq!(done, grid.configurations(), "progress reaches the last row");
    let table = run_sweep_table(&rig, &grid, 2, &|_| {}).unwrap();
    let reader = SerializedFileReader::new(std::fs::File::open(&path).unwrap()).unwrap();
    let meta = reader.metadata();
    assert_eq!(meta.file_metadata().num_rows() as usize, table.len());
    assert_eq!(meta.num_row_groups(), 2, "one row group per chunk of 65 536 rows");
    let names: Vec<String> = meta.file_metadata().schema_descr().columns().iter().map(|c| c.name().to_owned()).collect();
    assert_eq!(names, all.names(), "the CSV's columns, by name and in order");
    let kv: std::collections::HashMap<String, Option<String>> =
        meta.file_metadata().key_value_metadata().unwrap().iter().map(|kv| (kv.key.clone(), kv.value.clone())).collect();
    assert_eq!(kv[KEY_VERSION].as_deref(), Some(env!("CARGO_PKG_VERSION")));
    assert_eq!(kv[KEY_MODE].as_deref(), Some("ForceConstrained"));
    assert_eq!(kv[KEY_ROWER_MOTION].as_deref(), Some("forces"));
    assert_eq!(kv["rowdyn.assumed"].as_deref(), Some("[]"));
    let summary: serde_json::Value = serde_json::from_str(kv[KEY_SUMMARY].as_deref().unwrap()).unwrap();
    assert_eq!(summary["configurations"], table.len() as u64);
    assert_eq!(summary["feasible"], table.summary.feasible);
    assert_eq!(summary["best"]["index"], table.summary.best.as_ref().unwrap().index);
    let (mut infeasible, mut rows) = (0, 0);
    for (k, row) in reader.get_row_iter(None).unwrap().enumerate() {
        let row = row.unwrap();
        for (name, field) in row.get_column_iter() {
            let want = expected(&table, name, k);
            // Bit for bit: full precision, not the CSV's rounding.
            let same = match (field, &want) {
                (Field::Double(a), Field::Double(b)) => a.to_bits() == b.to_bits(),
                (a, b) => a == b,
            };
            assert!(same, "row {k} column {name}: {field:?} vs {want:?}");
        }
        infeasible += usize::from(!table.feasible[k]);
        rows += 1;
    }
    assert_eq!(rows, table.len());
    assert!(infeasible > 0 && infeasible < rows, "the grid has both kinds of rows: {infeasible} of {rows}");
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn the_parquet_file_has_the_chosen_columns_only() {
    let crew = lw2x();
    let rig = RiggingModel::thesis(&crew, &lw2x_correction()).unwrap();
    let grid = wide_grid(3);
    let chosen = CsvColumns::parse("axes,mean_speed_mps,w_handle_j", &grid, &rig.seats()).unwrap();
    let (path, _) = write(&rig, &grid, &chosen, "chosen");
    let reader = SerializedFileReader::new(std::fs::File::open(&path).unwrap()).unwrap();
    let names: Vec<String> = reader.metadata().file_metadata().schema_descr().columns().iter().map(|c| c.name().to_owned()).collect();
    assert_eq!(names, ["r1_inboard", "r1_foot_stretcher", "r2_inboard", "r2_foot_stretcher", "mean_speed_mps", "w_handle_j"]);
    assert_eq!(reader.metadata().file_metadata().num_rows(), 81);
    std::fs::remove_file(&path).unwrap();
}
