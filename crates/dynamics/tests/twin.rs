//! Twin experiments: a physically consistent synthetic crew, analysed by the model.

use std::path::PathBuf;

use rowdyn_dynamics::{
    rmse, Analysis, AnalysisOptions, CrewModel, CrewStroke, FootCorrection, HullMass, ProcessSettings, RowerMotionMethod, Variant,
};
use rowdyn_twin::{Noise, SensorError, Truth, Twin, TwinSpec};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/twins")).join(name)
}

/// A twin of `name` with its sensor errors and noise replaced.
fn twin(name: &str, noise: Noise, sensor: Option<SensorError>) -> Twin {
    let mut spec = TwinSpec::load(&fixture(name)).expect("fixture twin");
    spec.noise = noise;
    for r in &mut spec.rowers {
        r.sensor = sensor.unwrap_or_default();
    }
    Twin::new(spec).expect("valid twin")
}

fn model_of(twin: &Twin) -> (CrewModel, Truth) {
    let (recording, truth) = twin.record().expect("simulation");
    let mut constants = twin.constants.clone();
    constants.v_avg = truth.mean_speed_mps;
    let stroke = CrewStroke::from_recording(&twin.crew, &recording, &ProcessSettings::default()).expect("strokes");
    (CrewModel::new(&twin.crew, &constants, stroke).expect("model"), truth)
}

/// The truth resampled onto the averaged stroke's grid.
fn truth_on_grid(truth: &[f64], samples: usize) -> Vec<f64> {
    let n = truth.len();
    (0..samples)
        .map(|j| {
            let x = j as f64 * n as f64 / samples as f64;
            let k = x.floor() as usize;
            let f = x - k as f64;
            truth[k % n] * (1.0 - f) + truth[(k + 1) % n] * f
        })
        .collect()
}

#[test]
fn clean_twin_every_method_reproduces_the_boat() {
    for name in ["lw2x_32.ron", "m1x_30.ron", "w4x_34.ron", "m2-_36.ron"] {
        let twin = twin(name, Noise::default(), None);
        let (model, truth) = model_of(&twin);
        let measured = model.measured_boat_accel();
        let true_accel = truth_on_grid(&truth.boat_accel_mps2, model.samples());
        // The averaged measured stroke against the truth: the filter/averaging error.
        let pipeline_error = rmse(measured, &true_accel);
        let identity = FootCorrection::identity(&twin.crew);
        let f_foots = model.boat_accel_f_foots(&identity, HullMass::Hull).expect("f_foots");
        let m_sys = model.evaluate(&identity, Variant::Measured).expect("m_sys");
        let f_foots_error = rmse(&f_foots, &true_accel);
        let m_sys_error = rmse(&m_sys.boat_accel, &true_accel);
        println!("{name}: pipeline {pipeline_error:.4}, f_foots {f_foots_error:.4}, m_sys {m_sys_error:.4} m/s²");
        assert!(pipeline_error < 0.02, "{name}: filter/averaging error {pipeline_error}");
        assert!(f_foots_error < pipeline_error + 0.005, "{name}: f_foots {f_foots_error}");
        assert!(m_sys_error < pipeline_error + 0.005, "{name}: m_sys {m_sys_error}");
        for method in [RowerMotionMethod::Forces, RowerMotionMethod::System, RowerMotionMethod::Seat] {
            let motions = model.crew_motion(method, &identity, measured).expect("motion");
            for (i, m) in motions.iter().enumerate() {
                assert!(m.return_error_m().abs() < 0.01, "{name}: {method:?} rower {i}: return error {} m", m.return_error_m());
            }
        }
    }
}

#[test]
fn foot_force_error_grows_forces_return_error_and_f_foots_rmse() {
    let clean = twin("lw2x_32.ron", Noise::default(), None);
    let biased = twin("lw2x_32.ron", Noise::default(), Some(SensorError { foot_gain: 0.95, foot_offset_n: -40.0 }));
    let (clean_model, _) = model_of(&clean);
    let (biased_model, _) = model_of(&biased);
    let clean_run = Analysis::run(&clean_model, &AnalysisOptions::default());
    let biased_run = Analysis::run(&biased_model, &AnalysisOptions::default());
    let worst = |a: &Analysis| a.rower_motion.forces.return_error_m.as_ref().expect("forces").iter().fold(0.0f64, |m, e| m.max(e.abs()));
    assert!(worst(&biased_run) > 10.0 * worst(&clean_run).max(0.005), "{} vs {}", worst(&biased_run), worst(&clean_run));
    let f = |a: &Analysis| a.boat_accel.f_foots.rmse_mps2.expect("f_foots");
    assert!(f(&biased_run) > 2.0 * f(&clean_run), "{} vs {}", f(&biased_run), f(&clean_run));
    // Correcting with the true gains and offsets restores the clean model.
    let truth = FootCorrection::from_gains_offsets(&biased_model.crew, &[0.95; 2], &[-40.0; 2]).expect("a correction");
    let corrected = Analysis::run(
        &biased_model,
        &AnalysisOptions { correction: Some(truth), variant: Variant::Measured, ..AnalysisOptions::default() },
    );
    assert!((f(&corrected) - f(&clean_run)).abs() < 1e-6);
}

#[test]
fn periodic_steady_state_is_periodic_and_balances_drag() {
    let twin = twin("lw2x_32.ron", Noise::default(), None);
    let steady = twin.steady_state(1000).expect("steady state");
    assert!(steady.residual_mps < 1e-10);
    assert!(steady.iterations <= 10, "{} iterations", steady.iterations);
    // Over a periodic stroke the momentum gained equals the drag impulse: the mean acceleration is 0.
    let mean_accel = steady.accel[..1000].iter().sum::<f64>() / 1000.0;
    assert!(mean_accel.abs() < 1e-6, "{mean_accel}");
    assert!(steady.mean_speed_mps > 3.5 && steady.mean_speed_mps < 5.5);
}

#[test]
fn momentum_balance_of_the_m_sys_method_holds_to_rounding() {
    // (4.18): m_sys*·ẍ_b + Σ m_r*·ü_r = ΣF_blade,X − F_drag at every sample.
    let (model, _) = model_of(&twin("w4x_34.ron", Noise::default(), None));
    let id = FootCorrection::identity(&model.crew);
    let evaluation = model.evaluate(&id, Variant::Measured).expect("evaluate");
    let blade = model.total_blade_x();
    for (k, ((blade, drag), accel)) in blade.iter().zip(&model.drag_n).zip(&evaluation.boat_accel).enumerate() {
        let rowers: f64 = evaluation.motions.iter().zip(&model.masses.rower_star_kg).map(|(m, mass)| mass * m.accel_mps2[k]).sum();
        let lhs = model.masses.system_star_kg * accel + rowers;
        let rhs = blade - drag;
        assert!((lhs - rhs).abs() < 1e-9 * (1.0 + rhs.abs()), "sample {k}: {lhs} vs {rhs}");
    }
}

#[test]
fn the_system_method_of_a_single_reproduces_the_measured_boat_exactly() {
    // With one rower, (4.18) solved for her and fed back into (4.18) is an identity.
    let (model, _) = model_of(&twin("m1x_30.ron", Noise::default(), None));
    let id = FootCorrection::identity(&model.crew);
    let motions = model.crew_motion(RowerMotionMethod::System, &id, model.measured_boat_accel()).expect("system");
    let boat = model.boat_accel_m_sys(&motions);
    assert!(rmse(&boat, model.measured_boat_accel()) < 1e-12);
}

#[test]
fn modelled_variant_stays_close_to_measured_on_a_clean_twin() {
    let (model, _) = model_of(&twin("lw2x_32.ron", Noise::default(), None));
    let id = FootCorrection::identity(&model.crew);
    let measured = model.evaluate(&id, Variant::Measured).expect("measured");
    let modelled = model.evaluate(&id, Variant::Modelled).expect("modelled");
    assert!(rmse(&measured.boat_accel, &modelled.boat_accel) < 0.01);
    for m in &modelled.motions {
        assert!(m.return_error_m().abs() < 0.01, "{}", m.return_error_m());
    }
}

#[test]
fn boat_velocity_position_and_system_centre_of_mass() {
    let (model, truth) = model_of(&twin("lw2x_32.ron", Noise::default(), None));
    let id = FootCorrection::identity(&model.crew);
    let evaluation = model.evaluate(&id, Variant::Measured).expect("evaluate");
    let velocity = model.boat_velocity(&evaluation.boat_accel);
    assert_eq!(velocity.len(), model.samples() + 1);
    let mean = velocity[..model.samples()].iter().sum::<f64>() / model.samples() as f64;
    assert!((mean - truth.mean_speed_mps).abs() < 0.01, "{mean} vs {}", truth.mean_speed_mps);
    // A periodic stroke ends at the speed it started with.
    assert!((velocity[model.samples()] - velocity[0]).abs() < 0.01);
    let position = model.boat_position(&velocity);
    let period = model.stroke.period_s();
    assert!((position[model.samples()] - mean * period).abs() < 0.02);
    // The system's centre of mass moves almost uniformly: its spread about a
    // straight line is far smaller than the hull's.
    let system = model.system_position(&position, &evaluation.motions);
    let wobble = |x: &[f64]| {
        let n = x.len() - 1;
        (0..=n).map(|k| (x[k] - x[0] - (x[n] - x[0]) * k as f64 / n as f64).abs()).fold(0.0f64, f64::max)
    };
    assert!(wobble(&system) < 0.5 * wobble(&position), "{} vs {}", wobble(&system), wobble(&position));
}

#[test]
fn rower_air_drag_slows_the_boat_or_the_rowers() {
    let (mut model, _) = model_of(&twin("lw2x_32.ron", Noise::default(), None));
    let id = FootCorrection::identity(&model.crew);
    let measured = model.measured_boat_accel().to_vec();
    let seat_still = model.crew_motion(RowerMotionMethod::Seat, &id, &measured).expect("seat");
    let forces_still = model.crew_motion(RowerMotionMethod::Forces, &id, &measured).expect("forces");
    let still = model.boat_accel_m_sys(&seat_still);
    model.constants.air_drag = true;
    let windy = model.boat_accel_m_sys(&seat_still);
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    // With the rowers' motion given (seat), the air drag slows the boat:
    // ½·1.225·0.2·(~4.5 m/s)²·(0.97 + 0.86) ≈ 4.5 N over m_sys* ≈ 154 kg.
    let loss = mean(&still) - mean(&windy);
    assert!(loss > 0.015 && loss < 0.05, "{loss}");
    // With the foot forces given (forces), the same drag pushes the rowers
    // back instead: each drifts towards the stern over the stroke.
    let forces_windy = model.crew_motion(RowerMotionMethod::Forces, &id, &measured).expect("forces");
    for (a, b) in forces_still.iter().zip(&forces_windy) {
        assert!(b.return_error_m() < a.return_error_m() - 0.01, "{} vs {}", b.return_error_m(), a.return_error_m());
    }
}

#[test]
fn smart_compensation_descends_over_the_stroke_and_stays_affine() {
    let (mut model, _) = model_of(&twin("lw2x_32.ron", Noise::default(), None));
    let c = FootCorrection::from_gains_offsets(&model.crew, &[0.9, 1.1], &[-20.0, 30.0]).expect("a correction");
    let m = model.samples();
    // Constant: g·F + o everywhere.
    assert!((model.corrected_foot(&c.rowers()[0], m / 2, 400.0) - (0.9 * 400.0 - 20.0)).abs() < 1e-12);
    model.correction_profile = rowdyn_dynamics::CorrectionProfile::Descending;
    // Descending: the full correction at the catch, half of it half-way, none at the end.
    assert!((model.corrected_foot(&c.rowers()[0], 0, 400.0) - (0.9 * 400.0 - 20.0)).abs() < 1e-12);
    let w = 1.0 - (m / 2) as f64 / m as f64;
    assert!((model.corrected_foot(&c.rowers()[0], m / 2, 400.0) - (400.0 + w * ((0.9 - 1.0) * 400.0 - 20.0))).abs() < 1e-9);
    // Affine in the parameters: f(p) − f(0) is linear.
    let eval = |p: &[f64]| {
        model
            .evaluate(&FootCorrection::from_parameters(&model.crew, p).expect("2N parameters"), Variant::Measured)
            .expect("evaluate")
            .boat_accel
    };
    let zero = eval(&[0.0, 0.0, 0.0, 0.0]);
    let a = eval(&[0.9, -20.0, 1.1, 30.0]);
    let b = eval(&[1.8, -40.0, 2.2, 60.0]);
    for k in 0..m {
        assert!(((b[k] - zero[k]) - 2.0 * (a[k] - zero[k])).abs() < 1e-9);
    }
}
