//! The output rule of every command (docs/cli.md, "Outputs"): an output
//! never replaces an input of the run; a device, a FIFO or a link to one is
//! written in place and a regular file atomically; an interrupt (Ctrl-C,
//! SIGTERM, SIGHUP) leaves no temporary file and says the output is
//! incomplete; `-` is standard output for every output flag.
//!
//! Devices are only ever reached through links in a temporary folder: were
//! the rule broken, the link would be replaced, never the machine's
//! `/dev/null` (these tests run as root on CI).
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failed unwrap is a failed test

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

fn rowdyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rowdyn"))
}

fn fixtures() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"))
}

/// An empty folder of this test's own.
fn folder(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rowdyn-outputs-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// A copy of the lw2x_32 session in `dir` (its data file named `data_name`); the manifest's path.
fn session_in(dir: &Path, data_name: &str) -> PathBuf {
    let src = fixtures().join("sessions/lw2x_32");
    std::fs::copy(src.join("lw2x_32.csv"), dir.join(data_name)).expect("copy data");
    let manifest = std::fs::read_to_string(src.join("lw2x_32.ron")).expect("manifest");
    let manifest = manifest.replacen("\"lw2x_32.csv\"", &format!("{data_name:?}"), 1);
    let path = dir.join("lw2x_32.ron");
    std::fs::write(&path, manifest).expect("write manifest");
    path
}

fn run(args: &[&str], paths: &[&Path]) -> Output {
    let mut cmd = rowdyn();
    cmd.args(args).args(paths);
    cmd.output().expect("run rowdyn")
}

/// Exit status `code` and a message naming every part.
fn fails(out: &Output, code: i32, parts: &[&str]) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "stderr: {err}\nstdout: {}", String::from_utf8_lossy(&out.stdout));
    assert!(!err.contains("panicked"), "{err}");
    for part in parts {
        assert!(err.contains(part), "`{err}` should name `{part}`");
    }
    err
}

fn succeeds(out: &Output) -> String {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Every file of `dir` by name.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).expect("dir").filter_map(Result::ok).map(|e| e.file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

#[test]
fn no_command_writes_over_an_input_of_its_run() {
    let dir = folder("inputs");
    let manifest = session_in(&dir, "lw2x_32.csv");
    let csv = dir.join("lw2x_32.csv");
    let before = std::fs::read(&csv).expect("csv");
    for flag in ["--csv", "--json"] {
        fails(&run(&["strokes", flag], &[&csv, &manifest]), 2, &[flag, "refusing to overwrite", "lw2x_32.csv"]);
        fails(&run(&["strokes", flag], &[&manifest, &manifest]), 2, &[flag, "refusing to overwrite", "lw2x_32.ron"]);
    }
    fails(&run(&["strokes", "--csv"], &[&dir.join("t.csv"), Path::new("--json"), &dir.join("t.csv"), &manifest]), 2, &["the same file"]);
    fails(&run(&["match", "--json"], &[&csv, &manifest, &manifest]), 2, &["--json", "refusing to overwrite"]);
    fails(
        &run(&["lineup", "--class", "1x", "--rate", "32", "--save-squad"], &[&csv, &manifest]),
        2,
        &["--save-squad", "refusing to overwrite"],
    );
    let sweep = dir.join("sweep.ron");
    std::fs::write(&sweep, r#"Sweep(session: "lw2x_32.ron", grid: [Axis(rower: 1, param: Inboard, from: 0.0, to: 0.01, steps: 2)])"#)
        .expect("sweep");
    fails(&run(&["sweep", "--out"], &[&csv, &sweep]), 2, &["--out", "refusing to overwrite"]);
    fails(&run(&["sweep", "--json"], &[&sweep, &sweep]), 2, &["--json", "refusing to overwrite"]);
    // A hard link is the same file by another name.
    let alias = dir.join("alias.csv");
    std::fs::hard_link(&csv, &alias).expect("hard link");
    fails(&run(&["strokes", "--csv"], &[&alias, &manifest]), 2, &["refusing to overwrite"]);
    assert_eq!(std::fs::read(&csv).expect("csv"), before, "the recording is intact");
}

#[test]
fn synth_does_not_write_over_its_own_twin_file() {
    let dir = folder("synth");
    let twin = dir.join("m1x_30.ron");
    std::fs::copy(fixtures().join("twins/m1x_30.ron"), &twin).expect("copy twin");
    let before = std::fs::read(&twin).expect("twin");
    fails(&run(&["synth", "--out"], &[&dir, &twin]), 2, &["--out", "refusing to overwrite", "m1x_30.ron"]);
    assert_eq!(std::fs::read(&twin).expect("twin"), before, "the twin file is intact");
    assert_eq!(names(&dir), ["m1x_30.ron"], "nothing written");
    // Elsewhere it writes its session, and no temporary file stays.
    let out = dir.join("session");
    succeeds(&run(&["synth", "--out"], &[&out, &twin]));
    assert_eq!(names(&out), ["m1x_30.csv", "m1x_30.ron", "truth.json"]);
}

/// The case made up beyond the issue's list: a report (or figures) written
/// into the session's own folder, whose data file happens to be named like
/// the report's page. No flag names the input; the rule of every file
/// output refuses it, and nothing of the report is left behind.
#[test]
fn a_report_page_named_like_an_input_is_refused() {
    let dir = folder("report");
    let manifest = session_in(&dir, "index.html");
    let before = std::fs::read(dir.join("index.html")).expect("data");
    fails(&run(&["report", "--resamples", "0", "--out"], &[&dir, &manifest]), 2, &["refusing to overwrite", "index.html"]);
    assert_eq!(std::fs::read(dir.join("index.html")).expect("data"), before, "the recording is intact");
    assert!(names(&dir).iter().all(|n| !n.contains(".tmp")), "{:?}", names(&dir));
}

#[cfg(unix)]
#[test]
fn devices_fifos_and_links_to_them_are_written_in_place() {
    use std::os::unix::fs::FileTypeExt;
    let dir = folder("devices");
    let session = fixtures().join("sessions/lw2x_32/lw2x_32.ron");
    // A link to /dev/null: the JSON goes nowhere, the link stays a link.
    let null = dir.join("null");
    std::os::unix::fs::symlink("/dev/null", &null).expect("link");
    succeeds(&run(&["analyze", "--json"], &[&null, &session]));
    succeeds(&run(&["strokes", "--csv"], &[&null, &session]));
    assert!(std::fs::symlink_metadata(&null).expect("link").file_type().is_symlink(), "the link was replaced");
    // A link to /dev/full: a write error, exit 1, the link still a link.
    let full = dir.join("full");
    std::os::unix::fs::symlink("/dev/full", &full).expect("link");
    if Path::new("/dev/full").exists() {
        fails(&run(&["analyze", "--json"], &[&full, &session]), 1, &["full", "cannot write"]);
        assert!(std::fs::symlink_metadata(&full).expect("link").file_type().is_symlink());
    }
    // A link to /dev/stdout: the JSON arrives on standard output.
    let stdout = dir.join("stdout");
    std::os::unix::fs::symlink("/dev/stdout", &stdout).expect("link");
    let text = succeeds(&run(&["analyze", "--json"], &[&stdout, &session]));
    assert!(serde_json::from_str::<serde_json::Value>(&text).is_ok(), "{text}");
    // A FIFO: read by another process while rowdyn writes; still a FIFO after.
    let fifo = dir.join("fifo");
    assert!(Command::new("mkfifo").arg(&fifo).status().expect("mkfifo").success());
    let reader = Command::new("cat").arg(&fifo).stdout(Stdio::piped()).spawn().expect("cat");
    succeeds(&run(&["analyze", "--json"], &[&fifo, &session]));
    let read = reader.wait_with_output().expect("cat");
    assert!(serde_json::from_slice::<serde_json::Value>(&read.stdout).is_ok(), "the FIFO's reader got the JSON");
    assert!(std::fs::symlink_metadata(&fifo).expect("fifo").file_type().is_fifo(), "the FIFO was replaced");
    assert_eq!(names(&dir), ["fifo", "full", "null", "stdout"], "no temporary file left");
    // Whatever the tests did, the machine's /dev/null is still a device.
    assert!(std::fs::metadata("/dev/null").expect("/dev/null").file_type().is_char_device());
}

/// A sweep long enough to be interrupted: 60⁴ configurations.
fn long_sweep(dir: &Path) -> PathBuf {
    let sweep = dir.join("big.ron");
    let axes: Vec<String> = [(1, "Inboard"), (1, "FootStretcher"), (2, "Inboard"), (2, "FootStretcher")]
        .iter()
        .map(|(rower, param)| format!("Axis(rower: {rower}, param: {param}, from: -0.04, to: 0.04, steps: 60)"))
        .collect();
    let text =
        format!("Sweep(session: {:?}, calibrate: false, grid: [{}])", fixtures().join("sessions/lw2x_32/lw2x_32.ron"), axes.join(", "));
    std::fs::write(&sweep, text).expect("write sweep");
    sweep
}

#[cfg(unix)]
#[test]
fn sigterm_and_sighup_leave_no_temporary_file_and_say_the_output_is_incomplete() {
    for signal in ["TERM", "HUP"] {
        let dir = folder(&format!("signal-{signal}"));
        let sweep = long_sweep(&dir);
        let out_csv = dir.join("out.csv");
        let child = rowdyn()
            .args(["sweep", "--threads", "1", "--out"])
            .arg(&out_csv)
            .arg(&sweep)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn");
        // Until the table's temporary file exists: the sweep is writing it.
        let started = std::time::Instant::now();
        while !names(&dir).iter().any(|n| n.starts_with(".out.csv.rowdyn-")) && started.elapsed() < Duration::from_secs(60) {
            std::thread::sleep(Duration::from_millis(20));
        }
        assert!(names(&dir).iter().any(|n| n.starts_with(".out.csv.rowdyn-")), "the sweep never started its table");
        let killed = Command::new("kill").args([&format!("-{signal}"), &child.id().to_string()]).status().expect("kill");
        assert!(killed.success());
        let out = child.wait_with_output().expect("wait");
        fails(&out, 130, &["interrupted", "SIGTERM", "incomplete"]);
        assert!(!out_csv.exists(), "an interrupted table must not look complete");
        assert_eq!(names(&dir), ["big.ron"], "SIG{signal} left a file");
    }
}

#[test]
fn a_dash_is_standard_output_for_every_output_flag() {
    let dir = folder("dash");
    let session = fixtures().join("sessions/lw2x_32/lw2x_32.ron");
    let sweep = fixtures().join("sweeps/lw2x_inboard.ron");
    // sweep --out -: the CSV table on standard output, no file named `-`.
    let mut cmd = rowdyn();
    let table = succeeds(&cmd.current_dir(&dir).args(["sweep", "--out", "-"]).arg(&sweep).output().expect("run"));
    assert!(table.lines().next().is_some_and(|h| h.contains("mean_speed_mps")), "{table}");
    // strokes --csv -: the CSV alone (the text table would corrupt it).
    let mut cmd = rowdyn();
    let csv = succeeds(&cmd.current_dir(&dir).args(["strokes", "--csv", "-"]).arg(&session).output().expect("run"));
    let header = csv.lines().next().unwrap_or_default();
    assert!(header.starts_with("stroke,") && csv.lines().skip(1).all(|l| l.split(',').count() == header.split(',').count()), "{csv}");
    // lineup --save-squad - with the ranking as JSON to a file.
    let mut cmd = rowdyn();
    let ranking = dir.join("ranking.json");
    let squad = succeeds(
        &cmd.current_dir(&dir)
            .args(["lineup", "--class", "1x", "--rate", "32", "--top", "1", "--save-squad", "-", "--json"])
            .arg(&ranking)
            .arg(&session)
            .output()
            .expect("run"),
    );
    assert!(squad.contains("rowers:") && squad.contains("lw2x_32"), "{squad}");
    assert_eq!(names(&dir), ["ranking.json"], "no file named `-`");
    // Two outputs on one standard output, or a folder as `-`: usage errors.
    fails(&run(&["sweep", "--out", "-", "--json", "-"], &[&sweep]), 2, &["standard output"]);
    fails(&run(&["strokes", "--csv", "-", "--json", "-"], &[&session]), 2, &["standard output"]);
    fails(&run(&["lineup", "--class", "1x", "--rate", "32", "--save-squad", "-"], &[&session]), 2, &["--save-squad -", "standard output"]);
    fails(&run(&["report", "--out", "-"], &[&session]), 2, &["standard output", "folder"]);
    fails(&run(&["analyze", "--plots", "-"], &[&session]), 2, &["standard output", "folder"]);
    fails(&run(&["synth", "--out", "-"], &[&fixtures().join("twins/m1x_30.ron")]), 2, &["standard output", "folder"]);
}
