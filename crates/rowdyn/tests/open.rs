//! `Session::open` applies every option to whatever the file is.

use std::path::PathBuf;

use rowdyn::signal::BadDataPolicy;
use rowdyn::{OpenOptions, Session};

/// The shipped two-piece export with one implausible gate force (seat 1) in
/// the middle of its Periodic data.
fn export_with_a_glitch() -> PathBuf {
    let source = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/sessions/m2-_pieces/m2__pieces_export.csv");
    let text = std::fs::read_to_string(&source).expect("the shipped export");
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let periodic = lines.iter().position(|l| l.starts_with("===== Periodic")).expect("a Periodic section");
    // Header, seat row, then data: the glitch half-way through it.
    let data = periodic + 3;
    let rows = lines[data..].iter().take_while(|l| !l.starts_with("=====")).count();
    let row = &mut lines[data + rows / 2];
    let mut cells: Vec<&str> = row.split(',').collect();
    cells[2] = "3.4e38"; // seat 1's GateForceX
    *row = cells.join(",");
    let dir = std::env::temp_dir().join(format!("rowdyn-open-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch");
    let path = dir.join("glitch_export.csv");
    std::fs::write(&path, lines.join("\n") + "\n").expect("written");
    path
}

#[test]
fn the_bad_data_policy_applies_to_an_export_as_it_is_read() {
    let path = export_with_a_glitch();
    let whole = OpenOptions { whole_recording: true, ..OpenOptions::default() };
    let err = Session::open(&path, &whole).expect_err("the default policy rejects the glitch");
    assert!(err.to_string().contains("glitch_export.csv"), "{err}");
    let dropping = OpenOptions { bad_data: Some(BadDataPolicy::DropStrokes), ..whole };
    let session = Session::open(&path, &dropping).expect("DropStrokes repairs it and counts it");
    assert_eq!(session.loaded().screen.implausible_samples, 1);
    assert!(session.export().is_some());
    let _ = std::fs::remove_file(&path);
}
