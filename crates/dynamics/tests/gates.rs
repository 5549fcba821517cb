//! The model side of gate-only crews: the `kinematic` family holds the
//! thesis' `handle` method, the C1 that closes the crew's return error
//! closes it, the speed channel and the piece distance give `v_avg` or say
//! why not.

use std::path::{Path, PathBuf};

use rowdyn_dynamics::{
    CrewModel, CrewStroke, DynamicsError, KinematicParameters, KinematicShape, ProcessSettings, Provenance, RowerMotionMethod,
    THESIS_WINDOW_S,
};

use rowdyn_session::Session;
use rowdyn_twin::{Twin, TwinSpec};

fn fixtures() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"))
}

fn gate_only_model(twin: &str) -> CrewModel {
    let twin = Twin::new(TwinSpec::load(&fixtures().join("twins").join(twin)).expect("twin")).expect("valid twin");
    let (mut recording, truth) = twin.record().expect("simulation");
    twin.gates_only(&mut recording);
    let mut constants = twin.constants.clone();
    constants.v_avg = truth.mean_speed_mps;
    let stroke = CrewStroke::from_recording(&twin.crew, &recording, &ProcessSettings::default()).expect("strokes");
    CrewModel::from_stroke(&twin.crew, &constants, stroke).expect("model")
}

#[test]
fn the_thesis_handle_method_is_a_member_of_the_kinematic_family() {
    let mut model = gate_only_model("w4x_34.ron");
    let arms = model.constants.arms_m;
    let thesis = KinematicParameters { window_s: THESIS_WINDOW_S, rowers: vec![KinematicShape::thesis_handle(arms); 4] };
    for (i, rower) in model.rowers.iter().enumerate() {
        let handle = model.handle_motion(rower.seat).expect("handle");
        let member = model.kinematic_motion_with(i, &thesis).expect("kinematic");
        for (a, b) in handle.position_m.iter().zip(&member.position_m) {
            assert!((a - b).abs() < 1e-9, "seat {}: {a} vs {b}", rower.seat);
        }
        for (a, b) in handle.accel_mps2.iter().zip(&member.accel_mps2) {
            assert!((a - b).abs() < 1e-6);
        }
    }
    // Without a fit the method says how to get one…
    let identity = rowdyn_dynamics::FootCorrection::identity(&model.crew);
    let measured = model.measured_boat_accel().to_vec();
    let err = model.crew_motion(RowerMotionMethod::Kinematic, &identity, &measured).unwrap_err();
    assert!(matches!(err, DynamicsError::NotFitted { .. }) && err.to_string().contains("fit_kinematic"), "{err}");
    // …and with parameters attached it is a rower-motion method like any other.
    model.kinematic = Some(rowdyn_dynamics::KinematicModel {
        parameters: thesis,
        report: rowdyn_dynamics::KinematicReport {
            sharing: "crew".to_owned(),
            in_sample_skill: None,
            cross_validated_skill: None,
            folds: Vec::new(),
            cross_validation_skipped: None,
            on_bounds: Vec::new(),
            windows_tried_s: vec![THESIS_WINDOW_S],
            solver: String::new(),
        },
    });
    let motions = model.crew_motion(RowerMotionMethod::Kinematic, &identity, &measured).expect("fitted");
    assert!(motions.iter().all(|m| m.return_error_m().abs() < 1e-12), "periodic by construction");
}

#[test]
fn the_drag_that_closes_the_crews_return_error_closes_it() {
    let model = gate_only_model("m2-_36.ron");
    let total = model.crew_total();
    let c1 = total.closing_drag_c1.expect("a closing C1");
    let mut constants = model.constants.clone();
    constants.drag_c1 = c1;
    let closed = model.with_constants(&constants).crew_total();
    assert!(closed.return_error_m.abs() < 1e-9, "{}", closed.return_error_m);
    let v = total.closing_v_avg_mps.expect("a closing v_avg");
    let mut constants = model.constants.clone();
    constants.v_avg = v;
    let closed = model.with_constants(&constants).crew_total();
    assert!(closed.return_error_m.abs() < 1e-9, "{}", closed.return_error_m);
    // A larger drag pulls the crew back: the return error is affine in C1 with a negative slope.
    let mut more = model.constants.clone();
    more.drag_c1 *= 1.1;
    assert!(model.with_constants(&more).crew_total().return_error_m < total.return_error_m);
    // Without its check (a baseline's total) the line says what closes it; the analysis' checks it.
    assert!(total.describe().contains("would close it"));
    let mut checked = total.clone();
    checked.return_check = Some(model.crew_return_check());
    assert!(checked.describe().contains("within its bound"), "{}", checked.describe());
}

#[test]
fn the_split_shares_the_crew_by_handle_travel() {
    let model = gate_only_model("w4x_34.ron");
    let total = model.crew_total();
    let split = model.split_crew_total(&total);
    assert_eq!(split.len(), 4);
    // Each rower's return error is her handle-travel share of the crew's.
    let travel: Vec<f64> = model
        .rowers
        .iter()
        .map(|r| {
            r.handle_position_m.iter().cloned().fold(f64::MIN, f64::max) - r.handle_position_m.iter().cloned().fold(f64::MAX, f64::min)
        })
        .collect();
    let weighted: f64 = travel.iter().zip(&model.masses.rower_star_kg).map(|(t, m)| t * m).sum();
    for (u, t) in split.iter().zip(&travel) {
        let expected = total.rowers_star_kg * total.return_error_m * t / weighted;
        assert!((u.return_error_m() - expected).abs() < 1e-12, "{} vs {expected}", u.return_error_m());
    }
    // The crew follows about 45 % of the handle path (the twin's centre of mass travels 0.55 of 1.3 m).
    assert!((0.3..0.6).contains(&total.handle_share), "{}", total.handle_share);
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    std::fs::create_dir_all(dir).expect("dir");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write");
    path
}

/// The shipped gate-only pair's manifest with `model` replaced by `model_and_piece`.
fn pair_manifest(dir: &Path, model_and_piece: &str) -> PathBuf {
    let source = fixtures().join("sessions/m2-_30_gates/m2__30_gates.ron");
    let text = std::fs::read_to_string(&source).expect("fixture");
    let start = text.find("    model:").expect("a model block");
    let end = text[start..].find("),\n").map(|e| start + e + 3).expect("its end");
    let data = fixtures().join("sessions/m2-_30_gates/m2__30_gates.csv");
    let text = format!("{}{model_and_piece}{}", &text[..start], &text[end..]).replace("\"m2__30_gates.csv\"", &format!("{:?}", data));
    write(dir, "pair.ron", &text)
}

#[test]
fn a_piece_distance_gives_v_avg_and_bad_ones_are_named() {
    let dir = std::env::temp_dir().join(format!("rowdyn-gates-piece-{}", std::process::id()));
    // 40 s of samples at 50 Hz span 39.98 s: 166.2 m in that time is 4.157 m/s.
    let path = pair_manifest(&dir, "    model: Model(drag_c1: 5.011),\n    piece: (distance_m: 166.2),\n");
    let session = Session::load(&path).expect("loads");
    assert_eq!(session.constants.v_avg_source, Provenance::Piece);
    assert!((session.constants.v_avg - 166.2 / 39.98).abs() < 1e-9, "{}", session.constants.v_avg);
    assert!(session.notes.iter().any(|n| n.contains("166.2 m")), "{:?}", session.notes);
    // The twin's impeller still wins: it is calibrated.
    let model = session.crew_model(&ProcessSettings::default()).expect("model");
    assert_eq!(model.constants.v_avg_source, Provenance::Measured);

    let both = pair_manifest(&dir, "    model: Model(v_avg: 4.1),\n    piece: (distance_m: 166.2),\n");
    let err = Session::load(&both).unwrap_err().to_string();
    assert!(err.contains("piece") && err.contains("not both"), "{err}");
    let negative = pair_manifest(&dir, "    piece: (distance_m: -5.0),\n");
    let err = Session::load(&negative).unwrap_err().to_string();
    assert!(err.contains("distance_m") && err.contains("> 0"), "{err}");
    let fast = pair_manifest(&dir, "    piece: (distance_m: 2000.0),\n");
    let err = Session::load(&fast).unwrap_err().to_string();
    assert!(err.contains("50.0") && err.contains("m/s"), "{err}");
    let typo = pair_manifest(&dir, "    piece: (distance: 166.2),\n");
    let err = Session::load(&typo).unwrap_err().to_string();
    assert!(err.contains("distance"), "{err}");
}

#[test]
fn a_negative_speed_channel_is_ignored_with_a_note_naming_it() {
    let session = Session::load(&fixtures().join("sessions/m8+_20_gates/m8__20_gates_powerline.ron")).expect("fixture");
    assert_eq!(session.constants.v_avg_source, Provenance::Piece);
    let model = session.crew_model(&ProcessSettings::default()).expect("model");
    // The export's Speed reads −0.42 m/s: not a boat speed.
    assert_eq!(model.constants.v_avg_source, Provenance::Piece);
    let channel = model.speed_channel.as_ref().expect("a speed channel");
    assert!(channel.mean_mps < 0.0);
    let note = channel.note(&model.constants).expect("a note");
    assert!(note.contains("`boat_speed`") && note.contains("negative") && note.contains("piece"), "{note}");
    // The tilted accelerometer: its bias is found, with the pitch channel's cross-check.
    assert!(model.accel_bias.removed() && model.accel_bias.pitch_deg.is_some_and(|p| (p + 3.3).abs() < 0.01));
}
