//! A 90-minute outing of an eight at 50 Hz (270 000 rows) exported as a
//! PowerLine trace: load and split into steady-pace segments.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rowdyn_benches::{scratch, twin_spec};
use rowdyn_dynamics::{CrewStroke, ProcessSettings, Session};
use rowdyn_signal::SteadySettings;
use rowdyn_twin::{Piece, Twin};

fn bench_powerline(c: &mut Criterion) {
    let mut spec = twin_spec("m8+_36.ron");
    // Six 15-minute pieces from 20 to 36 str/min.
    spec.pieces = [20.0, 24.0, 28.0, 32.0, 36.0, 22.0].iter().map(|&rate_spm| Piece { rate_spm, duration_s: 900.0 }).collect();
    let dir = scratch("powerline");
    let manifest = Twin::new(spec).expect("twin").write_powerline_session(&dir).expect("write export");
    let mut group = c.benchmark_group("powerline_eight_90min");
    group.sample_size(10);
    group.throughput(Throughput::Elements(270_000));
    group.bench_function("load_and_segment", |b| {
        b.iter(|| {
            let session = Session::load(&manifest).expect("load");
            let split = CrewStroke::segments(&session.crew, &session.recording, &ProcessSettings::default(), &SteadySettings::default())
                .expect("segments");
            assert!(split.segments.len() >= 6);
            split
        })
    });
    group.finish();
}

criterion_group!(benches, bench_powerline);
criterion_main!(benches);
