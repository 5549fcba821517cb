//! The convex programs checked against each other, against a brute-force
//! grid search and against a dense least-squares solve, and the affine map
//! against the model it was built from.

mod common;

use faer::prelude::SolveLstsq;
use rowdyn_calibration::{
    bounded_least_squares, calibrate, objective_value, solve, AffineResiduals, Bounds, CalibrationSettings, Interval, Objective,
    SolveStatus, SolverSettings, Variant, Weights,
};
use rowdyn_dynamics::FootCorrection;

#[test]
fn affine_map_reproduces_the_model_exactly() {
    let (model, _) = common::model(common::spec("lw2x_32"));
    for variant in [Variant::Measured, Variant::Modelled] {
        let map = AffineResiduals::from_model(&model, variant, "lw2x").expect("map");
        assert_eq!(map.parameters(), 4);
        assert_eq!(map.samples(), model.samples());
        assert!(map.has_velocity());
        for p in [[1.0, 0.0, 1.0, 0.0], [0.93, -60.0, 1.06, -10.0], [1.2, 100.0, 0.8, -100.0]] {
            let e = model.evaluate(&FootCorrection::from_parameters(&model.crew, &p).expect("2N parameters"), variant).expect("evaluate");
            for (k, (m, x)) in model.measured_boat_accel().iter().zip(&e.boat_accel).enumerate() {
                let r = map.acc_residual(&p)[k];
                assert!((r - (m - x)).abs() < 1e-10, "{variant:?} {p:?} sample {k}: {r} vs {}", m - x);
            }
            for (i, motion) in e.motions.iter().enumerate() {
                assert!((map.return_residual(&p)[i] - motion.return_error_m()).abs() < 1e-10);
                assert!((map.velocity_residual(&p)[i] - motion.velocity_mps.last().copied().unwrap_or(0.0)).abs() < 1e-10);
            }
        }
    }
}

/// Minimises `f` over the box by a grid, zoomed in around the best point.
fn grid_search(f: impl Fn(f64, f64) -> f64, b: Bounds) -> (f64, f64, f64) {
    let (mut g_lo, mut g_hi, mut o_lo, mut o_hi) = (b.gain.lo, b.gain.hi, b.offset_n.lo, b.offset_n.hi);
    let n = 80;
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for _ in 0..12 {
        for i in 0..=n {
            for j in 0..=n {
                let g = g_lo + (g_hi - g_lo) * i as f64 / n as f64;
                let o = o_lo + (o_hi - o_lo) * j as f64 / n as f64;
                let v = f(g, o);
                if v < best.0 {
                    best = (v, g, o);
                }
            }
        }
        let (dg, d_o) = (4.0 * (g_hi - g_lo) / n as f64, 4.0 * (o_hi - o_lo) / n as f64);
        g_lo = (best.1 - dg).max(b.gain.lo);
        g_hi = (best.1 + dg).min(b.gain.hi);
        o_lo = (best.2 - d_o).max(b.offset_n.lo);
        o_hi = (best.2 + d_o).min(b.offset_n.hi);
    }
    best
}

#[test]
fn programs_match_a_brute_force_grid_search_on_a_single_sculler() {
    let (model, _) = common::model(common::spec("m1x_30"));
    for variant in [Variant::Measured, Variant::Modelled] {
        let map = AffineResiduals::from_model(&model, variant, "m1x").expect("map");
        for (label, settings) in [
            ("thesis", CalibrationSettings { variant, ..CalibrationSettings::default().with_objective(Objective::Thesis) }),
            (
                "lsq",
                CalibrationSettings {
                    variant,
                    objective: Objective::LeastSquares,
                    ..CalibrationSettings::default().with_objective(Objective::Thesis)
                },
            ),
            ("balanced", CalibrationSettings { variant, ..CalibrationSettings::default() }),
            // An active bound: the offset may not go below −10 N (the truth is −20 N).
            (
                "thesis, bound",
                CalibrationSettings {
                    variant,
                    bounds: Bounds { offset_n: Interval::new(-10.0, 100.0), ..Bounds::default() },
                    ..CalibrationSettings::default().with_objective(Objective::Thesis)
                },
            ),
        ] {
            let solution = solve(std::slice::from_ref(&map), &settings).expect("solve");
            let f = |g: f64, o: f64| objective_value(std::slice::from_ref(&map), &[g, o], &settings);
            let (best, g, o) = grid_search(f, settings.bounds);
            let p = &solution.parameters;
            println!("{label} {variant:?}: clarabel {p:?} objective {:.10}, grid [{g}, {o}] objective {best:.10}", solution.objective);
            assert!((solution.objective - f(p[0], p[1])).abs() < 1e-15, "reported objective is the objective at p");
            assert!(solution.objective <= best + 1e-9 * best.max(1e-3), "{label}: {} > grid {best}", solution.objective);
            assert!((p[0] - g).abs() < 2e-5, "{label}: gain {} vs grid {g}", p[0]);
            assert!((p[1] - o).abs() < 5e-3, "{label}: offset {} vs grid {o}", p[1]);
            if label == "thesis, bound" {
                assert!((p[1] + 10.0).abs() < 1e-12, "active bound hit exactly: {}", p[1]);
            }
        }
    }
}

#[test]
fn least_squares_with_heavy_return_weight_matches_the_thesis_program() {
    // The thesis objective pins the return errors (an exact L1 penalty), so
    // it minimises the RMSE subject to r_ret = 0; least squares with a heavy
    // return weight approaches the same problem.
    for name in ["m1x_30", "m2-_36", "lw2x_32"] {
        let (model, _) = common::model(common::spec(name));
        let map = AffineResiduals::from_model(&model, Variant::Measured, name).expect("map");
        let thesis = solve(std::slice::from_ref(&map), &CalibrationSettings::default().with_objective(Objective::Thesis)).expect("socp");
        let heavy = CalibrationSettings {
            objective: Objective::LeastSquares,
            weights: Weights { return_error: 1e3, ..Weights::default() },
            ..Default::default()
        };
        let lsq = solve(std::slice::from_ref(&map), &heavy).expect("qp");
        let rmse = (map.rmse(&thesis.parameters), map.rmse(&lsq.parameters));
        println!("{name}: socp {:?} (RMSE {:.8}) vs qp {:?} (RMSE {:.8})", thesis.parameters, rmse.0, lsq.parameters, rmse.1);
        for r in map.return_residual(&lsq.parameters) {
            assert!(r.abs() < 1e-6, "{name}: heavy-weight return error {r}");
        }
        assert!((rmse.0 - rmse.1).abs() < 1e-6 * rmse.0.max(1e-3), "{name}: RMSE {rmse:?}");
        if name != "lw2x_32" {
            // The double's split between its rowers is ill-conditioned (see twin_single.rs);
            // its RMSE agrees, its parameters only roughly.
            for (a, b) in thesis.parameters.iter().zip(&lsq.parameters) {
                assert!((a - b).abs() < 1e-3 * (1.0 + a.abs()), "{name}: {a} vs {b}");
            }
        }
    }
}

#[test]
fn compression_and_offset_scaling_do_not_change_the_solution() {
    let (model, _) = common::model(common::spec("m2-_36"));
    let map = AffineResiduals::from_model(&model, Variant::Measured, "m2-").expect("map");
    for base in [
        CalibrationSettings::default().with_objective(Objective::Thesis),
        CalibrationSettings { objective: Objective::LeastSquares, ..Default::default() },
        CalibrationSettings::default(),
    ] {
        let reference =
            solve(std::slice::from_ref(&map), &CalibrationSettings { compress: false, offset_scale_n: 1.0, ..base }).expect("plain");
        for (compress, scale) in [(true, 1.0), (false, 100.0), (true, 100.0), (true, 1000.0)] {
            let s = solve(std::slice::from_ref(&map), &CalibrationSettings { compress, offset_scale_n: scale, ..base }).expect("solve");
            for (a, b) in s.parameters.iter().zip(&reference.parameters) {
                assert!((a - b).abs() < 2e-4 * (1.0 + b.abs()), "{:?} compress {compress} scale {scale}: {a} vs {b}", base.objective);
            }
            assert!((s.objective - reference.objective).abs() < 1e-8 * reference.objective.max(1e-6));
        }
    }
}

#[test]
fn least_squares_matches_a_dense_solve_when_no_bound_is_active() {
    let (model, _) = common::model(common::spec("w4x_34"));
    let map = AffineResiduals::from_model(&model, Variant::Measured, "w4x").expect("map");
    let free = Interval::new(f64::NEG_INFINITY, f64::INFINITY);
    let settings = CalibrationSettings { bounds: Bounds { gain: free, offset_n: free }, ..CalibrationSettings::default() };
    let qp = solve(std::slice::from_ref(&map), &settings).expect("qp");
    // The same weighted rows, solved densely by faer's QR.
    let n = map.parameters();
    // The balanced objective is least squares with its own weights.
    let program = settings.program();
    assert_eq!(program.objective, rowdyn_calibration::Objective::LeastSquares);
    let w_acc = program.weights.acceleration_weight(map.samples());
    let w_vel = program.velocity_weight_s.unwrap_or(0.0);
    let mut rows: Vec<(Vec<f64>, f64)> = Vec::new();
    for i in 0..map.samples() {
        rows.push(((0..n).map(|k| w_acc * map.acc_columns[k][i]).collect(), -w_acc * map.acc_constant[i]));
    }
    for i in 0..map.rowers() {
        rows.push(((0..n).map(|k| map.return_columns[k][i]).collect(), -map.return_constant[i]));
        rows.push(((0..n).map(|k| w_vel * map.velocity_columns[k][i]).collect(), -w_vel * map.velocity_constant[i]));
    }
    let a = faer::Mat::<f64>::from_fn(rows.len(), n, |i, k| rows[i].0[k]);
    let b = faer::Mat::<f64>::from_fn(rows.len(), 1, |i, _| rows[i].1);
    let x = a.qr().solve_lstsq(&b);
    for k in 0..n {
        let dense = x[(k, 0)];
        assert!((qp.parameters[k] - dense).abs() < 1e-6 * (1.0 + dense.abs()), "parameter {k}: {} vs {dense}", qp.parameters[k]);
    }
}

#[test]
fn bounded_least_squares_finds_the_constrained_optimum() {
    // min (x − 2)² + (y + 1)² + (x + y − 3)²  with 0 ≤ x ≤ 1, y ≥ 0:
    // x = 1 (active), y: d/dy → (y + 1) + (y − 2) = 0 → y = 0.5.
    let columns = vec![vec![1.0, 0.0, 1.0], vec![0.0, 1.0, 1.0]];
    let r = vec![-2.0, 1.0, -3.0];
    let bounds = [Interval::new(0.0, 1.0), Interval::new(0.0, f64::INFINITY)];
    let (x, report) = bounded_least_squares(&columns, &r, &bounds, &SolverSettings::default()).expect("qp");
    assert_eq!(report.status, SolveStatus::Solved);
    assert!((x[0] - 1.0).abs() < 1e-12, "{x:?}");
    assert!((x[1] - 0.5).abs() < 1e-8, "{x:?}");
}

#[test]
fn calibrate_reports_the_solver_and_the_objective() {
    let (model, _) = common::model(common::spec("m1x_30"));
    let c = calibrate(&model, &CalibrationSettings::default().with_objective(Objective::Thesis)).expect("calibration");
    assert_eq!(c.solver.status, SolveStatus::Solved);
    assert!((c.solver.tolerance - 1e-10).abs() < 1e-20);
    let map = AffineResiduals::from_model(&model, Variant::Measured, "m1x").expect("map");
    assert!((c.objective - map.thesis_objective(&c.parameters())).abs() < 1e-15);
    assert!((c.rmse_mps2_after - map.rmse(&c.parameters())).abs() < 1e-15);
    assert!((c.rmse_mps2_before - map.rmse(&[1.0, 0.0])).abs() < 1e-15);
    // The foot-force change: 100·Σ_drive|F' − F| / Σ_drive|F|.
    let r = &model.rowers[0];
    let finish = r.angle_rad.iter().enumerate().fold((0, f64::MIN), |b, (k, a)| if *a > b.1 { (k, *a) } else { b }).0;
    let foot = r.foot_n.as_deref().expect("foot");
    let (g, o) = (c.rowers[0].gain, c.rowers[0].offset_n);
    let change: f64 = foot[..=finish].iter().map(|f| ((g - 1.0) * f + o).abs()).sum();
    let total: f64 = foot[..=finish].iter().map(|f| f.abs()).sum();
    assert!((c.rowers[0].foot_force_change_pct - 100.0 * change / total).abs() < 1e-9);
    println!("m1x: foot force changed by {:.2} % over the drive", c.rowers[0].foot_force_change_pct);
}

#[test]
fn a_point_interval_fixes_a_parameter() {
    // Gains held at 1: only the offsets are fitted.
    let (model, _) = common::model(common::spec("lw2x_32"));
    for base in [CalibrationSettings::default().with_objective(Objective::Thesis), CalibrationSettings::default()] {
        let settings = CalibrationSettings { bounds: Bounds { gain: Interval::new(1.0, 1.0), ..Bounds::default() }, ..base };
        let c = calibrate(&model, &settings).expect("calibration");
        assert_eq!(c.solver.status, SolveStatus::Solved);
        for r in &c.rowers {
            assert!((r.gain - 1.0).abs() < 1e-15 && r.gain_at_bound);
            assert!(r.offset_n.abs() > 1.0, "the offsets still move: {}", r.offset_n);
        }
    }
}
