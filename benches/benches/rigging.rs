//! Rigging: one configuration of a double from scratch, and a 2-rower
//! 41×41×41×41 grid (2.8 M configurations) streamed to a CSV file and
//! filled into column buffers, on 1 and 2 threads.

use std::io::BufWriter;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rowdyn_benches::{scratch, session_model};
use rowdyn_calibration::{calibrate, CalibrationSettings};
use rowdyn_dynamics::Seat;
use rowdyn_rigging::{run_sweep, run_sweep_table, Axis, CrewChange, Grid, Param, RiggingChange, RiggingModel};

fn bench_rigging(c: &mut Criterion) {
    let (_, model) = session_model("lw2x_32/lw2x_32.ron");
    let correction = calibrate(&model, &CalibrationSettings::default()).expect("calibration").correction();
    let mut change = RiggingChange::default();
    change.set(Param::Inboard, 0.02);
    change.set(Param::FootStretcher, 0.03);
    let seats = [Seat::new(1).expect("seat 1"), Seat::new(2).expect("seat 2")];
    let both = CrewChange::every(&seats, change);
    c.bench_function("rigging_one_configuration_from_scratch", |b| {
        b.iter(|| {
            let rigging = RiggingModel::thesis(&model, &correction).expect("rigging");
            rigging.evaluate(&both).expect("feasible")
        })
    });
    let rigging = RiggingModel::thesis(&model, &correction).expect("rigging");
    let axis = |rower: usize, param: Param, span: f64| {
        Axis::new(seats[rower - 1], param, (0..41).map(|k| -span + 2.0 * span * k as f64 / 40.0).collect())
    };
    let grid = Grid::new(
        vec![
            axis(1, Param::Inboard, 0.04),
            axis(1, Param::FootStretcher, 0.05),
            axis(2, Param::Inboard, 0.04),
            axis(2, Param::FootStretcher, 0.05),
        ],
        &seats,
        u64::MAX,
    )
    .expect("grid");
    let dir = scratch("rigging");
    let mut group = c.benchmark_group("sweep_41x41x41x41");
    group.sample_size(10);
    group.throughput(Throughput::Elements(grid.configurations()));
    for threads in [1, 2] {
        group.bench_function(format!("csv_file_{threads}_threads"), |b| {
            b.iter(|| {
                let file = std::fs::File::create(dir.join("sweep.csv")).expect("csv file");
                let mut writer = BufWriter::with_capacity(1 << 20, file);
                run_sweep(&rigging, &grid, threads, &mut writer).expect("sweep")
            })
        });
        // The same rows into column buffers (what the Python package hands to numpy).
        group.bench_function(format!("table_{threads}_threads"), |b| {
            b.iter(|| run_sweep_table(&rigging, &grid, threads, &|_| {}).expect("sweep"))
        });
    }
    group.finish();
}

criterion_group!(benches, bench_rigging);
criterion_main!(benches);
