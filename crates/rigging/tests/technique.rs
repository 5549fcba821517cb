#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs)]
//! Technique what-ifs (issue 14): CatchShift and the crew's mean shape, on
//! the w4x_sync twin whose bow is 30 ms and two 15 ms late.
mod common;

use std::path::Path;

use common::{model, seat};
use rowdyn_dynamics::{CrewModel, FootCorrection, Seat, Synchrony};
use rowdyn_rigging::{
    run_sweep, technique_what_ifs, Axis, CrewChange, Grid, Infeasible, Mode, Param, RiggingChange, RiggingError, RiggingModel,
    RiggingOptions,
};
use rowdyn_twin::{Twin, TwinSpec};

const MODES: [Mode; 3] = [Mode::ForceConstrained, Mode::PowerConstrained, Mode::PeriodicDrag];

fn sync_crew() -> (CrewModel, FootCorrection) {
    let crew = model("w4x_sync", "w4x_sync.ron");
    // The twin's true foot-force correction (fixtures/twins/w4x_sync.ron).
    let corr = FootCorrection::from_gains_offsets(&crew.crew, &[0.98, 1.02, 0.97, 0.95], &[-20.0, -30.0, -15.0, -40.0]).unwrap();
    (crew, corr)
}

fn rigging(crew: &CrewModel, corr: &FootCorrection, mode: Mode) -> RiggingModel {
    RiggingModel::with_options(crew, corr, RiggingOptions { mode, ..RiggingOptions::default() }).unwrap()
}

fn shift(pairs: &[(usize, f64)]) -> CrewChange {
    pairs.iter().fold(CrewChange::none(), |c, (s, ms)| c.with(seat(*s), RiggingChange { catch_shift_ms: *ms, ..RiggingChange::NONE }))
}

fn twin_spec() -> TwinSpec {
    TwinSpec::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/twins/w4x_sync.ron")).unwrap()
}

#[test]
fn a_catch_shift_of_zero_is_the_baseline_bit_for_bit() {
    let (crew, corr) = sync_crew();
    for mode in MODES {
        let rig = rigging(&crew, &corr, mode);
        let none = rig.evaluate(&CrewChange::none()).unwrap();
        let zero = rig.evaluate(&shift(&[(1, 0.0), (2, 0.0), (3, -0.0), (4, 0.0)])).unwrap();
        assert_eq!(none, zero, "{mode:?}");
        assert!(zero.rowers.iter().all(|r| r.body_shift_x_n.is_empty()));
    }
}

#[test]
fn a_shift_keeps_her_work_and_moves_her_stroke() {
    let (crew, corr) = sync_crew();
    for mode in MODES {
        let rig = rigging(&crew, &corr, mode);
        let base = rig.evaluate(&CrewChange::none()).unwrap();
        let moved = rig.evaluate(&shift(&[(1, -23.7)])).unwrap();
        let (b, m) = (&base.rowers[0], &moved.rowers[0]);
        assert!((m.work_j - b.work_j).abs() <= 1e-12 * b.work_j.abs(), "{mode:?}: {} vs {}", m.work_j, b.work_j);
        // Her moved power still integrates to her work (the delay keeps the period's mean).
        let dt = crew.dt_s();
        let integral: f64 = m.handle_power_w.iter().sum::<f64>() * dt;
        assert!((integral - b.work_j).abs() < 1e-9 * b.work_j.abs(), "{integral} vs {}", b.work_j);
        // Her catch moved 23.7 ms earlier: the angle's minimum is earlier by about that.
        let argmin = |x: &[f64]| (0..x.len()).min_by(|&i, &j| x[i].total_cmp(&x[j])).unwrap() as f64;
        let moved_ms = (argmin(&m.angle_rad) - argmin(&b.angle_rad)) * dt * 1000.0;
        assert!((moved_ms + 23.7).abs() <= dt * 1000.0, "{moved_ms}");
        // The others are untouched.
        assert_eq!(base.rowers[1], moved.rowers[1]);
    }
}

#[test]
fn moving_the_whole_crew_in_time_changes_nothing_in_periodic_drag() {
    // A periodic steady state does not know when the stroke starts.
    let (crew, corr) = sync_crew();
    let rig = rigging(&crew, &corr, Mode::PeriodicDrag);
    let base = rig.evaluate(&CrewChange::none()).unwrap().mean_speed_mps;
    let all = rig.evaluate(&shift(&[(1, 17.3), (2, 17.3), (3, 17.3), (4, 17.3)])).unwrap().mean_speed_mps;
    assert!((all - base).abs() < 1e-6, "{all} vs {base}");
}

/// The twin's own mean speed with the listed rowers' `timing_s` set to the stroke seat's.
fn twin_in_time(seats: &[usize]) -> (f64, f64) {
    let spec = twin_spec();
    let before = Twin::new(spec.clone()).unwrap().steady_state(1000).unwrap().mean_speed_mps;
    let mut after = spec;
    for r in &mut after.rowers {
        if seats.contains(&r.seat.number()) {
            r.stroke.timing_s = 0.0;
        }
    }
    (before, Twin::new(after).unwrap().steady_state(1000).unwrap().mean_speed_mps)
}

#[test]
fn in_periodic_drag_being_in_time_costs_nothing_and_matches_the_twin() {
    // What the twin shows: in a surge model the mean drag is fixed by the
    // crew's impulse, so timing only changes the speed's fluctuation over the
    // stroke (v̄² = F̄/C1 − var v); putting a 15 or 30 ms late rower in time
    // moves the mean speed by hundredths of a mm/s, and the twin's own
    // physics, re-simulated with her offset removed, agrees.
    let (crew, corr) = sync_crew();
    let rig = rigging(&crew, &corr, Mode::PeriodicDrag);
    let sync = Synchrony::of(&crew.stroke, &crew.crew);
    let offsets: Vec<(Seat, f64)> = sync.seats.iter().map(|s| (s.seat, s.catch_ms.unwrap().mean)).collect();
    let what = technique_what_ifs(&rig, &offsets).unwrap();
    for (name, seats) in [("seat 1 in time", vec![1]), ("seat 2 in time", vec![2]), ("all in time", vec![1, 2, 3])] {
        let row = what.rows.iter().find(|r| r.name == name).unwrap();
        let gain = row.speed_gain_mps.unwrap();
        let (before, after) = twin_in_time(&seats);
        let truth = after - before;
        eprintln!("{name}: model {:+.4} mm/s, twin {:+.4} mm/s", gain * 1e3, truth * 1e3);
        assert!(gain > -1e-4, "{name}: in time costs {gain} m/s");
        assert!((gain - truth).abs() < 5e-5, "{name}: model {gain} vs twin {truth} m/s");
        assert!(row.work_j.as_ref().unwrap().iter().zip(rig.baseline_work_j()).all(|(a, b)| (a - b).abs() < 1e-9 * b.abs()));
    }
}

#[test]
fn rowing_her_own_shape_is_the_baseline_and_the_mean_shape_keeps_her_work() {
    let (crew, corr) = sync_crew();
    for mode in MODES {
        let rig = rigging(&crew, &corr, mode);
        let base = rig.evaluate(&CrewChange::none()).unwrap();
        let own = rig.rower_shape(seat(3)).unwrap();
        let same = rig.with_shape(seat(3), &own).unwrap().evaluate(&CrewChange::none()).unwrap();
        // Near the finish the arc turns while the force falls, which a force
        // against the arc cannot hold exactly: a few newtons on two samples.
        assert!((same.mean_speed_mps - base.mean_speed_mps).abs() < 5e-4, "{mode:?}: {} vs {}", same.mean_speed_mps, base.mean_speed_mps);
        let mean = rig.crew_mean_shape().unwrap();
        let other = rig.with_shape(seat(3), &mean).unwrap().evaluate(&CrewChange::none()).unwrap();
        let (w, w0) = (other.rowers[2].work_j, rig.baseline_work_j()[2]);
        assert!((w - w0).abs() < 1e-9 * w0, "{mode:?}: {w} vs {w0}");
        // Seat 3 rows back-loaded, the mean is front-loaded: a real change,
        // much larger than rowing her own shape through the interpolation.
        let (own_change, mean_change) = (same.mean_speed_mps - base.mean_speed_mps, other.mean_speed_mps - base.mean_speed_mps);
        eprintln!("{mode:?}: own shape {:+.4} mm/s, mean shape {:+.4} mm/s", own_change * 1e3, mean_change * 1e3);
        assert!(mean_change.abs() > 5.0 * own_change.abs(), "{mode:?}");
    }
}

#[test]
fn a_shift_past_the_period_is_a_named_infeasible_row() {
    let (crew, corr) = sync_crew();
    let rig = rigging(&crew, &corr, Mode::PeriodicDrag);
    let (lo, hi) = rig.catch_shift_limits_ms(seat(2)).unwrap();
    assert!(lo < -500.0 && hi > 500.0, "{lo} {hi}");
    let err = rig.evaluate(&shift(&[(2, hi + 1.0)])).unwrap_err();
    assert!(matches!(err, RiggingError::Infeasible(Infeasible::DrivePastPeriod { .. })), "{err}");
    let text = err.to_string();
    assert!(text.contains("rower 2") && text.contains("past the stroke"), "{text}");
    assert!(rig.evaluate(&shift(&[(2, lo - 1.0)])).is_err());
    assert!(rig.evaluate(&shift(&[(2, f64::NAN)])).unwrap_err().to_string().contains("catch_shift_ms"));
    // In a sweep the row keeps its place, named.
    let grid =
        Grid::new(vec![Axis { seat: seat(2), param: Param::CatchShift, values: vec![-15.0, 0.0, hi + 1.0] }], &rig.seats(), 10).unwrap();
    let mut csv = Vec::new();
    let summary = run_sweep(&rig, &grid, 1, &mut csv).unwrap();
    let text = String::from_utf8(csv).unwrap();
    assert!(text.starts_with("r2_catch_shift_ms,feasible,mean_speed_mps"), "{text}");
    assert_eq!((summary.configurations, summary.feasible), (3, 2));
    assert!(text.lines().nth(3).unwrap().contains("false") && text.contains("past the stroke"), "{text}");
}

#[test]
fn a_sweep_over_catch_shifts_agrees_with_evaluate_in_every_mode() {
    let (crew, corr) = sync_crew();
    for mode in MODES {
        let rig = rigging(&crew, &corr, mode);
        let values = vec![-30.0, -12.5, 0.0, 20.0];
        let grid = Grid::new(
            vec![
                Axis { seat: seat(1), param: Param::CatchShift, values: values.clone() },
                Axis { seat: seat(1), param: Param::Inboard, values: vec![0.0, 0.02] },
                Axis { seat: seat(2), param: Param::CatchShift, values },
            ],
            &rig.seats(),
            100,
        )
        .unwrap();
        let mut csv = Vec::new();
        run_sweep(&rig, &grid, 1, &mut csv).unwrap();
        let text = String::from_utf8(csv).unwrap();
        for (k, line) in text.lines().skip(1).enumerate() {
            let cells: Vec<&str> = line.split(',').collect();
            let change = grid.change(&grid.values(k as u64));
            let direct = rig.evaluate(&change).unwrap().mean_speed_mps;
            let swept: f64 = cells[4].parse().unwrap();
            assert!((swept - direct).abs() < 1e-9, "{mode:?} row {k}: {swept} vs {direct}");
        }
    }
}
