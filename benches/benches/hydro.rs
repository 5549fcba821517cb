//! Mode Hydrodynamic (docs/model.md §8): one configuration of a double and of
//! a gate-only eight solved to its periodic steady state, and a 9⁴ grid of
//! the double on 2 threads.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rowdyn_benches::{eight_hydro_sweep, session_model};
use rowdyn_calibration::{calibrate, CalibrationSettings};
use rowdyn_dynamics::Seat;
use rowdyn_rigging::{run_sweep, Axis, Grid, Mode, Param, RiggingChange, RiggingModel, RiggingOptions};

fn bench_hydro(c: &mut Criterion) {
    let (_, model) = session_model("lw2x_32_blade/lw2x_32_blade.ron");
    let correction = calibrate(&model, &CalibrationSettings::default()).expect("calibration").correction();
    let rigging = RiggingModel::with_options(&model, &correction, RiggingOptions { mode: Mode::Hydrodynamic, ..RiggingOptions::default() })
        .expect("hydrodynamic model");
    let hydro = rigging.hydro().expect("hydro");
    let change = RiggingChange { inboard_m: 0.02, foot_stretcher_m: 0.03, ..RiggingChange::NONE };
    let s = hydro.summary(&[change, change], None).expect("feasible");
    eprintln!("one configuration: {} strokes simulated, {:.4} m/s", s.iterations, s.mean_speed_mps);
    c.bench_function("hydro_one_configuration_double", |b| b.iter(|| hydro.summary(&[change, change], None).expect("feasible")));
    c.bench_function("hydro_model_build_double", |b| {
        b.iter(|| {
            RiggingModel::with_options(&model, &correction, RiggingOptions { mode: Mode::Hydrodynamic, ..RiggingOptions::default() })
                .expect("hydrodynamic model")
        })
    });
    // The shipped gate-only eight at 28 str/min, every inboard +1 cm, as
    // `rowdyn sweep` prepares it (the `gates` bench's 3⁸ grid is of its
    // 90-minute twin).
    let eight = eight_hydro_sweep();
    let eight_hydro = eight.rigging.hydro().expect("hydro");
    let plus_1_cm = [RiggingChange { inboard_m: 0.01, ..RiggingChange::NONE }; 8];
    let s = eight_hydro.summary(&plus_1_cm, None).expect("feasible");
    eprintln!("one configuration of the eight: {} strokes simulated, {:.4} m/s", s.iterations, s.mean_speed_mps);
    c.bench_function("hydro_one_configuration_eight", |b| b.iter(|| eight_hydro.summary(&plus_1_cm, None).expect("feasible")));
    let seat = |n| Seat::new(n).expect("a seat");
    let axis = |rower: usize, param: Param, span: f64| {
        Axis::new(seat(rower), param, (0..9).map(|k| -span + 2.0 * span * k as f64 / 8.0).collect())
    };
    let grid = Grid::new(
        vec![
            axis(1, Param::Inboard, 0.04),
            axis(1, Param::FootStretcher, 0.05),
            axis(2, Param::Inboard, 0.04),
            axis(2, Param::FootStretcher, 0.05),
        ],
        &[seat(1), seat(2)],
        u64::MAX,
    )
    .expect("grid");
    let mut group = c.benchmark_group("hydro_sweep_9x9x9x9");
    group.sample_size(10);
    group.throughput(Throughput::Elements(grid.configurations()));
    group.bench_function("double_2_threads", |b| b.iter(|| run_sweep(&rigging, &grid, 2, &mut std::io::sink()).expect("sweep")));
    group.finish();
}

criterion_group!(benches, bench_hydro);
criterion_main!(benches);
