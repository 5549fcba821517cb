//! A PowerLine trace export on the command line without a manifest: every
//! command takes it, `analyze` lists what it assumed (text and JSON
//! `assumed`), and `rowdyn init` writes the manifest that analyses the same
//! (docs/cli.md, "Assumed values" and "init").

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn rowdyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rowdyn"))
}

fn fixture(path: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures")).join(path)
}

fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rowdyn-cli-init-{}", std::process::id())).join(test);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn ok(out: &Output) -> String {
    assert!(out.status.success(), "exit {:?}: {}", out.status.code(), String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The real-like gate-only eight (no manifest needed), copied into `dir`.
fn eight(dir: &Path) -> PathBuf {
    let export = dir.join("acht.txt");
    std::fs::copy(fixture("sessions/m8+_20_real/m8__20_real.txt"), &export).expect("copy the export");
    export
}

fn analyze_json(session: &Path) -> serde_json::Value {
    let out = rowdyn().args(["analyze", "--json", "-"]).arg(session).output().expect("run rowdyn");
    serde_json::from_str(&ok(&out)).expect("JSON")
}

#[test]
fn analyze_of_a_bare_export_lists_what_it_assumed() {
    let dir = temp_dir("analyze");
    let export = eight(&dir);
    let json = analyze_json(&export);
    let assumed = json["assumed"].as_array().expect("`assumed` is a list");
    let field = |name: &str| assumed.iter().find(|a| a["field"] == name).unwrap_or_else(|| panic!("`{name}` in {assumed:?}"));
    assert_eq!(field("boat.mass_kg")["value"], "96.0");
    assert!(field("boat.mass_kg")["why"].as_str().is_some_and(|w| w.contains("World Rowing")));
    assert_eq!(field("rowers[*].mass_kg")["value"], "80.0");
    assert!(field("model.drag_c1")["why"].as_str().is_some_and(|w| w.contains("±10 %")));
    let mut fields: Vec<&str> = assumed.iter().filter_map(|a| a["field"].as_str()).collect();
    fields.sort_unstable();
    fields.dedup();
    assert_eq!(fields.len(), assumed.len(), "each value once");

    let out = rowdyn().arg("analyze").arg(&export).output().expect("run rowdyn");
    let text = ok(&out);
    assert!(text.contains(&format!("assumed ({} values not in the files", assumed.len())), "{text}");
    assert!(text.contains("  boat.mass_kg = 96.0") && text.contains("rowers[*].side = Starboard, Port"), "{text}");

    // A manifest's analysis lists what it left out: the shipped double gives its oars, not C1.
    let json = analyze_json(&fixture("sessions/lw2x_32/lw2x_32.ron"));
    let fields: Vec<&str> = json["assumed"].as_array().expect("a list").iter().filter_map(|a| a["field"].as_str()).collect();
    assert!(!fields.iter().any(|f| f.starts_with("boat.") || f.starts_with("rowers")), "{fields:?}");
}

#[test]
fn init_writes_a_manifest_that_analyses_as_the_export() {
    let dir = temp_dir("init");
    let export = eight(&dir);
    let out = rowdyn().arg("init").arg(&export).output().expect("run rowdyn");
    ok(&out);
    let manifest = dir.join("acht.ron");
    let text = std::fs::read_to_string(&manifest).expect("init wrote acht.ron beside the export");
    assert!(text.contains("data: \"acht.txt\""), "beside the export, by name: {text}");
    assert!(text.lines().filter(|l| l.contains("// assumed:")).count() >= 8 * 4, "{text}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("acht.ron"));

    let (bare, written) = (analyze_json(&export), analyze_json(&manifest));
    for key in ["strokes", "mean_speed_mps", "v_avg_mps", "rower_motion", "boat_accel"] {
        assert_eq!(bare[key], written[key], "`{key}`: the manifest init writes analyses as the bare export");
    }

    // An existing manifest is not replaced without --force: it may hold edits.
    let again = rowdyn().arg("init").arg(&export).output().expect("run rowdyn");
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    ok(&rowdyn().arg("init").arg(&export).arg("--force").output().expect("run rowdyn"));

    // Elsewhere, the export is named by its absolute path; `-` prints it.
    let other = temp_dir("init_elsewhere").join("m8.ron");
    ok(&rowdyn().arg("init").arg(&export).arg("--out").arg(&other).output().expect("run rowdyn"));
    let text = std::fs::read_to_string(&other).expect("written");
    let absolute = std::fs::canonicalize(&export).expect("the export");
    assert!(text.contains(&format!("data: {:?}", absolute.display().to_string())), "{text}");
    let printed = ok(&rowdyn().arg("init").arg(&export).args(["--out", "-"]).output().expect("run rowdyn"));
    assert!(printed.starts_with("// The manifest of the PowerLine trace export acht.txt"), "{printed}");

    // Of anything but a trace export: what the file is.
    let out = rowdyn().arg("init").arg(fixture("sessions/lw2x_32/lw2x_32.ron")).arg("--out").arg(dir.join("x.ron")).output().expect("run");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("is a RON file"), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn every_session_command_takes_the_bare_export() {
    let dir = temp_dir("commands");
    let export = eight(&dir);
    ok(&rowdyn().args(["strokes", "--json", "-"]).arg(&export).output().expect("strokes"));
    // A gate-only crew has no foot forces to fit: the session opened, and the refusal says why.
    let out = rowdyn().args(["fit-params", "--json", "-"]).arg(&export).output().expect("fit-params");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no foot-stretcher force channels"), "{}", String::from_utf8_lossy(&out.stderr));
    ok(&rowdyn().arg("report").arg(&export).arg("--out").arg(dir.join("report")).output().expect("report"));
    assert!(dir.join("report/index.html").exists());
    // A sweep file whose session is the export.
    let sweep = dir.join("sweep.ron");
    std::fs::write(&sweep, "Sweep(session: \"acht.txt\", grid: [Axis(rower: 1, param: Inboard, values: [0.0, 0.02])], mode: Hydrodynamic)")
        .expect("write the sweep");
    let out = rowdyn().arg("sweep").arg(&sweep).arg("--out").arg(dir.join("sweep.csv")).output().expect("sweep");
    // Without a speed `Hydrodynamic` may decline with the model's reason
    // (docs/model.md §9), but the session opened: no loader's error.
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() || (err.contains("mode Hydrodynamic") && !err.contains("acht.txt")), "{err}");
}

/// The same values, once, in every command that reads the export: `strokes`,
/// `sweep` (JSON and the text on standard error) and the report (docs/cli.md,
/// "Assumed values").
#[test]
fn every_command_of_a_bare_export_lists_the_same_assumed_values() {
    let dir = temp_dir("every-command");
    let export = eight(&dir);
    let fields = |json: &serde_json::Value| -> Vec<String> {
        json["assumed"].as_array().expect("`assumed` is a list").iter().filter_map(|a| a["field"].as_str().map(str::to_owned)).collect()
    };
    let analysed = fields(&analyze_json(&export));
    assert!(analysed.len() >= 8, "{analysed:?}");

    let out = rowdyn().args(["strokes", "--json", "-"]).arg(&export).output().expect("run rowdyn");
    assert_eq!(fields(&serde_json::from_str(&ok(&out)).expect("JSON")), analysed, "strokes --json");
    let out = rowdyn().arg("strokes").arg(&export).output().expect("run rowdyn");
    assert!(ok(&out).contains(&format!("assumed ({} values not in the files", analysed.len())), "strokes text");

    let sweep = dir.join("inboard.ron");
    let grid = "Sweep(session: \"acht.txt\", grid: [Axis(rower: 1, param: Inboard, values: [0.0, 0.02])], mode: ForceConstrained)";
    std::fs::write(&sweep, grid).expect("sweep file");
    let out = rowdyn().arg("sweep").arg(&sweep).args(["--json", "-", "--out"]).arg(dir.join("sweep.csv")).output().expect("run rowdyn");
    assert_eq!(fields(&serde_json::from_str(&ok(&out)).expect("JSON")), analysed, "sweep --json");
    let out = rowdyn().arg("sweep").arg(&sweep).arg("--out").arg(dir.join("sweep.csv")).output().expect("run rowdyn");
    ok(&out);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains(&format!("assumed ({} values not in the files", analysed.len())), "sweep text: {stderr}");

    let report = dir.join("report");
    let out = rowdyn().arg("report").arg(&export).args(["--resamples", "0", "--out"]).arg(&report).output().expect("run rowdyn");
    ok(&out);
    let html = std::fs::read_to_string(report.join("index.html")).expect("index.html");
    assert!(html.contains("Assumed values") && html.contains("boat.mass_kg"), "the report's section");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A manifest that leaves C1 to the class formula: `fit-params` and
/// `calibrate` list it, in text and JSON (under each session's `data`).
#[test]
fn calibrate_and_fit_params_list_what_the_manifest_left_out() {
    let dir = temp_dir("calibrate");
    let shipped = fixture("sessions/lw2x_32");
    std::fs::copy(shipped.join("lw2x_32.csv"), dir.join("lw2x_32.csv")).expect("copy the recording");
    let manifest = std::fs::read_to_string(shipped.join("lw2x_32.ron")).expect("the manifest");
    assert!(manifest.contains("        drag_c1: 5.01,\n"), "the shipped manifest gives C1");
    let session = dir.join("lw2x_32.ron");
    std::fs::write(&session, manifest.replace("        drag_c1: 5.01,\n", "")).expect("write the manifest");
    let analysed: Vec<String> = analyze_json(&session)["assumed"]
        .as_array()
        .expect("a list")
        .iter()
        .filter_map(|a| a["field"].as_str().map(str::to_owned))
        .collect();
    assert!(!analysed.is_empty(), "the double's manifest leaves C1 to the formula");
    let fields = |v: &serde_json::Value| -> Vec<String> {
        v.as_array().expect("a list").iter().filter_map(|a| a["field"].as_str().map(str::to_owned)).collect()
    };
    let out = rowdyn().args(["fit-params", "--json", "-"]).arg(&session).output().expect("run rowdyn");
    let json: serde_json::Value = serde_json::from_str(&ok(&out)).expect("JSON");
    assert_eq!(fields(&json["assumed"]), analysed, "fit-params --json");
    let out = rowdyn().args(["calibrate", "--bootstrap", "0", "--json", "-"]).arg(&session).output().expect("run rowdyn");
    let json: serde_json::Value = serde_json::from_str(&ok(&out)).expect("JSON");
    assert_eq!(fields(&json["data"][0]["assumed"]), analysed, "calibrate --json");
    let out = rowdyn().args(["calibrate", "--bootstrap", "0"]).arg(&session).output().expect("run rowdyn");
    assert!(ok(&out).contains(&format!("assumed ({} values not in the files", analysed.len())), "calibrate text");
    assert!(analysed.iter().any(|f| f == "model.drag_c1"), "{analysed:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
