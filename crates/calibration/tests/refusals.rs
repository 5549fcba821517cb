//! What the calibration refuses rather than answer with a degenerate
//! interval: repeated sessions, parameters nothing depends on,
//! solver failures without their session and cause.

mod common;

use rowdyn_calibration::{calibrate, calibrate_joint, Bounds, CalibrationError, CalibrationSettings, Interval};

#[test]
fn a_solver_failure_names_the_session_its_data_and_the_cause() {
    let (model, _) = common::model(common::spec("lw2x_32"));
    let settings = CalibrationSettings {
        bounds: Bounds { gain: Interval::new(0.8, 0.801), offset_n: Interval::new(-1.0, 1.0) },
        return_error_limit_m: Some(0.001),
        ..Default::default()
    };
    let err = calibrate_joint(&[("practice", &model)], &settings).expect_err("infeasible");
    assert!(matches!(&err, CalibrationError::NotSolved { status, .. } if status.to_string() == "PrimalInfeasible"), "{err:?}");
    let msg = err.to_string();
    assert!(msg.contains("`practice`") && msg.contains("bounds too narrow"), "{msg}");
    // `calibrate` (one session) says it too.
    assert!(calibrate(&model, &settings).expect_err("infeasible").to_string().contains("constraints"));
}

#[test]
fn the_same_session_twice_is_refused() {
    let (model, _) = common::model(common::spec("m1x_30"));
    let err = calibrate_joint(&[("a", &model), ("b", &model)], &CalibrationSettings::default()).expect_err("duplicate");
    assert!(matches!(err, CalibrationError::DuplicateSession { .. }), "{err:?}");
    assert!(err.to_string().contains("`a` and `b`"), "{err}");
}

#[test]
fn a_parameter_no_residual_depends_on_is_refused() {
    let (mut model, _) = common::model(common::spec("m1x_30"));
    // A foot force that is zero over the whole averaged stroke.
    if let Some(foot) = model.rowers[0].foot_n.as_mut() {
        foot.iter_mut().for_each(|f| *f = 0.0);
    }
    let err = calibrate(&model, &CalibrationSettings::default()).expect_err("gain of nothing");
    assert!(matches!(&err, CalibrationError::Unidentifiable { .. }), "{err:?}");
    assert!(err.to_string().contains("the gain of rower 1"), "{err}");
}

#[test]
fn one_rowers_faulty_gate_force_is_named_before_any_healthy_gain_moves() {
    // Rower 4's gate force ×2.5 (a wrong calibration constant): solving
    // would move the other seven rowers' gains to absorb her excess work.
    let twin = rowdyn_twin::Twin::new(common::spec("m8+_36")).expect("twin");
    let (mut recording, truth) = twin.record().expect("record");
    for name in ["r4_port_gate_fx", "r4_port_gate_fy"] {
        let channel: rowdyn_signal::Channel = name.parse().expect("channel");
        recording.channel_mut(&channel).expect("gate force").iter_mut().for_each(|v| *v *= 2.5);
    }
    let mut constants = twin.constants.clone();
    constants.v_avg = truth.mean_speed_mps;
    constants.v_avg_source = rowdyn_dynamics::Provenance::Manifest;
    let settings = rowdyn_dynamics::ProcessSettings::default();
    let stroke = rowdyn_dynamics::CrewStroke::from_recording(&twin.crew, &recording, &settings).expect("stroke");
    let model = rowdyn_dynamics::CrewModel::new(&twin.crew, &constants, stroke).expect("model");
    let err = calibrate_joint(&[("eight", &model)], &CalibrationSettings::default()).expect_err("a faulty gate force");
    assert!(matches!(&err, CalibrationError::SensorFault { .. }), "{err:?}");
    let message = err.to_string();
    for part in ["`eight`", "rower 4", "a sensor fault comes first", "handle work"] {
        assert!(message.contains(part), "{message} lacks {part}");
    }
    // The same crew without the fault calibrates, its gains near the truth and unflagged.
    let (model, truth) = common::model(common::spec("m8+_36"));
    let result = calibrate_joint(&[("eight", &model)], &CalibrationSettings::default()).expect("a healthy crew");
    assert!(result.warnings.is_empty(), "{:?}", result.warnings);
    for (rower, gain) in result.rowers.iter().zip(&truth.foot_gain) {
        assert!((rower.gain - gain).abs() < 0.05, "seat {}: {} against {gain}", rower.seat, rower.gain);
    }
}

#[test]
fn gains_far_from_one_for_most_of_the_crew_are_flagged() {
    // Every foot sensor 15 % low: a common cause the result must not hide.
    let mut spec = common::spec("w4x_34");
    for rower in &mut spec.rowers {
        rower.sensor.foot_gain = 1.15;
    }
    let (model, _) = common::model(spec);
    let result = calibrate_joint(&[("quad", &model)], &CalibrationSettings::default()).expect("solved");
    assert_eq!(result.warnings.len(), 1, "{:?}", result.rowers);
    assert!(result.warnings[0].contains("4 of 4 gains") && result.warnings[0].contains("common cause"), "{:?}", result.warnings);
}
