#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs)]
//! The "beyond the thesis" modes of docs/model.md §7: power-constrained rower and
//! periodic steady state with drag from the predicted speed.
mod common;

use common::{by_seat, inboard_grid, lw2x, lw2x_correction, seat};
use rowdyn_rigging::{run_sweep, Infeasible, Mode, RiggingChange, RiggingModel, RiggingOptions};

fn change(inboard: f64, foot: f64) -> RiggingChange {
    RiggingChange { inboard_m: inboard, foot_stretcher_m: foot, ..RiggingChange::NONE }
}

fn rig(mode: Mode) -> RiggingModel {
    RiggingModel::with_options(&lw2x(), &lw2x_correction(), RiggingOptions { mode, ..Default::default() }).unwrap()
}

/// The CSV's speeds, at its 6 decimals (`rowdyn_rigging::precision`): compared to 5e-7.
fn csv_speeds(text: &str) -> Vec<f64> {
    text.lines().skip(1).map(|l| l.split(',').nth(3).unwrap().parse().unwrap()).collect()
}

#[test]
fn power_constrained_no_change_is_the_baseline() {
    let force = rig(Mode::ForceConstrained);
    let power = rig(Mode::PowerConstrained);
    let a = force.evaluate(&by_seat(&[])).unwrap();
    let b = power.evaluate(&by_seat(&[])).unwrap();
    assert!((b.mean_speed_mps - power.baseline_mean_speed_mps()).abs() < 1e-9);
    let worst = a.boat_accel.iter().zip(&b.boat_accel).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-9, "{worst}");
    for (i, r) in b.rowers.iter().enumerate() {
        assert!((r.force_scale - 1.0).abs() < 1e-12, "{}", r.force_scale);
        assert!((r.work_j - power.baseline_work_j()[i]).abs() < 1e-9);
    }
}

#[test]
fn power_constrained_keeps_every_rowers_work() {
    let force = rig(Mode::ForceConstrained);
    let power = rig(Mode::PowerConstrained);
    let base = power.evaluate(&by_seat(&[])).unwrap();
    let cases = [change(0.04, 0.0), change(-0.04, 0.0), change(0.0, 0.05), change(0.02, -0.05), change(-0.03, 0.03)];
    for c1 in cases {
        for c2 in cases {
            let out = power.evaluate(&by_seat(&[c1, c2])).unwrap();
            let unscaled = force.evaluate(&by_seat(&[c1, c2])).unwrap();
            for (i, r) in out.rowers.iter().enumerate() {
                let w0 = power.baseline_work_j()[i];
                assert!((r.work_j - w0).abs() < 1e-9, "rower {}: {} vs {w0}", i + 1, r.work_j);
                // The work really is her baseline's: integrate the scaled power.
                let w = rowdyn_signal::periodic_cumulative_trapezoid(&r.handle_power_w, lw2x().dt_s()).last().copied().unwrap();
                assert!((w - w0).abs() < 1e-9 * w0.abs().max(1.0), "{w} vs {w0}");
                // s_i = W_baseline / W'(unscaled).
                let s = w0 / unscaled.rowers[i].work_j;
                assert!((r.force_scale - s).abs() < 1e-12, "{} vs {s}", r.force_scale);
            }
            // Still additive: the sweep's sum of scalars is the direct integration.
            let sum = power.fixed_mean_speed_mps()
                + (0..2).map(|i| power.rower_summary(seat(i + 1), &[c1, c2][i]).unwrap().speed_contribution_mps).sum::<f64>();
            assert!((sum - out.mean_speed_mps).abs() < 1e-9);
        }
    }
    assert!(base.rowers.iter().all(|r| (r.force_scale - 1.0).abs() < 1e-15));
}

#[test]
fn power_constrained_inboard_gain_compared_with_force_constrained() {
    // What the model shows (docs/model.md §7): in the force-constrained rower the
    // handle path is kept, so the handle work W = ∫F_X·u̇ + F_Y·u̇·tan θ' only
    // changes through the small y-force term — and it FALLS with a longer
    // inboard (tests/model.rs). Keeping the work at the baseline therefore
    // scales the force UP (s_i > 1) and the power-constrained speed gain of a
    // longer inboard is slightly LARGER, not smaller, than the
    // force-constrained one. The thesis' flaw (the longer inboard's extra
    // leverage costs no work) is not fixed by the work constraint alone: the
    // blade does not slip more with a shorter outboard in this model — that
    // needs the hydrodynamic blade model (docs/model.md §7, last item).
    let force = rig(Mode::ForceConstrained);
    let power = rig(Mode::PowerConstrained);
    let d = 0.01;
    let gain = |r: &RiggingModel| {
        r.evaluate(&by_seat(&[change(d, 0.0), change(d, 0.0)])).unwrap().mean_speed_mps - r.evaluate(&by_seat(&[])).unwrap().mean_speed_mps
    };
    let (gf, gp) = (gain(&force), gain(&power));
    let out = power.evaluate(&by_seat(&[change(d, 0.0), change(d, 0.0)])).unwrap();
    eprintln!(
        "per cm inboard: force-constrained {gf:+.5} m/s, power-constrained {gp:+.5} m/s, s = {:?}",
        out.rowers.iter().map(|r| r.force_scale).collect::<Vec<_>>()
    );
    assert!(gp > 0.0 && gf > 0.0);
    assert!(out.rowers.iter().all(|r| r.force_scale > 1.0));
    assert!(gp > gf);
    // But only by little: the work term is small.
    assert!((gp - gf).abs() < 0.2 * gf, "{gp} vs {gf}");
    // Foot-stretcher trend holds too.
    let bow = power.evaluate(&by_seat(&[change(0.0, 0.01), change(0.0, 0.01)])).unwrap().mean_speed_mps;
    assert!(bow > power.evaluate(&by_seat(&[])).unwrap().mean_speed_mps);
}

#[test]
fn power_constrained_sweep_keeps_work_columns_at_baseline() {
    let power = rig(Mode::PowerConstrained);
    let mut out = Vec::new();
    let s = run_sweep(&power, &inboard_grid(), 2, &mut out).unwrap();
    assert_eq!(s.feasible, 9);
    let text = String::from_utf8(out).unwrap();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        for i in 0..2 {
            let w: f64 = f[4 + i].parse().unwrap();
            assert!((w - power.baseline_work_j()[i]).abs() <= 0.005 + 1e-9, "{line}");
        }
    }
    let v = csv_speeds(&text);
    let direct = power.evaluate(&by_seat(&[change(0.04, 0.0), change(0.04, 0.0)])).unwrap().mean_speed_mps;
    assert!((v[8] - direct).abs() <= 5e-7);
    assert_eq!(s.best.unwrap().index, 8);
}

#[test]
fn periodic_no_change_is_periodic_and_close_to_the_baseline() {
    let periodic = rig(Mode::PeriodicDrag);
    let out = periodic.evaluate(&by_seat(&[])).unwrap();
    let m = periodic.samples();
    assert_eq!(out.boat_velocity.len(), m + 1);
    assert!(out.periodic_residual_mps < 1e-9, "{}", out.periodic_residual_mps);
    assert!((out.boat_velocity[m] - out.boat_velocity[0]).abs() < 1e-9);
    assert!((out.boat_velocity[0] - out.v_init_mps).abs() < 1e-15);
    // Close, not equal: the baseline's drag is C1·v|v| of the MEASURED speed
    // (v_meas + v_avg), not of its own predicted v', and the baseline's
    // v' = v_init + ∫ẍ_b is not periodic (the calibrated model leaves a net
    // impulse over the stroke: |v(T) − v(0)| ≈ 4 mm/s here, printed). The
    // periodic solution settles where the drag of its own speed cancels that
    // impulse, i.e. it shifts the mean by about m_sys*·|v(T) − v(0)| /
    // (2·C1·v̄·T) — a few mm/s on this fixture (4.521 vs 4.526 m/s).
    let force = rig(Mode::ForceConstrained).evaluate(&by_seat(&[])).unwrap();
    let base = periodic.baseline_mean_speed_mps();
    eprintln!(
        "periodic mean {:.5} m/s, baseline {base:.5} m/s (baseline non-periodicity {:.5} m/s), v_init {:.5} vs {:.5}",
        out.mean_speed_mps, force.periodic_residual_mps, out.v_init_mps, force.v_init_mps
    );
    assert!((out.mean_speed_mps - base).abs() < 0.02, "{} vs {base}", out.mean_speed_mps);
    // The returned acceleration integrates (trapezoid) to the returned speed.
    let v = rowdyn_signal::periodic_cumulative_trapezoid(&out.boat_accel, lw2x().dt_s());
    let worst = v.iter().zip(&out.boat_velocity).map(|(a, b)| (a + out.v_init_mps - b).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn periodic_trends_hold() {
    let periodic = rig(Mode::PeriodicDrag);
    let base = periodic.evaluate(&by_seat(&[])).unwrap().mean_speed_mps;
    let longer = periodic.evaluate(&by_seat(&[change(0.01, 0.0), change(0.01, 0.0)])).unwrap();
    let bow = periodic.evaluate(&by_seat(&[change(0.0, 0.01), change(0.0, 0.01)])).unwrap();
    let force = rig(Mode::ForceConstrained);
    let fbase = force.evaluate(&by_seat(&[])).unwrap().mean_speed_mps;
    eprintln!(
        "per cm: inboard {:+.5} m/s (force-constrained {:+.5}), foot {:+.5} m/s (force-constrained {:+.5})",
        longer.mean_speed_mps - base,
        force.evaluate(&by_seat(&[change(0.01, 0.0), change(0.01, 0.0)])).unwrap().mean_speed_mps - fbase,
        bow.mean_speed_mps - base,
        force.evaluate(&by_seat(&[change(0.0, 0.01), change(0.0, 0.01)])).unwrap().mean_speed_mps - fbase,
    );
    // The periodic gains are LARGER than the force-constrained ones (≈ 2×
    // for the inboard here): with v_init kept, one stroke's extra impulse
    // ΔJ only raises that stroke's mean by ~ΔJ/(2·m_sys*); in the steady
    // state it accumulates over strokes until the extra drag balances it,
    // Δv̄ ≈ ΔJ/(2·C1·v̄·T), and 2·C1·v̄·T < m_sys* for a racing shell.
    assert!(longer.mean_speed_mps > base);
    assert!(bow.mean_speed_mps > base);
    assert!(longer.periodic_residual_mps < 1e-9 && bow.periodic_residual_mps < 1e-9);
    // The sweep solves each configuration and agrees with evaluate.
    let mut out = Vec::new();
    let s = run_sweep(&periodic, &inboard_grid(), 2, &mut out).unwrap();
    assert_eq!(s.feasible, 9);
    let v = csv_speeds(&String::from_utf8(out).unwrap());
    let corner = periodic.evaluate(&by_seat(&[change(0.04, 0.0), change(0.04, 0.0)])).unwrap().mean_speed_mps;
    assert!((v[8] - corner).abs() <= 5e-7, "{} vs {corner}", v[8]);
    assert!((v[4] - base).abs() <= 5e-7);
    for a in 0..3 {
        for b in 0..2 {
            assert!(v[3 * a + b + 1] > v[3 * a + b] && v[3 * (b + 1) + a] > v[3 * b + a], "{v:?}");
        }
    }
    assert_eq!(s.best.unwrap().index, 8);
}

#[test]
fn periodic_failure_is_infeasible_with_a_reason() {
    // Without drag (C1 = 0) v(T) − v(0) is the net impulse / m, whatever
    // v_init: Newton has no slope and the configuration is infeasible.
    let mut crew = lw2x();
    crew.constants.drag_c1 = 0.0;
    let periodic =
        RiggingModel::with_options(&crew, &lw2x_correction(), RiggingOptions { mode: Mode::PeriodicDrag, ..Default::default() }).unwrap();
    let err = periodic.evaluate(&by_seat(&[])).unwrap_err();
    assert!(matches!(err, rowdyn_rigging::RiggingError::Infeasible(Infeasible::NotPeriodic { .. })), "{err:?}");
    let text = err.to_string();
    assert!(text.contains("periodic") && text.contains("C1 = 0"), "{text}");
    let mut out = Vec::new();
    let s = run_sweep(&periodic, &inboard_grid(), 1, &mut out).unwrap();
    assert_eq!(s.feasible, 0);
    let text = String::from_utf8(out).unwrap();
    assert!(!text.contains("NaN") && !text.contains("nan"));
    for line in text.lines().skip(1) {
        assert!(line.contains(",false,") && line.contains("no periodic steady state"), "{line}");
    }
}
