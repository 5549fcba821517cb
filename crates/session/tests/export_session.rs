//! Sessions from whole PowerLine CSV exports.

use std::path::{Path, PathBuf};

use rowdyn_dynamics::{Analysis, AnalysisOptions, ProcessSettings, Provenance};
use rowdyn_session::file;
use rowdyn_session::{ExportOptions, ExportSession, Session, SessionError, Source};
use rowdyn_signal::{Channel, MarkerStyle, Recording, SectionKind, SectionStatus};
use rowdyn_twin::{ExportStyle, Twin, TwinSpec};
use serde_json::Value;

fn twin(name: &str) -> Twin {
    let path: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/twins").join(name);
    Twin::new(TwinSpec::load(&path).expect("twin")).expect("valid twin")
}

fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rowdyn-export-session-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch");
    dir
}

/// The twin's outing without its speed channel (the canonical session then
/// takes `v_avg` from its manifest, the truth) and, for the export, with an
/// uncalibrated impeller reading 0 (the export takes `v_avg` from its piece).
fn recordings(twin: &Twin) -> (Recording, Recording, f64) {
    let (mut recording, truth) = twin.record_outing().expect("record");
    let mut uncalibrated = recording.clone();
    let zero = vec![0.0; uncalibrated.len()];
    uncalibrated.insert(Channel::BOAT_SPEED, zero).expect("speed");
    recording.remove(&Channel::BOAT_SPEED);
    (recording, uncalibrated, truth.mean_speed_mps)
}

fn analysis_json(session: &Session) -> Value {
    let model = session.crew_model(&ProcessSettings::default()).expect("model");
    serde_json::to_value(Analysis::run(&model, &AnalysisOptions::default())).expect("json")
}

/// Whether two JSON values agree: same keys and shapes, numbers within
/// `rel` relative plus 1e-7 absolute (SI units: 0.1 µm, 0.1 µm/s² — return
/// errors and residuals are small differences of large terms), `skip` keys
/// left out.
fn assert_same_json(a: &Value, b: &Value, rel: f64, skip: &[&str], path: &str) {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let keys = |m: &serde_json::Map<String, Value>| m.keys().filter(|k| !skip.contains(&k.as_str())).cloned().collect::<Vec<_>>();
            assert_eq!(keys(x), keys(y), "{path}: keys");
            for k in keys(x) {
                assert_same_json(&x[&k], &y[&k], rel, skip, &format!("{path}.{k}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}: length");
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                assert_same_json(p, q, rel, skip, &format!("{path}[{i}]"));
            }
        }
        (Value::Number(p), Value::Number(q)) => {
            let (p, q) = (p.as_f64().expect("number"), q.as_f64().expect("number"));
            assert!((p - q).abs() <= 1e-7 + rel * p.abs().max(q.abs()), "{path}: {p} vs {q}");
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

/// A twin written as a sectioned export analyses to
/// the same JSON as the same twin written as canonical CSV + manifest, with
/// crew weights, sides and mean speed taken from the file.
#[test]
fn an_export_analyses_like_the_canonical_session() {
    for name in ["lw2x_32.ron", "m8+_36.ron", "m1x_30.ron"] {
        let twin = twin(name);
        let (plain, uncalibrated, mean_speed) = recordings(&twin);
        let dir = scratch(&format!("same-{}", name.trim_end_matches(".ron")));
        let canonical = Session::load(&twin.write_csv_recording(&dir.join("csv"), &plain, mean_speed).expect("csv")).expect("canonical");
        let manifest = twin.write_powerline_export_recording(&dir.join("export"), &uncalibrated, ExportStyle::default()).expect("export");
        let export = ExportSession::load(&manifest, &ExportOptions::default()).expect("export session");

        // Crew, rigging and constants alike; the weights, sides and mean speed came from the file.
        assert_eq!(export.session.crew, canonical.crew, "{name}");
        for r in &export.sources.rowers {
            assert_eq!((r.name.source, r.mass_kg.source), (Source::File, Source::File), "{name} seat {}", r.seat);
            assert_eq!(r.inboard_m.source, Source::File, "inboard from Parameter Info");
            assert_eq!(r.span_m.source, Source::Manifest);
            if let Some(side) = &r.side {
                assert_eq!(side.source, Source::File);
            }
        }
        assert_eq!(export.sources.class.source, Source::File);
        assert_eq!(export.sources.boat_mass_kg.source, Source::Manifest);
        assert_eq!(export.sources.v_avg_mps.source, Source::File);
        assert_eq!(export.session.constants.v_avg_source, Provenance::File);
        assert_eq!(canonical.constants.v_avg_source, Provenance::Manifest);
        assert!((export.session.constants.v_avg - canonical.constants.v_avg).abs() < 1e-5 * canonical.constants.v_avg);
        assert_eq!(export.sources.piece, Some(1));

        let (a, b) = (analysis_json(&export.session), analysis_json(&canonical));
        assert_eq!(a["v_avg_source"], "File");
        assert_eq!(b["v_avg_source"], "Manifest");
        // The twin writes the piece's distance to the µm: v_avg agrees to ~1e-9.
        // Only the export has a Speed channel (reading 0), and a note says it is ignored.
        // `message`: the crew return check's sentence names the speed's source too.
        assert_same_json(&a, &b, 1e-6, &["v_avg_source", "notes", "source", "message"], name);
        assert_eq!(b["notes"], serde_json::json!([]), "{name}");
        let notes = a["notes"].as_array().expect("notes");
        assert!(
            notes.len() == 1 && notes[0].as_str().is_some_and(|n| n.contains("`boat_speed`") && n.contains("export's piece")),
            "{notes:?}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// One piece of an outing against the canonical session windowed to it.
#[test]
fn a_piece_of_an_outing_analyses_like_the_canonical_window() {
    let twin = twin("lw2x_outing.ron");
    let (plain, uncalibrated, _) = recordings(&twin);
    let (pieces, _) = twin.powerline_stroke_table().expect("pieces");
    let dir = scratch("piece");
    let manifest = twin.write_powerline_export_recording(&dir.join("export"), &uncalibrated, ExportStyle::default()).expect("export");
    let export = ExportSession::load(&manifest, &ExportOptions { piece: Some(2), ..ExportOptions::default() }).expect("piece 2");
    assert_eq!(export.export.pieces.len(), 3);
    let p = pieces[1];
    let canonical_path = twin.write_csv_recording(&dir.join("csv"), &plain, p.mean_speed_mps).expect("csv");
    let text = std::fs::read_to_string(&canonical_path).expect("manifest");
    let windowed = text.replacen("    units:", &format!("    window_s: ({:?}, {:?}),\n    units:", p.start_s, p.end_s), 1);
    std::fs::write(&canonical_path, windowed).expect("write");
    let canonical = Session::load(&canonical_path).expect("canonical");
    assert_eq!(export.session.recording.len(), canonical.recording.len());
    assert_same_json(
        &analysis_json(&export.session),
        &analysis_json(&canonical),
        1e-6,
        &["v_avg_source", "notes", "source", "message"],
        "piece 2",
    );

    // The whole recording and each piece from it, as `--segments` does.
    let whole = ExportSession::load(&manifest, &ExportOptions { whole_recording: true, ..ExportOptions::default() }).expect("whole");
    assert_eq!(whole.session.recording.len(), plain.len());
    let second = whole.piece_session(2).expect("piece 2 of the whole");
    assert_eq!(second.recording.len(), export.session.recording.len());
    assert!((second.constants.v_avg - export.session.constants.v_avg).abs() < 1e-12);
    assert!(whole.piece_session(4).is_err());
    // Without --piece, the longest piece (all are 45 s: the first) is taken, and a note says so.
    let default = ExportSession::load(&manifest, &ExportOptions::default()).expect("default");
    assert_eq!(default.sources.piece, Some(1));
    assert!(default.sources.notes.iter().any(|n| n.contains("--piece")), "{:?}", default.sources.notes);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The twin's small export manifest as RON, `data` = `pair_export.csv`.
fn small_manifest(twin: &Twin) -> String {
    file::to_ron(&twin.export_manifest("pair_export.csv")).expect("ron")
}

fn export_text(twin: &Twin, style: ExportStyle) -> String {
    let (_, uncalibrated, _) = recordings(twin);
    twin.powerline_export_text(&uncalibrated, style).expect("text")
}

/// Writes `text` as `pair_export.csv` (and, if given, a manifest) into a fresh folder.
fn write(tag: &str, text: &str, manifest: Option<&str>) -> (PathBuf, PathBuf) {
    let dir = scratch(tag);
    let data = dir.join("pair_export.csv");
    std::fs::write(&data, text).expect("write");
    let manifest_path = dir.join("pair_export.ron");
    if let Some(m) = manifest {
        std::fs::write(&manifest_path, m).expect("write");
    }
    (data, manifest_path)
}

#[test]
fn spreadsheet_markers_give_identical_results() {
    let twin = twin("m2-_36.ron");
    let mut results = Vec::new();
    for (k, style) in [
        ExportStyle { markers: MarkerStyle::Equals, separator: ',' },
        ExportStyle { markers: MarkerStyle::Spreadsheet, separator: ',' },
        ExportStyle { markers: MarkerStyle::Spreadsheet, separator: '\t' },
    ]
    .into_iter()
    .enumerate()
    {
        let text = export_text(&twin, style);
        let (_, manifest) = write(&format!("markers-{k}"), &text, Some(&small_manifest(&twin)));
        let export = ExportSession::load(&manifest, &ExportOptions::default()).expect("export");
        assert_eq!(export.export.markers, style.markers);
        let mut sources = serde_json::to_value(&export.sources).expect("sources");
        sources["manifest"] = Value::Null;
        results.push((analysis_json(&export.session), sources));
    }
    for (json, sources) in &results[1..] {
        assert_eq!(json, &results[0].0, "bit-identical analysis");
        assert_eq!(sources, &results[0].1);
    }
}

#[test]
fn an_unknown_section_and_a_missing_crew_info_work_and_say_so() {
    let twin = twin("lw2x_32.ron");
    let text = export_text(&twin, ExportStyle::default());
    let extra = text.replacen("===== Venue Info", "===== Weather Info,,,,\nWind,3 m/s,,\n===== Venue Info", 1);
    let (_, manifest) = write("extra", &extra, Some(&small_manifest(&twin)));
    let export = ExportSession::load(&manifest, &ExportOptions::default()).expect("extra section");
    let weather = export.export.sections.iter().find(|s| s.name == "Weather Info").expect("listed");
    assert_eq!((weather.kind, weather.status), (SectionKind::Other, SectionStatus::Skipped));

    // Crew Info missing: the manifest gives the crew, and the sources say so.
    let start = text.find("===== Crew Info").expect("crew");
    let end = text.find("===== Rig Info").expect("rig");
    let without = format!("{}{}", &text[..start], &text[end..]);
    let mut with_crew = twin.export_manifest("pair_export.csv");
    for (rower, name) in with_crew.rowers.iter_mut().flatten().zip(["bow", "stroke"]) {
        rower.name = Some(name.to_owned());
        rower.mass_kg = Some(59.0);
    }
    let with_crew = file::to_ron(&with_crew).expect("ron");
    let (data, manifest) = write("no-crew", &without, Some(&with_crew));
    let export = ExportSession::load(&manifest, &ExportOptions::default()).expect("crew from the manifest");
    assert!(export.export.section(SectionKind::CrewInfo).is_none());
    assert!(export.sources.rowers.iter().all(|r| r.mass_kg.source == Source::Manifest && r.name.source == Source::Manifest));
    assert_eq!(export.session.crew.rowers[1].name, "stroke");
    assert!(
        Analysis::run(&export.session.crew_model(&ProcessSettings::default()).expect("model"), &AnalysisOptions::default()).strokes.kept
            > 10
    );

    // Without Crew Info and without a manifest: a clear error saying what to add.
    let error = ExportSession::load(&data, &ExportOptions::default()).expect_err("no crew").to_string();
    assert!(error.contains("rower 1") && error.contains("no `Crew Info` section") && error.contains("mass_kg"), "{error}");
}

#[test]
fn an_export_without_periodic_data_is_a_clear_error() {
    let twin = twin("lw2x_32.ron");
    let text = export_text(&twin, ExportStyle::default());
    let start = text.find("===== Periodic").expect("periodic");
    let end = text.find("===== Aperiodic,0x8001").expect("after");
    let (data, manifest) = write("no-periodic", &format!("{}{}", &text[..start], &text[end..]), Some(&small_manifest(&twin)));
    for path in [&manifest, &data] {
        let error = Session::load(path).expect_err("no Periodic");
        assert!(matches!(error, SessionError::Signal(rowdyn_signal::SignalError::MissingSection { .. })), "{error}");
        let message = error.to_string();
        assert!(message.contains("pair_export.csv: no `Periodic` section") && message.contains("`Crew Info` (line"), "{message}");
    }
}

#[test]
fn an_export_alone_is_a_session_with_class_defaults() {
    let twin = twin("m8+_36.ron");
    let (data, _) = write("alone", &export_text(&twin, ExportStyle::default()), None);
    let export = ExportSession::load(&data, &ExportOptions::default()).expect("no manifest");
    let s = &export.sources;
    assert_eq!((s.class.value.as_str(), s.class.source), ("8+", Source::File));
    assert_eq!((s.boat_mass_kg.value, s.boat_mass_kg.source), (96.0, Source::Default));
    assert_eq!((s.cox_kg.value, s.cox_kg.source), (55.0, Source::File));
    assert!(s.rowers.iter().all(|r| r.span_m.source == Source::Default && r.oar_length_m.source == Source::File));
    assert!(s.manifest.is_none());
    // What the file lacks is listed once each, under the manifest field that
    // would give it; what it gives is not.
    let assumed: Vec<(&str, &str)> = export.session.assumed.iter().map(|a| (a.field.as_str(), a.value.as_str())).collect();
    for expected in [("boat.mass_kg", "96.0"), ("boat.length_m", "17.5"), ("rowers[*].spread_m", "0.84"), ("oar.mass_kg", "2.6")] {
        assert!(assumed.contains(&expected), "{expected:?} not in {assumed:?}");
    }
    let fields: Vec<&str> = assumed.iter().map(|(f, _)| *f).collect();
    for given in ["boat.cox_kg", "boat.class", "oar.length_m", "rowers[*].mass_kg", "rowers[*].oar_length_m"] {
        assert!(!fields.contains(&given), "`{given}` is in the file, not assumed: {fields:?}");
    }
    assert!(export.session.assumed.iter().any(|a| a.field == "model.drag_c1" && a.why.contains("±10 %")));
    // Session::load takes the export directly too.
    let session = Session::load(&data).expect("session");
    assert_eq!(session.crew, export.session.crew);
    let analysis = Analysis::run(&session.crew_model(&ProcessSettings::default()).expect("model"), &AnalysisOptions::default());
    assert!(analysis.strokes.kept > 15);
}
