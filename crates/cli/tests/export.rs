//! `rowdyn` on whole PowerLine CSV exports: the shipped example, with and
//! without its manifest, pieces, both marker styles.

use std::path::{Path, PathBuf};
use std::process::Command;

fn rowdyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rowdyn"))
}

fn fixture(path: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures")).join(path)
}

fn example() -> PathBuf {
    fixture("sessions/m2-_pieces/m2__pieces_export.csv")
}

fn json(args: &[&str], path: &Path) -> serde_json::Value {
    let out = rowdyn().args(args).arg(path).args(["--json", "-"]).output().expect("run rowdyn");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON")
}

#[test]
fn the_shipped_export_analyses_without_a_manifest_and_says_where_values_came_from() {
    let j = json(&["analyze"], &example());
    assert!(j["strokes"]["kept"].as_u64().unwrap_or(0) > 10);
    let s = &j["sources"];
    assert_eq!(s["class"]["value"], "2-");
    assert_eq!(s["class"]["source"], "file");
    assert_eq!(s["boat_mass_kg"]["source"], "default");
    assert_eq!(s["rowers"][0]["name"]["value"], "Anna Bow");
    assert_eq!(s["rowers"][0]["mass_kg"]["value"], 76.4);
    assert_eq!(s["rowers"][0]["mass_kg"]["source"], "file");
    assert_eq!(s["rowers"][1]["side"]["value"], "Port");
    assert_eq!(s["rowers"][1]["side"]["source"], "file");
    assert_eq!(s["v_avg_mps"]["source"], "file");
    assert_eq!(j["v_avg_source"], "File");
    let sections = j["export"]["sections"].as_array().expect("sections");
    assert!(sections.iter().any(|x| x["name"] == "GPS Info" && x["status"] == "skipped"));
    assert!(sections.iter().any(|x| x["name"] == "Periodic" && x["status"] == "read"));
    assert_eq!(j["export"]["pieces"].as_array().map(Vec::len), Some(2));
    // rowdyn vs PowerLine, per gate and per stroke.
    let p = &j["powerline"];
    assert!(p["matched"].as_u64().unwrap_or(0) >= 12, "{p}");
    for gate in p["gates"].as_array().expect("gates") {
        assert!(gate["catch_angle_deg"]["max_abs_difference"].as_f64().unwrap_or(9.0) < 1.0, "{gate}");
        assert!(gate["drive_time_s"]["max_abs_difference"].as_f64().unwrap_or(9.0) < 0.02, "{gate}");
    }
    assert!(p["rowers"][0]["power_relative"].as_f64().unwrap_or(1.0).abs() < 0.05);
    assert_eq!(p["strokes"].as_array().map(Vec::len), p["matched"].as_u64().map(|n| n as usize));
}

#[test]
fn the_manifest_fills_in_what_the_export_lacks_and_piece_picks_the_piece() {
    let manifest = fixture("sessions/m2-_pieces/m2__pieces_export.ron");
    let j = json(&["analyze", "--piece", "2"], &manifest);
    let s = &j["sources"];
    assert_eq!(s["piece"], 2);
    assert_eq!(s["boat_mass_kg"]["source"], "manifest");
    assert_eq!(s["rowers"][0]["span_m"]["source"], "manifest");
    assert_eq!(s["rowers"][0]["inboard_m"]["source"], "file");
    assert_eq!(s["window_s"]["value"][0], 30.0);
    assert!((j["strokes"]["rate_spm"].as_f64().unwrap_or(0.0) - 36.0).abs() < 0.2);
    let out = rowdyn().args(["analyze", "--piece", "3"]).arg(&manifest).output().expect("run");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("pieces 1..=2"), "{}", String::from_utf8_lossy(&out.stderr));
    let out = rowdyn().args(["analyze", "--piece", "1"]).arg(fixture("sessions/lw2x_32/lw2x_32.ron")).output().expect("run");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--piece needs a PowerLine CSV export"));
}

#[test]
fn segments_of_an_export_are_its_pieces() {
    let j = json(&["analyze", "--segments"], &example());
    let segments = j["segments"].as_array().expect("segments");
    assert_eq!(segments.len(), 2);
    for (k, (segment, rate)) in segments.iter().zip([30.0, 36.0]).enumerate() {
        assert_eq!(segment["piece"], k + 1);
        assert!((segment["rate_spm"].as_f64().unwrap_or(0.0) - rate).abs() < 0.2, "{segment}");
        assert!(segment["boat_accel"]["m_sys"]["rmse_mps2"].is_number());
    }
    assert!(j["powerline"]["matched"].as_u64().unwrap_or(0) > 10);
    let text = rowdyn().args(["analyze", "--segments"]).arg(example()).output().expect("run");
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(text.contains("2 steady segments") && text.contains("rowdyn vs PowerLine"), "{text}");
}

#[test]
fn synth_writes_both_marker_styles_and_they_analyse_alike() {
    let dir = std::env::temp_dir().join(format!("rowdyn-cli-export-{}", std::process::id()));
    let mut results = Vec::new();
    for markers in ["equals", "spreadsheet"] {
        let out_dir = dir.join(markers);
        let out = rowdyn()
            .arg("synth")
            .arg(fixture("twins/m2-_pieces.ron"))
            .args(["--format", "powerline-export", "--markers", markers, "--out"])
            .arg(&out_dir)
            .output()
            .expect("run rowdyn");
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let data = out_dir.join("m2__pieces_export.csv");
        let text = std::fs::read_to_string(&data).expect("export");
        assert_eq!(text.contains("#ERROR!,Crew Info"), markers == "spreadsheet");
        assert_eq!(text.contains("===== Crew Info"), markers == "equals");
        let mut j = json(&["analyze"], &out_dir.join("m2__pieces_export.ron"));
        assert_eq!(j["export"]["markers"], markers);
        for key in ["markers", "file"] {
            j["export"][key] = serde_json::Value::Null;
        }
        j["sources"]["manifest"] = serde_json::Value::Null;
        results.push(j);
    }
    assert_eq!(results[0], results[1]);
    // The shipped example is what synth writes.
    let shipped = std::fs::read_to_string(example()).expect("shipped");
    assert_eq!(std::fs::read_to_string(dir.join("equals/m2__pieces_export.csv")).expect("written"), shipped);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_report_of_an_export_compares_rowdyn_with_powerline() {
    let dir = std::env::temp_dir().join(format!("rowdyn-cli-export-report-{}", std::process::id()));
    let out = rowdyn().arg("report").arg(example()).args(["--resamples", "0", "--out"]).arg(&dir).output().expect("run rowdyn");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let page = std::fs::read_to_string(dir.join("index.html")).expect("page");
    assert!(page.contains("rowdyn vs PowerLine") && page.contains("Where each value came from") && page.contains("GPS Info"));
    let _ = std::fs::remove_dir_all(&dir);
}
