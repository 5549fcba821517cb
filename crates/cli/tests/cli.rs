//! The `rowdyn` binary end to end on the shipped sessions.

use std::path::PathBuf;
use std::process::Command;

fn rowdyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rowdyn"))
}

fn fixture(path: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures")).join(path)
}

#[test]
fn analyze_the_readme_session_writes_the_cli_md_keys() {
    let out = rowdyn().args(["analyze", "--json", "-"]).arg(fixture("sessions/lw2x_32/lw2x_32.ron")).output().expect("run rowdyn");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    for key in ["detected", "kept", "catch_indices", "rate_spm", "period_s"] {
        assert!(json["strokes"].get(key).is_some(), "strokes.{key}");
    }
    assert!(json["boat_accel"]["f_foots"]["rmse_mps2"].is_number());
    assert!(json["boat_accel"]["m_sys"]["rmse_mps2"].is_number());
    for method in ["forces", "system", "handle", "seat"] {
        assert_eq!(json["rower_motion"][method]["return_error_m"].as_array().map(Vec::len), Some(2), "{method}");
    }
    assert!(json["mean_speed_mps"].is_number());
    let rate = json["strokes"]["rate_spm"].as_f64().unwrap_or(0.0);
    assert!((rate - 32.0).abs() < 0.1, "{rate}");
}

#[test]
fn analyze_prints_a_summary_table() {
    let out = rowdyn().arg("analyze").arg(fixture("sessions/w4x_34/w4x_34.ron")).output().expect("run rowdyn");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("strokes:") && text.contains("m_sys") && text.contains("forces"), "{text}");
}

#[test]
fn a_missing_session_is_exit_1_with_the_path() {
    let out = rowdyn().args(["analyze", "no/such/session.ron"]).output().expect("run rowdyn");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no/such/session.ron"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_usage_is_exit_2() {
    let out = rowdyn().args(["analyze", "--no-such-flag"]).output().expect("run rowdyn");
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn synth_writes_a_session_that_analyses() {
    let dir = std::env::temp_dir().join(format!("rowdyn-cli-synth-{}", std::process::id()));
    let out = rowdyn().arg("synth").arg(fixture("twins/m1x_30.ron")).arg("--out").arg(&dir).output().expect("run rowdyn");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(dir.join("truth.json").exists());
    let out = rowdyn().args(["analyze", "--json", "-"]).arg(dir.join("m1x_30.ron")).output().expect("run rowdyn");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn analyze_segments_splits_an_outing_into_its_pieces() {
    let out =
        rowdyn().args(["analyze", "--segments", "--json", "-"]).arg(fixture("sessions/lw2x_outing/lw2x_outing.ron")).output().expect("run");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let segments = json["segments"].as_array().expect("segments");
    assert_eq!(segments.len(), 3, "{segments:?}");
    for (segment, rate) in segments.iter().zip([24.0, 28.0, 32.0]) {
        let found = segment["rate_spm"].as_f64().unwrap_or(0.0);
        assert!((found - rate).abs() < 0.3, "{found} vs {rate}");
        assert!(segment["strokes"].as_u64().unwrap_or(0) >= 15);
        assert!(segment["boat_accel"]["m_sys"]["rmse_mps2"].is_number());
        assert!(segment["mean_speed_mps"].is_number());
    }
    // Pieces of 45 s each, on the recording's own time axis.
    let start = segments[1]["start_s"].as_f64().unwrap_or(0.0);
    assert!((start - 45.0).abs() < 2.5, "{start}");
    // The top level describes the longest segment (the 32 str/min piece).
    assert!((json["strokes"]["rate_spm"].as_f64().unwrap_or(0.0) - 32.0).abs() < 0.3);
}
