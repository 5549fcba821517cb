//! The library refuses wrongly shaped input, naming the seat or field,
//! instead of answering wrongly.

use std::path::PathBuf;

use rowdyn::calibration::{CalibrationSettings, Objective};
use rowdyn::dynamics::{CrewModel, DynamicsError, FootCorrection, Method, RowerCorrection, RowerMotionMethod, Seat};
use rowdyn::rigging::{CrewChange, GridError, RiggingChange, RiggingError, RiggingModel};
use rowdyn::session::Session;

fn double() -> (Session, CrewModel) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/sessions/lw2x_32/lw2x_32.ron");
    let session = rowdyn::Session::open(&path, &Default::default()).expect("the shipped double loads");
    let model = session.model().expect("and models").clone();
    (session.loaded().clone(), model)
}

fn seat(n: usize) -> Seat {
    Seat::new(n).expect("a seat number")
}

#[test]
fn a_correction_for_one_rower_of_a_double_is_refused() {
    let (session, _) = double();
    let err = FootCorrection::for_crew(&session.crew, [RowerCorrection { seat: seat(1), gain: 0.99, offset_n: -43.5 }])
        .expect_err("seat 2 has no correction");
    assert!(err.to_string().contains("rower 2 (stroke)"), "{err}");
    let err = FootCorrection::from_gains_offsets(&session.crew, &[0.99], &[-43.5]).expect_err("one gain for two rowers");
    assert!(err.to_string().contains("one of each per rower"), "{err}");
}

#[test]
fn a_correction_for_another_crew_is_refused_by_the_model() {
    let (_, model) = double();
    let single = rowdyn::Session::open(
        &PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/sessions/m1x_30/m1x_30.ron"),
        &Default::default(),
    )
    .expect("single")
    .model()
    .expect("model")
    .clone();
    let err = model.evaluate(&FootCorrection::identity(&single.crew), rowdyn::dynamics::Variant::Measured).expect_err("not this crew");
    assert!(matches!(err, DynamicsError::CorrectionMismatch { .. }), "{err:?}");
    assert!(err.to_string().contains("seats [1]") && err.to_string().contains("seats [1, 2]"), "{err}");
}

#[test]
fn changes_for_seats_the_crew_lacks_are_refused() {
    let (_, model) = double();
    let rigging = RiggingModel::thesis(&model, &FootCorrection::identity(&model.crew)).expect("rigging");
    let three = CrewChange::every(&[seat(1), seat(2), seat(3)], RiggingChange { inboard_m: 0.01, ..RiggingChange::NONE });
    match rigging.evaluate(&three) {
        Err(RiggingError::UnknownSeat { seat: s, rowers: 2 }) => assert_eq!(s, seat(3)),
        other => panic!("three changes on a double must name seat 3, got {other:?}"),
    }
    // Per-rower calls take a seat and answer an error, not a panic, out of range.
    let err = rigging.rower_summary(seat(5), &RiggingChange::NONE).expect_err("no seat 5");
    assert!(err.to_string().contains("seat 5"), "{err}");
    let err = model.seat_motion(seat(5)).expect_err("no seat 5");
    assert!(matches!(err, DynamicsError::UnknownSeat { rowers: 2, .. }), "{err:?}");
    assert!(model.air_drag_n(seat(3)).is_err());
}

#[test]
fn missing_channels_are_typed() {
    let (session, mut model) = double();
    model.rowers[1].foot_n = None;
    let err = model
        .forces_motion(seat(2), &FootCorrection::identity(&session.crew), &model.stroke.boat_accel.clone())
        .expect_err("no foot force");
    match err {
        DynamicsError::MissingChannel { method, channel } => {
            assert_eq!(method, Method::RowerMotion(RowerMotionMethod::Forces));
            assert_eq!(channel.to_string(), "r2_foot_fx");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn grid_errors_are_typed_and_name_the_axis() {
    use rowdyn::rigging::{Axis, Grid, Param};
    let axis = Axis::new(seat(3), Param::Inboard, vec![0.0]);
    match Grid::new(vec![axis], &[seat(1), seat(2)], 10) {
        Err(GridError::UnknownSeat { axis, rowers: 2 }) => assert_eq!(axis.to_string(), "r3_inboard"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_default_calibration_is_the_command_lines() {
    // `rowdyn calibrate` on the shipped double: gains 0.9905 / 0.9466 (truth 0.99 / 0.947).
    let (session, model) = double();
    let settings = CalibrationSettings::default();
    assert_eq!(settings.objective, Objective::Balanced);
    let c = rowdyn::calibrate_session(&session, &model, &settings, None).expect("calibration");
    assert_eq!(c.objective_name, "balanced");
    let gains: Vec<f64> = c.rowers.iter().map(|r| r.gain).collect();
    assert!((gains[0] - 0.9905).abs() < 5e-4 && (gains[1] - 0.9466).abs() < 5e-4, "{gains:?}");
    // The thesis objective stays available by name, and differs on a crew boat.
    let thesis = rowdyn::calibrate_session(&session, &model, &settings.with_objective(Objective::Thesis), None).expect("thesis");
    assert_eq!(thesis.objective_name, "thesis");
    assert!((thesis.rowers[0].gain - gains[0]).abs() > 0.05);
}
