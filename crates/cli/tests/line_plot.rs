//! A one-axis sweep draws a line plot (`sweep --plots`, the report): the
//! mean-speed change against the axis' value, one line per mode asked for,
//! the band of the session's mean speed shaded where there is one.
#![allow(missing_docs)]
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failed unwrap is a failed test

use std::path::{Path, PathBuf};
use std::process::Command;

fn fixtures() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures")).canonicalize().unwrap()
}

/// Every element closed in order, one root (`<svg>`): well-formed enough
/// for a browser's XML parser, which refuses anything less.
pub fn assert_well_formed(svg: &str) {
    let mut open: Vec<String> = Vec::new();
    let mut rest = svg.trim();
    assert!(rest.starts_with("<svg"), "{}", &rest[..rest.len().min(80)]);
    let mut roots = 0;
    while let Some(at) = rest.find('<') {
        let end = rest[at..].find('>').map(|e| at + e).expect("an unclosed tag");
        let tag = &rest[at + 1..end];
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(open.pop().as_deref(), Some(name.trim()), "closing </{name}>");
        } else if !tag.ends_with('/') {
            if open.is_empty() {
                roots += 1;
            }
            open.push(tag.split_whitespace().next().unwrap().to_owned());
        }
        assert!(!tag.contains('<'), "a `<` inside a tag: {tag}");
        rest = &rest[end + 1..];
    }
    assert!(open.is_empty() && roots == 1, "left open: {open:?}");
}

fn sweep_file(dir: &Path, session: &str, grid: &str) -> PathBuf {
    let file = dir.join("line.ron");
    let session = fixtures().join("sessions").join(session);
    std::fs::write(&file, format!("Sweep(session: {:?}, calibrate: false, grid: [{grid}])\n", session.display().to_string())).unwrap();
    file
}

#[test]
fn a_one_axis_sweep_with_plots_writes_a_line_per_mode_with_its_band() {
    let dir = std::env::temp_dir().join(format!("rowdyn-line-{}", std::process::id()));
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots).unwrap();
    // A quad whose mean speed is estimated from the momentum balance: it has a band.
    let file =
        sweep_file(&dir, "w4x_28_real/w4x_28_real_powerline.ron", "Axis(rower: All, param: Inboard, from: -0.02, to: 0.02, steps: 5)");
    let out = Command::new(env!("CARGO_BIN_EXE_rowdyn"))
        .arg("sweep")
        .arg(&file)
        .args(["--out", dir.join("line.csv").to_str().unwrap(), "--plots", plots.to_str().unwrap()])
        .args(["--modes", "Hydrodynamic,ForceConstrained", "--json", "-"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let svg = std::fs::read_to_string(plots.join("sweep-line.svg")).expect("sweep-line.svg");
    assert_well_formed(&svg);
    for mode in ["Hydrodynamic", "ForceConstrained"] {
        let id = format!("id=\"sweep-line-{mode}\"");
        let at = svg.find(&id).unwrap_or_else(|| panic!("no line of {mode}"));
        let d = &svg[at..][svg[at..].find(" d=\"").unwrap() + 4..];
        let points = d[..d.find('"').unwrap()].matches(['M', 'L']).count();
        assert_eq!(points, 5, "{mode}: one point per axis value");
    }
    // The band is shaded where the session's mean speed has one.
    let band = &report["speed_band"];
    assert!(band["low_mps"].is_number() && band["skipped"].is_null(), "{band}");
    assert!(svg.contains("id=\"sweep-line-Hydrodynamic-band\""), "no band");
    assert!(svg.contains("all_inboard change (cm)"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn modes_need_a_one_axis_sweep_with_plots() {
    let dir = std::env::temp_dir().join(format!("rowdyn-line-usage-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let two = sweep_file(
        &dir,
        "lw2x_32_blade/lw2x_32_blade.ron",
        "Axis(rower: 1, param: Inboard, values: [0.0]), Axis(rower: 2, param: Inboard, values: [0.0])",
    );
    let run = |args: &[&str]| Command::new(env!("CARGO_BIN_EXE_rowdyn")).arg("sweep").arg(&two).args(args).output().unwrap();
    let plots = dir.join("p");
    std::fs::create_dir_all(&plots).unwrap();
    for args in [&["--modes", "Hydrodynamic"][..], &["--plots", plots.to_str().unwrap(), "--modes", "Hydrodynamic"], &["--modes", "Fast"]] {
        let out = run(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    }
    let _ = std::fs::remove_dir_all(&dir);
}
