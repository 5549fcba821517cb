//! Benchmarks of the pipeline: signal chain (load → filter → segment →
//! average), analysis, and the twin's forward simulation.
//!
//! Run with `cargo bench -p rowdyn-benches`. Sessions are synthesised into a
//! temporary folder first, so the numbers include real CSV parsing.

use std::path::{Path, PathBuf};

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rowdyn_benches::twin_spec;
use rowdyn_dynamics::{Analysis, AnalysisOptions, CrewModel, CrewStroke, FootCorrection, ProcessSettings, StrokeByStroke};
use rowdyn_session::Session;
use rowdyn_twin::Twin;

/// Writes the double-scull twin with `duration_s` into a temp folder; returns the manifest.
fn write_double(duration_s: f64, tag: &str) -> (PathBuf, usize) {
    let (manifest, rows, _) = write_twin("lw2x_32.ron", duration_s, tag);
    (manifest, rows)
}

/// Writes the fixture twin `spec` with `duration_s` into a temp folder;
/// returns the manifest, the data rows and the CSV's columns (its header's).
fn write_twin(spec: &str, duration_s: f64, tag: &str) -> (PathBuf, usize, usize) {
    let mut spec = twin_spec(spec);
    spec.duration_s = duration_s;
    spec.name = format!("bench_{tag}");
    let dir = std::env::temp_dir().join(format!("rowdyn-bench-{tag}-{}", std::process::id()));
    let twin = Twin::new(spec).expect("twin");
    let manifest = twin.write_session(&dir).expect("write session");
    let session = Session::load(&manifest).expect("session");
    let csv = std::fs::read_to_string(&session.data_path).expect("the twin's CSV");
    let columns = csv.lines().next().map_or(0, |header| header.split(',').count());
    let rows = csv.lines().skip(1).filter(|l| !l.trim().is_empty()).count();
    (manifest, rows, columns)
}

fn signal_chain(manifest: &Path) -> CrewStroke {
    let session = Session::load(manifest).expect("session");
    CrewStroke::from_recording(&session.crew, &session.recording, &ProcessSettings::default()).expect("strokes")
}

/// Parse → screen → filter → strokes → average; throughput in cells, the
/// CSV's rows × columns: a 40 s double and a 90-minute eight.
fn bench_signal_chain(c: &mut Criterion) {
    let mut group = c.benchmark_group("signal_chain");
    for (spec, duration, tag) in [("lw2x_32.ron", 40.0, "40s"), ("m8+_36.ron", 5400.0, "90min_eight")] {
        let (manifest, rows, columns) = write_twin(spec, duration, tag);
        group.throughput(Throughput::Elements((rows * columns) as u64));
        if duration > 1000.0 {
            group.sample_size(10);
        }
        group.bench_function(format!("load_filter_segment_average_{tag}"), |b| b.iter(|| signal_chain(&manifest)));
    }
    group.finish();
}

fn bench_analyze(c: &mut Criterion) {
    let (manifest, _) = write_double(40.0, "analyze");
    let session = Session::load(&manifest).expect("session");
    c.bench_function("analyze_double_without_io", |b| {
        b.iter(|| {
            let stroke = CrewStroke::from_recording(&session.crew, &session.recording, &ProcessSettings::default()).expect("strokes");
            let model = CrewModel::new(&session.crew, &session.constants, stroke).expect("model");
            Analysis::run(&model, &AnalysisOptions::default())
        })
    });
}

/// What `rowdyn analyze --json` computes in process on the shipped double
/// (the Python package's `Session.analyze()` is compared with this): the
/// model, every method with the fitted kinematic rower model, the blade
/// fit, and the JSON text; the session already loaded.
fn bench_analyze_command(c: &mut Criterion) {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/sessions/lw2x_32/lw2x_32.ron");
    let session = rowdyn::Session::open(&manifest, &Default::default()).expect("session");
    c.bench_function("analyze_command_shipped_double_without_io", |b| {
        b.iter(|| {
            let model = rowdyn::model(session.loaded()).expect("model");
            let analysis = rowdyn::analyse(&model, &AnalysisOptions::default());
            let blade = rowdyn::blade_section(&model);
            serde_json::to_string(&(&analysis, &blade)).expect("json").len()
        })
    });
}

/// Every kept stroke of a 90-minute eight at 22 str/min (≈ 2000
/// strokes) evaluated on its own, the session already loaded and cut.
fn bench_stroke_by_stroke(c: &mut Criterion) {
    let mut spec = twin_spec("m8+_36.ron");
    spec.duration_s = 5400.0;
    spec.rate_spm = 22.0;
    spec.name = "bench_strokes_8".to_owned();
    let dir = std::env::temp_dir().join(format!("rowdyn-bench-strokes-{}", std::process::id()));
    let manifest = Twin::new(spec).expect("twin").write_session(&dir).expect("write session");
    let session = Session::load(&manifest).expect("session");
    let stroke = CrewStroke::from_recording(&session.crew, &session.recording, &ProcessSettings::default()).expect("strokes");
    let model = CrewModel::new(&session.crew, &session.constants, stroke).expect("model");
    let correction = FootCorrection::identity(&model.crew);
    let strokes = model.stroke.strokes.kept.len();
    eprintln!("stroke_by_stroke: {strokes} kept strokes, {} samples", session.recording.len());
    let mut group = c.benchmark_group("stroke_by_stroke");
    group.sample_size(10);
    group.throughput(Throughput::Elements(strokes as u64));
    group.bench_function("eight_90min_22spm", |b| b.iter(|| StrokeByStroke::run(&model, &correction).expect("per stroke")));
    group.finish();
}

fn bench_steady_state(c: &mut Criterion) {
    let twin = Twin::new(twin_spec("lw2x_32.ron")).expect("twin");
    c.bench_function("twin_steady_state_1000_steps", |b| b.iter(|| twin.steady_state(1000).expect("steady")));
}

criterion_group!(benches, bench_signal_chain, bench_analyze, bench_analyze_command, bench_stroke_by_stroke, bench_steady_state);
criterion_main!(benches);
