//! Help pages list what their command uses: the work limits (`--max-*`)
//! only on the commands they bound (docs/cli.md, "Work limits").
#![allow(missing_docs)]
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failed unwrap is a failed test

use std::process::Command;

fn rowdyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rowdyn"))
}

fn help(command: &str) -> String {
    let out = rowdyn().args([command, "--help"]).output().unwrap();
    assert!(out.status.success(), "{command} --help: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The `--long` options a help page lists.
fn options(page: &str) -> Vec<String> {
    page.lines()
        .filter_map(|l| l.trim_start().split([' ', ',', '=']).find(|w| w.starts_with("--")).map(str::to_owned))
        .filter(|o| o != "--help" && o != "--version")
        .collect()
}

#[test]
fn every_command_lists_only_the_caps_it_is_bounded_by() {
    let caps = ["--max-resamples", "--max-threads", "--max-samples"];
    let bounded: &[(&str, &[&str])] = &[
        ("analyze", &[]),
        ("init", &[]),
        ("calibrate", &["--max-resamples"]),
        ("fit-params", &[]),
        ("strokes", &[]),
        ("match", &[]),
        ("lineup", &[]),
        ("sweep", &["--max-threads"]),
        ("report", &["--max-resamples"]),
        ("serve", &[]),
        ("synth", &["--max-samples"]),
    ];
    for (command, own) in bounded {
        let listed = options(&help(command));
        for cap in caps {
            assert_eq!(listed.iter().any(|o| o == cap), own.contains(&cap), "`{command} --help` and {cap}: {listed:?}");
        }
    }
    // The top-level page names no cap either: they belong to the commands.
    let top = rowdyn().arg("--help").output().unwrap();
    assert!(!String::from_utf8_lossy(&top.stdout).contains("--max-"));
}

#[test]
fn strokes_help_lists_only_the_options_strokes_reads() {
    let listed = options(&help("strokes"));
    assert_eq!(listed, ["--csv", "--json", "--segments", "--calibrate", "--slip-threshold-n", "--wide"]);
}

/// A cap is read where it always was (before the command's name) and on the
/// command; the command's own wins.
#[test]
fn a_cap_before_the_command_still_bounds_it_and_the_commands_own_wins() {
    let session = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/sessions/lw2x_32/lw2x_32.ron");
    let run = |args: &[&str]| {
        let out = rowdyn().args(args).arg(session).output().unwrap();
        (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
    };
    for args in
        [&["--max-resamples", "50", "calibrate", "--bootstrap", "60"][..], &["calibrate", "--max-resamples", "50", "--bootstrap", "60"]]
    {
        let (code, stderr) = run(args);
        assert_eq!(code, Some(1), "{args:?}: {stderr}");
        assert!(stderr.contains("--bootstrap 60: more than the limit of 50 resamples"), "{args:?}: {stderr}");
    }
    let (code, stderr) = run(&["--max-resamples", "50", "calibrate", "--max-resamples", "70", "--bootstrap", "60", "--json", "/dev/null"]);
    assert_eq!(code, Some(0), "{stderr}");
    // A cap on a command it does not bound is a usage error there.
    let (code, stderr) = run(&["strokes", "--max-resamples", "50"]);
    assert_eq!(code, Some(2), "{stderr}");
}
