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
    let rig = RiggingModel::new(&lw2x(), &lw2x_correction()).unwrap();
    let v = vec![-0.3, -0.1, 0.1, 0.3];
    let grid = Grid::new(
        vec![
            Axis { seat: seat(1), param: Param::FootStretcher, values: v.clone() },
            Axis { seat: seat(2), param: Param::FootStretcher, values: v },
        ],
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
