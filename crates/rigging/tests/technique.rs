#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs)]
//! Technique what-ifs: CatchShift and the crew's mean shape, on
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
    let grid = Grid::new(vec![Axis::new(seat(2), Param::CatchShift, vec![-15.0, 0.0, hi + 1.0])], &rig.seats(), 10).unwrap();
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
                Axis::new(seat(1), Param::CatchShift, values.clone()),
                Axis::new(seat(1), Param::Inboard, vec![0.0, 0.02]),
                Axis::new(seat(2), Param::CatchShift, values),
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
            assert!((swept - direct).abs() <= 5e-7, "{mode:?} row {k}: {swept} vs {direct}");
            // the CSV's 6 decimals
        }
    }
}

/// The twin's catch offsets as `analyze` measures them (ms, + = later than the stroke seat).
fn measured_offsets(crew: &CrewModel) -> Vec<(Seat, f64)> {
    Synchrony::of(&crew.stroke, &crew.crew).seats.iter().map(|s| (s.seat, s.catch_ms.unwrap().mean)).collect()
}

#[test]
fn a_catch_shift_of_zero_is_the_baseline_bit_for_bit_in_hydrodynamic_mode() {
    let (crew, corr) = sync_crew();
    let rig = rigging(&crew, &corr, Mode::Hydrodynamic);
    let none = rig.evaluate(&CrewChange::none()).unwrap();
    let zero = rig.evaluate(&shift(&[(1, 0.0), (2, 0.0), (3, -0.0), (4, 0.0)])).unwrap();
    assert_eq!(none, zero);
    let hydro = rig.hydro().unwrap();
    let changes = vec![RiggingChange { catch_shift_ms: 0.0, ..RiggingChange::NONE }; 4];
    assert_eq!(hydro.summary(&changes, None).unwrap(), hydro.summary(&[RiggingChange::NONE; 4], None).unwrap());
}

#[test]
fn in_hydrodynamic_mode_a_shift_moves_her_stroke_keeps_her_work_and_closes_the_audit() {
    let (crew, corr) = sync_crew();
    let rig = rigging(&crew, &corr, Mode::Hydrodynamic);
    let base = rig.evaluate(&CrewChange::none()).unwrap();
    let moved = rig.evaluate(&shift(&[(1, -30.0)])).unwrap();
    // Her work is kept by the solve (to its relative tolerance), the others' too.
    for (m, b) in moved.rowers.iter().zip(&base.rowers) {
        assert!((m.work_j - b.work_j).abs() < 1e-6 * b.work_j, "{} vs {}", m.work_j, b.work_j);
    }
    // Her catch (the angle's minimum) is 30 ms earlier; the stroke seat's is where it was.
    let dt = crew.dt_s();
    let argmin = |x: &[f64]| (0..x.len()).min_by(|&i, &j| x[i].total_cmp(&x[j])).unwrap();
    let moved_ms = (argmin(&moved.rowers[0].angle_rad) as f64 - argmin(&base.rowers[0].angle_rad) as f64) * dt * 1000.0;
    assert!((moved_ms + 30.0).abs() <= 1.5 * dt * 1000.0, "{moved_ms} ms");
    assert_eq!(argmin(&moved.rowers[3].angle_rad), argmin(&base.rowers[3].angle_rad));
    // The §8 audit of the moved configuration closes as the baseline's does.
    let (a, b) = (moved.audit, base.audit);
    assert!(a.closure_j.abs() < 1e-4 * a.w_handle_j, "{a:?}");
    assert!(!a.creates_energy && a.w_slip_j > 0.0);
    assert!((a.w_handle_j - b.w_handle_j).abs() < 1e-5 * b.w_handle_j);
    // Moving the whole crew changes nothing (the period has no start).
    let all = rig.evaluate(&shift(&[(1, 17.3), (2, 17.3), (3, 17.3), (4, 17.3)])).unwrap();
    assert!((all.mean_speed_mps - base.mean_speed_mps).abs() < 1e-7, "{} vs {}", all.mean_speed_mps, base.mean_speed_mps);
}

#[test]
fn in_hydrodynamic_mode_a_shift_past_the_stroke_is_a_named_infeasible_row() {
    let (crew, corr) = sync_crew();
    let rig = rigging(&crew, &corr, Mode::Hydrodynamic);
    let (lo, hi) = rig.catch_shift_limits_ms(seat(2)).unwrap();
    let err = rig.evaluate(&shift(&[(2, hi + 1.0)])).unwrap_err();
    assert!(matches!(err, RiggingError::Infeasible(Infeasible::DrivePastPeriod { .. })), "{err}");
    assert!(err.to_string().contains("rower 2") && err.to_string().contains("past the stroke"), "{err}");
    assert!(matches!(rig.evaluate(&shift(&[(2, lo - 1.0)])).unwrap_err(), RiggingError::Infeasible(Infeasible::DrivePastPeriod { .. })));
    // Within the stroke but beyond what the forward model's fixed approach
    // to the catch allows: the simulation names the rower.
    let text = rig.evaluate(&shift(&[(2, 0.6 * hi)])).unwrap_err().to_string();
    assert!(text.contains("rower 2"), "{text}");
    // In a sweep the rows keep their places.
    let grid = Grid::new(vec![Axis::new(seat(2), Param::CatchShift, vec![-15.0, 0.0, hi + 1.0])], &rig.seats(), 10).unwrap();
    let mut csv = Vec::new();
    let summary = run_sweep(&rig, &grid, 1, &mut csv).unwrap();
    let table = String::from_utf8(csv).unwrap();
    assert_eq!((summary.configurations, summary.feasible), (3, 2), "{table}");
    assert!(table.lines().nth(3).unwrap().contains("past the stroke"), "{table}");
    // The sweep's rows are the evaluations.
    let row = |k: usize| table.lines().nth(k + 1).unwrap().split(',').nth(2).unwrap().parse::<f64>().unwrap();
    assert!((row(0) - rig.evaluate(&shift(&[(2, -15.0)])).unwrap().mean_speed_mps).abs() <= 5e-7);
    assert!((row(1) - rig.evaluate(&CrewChange::none()).unwrap().mean_speed_mps).abs() <= 5e-7);
}

#[test]
fn putting_the_late_rowers_in_time_never_costs_speed_where_the_drag_follows_the_speed() {
    // What the w4x_sync twin shows (bow 30 ms, two 15 ms late; measured
    // 30.0 and 14.3 ms): being in time is worth very little to a boat
    // whose rowers keep their work.
    // * PeriodicDrag (surge model, the kinematic twin's own physics): the
    //   mean drag is fixed by the crew's impulse and timing only changes the
    //   speed's fluctuation; the gains are hundredths of a mm/s (bow −0.008,
    //   two +0.005, both −0.026 mm/s: zero within the model), matched by the
    //   twin re-simulated in time (the test above).
    // * Hydrodynamic, the blade law fitted on this kinematic twin: the bow
    //   in time gains +0.21 mm/s, the whole crew in time +0.11 mm/s; two
    //   alone −0.15 mm/s, with her catch then landing where the bow still
    //   pulls late. Rowing later instead costs more (bow another 30 ms late
    //   −0.80 mm/s). This twin's blades do not slip, so these numbers have
    //   no truth to meet: the slip twin below (w4x_sync_blade) has, and
    //   there the what-ifs meet it, including where being in time with the
    //   stroke seat's catch costs.
    // Here the gains stay within 0.2 mm/s of 0 (0.004 % of 4.94 m/s), and
    // every one of these speeds is backed by the rowers' energy.
    let (crew, corr) = sync_crew();
    let offsets = measured_offsets(&crew);
    assert!((offsets[0].1 - 30.0).abs() < 3.0 && (offsets[1].1 - 15.0).abs() < 3.0, "{offsets:?}");
    for mode in [Mode::PeriodicDrag, Mode::Hydrodynamic] {
        let rig = rigging(&crew, &corr, mode);
        let what = technique_what_ifs(&rig, &offsets).unwrap();
        for name in ["seat 1 in time", "seat 2 in time", "all in time"] {
            let row = what.rows.iter().find(|r| r.name == name).unwrap();
            let gain = row.speed_gain_mps.unwrap();
            eprintln!("{mode:?} {name}: {:+.4} mm/s, unbalanced {:+.3} J", gain * 1e3, row.unbalanced_energy_j.unwrap());
            assert!(gain > -2e-4, "{mode:?} {name}: costs {gain} m/s");
            assert!(gain < 2e-3, "{mode:?} {name}: {gain} m/s is more than timing can give");
            assert_eq!(row.energy_consistent, Some(true), "{mode:?} {name}: {row:?}");
        }
        if mode == Mode::Hydrodynamic {
            // With slipping blades, later still costs more than in time gains.
            let late = rig.evaluate(&shift(&[(1, 30.0)])).unwrap().mean_speed_mps - what.baseline_mean_speed_mps;
            let in_time = what.rows.iter().find(|r| r.name == "seat 1 in time").unwrap().speed_gain_mps.unwrap();
            assert!(in_time > late + 5e-4, "{mode:?}: in time {in_time} vs later still {late}");
        }
    }
}

#[test]
fn a_catch_shift_in_force_constrained_mode_is_flagged_by_its_energy() {
    // ForceConstrained keeps the baseline's drag series and start speed:
    // moving the bow 30 ms later "costs" 18 mm/s, earlier "gains" 20 mm/s,
    // with the same handle work and slip. The drag that speed needs
    // (C1·|v|³) does not match what the rowers leave for it: the what-if is
    // flagged, in both directions (a loss the water did not take, a gain
    // from nothing).
    let (crew, corr) = sync_crew();
    let rig = rigging(&crew, &corr, Mode::ForceConstrained);
    let what = technique_what_ifs(&rig, &[(seat(1), 30.0), (seat(4), 0.0)]).unwrap();
    let in_time = what.rows.iter().find(|r| r.name == "seat 1 in time").unwrap();
    let gain = in_time.speed_gain_mps.unwrap();
    assert!(gain > 0.01, "{gain}");
    assert_eq!(in_time.energy_consistent, Some(false), "{in_time:?}");
    assert!(in_time.unbalanced_energy_j.unwrap() > 5.0, "{in_time:?}");
    let later = technique_what_ifs(&rig, &[(seat(1), -30.0)]).unwrap();
    let row = &later.rows[0];
    assert!(row.speed_gain_mps.unwrap() < -0.01 && row.unbalanced_energy_j.unwrap() < -5.0, "{row:?}");
    assert_eq!(row.energy_consistent, Some(false));
    // The same shift in PeriodicDrag is consistent: its audit follows the moved body.
    let periodic = technique_what_ifs(&rigging(&crew, &corr, Mode::PeriodicDrag), &[(seat(1), -30.0)]).unwrap();
    let p = &periodic.rows[0];
    assert_eq!(p.energy_consistent, Some(true), "{p:?}");
    assert!(p.audit.unwrap().closure_j.abs() < 1e-6 * p.audit.unwrap().w_handle_j, "{p:?}");
}

// ---------------------------------------------------------------------------
// Slipping blades (docs/model.md §8): the w4x_sync crew simulated forward with
// Pope's law (fixtures/twins/w4x_sync_blade.ron). Its twin honours each
// rower's `timing_s`, so re-simulated with a rower's offset removed it is
// the truth for "seat k in time" in mode Hydrodynamic.
//
// What the slip twins show (crates/twin/tests/blade.rs has the physics
// alone): the boat is fastest when the rowers' drives coincide, and an
// offset costs about quadratically in it — of two identical scullers, one
// 15 ms off costs 0.55 mm/s, 30 ms 1.8 mm/s (0.04 % of the speed), the same
// early or late. The loss is the rowers' body motion working against the
// hull (W_crew +1.5 J per stroke at 30 ms, 0.15 % of the work); the blades slip
// a little less (−0.3 J) and the speed fluctuates a little less, which does
// not make up for it. "In time" is therefore with the crew's drives, not
// with the stroke seat's catch. In w4x_sync_blade
// * the bow's arc is 5° shorter than the stroke seat's (−60°…40° against
//   −63°…42°), so her drive is 35 ms shorter (789 against 824 ms): 30 ms
//   late she finishes with him (5 ms apart; `analyze`'s synchrony shows
//   her catch +30.7 ms but her finish −4.8 ms and peak force +4.6 ms) and
//   is near her fastest timing (about 27 ms late). Catching with the stroke seat costs the twin
//   1.37 mm/s (model 1.51). With the stroke seat's arc for everyone she
//   gains 0.89 mm/s in time (model 0.79);
// * two, 15 ms late, sits between the bow (30 ms) and the stroke seat: in
//   time with him alone she moves away from the bow and costs 1.04 mm/s
//   (model 1.05); with equal arcs 0.55 (model 0.71);
// * all in time costs 1.89 mm/s (model 2.19); with equal arcs it gains
//   0.75 (model 0.49).
// The model (analysed and calibrated from the recording alone, the blade
// law fitted on it) has the sign of every one of these and their size to
// 0.01–0.31 mm/s. From a noise-free recording it is no closer; with the
// twin's true foot-force correction instead of the calibrated one it was
// (measured before the recovery's acceleration blend became local) within 0.08 mm/s (bow −1.22, two −1.09, both −1.79 mm/s): what is left
// is the calibration, which sets the body motion that carries the effect,
// not the hydrodynamic model. Every what-if is
// backed by the rowers' energy, and a catch shift of 0 is the baseline bit
// for bit.

fn blade_sync_spec() -> TwinSpec {
    TwinSpec::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/twins/w4x_sync_blade.ron")).unwrap()
}

/// Records a twin and builds its model as its session would (`v_avg` from the manifest).
fn recorded_model(spec: TwinSpec) -> CrewModel {
    let twin = Twin::new(spec).unwrap();
    let (recording, truth) = twin.record().unwrap();
    let mut constants = twin.constants.clone();
    constants.v_avg = truth.mean_speed_mps;
    constants.v_avg_source = rowdyn_dynamics::Provenance::Manifest;
    let stroke = rowdyn_dynamics::CrewStroke::from_recording(&twin.crew, &recording, &rowdyn_dynamics::ProcessSettings::default()).unwrap();
    CrewModel::new(&twin.crew, &constants, stroke).unwrap()
}

/// The slip twin's own change of mean speed (m/s) with the listed rowers'
/// `timing_s` set to the stroke seat's, every rower keeping her handle work
/// per stroke at the recorded timing's (as the what-if keeps it).
fn slip_twin_in_time(spec: &TwinSpec, seats: &[usize]) -> f64 {
    let (_, recorded, _) = Twin::new(spec.clone()).unwrap().blade_steady_state().unwrap();
    let stroke_seat_timing = spec.rowers.iter().max_by_key(|r| r.seat).unwrap().stroke.timing_s;
    let mut moved = spec.clone();
    for r in moved.rowers.iter_mut().filter(|r| seats.contains(&r.seat.number())) {
        r.stroke.timing_s = stroke_seat_timing;
    }
    // The twin keeps her force profile; the work it gives at the new timing
    // differs by a few hundredths of a joule, so solve again at the old work.
    let (mut crew, at_force, _) = Twin::new(moved).unwrap().blade_steady_state().unwrap();
    for (r, a) in crew.rowers.iter_mut().zip(&recorded.result.rowers) {
        r.effort = rowdyn_dynamics::Effort::Work(a.handle_j);
    }
    let options = rowdyn_dynamics::SolveOptions {
        start_speed_mps: Some(at_force.start_speed_mps),
        efforts: Some(at_force.efforts.clone()),
        ..rowdyn_dynamics::SolveOptions::default()
    };
    let at_work = rowdyn_dynamics::solve_periodic(&crew, &rowdyn_dynamics::ForwardSettings::default(), &options).unwrap();
    for (a, b) in at_work.result.rowers.iter().zip(&recorded.result.rowers) {
        assert!((a.handle_j - b.handle_j).abs() < 1e-6 * b.handle_j);
    }
    at_work.result.mean_speed_mps - recorded.result.mean_speed_mps
}

const IN_TIME: [(&str, &[usize]); 3] = [("seat 1 in time", &[1]), ("seat 2 in time", &[2]), ("all in time", &[1, 2, 3])];

/// Every "in time" what-if of `spec`'s slip twin in mode Hydrodynamic,
/// from its recording alone, against the twin's truth: `(name, model, truth)` (m/s).
fn slip_twin_what_ifs(spec: &TwinSpec) -> Vec<(&'static str, f64, f64)> {
    let crew = recorded_model(spec.clone());
    let corr = rowdyn_calibration::calibrate(&crew, &rowdyn_calibration::CalibrationSettings::default()).unwrap().correction();
    let rig = rigging(&crew, &corr, Mode::Hydrodynamic);
    // A catch shift of 0 is the baseline bit for bit.
    let none = rig.evaluate(&CrewChange::none()).unwrap();
    assert_eq!(none, rig.evaluate(&shift(&[(1, 0.0), (2, -0.0), (3, 0.0), (4, 0.0)])).unwrap());
    let offsets = measured_offsets(&crew);
    for (r, (seat, ms)) in spec.rowers.iter().zip(&offsets) {
        assert!((ms - r.stroke.timing_s * 1000.0).abs() < 3.0, "seat {seat}: {ms} ms vs {} s", r.stroke.timing_s);
    }
    let what = technique_what_ifs(&rig, &offsets).unwrap();
    IN_TIME
        .iter()
        .map(|(name, seats)| {
            let row = what.rows.iter().find(|r| r.name == *name).unwrap();
            let model = row.speed_gain_mps.unwrap();
            let truth = slip_twin_in_time(spec, seats);
            eprintln!("{}: model {:+.4} mm/s, twin {:+.4} mm/s", name, model * 1e3, truth * 1e3);
            // Her work (everyone's) kept, and the speed backed by it.
            assert!(row.work_j.as_ref().unwrap().iter().zip(rig.baseline_work_j()).all(|(a, b)| (a - b).abs() < 1e-6 * b));
            assert_eq!(row.energy_consistent, Some(true), "{name}: {row:?}");
            let audit = row.audit.unwrap();
            assert!(audit.closure_j.abs() < 1e-4 * audit.w_handle_j && !audit.creates_energy, "{name}: {audit:?}");
            (*name, model, truth)
        })
        .collect()
}

/// The model's speed change agrees with the twin's: the same sign where the
/// twin's is above 0.3 mm/s, the size to 20 % plus 0.2 mm/s. (A rigging
/// change is held to 10 % + 3 mm/s; these timing effects are below 1 mm/s,
/// and what is left of the model's error is the foot-force calibration's,
/// which sets the modelled body motion: with the twin's true correction it is
/// within 0.08 mm/s.)
fn assert_agrees(name: &str, model: f64, truth: f64) {
    assert!((model - truth).abs() <= 0.2 * truth.abs() + 2e-4, "{name}: model {model} vs twin {truth} m/s");
    assert!(truth.abs() < 3e-4 || model.signum() == truth.signum(), "{name}: model {model} vs twin {truth} m/s");
}

#[test]
fn on_the_slip_twin_the_timing_what_ifs_are_its_truth_and_in_time_with_the_stroke_seat_costs() {
    // See the notes above: in this crew catching with the stroke seat is
    // not rowing with the crew, and the twin's physics says so.
    let spec = blade_sync_spec();
    for (name, model, truth) in slip_twin_what_ifs(&spec) {
        assert_agrees(name, model, truth);
        assert!(truth < -5e-4 && truth > -3e-3, "{name}: the twin {truth} m/s");
    }
}

#[test]
fn on_a_slip_twin_of_equal_arcs_putting_the_late_bow_in_time_gains_as_its_truth_does() {
    // The same crew with the stroke seat's arc for everyone: now the bow's
    // catch with the stroke seat's is her blade in step with the crew's.
    let mut spec = blade_sync_spec();
    for r in &mut spec.rowers {
        (r.stroke.catch_deg, r.stroke.finish_deg) = (-63.0, 42.0);
    }
    for (name, model, truth) in slip_twin_what_ifs(&spec) {
        assert_agrees(name, model, truth);
        if name != "seat 2 in time" {
            // "Never costs speed" where the twin gains.
            assert!(truth > 3e-4 && model > -1e-4, "{name}: model {model} vs twin {truth} m/s");
        }
    }
}
