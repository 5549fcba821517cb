//! The slipping blade (docs/model.md §8) through the `rowdyn` binary: the blade
//! fit of `analyze`, sweeps in mode `Hydrodynamic` with their energy audit,
//! the bounded optimiser, and a twin that slips.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use std::process::Command;

fn rowdyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rowdyn"))
}

fn fixture(path: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures")).join(path)
}

fn json(args: &[&str], paths: &[PathBuf]) -> serde_json::Value {
    let out = rowdyn().args(args).args(paths).output().expect("run rowdyn");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON")
}

fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rowdyn-cli-hydro-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

#[test]
fn analyze_fits_the_blade_of_a_slip_twin() {
    let v = json(&["analyze", "--json", "-"], &[fixture("sessions/lw2x_32_blade/lw2x_32_blade.ron")]);
    let b = &v["blade"];
    assert_eq!(b["law"], "Pope");
    assert_eq!(b["rower_motion"], "seat");
    assert!(b["skipped"].is_null());
    for key in [
        "threshold_share",
        "speed_factor",
        "speed_factor_iterations",
        "w_handle_j",
        "w_slip_j",
        "w_prop_j",
        "w_drag_j",
        "w_crew_j",
        "closure_j",
    ] {
        assert!(b[key].is_number(), "{key}: {b}");
    }
    let rowers = b["rowers"].as_array().unwrap();
    assert_eq!(rowers.len(), 2);
    for r in rowers {
        for key in [
            "c2_n_s2_per_m2",
            "c2_pointwise_n_s2_per_m2",
            "c2_std_error_n_s2_per_m2",
            "r_squared",
            "samples",
            "mean_slip_mps",
            "blade_efficiency",
        ] {
            assert!(r[key].is_number(), "{key}: {r}");
        }
        // The twin's blades: C2 = 60 (its realistic noise and sensor error included).
        let c2 = r["c2_n_s2_per_m2"].as_f64().unwrap();
        assert!((c2 / 60.0 - 1.0).abs() < 0.1, "{c2}");
        let e = r["blade_efficiency"].as_f64().unwrap();
        assert!(e > 0.6 && e < 0.8, "{e}");
    }
    let closure = b["closure_j"].as_f64().unwrap() / b["w_handle_j"].as_f64().unwrap();
    assert!(closure.abs() < 0.03, "{closure}");
    // The table says the same.
    let out = rowdyn().arg("analyze").arg(fixture("sessions/lw2x_32_blade/lw2x_32_blade.ron")).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("blade (Pope") && text.contains("speed-matching factor") && text.contains("W_slip"), "{text}");
}

#[test]
fn analyze_without_boat_speed_estimates_it_and_fits_the_blades_at_it() {
    // The slip twin's session without its v_avg (and it has no Speed channel).
    let dir = scratch("nospeed");
    let src = fixture("sessions/lw2x_32_blade");
    std::fs::copy(src.join("lw2x_32_blade.csv"), dir.join("lw2x_32_blade.csv")).unwrap();
    let manifest = std::fs::read_to_string(src.join("lw2x_32_blade.ron")).unwrap();
    let without: String = manifest.lines().filter(|l| !l.contains("v_avg")).map(|l| format!("{l}\n")).collect();
    assert_ne!(without, manifest);
    std::fs::write(dir.join("s.ron"), without).unwrap();
    let csv = std::fs::read_to_string(dir.join("lw2x_32_blade.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    let speed = header.split(',').position(|c| c == "boat_speed");
    if let Some(col) = speed {
        // Drop the speed channel too: no boat speed information at all.
        let lines: Vec<String> = csv
            .lines()
            .map(|l| l.split(',').enumerate().filter(|(k, _)| *k != col).map(|(_, c)| c).collect::<Vec<_>>().join(","))
            .collect();
        std::fs::write(dir.join("lw2x_32_blade.csv"), lines.join("\n") + "\n").unwrap();
    }
    let truth: f64 =
        manifest.lines().find_map(|l| l.trim().strip_prefix("v_avg:")).and_then(|v| v.trim().trim_end_matches(',').parse().ok()).unwrap();
    let v = json(&["analyze", "--json", "-"], &[dir.join("s.ron")]);
    // No instrument gives the speed: the momentum balance does, banded, and
    // every later step (the blade fit among them) runs at it.
    let speed = &v["speed"];
    assert_eq!(speed["source"], "momentum", "{speed}");
    assert_eq!(v["v_avg_source"], "Estimated");
    let (mean, low, high) = (speed["mean_mps"].as_f64().unwrap(), speed["low_mps"].as_f64().unwrap(), speed["high_mps"].as_f64().unwrap());
    assert!(low < truth && truth < high, "{truth} outside [{low}, {high}]");
    assert!((mean - truth).abs() < 0.015 * truth, "{mean} against {truth}");
    assert_eq!(v["v_avg_mps"].as_f64().map(f64::to_bits), Some(mean.to_bits()), "the model runs at the chosen speed");
    assert!(v["notes"].as_array().unwrap().iter().any(|n| n.as_str().unwrap().contains("estimated from the momentum balance")));
    let b = &v["blade"];
    assert!(b["rowers"][0]["c2_n_s2_per_m2"].as_f64().is_some(), "{b}");
}

#[test]
fn a_hydrodynamic_sweep_audits_every_row() {
    let dir = scratch("sweep");
    let csv = dir.join("hydro.csv");
    let v = json(
        &["sweep", "--json", "-", "--threads", "2", "--columns", "all", "--out", csv.to_str().unwrap()],
        &[fixture("sweeps/lw2x_hydro.ron")],
    );
    // The file names no mode: the slipping blade is the default.
    assert_eq!(v["mode"], "Hydrodynamic");
    assert_eq!(v["configurations"], 75);
    assert_eq!(v["energy_creating"], 0);
    let base = v["baseline_audit"]["w_handle_j"].as_f64().unwrap();
    assert!(v["baseline_audit"]["closure_j"].as_f64().unwrap().abs() < 1e-4 * base);
    assert!(v["best"]["audit"]["w_slip_j"].as_f64().unwrap() > 0.0);
    // The best configuration's gain, checked at half the simulation's steps.
    let gain = v["best"]["mean_speed_mps"].as_f64().unwrap() - v["baseline_mean_speed_mps"].as_f64().unwrap();
    let half = v["best"]["gain_at_half_step_mps"].as_f64().unwrap();
    assert!(gain > 0.01 && (gain - half).abs() < 1e-4, "{gain} vs {half} at half the steps");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header,
        [
            "r1_inboard",
            "r2_inboard",
            "r2_blade_area",
            "feasible",
            "mean_speed_mps",
            "work_r1_j",
            "work_r2_j",
            "reason",
            "w_handle_j",
            "w_slip_j",
            "w_prop_j",
            "w_drag_j",
            "w_crew_j",
            "closure_j",
            "implied_slip_j",
            "creates_energy",
            "blade_law_ratio",
            "rower_motion",
            "mean_speed_change_low_mps",
            "mean_speed_change_high_mps"
        ]
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 75);
    for r in &rows {
        assert_eq!(r[3], "true");
        let f = |k: usize| r[k].parse::<f64>().unwrap();
        assert!(f(13).abs() < 1e-4 * f(8), "{r:?}");
        assert_eq!(r[15], "false");
    }
    // More blade area is faster (with the inboards unchanged).
    let speed =
        |area: &str| rows.iter().find(|r| r[0] == "0" && r[1] == "0" && r[2] == area).map(|r| r[4].parse::<f64>().unwrap()).unwrap();
    assert!(speed("1.1") > speed("1") && speed("1") > speed("0.9"));
}

#[test]
fn the_thesis_mode_flags_what_the_water_could_not_deliver() {
    // The same grid in the thesis' mode, by its name `Thesis`.
    let dir = scratch("thesis");
    let text = std::fs::read_to_string(fixture("sweeps/lw2x_hydro.ron")).unwrap();
    let session = fixture("sessions/lw2x_32_blade/lw2x_32_blade.ron");
    let thesis = text
        .replace("../sessions/lw2x_32_blade/lw2x_32_blade.ron", session.to_str().unwrap())
        .replace("Axis(rower: 2, param: BladeArea, values: [0.9, 1.0, 1.1]),", "")
        .replace("    ],\n)", "    ],\n    mode: Thesis,\n)");
    std::fs::write(dir.join("thesis.ron"), thesis).unwrap();
    let csv = dir.join("thesis.csv");
    let v = json(&["sweep", "--json", "-", "--columns", "all", "--out", csv.to_str().unwrap()], &[dir.join("thesis.ron")]);
    assert_eq!(v["mode"], "ForceConstrained");
    // No forward simulation, no steps to halve.
    assert!(v["best"].get("gain_at_half_step_mps").is_none(), "{}", v["best"]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<Vec<&str>> = text.lines().skip(1).map(|l| l.split(',').collect()).collect();
    let ratio = |a: &str, b: &str| rows.iter().find(|r| r[0] == a && r[1] == b).map(|r| r[15].parse::<f64>().unwrap()).unwrap();
    // The lever's blade force against the water's at that blade speed: ≈ 1
    // unchanged, falling as the inboard grows.
    assert!(ratio("0", "0") > 0.8 && ratio("0", "0") < 1.25, "{}", ratio("0", "0"));
    assert!(ratio("0.04", "0.04") < ratio("0", "0") && ratio("0", "0") < ratio("-0.04", "-0.04"));
}

#[test]
fn optimise_searches_without_a_grid() {
    let v = json(&["sweep", "--optimise", "--json", "-", "--threads", "2"], &[fixture("sweeps/lw2x_hydro.ron")]);
    let o = &v["optimised"];
    assert!(o["mean_speed_mps"].as_f64().unwrap() >= v["baseline_mean_speed_mps"].as_f64().unwrap());
    let axes = o["axes"].as_array().unwrap();
    assert_eq!(axes.len(), 3);
    for a in axes {
        assert!(["Interior", "Lower", "Upper", "Fixed"].contains(&a["bound"].as_str().unwrap()), "{a}");
    }
    assert!(o["audit"]["w_slip_j"].as_f64().unwrap() > 0.0);
    let gain = o["mean_speed_mps"].as_f64().unwrap() - v["baseline_mean_speed_mps"].as_f64().unwrap();
    assert!((gain - o["gain_at_half_step_mps"].as_f64().unwrap()).abs() < 1e-4, "{o}");
    // Its start, the session's rigging, gains nothing at any step.
    assert_eq!(o["grid_best"]["gain_at_half_step_mps"].as_f64(), Some(0.0));
    // --optimise writes no grid.
    let out = rowdyn().args(["sweep", "--optimise", "--out", "x.csv"]).arg(fixture("sweeps/lw2x_hydro.ron")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn synth_writes_a_twin_that_slips_at_a_second_rigging() {
    let dir = scratch("synth");
    let spec = std::fs::read_to_string(fixture("twins/lw2x_32_blade.ron")).unwrap().replace(
        "blade: Some(TwinBlade(law: Pope, c2_n_s2_per_m2: 60.0)),",
        "blade: Some(TwinBlade(law: Pope, c2_n_s2_per_m2: 60.0)),\n    changes: [TwinChange(seat: 2, inboard_m: 0.02, blade_area: 1.1)],",
    );
    std::fs::write(dir.join("twin.ron"), spec).unwrap();
    let out = rowdyn().arg("synth").arg(dir.join("twin.ron")).arg("--out").arg(dir.join("out")).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let truth: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("out/truth.json")).unwrap()).unwrap();
    let blade = &truth["blade"];
    assert_eq!(blade["law"], "Pope");
    assert!((blade["c2_n_s2_per_m2"][1].as_f64().unwrap() - 66.0).abs() < 1e-9);
    let reference = &blade["reference"];
    for i in 0..2 {
        let (w, w0) = (blade["work_j"][i].as_f64().unwrap(), reference["work_j"][i].as_f64().unwrap());
        assert!((w / w0 - 1.0).abs() < 1e-6, "{w} vs {w0}");
    }
    let manifest = std::fs::read_to_string(dir.join("out/lw2x_32_blade.ron")).unwrap();
    assert!(manifest.contains("inboard_m: 0.9"), "{manifest}");
    // A second rigging without a blade law is a clear error.
    let bad = std::fs::read_to_string(fixture("twins/lw2x_32.ron"))
        .unwrap()
        .replace("    seed: 32,", "    seed: 32,\n    changes: [TwinChange(seat: 1, inboard_m: 0.01)],");
    std::fs::write(dir.join("bad.ron"), bad).unwrap();
    let out = rowdyn().arg("synth").arg(dir.join("bad.ron")).arg("--out").arg(dir.join("bad")).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("blade law"));
}

/// A Hydrodynamic sweep file of one rower's inboard on `session`.
fn inboard_sweep(dir: &std::path::Path, session: &std::path::Path) -> PathBuf {
    let text = format!(
        "Sweep(\n    session: {:?},\n    grid: [\n        Axis(rower: 1, param: Inboard, values: [-0.01, 0.0, 0.01]),\n        Axis(rower: 5, param: Inboard, values: [-0.01, 0.0, 0.01]),\n    ],\n    mode: Hydrodynamic,\n)\n",
        session.to_str().unwrap()
    );
    let path = dir.join("inboard.ron");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_gate_only_eight_at_20_strokes_per_minute_gets_a_hydrodynamic_sweep() {
    // The slip twin rows 20 str/min with a 1.05 s drive, gate sensors only:
    // the law fits its blades and the zero change is the measured speed.
    let session = fixture("sessions/m8+_20_gates_blade/m8__20_gates_blade_powerline.ron");
    let truth: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixture("sessions/m8+_20_gates_blade/truth.json")).unwrap()).unwrap();
    let v = json(&["analyze", "--json", "-"], std::slice::from_ref(&session));
    let b = &v["blade"];
    assert!(b["warnings"].is_null(), "{b}");
    for r in b["rowers"].as_array().unwrap() {
        let c2 = r["c2_pointwise_n_s2_per_m2"].as_f64().unwrap();
        assert!((c2 / 100.0 - 1.0).abs() < 0.05, "{r}");
        assert!(r["r_squared"].as_f64().unwrap() > 0.9, "{r}");
        // With the speed matching on the `crew` motion (the sweeps' own),
        // within 10 % for a noisy twin.
        let matched = r["c2_n_s2_per_m2"].as_f64().unwrap();
        assert!((matched / 100.0 - 1.0).abs() < 0.1, "{r}");
    }
    assert_eq!(b["rower_motion"], "crew");
    let dir = scratch("gates20");
    let csv = dir.join("inboard.csv");
    let s = json(&["sweep", "--json", "-", "--out", csv.to_str().unwrap()], &[inboard_sweep(&dir, &session)]);
    assert_eq!(s["mode"], "Hydrodynamic");
    assert_eq!(s["rower_motion"], "crew");
    assert_eq!(s["feasible"], 9);
    let measured = truth["mean_speed_mps"].as_f64().unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let zero = text.lines().skip(1).map(|l| l.split(',').collect::<Vec<_>>()).find(|r| r[0] == "0" && r[1] == "0").unwrap();
    let speed: f64 = zero[3].parse().unwrap();
    assert!((speed - measured).abs() < 0.005, "{speed} vs {measured}");
    let base = s["baseline_audit"]["w_handle_j"].as_f64().unwrap();
    assert!(s["baseline_audit"]["closure_j"].as_f64().unwrap().abs() < 1e-4 * base);
}

#[test]
fn a_recorded_blade_slower_than_the_water_is_named() {
    // The kinematic twin's 1.2 s drive at 20 str/min: its blades move slower
    // than the water while its boat goes 4.9 m/s, which no blade can do.
    let session = fixture("sessions/m8+_20_gates/m8__20_gates_powerline.ron");
    let v = json(&["analyze", "--json", "-"], std::slice::from_ref(&session));
    let warnings = v["blade"]["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let w = warnings[0].as_str().unwrap();
    assert!(w.starts_with("rowers 1, 2, 3, 4, 5, 6, 7, 8: the recorded blade moves slower than the water"), "{w}");
    assert!(w.contains("check v_avg or the piece distance"), "{w}");
    let text = rowdyn().arg("analyze").arg(&session).output().unwrap();
    assert!(String::from_utf8_lossy(&text.stdout).contains("warning: rowers 1, 2, 3, 4, 5, 6, 7, 8: the recorded blade"));
    // A Hydrodynamic sweep either answers with the warning in its notes or
    // stops naming the cause; never a silent number.
    let dir = scratch("slower");
    let out = rowdyn().args(["sweep", "--json", "-", "--out"]).arg(dir.join("s.csv")).arg(inboard_sweep(&dir, &session)).output().unwrap();
    if out.status.success() {
        let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert!(s["notes"].as_array().unwrap().iter().any(|n| n.as_str().unwrap().contains("slower than the water")), "{s}");
    } else {
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("more than this crew's handle forces can give with any blade") && err.contains("slower than the water"),
            "{err}"
        );
    }
}

#[test]
fn a_blade_that_does_not_slip_by_the_law_is_named() {
    // The shipped double is a twin whose blade force is whatever the lever
    // demands: the law, speed-matched, loses more at its blades than the
    // recorded oars do (W_handle − W_prop).
    let v = json(&["analyze", "--json", "-"], &[fixture("sessions/lw2x_32/lw2x_32.ron")]);
    let b = &v["blade"];
    let warnings = b["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let w = warnings[0].as_str().unwrap();
    assert!(w.starts_with("rowers 1, 2: the law's slip loss over the measured drive is 1.3"), "{w}");
    assert!(w.contains("× what the recorded oar loses (W_handle − W_prop), beyond ±15 %"), "{w}");
    // The crew's totals say the same: 709.8 J against 520.8 J.
    let ratio = b["w_slip_j"].as_f64().unwrap() / (b["w_handle_j"].as_f64().unwrap() - b["w_prop_j"].as_f64().unwrap());
    assert!(ratio > 1.15, "{b}");
    // The slip twin's blades obey the law (3.4 % apart): nothing to say.
    let v = json(&["analyze", "--json", "-"], &[fixture("sessions/lw2x_32_blade/lw2x_32_blade.ron")]);
    assert!(v["blade"]["warnings"].is_null(), "{}", v["blade"]);
    // A Hydrodynamic sweep of the double carries it in its notes.
    let dir = scratch("unbalanced");
    let sweep = dir.join("inboard.ron");
    let text = format!(
        "Sweep(session: {:?}, calibrate: true, grid: [Axis(rower: 1, param: Inboard, values: [-0.01, 0.0, 0.01])])",
        fixture("sessions/lw2x_32/lw2x_32.ron")
    );
    std::fs::write(&sweep, text).unwrap();
    let s = json(&["sweep", "--json", "-", "--out", dir.join("s.csv").to_str().unwrap()], &[sweep]);
    let notes = s["notes"].as_array().unwrap();
    assert!(notes.iter().any(|n| n.as_str().unwrap().starts_with("blade law: rowers 1, 2: the law's slip loss")), "{notes:?}");
}
