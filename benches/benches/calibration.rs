//! Calibration: one double-scull calibration (build the affine map + solve),
//! and a 1000-resample bootstrap on all cores.

use criterion::{criterion_group, criterion_main, Criterion};
use rowdyn_benches::session_model;
use rowdyn_calibration::{bootstrap, calibrate, BootstrapSettings, CalibrationSettings, Objective};

fn bench_calibration(c: &mut Criterion) {
    let (_, model) = session_model("lw2x_32/lw2x_32.ron");
    let thesis = CalibrationSettings { objective: Objective::Thesis, ..CalibrationSettings::default().with_objective(Objective::Thesis) };
    let balanced = CalibrationSettings::default();
    c.bench_function("calibrate_double_thesis_socp", |b| b.iter(|| calibrate(&model, &thesis).expect("solve")));
    c.bench_function("calibrate_double_balanced_qp", |b| b.iter(|| calibrate(&model, &balanced).expect("solve")));
    let mut group = c.benchmark_group("bootstrap");
    group.sample_size(10);
    group.bench_function("double_1000_resamples", |b| {
        b.iter(|| {
            bootstrap(&[("lw2x", &model)], &balanced, &BootstrapSettings { resamples: 1000, ..BootstrapSettings::default() })
                .expect("bootstrap")
        })
    });
    group.finish();
}

criterion_group!(benches, bench_calibration);
criterion_main!(benches);
