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

/// A file in the temporary folder for output a test does not read: tests
/// never write to `/dev/null` as a file path (a regression in the output
/// rule would replace the machine's device, as root).
fn discarded(name: &str) -> String {
    std::env::temp_dir().join(format!("rowdyn-cli-discard-{}-{name}", std::process::id())).display().to_string()
}

fn json_of(args: &[&str], files: &[PathBuf]) -> serde_json::Value {
    let out = rowdyn().args(args).args(files).output().expect("run rowdyn");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON")
}

fn truth(session: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(fixture(&format!("sessions/{session}/truth.json"))).expect("truth.json");
    serde_json::from_str(&text).expect("truth JSON")
}

#[test]
fn calibrate_recovers_the_twin_sensor_error_with_the_cli_md_keys() {
    let json = json_of(&["calibrate", "--bootstrap", "50", "--json", "-"], &[fixture("sessions/lw2x_32/lw2x_32.ron")]);
    for key in ["objective", "rowers", "rmse_mps2_before", "rmse_mps2_after", "return_error_m_after", "solver"] {
        assert!(json.get(key).is_some(), "{key}");
    }
    assert_eq!(json["solver"]["name"], "clarabel");
    assert_eq!(json["solver"]["status"], "Solved");
    assert!(json["solver"]["iterations"].as_u64().is_some());
    let truth = truth("lw2x_32");
    for (i, rower) in json["rowers"].as_array().expect("rowers").iter().enumerate() {
        assert_eq!(rower["seat"].as_u64(), Some(i as u64 + 1));
        let gain = rower["gain"].as_f64().unwrap_or(0.0);
        let offset = rower["offset_n"].as_f64().unwrap_or(0.0);
        assert!((gain - truth["foot_gain"][i].as_f64().unwrap_or(0.0)).abs() < 0.02, "gain {gain}");
        assert!((offset - truth["foot_offset_n"][i].as_f64().unwrap_or(0.0)).abs() < 5.0, "offset {offset}");
        let ci = rower["gain_ci"].as_array().expect("bootstrap interval");
        assert!(ci[0].as_f64() <= Some(gain) && ci[1].as_f64() >= Some(gain));
    }
    assert!(json["rmse_mps2_after"].as_f64() < json["rmse_mps2_before"].as_f64());
}

#[test]
fn calibrate_several_sessions_gives_one_joint_correction_and_per_session_rows() {
    let outing = fixture("sessions/lw2x_outing/lw2x_outing.ron");
    let json = json_of(&["calibrate", "--bootstrap", "0", "--json", "-"], &[fixture("sessions/lw2x_32/lw2x_32.ron"), outing]);
    let sessions = json["sessions"].as_array().expect("sessions");
    assert_eq!(sessions.len(), 2);
    for s in sessions {
        for key in ["name", "rmse_mps2_before", "rmse_mps2_after", "return_error_m_after"] {
            assert!(s.get(key).is_some(), "sessions[].{key}");
        }
    }
    assert_eq!(json["rowers"].as_array().map(Vec::len), Some(2));
}

#[test]
fn calibrate_a_different_crew_is_an_error() {
    let out = rowdyn()
        .args(["calibrate", "--bootstrap", "0"])
        .arg(fixture("sessions/lw2x_32/lw2x_32.ron"))
        .arg(fixture("sessions/w4x_34/w4x_34.ron"))
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("seat") || err.contains("rowers"), "{err}");
}

#[test]
fn fit_params_reports_parameters_and_bounds() {
    let json = json_of(&["fit-params", "--json", "-"], &[fixture("sessions/m1x_30/m1x_30.ron")]);
    let names: Vec<&str> = json["parameters"].as_array().expect("parameters").iter().filter_map(|p| p["name"].as_str()).collect();
    assert_eq!(names.len(), 4, "{names:?}");
    assert!(json["rmse_mps2_after"].as_f64() <= json["rmse_mps2_before"].as_f64());
    assert!(json["on_bounds"].is_array());
}

#[test]
fn sweep_streams_the_cli_md_columns_and_summarises() {
    let dir = std::env::temp_dir().join(format!("rowdyn-cli-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let csv = dir.join("sweep.csv");
    let out = rowdyn()
        .arg("sweep")
        .arg(fixture("sweeps/lw2x_inboard.ron"))
        .arg("--out")
        .arg(&csv)
        .args(["--json", "-", "--threads", "2"])
        .output()
        .expect("run");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&csv).expect("csv");
    let mut lines = text.lines();
    // docs/cli.md's columns in their order, then the default's energy verdict
    // (docs/model.md §8) and the band.
    assert_eq!(
        lines.next(),
        Some(
            "r1_inboard,r2_inboard,feasible,mean_speed_mps,work_r1_j,work_r2_j,reason,\
             closure_j,creates_energy,mean_speed_change_low_mps,mean_speed_change_high_mps"
        )
    );
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').take(4).filter_map(|c| c.parse().ok()).collect()).collect();
    assert_eq!(rows.len(), 9);
    // Thesis table 6.3: speed rises along every row and column.
    let speed = |i: usize| rows[i][2];
    for r in 0..3 {
        assert!(speed(3 * r) < speed(3 * r + 1) && speed(3 * r + 1) < speed(3 * r + 2));
        assert!(speed(r) < speed(r + 3) && speed(r + 3) < speed(r + 6));
    }
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(json["configurations"].as_u64(), Some(9));
    assert_eq!(json["calibrated"], true);
    // The fastest is the longest inboard for both: on the grid's upper ends.
    assert_eq!(json["best_on_bounds"], serde_json::json!(["r1_inboard (upper end)", "r2_inboard (upper end)"]));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_eight_with_gate_sensors_only_gets_handle_and_m_sys_and_the_skipped_reasons() {
    let json = json_of(&["analyze", "--json", "-"], &[fixture("sessions/m8+_36_gates/m8__36_powerline.ron")]);
    assert_eq!(json["boat_accel"]["m_sys"]["rower_motion"], "handle");
    assert!(json["boat_accel"]["m_sys"]["rmse_mps2"].is_number());
    assert!(json["boat_accel"]["f_foots"]["rmse_mps2"].is_null());
    assert!(json["boat_accel"]["f_foots"]["skipped"].as_str().is_some_and(|s| s.contains("foot_fx")));
    assert_eq!(json["rower_motion"]["handle"]["return_error_m"].as_array().map(Vec::len), Some(8));
    for method in ["forces", "system", "seat"] {
        assert!(json["rower_motion"][method]["return_error_m"].is_null(), "{method}");
        assert!(json["rower_motion"][method]["skipped"].is_string(), "{method}");
    }
    assert_eq!(json["strokes"]["kept"].as_u64(), Some(22));
}

#[test]
fn the_same_twin_as_csv_and_as_powerline_trace_analyses_identically() {
    let dir = std::env::temp_dir().join(format!("rowdyn-cli-formats-{}", std::process::id()));
    for format in ["csv", "powerline"] {
        let out = rowdyn()
            .arg("synth")
            .arg(fixture("twins/lw2x_32.ron"))
            .arg("--out")
            .arg(dir.join(format))
            .args(["--format", format])
            .output()
            .expect("run");
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    let csv = json_of(&["analyze", "--json", "-"], &[dir.join("csv/lw2x_32.ron")]);
    let trace = json_of(&["analyze", "--json", "-"], &[dir.join("powerline/lw2x_32_powerline.ron")]);
    assert_eq!(csv, trace);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sweep_modes_differ_and_refine_flags_the_bounds() {
    let (force_out, periodic_out) = (discarded("force.csv"), discarded("periodic.csv"));
    let force = json_of(&["sweep", "--json", "-", "--refine", "--out", &force_out], &[fixture("sweeps/lw2x_inboard.ron")]);
    let periodic = json_of(&["sweep", "--json", "-", "--out", &periodic_out], &[fixture("sweeps/lw2x_periodic.ron")]);
    let _ = (std::fs::remove_file(&force_out), std::fs::remove_file(&periodic_out));
    let best = |j: &serde_json::Value| j["best"]["mean_speed_mps"].as_f64().unwrap_or(0.0);
    let base = |j: &serde_json::Value| j["baseline_mean_speed_mps"].as_f64().unwrap_or(0.0);
    // In the periodic steady state the extra push builds up until drag balances it.
    assert!(best(&periodic) - base(&periodic) > best(&force) - base(&force), "{} vs {}", best(&periodic), best(&force));
    let axes = force["refined"]["axes"].as_array().expect("refined axes");
    assert_eq!(axes.len(), 2);
    assert!(axes.iter().all(|a| a["bound"] == "Upper"), "{axes:?}");
}

#[test]
fn sweep_writes_a_heat_map_for_any_two_axes() {
    let dir = std::env::temp_dir().join(format!("rowdyn-cli-heatmap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("output folder");
    let out = rowdyn()
        .arg("sweep")
        .arg(fixture("sweeps/lw2x_grid.ron"))
        .arg("--out")
        .arg(dir.join("sweep.csv"))
        .args(["--heatmap", "r1_foot_stretcher,r2_inboard", "--plots"])
        .arg(&dir)
        .output()
        .expect("run");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let svg = std::fs::read_to_string(dir.join("sweep-speed.svg")).expect("heat map");
    // 11 foot-stretcher columns × 9 inboard rows (a cell that creates energy
    // has its red frame on top, a second `cell creates-energy` rect).
    let frames = svg.matches("class=\"cell creates-energy\"").count();
    assert_eq!(svg.matches("class=\"cell").count() - frames, 99);
    assert!(svg.contains("r1_foot_stretcher change (cm)") && svg.contains("r2_inboard change (cm)"));
    let bad = rowdyn()
        .arg("sweep")
        .arg(fixture("sweeps/lw2x_grid.ron"))
        .arg("--out")
        .arg(dir.join("bad.csv"))
        .args(["--heatmap", "r9_span,r2_inboard", "--plots"])
        .arg(&dir)
        .output()
        .expect("run");
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("no sweep axis `r9_span`"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn calibrate_with_smart_compensation_solves_and_says_so() {
    let json =
        json_of(&["calibrate", "--smart-compensation", "--bootstrap", "0", "--json", "-"], &[fixture("sessions/lw2x_32/lw2x_32.ron")]);
    assert_eq!(json["correction_profile"], "Descending");
    assert_eq!(json["solver"]["status"], "Solved");
    let before = json["rmse_mps2_before"].as_f64().unwrap_or(0.0);
    let after = json["rmse_mps2_after"].as_f64().unwrap_or(f64::MAX);
    assert!(after < before, "{after} vs {before}");
}

// ---- Crew technique: synchrony, strokes, match ----

/// The analytic normalised drive signature of a twin rower: handle force
/// `sin²φ·(1 + skew·cos φ)` against her normalised arc `s = (1 − cos φ)/2`.
fn twin_signature(skew: f64) -> Vec<f64> {
    let f: Vec<f64> = (0..50)
        .map(|j| {
            let s = j as f64 / 49.0;
            let phi = (1.0 - 2.0 * s).clamp(-1.0, 1.0).acos();
            phi.sin().powi(2) * (1.0 + skew * phi.cos())
        })
        .collect();
    let mean = f.iter().sum::<f64>() / f.len() as f64;
    f.iter().map(|v| v / mean).collect()
}

fn rms(a: &[f64], b: &[f64]) -> f64 {
    (a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>() / a.len() as f64).sqrt()
}

#[test]
fn analyze_json_has_synchrony_per_seat_and_the_signature_matrix() {
    let out = rowdyn().args(["analyze", "--json", "-"]).arg(fixture("sessions/w4x_sync/w4x_sync.ron")).output().expect("run rowdyn");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let sync = json["synchrony"].as_array().expect("synchrony list");
    assert_eq!(sync.len(), 4);
    // The twin's bow is 30 ms late, two 15 ms, three in time, on the stroke seat.
    for (entry, truth) in sync.iter().zip([30.0, 15.0, 0.0, 0.0]) {
        assert!(entry["seat"].is_number());
        for key in ["catch_ms", "finish_ms", "peak_force_ms"] {
            assert!(entry[key]["mean"].is_number() && entry[key]["sd"].is_number(), "{key}: {entry}");
        }
        let catch = entry["catch_ms"]["mean"].as_f64().unwrap_or(f64::NAN);
        assert!((catch - truth).abs() < 3.0, "{catch} vs {truth}");
    }
    let sig = &json["signatures"];
    assert_eq!(sig["odd_one_out_seat"].as_u64(), Some(3), "{sig}");
    assert_eq!(sig["rms_difference"].as_array().map(Vec::len), Some(4));
    assert_eq!(sig["correlation"][0].as_array().map(Vec::len), Some(4));
    // The docs/cli.md keys are all still there.
    assert!(json["boat_accel"]["m_sys"]["rmse_mps2"].is_number() && json["strokes"]["catch_indices"].is_array());
}

#[test]
fn strokes_writes_one_row_per_kept_stroke() {
    let dir = std::env::temp_dir().join(format!("rowdyn-cli-strokes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let csv = dir.join("strokes.csv");
    let out = rowdyn()
        .arg("strokes")
        .arg(fixture("sessions/w4x_sync/w4x_sync.ron"))
        .arg("--csv")
        .arg(&csv)
        .args(["--json", "-"])
        .output()
        .expect("run rowdyn");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let rows = json["rows"].as_array().expect("rows");
    assert_eq!(rows.len() as u64, json["kept"].as_u64().unwrap_or(0));
    assert!(rows.iter().all(|r| r["skill"].as_f64().is_some_and(|s| s > 0.5 && s <= 1.0)), "{}", rows[0]);
    let text = std::fs::read_to_string(&csv).expect("csv");
    let mut lines = text.lines();
    let header = lines.next().expect("header");
    assert!(header.starts_with("stroke,catch_index,start_s,duration_s,rate_spm,mean_speed_mps,work_r1_j"), "{header}");
    assert!(header.contains("peak_force_r4_n") && header.contains("m_sys_rmse_mps2,skill") && header.contains("catch_r4_ms"), "{header}");
    // The gate forces come after the first columns (docs/cli.md), so readers by position keep those.
    assert!(
        header.ends_with("catch_r4_ms,peak_gate_force_r1_n,peak_gate_force_r2_n,peak_gate_force_r3_n,peak_gate_force_r4_n"),
        "{header}"
    );
    assert_eq!(lines.count(), rows.len());
    // Segments of a whole outing: a segment column, rows for each.
    let seg = dir.join("segments.csv");
    let out = rowdyn()
        .arg("strokes")
        .arg(fixture("sessions/lw2x_outing/lw2x_outing.ron"))
        .arg("--segments")
        .arg("--csv")
        .arg(&seg)
        .output()
        .expect("run");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&seg).expect("csv");
    assert!(text.starts_with("segment,stroke,"));
    let segments: std::collections::BTreeSet<&str> = text.lines().skip(1).filter_map(|l| l.split(',').next()).collect();
    assert!(segments.len() >= 2, "{segments:?}");
}

#[test]
fn match_picks_the_line_up_the_twins_say_is_closest() {
    let out = rowdyn()
        .arg("match")
        .arg(fixture("sessions/w4x_sync/w4x_sync.ron"))
        .arg(fixture("sessions/w4x_match/w4x_match.ron"))
        .args(["--json", "-"])
        .output()
        .expect("run rowdyn");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(json["search"]["exhaustive"].as_bool(), Some(true));
    // The truth: the twins' force_skew (fixtures/twins/w4x_sync.ron, w4x_match.ron), in candidate order.
    let skews = [0.3, 0.3, -0.15, 0.3, 0.33, 0.0, 0.65, -0.3];
    let curves: Vec<Vec<f64>> = skews.iter().map(|s| twin_signature(*s)).collect();
    let mut best: Option<(f64, Vec<u64>)> = None;
    for a in 0..8 {
        for b in a + 1..8 {
            for c in b + 1..8 {
                for d in c + 1..8 {
                    let m = [a, b, c, d];
                    let mut sum = 0.0;
                    for i in 0..4 {
                        for j in i + 1..4 {
                            sum += rms(&curves[m[i]], &curves[m[j]]);
                        }
                    }
                    if best.as_ref().is_none_or(|(s, _)| sum < *s) {
                        best = Some((sum, m.iter().map(|&k| k as u64).collect()));
                    }
                }
            }
        }
    }
    let truth = best.map(|(_, m)| m).unwrap_or_default();
    let picked: Vec<u64> =
        json["lineups"][0]["rowers"].as_array().map(|a| a.iter().filter_map(|v| v.as_u64()).collect()).unwrap_or_default();
    assert_eq!(picked, truth, "{}", json["lineups"]);
}

#[test]
fn match_refuses_sessions_of_different_classes() {
    let out = rowdyn()
        .arg("match")
        .arg(fixture("sessions/w4x_sync/w4x_sync.ron"))
        .arg(fixture("sessions/lw2x_32/lw2x_32.ron"))
        .output()
        .expect("run rowdyn");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("lw2x_32.ron") && err.contains("2x") && err.contains("4x") && err.contains("seat count"), "{err}");
    // A target class of the other kind.
    let out = rowdyn().arg("match").arg(fixture("sessions/w4x_sync/w4x_sync.ron")).args(["--class", "2-"]).output().expect("run rowdyn");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("sweep"), "{}", String::from_utf8_lossy(&out.stderr));
    // Line-ups of a double from one quad's scullers: fine.
    let out =
        rowdyn().arg("match").arg(fixture("sessions/w4x_sync/w4x_sync.ron")).args(["--class", "2x", "--json", "-"]).output().expect("run");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn a_catch_shift_sweep_names_its_column_and_its_infeasible_rows() {
    let dir = std::env::temp_dir().join(format!("rowdyn-cli-shift-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let sweep = dir.join("shift.ron");
    let session = fixture("sessions/w4x_sync/w4x_sync.ron");
    std::fs::write(
        &sweep,
        format!(
            "Sweep(session: {:?}, calibrate: false, mode: PeriodicDrag, grid: [Axis(rower: 1, param: CatchShift, values: [-30.0, 0.0, 5000.0])])",
            session.display().to_string()
        ),
    )
    .expect("write");
    let csv = dir.join("shift.csv");
    let out = rowdyn().arg("sweep").arg(&sweep).arg("--out").arg(&csv).output().expect("run rowdyn");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&csv).expect("csv");
    assert!(text.starts_with("r1_catch_shift_ms,feasible,mean_speed_mps,work_r1_j"), "{text}");
    let last = text.lines().nth(3).unwrap_or("");
    assert!(last.starts_with("5000,false") && last.contains("past the stroke"), "{last}");
}

#[test]
fn a_gate_only_eight_gets_skill_crew_and_kinematic_with_the_reasons_in_words() {
    let json = json_of(&["analyze", "--json", "-"], &[fixture("sessions/m8+_20_gates/m8__20_gates_powerline.ron")]);
    // Skill next to every RMSE; the handle method is worse than a constant and says so.
    let m_sys = &json["boat_accel"]["m_sys"];
    assert!(m_sys["skill"].as_f64().is_some_and(|s| s < 0.0), "{m_sys}");
    assert_eq!(m_sys["note"], "worse than a constant");
    assert!(json["boat_accel"]["f_foots"]["skill"].is_null());
    let kinematic = &json["boat_accel"]["m_sys_kinematic"];
    assert!(kinematic["skill"].as_f64().is_some_and(|s| s > 0.8), "{kinematic}");
    let fit = &json["rower_motion"]["kinematic"]["fit"];
    assert!(fit["cross_validated_skill"].as_f64().is_some_and(|s| s > 0.8), "{fit}");
    assert_eq!(json["rower_motion"]["kinematic"]["return_error_m"].as_array().map(Vec::len), Some(8));
    // The crew method: a line per rower, the crew's return error and what closes it.
    let crew = &json["rower_motion"]["crew"];
    assert_eq!(crew["return_error_m"].as_array().map(Vec::len), Some(8));
    assert!(crew["crew_total"]["return_error_m"].as_f64().is_some_and(|e| e.abs() < 0.03), "{crew}");
    assert!(crew["crew_total"]["closing_drag_c1"].is_number() && crew["crew_total"]["closing_v_avg_mps"].is_number());
    // …checked against its bound per stroke (docs/model.md §9).
    let check = &crew["crew_total"]["return_check"];
    assert_eq!(check["within"], true, "{check}");
    assert!(check["bound_m"].as_f64().is_some_and(|b| b > 0.02) && check["parts"].as_array().is_some_and(|p| p.len() >= 7), "{check}");
    // The tilted accelerometer's bias is removed and reported; the negative Speed is ignored, named.
    assert!(json["accel_bias"]["removed_mps2"].as_f64().is_some_and(|b| (b + 0.565).abs() < 0.01), "{}", json["accel_bias"]);
    assert!(json["accel_bias"]["pitch_deg"].as_f64().is_some_and(|p| (p + 3.3).abs() < 0.01));
    assert_eq!(json["v_avg_source"], "Piece");
    let notes: Vec<&str> = json["notes"].as_array().expect("notes").iter().filter_map(|n| n.as_str()).collect();
    assert!(notes.iter().any(|n| n.contains("`boat_speed`") && n.contains("negative")), "{notes:?}");
    assert!(notes.iter().any(|n| n.contains("piece")), "{notes:?}");
    // The table says it in words too.
    let out = rowdyn().arg("analyze").arg(fixture("sessions/m8+_20_gates/m8__20_gates_powerline.ron")).output().expect("run");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("worse than a constant") && text.contains("cross-validated skill") && text.contains("within its bound"),
        "{text}"
    );
}

#[test]
fn calibrate_on_a_gate_only_crew_says_in_one_line_there_is_nothing_to_calibrate() {
    for args in [&["calibrate"][..], &["calibrate", "--json", "-"], &["fit-params"]] {
        let out = rowdyn().args(args).arg(fixture("sessions/w4x_24_gates/w4x_24_gates.ron")).output().expect("run");
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(
            stderr.contains("nothing to calibrate") && stderr.contains("r1_foot_fx") && stderr.contains("w4x_24_gates.ron"),
            "{stderr}"
        );
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn a_gate_only_sweep_runs_on_the_crew_motion_and_names_it() {
    let dir = std::env::temp_dir().join(format!("rowdyn-cli-gates-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let csv = dir.join("sweep.csv");
    let out = rowdyn()
        .arg("sweep")
        .arg(fixture("sweeps/w4x_24_gates_grid.ron"))
        .arg("--out")
        .arg(&csv)
        .args(["--json", "-", "--columns", "all"])
        .output()
        .expect("run");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(json["rower_motion"], "crew");
    assert_eq!(json["calibrated"], false);
    assert!(json["notes"].as_array().is_some_and(|n| n.iter().any(|n| n.as_str().is_some_and(|s| s.contains("ignored")))));
    let text = std::fs::read_to_string(&csv).expect("csv");
    let mut lines = text.lines();
    let header = lines.next().expect("header");
    assert!(
        header.contains(",reason,w_handle_j,")
            && header.ends_with(",blade_law_ratio,rower_motion,mean_speed_change_low_mps,mean_speed_change_high_mps"),
        "{header}"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 147);
    let motion = header.split(',').position(|c| c == "rower_motion").expect("rower_motion");
    assert!(rows.iter().all(|r| r.split(',').nth(motion) == Some("crew")));
    // The zero-change row (the middle of every axis) is the measured mean speed.
    let zero = rows.iter().find(|r| r.split(',').take(3).all(|v| v.parse::<f64>().is_ok_and(|v| v.abs() < 1e-12))).expect("zero row");
    let speed: f64 = zero.split(',').nth(4).and_then(|v| v.parse().ok()).expect("speed");
    let analysis = json_of(&["analyze", "--json", "-"], &[fixture("sessions/w4x_24_gates/w4x_24_gates.ron")]);
    let measured = analysis["mean_speed_mps"].as_f64().expect("mean speed");
    assert!((speed - measured).abs() < 0.005, "{speed} vs {measured}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn segments_of_a_gate_only_eight_carry_skill_and_the_kinematic_model() {
    let json = json_of(&["analyze", "--segments", "--json", "-"], &[fixture("sessions/m8+_28_gates/m8__28_gates_powerline.ron")]);
    let segments = json["segments"].as_array().expect("segments");
    assert!(!segments.is_empty());
    for s in segments {
        let accel = &s["boat_accel"];
        assert!(accel["m_sys"]["skill"].is_number() && accel["m_sys_kinematic"]["skill"].is_number(), "{s}");
        assert!(accel["f_foots"]["skill"].is_null());
        assert!(s["accel_bias"]["removed_mps2"].as_f64().is_some_and(|b| (b - 0.12).abs() < 0.01), "{}", s["accel_bias"]);
    }
    let out =
        rowdyn().args(["analyze", "--segments"]).arg(fixture("sessions/m8+_28_gates/m8__28_gates_powerline.ron")).output().expect("run");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("kinematic RMSE (skill, cv)") && text.contains("worse than a constant"), "{text}");
}

/// docs/cli.md `--columns`: every column, a chosen few in the table's order,
/// and an unknown name refused before anything is written, naming the
/// allowed ones.
#[test]
fn sweep_columns_are_chosen_and_unknown_ones_refused() {
    let dir = std::env::temp_dir().join(format!("rowdyn-cli-columns-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let csv = dir.join("sweep.csv");
    let run = |columns: &str| {
        rowdyn()
            .arg("sweep")
            .arg(fixture("sweeps/lw2x_inboard.ron"))
            .arg("--out")
            .arg(&csv)
            .args(["--columns", columns])
            .output()
            .expect("run")
    };
    let out = run("all");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&csv).expect("csv");
    assert_eq!(
        text.lines().next(),
        Some(
            "r1_inboard,r2_inboard,feasible,mean_speed_mps,work_r1_j,work_r2_j,reason,\
             w_handle_j,w_slip_j,w_prop_j,w_drag_j,w_crew_j,closure_j,implied_slip_j,creates_energy,blade_law_ratio,rower_motion,\
             mean_speed_change_low_mps,mean_speed_change_high_mps"
        )
    );
    // A row at the table's precision: 6 decimals of m/s, 2 of J, 4 of the ratio.
    let row: Vec<&str> = text.lines().nth(1).expect("row").split(',').collect();
    assert_eq!(row[3].split('.').nth(1).map(str::len), Some(6), "{row:?}");
    assert_eq!(row[7].split('.').nth(1).map(str::len), Some(2), "{row:?}");
    assert_eq!(row[15].split('.').nth(1).map(str::len), Some(4), "{row:?}");
    let out = run("w_handle_j,axes,mean_speed_mps");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&csv).expect("csv");
    assert_eq!(text.lines().next(), Some("r1_inboard,r2_inboard,mean_speed_mps,w_handle_j"));
    assert_eq!(text.lines().count(), 10);
    std::fs::remove_file(&csv).expect("remove");
    let out = run("mean_speed");
    assert_eq!(out.status.code(), Some(2), "a usage error");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("--columns") && stderr.contains("`mean_speed`") && stderr.contains("mean_speed_mps"), "{stderr}");
    assert!(!csv.exists(), "nothing written");
    let _ = std::fs::remove_dir_all(&dir);
}

fn text_of(args: &[&str], files: &[PathBuf]) -> String {
    let out = rowdyn().args(args).args(files).output().expect("run rowdyn");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).expect("UTF-8")
}

/// The lines of `text` wider than 100 columns, within the coach's tables.
fn wide_coach_lines(text: &str) -> Vec<&str> {
    let start = text.find("The coach's table").or_else(|| text.find("stroke by stroke")).expect("a coach's table");
    text[start..].lines().take_while(|l| !l.starts_with("blades") && !l.starts_with("blade ")).filter(|l| l.chars().count() > 100).collect()
}

#[test]
fn analyze_gives_the_coachs_table_of_an_eight_in_seat_blocks_with_its_threshold() {
    let eight = fixture("sessions/m8+_20_gates/m8__20_gates_powerline.ron");
    let text = text_of(&["analyze"], std::slice::from_ref(&eight));
    assert!(text.contains("The coach's table, seats 1–4") && text.contains("The coach's table, seats 5–8"), "{text}");
    assert!(text.contains("slips at a gate force of 200 N (sweep default"), "{text}");
    assert!(text.contains("catch slip (°)") && text.contains("rhythm (%)"), "{text}");
    assert_eq!(wide_coach_lines(&text), Vec::<&str>::new());
    let json = json_of(&["analyze", "--json", "-"], std::slice::from_ref(&eight));
    let coach = &json["coach"];
    assert_eq!(coach["slip_threshold_n"].as_f64(), Some(200.0));
    assert_eq!(coach["slip_threshold_source"], "sweep default");
    assert_eq!(coach["seats"].as_array().map(Vec::len), Some(8));
    assert!(coach.get("strokes").is_none(), "analyze gives the means; strokes --json the strokes");
    // The library's own table, to the bit.
    let session = rowdyn::Session::open(&eight, &Default::default()).expect("opens");
    let table = session.coach(&Default::default()).expect("the table");
    for (seat, summary) in coach["seats"].as_array().expect("seats").iter().zip(&table.seats) {
        let mean = summary.metric("catch_slip_rad").map(|s| s.mean.to_bits());
        assert_eq!(seat["catch_slip_rad"]["mean"].as_f64().map(f64::to_bits), mean, "{seat}");
        assert!(["agrees", "contradicts", "unchecked"].contains(&seat["side_check"].as_str().unwrap_or("")), "{seat}");
    }
    // A higher threshold is reached later and left earlier: both slips grow.
    let higher = json_of(&["analyze", "--slip-threshold-n", "400", "--json", "-"], std::slice::from_ref(&eight));
    assert_eq!(higher["coach"]["slip_threshold_source"], "set");
    assert_eq!(higher["coach"]["slip_threshold_n"].as_f64(), Some(400.0));
    let slip = |v: &serde_json::Value, seat: usize, key: &str| v["coach"]["seats"][seat][key]["mean"].as_f64().expect("a slip");
    for seat in 0..8 {
        for key in ["catch_slip_rad", "release_slip_rad"] {
            assert!(slip(&higher, seat, key) > slip(&json, seat, key), "seat {} {key}", seat + 1);
        }
    }
    assert!(text_of(&["analyze", "--slip-threshold-n", "400"], &[eight]).contains("400 N (set;"));
}

#[test]
fn a_slip_threshold_that_is_not_a_force_above_0_is_a_usage_error() {
    for bad in ["0", "-50", "NaN", "inf", "lots"] {
        for command in ["analyze", "strokes"] {
            let flag = format!("--slip-threshold-n={bad}");
            let out = rowdyn().args([command, flag.as_str()]).arg(fixture("sessions/lw2x_32/lw2x_32.ron")).output().expect("run");
            assert_eq!(out.status.code(), Some(2), "{command} {bad}");
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(err.contains("--slip-threshold-n") && (err.contains("above 0 N") || err.contains("not a number")), "{err}");
        }
    }
}

#[test]
fn strokes_gives_the_coachs_table_stroke_by_stroke() {
    let eight = fixture("sessions/m8+_20_gates/m8__20_gates_powerline.ron");
    let json = json_of(&["strokes", "--json", "-"], std::slice::from_ref(&eight));
    let coach = &json["coach"];
    let strokes = coach["strokes"].as_array().expect("strokes");
    assert_eq!(Some(strokes.len() as u64), json["kept"].as_u64());
    assert_eq!(coach["kept_strokes"], json["kept"]);
    assert!(strokes.iter().all(|s| s["seats"].as_array().map(Vec::len) == Some(8)));
    assert!(strokes[0]["seats"][0]["metrics"]["drive_time_s"].as_f64().is_some_and(|t| t > 0.5 && t < 1.5), "{}", strokes[0]);
    let text = text_of(&["strokes"], &[eight]);
    for seat in 1..=8 {
        assert!(text.contains(&format!("Seat {seat} (")), "seat {seat}: {text}");
    }
    assert_eq!(wide_coach_lines(&text), Vec::<&str>::new());
    // A sculler: both gates in the JSON, the combination stated, the sculling default.
    let quad = fixture("sessions/w4x_24_gates/w4x_24_gates.ron");
    let json = json_of(&["strokes", "--json", "-"], std::slice::from_ref(&quad));
    assert_eq!(json["coach"]["slip_threshold_source"], "sculling default");
    assert_eq!(json["coach"]["strokes"][0]["seats"][0]["gates"].as_array().map(Vec::len), Some(2));
    assert!(text_of(&["analyze"], &[quad]).contains("a sculler: angles, slips"));
}
