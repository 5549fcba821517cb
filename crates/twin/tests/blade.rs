#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs)]
//! Twins that slip (MODEL.md §8): a blade law in the twin spec, the crew
//! simulated forward, its gate forces obeying the law; a second rigging.

use std::path::PathBuf;

use rowdyn_dynamics::{blade_normal_velocity, BladeLaw, CrewModel, CrewStroke, DataFormat, ProcessSettings, Seat};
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
