//! Text output fits a terminal: no line of `analyze`, `strokes`,
//! `calibrate` or `sweep` text on any shipped fixture is longer than 100
//! characters by default; `--wide` puts every table row on one line; the
//! JSON does not change with it.
#![allow(missing_docs)]
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failed unwrap is a failed test

use std::path::{Path, PathBuf};
use std::process::Command;

const WIDTH: usize = 100;

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).canonicalize().unwrap()
}

/// The fixtures of `folder` matching `*.ron` one folder down (`sessions`)
/// or in it (`sweeps`), relative to the root as a user types them.
fn fixtures(pattern: &str) -> Vec<String> {
    let mut found = Vec::new();
    let base = root().join("fixtures");
    let walk = |dir: &Path, found: &mut Vec<String>| {
        for entry in std::fs::read_dir(dir).unwrap().map(Result::unwrap) {
            let path = entry.path();
            if path.extension().is_some_and(|e| e == "ron") {
                found.push(path.strip_prefix(root()).unwrap().display().to_string());
            }
        }
    };
    match pattern {
        "sessions" => {
            for entry in std::fs::read_dir(base.join("sessions")).unwrap().map(Result::unwrap) {
                walk(&entry.path(), &mut found);
            }
        }
        other => walk(&base.join(other), &mut found),
    }
    found.sort();
    assert!(!found.is_empty(), "no fixtures in {pattern}");
    found
}

/// Runs `rowdyn ARGS` from the root; its stdout and stderr lines.
fn run(args: &[&str]) -> (bool, Vec<String>) {
    let out = Command::new(env!("CARGO_BIN_EXE_rowdyn")).args(args).current_dir(root()).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    (out.status.success(), text.lines().map(str::to_owned).collect())
}

fn too_long(lines: &[String]) -> Vec<String> {
    lines.iter().filter(|l| l.chars().count() > WIDTH).map(|l| format!("{} chars: {l}", l.chars().count())).collect()
}

/// Every run on every fixture, on two threads (the machine's cores).
fn every(runs: Vec<Vec<String>>) -> Vec<(Vec<String>, bool, Vec<String>)> {
    let (tx, rx) = std::sync::mpsc::channel();
    let runs = std::sync::Mutex::new(runs.into_iter());
    std::thread::scope(|scope| {
        for _ in 0..2 {
            let tx = tx.clone();
            let runs = &runs;
            scope.spawn(move || loop {
                let Some(args) = runs.lock().unwrap().next() else { break };
                let refs: Vec<&str> = args.iter().map(String::as_str).collect();
                let (ok, lines) = run(&refs);
                tx.send((args, ok, lines)).unwrap();
            });
        }
    });
    drop(tx);
    rx.into_iter().collect()
}

#[test]
fn no_text_line_of_any_fixture_is_over_100_characters() {
    let dir = std::env::temp_dir().join(format!("rowdyn-width-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut runs: Vec<Vec<String>> = Vec::new();
    for session in fixtures("sessions") {
        for args in [&["analyze"][..], &["analyze", "--segments"], &["strokes"], &["calibrate", "--bootstrap", "40"]] {
            runs.push(args.iter().map(|a| (*a).to_owned()).chain([session.clone()]).collect());
        }
    }
    for (k, sweep) in fixtures("sweeps").into_iter().enumerate() {
        let table = dir.join(format!("{k}.csv")).display().to_string();
        runs.push(vec!["sweep".into(), sweep, "--out".into(), table, "--refine".into()]);
    }
    let mut failures = Vec::new();
    for (args, _ok, lines) in every(runs) {
        // An error stays one line per cause (docs/cli.md, "Exit status and
        // messages": scripts read them so); everything else fits.
        let text: Vec<String> = lines.into_iter().filter(|l| !l.starts_with("error: ") && !l.starts_with("  caused by: ")).collect();
        let long = too_long(&text);
        if !long.is_empty() {
            failures.push(format!("rowdyn {}:\n  {}", args.join(" "), long.join("\n  ")));
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(failures.is_empty(), "{} runs print lines over {WIDTH} characters:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn wide_puts_every_row_on_one_line_and_leaves_the_json_alone() {
    let eight = "fixtures/sessions/m8+_36/m8__36.ron";
    let (ok, narrow) = run(&["strokes", eight]);
    assert!(ok && too_long(&narrow).is_empty(), "{narrow:#?}");
    assert!(narrow.iter().any(|l| l.trim_start().starts_with("seats ")), "an eight's strokes come in seat blocks: {narrow:#?}");
    let (ok, wide) = run(&["strokes", eight, "--wide"]);
    assert!(ok);
    let header = wide.iter().find(|l| l.trim_start().starts_with("stroke ")).expect("the strokes' header");
    assert!(header.contains("W1") && header.contains("Fg8") && header.chars().count() > WIDTH, "{header}");
    assert!(!wide.iter().any(|l| l.trim_start().starts_with("seats ")), "--wide splits no table");
    for args in [&["analyze", eight, "--json", "-"][..], &["strokes", eight, "--json", "-"]] {
        let plain = Command::new(env!("CARGO_BIN_EXE_rowdyn")).args(args).current_dir(root()).output().unwrap();
        let wide = Command::new(env!("CARGO_BIN_EXE_rowdyn")).args(args).arg("--wide").current_dir(root()).output().unwrap();
        assert!(plain.status.success() && plain.stdout == wide.stdout, "{args:?}: --wide changes the JSON");
    }
}

/// The strokes' table lists the gate force beside the handle force: larger
/// by the lever (docs/model.md §3, (3.9)).
#[test]
fn strokes_list_the_peak_gate_force_beside_the_handle_force() {
    let out = Command::new(env!("CARGO_BIN_EXE_rowdyn"))
        .args(["strokes", "fixtures/sessions/lw2x_32_blade/lw2x_32_blade.ron", "--json", "-"])
        .current_dir(root())
        .output()
        .unwrap();
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = json["rows"].as_array().unwrap();
    assert!(!rows.is_empty());
    for row in rows {
        let handle: Vec<f64> = row["peak_force_n"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        let gate: Vec<f64> = row["peak_gate_force_n"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        assert_eq!(handle.len(), gate.len());
        for (h, g) in handle.iter().zip(&gate) {
            // The gate carries handle + blade: 1 + l_in*/l_out* ≈ 1.47 for this scull.
            assert!(*g > 1.3 * h && *g < 1.7 * h, "gate {g} N against handle {h} N");
        }
    }
    let (_, text) = run(&["strokes", "fixtures/sessions/lw2x_32_blade/lw2x_32_blade.ron"]);
    let header = text.iter().find(|l| l.trim_start().starts_with("stroke ")).unwrap();
    let (h, g) = (header.find("Fh1").expect("handle force"), header.find("Fg1").expect("gate force"));
    assert!(g > h && g - h < 8, "the gate force right after the handle force: {header}");
    assert!(text.iter().any(|l| l.contains("at handle Fh and gate Fg")), "the legend names both");
}
