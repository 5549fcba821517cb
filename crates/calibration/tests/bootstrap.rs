//! Bootstrap confidence intervals: seeded, parallel, around the estimate.

mod common;

use rowdyn_calibration::{bootstrap, quantile, resampled_model, BootstrapSettings, CalibrationSettings, Objective};

#[test]
fn resampling_every_stroke_once_reproduces_the_model() {
    let (model, _) = common::model(common::spec("lw2x_32"));
    let again = resampled_model(&model, &model.stroke.strokes.kept).expect("resample");
    assert_eq!(again.samples(), model.samples());
    for (a, b) in again.measured_boat_accel().iter().zip(model.measured_boat_accel()) {
        assert!((a - b).abs() < 1e-12);
    }
    for (ra, rb) in again.rowers.iter().zip(&model.rowers) {
        for (a, b) in ra.handle_x_n.iter().zip(&rb.handle_x_n) {
            assert!((a - b).abs() < 1e-9);
        }
    }
}

#[test]
fn intervals_are_seeded_and_contain_the_estimate() {
    let (model, truth) = common::model(common::spec("lw2x_32"));
    let sessions = [("lw2x_32", &model)];
    let boot = BootstrapSettings { resamples: 200, seed: 7, level: 0.95 };
    let balanced = bootstrap(&sessions, &CalibrationSettings::default(), &boot).expect("bootstrap");
    let summary = balanced.bootstrap.as_ref().expect("summary");
    println!(
        "balanced: {} resamples in {:.3} s ({} threads), {} failed",
        summary.resamples,
        summary.seconds,
        rayon::current_num_threads(),
        summary.failed
    );
    assert_eq!(summary.failed, 0);
    assert!(balanced.sessions.is_none(), "single session: no `sessions` key");
    for (r, (g, o)) in balanced.rowers.iter().zip(truth.foot_gain.iter().zip(&truth.foot_offset_n)) {
        let (gi, oi) = (r.gain_ci.expect("gain interval"), r.offset_n_ci.expect("offset interval"));
        println!(
            "  seat {}: gain {:.4} [{:.4}, {:.4}] (true {g}), offset {:.2} [{:.2}, {:.2}] N (true {o})",
            r.seat, r.gain, gi[0], gi[1], r.offset_n, oi[0], oi[1]
        );
        assert!(gi[0] < gi[1] && oi[0] < oi[1]);
        assert!(gi[0] <= r.gain && r.gain <= gi[1], "gain outside its interval");
        assert!(oi[0] <= r.offset_n && r.offset_n <= oi[1], "offset outside its interval");
        assert!(gi[1] - gi[0] < 0.05, "gain interval {gi:?}");
    }
    // Same seed, same intervals; another seed, other intervals.
    let again = bootstrap(&sessions, &CalibrationSettings::default(), &boot).expect("bootstrap");
    assert_eq!(again.rowers, balanced.rowers);
    let other = bootstrap(&sessions, &CalibrationSettings::default(), &BootstrapSettings { seed: 8, ..boot }).expect("bootstrap");
    assert_ne!(other.rowers, balanced.rowers);
    // The thesis objective alone cannot split the double's correction: its
    // intervals are several times wider (the identifiability problem, seen
    // from the data).
    let thesis = bootstrap(
        &sessions,
        &CalibrationSettings::default().with_objective(Objective::Thesis),
        &BootstrapSettings { resamples: 100, ..boot },
    )
    .expect("bootstrap");
    let width =
        |c: &rowdyn_calibration::Calibration| c.rowers.iter().map(|r| r.gain_ci.map(|i| i[1] - i[0]).unwrap_or(0.0)).fold(0.0, f64::max);
    println!("widest gain interval: thesis {:.4}, balanced {:.4}", width(&thesis), width(&balanced));
    assert!(width(&thesis) > 3.0 * width(&balanced));
}

#[test]
fn joint_bootstrap_resamples_every_session() {
    let (a, _) = common::model(common::at_rate(common::spec("m2-_36"), 32.0, 1));
    let (b, truth) = common::model(common::at_rate(common::spec("m2-_36"), 36.0, 2));
    let result =
        bootstrap(&[("a", &a), ("b", &b)], &CalibrationSettings::default(), &BootstrapSettings { resamples: 60, seed: 3, level: 0.9 })
            .expect("bootstrap");
    assert_eq!(result.sessions.as_ref().map(Vec::len), Some(2));
    let summary = result.bootstrap.as_ref().expect("summary");
    assert!((summary.level - 0.9).abs() < 1e-15);
    assert_eq!(summary.gain_std.len(), 2);
    for (r, g) in result.rowers.iter().zip(&truth.foot_gain) {
        let i = r.gain_ci.expect("interval");
        println!("seat {}: gain {:.4} [{:.4}, {:.4}], true {g}", r.seat, r.gain, i[0], i[1]);
    }
}

#[test]
fn quantiles_interpolate_like_numpy() {
    let v = [1.0, 2.0, 3.0, 4.0];
    assert!((quantile(&v, 0.5) - 2.5).abs() < 1e-15);
    assert!((quantile(&v, 0.025) - 1.075).abs() < 1e-12);
    assert!((quantile(&v, 1.0) - 4.0).abs() < 1e-15);
    assert!(quantile(&[], 0.5).is_nan());
}

/// A stop flag set by another thread ends the bootstrap within a resample's
/// time with `Stopped` (no partial intervals).
#[test]
fn a_stop_flag_ends_the_bootstrap_early() {
    use std::sync::atomic::{AtomicBool, Ordering};
    let (model, _) = common::model(common::spec("lw2x_32"));
    let sessions = [("lw2x_32", &model)];
    let boot = BootstrapSettings { resamples: 100_000, seed: 7, level: 0.95 };
    let stop = AtomicBool::new(false);
    let started = std::time::Instant::now();
    let result = std::thread::scope(|scope| {
        scope.spawn(|| {
            std::thread::sleep(std::time::Duration::from_millis(300));
            stop.store(true, Ordering::Relaxed);
        });
        rowdyn_calibration::bootstrap_until(&sessions, &CalibrationSettings::default(), &boot, &|_| {}, &stop)
    });
    match result {
        Err(rowdyn_calibration::CalibrationError::Stopped { done, resamples }) => assert!(done < resamples, "{done} of {resamples}"),
        other => panic!("{:?}", other.map(|c| c.rowers.len())),
    }
    assert!(started.elapsed().as_secs_f64() < 5.0, "{:?}", started.elapsed());
}
