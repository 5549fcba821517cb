//! Impossible crews and missing channels give one clear error each.

use std::path::PathBuf;

use rowdyn_dynamics::{CrewModel, CrewStroke, FootCorrection, ProcessSettings, RowerMotionMethod};
use rowdyn_twin::{Noise, Twin, TwinSpec};

/// A channel by its canonical name.
fn ch(name: &str) -> rowdyn_signal::Channel {
    name.parse().expect("a canonical channel name")
}

fn spec() -> TwinSpec {
    let path = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/twins/lw2x_32.ron"));
    let mut spec = TwinSpec::load(&path).expect("fixture");
    spec.noise = Noise::default();
    spec
}

fn message(result: Result<Twin, rowdyn_twin::TwinError>) -> String {
    match result {
        Ok(_) => panic!("an impossible crew was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn zero_rowers_is_an_error() {
    let mut s = spec();
    s.rowers.clear();
    let m = message(Twin::new(s));
    assert!(m.contains("rowers") && m.contains("at least one rower"), "{m}");
}

#[test]
fn an_oar_shorter_than_its_inboard_is_an_error() {
    let mut s = spec();
    s.rowers[1].inboard_m = 3.0;
    let m = message(Twin::new(s));
    assert!(m.contains("rower 2") && m.contains("inboard_m") && m.contains("shorter than the oar"), "{m}");
}

#[test]
fn non_positive_masses_are_errors() {
    let mut s = spec();
    s.rowers[0].mass_kg = 0.0;
    let m = message(Twin::new(s));
    assert!(m.contains("rower 1") && m.contains("mass_kg") && m.contains("> 0"), "{m}");
    let mut s = spec();
    s.boat_mass_kg = -27.0;
    let m = message(Twin::new(s));
    assert!(m.contains("boat") && m.contains("`mass_kg` = -27"), "{m}");
}

#[test]
fn wrong_rower_count_for_the_class_is_an_error() {
    let mut s = spec();
    s.class = "4x".to_owned();
    let m = message(Twin::new(s));
    assert!(m.contains("2 rowers") && m.contains("needs 4"), "{m}");
}

#[test]
fn unknown_boat_class_is_an_error() {
    let mut s = spec();
    s.class = "3x".to_owned();
    let m = message(Twin::new(s));
    assert!(m.contains("unknown boat class `3x`"), "{m}");
}

#[test]
fn a_method_that_needs_a_missing_channel_says_which() {
    let twin = Twin::new(spec()).expect("twin");
    let (mut recording, truth) = twin.record().expect("record");
    recording.remove(&ch("r2_seat_pos"));
    recording.remove(&ch("r1_foot_fx"));
    let mut constants = twin.constants.clone();
    constants.v_avg = truth.mean_speed_mps;
    let stroke = CrewStroke::from_recording(&twin.crew, &recording, &ProcessSettings::default()).expect("strokes");
    let model = CrewModel::new(&twin.crew, &constants, stroke).expect("model");
    let id = FootCorrection::identity(&model.crew);
    let accel = model.measured_boat_accel().to_vec();
    let seat = model.crew_motion(RowerMotionMethod::Seat, &id, &accel).expect_err("seat without seat_pos");
    assert!(seat.to_string().contains("`seat` needs channel `r2_seat_pos`"), "{seat}");
    let forces = model.crew_motion(RowerMotionMethod::Forces, &id, &accel).expect_err("forces without foot");
    assert!(forces.to_string().contains("`forces` needs channel `r1_foot_fx`"), "{forces}");
    let f_foots = model.boat_accel_f_foots(&id, rowdyn_dynamics::HullMass::Hull).expect_err("f_foots without foot");
    assert!(f_foots.to_string().contains("`f_foots` needs channel `r1_foot_fx`"), "{f_foots}");
    // The handle method needs nothing but the gates, and the analysis reports the rest as skipped.
    assert!(model.crew_motion(RowerMotionMethod::Handle, &id, &accel).is_ok());
    let analysis = rowdyn_dynamics::Analysis::run(&model, &Default::default());
    assert!(analysis.rower_motion.seat.skipped.as_deref().is_some_and(|r| r.contains("r2_seat_pos")));
    assert_eq!(analysis.boat_accel.m_sys.rower_motion, Some("handle"));
}
