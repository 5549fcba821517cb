//! The full HTML report of the double-scull fixture (figures, calibration
//! with a 200-resample bootstrap, and the rigging section of its sweep).

use criterion::{criterion_group, criterion_main, Criterion};
use rowdyn_benches::{fixtures, scratch};

fn bench_report(c: &mut Criterion) {
    let session = fixtures().join("sessions/lw2x_32/lw2x_32.ron");
    let sweep = fixtures().join("sweeps/lw2x_inboard.ron");
    let dir = scratch("report");
    let mut group = c.benchmark_group("report");
    group.sample_size(10);
    group.bench_function("double_full_report", |b| {
        b.iter(|| rowdyn_cli::report::build(&session, &dir, Some(&sweep), 200, &Default::default()).expect("report"))
    });
    group.finish();
}

criterion_group!(benches, bench_report);
criterion_main!(benches);
