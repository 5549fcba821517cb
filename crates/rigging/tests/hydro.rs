#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs)]
//! Mode `Hydrodynamic` (docs/model.md §8): physics sanity on the double, the
//! single, the quad and the pair; the energy audit of every mode.
mod common;

use common::{by_seat, model, seat};
use rowdyn_calibration::{calibrate, CalibrationSettings};
use rowdyn_dynamics::{CrewModel, FootCorrection};
use rowdyn_rigging::{
    run_sweep, Axis, CrewChange, Grid, Infeasible, Mode, Param, RiggingChange, RiggingError, RiggingModel, RiggingOptions,
    CLOSURE_TOLERANCE_SHARE,
};

const BOATS: [(&str, &str); 4] = [("lw2x_32", "lw2x_32.ron"), ("m1x_30", "m1x_30.ron"), ("w4x_34", "w4x_34.ron"), ("m2-_36", "m2__36.ron")];

fn calibrated(dir: &str, file: &str) -> (CrewModel, FootCorrection) {
    let crew = model(dir, file);
    let correction = calibrate(&crew, &CalibrationSettings::default()).unwrap().correction();
    (crew, correction)
}

fn rig(crew: &CrewModel, correction: &FootCorrection, mode: Mode) -> RiggingModel {
    RiggingModel::with_options(crew, correction, RiggingOptions { mode, ..Default::default() }).unwrap()
}

fn all(n: usize, change: RiggingChange) -> Vec<RiggingChange> {
    vec![change; n]
}

/// A twin of `fixtures/twins/{name}.ron` whose blades slip by Pope's law,
/// recorded with `noise` (its own, or none) and analysed from its recording.
fn blade_twin(name: &str, c2: f64, noisy: bool) -> CrewModel {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/twins").join(format!("{name}.ron"));
    let mut spec = rowdyn_twin::TwinSpec::load(&path).unwrap();
    if !noisy {
        spec.noise = rowdyn_twin::Noise::default();
    }
    spec.blade = Some(rowdyn_twin::TwinBlade { law: rowdyn_dynamics::BladeLaw::Pope, c2_n_s2_per_m2: c2 });
    twin_model(spec).0
}

/// The double's slip twin (`C2 = 60`, noise-free) and its calibration.
fn calibrated_double_twin() -> (CrewModel, FootCorrection) {
    let crew = blade_twin("lw2x_32", 60.0, false);
    let correction = calibrate(&crew, &CalibrationSettings::default()).unwrap().correction();
    (crew, correction)
}

/// Records a twin and builds its model as its session would (`v_avg` from the manifest).
fn twin_model(spec: rowdyn_twin::TwinSpec) -> (CrewModel, rowdyn_twin::Truth) {
    let twin = rowdyn_twin::Twin::new(spec).unwrap();
    let (recording, truth) = twin.record().unwrap();
    let mut constants = twin.constants.clone();
    constants.v_avg = truth.mean_speed_mps;
    constants.v_avg_source = rowdyn_dynamics::Provenance::Manifest;
    let stroke = rowdyn_dynamics::CrewStroke::from_recording(&twin.crew, &recording, &rowdyn_dynamics::ProcessSettings::default()).unwrap();
    (CrewModel::new(&twin.crew, &constants, stroke).unwrap(), truth)
}

#[test]
fn physics_sanity_on_four_blade_twins() {
    let mut failures = Vec::new();
    for name in ["lw2x_32", "m1x_30", "w4x_34", "m2-_36"] {
        let crew = blade_twin(name, 60.0, false);
        let correction = calibrate(&crew, &CalibrationSettings::default()).unwrap().correction();
        sanity(name, &crew, &correction, false, &mut failures);
    }
    assert!(failures.is_empty(), "{failures:?}");
}

#[test]
fn physics_sanity_on_four_boats() {
    let mut failures = Vec::new();
    for (dir, file) in BOATS {
        let (crew, correction) = calibrated(dir, file);
        sanity(dir, &crew, &correction, true, &mut failures);
    }
    assert!(failures.is_empty(), "{failures:?}");
}

fn sanity(dir: &str, crew: &CrewModel, correction: &FootCorrection, against_calibrated: bool, failures: &mut Vec<String>) {
    {
        let crew = crew.clone();
        let correction = correction.clone();
        let hydro = rig(&crew, &correction, Mode::Hydrodynamic);
        let thesis = rig(&crew, &correction, Mode::ForceConstrained);
        let n = crew.rowers.len();
        let base = hydro.evaluate(&CrewChange::none()).unwrap();
        let v0 = base.mean_speed_mps;
        let fit = hydro.blade_fit().unwrap();
        eprintln!(
            "{dir}: hydro baseline {v0:.4} m/s, calibrated m_sys {:.4} m/s, factor {:.4}, C2 {:?}, audit {:?}",
            thesis.baseline_mean_speed_mps(),
            fit.speed_match.as_ref().unwrap().factor,
            hydro.hydro().unwrap().c2_n_s2_per_m2(),
            base.audit
        );
        // No change = the measured mean speed (by the speed matching), and
        // the calibrated §7 baseline's within 0.005 m/s on the shipped
        // sessions. (On slip twins the calibrated m_sys model itself is off
        // the truth by up to 0.014 m/s — see the report — so there the
        // comparison is with the measured speed, which is the truth.)
        let measured = crew.boat_speed_mps[..crew.samples()].iter().sum::<f64>() / crew.samples() as f64;
        assert!((v0 - measured).abs() < 1e-8, "{dir}: {v0} vs measured {measured}");
        if against_calibrated {
            assert!((v0 - thesis.baseline_mean_speed_mps()).abs() < 0.005, "{dir}: {v0} vs {}", thesis.baseline_mean_speed_mps());
        }
        assert!((v0 - hydro.baseline_mean_speed_mps()).abs() < 1e-9);
        assert!(base.periodic_residual_mps < 1e-9);
        for (r, w) in base.rowers.iter().zip(thesis.baseline_work_j()) {
            assert!((r.work_j - w).abs() < 1e-8 * w, "{dir}: work {} vs {w}", r.work_j);
        }
        assert!(base.audit.closure_share().abs() < 1e-4, "{dir}: {:?}", base.audit);
        assert!(!base.audit.creates_energy);
        let speed = |c: RiggingChange| {
            let o = hydro.evaluate(&by_seat(&all(n, c))).unwrap();
            for (r, w) in o.rowers.iter().zip(thesis.baseline_work_j()) {
                assert!((r.work_j - w * c.power).abs() < 1e-8 * w, "{dir} {c:?}: work {} vs {}", r.work_j, w * c.power);
            }
            assert!(o.audit.closure_share().abs() < 1e-4, "{dir} {c:?}: {:?}", o.audit);
            (o.mean_speed_mps, o.audit)
        };
        for d in [-0.04, 0.04] {
            let (v, _) = speed(RiggingChange { inboard_m: d, ..RiggingChange::NONE });
            eprintln!("  inboard {d:+}: {:+.3} %", 100.0 * (v / v0 - 1.0));
            assert!((v / v0 - 1.0).abs() < 0.005, "{dir} inboard {d}: {v} vs {v0}");
        }
        for d in [-0.05, 0.05] {
            let change = RiggingChange { foot_stretcher_m: d, ..RiggingChange::NONE };
            let (v, audit) = speed(change);
            let o = hydro.evaluate(&by_seat(&all(n, change))).unwrap();
            let catch_deg = o.rowers.iter().map(|r| r.catch_rad.to_degrees()).fold(f64::INFINITY, f64::min);
            eprintln!(
                "  stretcher {d:+}: {:+.3} %, deepest catch {catch_deg:.1}° (from {:.1}°), slip {:.1} → {:.1} J, crew {:.1} → {:.1} J",
                100.0 * (v / v0 - 1.0),
                base.rowers.iter().map(|r| r.catch_rad.to_degrees()).fold(f64::INFINITY, f64::min),
                base.audit.w_slip_j,
                audit.w_slip_j,
                base.audit.w_crew_j,
                audit.w_crew_j
            );
            // The limit, 0.5 %, with one exception that is the
            // geometry, not the numerics. The rower keeps her handle path
            // (moved with the stretcher), her handle travel along the boat
            // and her work, so the oar's arc follows from
            // `θ = asin(u_h/l_in*)`: near the catch `dθ/du_h = 1/(l_in*·cos θ)`
            // is large and 5 cm sternward turns a −65° catch into −75°,
            // beyond the usual sculling catch (−60° to −70°). There the
            // handle moves slowly along the boat for a given θ̇ (u̇_h =
            // l_in*·cos θ·θ̇), so the drive lasts 12 % longer at the same rate
            // (m1x_30: 0.731 → 0.817 s), the recovery is shorter, the hull's
            // speed fluctuates more (∫C1·v³dt/(C1·v̄³·T) 1.0600 → 1.0655:
            // −0.17 % of speed) and less work reaches the drag (blade slip
            // +2.3 J, crew term +2.9 J of 743 J: −0.34 %): −0.51 % in all,
            // the same with a step eight times finer (−0.511 %), so it is
            // not the integration. A catch that stays within −70° keeps
            // 0.5 %, and so does every slip twin (whose blades slip less).
            let limit = if catch_deg < -70.0 && against_calibrated { 0.006 } else { 0.005 };
            if (v / v0 - 1.0).abs() >= limit {
                failures.push(format!("{dir} stretcher {d}: {v} vs {v0} (catch {catch_deg:.1}°)"));
            }
        }
        let (v, audit) = speed(RiggingChange { blade_area: 1.1, ..RiggingChange::NONE });
        eprintln!("  area +10 %: {:+.3} %, slip {:.1} → {:.1} J", 100.0 * (v / v0 - 1.0), base.audit.w_slip_j, audit.w_slip_j);
        assert!(v > v0 && v < 1.01 * v0, "{dir} area: {v} vs {v0}");
        assert!(audit.w_slip_j < base.audit.w_slip_j);
        let (v, _) = speed(RiggingChange { power: 1.03, ..RiggingChange::NONE });
        eprintln!("  power +3 %: {:+.3} %", 100.0 * (v / v0 - 1.0));
        assert!((v / v0 - 1.01).abs() < 0.003, "{dir} power: {v} vs {v0}");
    }
}

#[test]
fn closure_holds_over_a_grid() {
    let (crew, correction) = calibrated_double_twin();
    let hydro = rig(&crew, &correction, Mode::Hydrodynamic);
    let values = |v: &[f64]| v.to_vec();
    let grid = Grid::new(
        vec![
            Axis::new(seat(1), Param::Inboard, values(&[-0.04, 0.0, 0.04])),
            Axis::new(seat(1), Param::FootStretcher, values(&[-0.05, 0.05])),
            Axis::new(seat(2), Param::BladeArea, values(&[0.9, 1.1])),
            Axis::new(seat(2), Param::Power, values(&[0.97, 1.03])),
        ],
        &[seat(1), seat(2)],
        1000,
    )
    .unwrap();
    let mut out = Vec::new();
    let all = rowdyn_rigging::CsvColumns::all(&grid, &hydro.seats());
    let progress = rowdyn_rigging::SweepProgress { tables: &|_, _| {}, rows: &|_| {} };
    let summary = rowdyn_rigging::run_sweep_columns(&hydro, &grid, &all, 2, &mut out, &progress).unwrap();
    assert_eq!(summary.feasible, 24);
    assert_eq!(summary.energy_creating, 0);
    let text = String::from_utf8(out).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let mut worst: f64 = 0.0;
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let get = |name: &str| f[col(name)].parse::<f64>().unwrap();
        let closure = get("closure_j") / get("w_handle_j");
        worst = worst.max(closure.abs());
        assert!(get("w_slip_j") > 0.0 && f[col("creates_energy")] == "false", "{line}");
        // The CSV's closure is the closure of its own columns, to the
        // rounding of five numbers at 0.01 J (rowdyn_rigging::precision).
        let own = get("w_handle_j") - get("w_slip_j") - get("w_drag_j") - get("w_crew_j");
        assert!((own - get("closure_j")).abs() <= 0.025 + 1e-9, "{line}");
        assert!((get("w_prop_j") - get("w_drag_j") - get("w_crew_j")).abs() < 1e-4 * get("w_handle_j"), "{line}");
    }
    eprintln!("worst closure over the grid: {worst:.2e} of W_handle");
    assert!(worst < 1e-4);
    // A sweep row is the configuration evaluated on its own.
    let c1 = RiggingChange { inboard_m: 0.04, foot_stretcher_m: 0.05, ..RiggingChange::NONE };
    let c2 = RiggingChange { blade_area: 1.1, power: 1.03, ..RiggingChange::NONE };
    let direct = hydro.evaluate(&by_seat(&[c1, c2])).unwrap();
    let row = text.lines().nth(24).unwrap();
    let v: f64 = row.split(',').nth(5).unwrap().parse().unwrap();
    // To the CSV's 6 decimals (rowdyn_rigging::precision).
    assert!((v - direct.mean_speed_mps).abs() <= 5e-7, "{v} vs {}", direct.mean_speed_mps);
}

#[test]
fn warm_started_sweep_rows_are_the_cold_solves() {
    // Each row starts from its grid neighbours (extrapolated along the
    // axis); the answer must not depend on the start: every row equals the
    // configuration solved from the baseline, to the solve's tolerance.
    let (crew, correction) = calibrated_double_twin();
    let rigging = rig(&crew, &correction, Mode::Hydrodynamic);
    let hydro = rigging.hydro().unwrap();
    let grid = Grid::new(
        vec![
            Axis::new(seat(1), Param::FootStretcher, vec![-0.03, 0.0, 0.03]),
            Axis::new(seat(2), Param::Inboard, vec![-0.03, -0.015, 0.0, 0.015, 0.03]),
        ],
        &[seat(1), seat(2)],
        1000,
    )
    .unwrap();
    // The full-precision table (the CSV rounds to the model's resolution).
    let table = rowdyn_rigging::run_sweep_table(&rigging, &grid, 1, &|_| {}).unwrap();
    for index in 0..table.len() {
        let (stretcher, inboard) = (table.axis_values[0][index], table.axis_values[1][index]);
        let changes = [
            RiggingChange { foot_stretcher_m: stretcher, ..RiggingChange::NONE },
            RiggingChange { inboard_m: inboard, ..RiggingChange::NONE },
        ];
        let cold = hydro.summary(&changes, None).unwrap();
        let v = table.mean_speed_mps[index];
        assert!((v - cold.mean_speed_mps).abs() < 1e-8, "row {index}: {v} vs {}", cold.mean_speed_mps);
        for (k, w) in cold.work_j.iter().enumerate() {
            let row = table.work_j[k][index];
            assert!((row - w).abs() < 1e-7 * w, "row {index} rower {k}: {row} vs {w}");
        }
    }
}

#[test]
fn section7_audit_flags_what_the_water_could_not_deliver() {
    let (crew, correction) = calibrated_double_twin();
    let force = rig(&crew, &correction, Mode::ForceConstrained);
    let mut last = f64::INFINITY;
    for cm in [0.0, 2.0, 4.0, 6.0] {
        let c = RiggingChange { inboard_m: cm / 100.0, ..RiggingChange::NONE };
        let o = force.evaluate(&by_seat(&[c, c])).unwrap();
        let ratio = o.audit.blade_law_ratio.unwrap();
        eprintln!(
            "ForceConstrained inboard +{cm} cm: {:.4} m/s, ratio {ratio:.4}, implied slip {:.1} J, {:?}",
            o.mean_speed_mps, o.audit.implied_slip_j, o.audit
        );
        if cm == 0.0 {
            assert!(ratio > 0.8 && ratio < 1.25, "{ratio}");
        } else {
            assert!(ratio < last, "the ratio must fall as the inboard grows: {ratio} after {last}");
        }
        last = ratio;
        // The flag agrees with the closure (docs/model.md §8): the unchanged
        // rigging closes, a longer lever with the kept drag does not.
        let unbalanced = o.audit.closure_j.abs() > CLOSURE_TOLERANCE_SHARE * o.audit.w_handle_j;
        assert_eq!(o.audit.creates_energy, o.audit.implied_slip_j < 0.0 || unbalanced, "{:?}", o.audit);
        if cm == 0.0 {
            assert!(!o.audit.creates_energy, "{:?}", o.audit);
        }
        if cm >= 4.0 {
            assert!(o.audit.creates_energy && o.audit.closure_j > 0.0, "+{cm} cm: {:?}", o.audit);
        }
        let own = o.audit.w_handle_j - o.audit.w_slip_j - o.audit.w_drag_j - o.audit.w_crew_j;
        assert!((own - o.audit.closure_j).abs() < 1e-9);
    }
    // The periodic steady state of a lever that long: more speed than the
    // work pays for, and the audit says so.
    // (The handle-overlap check and the range of real sculls would stop a
    // sculler's inboard this long.)
    let equipment = rowdyn_rigging::EquipmentRanges { scull_inboard_m: [0.75, 1.10], ..Default::default() };
    let limits = rowdyn_rigging::Limits { max_handle_overlap_m: 1.0, equipment, ..Default::default() };
    let periodic = RiggingModel::with_options(
        &crew,
        &correction,
        RiggingOptions { mode: Mode::PeriodicDrag, limits: limits.clone(), ..Default::default() },
    )
    .unwrap();
    let c = RiggingChange { inboard_m: 0.15, ..RiggingChange::NONE };
    let o = periodic.evaluate(&by_seat(&[c, c])).unwrap();
    eprintln!("PeriodicDrag +15 cm: {:.4} m/s, {:?}", o.mean_speed_mps, o.audit);
    assert!(o.audit.creates_energy && o.audit.implied_slip_j < 0.0, "{:?}", o.audit);
    // The hydrodynamic prediction of the same change pays for its speed.
    let hydro =
        RiggingModel::with_options(&crew, &correction, RiggingOptions { mode: Mode::Hydrodynamic, limits, ..Default::default() }).unwrap();
    let h = hydro.evaluate(&by_seat(&[c, c])).unwrap();
    eprintln!("Hydrodynamic +15 cm: {:.4} m/s, {:?}", h.mean_speed_mps, h.audit);
    assert!(!h.audit.creates_energy && h.audit.w_slip_j > 0.0);
    assert!(h.mean_speed_mps < o.mean_speed_mps);
}

/// A kind of change: its name, value and how it is made.
type Kind = (&'static str, f64, fn(f64) -> RiggingChange);

/// A twin at rigging A predicts its own speed at rigging B (docs/model.md §8).
fn predicts_rigging_changes(name: &str, noisy: bool) -> Vec<String> {
    let mut spec = rowdyn_twin::TwinSpec::load(
        &std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/twins").join(format!("{name}.ron")),
    )
    .unwrap();
    if !noisy {
        spec.noise = rowdyn_twin::Noise::default();
    }
    spec.blade = Some(rowdyn_twin::TwinBlade { law: rowdyn_dynamics::BladeLaw::Pope, c2_n_s2_per_m2: 60.0 });
    let (crew, truth) = twin_model(spec.clone());
    let correction = calibrate(&crew, &CalibrationSettings::default()).unwrap().correction();
    let hydro = rig(&crew, &correction, Mode::Hydrodynamic);
    let v_a = truth.mean_speed_mps;
    let base = hydro.baseline_mean_speed_mps();
    let seats: Vec<rowdyn_dynamics::Seat> = spec.rowers.iter().map(|r| r.seat).collect();
    let mut failures = Vec::new();
    let kinds: [Kind; 6] = [
        ("inboard", 0.04, |d| RiggingChange { inboard_m: d, ..RiggingChange::NONE }),
        ("inboard", -0.04, |d| RiggingChange { inboard_m: d, ..RiggingChange::NONE }),
        ("stretcher", 0.05, |d| RiggingChange { foot_stretcher_m: d, ..RiggingChange::NONE }),
        ("stretcher", -0.05, |d| RiggingChange { foot_stretcher_m: d, ..RiggingChange::NONE }),
        ("area", 1.1, |d| RiggingChange { blade_area: d, ..RiggingChange::NONE }),
        ("area", 0.9, |d| RiggingChange { blade_area: d, ..RiggingChange::NONE }),
    ];
    for (label, value, make) in kinds {
        for who in ["one", "all"] {
            let change = make(value);
            let changes: Vec<RiggingChange> =
                seats.iter().enumerate().map(|(i, _)| if who == "all" || i == 0 { change } else { RiggingChange::NONE }).collect();
            let mut b = spec.clone();
            b.changes = seats
                .iter()
                .zip(&changes)
                .map(|(s, c)| rowdyn_twin::TwinChange {
                    seat: *s,
                    inboard_m: c.inboard_m,
                    foot_stretcher_m: c.foot_stretcher_m,
                    blade_area: c.blade_area,
                    power: c.power,
                })
                .collect();
            let (_, state, reference) = rowdyn_twin::Twin::new(b).unwrap().blade_steady_state().unwrap();
            let reference = reference.unwrap();
            assert!((reference.result.mean_speed_mps - v_a).abs() < 1e-9);
            let true_change = state.result.mean_speed_mps - v_a;
            let o = hydro.evaluate(&by_seat(&changes)).unwrap();
            let predicted = o.mean_speed_mps - base;
            let allowed = 0.1 * true_change.abs() + 0.003;
            let work_error =
                o.rowers.iter().zip(&state.result.rowers).map(|(p, t)| (p.work_j / t.handle_j - 1.0).abs()).fold(0.0, f64::max);
            eprintln!(
                "{name} {label} {value:+} {who}: true {true_change:+.4} m/s, predicted {predicted:+.4} m/s (allowed ±{allowed:.4}), work error {:.2} %",
                100.0 * work_error
            );
            if (predicted - true_change).abs() > allowed {
                failures.push(format!("{name} {label} {value} {who}: predicted {predicted:+.4} vs true {true_change:+.4}"));
            }
            if work_error > 0.02 {
                failures.push(format!("{name} {label} {value} {who}: work off by {:.2} %", 100.0 * work_error));
            }
        }
    }
    failures
}

#[test]
fn a_twin_at_one_rigging_predicts_another() {
    let failures = predicts_rigging_changes("lw2x_32", true);
    assert!(failures.is_empty(), "{failures:?}");
}

#[test]
#[ignore = "accuracy study over four crews with and without noise; run with --ignored --nocapture"]
fn twins_predict_rigging_changes_on_four_crews() {
    let mut failures = Vec::new();
    for name in ["lw2x_32", "m1x_30", "w4x_34", "m2-_36"] {
        for noisy in [false, true] {
            failures.extend(predicts_rigging_changes(name, noisy));
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}

#[test]
fn bad_configurations_are_infeasible_rows_naming_the_rower() {
    let (crew, correction) = calibrated_double_twin();
    let hydro = rig(&crew, &correction, Mode::Hydrodynamic);
    // A blade without area.
    let err = hydro.evaluate(&by_seat(&[RiggingChange { blade_area: 0.0, ..RiggingChange::NONE }])).unwrap_err();
    assert!(matches!(&err, RiggingError::Infeasible(Infeasible::InvalidFactor { seat, .. }) if *seat == common::seat(1)), "{err}");
    assert!(err.to_string().contains("rower 1") && err.to_string().contains("blade_area"), "{err}");
    // A rower so weak that her drive never reaches the finish.
    let err = hydro.evaluate(&by_seat(&[RiggingChange::NONE, RiggingChange { power: 0.02, ..RiggingChange::NONE }])).unwrap_err();
    eprintln!("{err}");
    assert!(err.to_string().contains("rower 2"), "{err}");
    // In a sweep they keep their rows, with the reason and no NaN.
    let grid = Grid::new(
        vec![Axis::new(seat(1), Param::BladeArea, vec![-1.0, 1.0]), Axis::new(seat(2), Param::Power, vec![0.02, 1.0])],
        &[seat(1), seat(2)],
        100,
    )
    .unwrap();
    let mut out = Vec::new();
    let summary = run_sweep(&hydro, &grid, 1, &mut out).unwrap();
    assert_eq!(summary.feasible, 1);
    let text = String::from_utf8(out).unwrap();
    assert!(!text.to_lowercase().contains("nan") && !text.contains("inf"), "{text}");
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert!(rows[0].contains("false") && rows[0].contains("rower 1: blade_area = -1"), "{}", rows[0]);
    assert!(rows[2].contains("false") && rows[2].contains("rower 2"), "{}", rows[2]);
    assert!(rows[3].contains("true"), "{}", rows[3]);
    // The §7 modes refuse the factors they cannot use.
    let force = rig(&crew, &correction, Mode::ForceConstrained);
    let err = force.evaluate(&by_seat(&[RiggingChange { blade_area: 1.1, ..RiggingChange::NONE }])).unwrap_err();
    assert!(err.to_string().contains("only Hydrodynamic"), "{err}");
    let err = force.evaluate(&by_seat(&[RiggingChange { power: 1.1, ..RiggingChange::NONE }])).unwrap_err();
    assert!(err.to_string().contains("PowerConstrained"), "{err}");
    // PowerConstrained takes the power factor: her work is 3 % more.
    let power = rig(&crew, &correction, Mode::PowerConstrained);
    let o = power.evaluate(&by_seat(&[RiggingChange { power: 1.03, ..RiggingChange::NONE }])).unwrap();
    assert!((o.rowers[0].work_j - 1.03 * power.baseline_work_j()[0]).abs() < 1e-9 * o.rowers[0].work_j);
}

#[test]
fn a_session_without_boat_speed_cannot_run_hydrodynamic() {
    let mut crew = model("lw2x_32", "lw2x_32.ron");
    crew.constants.v_avg_source = rowdyn_dynamics::Provenance::Default;
    let correction = calibrate(&crew, &CalibrationSettings::default()).unwrap().correction();
    let err =
        RiggingModel::with_options(&crew, &correction, RiggingOptions { mode: Mode::Hydrodynamic, ..Default::default() }).unwrap_err();
    let text = err.to_string();
    assert!(text.contains("rower 1") && text.contains("no boat speed"), "{text}");
    // The §7 modes still run, without a blade-law ratio.
    let force =
        RiggingModel::with_options(&crew, &correction, RiggingOptions { mode: Mode::ForceConstrained, ..Default::default() }).unwrap();
    assert!(force.blade_fit().unwrap_err().to_string().contains("no boat speed"));
    assert!(force.evaluate(&CrewChange::none()).unwrap().audit.blade_law_ratio.is_none());
}

/// The residuals of `y` from its least-squares cubic in `x` (normal equations
/// on `x` scaled to [−1, 1]; 4 × 4, well conditioned there).
fn cubic_residuals(x: &[f64], y: &[f64]) -> Vec<f64> {
    let (lo, hi) = (x[0], x[x.len() - 1]);
    let z: Vec<f64> = x.iter().map(|v| 2.0 * (v - lo) / (hi - lo) - 1.0).collect();
    let mut a = [[0.0; 5]; 4];
    for (zk, yk) in z.iter().zip(y) {
        let p = [1.0, *zk, zk * zk, zk * zk * zk];
        for r in 0..4 {
            for c in 0..4 {
                a[r][c] += p[r] * p[c];
            }
            a[r][4] += p[r] * yk;
        }
    }
    for col in 0..4 {
        for row in col + 1..4 {
            let pivot = a[col];
            let f = a[row][col] / pivot[col];
            for (x, p) in a[row].iter_mut().zip(pivot).skip(col) {
                *x -= f * p;
            }
        }
    }
    let mut coef = [0.0; 4];
    for row in (0..4).rev() {
        coef[row] = (a[row][4] - (row + 1..4).map(|c| a[row][c] * coef[c]).sum::<f64>()) / a[row][row];
    }
    z.iter().zip(y).map(|(zk, yk)| yk - (coef[0] + zk * (coef[1] + zk * (coef[2] + zk * coef[3])))).collect()
}

/// Neighbouring configurations of a sweep differ by the physics, not by the
/// integrator: over an inboard scan of 0.5 mm steps the mean speed stays
/// within a few 1e-5 m/s of a smooth curve. Measured on this twin: RMS
/// 4.4e-5, worst 1.1e-4 m/s, against a change of 3.9e-3 m/s over the scan.
/// The ripple comes from the drive's long steps (up to four conservative
/// steps where the oar's damping is low) after mid-drive: capped at the
/// conservative step it falls to about 4e-6 m/s, at 1.9× the cost. The bound
/// catches a step controller that makes it worse.
#[test]
fn the_mean_speed_is_smooth_in_the_inboard() {
    let (crew, correction) = calibrated_double_twin();
    let rigging = rig(&crew, &correction, Mode::Hydrodynamic);
    let hydro = rigging.hydro().unwrap();
    let inboards: Vec<f64> = (0..41).map(|k| -0.01 + 0.0005 * k as f64).collect();
    let speeds: Vec<f64> = inboards
        .iter()
        .map(|&i| hydro.summary(&all(2, RiggingChange { inboard_m: i, ..RiggingChange::NONE }), None).unwrap().mean_speed_mps)
        .collect();
    let residuals = cubic_residuals(&inboards, &speeds);
    let rms = (residuals.iter().map(|r| r * r).sum::<f64>() / residuals.len() as f64).sqrt();
    let worst = residuals.iter().fold(0.0f64, |m, r| m.max(r.abs()));
    let span = speeds.iter().copied().fold(f64::NEG_INFINITY, f64::max) - speeds.iter().copied().fold(f64::INFINITY, f64::min);
    eprintln!("mean speed over inboard −1…+1 cm: change {span:.2e} m/s, ripple RMS {rms:.2e}, worst {worst:.2e}");
    assert!(span > 1e-3, "the scan should move the speed: {span}");
    assert!(rms < 1e-4 && worst < 3e-4, "ripple RMS {rms:e}, worst {worst:e} m/s");
}

/// The sweep's check of its answer (`gain_at_half_step_mps`): no change
/// gains exactly nothing at any step (both crews are the same solve); a real
/// change's gain moves by about the ripple when the steps are halved; the §7
/// modes, which simulate nothing forward, have no such check.
#[test]
fn the_half_step_check_is_nothing_for_no_change_and_close_for_a_real_one() {
    let (crew, correction) = calibrated_double_twin();
    let rigging = rig(&crew, &correction, Mode::Hydrodynamic);
    assert_eq!(rigging.gain_at_half_step(&CrewChange::none()), Some(0.0));
    let c = RiggingChange { inboard_m: 0.04, blade_area: 1.1, ..RiggingChange::NONE };
    let change = by_seat(&[c, c]);
    let gain = rigging.evaluate(&change).unwrap().mean_speed_mps - rigging.baseline_mean_speed_mps();
    let half = rigging.gain_at_half_step(&change).unwrap();
    eprintln!("gain {gain:+.6} m/s, at half the steps {half:+.6} m/s");
    // Measured: 0.026098 against 0.026025 m/s. Not the same solve again:
    // the finer steps do move it.
    assert!(gain > 0.005 && (gain - half).abs() < 2e-4 && (gain - half).abs() > 1e-9, "{gain} vs {half}");
    assert_eq!(rig(&crew, &correction, Mode::ForceConstrained).gain_at_half_step(&change), None);
}
