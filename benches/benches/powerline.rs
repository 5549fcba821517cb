//! A 90-minute outing of an eight at 50 Hz (270 000 rows) exported as a
//! PowerLine trace: load and split into steady-pace segments; and the same
//! outing as a whole PowerLine CSV export (six pieces, PowerLine's stroke
//! table): load every section and the Periodic data.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rowdyn_benches::{scratch, twin_spec};
use rowdyn_dynamics::{CrewStroke, ProcessSettings};
use rowdyn_session::{ExportOptions, ExportSession, Session};
use rowdyn_signal::SteadySettings;
use rowdyn_twin::{ExportStyle, Piece, Twin};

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

fn bench_export(c: &mut Criterion) {
    let mut spec = twin_spec("m8+_36.ron");
    spec.pieces = [20.0, 24.0, 28.0, 32.0, 36.0, 22.0].iter().map(|&rate_spm| Piece { rate_spm, duration_s: 900.0 }).collect();
    let dir = scratch("powerline-export");
    let manifest = Twin::new(spec).expect("twin").write_powerline_export(&dir, ExportStyle::default()).expect("write export");
    let bytes = std::fs::metadata(dir.join("m8__36_export.csv")).map(|m| m.len()).unwrap_or(0);
    eprintln!("90-minute eight export: {:.1} MB", bytes as f64 / 1e6);
    let mut group = c.benchmark_group("powerline_export_eight_90min");
    group.sample_size(10);
    group.throughput(Throughput::Bytes(bytes));
    // The target: it loads in under 1 s (sections, crew, pieces, 0x800A, the Periodic channels).
    group.bench_function("load_whole_recording", |b| {
        b.iter(|| {
            let export =
                ExportSession::load(&manifest, &ExportOptions { whole_recording: true, ..ExportOptions::default() }).expect("load");
            assert_eq!(export.export.pieces.len(), 6);
            assert_eq!(export.session.recording.len(), 270_000);
            export
        })
    });
    group.bench_function("load_one_piece", |b| {
        b.iter(|| ExportSession::load(&manifest, &ExportOptions { piece: Some(3), ..ExportOptions::default() }).expect("load"))
    });
    group.finish();
}

criterion_group!(benches, bench_powerline, bench_export);
criterion_main!(benches);
