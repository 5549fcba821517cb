#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs)]
//! Twins that slip (docs/model.md §8): a blade law in the twin spec, the crew
//! simulated forward, its gate forces obeying the law; a second rigging.

use std::path::PathBuf;

use rowdyn_dynamics::{blade_normal_velocity, BladeLaw, CrewModel, CrewStroke, ProcessSettings, Seat};

use rowdyn_session::DataFormat;
use rowdyn_twin::{Noise, SensorError, Twin, TwinBlade, TwinChange, TwinSpec};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures")).join(name)
}

fn seat(n: usize) -> Seat {
    Seat::new(n).unwrap()
}

fn blade_spec(name: &str, law: BladeLaw) -> TwinSpec {
    let mut spec = TwinSpec::load(&fixture("twins").join(name)).unwrap();
    spec.noise = Noise::default();
    for r in &mut spec.rowers {
        r.sensor = SensorError::default();
    }
    spec.blade = Some(TwinBlade { law, c2_n_s2_per_m2: 60.0 });
    spec
}

#[test]
fn kinematic_twins_are_unchanged_without_a_blade_law() {
    // The shipped sessions were written before blade laws existed: a twin
    // without one must still write them byte for byte.
    let twin = Twin::new(TwinSpec::load(&fixture("twins/lw2x_32.ron")).unwrap()).unwrap();
    let dir = std::env::temp_dir().join(format!("rowdyn-kinematic-{}", std::process::id()));
    let manifest = twin.write_session(&dir).unwrap();
    for file in ["lw2x_32.csv", "lw2x_32.ron", "truth.json"] {
        let written = std::fs::read(dir.join(file)).unwrap();
        let shipped = std::fs::read(fixture("sessions/lw2x_32").join(file)).unwrap();
        assert!(written == shipped, "{file} differs from the shipped fixture");
    }
    assert!(manifest.ends_with("lw2x_32.ron"));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn blade_twins_without_timing_are_unchanged() {
    // Written before the slip twin rowed `timing_s` (and `force_skew`): the
    // shipped session comes back byte for byte.
    let twin = Twin::new(TwinSpec::load(&fixture("twins/lw2x_32_blade.ron")).unwrap()).unwrap();
    let dir = std::env::temp_dir().join(format!("rowdyn-blade-unchanged-{}", std::process::id()));
    twin.write_session(&dir).unwrap();
    for file in ["lw2x_32_blade.csv", "lw2x_32_blade.ron", "truth.json"] {
        let written = std::fs::read(dir.join(file)).unwrap();
        let shipped = std::fs::read(fixture("sessions/lw2x_32_blade").join(file)).unwrap();
        assert!(written == shipped, "{file} differs from the shipped fixture");
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// The slip twin's periodic stroke.
fn blade_state(spec: &TwinSpec) -> rowdyn_dynamics::PeriodicState {
    Twin::new(spec.clone()).unwrap().blade_steady_state().unwrap().1
}

/// Each rower's catch (her oar's smallest angle) in the twin's stroke, to 0.1 ms (s).
fn catch_times(state: &rowdyn_dynamics::PeriodicState, period: f64) -> Vec<f64> {
    extreme_times(state, period, false)
}

/// Each rower's catch (`finish = false`) or finish (her oar's largest angle), in `(−T/2, T/2]` to 0.1 ms (s).
fn extreme_times(state: &rowdyn_dynamics::PeriodicState, period: f64, finish: bool) -> Vec<f64> {
    let trajectory = state.result.trajectory.as_ref().unwrap();
    let n = 20_000;
    let samples: Vec<_> = (0..n).map(|k| trajectory.at(k as f64 * period / n as f64)).collect();
    (0..samples[0].rowers.len())
        .map(|i| {
            let angle = |k: usize| if finish { -samples[k].rowers[i].angle_rad } else { samples[k].rowers[i].angle_rad };
            let k = (0..n).min_by(|&a, &b| angle(a).total_cmp(&angle(b))).unwrap();
            let t = k as f64 * period / n as f64;
            if t > period / 2.0 {
                t - period
            } else {
                t
            }
        })
        .collect()
}

#[test]
fn a_blade_twin_rows_each_rowers_timing_and_force_shape() {
    let mut spec = TwinSpec::load(&fixture("twins/w4x_sync_blade.ron")).unwrap();
    spec.noise = Noise::default();
    let period = 60.0 / spec.rate_spm;
    let state = blade_state(&spec);
    let catches = catch_times(&state, period);
    for (r, t) in spec.rowers.iter().zip(&catches) {
        let (found, truth) = (t - catches[3], r.stroke.timing_s - spec.rowers[3].stroke.timing_s);
        eprintln!("seat {}: catch {:+.2} ms after the stroke seat's (timing {:+.1} ms)", r.seat, found * 1e3, truth * 1e3);
        assert!((found - truth).abs() < 5e-4, "seat {}: {found} vs {truth}", r.seat);
    }
    // The whole crew 17 ms later is the same stroke 17 ms later.
    let mut later = spec.clone();
    for r in &mut later.rowers {
        r.stroke.timing_s += 0.017;
    }
    let moved = blade_state(&later);
    assert!((moved.result.mean_speed_mps - state.result.mean_speed_mps).abs() < 1e-9);
    for (a, b) in moved.result.rowers.iter().zip(&state.result.rowers) {
        assert!((a.handle_j - b.handle_j).abs() < 1e-7 * b.handle_j && (a.slip_j - b.slip_j).abs() < 1e-6 * b.slip_j);
    }
    for (a, b) in catch_times(&moved, period).iter().zip(&catches) {
        assert!((a - b - 0.017).abs() < 2e-4, "{a} vs {b}");
    }
    // An early rower catches before the stroke seat (the simulated period
    // then starts at her catch).
    let mut early = spec.clone();
    early.rowers[0].stroke.timing_s = -0.02;
    let early_catches = catch_times(&blade_state(&early), period);
    assert!((early_catches[0] - early_catches[3] + 0.02).abs() < 5e-4, "{early_catches:?}");
    // A timing the forward simulation cannot row is an error naming the rower.
    let mut far = spec.clone();
    far.rowers[1].stroke.timing_s = 0.4;
    let err = Twin::new(far).unwrap().record().unwrap_err().to_string();
    assert!(err.contains("rower 2") && err.contains("periodic steady state"), "{err}");
    // Three rows her back-loaded curve: her peak handle force comes later in her drive.
    let trajectory = state.result.trajectory.as_ref().unwrap();
    let peak_after_catch = |i: usize| {
        let n = 4000;
        let (k, _) = (0..n)
            .map(|k| (k, trajectory.at(catches[i] + k as f64 * period / n as f64).rowers[i].handle_perpendicular_n))
            .fold((0, f64::NEG_INFINITY), |best, x| if x.1 > best.1 { x } else { best });
        k as f64 * period / n as f64
    };
    eprintln!("peak force after the catch: {:?} s", (0..4).map(peak_after_catch).collect::<Vec<_>>());
    assert!(peak_after_catch(2) > peak_after_catch(3) + 0.02);
}

#[test]
fn with_slipping_blades_a_crew_is_fastest_with_its_drives_together() {
    // Two identical scullers (lw2x_32_blade's stroke twice), one moved: the
    // cost is the same early or late and grows about with the square of the
    // offset (the body motion working against the hull, crates/rigging/tests/technique.rs).
    let mut double = blade_spec("lw2x_32_blade.ron", BladeLaw::Pope);
    double.rowers[0] = rowdyn_twin::TwinRower { seat: seat(1), ..double.rowers[1].clone() };
    let speed_with_bow_at = |spec: &TwinSpec, timing_s: f64| {
        let mut moved = spec.clone();
        moved.rowers[0].stroke.timing_s = timing_s;
        blade_state(&moved).result.mean_speed_mps
    };
    let v0 = speed_with_bow_at(&double, 0.0);
    let cost: Vec<f64> = [-0.03, -0.015, 0.015, 0.03].iter().map(|t| (v0 - speed_with_bow_at(&double, *t)) * 1e3).collect();
    eprintln!("identical double: bow at −30/−15/+15/+30 ms costs {cost:?} mm/s");
    for (early, late) in [(cost[1], cost[2]), (cost[0], cost[3])] {
        assert!(early > 0.0 && (early - late).abs() < 0.05 * late, "{cost:?}");
    }
    assert!(cost[3] > 3.0 * cost[2] && cost[3] < 5.0 * cost[2] && cost[3] > 1.0 && cost[3] < 3.0, "{cost:?}");
    // In w4x_sync_blade the bow's arc is 5° shorter than the stroke seat's
    // (−60°…40° against −63°…42°): her fastest timing is later than his
    // catch, and with his arc it is not.
    let mut quad = TwinSpec::load(&fixture("twins/w4x_sync_blade.ron")).unwrap();
    quad.noise = Noise::default();
    let (at_0, at_30) = (speed_with_bow_at(&quad, 0.0), speed_with_bow_at(&quad, 0.03));
    eprintln!("w4x_sync_blade: bow at 30 ms {:+.3} mm/s on 0 ms", (at_30 - at_0) * 1e3);
    assert!(at_30 > at_0 + 5e-4);
    for r in &mut quad.rowers {
        (r.stroke.catch_deg, r.stroke.finish_deg) = (-63.0, 42.0);
    }
    let (at_0, at_30) = (speed_with_bow_at(&quad, 0.0), speed_with_bow_at(&quad, 0.03));
    eprintln!("with equal arcs: bow at 30 ms {:+.3} mm/s on 0 ms", (at_30 - at_0) * 1e3);
    assert!(at_0 > at_30 + 5e-4);
    // Why: her shorter arc makes her drive shorter; 30 ms late she finishes
    // with the stroke seat (the twin's drive ends where her oar turns).
    let state = blade_state(&TwinSpec::load(&fixture("twins/w4x_sync_blade.ron")).unwrap());
    let period = 60.0 / quad.rate_spm;
    let (catches, finishes) = (extreme_times(&state, period, false), extreme_times(&state, period, true));
    let drive = |i: usize| (finishes[i] - catches[i]).rem_euclid(period);
    eprintln!(
        "w4x_sync_blade: bow's drive {:.1} ms, stroke seat's {:.1} ms; her finish {:+.1} ms on his",
        drive(0) * 1e3,
        drive(3) * 1e3,
        (finishes[0] - finishes[3]) * 1e3
    );
    assert!(drive(3) - drive(0) > 0.02 && (finishes[0] - finishes[3]).abs() < 0.01);
}

#[test]
fn a_blade_twin_obeys_its_law_and_closes_its_energy() {
    for law in [BladeLaw::Pope, BladeLaw::Cabrera] {
        let twin = Twin::new(blade_spec("lw2x_32.ron", law)).unwrap();
        let (recording, truth) = twin.record().unwrap();
        let blade = truth.blade.as_ref().unwrap();
        eprintln!(
            "{law:?}: mean {:.4} m/s, work {:?} J, slip {:?} m/s, efficiency {:?}, audit h {:.1} s {:.1} p {:.1} d {:.1} c {:.1}",
            truth.mean_speed_mps,
            blade.work_j,
            blade.mean_slip_mps,
            blade.blade_efficiency,
            blade.w_handle_j,
            blade.w_slip_j,
            blade.w_prop_j,
            blade.w_drag_j,
            blade.w_crew_j
        );
        let closure = blade.w_handle_j - blade.w_slip_j - blade.w_drag_j - blade.w_crew_j;
        assert!(closure.abs() < 1e-4 * blade.w_handle_j, "{closure}");
        assert!(truth.mean_speed_mps > 3.5 && truth.mean_speed_mps < 5.5);
        for e in &blade.blade_efficiency {
            assert!(*e > 0.5 && *e < 0.95, "{e}");
        }
        // The recorded gate forces give back the law, sample by sample, on
        // the unfiltered averaged stroke (no filter: the law is exact there).
        let settings = ProcessSettings {
            filter: rowdyn_signal::FilterSettings { cutoff_hz: 24.0, ..Default::default() },
            filter_scope: rowdyn_dynamics::FilterScope::AnglesOnly,
            ..Default::default()
        };
        let mut constants = twin.constants.clone();
        constants.v_avg = truth.mean_speed_mps;
        let stroke = CrewStroke::from_recording(&twin.crew, &recording, &settings).unwrap();
        let model = CrewModel::new(&twin.crew, &constants, stroke).unwrap();
        for k in &model.rowers {
            let mut worst: f64 = 0.0;
            let peak = k.per_oar.iter().map(|f| f.blade).fold(0.0, f64::max);
            for j in 0..model.samples() {
                let vn = blade_normal_velocity(k.oar.outboard_star_m, k.angle_rad[j], k.angle_velocity[j], model.boat_speed_mps[j]);
                let vw = rowdyn_dynamics::blade_along_velocity(k.angle_rad[j], model.boat_speed_mps[j]);
                let law_force = 60.0 * law.shape(vn, vw);
                if k.per_oar[j].blade > 0.3 * peak {
                    worst = worst.max((law_force - k.per_oar[j].blade).abs() / peak);
                }
            }
            eprintln!("seat {}: worst |C2·shape − F_blade| {:.3} of the peak {peak:.0} N", k.seat, worst);
            assert!(worst < 0.1, "seat {}: {worst}", k.seat);
        }
    }
}

#[test]
fn a_second_rigging_keeps_the_work_and_writes_its_own_manifest() {
    let mut spec = blade_spec("lw2x_32.ron", BladeLaw::Pope);
    spec.changes = vec![
        TwinChange { seat: seat(1), inboard_m: 0.04, foot_stretcher_m: 0.0, blade_area: 1.0, power: 1.0 },
        TwinChange { seat: seat(2), inboard_m: 0.0, foot_stretcher_m: 0.05, blade_area: 1.1, power: 1.03 },
    ];
    let twin = Twin::new(spec).unwrap();
    let (_, truth) = twin.record().unwrap();
    let blade = truth.blade.as_ref().unwrap();
    let reference = blade.reference.as_ref().unwrap();
    assert!((blade.work_j[0] - reference.work_j[0]).abs() < 1e-6 * reference.work_j[0]);
    assert!((blade.work_j[1] - 1.03 * reference.work_j[1]).abs() < 1e-6 * reference.work_j[1]);
    eprintln!("reference {:.4} m/s → {:.4} m/s", reference.mean_speed_mps, truth.mean_speed_mps);
    // 3 % more work from one of two rowers: faster, by less than 1.5 %.
    assert!(truth.mean_speed_mps > reference.mean_speed_mps);
    assert!(truth.mean_speed_mps < 1.015 * reference.mean_speed_mps);
    let manifest = twin.manifest("x.csv", truth.mean_speed_mps, DataFormat::Csv);
    assert!((manifest.rowers[0].rigging.inboard_m - 0.92).abs() < 1e-12, "{manifest:?}");
    assert_eq!(manifest.rowers[1].rigging.foot_stretcher_m, Some(0.05));
    // A second rigging without a blade law is refused.
    let mut bad = TwinSpec::load(&fixture("twins/lw2x_32.ron")).unwrap();
    bad.changes = vec![TwinChange { seat: seat(1), inboard_m: 0.01, foot_stretcher_m: 0.0, blade_area: 1.0, power: 1.0 }];
    let err = Twin::new(bad).unwrap_err().to_string();
    assert!(err.contains("changes") && err.contains("blade law"), "{err}");
    let mut bad = blade_spec("lw2x_32.ron", BladeLaw::Pope);
    bad.blade = Some(TwinBlade { law: BladeLaw::Pope, c2_n_s2_per_m2: -1.0 });
    let err = Twin::new(bad).unwrap_err().to_string();
    assert!(err.contains("c2") && err.contains("> 0"), "{err}");
}

#[test]
fn identical_rowers_in_time_end_their_drives_together() {
    // Both oars turn at the same instant: the step cut at the first one's
    // drive end must end the other's too (it was once missed, and her
    // "drive" ran on with the oar going back until it turned again).
    let mut double = blade_spec("lw2x_32_blade.ron", BladeLaw::Pope);
    double.rowers[0] = rowdyn_twin::TwinRower { seat: seat(1), ..double.rowers[1].clone() };
    let state = blade_state(&double);
    let ends: Vec<_> = state.result.rowers.iter().map(|a| a.drive_end).collect();
    assert_eq!(ends[0].kind, ends[1].kind, "{ends:?}");
    assert!((ends[0].time_s - ends[1].time_s).abs() < 1e-9, "{ends:?}");
    // And 10 µs apart is the same boat (the speed is continuous in the timing).
    let mut moved = double.clone();
    moved.rowers[0].stroke.timing_s = 1e-5;
    let dv = state.result.mean_speed_mps - blade_state(&moved).result.mean_speed_mps;
    assert!(dv.abs() < 1e-6, "{dv:e} m/s");
}

#[test]
fn a_rower_with_her_work_given_keeps_it_and_is_the_rower_at_the_force_that_does_it() {
    // The double at its spec's forces: every rower's work follows from her force.
    let spec = blade_spec("lw2x_32_blade.ron", BladeLaw::Pope);
    let (_, free, _) = Twin::new(spec.clone()).unwrap().blade_steady_state().unwrap();
    let work: Vec<f64> = free.result.rowers.iter().map(|a| a.handle_j).collect();
    // The same crew with each rower's work given as that work: the same stroke.
    let mut kept = spec.clone();
    for (r, w) in kept.rowers.iter_mut().zip(&work) {
        r.work_j = Some(*w);
    }
    let (_, same, _) = Twin::new(kept.clone()).unwrap().blade_steady_state().unwrap();
    let (v_same, v_free) = (same.result.mean_speed_mps, free.result.mean_speed_mps);
    // The solver's tolerance, 1e-5 m/s (docs/model.md §8).
    assert!((v_same - v_free).abs() < 1e-5, "{v_same} vs {v_free}");
    for (e, a) in same.efforts.iter().zip(&same.result.rowers) {
        assert!((e - 1.0).abs() < 1e-4, "effort {e}");
        assert!(a.handle_j > 0.0);
    }
    // Bow 10 % more work: her force is scaled to it, and the boat is faster.
    kept.rowers[0].work_j = Some(1.1 * work[0]);
    let (_, more, _) = Twin::new(kept.clone()).unwrap().blade_steady_state().unwrap();
    assert!((more.result.rowers[0].handle_j / (1.1 * work[0]) - 1.0).abs() < 1e-8);
    assert!((more.result.rowers[1].handle_j / work[1] - 1.0).abs() < 1e-8);
    assert!(more.efforts[0] > 1.05 && more.result.mean_speed_mps > free.result.mean_speed_mps + 0.01);
    // A work without a blade law (a kinematic twin has no work to keep) is refused.
    let mut kinematic = kept;
    kinematic.blade = None;
    assert!(Twin::new(kinematic).unwrap_err().to_string().contains("work_j"));
}
