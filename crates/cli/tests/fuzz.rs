//! A short run of the fuzz harness (`examples/fuzz.rs` runs millions): no
//! input of the readers or of `analyze` panics or gives a non-finite number.

use std::path::PathBuf;

use rowdyn_cli::fuzz::{Corpus, Fuzzer, Tally, Target};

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
/// motion's return error came out NaN. The JSON writer's guard refuses it
/// (exit 1, naming the key), but the analysis should have skipped the method
/// with a reason. Open: kept as a regression input until it is fixed.
#[test]
#[ignore = "open finding of the fuzz run: system rower motion gives NaN on this input (the output guard refuses it)"]
fn fuzz_regression_analyze_6045304() {
    let dir = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fuzz_regressions"));
    let corpus = Corpus::load(&PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"))).expect("fixtures");
    let bytes = std::fs::read(dir.join("analyze-6045304.bin")).expect("input");
    let manifest = std::fs::read_to_string(dir.join("analyze-6045304.ron")).ok();
    let verdict = Fuzzer::new(&corpus, 2024).judge(Target::Analyze, &bytes, manifest.as_deref());
    assert!(matches!(verdict, rowdyn_cli::fuzz::Verdict::Accepted | rowdyn_cli::fuzz::Verdict::Refused), "{verdict:?}");
}
