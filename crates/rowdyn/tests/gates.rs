//! Crews with gate sensors only: on twins of an eight, a quad and
//! a pair with realistic noise, recorded without foot-stretcher or seat
//! channels, the `crew` method recovers the crew's total motion, the fitted
//! `kinematic` model predicts the boat out of sample, and a rigging sweep
//! ranks inboard changes as the same twin with foot sensors does.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use std::path::PathBuf;

use rowdyn::calibration::{calibrate, CalibrationSettings};
use rowdyn::dynamics::{AnalysisOptions, CrewModel, CrewStroke, ProcessSettings, Seat};
use rowdyn::rigging::{CrewChange, RiggingChange, RiggingModel, RiggingOptions};
use rowdyn_twin::{Truth, Twin, TwinSpec};

fn twin_spec(path: &str) -> TwinSpec {
    let root = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/twins"));
    TwinSpec::load(&root.join(path)).unwrap()
}

/// The twin's crew model from its recording, with or without the body sensors.
fn model(twin: &Twin, gates_only: bool) -> (CrewModel, Truth) {
    let (mut recording, truth) = twin.record().unwrap();
    if gates_only {
        twin.gates_only(&mut recording);
    }
    let mut constants = twin.constants.clone();
    constants.v_avg = truth.mean_speed_mps;
    let stroke = CrewStroke::from_recording(&twin.crew, &recording, &ProcessSettings::default()).unwrap();
    (CrewModel::from_stroke(&twin.crew, &constants, stroke).unwrap(), truth)
}

/// The eight, the quad and the pair (realistic noise: 5 N, 0.4°, 0.07 m/s²),
/// plus the eight at 20 str/min whose hull pitches −3.3° (an accelerometer bias of −0.56 m/s²).
const TWINS: [&str; 4] = ["m8+_36.ron", "w4x_34.ron", "m2-_36.ron", "gates/m8+_20_gates.ron"];

/// The truth's `Σ m_r*·u_r / Σ m_r*` on the averaged stroke's grid (from the catch).
fn true_crew_position(truth: &Truth, model: &CrewModel) -> Vec<f64> {
    let grid = truth.rower_position_m[0].len();
    let masses = &model.masses.rower_star_kg;
    let total: f64 = masses.iter().sum();
    (0..model.samples())
        .map(|k| {
            let x = k as f64 * grid as f64 / model.samples() as f64;
            let (j, f) = (x.floor() as usize, x - x.floor());
            truth.rower_position_m.iter().zip(masses).map(|(p, m)| m * (p[j % grid] * (1.0 - f) + p[(j + 1) % grid] * f)).sum::<f64>()
                / total
        })
        .collect()
}

#[test]
fn the_crew_method_recovers_the_crews_total_motion() {
    for name in TWINS {
        let twin = Twin::new(twin_spec(name)).unwrap();
        let (model, truth) = model(&twin, true);
        assert!(!model.stroke.has_all_foot_forces(), "{name}: gate-only");
        let total = model.crew_total();
        let truth_u = true_crew_position(&truth, &model);
        let m = model.samples();
        let rms = (total.motion.position_m[..m].iter().zip(&truth_u).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() / m as f64).sqrt();
        println!(
            "{name}: crew RMS error {:.2} mm, return error {:+.2} mm, bias removed {:+.3} m/s², closing C1 {:?} (true {:.3})",
            rms * 1e3,
            total.return_error_m * 1e3,
            model.accel_bias.removed_mps2,
            total.closing_drag_c1,
            truth.drag_c1
        );
        // Within 1 cm·Σm_r* RMS, return error below 2 cm, on the
        // eight, quad and pair at racing rates (over 12 seeds the worst is
        // 8.8 mm and 16 mm: the ignored study below). The accelerometer's
        // noise, twice integrated, grows as T^(3/2)/√strokes: the 20 str/min
        // eight (3 s strokes, 21 of them in its 64 s) is held to twice that.
        let (rms_limit, return_limit) = if name.contains("_20") { (0.02, 0.04) } else { (0.01, 0.02) };
        assert!(rms < rms_limit, "{name}: crew total off by {rms} m RMS");
        assert!(total.return_error_m.abs() < return_limit, "{name}: return error {}", total.return_error_m);
        // The C1 that closes the return error is near the twin's.
        let c1 = total.closing_drag_c1.unwrap();
        assert!((c1 / truth.drag_c1 - 1.0).abs() < 0.05, "{name}: closing C1 {c1} vs {}", truth.drag_c1);
        // The split adds up to the crew total at every sample, so the m_sys
        // boat acceleration of the split is the measured one.
        let split = model.split_crew_total(&total);
        for k in 0..m {
            let sum: f64 = split.iter().zip(&model.masses.rower_star_kg).map(|(u, mass)| mass * u.position_m[k]).sum();
            assert!((sum - total.rowers_star_kg * total.motion.position_m[k]).abs() < 1e-9, "{name}: sample {k}");
        }
        let m_sys = model.boat_accel_m_sys(&split);
        let worst = m_sys.iter().zip(model.measured_boat_accel()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-9, "{name}: m_sys of the split is off the measurement by {worst}");
    }
}

#[test]
fn a_tilted_accelerometer_is_found_and_removed() {
    let twin = Twin::new(twin_spec("gates/m8+_20_gates.ron")).unwrap();
    let (model, _) = model(&twin, true);
    let bias = &model.accel_bias;
    let tilt = rowdyn::dynamics::GRAVITY_MPS2 * (-3.3f64).to_radians().sin();
    assert!(bias.removed(), "{bias:?}");
    assert!((bias.removed_mps2 - tilt).abs() < 0.01, "{} vs {tilt}", bias.removed_mps2);
    assert!((bias.pitch_bias_mps2.unwrap() - tilt).abs() < 0.005);
    let mean = model.measured_boat_accel().iter().sum::<f64>() / model.samples() as f64;
    assert!(mean.abs() < 1e-12, "the averaged stroke still averages {mean}");
    // Without the removal the crew would drift by decimetres.
    let analysis = rowdyn::analyse(&model, &AnalysisOptions::default());
    assert!(analysis.notes.iter().any(|n| n.contains("bias") && n.contains("removed")), "{:?}", analysis.notes);
}

#[test]
fn the_kinematic_model_predicts_the_boat_out_of_sample() {
    for name in TWINS {
        let twin = Twin::new(twin_spec(name)).unwrap();
        let (model, _) = model(&twin, true);
        let analysis = rowdyn::analyse(&model, &AnalysisOptions::default());
        let kinematic = &analysis.rower_motion.kinematic;
        let fit = kinematic.fit.as_ref().unwrap();
        let cv = fit.cross_validated_skill.unwrap();
        println!(
            "{name}: kinematic skill in sample {:.3}, cross-validated {cv:.3} (folds {:?}); m_sys (handle) skill {:.3}",
            fit.in_sample_skill.unwrap(),
            fit.folds.iter().map(|f| f.skill).collect::<Vec<_>>(),
            analysis.boat_accel.m_sys.skill.unwrap()
        );
        assert!(cv >= 0.8, "{name}: cross-validated skill {cv}");
        assert_eq!(fit.folds.len(), 2);
        assert!(fit.folds.iter().all(|f| f.fit_strokes + f.score_strokes == analysis.strokes.kept));
        // The analysis reports the same fit as the boat-acceleration entry.
        assert_eq!(analysis.boat_accel.m_sys_kinematic.skill, kinematic.m_sys_skill);
        // The thesis' handle method on these crews is worse than a constant, and says so.
        let handle = &analysis.boat_accel.m_sys;
        assert_eq!(handle.rower_motion, Some("handle"));
        if handle.skill.is_some_and(|s| s < 0.0) {
            assert_eq!(handle.note.as_deref(), Some(rowdyn::dynamics::NEGATIVE_SKILL_NOTE));
        }
    }
}

/// Single inboard changes of ±2 cm for every rower and a few crew-wide ones.
fn inboard_changes(seats: &[Seat]) -> Vec<CrewChange> {
    let inboard = |d: f64| RiggingChange { inboard_m: d, ..RiggingChange::NONE };
    let mut out = vec![CrewChange::none()];
    for seat in seats {
        for d in [-0.02, 0.02] {
            out.push(CrewChange::none().with(*seat, inboard(d)));
        }
    }
    for d in [-0.01, 0.01, 0.03] {
        out.push(seats.iter().fold(CrewChange::none(), |c, s| c.with(*s, inboard(d))));
    }
    // Bow pair in, stern pair out.
    let half = seats.len() / 2;
    out.push(seats.iter().enumerate().fold(CrewChange::none(), |c, (i, s)| c.with(*s, inboard(if i < half { 0.02 } else { -0.02 }))));
    out
}

fn ranking(speeds: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..speeds.len()).collect();
    order.sort_by(|a, b| speeds[*a].total_cmp(&speeds[*b]));
    order
}

#[test]
fn a_gate_only_sweep_ranks_inboard_changes_as_the_foot_sensors_do() {
    for name in ["m8+_36.ron", "w4x_34.ron", "m2-_36.ron"] {
        let twin = Twin::new(twin_spec(name)).unwrap();
        // The same recording, with and without the foot-stretcher channels.
        let (full, _) = model(&twin, false);
        let (gates, _) = model(&twin, true);
        let calibration = calibrate(&full, &CalibrationSettings::default()).unwrap();
        let with_feet = RiggingModel::thesis(&full, &calibration.correction()).unwrap();
        let without = RiggingModel::for_crew_motion(
            &gates,
            RiggingOptions { mode: rowdyn::rigging::Mode::ForceConstrained, ..RiggingOptions::default() },
        )
        .unwrap();
        let changes = inboard_changes(&gates.crew.seats());
        let speeds = |rig: &RiggingModel| changes.iter().map(|c| rig.evaluate(c).unwrap().mean_speed_mps).collect::<Vec<f64>>();
        let (a, b) = (speeds(&with_feet), speeds(&without));
        println!(
            "{name}: baseline {:.4} (feet) / {:.4} (gates) m/s, measured {:.4}; gains feet {:?}",
            a[0],
            b[0],
            gates.constants.v_avg,
            a.iter().map(|v| format!("{:+.4}", v - a[0])).collect::<Vec<_>>()
        );
        assert_eq!(ranking(&a), ranking(&b), "{name}: {a:?} vs {b:?}");
        // The gains agree, not only their order.
        for (x, y) in a.iter().zip(&b) {
            assert!(((x - a[0]) - (y - b[0])).abs() < 2e-3, "{name}: {} vs {}", x - a[0], y - b[0]);
        }
        // The zero-change row is the measured mean speed.
        let measured = gates.boat_speed_mps.iter().sum::<f64>() / gates.samples() as f64;
        assert!((b[0] - measured).abs() < 0.005, "{name}: zero change {} vs measured {measured}", b[0]);
        assert_eq!(without.rower_motion().name(), "crew");
    }
}

#[test]
fn every_mode_runs_on_a_gate_only_crew_and_keeps_the_baseline() {
    use rowdyn::rigging::Mode;
    let twin = Twin::new(twin_spec("gates/w4x_32_gates.ron")).unwrap();
    let (gates, _) = model(&twin, true);
    let measured = gates.boat_speed_mps.iter().sum::<f64>() / gates.samples() as f64;
    for mode in [Mode::ForceConstrained, Mode::PeriodicDrag, Mode::PowerConstrained] {
        let rig = RiggingModel::for_crew_motion(&gates, RiggingOptions { mode, ..RiggingOptions::default() }).unwrap();
        let none = rig.evaluate(&CrewChange::none()).unwrap();
        assert!((none.mean_speed_mps - measured).abs() < 0.005, "{mode:?}: {} vs {measured}", none.mean_speed_mps);
        let longer = inboard_changes(&gates.crew.seats()).pop().unwrap();
        assert!(rig.evaluate(&longer).unwrap().mean_speed_mps.is_finite(), "{mode:?}");
    }
}

#[test]
#[ignore = "accuracy study over seeds: cargo test -p rowdyn --test gates -- --ignored --nocapture"]
fn crew_method_accuracy_over_seeds() {
    for name in TWINS {
        let mut worst: (f64, f64) = (0.0, 0.0);
        let mut cvs = Vec::new();
        for seed in 0..12u64 {
            let mut spec = twin_spec(name);
            spec.seed = 1000 + seed;
            let twin = Twin::new(spec).unwrap();
            let (model, truth) = model(&twin, true);
            let total = model.crew_total();
            let truth_u = true_crew_position(&truth, &model);
            let m = model.samples();
            let rms = (total.motion.position_m[..m].iter().zip(&truth_u).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() / m as f64).sqrt();
            worst = (worst.0.max(rms), worst.1.max(total.return_error_m.abs()));
            let analysis = rowdyn::analyse(&model, &AnalysisOptions::default());
            cvs.push(analysis.rower_motion.kinematic.fit.as_ref().and_then(|f| f.cross_validated_skill).unwrap_or(f64::NAN));
        }
        let min_cv = cvs.iter().copied().fold(f64::INFINITY, f64::min);
        println!(
            "{name}: 12 seeds, worst crew RMS {:.2} mm, worst return error {:.2} mm, lowest cross-validated skill {min_cv:.3}",
            worst.0 * 1e3,
            worst.1 * 1e3
        );
    }
}
