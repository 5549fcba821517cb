#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs)]
//! `RiggingModel::violations` (every failed check, for a user interface)
//! against the first failure `evaluate` reports, and the handle force a
//! force–angle curve plots.
mod common;

use common::{by_seat, lw2x, lw2x_correction, seat};
use rowdyn_rigging::{CrewChange, Infeasible, Mode, RiggingChange, RiggingError, RiggingModel, RiggingOptions};

#[test]
fn violations_list_every_failed_check_of_every_rower() {
    let rig = RiggingModel::thesis(&lw2x(), &lw2x_correction()).unwrap();
    assert!(rig.violations(&CrewChange::none()).unwrap().is_empty());
    // Rower 1: inboard longer than the oar (which also leaves no outboard
    // and breaks the span against the inboard and the handle overlap); rower 2: stretcher behind
    // its gate, which also closes the space to rower 1.
    let changes = by_seat(&[
        RiggingChange { inboard_m: 2.12, ..RiggingChange::NONE },
        RiggingChange { foot_stretcher_m: 0.5, ..RiggingChange::NONE },
    ]);
    let all = rig.violations(&changes).unwrap();
    let text: Vec<String> = all.iter().map(ToString::to_string).collect();
    let has = |needle: &[&str]| text.iter().any(|t| needle.iter().all(|n| t.contains(n)));
    assert!(has(&["rower 1", "inboard = 3", "shorter than the oar (2.88 m)"]), "{text:#?}");
    assert!(has(&["rower 1", "oar_length", "outboard shorter"]), "{text:#?}");
    assert!(has(&["rower 1", "span", "smaller than the inboard"]), "{text:#?}");
    assert!(has(&["rower 1", "handle overlap", "must not exceed"]), "{text:#?}");
    assert!(has(&["rower 2", "foot_stretcher", "behind its own gate"]), "{text:#?}");
    assert!(has(&["rowers 1 and 2", "clearance"]), "{text:#?}");
    assert!(has(&["rower 1", "inboard", "0.75–1 m for a scull"]), "{text:#?}");
    assert_eq!(all.len(), 7, "{text:#?}");
    // evaluate stops at the first of them.
    match rig.evaluate(&changes).unwrap_err() {
        RiggingError::Infeasible(e) => assert_eq!(e, all[0]),
        other => panic!("{other}"),
    }
    // Every rower field of an Invalid names its seat.
    for v in &all {
        if let Infeasible::Invalid { seat: s, .. } = v {
            assert!([seat(1), seat(2)].contains(s));
        }
    }
    // A seat the crew does not have is an error, not an empty list.
    let quad = CrewChange::none().with(seat(4), RiggingChange::NONE);
    assert!(matches!(rig.violations(&quad), Err(RiggingError::UnknownSeat { .. })));
}

#[test]
fn violations_agree_with_evaluate_over_a_grid_of_changes() {
    let rig = RiggingModel::thesis(&lw2x(), &lw2x_correction()).unwrap();
    let steps = [-1.5, -0.6, -0.2, 0.0, 0.15, 0.45, 2.2];
    for &a in &steps {
        for &b in &steps {
            let changes = by_seat(&[
                RiggingChange { inboard_m: a / 4.0, span_m: b / 2.0, foot_stretcher_m: b / 5.0, ..RiggingChange::NONE },
                RiggingChange { foot_stretcher_m: a / 5.0, oar_length_m: b / 3.0, ..RiggingChange::NONE },
            ]);
            let all = rig.violations(&changes).unwrap();
            match rig.evaluate(&changes) {
                Ok(_) => assert!(all.is_empty(), "{a} {b}: evaluate passed but {all:?}"),
                Err(RiggingError::Infeasible(e @ (Infeasible::Invalid { .. } | Infeasible::SpacesOverlap { .. }))) => {
                    assert!(all.contains(&e), "{a} {b}: {e} not among {all:?}")
                }
                Err(e) => assert!(all.is_empty(), "{a} {b}: evaluate failed with {e} after the checks {all:?}"),
            }
        }
    }
}

#[test]
fn a_nan_change_is_one_violation_not_a_cascade() {
    let rig = RiggingModel::thesis(&lw2x(), &lw2x_correction()).unwrap();
    let all = rig.violations(&by_seat(&[RiggingChange { span_m: f64::NAN, ..RiggingChange::NONE }])).unwrap();
    assert_eq!(all.len(), 1, "{all:?}");
    assert!(all[0].to_string().contains("finite"));
}

#[test]
fn handle_force_is_the_power_over_the_angular_speed() {
    // P' = n_oars·l_in*'·F_handle,v'·θ̇' (5.1), in every mode; with no
    // change F_handle,v' is the baseline's own.
    let crew = lw2x();
    for mode in [Mode::ForceConstrained, Mode::PowerConstrained, Mode::PeriodicDrag] {
        let rig = RiggingModel::with_options(&crew, &lw2x_correction(), RiggingOptions { mode, ..Default::default() }).unwrap();
        let changed = by_seat(&[RiggingChange { inboard_m: 0.03, ..RiggingChange::NONE }, RiggingChange::NONE]);
        let out = rig.evaluate(&changed).unwrap();
        let r = &out.rowers[0];
        let omega = rowdyn_signal::periodic_derivative(&r.angle_rad, crew.dt_s());
        let inboard_star = crew.rowers[0].oar.inboard_star_m + 0.03;
        for (k, ((f, w), power)) in r.handle_force_n.iter().zip(&omega).zip(&r.handle_power_w).enumerate() {
            let p = 2.0 * inboard_star * f * w;
            assert!((p - power).abs() < 1e-9 * (1.0 + p.abs()), "{mode:?} sample {k}: {p} vs {power}");
        }
        let base = rig.evaluate(&CrewChange::none()).unwrap();
        for (i, b) in base.rowers.iter().enumerate() {
            let k = &crew.rowers[i];
            for j in 0..b.angle_rad.len() {
                let baseline = k.per_oar[j].handle_perpendicular;
                assert!((b.handle_force_n[j] - baseline).abs() < 1e-9 * (1.0 + baseline.abs()), "{mode:?} rower {i} sample {j}");
            }
        }
    }
}

/// docs/model.md §7: a change stays within the range of real equipment, the
/// span included; the session's own rigging is never refused by it.
#[test]
fn a_change_beyond_real_equipment_is_infeasible_and_names_the_range() {
    let rig = RiggingModel::thesis(&lw2x(), &lw2x_correction()).unwrap();
    // The case: a span of +5 m (1.58 → 6.58 m).
    let wide = by_seat(&[RiggingChange { span_m: 5.0, ..RiggingChange::NONE }]);
    let text: Vec<String> = rig.violations(&wide).unwrap().iter().map(ToString::to_string).collect();
    assert!(text.iter().any(|t| t.contains("rower 1") && t.contains("span = 6.58") && t.contains("1.3–1.8 m for a scull")), "{text:#?}");
    assert!(rig.evaluate(&wide).is_err());
    // Made up: a scull lengthened to a sweep oar's 3.70 m, and an inboard of 0.70 m.
    for change in [RiggingChange { oar_length_m: 0.82, ..RiggingChange::NONE }, RiggingChange { inboard_m: -0.18, ..RiggingChange::NONE }] {
        let text: Vec<String> = rig.violations(&by_seat(&[change])).unwrap().iter().map(ToString::to_string).collect();
        assert!(text.iter().any(|t| t.contains("the range of real equipment")), "{change:?}: {text:#?}");
    }
    // Inside the ranges nothing changes: ±4 cm of span, ±2 cm of oar.
    for change in [RiggingChange { span_m: 0.04, ..RiggingChange::NONE }, RiggingChange { oar_length_m: -0.02, ..RiggingChange::NONE }] {
        assert!(rig.violations(&by_seat(&[change])).unwrap().is_empty(), "{change:?}");
    }
    // The session's rigging is measured: with ranges that exclude it, the
    // unchanged crew is still feasible, while any change of that parameter is not.
    let narrow = rowdyn_rigging::Limits {
        equipment: rowdyn_rigging::EquipmentRanges { span_m: [1.70, 1.80], ..Default::default() },
        ..Default::default()
    };
    let options = RiggingOptions { mode: Mode::ForceConstrained, limits: narrow, ..Default::default() };
    let strict = RiggingModel::with_options(&lw2x(), &lw2x_correction(), options).unwrap();
    assert!(strict.violations(&CrewChange::none()).unwrap().is_empty());
    assert!(strict.evaluate(&CrewChange::none()).is_ok());
    assert!(!strict.violations(&by_seat(&[RiggingChange { span_m: 0.01, ..RiggingChange::NONE }])).unwrap().is_empty());
}
