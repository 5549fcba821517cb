//! The coach's per-seat table (docs/model.md §3.1) against the twins' own
//! noiseless truth by the same definitions: every kept stroke, every seat
//! (and each of a sculler's gates), with the fixtures' sensor noise.

use std::path::Path;

use rowdyn_dynamics::{coach_table, combine_gates, CoachSettings, CoachTable, CrewStroke, ProcessSettings, COACH_METRICS};
use rowdyn_signal::DriveMetrics;
use rowdyn_twin::{Twin, TwinSpec};

fn twin(name: &str) -> Twin {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/twins").join(name);
    Twin::new(TwinSpec::load(&path).expect("fixture twin")).expect("twin")
}

fn table_of(twin: &Twin, settings: &CoachSettings) -> CoachTable {
    let (recording, _) = twin.record().expect("recording");
    let stroke = CrewStroke::from_recording(&twin.crew, &recording, &ProcessSettings::default()).expect("strokes");
    coach_table(&twin.crew, &stroke, settings).expect("table")
}

/// Worst |rowdyn − truth| per metric over every stroke and seat: angles in
/// degrees, times in s, forces, work and power relative to the truth.
#[derive(Debug, Default)]
struct Worst {
    angle_deg: f64,
    arc_deg: f64,
    slip_deg: f64,
    drive_time_s: f64,
    rhythm_pct: f64,
    peak_force: f64,
    angle_at_peak_deg: f64,
    mean_force: f64,
    work: f64,
    power: f64,
    compared: usize,
}

impl Worst {
    fn add(&mut self, ours: &DriveMetrics, truth: &DriveMetrics) {
        let deg = |a: f64, b: f64| (a - b).abs().to_degrees();
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        let slip = |a: Option<f64>, b: Option<f64>| deg(a.expect("rowdyn slip"), b.expect("true slip"));
        let up = |worst: &mut f64, v: f64| *worst = worst.max(v);
        up(&mut self.angle_deg, deg(ours.catch_angle_rad, truth.catch_angle_rad));
        up(&mut self.angle_deg, deg(ours.finish_angle_rad, truth.finish_angle_rad));
        up(&mut self.arc_deg, deg(ours.total_arc_rad, truth.total_arc_rad));
        up(&mut self.slip_deg, slip(ours.catch_slip_rad, truth.catch_slip_rad));
        up(&mut self.slip_deg, slip(ours.release_slip_rad, truth.release_slip_rad));
        up(&mut self.arc_deg, slip(ours.effective_arc_rad, truth.effective_arc_rad));
        up(&mut self.drive_time_s, (ours.drive_time_s - truth.drive_time_s).abs());
        up(&mut self.rhythm_pct, (ours.rhythm_pct - truth.rhythm_pct).abs());
        up(&mut self.peak_force, rel(ours.peak_force_n, truth.peak_force_n));
        up(&mut self.angle_at_peak_deg, deg(ours.angle_at_peak_force_rad, truth.angle_at_peak_force_rad));
        up(&mut self.mean_force, rel(ours.mean_drive_force_n, truth.mean_drive_force_n));
        up(&mut self.work, rel(ours.work_j, truth.work_j));
        up(&mut self.power, rel(ours.mean_power_w, truth.mean_power_w));
        self.compared += 1;
    }
}

fn table_of_spec(spec: TwinSpec, settings: &CoachSettings) -> (Twin, CoachTable) {
    let twin = Twin::new(spec).expect("twin");
    let table = table_of(&twin, settings);
    (twin, table)
}

/// The twin's truth per seat (a sculler's two alike gates combined) and per gate.
fn truths(twin: &Twin, threshold_n: f64) -> Vec<(DriveMetrics, DriveMetrics)> {
    let truth = twin.true_drive_metrics(threshold_n, 20_000).expect("truth");
    twin.crew
        .rowers
        .iter()
        .zip(truth)
        .map(|(rower, gate)| (combine_gates(&vec![Some(gate); rower.gate_sides().len()]).expect("truth"), gate))
        .collect()
}

/// Every kept stroke of the twin's table against its truth: each seat,
/// and each of a sculler's gates on its own. A seat may go unmeasured only
/// in the first or last kept stroke (her own catch beyond the recording's edge).
fn worst_per_stroke(twin: &Twin, table: &CoachTable) -> Worst {
    let truth = truths(twin, table.slip_threshold_n);
    let mut worst = Worst::default();
    assert!(table.kept_strokes >= 10 && table.strokes.len() == table.kept_strokes, "{}: {} strokes", twin.spec.name, table.kept_strokes);
    for stroke in &table.strokes {
        let edge = stroke.stroke == 1 || stroke.stroke == table.kept_strokes;
        for (seat, (seat_truth, gate_truth)) in stroke.seats.iter().zip(&truth) {
            let Some(ours) = seat.metrics else {
                assert!(edge, "{} stroke {} seat {}: not measured", twin.spec.name, stroke.stroke, seat.seat);
                continue;
            };
            worst.add(&ours, seat_truth);
            for gate in &seat.gates {
                worst.add(&gate.metrics.expect("gate"), gate_truth);
            }
        }
    }
    worst
}

/// The table's means over the kept strokes against the truth.
fn worst_of_means(twin: &Twin, table: &CoachTable) -> Worst {
    let truth = truths(twin, table.slip_threshold_n);
    let mut worst = Worst::default();
    for (seat, (seat_truth, _)) in table.seats.iter().zip(&truth) {
        assert!(seat.strokes + 2 >= table.kept_strokes, "{}: seat {} in {} strokes", twin.spec.name, seat.seat, seat.strokes);
        let mean = |key: &str| seat.metric(key).map(|s| s.mean);
        let need = |key: &str| mean(key).unwrap_or_else(|| panic!("{key}"));
        let ours = DriveMetrics {
            catch_angle_rad: need("catch_angle_rad"),
            finish_angle_rad: need("finish_angle_rad"),
            total_arc_rad: need("total_arc_rad"),
            catch_slip_rad: mean("catch_slip_rad"),
            release_slip_rad: mean("release_slip_rad"),
            effective_arc_rad: mean("effective_arc_rad"),
            drive_time_s: need("drive_time_s"),
            stroke_period_s: need("stroke_period_s"),
            rhythm_pct: need("rhythm_pct"),
            peak_force_n: need("peak_force_n"),
            angle_at_peak_force_rad: need("angle_at_peak_force_rad"),
            mean_drive_force_n: need("mean_drive_force_n"),
            work_j: need("work_j"),
            mean_power_w: need("mean_power_w"),
        };
        worst.add(&ours, seat_truth);
    }
    worst
}

impl Worst {
    fn print(&self, what: &str) {
        eprintln!(
            "{what}: {} values; angles {:.3}°, arcs {:.3}°, slips {:.3}°, drive time {:.1} ms, rhythm {:.2} %, peak force {:.2} %, \
             angle at peak {:.2}°, mean force {:.2} %, work {:.2} %, power {:.2} %",
            self.compared,
            self.angle_deg,
            self.arc_deg,
            self.slip_deg,
            self.drive_time_s * 1e3,
            self.rhythm_pct,
            self.peak_force * 100.0,
            self.angle_at_peak_deg,
            self.mean_force * 100.0,
            self.work * 100.0,
            self.power * 100.0
        );
    }

    /// The issue's bounds: angles 0.5°, slips 1°, drive time 20 ms, peak force 2 %.
    fn within_the_issue_bounds(&self, what: &str) {
        assert!(self.angle_deg < 0.5 && self.arc_deg < 0.5, "{what}: angles {self:?}");
        assert!(self.slip_deg < 1.0, "{what}: slips {self:?}");
        assert!(self.drive_time_s < 0.020, "{what}: drive time {self:?}");
        assert!(self.peak_force < 0.02, "{what}: peak force {self:?}");
    }
}

const TWINS: [&str; 10] = [
    "lw2x_32.ron",
    "m1x_30.ron",
    "w4x_34.ron",
    "w4x_sync.ron",
    "m2-_36.ron",
    "m8+_36.ron",
    "gates/m2-_30_gates.ron",
    "gates/m8+_20_gates.ron",
    "gates/m8+_28_gates.ron",
    "gates/w4x_24_gates.ron",
];

/// The coach's table against the twins' truth: within 0.5° (angles), 1° (slips),
/// 20 ms (drive time) and 2 % (peak gate force) of the truth, on sculling
/// and sweep boats from 20 to 36 str/min. Without sensor noise every stroke
/// and seat holds it (the method itself); with the fixtures' noise (0.4°
/// per angle sample, 5 N per force sample) the table's means over the kept
/// strokes hold it, and single strokes stay within the noise's own reach
/// (angles 1°, arcs and slips 1.5°, drive time 40 ms, peak force 3 %).
#[test]
fn the_table_agrees_with_the_twins_truth() {
    for name in TWINS {
        let spec = twin(name).spec;
        let quiet = TwinSpec { noise: rowdyn_twin::Noise::default(), ..spec.clone() };
        let (twin, table) = table_of_spec(quiet, &CoachSettings::default());
        let w = worst_per_stroke(&twin, &table);
        w.print(&format!("{name} without noise, every stroke"));
        w.within_the_issue_bounds(name);
        // Not in the issue's list, bounded so that a regression shows.
        assert!(w.angle_at_peak_deg < 0.5 && w.rhythm_pct < 1.0, "{name}: {w:?}");
        assert!(w.mean_force < 0.01 && w.work < 0.01 && w.power < 0.01, "{name}: {w:?}");

        let (twin, table) = table_of_spec(spec, &CoachSettings::default());
        let w = worst_of_means(&twin, &table);
        w.print(&format!("{name} with noise, the table's means"));
        w.within_the_issue_bounds(name);
        assert!(w.angle_at_peak_deg < 0.5 && w.mean_force < 0.02 && w.work < 0.02 && w.power < 0.02, "{name}: {w:?}");
        let w = worst_per_stroke(&twin, &table);
        w.print(&format!("{name} with noise, every stroke"));
        assert!(w.angle_deg < 1.0 && w.arc_deg < 1.5 && w.slip_deg < 1.5, "{name}: {w:?}");
        // A finish at 20 str/min turns slowly: the noisy angle times it to ~35 ms in a single stroke.
        assert!(w.drive_time_s < 0.040 && w.peak_force < 0.03, "{name}: {w:?}");
    }
}

/// A higher threshold cuts the effective drive later and ends it earlier:
/// both slips grow, by what the truth says, and the table states it.
#[test]
fn the_slip_threshold_moves_the_slips_as_it_should() {
    for name in ["lw2x_32.ron", "m8+_36.ron"] {
        let twin = twin(name);
        let default = table_of(&twin, &CoachSettings::default());
        let sculling = twin.crew.boat.class.sculling;
        let expected_default: f64 = if sculling { 100.0 } else { 200.0 };
        assert_eq!(default.slip_threshold_n.to_bits(), expected_default.to_bits());
        assert_eq!(default.slip_threshold_source, if sculling { "sculling default" } else { "sweep default" });
        let high = table_of(&twin, &CoachSettings { slip_threshold_n: Some(2.0 * expected_default) });
        assert_eq!((high.slip_threshold_n.to_bits(), high.slip_threshold_source), ((2.0 * expected_default).to_bits(), "set"));
        let t_default = twin.true_drive_metrics(expected_default, 20_000).expect("truth");
        let t_high = twin.true_drive_metrics(2.0 * expected_default, 20_000).expect("truth");
        let mean = |t: &CoachTable, seat: usize, key: &str| t.seats[seat].metric(key).expect(key).mean.to_degrees();
        for (i, rower) in twin.crew.rowers.iter().enumerate() {
            for (key, truth_default, truth_high) in [
                ("catch_slip_rad", t_default[i].catch_slip_rad, t_high[i].catch_slip_rad),
                ("release_slip_rad", t_default[i].release_slip_rad, t_high[i].release_slip_rad),
            ] {
                let (a, b) = (mean(&default, i, key), mean(&high, i, key));
                let truth_change = (truth_high.expect("slip") - truth_default.expect("slip")).to_degrees();
                assert!(truth_change > 1.0, "{name}: the threshold should matter: {truth_change}°");
                assert!(
                    b > a && ((b - a) - truth_change).abs() < 0.5,
                    "{name} seat {}: {key} {a:.2}° → {b:.2}°, truth +{truth_change:.2}°",
                    rower.seat
                );
            }
            // Everything else stays.
            for key in ["catch_angle_rad", "finish_angle_rad", "drive_time_s", "peak_force_n", "work_j"] {
                assert_eq!(default.seats[i].metric(key), high.seats[i].metric(key), "{key}");
            }
            let arc = |t: &CoachTable| t.seats[i].metric("effective_arc_rad").expect("arc").mean;
            assert!(arc(&high) < arc(&default));
        }
        // A threshold above every peak: no slips, and no effective arc.
        let above = table_of(&twin, &CoachSettings { slip_threshold_n: Some(1e5) });
        assert!(above.seats.iter().all(|s| s.metric("catch_slip_rad").is_none() && s.metric("effective_arc_rad").is_none()));
        assert!(above.seats.iter().all(|s| s.metric("peak_force_n").is_some()));
    }
}

#[test]
fn an_unusable_threshold_is_refused() {
    let twin = twin("lw2x_32.ron");
    let (recording, _) = twin.record().expect("recording");
    let stroke = CrewStroke::from_recording(&twin.crew, &recording, &ProcessSettings::default()).expect("strokes");
    for bad in [0.0, -100.0, f64::NAN, f64::INFINITY] {
        let error = coach_table(&twin.crew, &stroke, &CoachSettings { slip_threshold_n: Some(bad) }).expect_err("refused");
        assert!(error.to_string().contains("slip_threshold_n"), "{error}");
    }
}

#[test]
fn json_keys_are_the_metrics_and_the_side_is_unchecked() {
    let twin = twin("lw2x_32.ron");
    let table = table_of(&twin, &CoachSettings::default());
    let json = serde_json::to_value(&table).expect("json");
    let seat = &json["seats"][0];
    for metric in COACH_METRICS {
        assert!(seat[metric.key]["mean"].is_number(), "{}", metric.key);
        assert!(json["strokes"][0]["seats"][0]["metrics"][metric.key].is_number(), "{}", metric.key);
    }
    assert_eq!(seat["side_check"], "unchecked");
    assert_eq!(seat["gates"], 2);
    assert_eq!(json["strokes"][0]["seats"][0]["gates"].as_array().map(Vec::len), Some(2));
    assert_eq!(json["slip_threshold_n"], 100.0);
    // The per-stroke metrics carry exactly the table's keys.
    let keys: Vec<&str> = json["strokes"][0]["seats"][0]["metrics"].as_object().expect("object").keys().map(String::as_str).collect();
    let mut expected: Vec<&str> = COACH_METRICS.iter().map(|m| m.key).collect();
    let mut sorted = keys.clone();
    sorted.sort_unstable();
    expected.sort_unstable();
    assert_eq!(sorted, expected);
}

/// The gates measured once for every section (`CrewGates`) are each
/// section's own numbers: the gate force ⊥ the oar by (3.5), the gate's own
/// strokes of `gate_strokes`, and the same table, synchrony and signatures
/// as each section measuring for itself — for a sculler and a sweep crew.
#[test]
fn gates_measured_once_give_every_section_its_own_numbers() {
    use rowdyn_dynamics::{coach_table_of, CrewGates, CrewSignatures, Synchrony};
    for name in ["lw2x_32.ron", "m2-_36.ron"] {
        let twin = twin(name);
        let (recording, _) = twin.record().expect("recording");
        let stroke = CrewStroke::from_recording(&twin.crew, &recording, &ProcessSettings::default()).expect("strokes");
        let gates = CrewGates::of(&stroke, &twin.crew);
        let mut measured = 0;
        for rower in &twin.crew.rowers {
            for &side in rower.gate_sides() {
                let gate = gates.gate(rower.seat, side).expect("a gate with its channels");
                let channel = |kind| stroke.filtered.get(&rowdyn_signal::Channel::gate(kind, rower.seat, Some(side))).expect("channel");
                let (fx, fy) = (channel(rowdyn_signal::ChannelKind::GateForceX), channel(rowdyn_signal::ChannelKind::GateForceY));
                for (k, th) in gate.angle.iter().enumerate() {
                    // Bit for bit: the shared numbers are the sections' own.
                    let pin = rowdyn_dynamics::to_oar_frame(fx[k], fy[k], *th).0;
                    assert_eq!(gate.pin_force_n[k].to_bits(), pin.to_bits(), "{name} seat {} {side:?} sample {k}", rower.seat);
                    let (sin, cos) = th.sin_cos();
                    assert_eq!((gate.sin[k].to_bits(), gate.cos[k].to_bits()), (sin.to_bits(), cos.to_bits()));
                }
                assert_eq!(gate.strokes, rowdyn_signal::gate_strokes(gate.angle, &stroke.filtered.time_s, &stroke.strokes.kept));
                measured += 1;
            }
        }
        assert_eq!(measured, twin.crew.rowers.iter().map(|r| r.gate_sides().len()).sum::<usize>());
        let settings = CoachSettings::default();
        let once = coach_table_of(&twin.crew, &gates, &settings).expect("table");
        assert_eq!(
            serde_json::to_string(&once).ok(),
            serde_json::to_string(&coach_table(&twin.crew, &stroke, &settings).expect("table")).ok()
        );
        assert_eq!(Synchrony::of_gates(&gates, &twin.crew), Synchrony::of_strokes(&stroke.filtered, &stroke.strokes.kept, &twin.crew));
        let signatures = CrewSignatures::of_gates(&gates, &twin.crew).expect("signatures");
        for (rower, signature) in twin.crew.rowers.iter().zip(&signatures.rowers) {
            let alone = rowdyn_dynamics::rower_signature(&stroke.filtered, &stroke.strokes.kept, rower).expect("signature");
            assert_eq!(&alone, signature, "{name} seat {}", rower.seat);
        }
    }
}
