#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs)]
//! `rowdyn lineup` (docs/cli.md, "`lineup --json`"): the shipped slip double
//! and a quad synthesised from its twin, recombined into quads.
mod common;

use common::{fixture, rowdyn};

fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON")
}

#[test]
fn lineup_ranks_quads_from_a_double_and_a_quad_and_reads_its_squad_back() {
    let dir = std::env::temp_dir().join(format!("rowdyn-cli-lineup-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let quad = dir.join("w4x_sync_blade");
    let out = rowdyn().arg("synth").arg(fixture("twins/w4x_sync_blade.ron")).arg("--out").arg(&quad).output().expect("run rowdyn");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let double = fixture("sessions/lw2x_32_blade/lw2x_32_blade.ron");
    let squad = dir.join("squad.ron");
    let ranked = json(
        &rowdyn()
            .arg("lineup")
            .arg(&double)
            .arg(quad.join("w4x_sync_blade.ron"))
            .args(["--class", "4x", "--rate", "32", "--top", "3", "--json", "-", "--save-squad"])
            .arg(&squad)
            .output()
            .expect("run rowdyn"),
    );
    // Six scullers: 15 quads, every one solved.
    let names: Vec<&str> = ranked["candidates"].as_array().expect("candidates").iter().filter_map(|c| c["name"].as_str()).collect();
    // Seat labels used in both sessions are qualified by their session.
    assert_eq!(names, ["lw2x_32_blade:bow", "lw2x_32_blade:stroke", "w4x_sync_blade:bow", "two", "three", "w4x_sync_blade:stroke"]);
    assert_eq!(ranked["search"]["possible"].as_u64(), Some(15));
    assert_eq!(ranked["search"]["exhaustive"].as_bool(), Some(true));
    let lineups = ranked["lineups"].as_array().expect("lineups");
    assert_eq!(lineups.len(), 3);
    let speeds: Vec<f64> = lineups.iter().map(|l| l["mean_speed_mps"].as_f64().expect("speed")).collect();
    assert!(speeds.windows(2).all(|w| w[0] >= w[1]) && speeds[0] > 3.5 && speeds[0] < 6.0, "{speeds:?}");
    for l in lineups {
        assert_eq!(l["rowers"].as_array().map(Vec::len), Some(4));
        assert_eq!(l["contribution_mps"].as_array().map(Vec::len), Some(4));
    }
    assert_eq!(ranked["seat_races"].as_array().map(Vec::len), Some(15));
    // The squad file ranks the same.
    let again = json(
        &rowdyn()
            .arg("lineup")
            .arg("--squad")
            .arg(&squad)
            .args(["--class", "4x", "--rate", "32", "--top", "3", "--json", "-"])
            .output()
            .expect("run"),
    );
    assert_eq!(again["lineups"], ranked["lineups"]);
    // The text summary names the line-ups and the seat races.
    let out = rowdyn().arg("lineup").arg("--squad").arg(&squad).args(["--class", "4x", "--rate", "32"]).output().expect("run");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("line-ups (every one of the 15") && text.contains("seat races"), "{text}");
    // Bad input: scullers for a sweep boat; no rate and no stroke seat; a fixed seat of no one.
    for (args, says) in [
        (vec!["--class", "4-", "--rate", "32"], "sculling rower cannot row in a 4-"),
        (vec!["--class", "4x"], "stroke seat"),
        (vec!["--class", "4x", "--fix", "4=nobody"], "no candidate of that name"),
        (vec!["--class", "8x", "--rate", "32"], "8 seats"),
    ] {
        let out = rowdyn().arg("lineup").arg("--squad").arg(&squad).args(&args).output().expect("run");
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
