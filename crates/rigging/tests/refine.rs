#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs)]
mod common;

use common::{by_seat, inboard_grid, lw2x, lw2x_correction, seat};
use rowdyn_rigging::{refine_best, Axis, Bound, Grid, Mode, Param, RefineOptions, RiggingChange, RiggingModel, RiggingOptions};

#[test]
fn inboard_optimum_is_on_the_upper_bounds() {
    for mode in [Mode::ForceConstrained, Mode::PowerConstrained, Mode::PeriodicDrag] {
        let rig = RiggingModel::with_options(&lw2x(), &lw2x_correction(), RiggingOptions { mode, ..Default::default() }).unwrap();
        let best = refine_best(&rig, &inboard_grid(), &RefineOptions { threads: 2, ..Default::default() }).unwrap();
        assert_eq!(best.values, vec![0.04, 0.04], "{mode:?}");
        assert_eq!(best.grid_best.index, 8);
        for a in &best.axes {
            assert_eq!(a.bound, Bound::Upper, "{mode:?} {a:?}");
            assert!(a.bound.on_bound());
            assert_eq!((a.min_m, a.max_m), (-0.04, 0.04));
            assert!((a.step_m - 0.04 / 64.0).abs() < 1e-15);
        }
        let c = RiggingChange { inboard_m: 0.04, ..RiggingChange::NONE };
        let direct = rig.evaluate(&by_seat(&[c, c])).unwrap();
        assert!((best.mean_speed_mps - direct.mean_speed_mps).abs() < 1e-9);
        assert_eq!(best.work_j.len(), 2);
        assert!(best.evaluations > 9);
    }
}

#[test]
fn refinement_leaves_the_grid_points_when_the_optimum_is_between_them() {
    // Foot stretcher of both rowers over ±0.3 m. On this fixture the speed
    // rises towards the bow up to ≈ +0.16 m and falls beyond it (the finish
    // angle θ' = asin(u'/l_in*') grows and cos θ' shrinks the propulsive
    // part), and both ends (±0.3 m) leave the handle out of reach. The
    // grid's best is (+0.1, +0.1); refinement finds the interior optimum.
    let rig = RiggingModel::thesis(&lw2x(), &lw2x_correction()).unwrap();
    let v = vec![-0.3, -0.1, 0.1, 0.3];
    let grid = Grid::new(
        vec![Axis::new(seat(1), Param::FootStretcher, v.clone()), Axis::new(seat(2), Param::FootStretcher, v)],
        &[seat(1), seat(2)],
        1000,
    )
    .unwrap();
    let best = refine_best(&rig, &grid, &RefineOptions { threads: 2, ..Default::default() }).unwrap();
    assert!(best.mean_speed_mps >= best.grid_best.mean_speed_mps);
    assert!(best.mean_speed_mps > best.grid_best.mean_speed_mps + 1e-3);
    for a in &best.axes {
        assert_eq!(a.bound, Bound::Interior, "{a:?}");
        assert!(a.value_m > 0.14 && a.value_m < 0.18, "{a:?}");
    }
}

#[test]
fn bounded_optimiser_over_an_eights_inboards() {
    use rowdyn_calibration::{calibrate, CalibrationSettings};
    use rowdyn_rigging::{optimise_bounded, OptimiseOptions};
    let crew = common::model("m8+_36", "m8__36.ron");
    let correction = calibrate(&crew, &CalibrationSettings::default()).unwrap().correction();
    let seats: Vec<rowdyn_dynamics::Seat> = crew.rowers.iter().map(|r| r.seat).collect();
    let axes: Vec<Axis> = seats.iter().map(|s| Axis::new(*s, Param::Inboard, vec![-0.04, 0.04])).collect();
    let grid = Grid::new(axes, &seats, u64::MAX).unwrap();
    for mode in [Mode::ForceConstrained, Mode::Hydrodynamic] {
        let rig = RiggingModel::with_options(&crew, &correction, RiggingOptions { mode, ..Default::default() }).unwrap();
        let options = OptimiseOptions { threads: 2, resolution: 1.0 / 64.0, ..Default::default() };
        let best = optimise_bounded(&rig, &grid, &options).unwrap();
        eprintln!(
            "{mode:?}: {:.4} → {:.4} m/s in {} evaluations, inboards {:?}, bounds {:?}",
            best.grid_best.mean_speed_mps,
            best.mean_speed_mps,
            best.evaluations,
            best.values.iter().map(|v| format!("{:+.1}", v * 100.0)).collect::<Vec<_>>(),
            best.axes.iter().map(|a| a.bound).collect::<Vec<_>>()
        );
        assert!(best.mean_speed_mps >= best.grid_best.mean_speed_mps);
        assert!(best.evaluations < 2000, "{}", best.evaluations);
        assert!(best.audit.is_some());
        // No single axis improves by its final step: a local optimum on the box.
        let change_of = |x: &[f64]| {
            let mut c = vec![RiggingChange::NONE; seats.len()];
            for (i, v) in x.iter().enumerate() {
                c[i].inboard_m = *v;
            }
            common::by_seat(&c)
        };
        let speed = rig.evaluate(&change_of(&best.values)).unwrap().mean_speed_mps;
        assert!((speed - best.mean_speed_mps).abs() < 1e-8);
        for (k, a) in best.axes.iter().enumerate() {
            for sign in [-1.0, 1.0] {
                let mut x = best.values.clone();
                x[k] = (x[k] + sign * 2.0 * a.step_m).clamp(a.min_m, a.max_m);
                if let Ok(o) = rig.evaluate(&change_of(&x)) {
                    assert!(o.mean_speed_mps <= speed + 1e-7, "{mode:?} axis {k}: {} > {speed}", o.mean_speed_mps);
                }
            }
            assert_eq!(a.bound == Bound::Upper || a.bound == Bound::Lower, a.bound.on_bound());
        }
        if mode == Mode::ForceConstrained {
            // §7: a longer inboard always wins — every axis on its upper bound.
            assert!(best.axes.iter().all(|a| a.bound == Bound::Upper), "{:?}", best.axes);
        }
    }
}
