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
