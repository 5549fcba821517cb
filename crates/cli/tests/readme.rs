//! The README's first run: its main command, on a fresh checkout, exits 0
//! on a physically consistent crew and prints no warning.
#![allow(missing_docs)]
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failed unwrap is a failed test

use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// The arguments of the README's main command: the `cargo run … --` line of
/// its "The two commands" section.
fn main_command() -> Vec<String> {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let section = &readme[readme.find("## The two commands").expect("a section \"The two commands\"")..];
    let line = section.lines().find(|l| l.starts_with("cargo run ") && l.contains(" -- ")).expect("a `cargo run … --` line");
    let (_, args) = line.split_once(" -- ").unwrap();
    args.split_whitespace().map(str::to_owned).collect()
}

#[test]
fn the_readme_main_command_runs_without_a_warning() {
    let args = main_command();
    assert_eq!(args.first().map(String::as_str), Some("analyze"), "{args:?}");
    let out = Command::new(env!("CARGO_BIN_EXE_rowdyn")).args(&args).current_dir(root()).output().unwrap();
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{args:?}: {stderr}");
    assert!(stdout.contains("strokes:") && stdout.contains("energy per stroke"), "{stdout}");
    for line in stdout.lines().chain(stderr.lines()) {
        assert!(!line.to_lowercase().contains("warning"), "the README's first run warns: {line}");
    }
    // Its energy balance closes (docs/model.md §8): the closure printed in
    // the blade section is within 2 % of the handle work.
    let closure = stdout.lines().skip_while(|l| !l.contains("energy per stroke")).find(|l| l.contains("closure")).unwrap();
    let share: f64 = closure.rsplit('(').next().unwrap().trim_end_matches([')', '%', ' ']).trim().parse().unwrap();
    assert!(share.abs() <= 2.0, "{closure}");
}

/// The thesis' twin stays the example of what the checks catch.
#[test]
fn the_thesis_twin_still_warns() {
    let out = Command::new(env!("CARGO_BIN_EXE_rowdyn"))
        .args(["analyze", "fixtures/sessions/lw2x_32/lw2x_32.ron"])
        .current_dir(root())
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).to_lowercase() + &String::from_utf8_lossy(&out.stderr).to_lowercase();
    assert!(out.status.success() && text.contains("warning"), "{text}");
}
