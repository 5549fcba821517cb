//! The gate-only "real" twins (fixtures/sessions/*_real*, docs/model.md §9): PowerLine
//! trace files with `Speed` ≈ 0, `Distance` all 0, a tilted accelerometer,
//! ±6 % per-gate force errors and `GateForceY` as PowerLine writes it. The
//! model must find the mean speed from the physics (docs/model.md §9).

use std::path::PathBuf;

use rowdyn_dynamics::{ProcessSettings, SpeedSource};
use rowdyn_session::Session;

/// The copy of a twin's manifest without its C1, beside its data.
const CLASS_DRAG: &str = "class_drag.ron";

const SESSIONS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/sessions");

/// Every `*_real*` session's manifest and its truth.
fn real_twins() -> Vec<(PathBuf, serde_json::Value)> {
    let mut found = Vec::new();
    let dir = std::fs::read_dir(SESSIONS).expect("fixtures/sessions");
    for entry in dir {
        let path = entry.expect("entry").path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default().to_owned();
        if !name.contains("_real") {
            continue;
        }
        let manifest = std::fs::read_dir(&path)
            .expect("session dir")
            .map(|e| e.expect("entry").path())
            .find(|p| p.extension().is_some_and(|e| e == "ron") && !p.ends_with(CLASS_DRAG))
            .expect("a manifest");
        let truth = serde_json::from_str(&std::fs::read_to_string(path.join("truth.json")).expect("truth.json")).expect("JSON");
        found.push((manifest, truth));
    }
    found.sort_by(|a, b| a.0.cmp(&b.0));
    assert!(found.len() >= 6, "{} real twins", found.len());
    found
}

fn recording_speed(truth: &serde_json::Value) -> f64 {
    truth["sensors"]["recording_mean_speed_mps"].as_f64().or_else(|| truth["mean_speed_mps"].as_f64()).expect("truth speed")
}

#[test]
fn with_the_true_drag_the_mean_speed_comes_from_the_physics_within_1_5_percent() {
    for (manifest, truth) in real_twins() {
        let session = Session::load(&manifest).expect("loads");
        let model = session.crew_model(&ProcessSettings::default()).expect("model");
        let speed = model.speed.as_ref().expect("a speed choice");
        let expected = recording_speed(&truth);
        let name = manifest.display();
        let error = speed.mean_mps / expected - 1.0;
        println!(
            "{name}: {:?} {:.4} [{:.4}, {:.4}] truth {expected:.4} ({:+.2} %)",
            speed.source,
            speed.mean_mps,
            speed.low_mps,
            speed.high_mps,
            100.0 * error
        );
        assert!(error.abs() < 0.015, "{name}: {} against {expected} ({:+.2} %)", speed.mean_mps, 100.0 * error);
        assert!(
            speed.low_mps <= expected && expected <= speed.high_mps,
            "{name}: {expected} outside [{}, {}]",
            speed.low_mps,
            speed.high_mps
        );
        assert_eq!(model.constants.v_avg.to_bits(), speed.mean_mps.to_bits(), "{name}: the model runs at the chosen speed");
        if truth["sensors"]["distance_channel"]["Gps"].is_object() {
            assert_eq!(speed.source, SpeedSource::Distance, "{name}");
            assert!(error.abs() < 0.005, "{name}: the GPS distance gives {} against {expected}", speed.mean_mps);
        }
        if truth["sensors"]["speed_channel"] == "scaled" {
            let scale = truth["sensors"]["speed_channel_scale"].as_f64().expect("scale");
            assert_ne!(speed.source, SpeedSource::SpeedChannel, "{name}: an impeller that reads low is not used");
            // "reads N % low", N within the physics' own 1.5 % of the truth.
            let named = speed.notes.iter().find_map(|n| {
                let rest = n.strip_prefix("the Speed channel reads ")?;
                let (percent, tail) = rest.split_once(" % ")?;
                tail.starts_with("low").then(|| percent.parse::<f64>().ok()).flatten()
            });
            let percent = named.unwrap_or_else(|| panic!("{name}: {:?} names no low Speed channel", speed.notes));
            assert!((percent - 100.0 * (1.0 - scale)).abs() <= 2.0, "{name}: reads {percent} % low, the truth is {scale}");
        }
    }
}

#[test]
fn with_the_class_drag_the_band_contains_the_true_mean_speed() {
    for (manifest, truth) in real_twins() {
        let text = std::fs::read_to_string(&manifest).expect("manifest");
        let without: String = text.lines().filter(|l| !l.contains("drag_c1")).map(|l| format!("{l}\n")).collect();
        assert_ne!(without, text, "{}: the twin's manifest gives its C1", manifest.display());
        let copy = manifest.with_file_name(CLASS_DRAG);
        std::fs::write(&copy, &without).expect("write");
        let loaded = Session::load(&copy);
        std::fs::remove_file(&copy).expect("remove");
        let model = loaded.expect("loads").crew_model(&ProcessSettings::default()).expect("model");
        let speed = model.speed.as_ref().expect("a speed choice");
        let expected = recording_speed(&truth);
        let name = manifest.display();
        println!("{name}: {:?} {:.4} [{:.4}, {:.4}] truth {expected:.4}", speed.source, speed.mean_mps, speed.low_mps, speed.high_mps);
        if speed.source == SpeedSource::Momentum {
            assert!(
                speed.low_mps <= expected && expected <= speed.high_mps,
                "{name}: {expected} outside [{}, {}]",
                speed.low_mps,
                speed.high_mps
            );
            // The class formula's ±10 % in C1 alone is about ±5 % in speed.
            assert!(speed.high_mps - speed.low_mps > 0.05 * expected, "{name}: a band too narrow for an unknown C1");
        }
    }
}
