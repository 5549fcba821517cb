#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs)]
//! The twin's sensor realism (docs/model.md §9): per-gate force scales, an
//! impeller whose scale is off, a `Distance` channel, PowerLine's sign of
//! `GateForceY`, the accelerometer of a twin with a blade law, rigging
//! questions answered by simulation, the shipped "real" twins being what
//! their files say — and every shipped session regenerating byte for byte.

use std::path::{Path, PathBuf};

use rowdyn_dynamics::GateForceYConvention;
use rowdyn_session::Session;
use rowdyn_signal::{Channel, ChannelKind, PowerLineOptions, Recording, Seat, Side};
use rowdyn_twin::{DistanceChannel, ExportStyle, GateForceY, Noise, SessionLayout, SpeedChannel, Twin, TwinChange, TwinSpec, WhatIf};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures")).join(name)
}

fn spec(name: &str) -> TwinSpec {
    TwinSpec::load(&fixture("twins").join(name)).unwrap()
}

fn quiet(mut spec: TwinSpec) -> TwinSpec {
    spec.noise = Noise::default();
    spec.speed_sensor.noise_mps = Some(0.0);
    spec
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rowdyn-twin-sensors-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn record(spec: &TwinSpec) -> Recording {
    Twin::new(spec.clone()).unwrap().record().unwrap().0
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

fn seat(n: usize) -> Seat {
    Seat::new(n).unwrap()
}

/// The shipped twins whose sessions fixtures/regenerate.sh writes, with the
/// layout it writes them in (the script's `case`s, in the same order).
fn shipped_twins() -> Vec<(PathBuf, &'static str)> {
    let mut out = Vec::new();
    let list = |dir: &str| {
        let mut files: Vec<PathBuf> = std::fs::read_dir(fixture(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "ron"))
            .collect();
        files.sort();
        files
    };
    for path in list("twins") {
        let layout = if path.file_stem().is_some_and(|s| s == "m2-_pieces") { "powerline-export" } else { "csv" };
        out.push((path, layout));
    }
    for path in list("twins/gates") {
        let layout = if path.file_stem().is_some_and(|s| s.to_string_lossy().starts_with("m8")) { "gates-powerline" } else { "gates-csv" };
        out.push((path, layout));
    }
    for path in list("twins/real") {
        out.push((path, "gates-powerline"));
    }
    out
}

#[test]
fn every_shipped_session_regenerates_byte_for_byte() {
    // The sensor options default to what the twin wrote before they
    // existed: every shipped session (and the new ones) comes back unchanged.
    let mut compared = 0;
    for (path, layout) in shipped_twins() {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let shipped = fixture("sessions").join(&name);
        if !shipped.is_dir() {
            // A twin used by tests only (w4x_sync_blade): no shipped session.
            continue;
        }
        let twin = Twin::new(TwinSpec::load(&path).unwrap()).unwrap();
        let dir = temp(&format!("regen-{compared}"));
        match layout {
            "csv" => twin.write_session(&dir).map(drop),
            "powerline-export" => twin.write_powerline_export(&dir, ExportStyle::default()).map(drop),
            "gates-powerline" => twin.write_gates_only_session(&dir, SessionLayout::PowerLineTrace).map(drop),
            _ => twin.write_gates_only_session(&dir, SessionLayout::Csv).map(drop),
        }
        .unwrap();
        let mut files: Vec<_> = std::fs::read_dir(&shipped).unwrap().map(|e| e.unwrap().file_name()).collect();
        files.sort();
        let mut written: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        written.sort();
        assert_eq!(files, written, "{name}: the files written differ from the shipped ones");
        for file in &files {
            let same = std::fs::read(shipped.join(file)).unwrap() == std::fs::read(dir.join(file)).unwrap();
            assert!(same, "{name}/{}: differs from the shipped file (run fixtures/regenerate.sh?)", file.to_string_lossy());
        }
        let _ = std::fs::remove_dir_all(&dir);
        compared += 1;
    }
    assert!(compared >= 24, "only {compared} shipped sessions compared");
}

#[test]
fn gate_force_scales_multiply_the_recorded_gate_forces_only() {
    // A kinematic sweep twin (one gate per rower) and a sculling twin with a
    // blade law (a sculler's two gates separately).
    for (name, scales) in [("gates/m2-_30_gates.ron", vec![vec![1.06], vec![0.94]]), ("real/w4x_28_real.ron", vec![])] {
        let mut scaled = quiet(spec(name));
        if !scales.is_empty() {
            for (r, s) in scaled.rowers.iter_mut().zip(&scales) {
                r.gate_force_scale.clone_from(s);
            }
        }
        let mut calibrated = scaled.clone();
        for r in &mut calibrated.rowers {
            r.gate_force_scale.clear();
        }
        let twin = Twin::new(scaled.clone()).unwrap();
        let (with, truth) = twin.record().unwrap();
        let without = record(&calibrated);
        let sensors = truth.sensors.as_ref().unwrap();
        let mut gates = 0;
        for (i, rower) in twin.crew.rowers.iter().enumerate() {
            for (g, side) in rower.gate_sides().iter().enumerate() {
                let r = &scaled.rowers[i];
                let k = r.gate_force_scale.get(g).or(r.gate_force_scale.first()).copied().unwrap();
                let listed = sensors.gates.iter().find(|x| x.seat == rower.seat && x.side == *side).unwrap();
                assert_eq!(listed.force_scale.to_bits(), k.to_bits(), "{name}: truth.json's scale of seat {} {side:?}", rower.seat);
                for kind in [ChannelKind::GateForceX, ChannelKind::GateForceY] {
                    let channel = Channel::gate(kind, rower.seat, Some(*side));
                    let (a, b) = (with.channel(&channel).unwrap(), without.channel(&channel).unwrap());
                    for (x, y) in a.iter().zip(b) {
                        assert!((x - k * y).abs() <= 1e-9 * y.abs().max(1.0), "{name} {channel}: {x} vs {k}·{y}");
                    }
                }
                // The angle is not the force sensor's.
                let angle = Channel::gate(ChannelKind::GateAngle, rower.seat, Some(*side));
                assert_eq!(with.channel(&angle).unwrap(), without.channel(&angle).unwrap());
                gates += 1;
            }
        }
        assert_eq!(gates, sensors.gates.len());
        // The truth is not scaled: the same crew, the same boat.
        assert_eq!(with.channel(&Channel::BOAT_ACCEL).unwrap(), without.channel(&Channel::BOAT_ACCEL).unwrap());
        let mean_scale = sensors.gates.iter().map(|g| g.force_scale).sum::<f64>() / gates as f64;
        assert!((sensors.mean_gate_force_scale - mean_scale).abs() < 1e-12);
    }
}

#[test]
fn an_impeller_whose_scale_is_off_reads_that_share_of_the_speed() {
    let scaled = spec("real/m4-_26_real_impeller.ron");
    assert_eq!(scaled.speed_sensor.scale, Some(0.92));
    let mut calibrated = quiet(scaled.clone());
    calibrated.speed_sensor.scale = None;
    let (with, truth) = Twin::new(scaled).unwrap().record().unwrap();
    let speed = with.channel(&Channel::BOAT_SPEED).unwrap();
    let true_speed = record(&calibrated).channel(&Channel::BOAT_SPEED).unwrap().to_vec();
    let ratio = mean(speed) / mean(&true_speed);
    eprintln!("impeller mean {:.4} m/s over true {:.4} m/s: {ratio:.5}", mean(speed), mean(&true_speed));
    // 2500 samples of 0.03 m/s noise: the mean is good to about 1e-4 of 4.4 m/s.
    assert!((ratio - 0.92).abs() < 2e-4, "{ratio}");
    // It swings with the stroke as the boat does (a plausible-looking channel) …
    let swing = |v: &[f64]| (v.iter().map(|x| (x - mean(v)).powi(2)).sum::<f64>() / v.len() as f64).sqrt();
    assert!((swing(speed) / swing(&true_speed) - 0.92).abs() < 0.02);
    // … and its noise is the stated one.
    let residual: Vec<f64> = speed.iter().zip(&true_speed).map(|(m, v)| m - 0.92 * v).collect();
    assert!((swing(&residual) - 0.03).abs() < 0.003, "{}", swing(&residual));
    let sensors = truth.sensors.unwrap();
    assert_eq!(sensors.speed_channel, SpeedChannel::Scaled);
    assert_eq!(sensors.speed_channel_scale, Some(0.92));
    // A scale and a stuck reading at once is a contradiction.
    let mut both = spec("real/m4-_26_real_impeller.ron");
    both.speed_sensor.reads_mps = Some(-0.2);
    let err = Twin::new(both).unwrap_err().to_string();
    assert!(err.contains("speed_sensor.scale") && err.contains("reads_mps"), "{err}");
}

#[test]
fn gps_fixes_are_a_second_apart_with_their_noise() {
    let gps = spec("real/m8+_20_real_gps.ron");
    assert_eq!(gps.distance_channel, DistanceChannel::Gps { fix_interval_s: 1.0, sd_m: 1.5 });
    let mut exact = quiet(gps.clone());
    exact.distance_channel = DistanceChannel::Gps { fix_interval_s: 1.0, sd_m: 0.0 };
    let (recording, truth) = Twin::new(gps.clone()).unwrap().record().unwrap();
    let distance = recording.channel(&Channel::BOAT_DISTANCE).unwrap();
    let true_fixes = record(&exact).channel(&Channel::BOAT_DISTANCE).unwrap().to_vec();
    let fs = gps.sample_rate_hz;
    // A new fix at every whole second, held in between.
    let changes: Vec<usize> = (1..distance.len()).filter(|&k| distance[k].to_bits() != distance[k - 1].to_bits()).collect();
    assert!(changes.iter().all(|k| k % fs as usize == 0), "{changes:?}");
    let fixes: Vec<usize> = (0..distance.len()).step_by(fs as usize).collect();
    assert_eq!(changes.len(), fixes.len() - 1);
    // Each fix is the true distance at its second plus noise of SD 1.5 m.
    let errors: Vec<f64> = fixes.iter().map(|&k| distance[k] - true_fixes[k]).collect();
    let sd = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
    eprintln!("{} fixes, error mean {:+.3} m, SD {sd:.3} m", errors.len(), mean(&errors));
    assert!((sd - 1.5).abs() < 0.45, "{sd}");
    assert!(mean(&errors).abs() < 3.0 * 1.5 / (errors.len() as f64).sqrt());
    // The exact fixes are the true distance rowed: truth's over the recording.
    let sensors = truth.sensors.unwrap();
    let last_fix = *fixes.last().unwrap();
    let span = recording.time_s[recording.len() - 1];
    let per_second = (true_fixes[last_fix] - true_fixes[0]) / recording.time_s[last_fix];
    assert!((per_second - sensors.distance_m / span).abs() < 0.01 * per_second, "{per_second} vs {}", sensors.distance_m / span);
    assert!((sensors.recording_mean_speed_mps - truth.mean_speed_mps).abs() < 0.01 * truth.mean_speed_mps);
    assert!(!sensors.manifest_gives_speed);
}

#[test]
fn distance_channels_of_zeros_and_backwards() {
    let mut s = quiet(spec("real/m1x_24_real.ron"));
    assert_eq!(s.distance_channel, DistanceChannel::Zeros);
    let zeros = record(&s);
    assert!(zeros.channel(&Channel::BOAT_DISTANCE).unwrap().iter().all(|d| *d == 0.0));
    s.distance_channel = DistanceChannel::Backwards;
    let (backwards, truth) = Twin::new(s.clone()).unwrap().record().unwrap();
    let d = backwards.channel(&Channel::BOAT_DISTANCE).unwrap();
    assert!(d.windows(2).all(|w| w[1] < w[0]), "it runs backwards all the way");
    let total = truth.sensors.unwrap().distance_m;
    assert!((d[0] - total).abs() < 1e-9 && d[d.len() - 1].abs() < 1e-9);
    // Without the option there is no `Distance` channel at all, as before.
    s.distance_channel = DistanceChannel::None;
    assert!(record(&s).get(&Channel::BOAT_DISTANCE).is_none());
    // A distance restarting in every piece of an outing is refused.
    let mut outing = spec("m2-_pieces.ron");
    outing.distance_channel = DistanceChannel::Zeros;
    let err = Twin::new(outing).unwrap_err().to_string();
    assert!(err.contains("distance_channel") && err.contains("outing"), "{err}");
}

/// The gate channels of a session's PowerLine trace export, read back.
/// The session's recording (turned to §3's `F_Y` by its gate-frame check)
/// and the convention that check found in the file.
fn read_trace(manifest: &Path) -> (Recording, GateForceYConvention) {
    let session = Session::load(manifest).unwrap();
    (session.recording, session.gate_frame.convention)
}

#[test]
fn negated_gate_force_y_reads_back_negated_in_powerline_files_only() {
    let negated = spec("real/m2-_30_real.ron");
    assert_eq!(negated.gate_force_y, GateForceY::Negated);
    let twin = Twin::new(negated.clone()).unwrap();
    let (recording, _) = twin.record().unwrap();
    // The trace export: GateForceY negated, GateForceX as recorded (to the file's 5 decimals of kgf).
    let dir = temp("negated");
    let manifest = twin.write_gates_only_session(&dir.join("trace"), SessionLayout::PowerLineTrace).unwrap();
    let (read, convention) = read_trace(&manifest);
    // The file writes GateForceY negated; loading finds that and turns it back.
    assert_eq!(convention, GateForceYConvention::Negated);
    let kgf = 9.80665;
    for rower in &twin.crew.rowers {
        let side = rower.side;
        for kind in [ChannelKind::GateForceY, ChannelKind::GateForceX] {
            let channel = Channel::gate(kind, rower.seat, side);
            let (a, b) = (read.channel(&channel).unwrap(), recording.channel(&channel).unwrap());
            for (x, y) in a.iter().zip(b) {
                assert!((x - y).abs() < 1e-5 * kgf, "{channel}: {x} vs {y}");
            }
        }
    }
    // The whole PowerLine CSV export writes the logger's sign as well.
    let export = twin.write_gates_only_session(&dir.join("export"), SessionLayout::PowerLineExport(ExportStyle::default())).unwrap();
    let (read, convention) = read_trace(&export);
    assert_eq!(convention, GateForceYConvention::Negated);
    let channel = Channel::gate(ChannelKind::GateForceY, seat(1), Some(Side::Starboard));
    let (a, b) = (read.channel(&channel).unwrap(), recording.channel(&channel).unwrap());
    assert!(a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-5 * kgf));
    // The canonical CSV is rowdyn's own format: §3's sign, left as it is.
    let csv = twin.write_gates_only_session(&dir.join("csv"), SessionLayout::Csv).unwrap();
    let (read, convention) = read_trace(&csv);
    assert_eq!(convention, GateForceYConvention::AsModel);
    let (a, b) = (read.channel(&channel).unwrap(), recording.channel(&channel).unwrap());
    assert!(a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-5 * kgf));
    // The raw text: a real PowerLine eight's catch `GateForceY` is positive where §3's is negative.
    let text = std::fs::read_to_string(manifest.with_file_name("m2__30_real.txt")).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split('\t').collect();
    let column = header.iter().position(|h| *h == "GateForceY").unwrap();
    let first: f64 = text.lines().nth(2).unwrap().split('\t').nth(column).unwrap().parse().unwrap();
    assert!((first + recording.channel(&channel).unwrap()[0] / kgf).abs() < 1e-5);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_blade_twin_tilts_its_accelerometer_and_writes_its_speed_sensor() {
    let mut tilted = quiet(spec("real/m8+_34_real.ron"));
    tilted.accelerometer.offset_mps2 = 0.05;
    let period = 60.0 / tilted.rate_spm;
    let mut level = tilted.clone();
    level.accelerometer = rowdyn_twin::Accelerometer::default();
    level.speed_sensor.reads_mps = None;
    let (recording, truth) = Twin::new(tilted.clone()).unwrap().record().unwrap();
    let flat = record(&level);
    // Over whole strokes the true acceleration averages 0: what is left is g·sin p + offset.
    let n = (20.0 * period * tilted.sample_rate_hz).round() as usize;
    let accel = &recording.channel(&Channel::BOAT_ACCEL).unwrap()[..n];
    let bias = truth.sensors.as_ref().unwrap().accelerometer_bias_mps2;
    let expected = 9.80665 * 2.2_f64.to_radians().sin() + 0.05;
    assert!((bias - expected).abs() < 1e-12);
    assert!((mean(accel) - expected).abs() < 2e-3, "{} vs {expected}", mean(accel));
    let p = 2.2_f64.to_radians();
    for (a, b) in accel.iter().zip(flat.channel(&Channel::BOAT_ACCEL).unwrap()) {
        assert!((a - (b * p.cos() + expected)).abs() < 1e-12);
    }
    assert!(recording.channel(&Channel::BOAT_PITCH).unwrap().iter().all(|x| x.to_bits() == 2.2_f64.to_bits()));
    // The stuck speed channel of a boat without an impeller.
    assert!(recording.channel(&Channel::BOAT_SPEED).unwrap().iter().all(|v| *v == 0.0));
    assert!(mean(flat.channel(&Channel::BOAT_SPEED).unwrap()) > 5.0);
}

#[test]
fn a_rigging_question_is_answered_by_the_crew_keeping_her_work() {
    // The single's "+2 cm inboard" answered two ways: as a question of the
    // recorded crew, and as a second rigging recorded (`changes`).
    let single = quiet(spec("real/m1x_24_real.ron"));
    let (_, truth) = Twin::new(single.clone()).unwrap().record().unwrap();
    let answer = &truth.what_if[0];
    assert!((answer.question.inboard_m - 0.02).abs() < 1e-15);
    let blade = truth.blade.as_ref().unwrap();
    assert!((answer.work_j[0] - blade.work_j[0]).abs() < 1e-6 * blade.work_j[0], "she keeps her work");
    assert!((answer.base_mean_speed_mps - truth.mean_speed_mps).abs() < 1e-12);
    assert!((answer.inboard_m[0] - 0.905).abs() < 1e-12);
    let mut second = single.clone();
    second.what_if.clear();
    second.changes = vec![TwinChange { seat: seat(1), inboard_m: 0.02, foot_stretcher_m: 0.0, blade_area: 1.0, power: 1.0 }];
    let (_, recorded) = Twin::new(second).unwrap().record().unwrap();
    eprintln!(
        "+2 cm inboard: {:.5} → {:.5} m/s ({:+.2} mm/s); as a second rigging {:.5}",
        answer.base_mean_speed_mps,
        answer.mean_speed_mps,
        answer.mean_speed_change_mps * 1e3,
        recorded.mean_speed_mps
    );
    assert!((recorded.mean_speed_mps - answer.mean_speed_mps).abs() < 2e-5);
    // One seat of a quad, with a blade area and power: only her rigging moves.
    let mut quad = quiet(spec("real/w4x_28_real.ron"));
    quad.what_if = vec![WhatIf {
        name: "seat 3 stretcher".to_owned(),
        seats: vec![seat(3)],
        inboard_m: 0.0,
        foot_stretcher_m: 0.03,
        blade_area: 1.1,
        power: 1.02,
    }];
    let (_, truth) = Twin::new(quad).unwrap().record().unwrap();
    let work = &truth.blade.as_ref().unwrap().work_j;
    let answer = &truth.what_if[0];
    for (i, (a, b)) in answer.work_j.iter().zip(work).enumerate() {
        let factor = if i == 2 { 1.02 } else { 1.0 };
        assert!((a - factor * b).abs() < 1e-6 * b, "rower {}: {a} vs {factor}·{b}", i + 1);
    }
    assert!(answer.mean_speed_change_mps > 0.0, "2 % more work from one of four");
    // A question needs a blade law to be answered, and a seat of the crew.
    let mut kinematic = spec("gates/m2-_30_gates.ron");
    kinematic.what_if = vec![WhatIf { seats: vec![], ..answer.question.clone() }];
    let err = Twin::new(kinematic).unwrap_err().to_string();
    assert!(err.contains("what_if") && err.contains("blade law"), "{err}");
    let mut stranger = spec("real/m2-_30_real.ron");
    stranger.what_if[0].seats = vec![seat(3)];
    let err = Twin::new(stranger).unwrap_err().to_string();
    assert!(err.contains("what_if.seats") && err.contains("seat of the crew"), "{err}");
}

#[test]
fn gate_force_scales_are_checked() {
    let mut sweep = spec("real/m2-_30_real.ron");
    sweep.rowers[0].gate_force_scale = vec![1.0, 1.02];
    let err = Twin::new(sweep).unwrap_err().to_string();
    assert!(err.contains("gate_force_scale") && err.contains("one gate"), "{err}");
    let mut scull = spec("real/m1x_24_real.ron");
    scull.rowers[0].gate_force_scale = vec![1.0, 1.02, 0.98];
    let err = Twin::new(scull.clone()).unwrap_err().to_string();
    assert!(err.contains("two gates"), "{err}");
    scull.rowers[0].gate_force_scale = vec![0.3];
    let err = Twin::new(scull).unwrap_err().to_string();
    assert!(err.contains("(0.5, 2)"), "{err}");
}

/// `value` of a JSON object by a dotted path.
fn at<'a>(json: &'a serde_json::Value, path: &str) -> &'a serde_json::Value {
    path.split('.').fold(json, |v, key| match key.parse::<usize>() {
        Ok(i) => &v[i],
        Err(_) => &v[key],
    })
}

#[test]
fn the_real_twins_are_what_their_files_say() {
    // What the real-recording tests rely on, checked on the shipped sessions: a gate-only
    // PowerLine trace export, C2 in the class range, ±6 % gate scales, a
    // stuck speed channel (or the 8 %-low impeller), `Distance` 0 (or GPS),
    // a tilted accelerometer, PowerLine's GateForceY, a careful user's
    // manifest with the true C1 and no speed, and a rigging answer.
    let mut seen = Vec::new();
    for (path, _) in shipped_twins().into_iter().filter(|(p, _)| p.parent().is_some_and(|d| d.ends_with("real"))) {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let spec = TwinSpec::load(&path).unwrap();
        let dir = fixture("sessions").join(&name);
        let truth: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("truth.json")).unwrap()).unwrap();
        let manifest =
            std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).find(|p| p.extension().is_some_and(|e| e == "ron")).unwrap();
        let text = std::fs::read_to_string(&manifest).unwrap();
        assert!(text.contains("format: PowerLineTrace") && !text.contains("v_avg") && !text.contains("piece"), "{name}: {text}");
        let session = Session::load(&manifest).unwrap();
        let sculling = session.crew.boat.class.sculling;
        assert!(
            (session.constants.drag_c1 - at(&truth, "drag_c1").as_f64().unwrap()).abs() < 1e-12,
            "{name}: the manifest's C1 is the truth's"
        );
        assert!(!session.recording.has(&Channel::rower(ChannelKind::FootForceX, seat(1))), "{name}: gate sensors only");
        // PowerLine's names: `P `/`S ` gates for sculls.
        let data = std::fs::read_to_string(dir.join(format!("{}.txt", name.replace(['+', '-'], "_")))).unwrap();
        let header = data.lines().next().unwrap();
        assert_eq!(header.contains("P GateForceX") && header.contains("S GateAngle"), sculling, "{name}: {header}");
        assert!(header.contains("Distance") && header.contains("Pitch Angle") && header.contains("Speed"), "{name}");
        let c2_range = if sculling { 45.0..=90.0 } else { 65.0..=130.0 };
        let gates = at(&truth, "sensors.gates").as_array().unwrap();
        assert_eq!(gates.len(), session.crew.rowers.len() * if sculling { 2 } else { 1 });
        for g in gates {
            let c2 = g["c2_n_s2_per_m2"].as_f64().unwrap();
            let k = g["force_scale"].as_f64().unwrap();
            assert!(c2_range.contains(&c2), "{name}: C2 {c2}");
            assert!((0.94 - 1e-12..=1.06 + 1e-12).contains(&k), "{name}: gate scale {k}");
        }
        assert!(gates.iter().any(|g| (g["force_scale"].as_f64().unwrap() - 1.0).abs() >= 0.05), "{name}: a gate 5–6 % off");
        let pitch = at(&truth, "sensors.accelerometer_pitch_deg").as_f64().unwrap();
        assert!((1.0..=4.0).contains(&pitch.abs()), "{name}: pitch {pitch}");
        assert_eq!(at(&truth, "sensors.gate_force_y"), "Negated");
        let v = at(&truth, "mean_speed_mps").as_f64().unwrap();
        assert!((3.5..6.5).contains(&v), "{name}: {v} m/s");
        let speed = session.recording.channel(&Channel::BOAT_SPEED).unwrap();
        let distance = session.recording.channel(&Channel::BOAT_DISTANCE).unwrap();
        match at(&truth, "sensors.speed_channel").as_str().unwrap() {
            "constant" => assert!(mean(speed) <= 0.05, "{name}: no impeller"),
            "scaled" => assert!((mean(speed) / v - 0.92).abs() < 0.01, "{name}: the impeller reads 8 % low"),
            other => panic!("{name}: speed channel {other}"),
        }
        match at(&truth, "sensors.distance_channel") {
            serde_json::Value::String(s) if s == "Zeros" => assert!(distance.iter().all(|d| *d == 0.0)),
            gps => {
                assert_eq!(at(gps, "Gps.sd_m").as_f64(), Some(1.5), "{name}");
                // From the first fix to the last (a whole second before the last sample).
                let last_fix = session.recording.time_s[session.recording.len() - 1].floor();
                let rowed = distance[distance.len() - 1] - distance[0];
                assert!((rowed / last_fix - v).abs() < 0.02 * v, "{name}: {rowed} m in {last_fix} s");
            }
        }
        let change = at(&truth, "what_if.0.mean_speed_change_mps").as_f64().unwrap();
        assert!(change.abs() < 0.02 * v, "{name}: +2 cm inboard changes the speed by {change} m/s");
        assert!((at(&truth, "what_if.0.question.inboard_m").as_f64().unwrap() - 0.02).abs() < 1e-12);
        assert!(spec.speed_sensor.unknown_speed && spec.blade.is_some());
        seen.push((session.crew.boat.class.rowers, sculling, spec.rate_spm));
    }
    // The classes and rates the real-recording twins cover.
    for (rowers, rates) in [(8, 20.0..=20.0), (8, 34.0..=34.0), (4, 26.0..=28.0), (2, 30.0..=30.0), (1, 24.0..=24.0)] {
        assert!(seen.iter().any(|(n, _, r)| *n == rowers && rates.contains(r)), "{rowers} rowers at {rates:?}: {seen:?}");
    }
    assert!(seen.iter().any(|(n, s, _)| *n > 1 && *s), "a sculling crew of several seats: {seen:?}");
    assert!(seen.len() >= 8, "{seen:?}");
}

#[test]
fn a_powerline_trace_export_reads_without_the_sign_being_guessed() {
    // The reader keeps GateForceY as written: the negation is the export's,
    // for the loader (not the twin) to find (docs/model.md §9).
    let dir = fixture("sessions/m1x_24_real");
    let recording = rowdyn_signal::read_powerline(
        &dir.join("m1x_24_real.txt"),
        &PowerLineOptions { single_rower: true, ..PowerLineOptions::default() },
    )
    .unwrap();
    let y = recording.channel(&Channel::gate(ChannelKind::GateForceY, seat(1), Some(Side::Port))).unwrap();
    let twin = Twin::new(spec("real/m1x_24_real.ron")).unwrap();
    let (truth, _) = twin.record().unwrap();
    let true_y = truth.channel(&Channel::gate(ChannelKind::GateForceY, seat(1), Some(Side::Port))).unwrap();
    assert!(y.iter().zip(true_y).all(|(a, b)| (a + b).abs() < 1e-4));
}
