//! Bad input: every case a clear error, never a panic or a silent result.

mod common;

use rowdyn_calibration::{
    bootstrap, calibrate, fit_parameters, solve, AffineResiduals, BootstrapSettings, Bounds, CalibrationError, CalibrationSettings,
    Interval, Objective, ParameterBounds, ParameterFitSettings, SolveStatus, SolverSettings, Weights,
};
use rowdyn_dynamics::{CrewModel, CrewStroke, ProcessSettings};
use rowdyn_twin::Twin;

#[test]
fn a_session_without_a_foot_force_channel_is_refused() {
    let twin = Twin::new(common::spec("lw2x_32")).expect("twin");
    let (recording, truth) = twin.record().expect("record");
    // The same recording without `r1_foot_fx`.
    let mut without = rowdyn_signal::Recording::new(recording.source.clone(), recording.sample_rate_hz, recording.time_s.clone());
    for (name, values) in recording.channels().filter(|(n, _)| n.to_string() != "r1_foot_fx") {
        without.insert(*name, values.to_vec()).expect("channel");
    }
    let mut constants = twin.constants.clone();
    constants.v_avg = truth.mean_speed_mps;
    let stroke = CrewStroke::from_recording(&twin.crew, &without, &ProcessSettings::default()).expect("stroke");
    let model = CrewModel::new(&twin.crew, &constants, stroke).expect("model");
    for settings in [CalibrationSettings::default().with_objective(Objective::Thesis), CalibrationSettings::default()] {
        let err = calibrate(&model, &settings).expect_err("no foot force");
        assert!(matches!(&err, CalibrationError::MissingFootForce { channel, .. } if channel.to_string() == "r1_foot_fx"), "{err:?}");
        assert!(err.to_string().contains("`r1_foot_fx`"), "{err}");
    }
    // A model whose second rower has no foot force.
    let (mut model, _) = common::model(common::spec("lw2x_32"));
    model.rowers[1].foot_n = None;
    let err = calibrate(&model, &CalibrationSettings::default().with_objective(Objective::Thesis)).expect_err("no foot force");
    assert!(err.to_string().contains("r2_foot_fx"), "{err}");
    let err = fit_parameters(&model, &ParameterFitSettings::default()).expect_err("no foot force");
    assert!(err.to_string().contains("r2_foot_fx"), "{err}");
}

#[test]
fn inverted_bounds_name_the_bound() {
    let (model, _) = common::model(common::spec("m1x_30"));
    let cases = [
        (Bounds { gain: Interval::new(1.2, 0.8), ..Bounds::default() }, "gain"),
        (Bounds { offset_n: Interval::new(100.0, -100.0), ..Bounds::default() }, "offset_n"),
        (Bounds { gain: Interval::new(f64::NAN, 1.2), ..Bounds::default() }, "gain"),
    ];
    for (bounds, name) in cases {
        for objective in [Objective::Thesis, Objective::LeastSquares] {
            let err = calibrate(&model, &CalibrationSettings { bounds, objective, ..Default::default() }).expect_err("bad bound");
            assert!(matches!(&err, CalibrationError::InvalidBound { name: n, .. } if n == name), "{err:?}");
            assert!(err.to_string().contains(&format!("`{name}`")), "{err}");
        }
    }
    let settings =
        ParameterFitSettings { bounds: ParameterBounds { drag_c1: Interval::new(10.0, 1.0), ..Default::default() }, ..Default::default() };
    let err = fit_parameters(&model, &settings).expect_err("bad parameter bound");
    assert!(err.to_string().contains("`drag_c1`"), "{err}");
}

#[test]
fn an_infeasible_program_reports_the_solver_status() {
    // The twin's sensors are off by 5–6 %: with the gains held within
    // [0.8, 0.801] and the offsets within ±1 N, no correction can bring a
    // return error under 1 mm. clarabel must say so, and so must we.
    let (model, _) = common::model(common::spec("lw2x_32"));
    for objective in [Objective::Thesis, Objective::LeastSquares] {
        let settings = CalibrationSettings {
            objective,
            bounds: Bounds { gain: Interval::new(0.8, 0.801), offset_n: Interval::new(-1.0, 1.0) },
            return_error_limit_m: Some(0.001),
            ..Default::default()
        };
        let err = calibrate(&model, &settings).expect_err("infeasible");
        match &err {
            CalibrationError::NotSolved { status, .. } => assert_eq!(*status, SolveStatus::PrimalInfeasible, "{err}"),
            other => panic!("expected NotSolved, got {other:?}"),
        }
        assert!(err.to_string().contains("PrimalInfeasible"), "{err}");
        // With room for the gains the same limit is met.
        let feasible = CalibrationSettings { return_error_limit_m: Some(0.001), objective, ..Default::default() };
        let c = calibrate(&model, &feasible).expect("feasible");
        assert!(c.return_error_m_after.iter().all(|r| r.abs() <= 0.001 + 1e-9), "{:?}", c.return_error_m_after);
    }
}

#[test]
fn the_lower_level_solve_reports_infeasibility_and_bad_shapes() {
    // One rower, three samples: r_acc = [g − 1, g − 1, o/100], r_ret = g + o/100 − 2.
    let map = AffineResiduals::new(
        vec![vec![1.0, 1.0, 0.0], vec![0.0, 0.0, 0.01]],
        vec![-1.0, -1.0, 0.0],
        vec![vec![1.0], vec![0.01]],
        vec![-2.0],
    )
    .expect("map");
    let ok = solve(std::slice::from_ref(&map), &CalibrationSettings::default().with_objective(Objective::Thesis)).expect("solvable");
    assert_eq!(ok.solver.status, SolveStatus::Solved);
    // |r_ret| ≤ 0.1 needs g + o/100 ≥ 1.9, impossible with g ≤ 1.2, o ≤ 10.
    let settings = CalibrationSettings {
        bounds: Bounds { offset_n: Interval::new(-10.0, 10.0), ..Bounds::default() },
        return_error_limit_m: Some(0.1),
        ..Default::default()
    };
    for objective in [Objective::Thesis, Objective::LeastSquares] {
        let err = solve(std::slice::from_ref(&map), &CalibrationSettings { objective, ..settings }).expect_err("infeasible");
        assert!(matches!(&err, CalibrationError::NotSolved { status, .. } if *status == SolveStatus::PrimalInfeasible), "{err:?}");
    }
    // Shapes and values.
    assert!(matches!(
        AffineResiduals::new(vec![vec![1.0, 2.0]], vec![0.0], vec![vec![1.0]], vec![0.0]),
        Err(CalibrationError::Dimension { .. })
    ));
    assert!(matches!(
        AffineResiduals::new(vec![vec![f64::NAN]], vec![0.0], vec![vec![1.0]], vec![0.0]),
        Err(CalibrationError::Dimension { .. })
    ));
    assert!(matches!(AffineResiduals::new(vec![], vec![0.0], vec![], vec![0.0]), Err(CalibrationError::Dimension { .. })));
    let odd = AffineResiduals::new(vec![vec![1.0]], vec![0.0], vec![vec![1.0]], vec![0.0]).expect("one parameter");
    assert!(matches!(
        solve(&[odd], &CalibrationSettings::default().with_objective(Objective::Thesis)),
        Err(CalibrationError::Dimension { .. })
    ));
    // A velocity weight without a velocity map.
    let err = solve(std::slice::from_ref(&map), &CalibrationSettings::default()).expect_err("no velocity map");
    assert!(err.to_string().contains("velocity"), "{err}");
    assert!(matches!(solve(&[], &CalibrationSettings::default().with_objective(Objective::Thesis)), Err(CalibrationError::NoSessions)));
}

#[test]
fn impossible_settings_name_the_setting() {
    let (model, _) = common::model(common::spec("m1x_30"));
    let cases = [
        (
            CalibrationSettings { weights: Weights { return_error: -1.0, ..Weights::default() }, ..Default::default() },
            "weights.return_error",
        ),
        (
            CalibrationSettings { weights: Weights { acceleration: Some(f64::NAN), ..Weights::default() }, ..Default::default() },
            "weights.acceleration",
        ),
        (CalibrationSettings { velocity_weight_s: Some(0.0), ..Default::default() }, "velocity_weight_s"),
        (CalibrationSettings { return_error_limit_m: Some(-0.1), ..Default::default() }, "return_error_limit_m"),
        (CalibrationSettings { offset_scale_n: 0.0, ..Default::default() }, "offset_scale_n"),
        (CalibrationSettings { solver: SolverSettings { tolerance: 0.0, max_iterations: 10 }, ..Default::default() }, "solver.tolerance"),
        (
            CalibrationSettings { solver: SolverSettings { tolerance: 1e-8, max_iterations: 0 }, ..Default::default() },
            "solver.max_iterations",
        ),
    ];
    for (settings, name) in cases {
        let err = calibrate(&model, &settings).expect_err(name);
        assert!(matches!(&err, CalibrationError::InvalidSetting { name: n, .. } if n == name), "{name}: {err:?}");
    }
    // An iteration limit too small to finish is an error naming the status.
    let err =
        calibrate(&model, &CalibrationSettings { solver: SolverSettings { tolerance: 1e-10, max_iterations: 2 }, ..Default::default() })
            .expect_err("iteration limit");
    assert!(err.to_string().contains("MaxIterations"), "{err}");
    let err = bootstrap(
        &[("m1x", &model)],
        &CalibrationSettings::default().with_objective(Objective::Thesis),
        &BootstrapSettings { resamples: 1, ..Default::default() },
    )
    .expect_err("one resample");
    assert!(err.to_string().contains("bootstrap.resamples"), "{err}");
    let err = bootstrap(
        &[("m1x", &model)],
        &CalibrationSettings::default().with_objective(Objective::Thesis),
        &BootstrapSettings { level: 1.0, ..Default::default() },
    )
    .expect_err("level");
    assert!(err.to_string().contains("bootstrap.level"), "{err}");
}
