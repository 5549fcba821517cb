//! A whole-crew or per-side axis (`Axis(rower: All, …)`, `Port`,
//! `Starboard`; docs/formats.md "Sweep files") is the crew's explicit axes
//! moved together: the same rows, to the last digit.
#![allow(missing_docs)]
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failed unwrap is a failed test

use std::path::{Path, PathBuf};
use std::process::Command;

fn fixtures() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures")).canonicalize().unwrap()
}

fn dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rowdyn-group-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The CSV rows (header first) of a sweep of `session` over `grid` in `mode`.
fn sweep(dir: &Path, name: &str, session: &str, mode: &str, grid: &str) -> Vec<Vec<String>> {
    let file = dir.join(format!("{name}.ron"));
    let session = fixtures().join("sessions").join(session);
    std::fs::write(&file, format!("Sweep(session: {:?}, calibrate: false, mode: {mode}, grid: [{grid}])\n", session.display().to_string()))
        .unwrap();
    let table = dir.join(format!("{name}.csv"));
    let out = Command::new(env!("CARGO_BIN_EXE_rowdyn")).arg("sweep").arg(&file).arg("--out").arg(&table).output().unwrap();
    assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
    std::fs::read_to_string(&table).unwrap().lines().map(|l| l.split(',').map(str::to_owned).collect()).collect()
}

const EIGHT: &str = "m8+_20_gates/m8__20_gates_powerline.ron";
const VALUES: &str = "values: [-0.01, 0.0, 0.01]";

fn seat_axes(seats: impl Iterator<Item = usize>) -> String {
    seats.map(|s| format!("Axis(rower: {s}, param: Inboard, {VALUES}),")).collect()
}

#[test]
fn all_inboard_is_the_eight_explicit_axes_moved_together() {
    let dir = dir("all");
    let all = sweep(&dir, "all", EIGHT, "ForceConstrained", &format!("Axis(rower: All, param: Inboard, {VALUES})"));
    let eight = sweep(&dir, "eight", EIGHT, "ForceConstrained", &seat_axes(1..=8));
    assert_eq!(all[0][0], "all_inboard", "{:?}", all[0]);
    assert_eq!(all.len(), 4, "three values and the header");
    // Everything after the axis columns is the same, header included.
    assert_eq!(all[0][1..], eight[0][8..]);
    for (k, row) in all[1..].iter().enumerate() {
        // The configuration with every seat on value k: digits all k, base 3.
        let diagonal = &eight[1 + k * (1 + 3 + 9 + 27 + 81 + 243 + 729 + 2187)];
        assert!(diagonal[..8].iter().all(|v| v == &row[0]), "{diagonal:?} against {row:?}");
        assert_eq!(row[1..], diagonal[8..], "all_inboard {}", row[0]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn port_and_starboard_are_the_sides_explicit_axes_moved_together() {
    let dir = dir("sides");
    let sides = sweep(
        &dir,
        "sides",
        EIGHT,
        "ForceConstrained",
        &format!("Axis(rower: Port, param: Inboard, {VALUES}), Axis(rower: Starboard, param: Inboard, {VALUES})"),
    );
    let eight = sweep(&dir, "eight", EIGHT, "ForceConstrained", &seat_axes(1..=8));
    assert_eq!(sides[0][..2], ["port_inboard", "starboard_inboard"]);
    assert_eq!(sides.len(), 10);
    // The manifest's sides: bow seat starboard, then alternating.
    for row in &sides[1..] {
        let (port, stbd) = (&row[0], &row[1]);
        let same = eight[1..].iter().find(|r| (0..8).all(|i| &r[i] == if i % 2 == 1 { port } else { stbd })).unwrap();
        assert_eq!(row[2..], same[8..], "port {port}, starboard {stbd}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// In the default mode (every configuration simulated forward) too.
#[test]
fn all_inboard_of_a_double_in_the_default_mode_is_its_diagonal() {
    let dir = dir("hydro");
    let double = "lw2x_32_blade/lw2x_32_blade.ron";
    let all = sweep(&dir, "all", double, "Hydrodynamic", &format!("Axis(rower: All, param: Inboard, {VALUES})"));
    let two = sweep(&dir, "two", double, "Hydrodynamic", &seat_axes(1..=2));
    let speed = all[0].iter().position(|c| c == "mean_speed_mps").unwrap();
    for (k, row) in all[1..].iter().enumerate() {
        let diagonal = &two[1 + 4 * k];
        let (a, b): (f64, f64) = (row[speed].parse().unwrap(), diagonal[speed + 1].parse().unwrap());
        assert!((a - b).abs() < 1e-6, "all_inboard {}: {a} against {b}", row[0]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_side_of_a_sculling_crew_or_a_seat_on_two_axes_is_refused_naming_the_axis() {
    let dir = dir("refused");
    let file = dir.join("bad.ron");
    let session = fixtures().join("sessions/lw2x_32_blade/lw2x_32_blade.ron");
    for (grid, words) in [
        (format!("Axis(rower: Port, param: Inboard, {VALUES})"), &["port_inboard", "sculling crew has no sides"][..]),
        (format!("Axis(rower: All, param: Inboard, {VALUES}), Axis(rower: 2, param: Inboard, {VALUES})"), &["r2_inboard", "twice"]),
        (format!("Axis(rower: Everyone, param: Inboard, {VALUES})"), &["Everyone"]),
    ] {
        std::fs::write(&file, format!("Sweep(session: {:?}, calibrate: false, grid: [{grid}])\n", session.display().to_string())).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_rowdyn")).arg("sweep").arg(&file).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{grid}: {stderr}");
        for word in words {
            assert!(stderr.contains(word), "{grid}: {stderr}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
