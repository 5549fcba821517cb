//! A short run of the fuzz harness (`rowdyn-fuzz`'s `examples/fuzz.rs` runs millions): no
//! input of the readers or of `analyze` panics or gives a non-finite number.

use std::path::PathBuf;

use rowdyn_fuzz::{Corpus, Fuzzer, Tally, Target};

#[test]
fn a_short_fuzz_run_finds_no_crash_and_no_non_finite_output() {
    let corpus = Corpus::load(&PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"))).expect("fixtures");
    let fuzzer = Fuzzer::new(&corpus, 12);
    let mut tally = Tally::default();
    for k in 0..1500 {
        let (target, verdict) = fuzzer.run(k);
        tally.add(k, target, verdict);
    }
    let (n, non_finite, crashed) = tally.totals();
    assert_eq!(n, 1500);
    assert_eq!((non_finite, crashed), (0, 0), "{:?}", tally.failures);
    // Every target is exercised, and mutated inputs are both accepted and refused.
    for (target, c) in &tally.by_target {
        assert!(c[0] > 0, "{target:?} never ran");
        if *target != Target::SweepFile {
            assert!(c[1] > 0 && c[2] > 0, "{target:?}: {c:?}");
        }
    }
}

/// The one input of the 10⁷-input run (seed 2024, `--rows 20 --analyze 10`)
/// that the oracle flagged: `analyze` accepted it and the `system` rower
/// motion's return error came out NaN, which only the JSON writer's guard
/// refused. `Analysis::run` now skips a method with a non-finite result,
/// says why and counts it (`non_finite_skipped`): the input is accepted.
#[test]
fn fuzz_regression_analyze_6045304() {
    let dir = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fuzz_regressions"));
    let corpus = Corpus::load(&PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"))).expect("fixtures");
    let bytes = std::fs::read(dir.join("analyze-6045304.bin")).expect("input");
    let manifest = std::fs::read_to_string(dir.join("analyze-6045304.ron")).ok();
    let verdict = Fuzzer::new(&corpus, 2024).judge(Target::Analyze, &bytes, manifest.as_deref());
    assert_eq!(verdict, rowdyn_fuzz::Verdict::Accepted);
    // The CLI on the same files: exit 0, `system` skipped with its reason, counted.
    let work = std::env::temp_dir().join(format!("rowdyn-fuzz-6045304-{}", std::process::id()));
    std::fs::create_dir_all(&work).expect("temp dir");
    std::fs::write(work.join("lw2x_32.csv"), &bytes).expect("write data");
    std::fs::write(work.join("lw2x_32.ron"), manifest.as_deref().expect("manifest")).expect("write manifest");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rowdyn"))
        .args(["analyze", "--json", "-"])
        .arg(work.join("lw2x_32.ron"))
        .output()
        .expect("run rowdyn");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let system = &json["rower_motion"]["system"];
    assert!(system["skipped"].as_str().is_some_and(|s| s.contains("non-finite")), "{system}");
    assert!(system["return_error_m"].is_null());
    assert!(json["non_finite_skipped"].as_u64().is_some_and(|n| n >= 1), "{}", json["non_finite_skipped"]);
    assert!(json["notes"].as_array().is_some_and(|n| n.iter().any(|n| n.as_str().is_some_and(|s| s.contains("rower_motion.system")))));
    let _ = std::fs::remove_dir_all(&work);
}
