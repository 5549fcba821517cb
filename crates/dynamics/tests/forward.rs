#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs)]
//! The forward simulation with a slipping blade (docs/model.md §8): periodic
//! steady state, energy closure, and the three traps of measured data.

use std::path::PathBuf;

use rowdyn_dynamics::{
    solve_periodic, Blade, BladeLaw, CrewModel, DriveEndKind, Effort, FootCorrection, ForceCurve, ForwardBaseline, ForwardCrew,
    ForwardSettings, ProcessSettings, SimulationFailure, SolveOptions, Variant,
};

use rowdyn_session::Session;

fn session(dir: &str, file: &str) -> CrewModel {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/sessions").join(dir).join(file);
    Session::load(&path).unwrap().crew_model(&ProcessSettings::default()).unwrap()
}

/// The double with its true foot-force correction (the twin's sensor error).
fn double() -> (CrewModel, ForwardBaseline) {
    let model = session("lw2x_32", "lw2x_32.ron");
    let correction = FootCorrection::from_gains_offsets(&model.crew, &[0.99, 0.947], &[-43.5, -52.1]).unwrap();
    let motions = model.evaluate(&correction, Variant::Measured).unwrap().motions;
    let blades = vec![Blade { law: BladeLaw::Pope, c2_n_s2_per_m2: 60.0 }; 2];
    let base = ForwardBaseline::from_model(&model, &motions, &blades).unwrap();
    (model, base)
}

#[test]
fn baseline_double_reaches_a_periodic_state_that_closes_its_energy() {
    let (_, base) = double();
    let settings = ForwardSettings::default();
    let state =
        solve_periodic(&base.crew, &settings, &SolveOptions { start_speed_mps: Some(base.start_speed_mps), ..Default::default() }).unwrap();
    let r = &state.result;
    eprintln!(
        "v0 {:.4} mean {:.4} (measured {:.4}) iterations {} steps {} step {:.2e} s efforts {:?}",
        state.start_speed_mps, r.mean_speed_mps, base.mean_speed_mps, state.iterations, r.steps, state.step_s, state.efforts
    );
    for a in &r.rowers {
        eprintln!("{a:?}");
    }
    eprintln!(
        "handle {:.3} slip {:.3} prop {:.3} drag {:.3} crew {:.3} closure {:.3e}",
        r.handle_j(),
        r.slip_j(),
        r.prop_j(),
        r.drag_j,
        r.crew_j(),
        r.closure_j()
    );
    assert!(state.residual_mps <= settings.tolerance_mps, "{}", state.residual_mps);
    assert!(state.work_residual <= settings.tolerance_relative);
    for (a, rower) in r.rowers.iter().zip(&base.crew.rowers) {
        let Effort::Work(target) = rower.effort else { panic!() };
        assert!((a.handle_j - target).abs() <= settings.tolerance_relative * target);
        assert!(a.slip_j > 0.0 && a.prop_j > 0.0);
    }
    // docs/model.md §8: W_handle = W_slip + W_drag + W_crew over a periodic stroke.
    assert!(r.closure_j().abs() <= 1e-4 * r.handle_j(), "closure {} of {}", r.closure_j(), r.handle_j());
    // The boat's own balance W_prop = W_drag + W_crew.
    assert!((r.prop_j() - r.drag_j - r.crew_j()).abs() <= 1e-4 * r.handle_j());
    // A plausible speed for a lightweight double at this work.
    assert!(r.mean_speed_mps > 3.5 && r.mean_speed_mps < 5.5, "{}", r.mean_speed_mps);
}

#[test]
fn speed_target_fits_a_blade_factor() {
    let (_, base) = double();
    let settings = ForwardSettings::default();
    let state = solve_periodic(
        &base.crew,
        &settings,
        &SolveOptions { start_speed_mps: Some(base.start_speed_mps), speed_target_mps: Some(base.mean_speed_mps), ..Default::default() },
    )
    .unwrap();
    eprintln!("factor {:.4} iterations {}", state.blade_factor, state.iterations);
    assert!((state.result.mean_speed_mps - base.mean_speed_mps).abs() <= 1e-9 * base.mean_speed_mps);
    assert!(state.blade_factor > 0.0);
    // Warm start from the solution and its Jacobian: converged at once.
    let again = solve_periodic(
        &base.crew,
        &settings,
        &SolveOptions {
            start_speed_mps: Some(state.start_speed_mps),
            efforts: Some(state.efforts.clone()),
            blade_factor: state.blade_factor,
            jacobian: None,
            step_s: Some(state.step_s),
            ..Default::default()
        },
    )
    .unwrap();
    assert!((again.result.mean_speed_mps - base.mean_speed_mps).abs() < 1e-8);
}

/// A crew whose handle force is exactly 0 at the catch (trap 1) and turns
/// negative before the finish (trap 3).
fn analytic_crew(negative_finish: bool) -> ForwardCrew {
    let (_, base) = double();
    let mut crew = base.crew;
    for r in &mut crew.rowers {
        let values: Vec<f64> = (0..=100)
            .map(|j| {
                let s = j as f64 / 100.0;
                let f = 380.0 * (std::f64::consts::PI * s).sin().powi(2);
                if negative_finish && s > 0.9 {
                    f - 2500.0 * (s - 0.9)
                } else {
                    f
                }
            })
            .collect();
        assert!(values[0].abs() < 1e-12);
        r.profile.force = ForceCurve::from_values(values).unwrap();
    }
    crew
}

#[test]
fn a_drive_with_no_force_at_the_catch_still_starts() {
    let crew = analytic_crew(false);
    let state = solve_periodic(&crew, &ForwardSettings::default(), &SolveOptions::default()).unwrap();
    for a in &state.result.rowers {
        assert_eq!(a.drive_end.kind, DriveEndKind::Finish, "{a:?}");
        assert!((a.drive_end.share - 1.0).abs() < 1e-12);
        assert!(a.drive_end.time_s > 0.3 && a.drive_end.time_s < 1.2, "{a:?}");
    }
    // Without the floor the oar never leaves the catch.
    let settings = ForwardSettings { catch_floor_share: 0.0, ..ForwardSettings::default() };
    let err = solve_periodic(&crew, &settings, &SolveOptions::default()).unwrap_err();
    assert!(matches!(err, SimulationFailure::DriveTooLong { .. }), "{err}");
    assert!(err.to_string().contains("rower 1") && err.to_string().contains("never reaches the finish"), "{err}");
}

#[test]
fn a_negative_force_near_the_finish_ends_the_drive_where_the_oar_turns() {
    let crew = analytic_crew(true);
    let state = solve_periodic(&crew, &ForwardSettings::default(), &SolveOptions::default()).unwrap();
    for a in &state.result.rowers {
        assert_eq!(a.drive_end.kind, DriveEndKind::OarTurned, "{a:?}");
        assert!(a.drive_end.share > 0.9 && a.drive_end.share < 1.0, "{a:?}");
        assert!(a.drive_end.angle_velocity.abs() < 1e-9);
    }
    let r = &state.result;
    assert!(r.closure_j().abs() <= 1e-4 * r.handle_j(), "{}", r.closure_j());
}

#[test]
fn a_drive_that_cannot_finish_is_a_failure_naming_the_rower() {
    let (_, mut base) = double();
    // A tiny handle force against a huge blade never gets the oar through.
    base.crew.rowers[1].effort = Effort::Force(0.01);
    base.crew.rowers[0].effort = Effort::Force(1.0);
    let err = solve_periodic(&base.crew, &ForwardSettings::default(), &SolveOptions::default()).unwrap_err();
    let text = err.to_string();
    assert!(text.contains("rower 2"), "{text}");
    assert!(text.contains("never reaches the finish") || text.contains("stops"), "{text}");
    // A blade without area.
    let (_, mut base) = double();
    base.crew.rowers[0].blade.c2_n_s2_per_m2 = 0.0;
    let err = solve_periodic(&base.crew, &ForwardSettings::default(), &SolveOptions::default()).unwrap_err();
    assert!(err.to_string().contains("rower 1") && err.to_string().contains("C2"), "{err}");
}

#[test]
fn rosenbrock_and_rk4_agree() {
    use rowdyn_dynamics::Integrator;
    let (_, base) = double();
    let solve = |integrator, h: f64| {
        let settings = ForwardSettings { integrator, rosenbrock_step_s: h, ..ForwardSettings::default() };
        solve_periodic(&base.crew, &settings, &SolveOptions { start_speed_mps: Some(base.start_speed_mps), ..Default::default() }).unwrap()
    };
    let rk4 = solve(Integrator::Rk4, 0.0);
    for (integrator, h) in [(Integrator::Ros34pw2, 0.0025), (Integrator::Ros2, 0.0005), (Integrator::Ros34pw2, 0.01)] {
        let ros = solve(integrator, h);
        let (a, b) = (&rk4.result, &ros.result);
        eprintln!(
            "{integrator:?} h {h}: mean {:.6} vs RK4 {:.6} ({:+.2e}), slip {:.3} vs {:.3}, closure {:.2e} J of {:.1}, steps {} vs {}, iterations {}",
            b.mean_speed_mps,
            a.mean_speed_mps,
            b.mean_speed_mps / a.mean_speed_mps - 1.0,
            b.slip_j(),
            a.slip_j(),
            b.closure_j(),
            b.handle_j(),
            b.steps,
            a.steps,
            ros.iterations
        );
        if h <= 0.0025 {
            assert!((b.mean_speed_mps / a.mean_speed_mps - 1.0).abs() < 1e-5);
            assert!(b.closure_j().abs() < 1e-4 * b.handle_j(), "{}", b.closure_j());
        }
    }
}

#[test]
fn a_rower_rowing_later_keeps_her_work_and_the_audit_closes() {
    // Her profiles moved in time (a catch shift): catch, finish
    // and recovery paths later by 25 ms, her force over the drive kept.
    let (_, base) = double();
    let settings = ForwardSettings::default();
    let options = SolveOptions { start_speed_mps: Some(base.start_speed_mps), ..Default::default() };
    let state = solve_periodic(&base.crew, &settings, &options).unwrap();
    let p = &base.crew.rowers[0].profile;
    assert_eq!(p.delayed(0.0), *p);
    let late = p.delayed(0.025);
    assert!((late.catch_s - p.catch_s - 0.025).abs() < 1e-15 && (late.finish_s - p.finish_s - 0.025).abs() < 1e-15);
    assert_eq!((late.force.clone(), late.com.clone(), late.handle_catch_m), (p.force.clone(), p.com.clone(), p.handle_catch_m));
    for k in 0..20 {
        let t = k as f64 * 0.093;
        assert!((late.handle_path.eval(t + 0.025).0 - p.handle_path.eval(t).0).abs() < 1e-12);
        assert!((late.com_path.eval(t + 0.025).0 - p.com_path.eval(t).0).abs() < 1e-12);
    }
    let mut crew = base.crew.clone();
    crew.rowers[0].profile = late;
    let moved = solve_periodic(&crew, &settings, &options).unwrap();
    let r = &moved.result;
    for (a, rower) in r.rowers.iter().zip(&crew.rowers) {
        let Effort::Work(target) = rower.effort else { panic!() };
        assert!((a.handle_j - target).abs() <= 1e-9 * target, "{} vs {target}", a.handle_j);
    }
    assert!(r.closure_j().abs() <= 1e-4 * r.handle_j(), "closure {} of {}", r.closure_j(), r.handle_j());
    // Out of time costs little (the mean speed within 0.5 %), never gives energy.
    let (v0, v1) = (state.result.mean_speed_mps, r.mean_speed_mps);
    eprintln!("bow 25 ms late: {v0:.5} → {v1:.5} m/s");
    assert!((v1 - v0).abs() < 5e-3 * v0 && (v1 - v0).abs() > 1e-9, "{v0} vs {v1}");
    // Both rowers later by the same time: the same stroke, started later.
    let mut both = base.crew.clone();
    for r in &mut both.rowers {
        r.profile = r.profile.delayed(0.025);
    }
    let all = solve_periodic(&both, &settings, &options).unwrap();
    assert!((all.result.mean_speed_mps - v0).abs() < 1e-7, "{} vs {v0}", all.result.mean_speed_mps);
}

#[test]
fn the_coast_in_momentum_form_matches_a_coast_sixty_times_finer() {
    // docs/model.md §8's boat equation while every blade is out of the water,
    // integrated as `P = m_sys*·v + Σ m_r*·u̇_r`: on the double and on the
    // hard stop of the analytic crew, its 35 steps of the recovery give the
    // mean speed, the work and the closure of a coast stepped 60 times finer
    // (in the form of (4.18), with `ü_r` driving the hull, the same steps
    // were 2e-5 m/s off on the slip twin, and 10 ms steps were).
    for (name, crew) in [("double", double().1.crew), ("hard stop", analytic_crew(true))] {
        let coarse = ForwardSettings::default();
        let fine = ForwardSettings { recovery_steps: 2000, coast_max_step_s: 0.0005, ..coarse };
        let options = SolveOptions::default();
        let a = solve_periodic(&crew, &coarse, &options).unwrap();
        let b = solve_periodic(&crew, &fine, &SolveOptions { step_s: Some(a.step_s), ..options.clone() }).unwrap();
        let (ra, rb) = (&a.result, &b.result);
        let dv = ra.mean_speed_mps - rb.mean_speed_mps;
        eprintln!("{name}: Δv̄ {dv:+.2e} m/s, steps {} vs {}, closure/W {:.1e}", ra.steps, rb.steps, ra.closure_j() / ra.handle_j());
        assert!(dv.abs() < 1e-6, "{name}: {dv:e}");
        assert!((ra.crew_j() - rb.crew_j()).abs() < 1e-5 * ra.handle_j(), "{name}: W_crew {} vs {}", ra.crew_j(), rb.crew_j());
        assert!(ra.closure_j().abs() < 2e-5 * ra.handle_j(), "{name}: closure {}", ra.closure_j());
    }
}

/// Eight drives that end within one step (the double's rowers four times
/// over, each catch 0.4 ms after the last): each is located at her own
/// finish, in the order of the catches, although only the rowers whose
/// guessed finish is near the earliest are located at each step.
#[test]
fn drives_ending_within_one_step_each_end_at_their_own_finish_in_turn() {
    let (_, base) = double();
    let mut crew = base.crew.clone();
    crew.rowers = (0..8)
        .map(|k| {
            let mut r = base.crew.rowers[k % 2].clone();
            r.seat = rowdyn_signal::Seat::new(k + 1).unwrap();
            r.profile = r.profile.delayed(0.0004 * k as f64);
            r
        })
        .collect();
    crew.system_star_kg *= 4.0;
    crew.drag_c1 *= 4.0;
    let efforts = vec![1.0; 8];
    let result =
        rowdyn_dynamics::simulate_period(&crew, &ForwardSettings::default(), base.start_speed_mps, &efforts, 1.0, 0.004, false).unwrap();
    let mut ends = Vec::new();
    for (k, (a, r)) in result.rowers.iter().zip(&crew.rowers).enumerate() {
        let p = &r.profile;
        let finish = ((p.handle_catch_m + p.handle_travel_m + r.handle_shift_m) / r.oar.inboard_star_m).asin();
        assert_eq!(a.drive_end.kind, DriveEndKind::Finish, "{a:?}");
        assert!((a.drive_end.angle_rad - finish).abs() < 1e-10, "rower {}: {} against {finish}", k + 1, a.drive_end.angle_rad);
        ends.push(p.catch_s + a.drive_end.time_s);
    }
    // Each of the double's rowers four times, 0.8 ms later each time: her
    // drives end in turn, the four within one step of 4 ms.
    for k in 0..2 {
        let own: Vec<f64> = ends.iter().skip(k).step_by(2).copied().collect();
        assert!(own.windows(2).all(|w| w[1] > w[0]), "{own:?}");
        assert!(own[3] - own[0] < 0.004, "{own:?}");
    }
}

/// Newton's trials at the finish (`finish_by_newton`, the rigging model's)
/// find the same drive ends as the regula falsi, to its tolerance, in the
/// double and in eight drives that end within one step.
#[test]
fn newtons_finish_is_the_regula_falsis() {
    let (_, base) = double();
    let mut eight = base.crew.clone();
    eight.rowers = (0..8)
        .map(|k| {
            let mut r = base.crew.rowers[k % 2].clone();
            r.seat = rowdyn_signal::Seat::new(k + 1).unwrap();
            r.profile = r.profile.delayed(0.0004 * k as f64);
            r
        })
        .collect();
    eight.system_star_kg *= 4.0;
    eight.drag_c1 *= 4.0;
    let newton = ForwardSettings { finish_by_newton: true, ..ForwardSettings::default() };
    for crew in [&base.crew, &eight] {
        let efforts = vec![1.0; crew.rowers.len()];
        let run = |settings: &ForwardSettings| {
            rowdyn_dynamics::simulate_period(crew, settings, base.start_speed_mps, &efforts, 1.0, 0.004, false).unwrap()
        };
        let (falsi, newton) = (run(&ForwardSettings::default()), run(&newton));
        for (a, b) in falsi.rowers.iter().zip(&newton.rowers) {
            assert_eq!((a.drive_end.kind, b.drive_end.kind), (DriveEndKind::Finish, DriveEndKind::Finish));
            assert!((a.drive_end.time_s - b.drive_end.time_s).abs() < 1e-12, "{a:?} vs {b:?}");
            assert!((a.drive_end.angle_rad - b.drive_end.angle_rad).abs() < 1e-13, "{a:?} vs {b:?}");
        }
        assert!((falsi.mean_speed_mps - newton.mean_speed_mps).abs() < 1e-12);
        assert!((falsi.end_speed_mps - newton.end_speed_mps).abs() < 1e-12);
    }
}
