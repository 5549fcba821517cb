#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs)]
mod common;

use common::{by_seat, lw2x, lw2x_correction, seat};
use rowdyn_dynamics::Variant;
use rowdyn_rigging::{Infeasible, Mode, RiggingChange, RiggingError, RiggingModel, RiggingOptions};

fn change(inboard: f64, foot: f64) -> RiggingChange {
    RiggingChange { inboard_m: inboard, foot_stretcher_m: foot, ..RiggingChange::NONE }
}

#[test]
fn no_change_reproduces_the_baseline() {
    let crew = lw2x();
    let corr = lw2x_correction();
    let rig = RiggingModel::thesis(&crew, &corr).unwrap();
    let base = crew.evaluate(&corr, Variant::Measured).unwrap();
    let out = rig.evaluate(&by_seat(&[])).unwrap();
    let worst = out.boat_accel.iter().zip(&base.boat_accel).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-9, "boat accel differs by {worst}");
    let v = crew.boat_velocity(&base.boat_accel);
    let m = crew.samples();
    let mean = v[..m].iter().sum::<f64>() / m as f64;
    assert!((out.mean_speed_mps - mean).abs() < 1e-9, "{} vs {mean}", out.mean_speed_mps);
    assert!((rig.baseline_mean_speed_mps() - mean).abs() < 1e-12);
    // The sum-of-scalars route gives the same mean speed.
    let sum: f64 = rig.fixed_mean_speed_mps()
        + (0..rig.rowers()).map(|i| rig.rower_summary(seat(i + 1), &RiggingChange::NONE).unwrap().speed_contribution_mps).sum::<f64>();
    assert!((sum - mean).abs() < 1e-9, "{sum} vs {mean}");
    // Work and angles too.
    for (i, r) in out.rowers.iter().enumerate() {
        let w = crew.rowers[i].handle_work_j(crew.dt_s());
        assert!((r.work_j - w).abs() < 1e-6 * w.abs().max(1.0), "{} vs {w}", r.work_j);
        let th = &crew.rowers[i].angle_rad;
        let d = r.angle_rad.iter().zip(th).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(d < 1e-12);
    }
}

#[test]
fn thesis_5_3_differs_unchanged_but_shows_the_same_trends() {
    // docs/model.md §7: the literal (5.3) drops F_handle,Y·sin θ', so even the
    // unchanged rigging misses the baseline. On real data (thesis) it is
    // ~0.15 m/s slower; on the synthetic twin, whose inward F_handle,Y is a
    // fixed 8 % of the pull, it is ≈ 0.02 m/s slower.
    let crew = lw2x();
    let corr = lw2x_correction();
    let rig =
        RiggingModel::with_options(&crew, &corr, RiggingOptions { mode: Mode::ForceConstrained, thesis_5_3: true, ..Default::default() })
            .unwrap();
    let out = rig.evaluate(&by_seat(&[])).unwrap();
    let drop = rig.baseline_mean_speed_mps() - out.mean_speed_mps;
    eprintln!("thesis (5.3) unchanged: {drop} m/s slower than the baseline");
    assert!(drop > 1e-3, "{drop}");
    let longer = rig.evaluate(&by_seat(&[change(0.01, 0.0), change(0.01, 0.0)])).unwrap();
    let bow = rig.evaluate(&by_seat(&[change(0.0, 0.01), change(0.0, 0.01)])).unwrap();
    assert!(longer.mean_speed_mps > out.mean_speed_mps);
    assert!(bow.mean_speed_mps > out.mean_speed_mps);
    // With (5.3), P' = l_in*'·F_handle,X·cos θ'·θ̇' = F_handle,X·u̇_handle:
    // the handle work does not depend on the rigging (up to the differences).
    for i in 0..2 {
        let rel = (longer.rowers[i].work_j - out.rowers[i].work_j) / out.rowers[i].work_j;
        eprintln!("thesis (5.3) work change per cm inboard, rower {}: {rel:e}", i + 1);
        assert!(rel.abs() < 1e-3);
    }
}

#[test]
fn trends_of_inboard_and_foot_stretcher() {
    let crew = lw2x();
    let rig = RiggingModel::thesis(&crew, &lw2x_correction()).unwrap();
    let base = rig.evaluate(&by_seat(&[])).unwrap();
    let longer = rig.evaluate(&by_seat(&[change(0.01, 0.0), change(0.01, 0.0)])).unwrap();
    let bow = rig.evaluate(&by_seat(&[change(0.0, 0.01), change(0.0, 0.01)])).unwrap();
    eprintln!(
        "per cm: inboard {:+.5} m/s, work {:+.3} J of {:.1} J; foot {:+.5} m/s",
        longer.mean_speed_mps - base.mean_speed_mps,
        longer.rowers[0].work_j - base.rowers[0].work_j,
        base.rowers[0].work_j,
        bow.mean_speed_mps - base.mean_speed_mps
    );
    assert!(longer.mean_speed_mps > base.mean_speed_mps);
    assert!(bow.mean_speed_mps > base.mean_speed_mps);
    // Speed rises monotonically over ±4 cm of inboard.
    let speeds: Vec<f64> = [-0.04, -0.02, 0.0, 0.02, 0.04]
        .iter()
        .map(|d| rig.evaluate(&by_seat(&[change(*d, 0.0), change(*d, 0.0)])).unwrap().mean_speed_mps)
        .collect();
    assert!(speeds.windows(2).all(|w| w[1] > w[0]), "{speeds:?}");
    // Handle work: P' = F_handle,X·u̇ + F_handle,Y·u̇·tan θ' exactly, so the
    // work per stroke changes only through the y-force term: with the
    // rower's slight inward pull (F_Y < 0) it falls with a longer inboard,
    // the thesis' "energy balance is not preserved" finding (docs/model.md §7).
    let dt = crew.dt_s();
    for i in 0..2 {
        let k = &crew.rowers[i];
        let u_dot = rowdyn_signal::periodic_derivative(&k.handle_position_m, dt);
        let th_new = &longer.rowers[i].angle_rad;
        let predicted: f64 = (0..crew.samples()).map(|j| k.handle_y_n[j] * u_dot[j] * (th_new[j].tan() - k.angle_rad[j].tan()) * dt).sum();
        let actual = longer.rowers[i].work_j - base.rowers[i].work_j;
        eprintln!("rower {}: work change {actual:.4} J, y-force term {predicted:.4} J", i + 1);
        assert!(actual < 0.0, "handle work must fall with a longer inboard: {actual} J");
        assert!((actual - predicted).abs() < 0.05 * predicted.abs().max(0.05), "{actual} vs {predicted}");
    }
}

#[test]
fn huge_foot_stretcher_shift_is_infeasible_with_reason() {
    let crew = lw2x();
    let rig = RiggingModel::thesis(&crew, &lw2x_correction()).unwrap();
    let err = rig.evaluate(&by_seat(&[change(0.0, -0.30)])).unwrap_err();
    match &err {
        RiggingError::Infeasible(Infeasible::HandleOutOfReach { seat: s, ratio, .. }) => {
            assert_eq!(*s, seat(1));
            assert!(*ratio > 1.0);
        }
        other => panic!("{other:?}"),
    }
    let text = err.to_string();
    assert!(text.contains("rower 1") && text.contains("out of reach"), "{text}");
}

#[test]
fn validity_checks_name_rower_parameter_and_limit() {
    let crew = lw2x();
    let rig = RiggingModel::thesis(&crew, &lw2x_correction()).unwrap();
    let cases = [
        (RiggingChange { span_m: -1.3, ..RiggingChange::NONE }, "span", "hull width"),
        (RiggingChange { inboard_m: 2.5, ..RiggingChange::NONE }, "inboard", "shorter than the oar"),
        (RiggingChange { inboard_m: 0.2, ..RiggingChange::NONE }, "overlap", "must not exceed"),
        (RiggingChange { span_m: -1.08, ..RiggingChange::NONE }, "span", "smaller than the inboard"),
        (RiggingChange { foot_stretcher_m: 0.5, ..RiggingChange::NONE }, "foot_stretcher", "behind its own gate"),
        (RiggingChange { inboard_m: f64::NAN, ..RiggingChange::NONE }, "inboard", "finite"),
    ];
    for (c, param, limit) in cases {
        let e = rig.evaluate(&by_seat(&[RiggingChange::NONE, c])).unwrap_err().to_string();
        assert!(e.contains("rower 2") && e.contains(param) && e.contains(limit), "{e}");
    }
    // Neighbouring rowers' spaces.
    let e = rig
        .evaluate(&by_seat(&[
            RiggingChange { foot_stretcher_m: -0.05, ..RiggingChange::NONE },
            RiggingChange { foot_stretcher_m: 0.1, ..RiggingChange::NONE },
        ]))
        .unwrap_err()
        .to_string();
    assert!(e.contains("rowers 1 and 2"), "{e}");
}

#[test]
#[ignore = "throughput measurement; run with --ignored --nocapture"]
fn throughput() {
    use rowdyn_rigging::{run_sweep, Axis, Grid, Mode, Param};
    let crew = lw2x();
    for mode in [Mode::ForceConstrained, Mode::PowerConstrained, Mode::PeriodicDrag] {
        let rig = RiggingModel::with_options(&crew, &lw2x_correction(), RiggingOptions { mode, ..Default::default() }).unwrap();
        let axis =
            |rower, param, n: usize| Axis::new(seat(rower), param, (0..n).map(|k| -0.04 + 0.08 * k as f64 / (n - 1) as f64).collect());
        let grid = Grid::new(
            vec![
                axis(1, Param::Inboard, 40),
                axis(1, Param::FootStretcher, 25),
                axis(2, Param::Inboard, 40),
                axis(2, Param::FootStretcher, 25),
            ],
            &[seat(1), seat(2)],
            u64::MAX,
        )
        .unwrap();
        let mut sink = std::io::BufWriter::new(std::io::sink());
        let s = run_sweep(&rig, &grid, 2, &mut sink).unwrap();
        eprintln!(
            "{mode:?}: {} configurations in {:.3} s: {:.3e} configurations/s",
            s.configurations,
            s.elapsed_s,
            s.configurations as f64 / s.elapsed_s
        );
    }
}
