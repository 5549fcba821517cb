//! Sensor faults that look like data (docs/model.md §2.10): a twin's
//! recording with one fault put in, written as a session and loaded back,
//! is refused with the fault named (or, for a stretch under
//! `bad_data: DropStrokes`, loaded with the strokes over it dropped and
//! counted); and no finding fires on a clean twin or a shipped fixture.

use std::path::{Path, PathBuf};

use rowdyn_dynamics::faults::{self, FaultKind};
use rowdyn_dynamics::{CrewModel, CrewStroke, DynamicsError, ProcessSettings};
use rowdyn_session::{ExportOptions, ExportSession, Session, SessionError};
use rowdyn_signal::{BadDataPolicy, Channel, Recording, SteadySettings};
use rowdyn_twin::{Twin, TwinSpec};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn ch(name: &str) -> Channel {
    name.parse().expect("a canonical channel name")
}

fn twin(name: &str) -> Twin {
    Twin::new(TwinSpec::load(&root().join(format!("fixtures/twins/{name}.ron"))).expect("twin spec")).expect("twin")
}

/// A fresh folder for one test.
fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rowdyn-sensor-faults-{}", std::process::id())).join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// The twin's recording after `mutate`, written as a canonical CSV session.
fn mutated_session(name: &str, test: &str, mutate: impl FnOnce(&mut Recording)) -> PathBuf {
    let twin = twin(name);
    let (mut recording, truth) = twin.record().expect("record");
    mutate(&mut recording);
    twin.write_csv_recording(&temp_dir(test), &recording, truth.mean_speed_mps).expect("write")
}

/// Loads `path` with `bad_data` set, then builds its model: the first error.
fn load_and_model(path: &Path, policy: BadDataPolicy) -> Result<(Session, CrewModel), String> {
    let mut manifest = rowdyn_session::Manifest::load(path).map_err(|e| e.to_string())?;
    manifest.bad_data = policy;
    let session = Session::from_manifest(manifest).map_err(|e| e.to_string())?;
    let model = session.crew_model(&ProcessSettings::default()).map_err(|e| e.to_string())?;
    Ok((session, model))
}

/// The fault kind of a refused load, and its message.
fn refused(path: &Path) -> (FaultKind, String) {
    let mut manifest = rowdyn_session::Manifest::load(path).expect("manifest");
    manifest.bad_data = BadDataPolicy::Reject;
    let err = match Session::from_manifest(manifest) {
        Err(SessionError::Dynamics(e)) => e,
        Err(other) => panic!("not a sensor fault: {other}"),
        Ok(session) => match session.crew_model(&ProcessSettings::default()) {
            Err(e) => e,
            Ok(_) => panic!("{}: loaded without a finding", path.display()),
        },
    };
    let message = err.to_string();
    println!("{message}\n");
    match err {
        DynamicsError::SensorFault { fault, .. } => (fault.kind, message),
        other => panic!("not a sensor fault: {other}"),
    }
}

fn scale(recording: &mut Recording, name: &str, factor: f64) {
    recording.channel_mut(&ch(name)).expect("channel").iter_mut().for_each(|v| *v *= factor);
}

/// `name` delayed by `delay_s` (linear interpolation; the first samples repeat).
fn delay(recording: &mut Recording, name: &str, delay_s: f64) {
    let fs = recording.sample_rate_hz;
    let v = recording.channel_mut(&ch(name)).expect("channel");
    let old = v.clone();
    let shift = delay_s * fs;
    for (k, x) in v.iter_mut().enumerate() {
        let t = (k as f64 - shift).max(0.0);
        let i = t.floor() as usize;
        let u = t - i as f64;
        *x = old[i] * (1.0 - u) + old[(i + 1).min(old.len() - 1)] * u;
    }
}

/// Rewrites the manifest's `sample_rate_hz` from `from` to `to`.
fn declare_rate(path: &Path, from: f64, to: f64) {
    let manifest = std::fs::read_to_string(path).expect("manifest");
    let (a, b) = (format!("sample_rate_hz: Some({from:?})"), format!("sample_rate_hz: {from:?}"));
    assert!(manifest.contains(&a) || manifest.contains(&b), "{manifest}");
    let manifest = manifest.replacen(&a, &format!("sample_rate_hz: Some({to:?})"), 1).replacen(&b, &format!("sample_rate_hz: {to:?}"), 1);
    std::fs::write(path, manifest).expect("write");
}

fn assert_mentions(message: &str, parts: &[&str]) {
    for part in parts {
        assert!(message.contains(part), "{message}\n  lacks `{part}`");
    }
}

/// The models of every steady segment of the manifest at `path` (its window
/// ignored, as `analyze --segments` does) through [`Session::model_of`]:
/// `(segments averaged, errors)`.
fn segment_errors(path: &Path) -> (usize, Vec<String>) {
    let mut manifest = rowdyn_session::Manifest::load(path).expect("manifest");
    manifest.read_options.window_s = None;
    let session = Session::from_manifest(manifest).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let split = CrewStroke::segments(&session.crew, &session.recording, &ProcessSettings::default(), &SteadySettings::default())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let (mut averaged, mut errors) = (0, Vec::new());
    for (_, stroke) in split.segments {
        let Ok(stroke) = stroke else { continue }; // too few strokes: skipped before any model
        averaged += 1;
        if let Err(e) = session.model_of(stroke) {
            errors.push(e.to_string());
        }
    }
    (averaged, errors)
}

#[test]
fn no_finding_fires_on_a_shipped_fixture() {
    // Every manifest of fixtures/sessions/*/: the whole recording (or the
    // manifest's window), every steady segment, and every piece of an export.
    let sessions = root().join("fixtures/sessions");
    let (mut checked, mut segments, mut pieces) = (0, 0, 0);
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&sessions).expect("fixtures").map(|d| d.expect("entry").path()).collect();
    dirs.sort();
    for dir in dirs {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir).expect("session folder").map(|e| e.expect("entry").path()).collect();
        paths.sort();
        for path in paths.into_iter().filter(|p| p.extension().is_some_and(|e| e == "ron")) {
            let session = Session::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(session.notes.iter().all(|n| !n.starts_with("excluded")), "{}: {:?}", path.display(), session.notes);
            let model = session.crew_model(&ProcessSettings::default()).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let found = faults::model_faults(&model);
            assert!(found.is_empty(), "{}: {found:?}", path.display());
            checked += 1;
            if ExportSession::detect(&path) {
                let whole = ExportOptions { whole_recording: true, ..ExportOptions::default() };
                let export = ExportSession::load(&path, &whole).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                for piece in &export.export.pieces {
                    let session = export.piece_session(piece.number).expect("piece session");
                    let model = session.crew_model(&ProcessSettings::default());
                    assert!(model.is_ok(), "{} piece {}: {}", path.display(), piece.number, model.unwrap_err());
                    pieces += 1;
                }
            } else {
                let (averaged, errors) = segment_errors(&path);
                assert!(errors.is_empty(), "{}: {errors:?}", path.display());
                segments += averaged;
            }
        }
    }
    assert!(checked >= 25 && segments >= 25 && pieces >= 2, "{checked} fixture sessions, {segments} segments, {pieces} pieces");
}

#[test]
fn no_finding_fires_on_a_clean_twin() {
    let mut specs: Vec<PathBuf> = ["fixtures/twins", "fixtures/twins/gates"]
        .iter()
        .flat_map(|d| std::fs::read_dir(root().join(d)).expect("twins"))
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    specs.sort();
    for path in &specs {
        let twin = Twin::new(TwinSpec::load(path).expect("spec")).expect("twin");
        let (mut recording, _) = twin.record().expect("record");
        if path.parent().is_some_and(|d| d.ends_with("gates")) {
            // As shipped: gate sensors only (their seat channels are noise-free, so alike).
            twin.gates_only(&mut recording);
        }
        let found = faults::screen_faults(&twin.crew, &mut recording, BadDataPolicy::Reject, "twin");
        assert!(found.is_ok(), "{}: {}", path.display(), found.unwrap_err());
        let stroke = CrewStroke::from_recording(&twin.crew, &recording, &ProcessSettings::default()).expect("stroke");
        let model = CrewModel::from_stroke(&twin.crew, &twin.constants, stroke).expect("model");
        let found = faults::model_faults(&model);
        assert!(found.is_empty(), "{}: {found:?}", path.display());
    }
    assert!(specs.len() >= 17, "{} twins", specs.len());
}

#[test]
fn a_scullers_gate_wired_to_another_seat_is_out_of_step() {
    // Rower 2's port gate 30 ms late every stroke (another seat's timing).
    let path = mutated_session("w4x_34", "out_of_step", |r| {
        for c in ["r2_port_angle", "r2_port_gate_fx", "r2_port_gate_fy"] {
            delay(r, c, 0.030);
        }
    });
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::ScullerGatesOutOfStep, "{message}");
    assert_mentions(&message, &["rower 2", "r2_port", "r2_stbd", "30 ms", "20 ms", "columns"]);
    // Only her force channel from the other seat: still named.
    let path = mutated_session("w4x_34", "out_of_step_force", |r| delay(r, "r2_stbd_gate_fx", 0.040));
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::ScullerGatesOutOfStep, "{message}");
    assert_mentions(&message, &["r2_stbd_gate_fx", "40 ms"]);
}

#[test]
fn a_scullers_gates_of_clearly_different_work_are_named() {
    let path = mutated_session("lw2x_32", "pair_work", |r| {
        scale(r, "r1_stbd_gate_fx", 1.8);
        scale(r, "r1_stbd_gate_fy", 1.8);
    });
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::ScullerGatesWork, "{message}");
    assert_mentions(&message, &["rower 1", "r1_stbd", "1.8", "1.5"]);
}

#[test]
fn an_inverted_gate_angle_is_named() {
    // A sculler: one of her two angles inverted (her averaged handle work ≈ 0 J).
    let path = mutated_session("lw2x_32", "angle_sign_sculler", |r| scale(r, "r1_stbd_angle", -1.0));
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::GateAngleSign, "{message}");
    assert_mentions(&message, &["rower 1", "r1_stbd_angle", "sign inverted", "30 %"]);
    // A sweep rower of an eight: her handle work negative.
    let path = mutated_session("m8+_36", "angle_sign_sweep", |r| scale(r, "r3_stbd_angle", -1.0));
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::GateAngleSign, "{message}");
    assert_mentions(&message, &["rower 3", "r3_stbd_angle"]);
}

#[test]
fn a_gate_force_with_a_wrong_calibration_constant_is_outside_the_crews_spread() {
    // ×2.5 on one rower of an eight: about 1590 J against about 630 J.
    let path = mutated_session("m8+_36", "spread", |r| {
        scale(r, "r4_port_gate_fx", 2.5);
        scale(r, "r4_port_gate_fy", 2.5);
    });
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::CrewSpread, "{message}");
    assert_mentions(&message, &["rower 4", "handle work", "median of the other 7", "factor 2", "calibration constant"]);
    // Made up: one rower's gate force in kgf declared N for her alone (÷9.8).
    let path = mutated_session("w4x_34", "spread_low", |r| {
        for c in ["r3_port_gate_fx", "r3_port_gate_fy", "r3_stbd_gate_fx", "r3_stbd_gate_fy"] {
            scale(r, c, 1.0 / 9.80665);
        }
    });
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::CrewSpread, "{message}");
    assert_mentions(&message, &["rower 3", "reading too little"]);
}

#[test]
fn a_frozen_accelerometer_is_named_not_removed_as_a_bias() {
    let path = mutated_session("lw2x_32", "frozen_accel", |r| {
        let v = r.channel_mut(&Channel::BOAT_ACCEL).expect("accel");
        let half = v.len() / 2;
        let last = v[half];
        v[half..].iter_mut().for_each(|x| *x = last);
    });
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::StuckChannel, "{message}");
    assert_mentions(&message, &["`boat_accel`", "from 20.00 s to 39.98 s", "frozen", "not a bias", "--drop-bad-strokes"]);
    // Under DropStrokes the frozen half is excluded, its strokes counted, and no bias is taken from it.
    let (session, model) = load_and_model(&path, BadDataPolicy::DropStrokes).expect("the first half stands");
    assert!(session.notes.iter().any(|n| n.contains("boat_accel")), "{:?}", session.notes);
    let dropped = model.stroke.strokes.dropped.iter().filter(|d| format!("{:?}", d.reason).contains("boat_accel")).count();
    assert!(dropped >= 9, "{dropped} strokes dropped");
    assert!(model.accel_bias.removed_mps2.abs() < 0.1, "{:?}", model.accel_bias);
}

#[test]
fn a_gate_force_stuck_at_zero_is_named_with_its_stretch() {
    let path = mutated_session("w4x_34", "stuck_zero", |r| {
        let v = r.channel_mut(&ch("r3_port_gate_fx")).expect("force");
        v[500..1000].iter_mut().for_each(|x| *x = 0.0);
    });
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::StuckChannel, "{message}");
    assert_mentions(
        &message,
        &["`r3_port_gate_fx`", "reads exactly 0", "from 10.00 s to 19.98 s", "10.00 s, 500 samples", "stuck at zero"],
    );
    let (_, model) = load_and_model(&path, BadDataPolicy::DropStrokes).expect("the rest stands");
    let dropped = model.stroke.strokes.dropped.iter().filter(|d| format!("{:?}", d.reason).contains("r3_port_gate_fx")).count();
    assert!(dropped >= 5, "{dropped}");
    // And a gate force frozen at its last value for half the recording.
    let path = mutated_session("m8+_36", "frozen_force", |r| {
        let v = r.channel_mut(&ch("r5_stbd_gate_fx")).expect("force");
        let half = v.len() / 2;
        let last = v[half];
        v[half..].iter_mut().for_each(|x| *x = last);
    });
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::StuckChannel, "{message}");
    assert_mentions(&message, &["`r5_stbd_gate_fx`", "frozen"]);
}

#[test]
fn swapped_force_components_are_named() {
    let path = mutated_session("lw2x_32", "xy_swapped", |r| {
        let x = r.remove(&ch("r2_port_gate_fx")).expect("fx");
        let y = r.remove(&ch("r2_port_gate_fy")).expect("fy");
        r.insert(ch("r2_port_gate_fx"), y).expect("insert");
        r.insert(ch("r2_port_gate_fy"), x).expect("insert");
    });
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::GateForceComponents, "{message}");
    assert_mentions(&message, &["rower 2", "r2_port", "|F_Y|", "swapped"]);
    let path = mutated_session("m2-_36", "xy_swapped_sweep", |r| {
        let x = r.remove(&ch("r1_stbd_gate_fx")).expect("fx");
        let y = r.remove(&ch("r1_stbd_gate_fy")).expect("fy");
        r.insert(ch("r1_stbd_gate_fx"), y).expect("insert");
        r.insert(ch("r1_stbd_gate_fy"), x).expect("insert");
    });
    assert_eq!(refused(&path).0, FaultKind::GateForceComponents);
}

#[test]
fn an_accelerometer_mounted_backwards_is_named() {
    // The speed channel is fine.
    let path = mutated_session("w4x_34", "accel_backwards", |r| scale(r, "boat_accel", -1.0));
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::AccelSign, "{message}");
    assert_mentions(&message, &["`boat_accel`", "boat_speed", "backwards"]);
    // No speed channel: the gate forces say it.
    let twin = twin("gates/m8+_20_gates");
    let (mut recording, truth) = twin.record().expect("record");
    twin.gates_only(&mut recording);
    recording.remove(&Channel::BOAT_SPEED);
    scale(&mut recording, "boat_accel", -1.0);
    let path = twin.write_csv_recording(&temp_dir("accel_backwards_gates"), &recording, truth.mean_speed_mps).expect("write");
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::AccelSign, "{message}");
    assert_mentions(&message, &["gate force", "loses speed"]);
}

#[test]
fn harmonic_catches_are_named() {
    // A crew at 70 str/min: catches closer than 1 s, every other one skipped
    // (a twin at 35 str/min recorded at 25 Hz, its samples read at 50 Hz).
    let mut spec = TwinSpec::load(&root().join("fixtures/twins/lw2x_32.ron")).expect("spec");
    spec.rate_spm = 35.0;
    spec.sample_rate_hz = 25.0;
    spec.duration_s = 80.0;
    let fast = Twin::new(spec).expect("twin");
    let (mut recording, truth) = fast.record().expect("record");
    recording.sample_rate_hz = 50.0;
    recording.time_s.iter_mut().for_each(|t| *t /= 2.0);
    let path = fast.write_csv_recording(&temp_dir("rate_70"), &recording, truth.mean_speed_mps).expect("write");
    declare_rate(&path, 25.0, 50.0);
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::HarmonicStrokes, "{message}");
    assert_mentions(&message, &["70", "str/min", "2 real strokes", "60 str/min"]);
    // A 50 Hz recording without a time column declared at 100 Hz: 32 str/min reads 64.
    let path = mutated_session("lw2x_32", "rate_declared", |_| {});
    let csv = path.with_extension("csv");
    let text = std::fs::read_to_string(&csv).expect("csv");
    let without_time: String = text.lines().map(|l| l.split_once(',').map_or(l, |(_, rest)| rest).to_owned() + "\n").collect();
    std::fs::write(&csv, without_time).expect("write");
    declare_rate(&path, 50.0, 100.0);
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::HarmonicStrokes, "{message}");
    assert_mentions(&message, &["sample_rate_hz"]);
}

#[test]
fn a_foot_force_in_two_places_or_out_of_line_is_named() {
    // `columns` sends rower 2's foot force to rower 1's column too.
    let path = mutated_session("lw2x_32", "foot_twice", |_| {});
    let manifest = std::fs::read_to_string(&path).expect("manifest");
    let manifest = manifest.replacen("rowers:", "columns: { \"r1_foot_fx\": \"r2_foot_fx\" },\n    rowers:", 1);
    std::fs::write(&path, manifest).expect("write");
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::DuplicateChannel, "{message}");
    assert_mentions(&message, &["r1_foot_fx", "r2_foot_fx", "same", "columns"]);
    // A foot force whose drive does not line up with her gate force.
    let path = mutated_session("w4x_34", "foot_late", |r| delay(r, "r2_foot_fx", 0.6));
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::FootForceMismatch, "{message}");
    assert_mentions(&message, &["rower 2", "r2_foot_fx", "gate force"]);
    // Made up: a seat channel from another rower's column.
    let path = mutated_session("w4x_34", "seat_twice", |r| {
        let seat = r.channel(&ch("r1_seat_pos")).expect("seat").to_vec();
        r.insert(ch("r3_seat_pos"), seat).expect("insert");
    });
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::DuplicateChannel, "{message}");
    assert_mentions(&message, &["r1_seat_pos", "r3_seat_pos"]);
}

#[test]
fn a_fault_over_the_whole_recording_is_named_in_every_segment() {
    // The ×2.5 rower of an eight, analysed segment by segment
    // (`analyze --segments`): each segment's average is refused as the whole
    // recording's is, never analysed without the check.
    let path = mutated_session("m8+_36", "spread_segments", |r| {
        scale(r, "r4_port_gate_fx", 2.5);
        scale(r, "r4_port_gate_fy", 2.5);
    });
    let (averaged, errors) = segment_errors(&path);
    assert!(averaged >= 1 && errors.len() == averaged, "{averaged} segments: {errors:?}");
    for e in &errors {
        assert_mentions(e, &["a sensor fault", "rower 4", "a rower outside the crew's spread"]);
    }
}

#[test]
fn made_up_a_gate_force_wired_negative_and_a_frozen_gate_angle_are_named() {
    // Beyond the list: one sweep rower's F_X read with the wrong sign
    // (a sign in the logger's set-up): her handle work negative, every
    // range plausible. The gate's work share says it.
    let path = mutated_session("m8+_36", "force_sign", |r| {
        scale(r, "r6_port_gate_fx", -1.0);
        scale(r, "r6_port_gate_fy", -1.0);
    });
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::GateAngleSign, "{message}");
    assert_mentions(&message, &["rower 6", "`r6_port_gate_fx` with its sign inverted"]);
    // And a sculler's gate angle frozen for 12 s mid-recording while the crew rows on.
    let path = mutated_session("w4x_34", "frozen_angle", |r| {
        let v = r.channel_mut(&ch("r2_stbd_angle")).expect("angle");
        let last = v[1000];
        v[1000..1600].iter_mut().for_each(|x| *x = last);
    });
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::StuckChannel, "{message}");
    assert_mentions(&message, &["`r2_stbd_angle`", "from 20.00 s", "frozen", "while the crew rows"]);
}

#[test]
fn a_pause_of_the_whole_crew_is_no_stuck_stretch_but_one_rower_stopping_is_counted() {
    // 10 s where every channel holds (the crew paused, or the logger held
    // them all): no angle sweeps, no fault, whatever the edges do.
    let path = mutated_session("w4x_34", "pause_all", |r| {
        let names: Vec<Channel> = r.channels().map(|(c, _)| *c).collect();
        for c in names {
            if let Ok(v) = r.channel_mut(&c) {
                let hold = v[800];
                v[800..1300].iter_mut().for_each(|x| *x = hold);
            }
        }
    });
    let (session, model) = load_and_model(&path, BadDataPolicy::Reject).expect("a pause is no sensor fault");
    assert!(session.notes.iter().all(|n| !n.starts_with("excluded")), "{:?}", session.notes);
    assert!(faults::model_faults(&model).is_empty());
    // One rower's gate force alone at zero while the three others row: a fault.
    let path = mutated_session("w4x_34", "one_stops", |r| {
        let v = r.channel_mut(&ch("r1_port_gate_fx")).expect("force");
        v[800..1300].iter_mut().for_each(|x| *x = 0.0);
    });
    let (kind, message) = refused(&path);
    assert_eq!(kind, FaultKind::StuckChannel, "{message}");
    assert_mentions(&message, &["`r1_port_gate_fx`", "reads exactly 0", "other gate angles"]);
}
