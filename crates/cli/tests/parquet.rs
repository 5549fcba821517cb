//! docs/cli.md `sweep --out FILE.parquet` / `--format parquet`: the format
//! chosen by flag or extension, written atomically to a file or streamed to
//! a pipe (Parquet needs no seek), with the sweep's metadata in its footer.
//! What is in the file is read back by the rigging crate's tests and by
//! pandas and polars (crates/python/tests/test_sweep_files.py).
#![cfg(feature = "parquet")]
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failed unwrap is a failed test

use std::path::PathBuf;
use std::process::{Command, Output};

fn sweep(args: &[&str]) -> Output {
    let file = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/sweeps/lw2x_inboard.ron"));
    Command::new(env!("CARGO_BIN_EXE_rowdyn")).arg("sweep").arg(file).args(args).output().expect("run rowdyn")
}

fn is_parquet(bytes: &[u8]) -> bool {
    bytes.len() > 8 && bytes.starts_with(b"PAR1") && bytes.ends_with(b"PAR1")
}

/// Bytes `needle` occur in `bytes` (the footer's metadata keys are plain text).
fn holds(bytes: &[u8], needle: &str) -> bool {
    bytes.windows(needle.len()).any(|w| w == needle.as_bytes())
}

#[test]
fn the_format_follows_the_flag_or_the_extension() {
    let dir = std::env::temp_dir().join(format!("rowdyn-parquet-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let by_name = dir.join("sweep.PARQUET");
    let out = sweep(&["--out", by_name.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let bytes = std::fs::read(&by_name).expect("written");
    assert!(is_parquet(&bytes), "by the extension, in any case");
    for key in ["rowdyn.version", "rowdyn.mode", "rowdyn.summary", "rowdyn.assumed", "rowdyn.rower_motion", "mean_speed_mps"] {
        assert!(holds(&bytes, key), "{key} in the footer");
    }
    let by_flag = dir.join("sweep.table");
    let out = sweep(&["--format", "parquet", "--out", by_flag.to_str().unwrap(), "--columns", "axes,mean_speed_mps"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let bytes = std::fs::read(&by_flag).expect("written");
    assert!(is_parquet(&bytes) && !holds(&bytes, "work_r1_j"), "--columns applies");
    let csv = dir.join("sweep.parquet");
    let out = sweep(&["--format", "csv", "--out", csv.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(std::fs::read_to_string(&csv).expect("text").starts_with("r1_inboard,r2_inboard,feasible,"), "the flag wins");
    let names: Vec<String> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(names.len(), 3, "no temporary file left: {names:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn parquet_streams_to_a_pipe() {
    let out = sweep(&["--format", "parquet"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(is_parquet(&out.stdout), "standard output, a pipe here, holds the whole file");
    assert!(String::from_utf8_lossy(&out.stderr).contains("configurations"), "the summary on standard error");
    let out = sweep(&["--format", "parquet", "--out", "-", "--json", "-"]);
    assert_eq!(out.status.code(), Some(2), "one stream per standard output");
}

#[test]
fn a_bad_format_is_refused_by_name() {
    let out = sweep(&["--format", "xlsx"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("csv") && stderr.contains("parquet"), "{stderr}");
}
