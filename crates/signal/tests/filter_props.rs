//! Properties of the Butterworth filter: whatever finite signal and valid
//! design it is given, `filtfilt` returns a vector of the input's length or a
//! typed error — it never panics.

use proptest::prelude::*;
use rowdyn_signal::{Butterworth, FilterKind, SignalError};

fn kind() -> impl Strategy<Value = FilterKind> {
    prop_oneof![Just(FilterKind::LowPass), Just(FilterKind::HighPass)]
}

/// A valid design: order 1..=8, a sample rate, and a cut-off strictly inside
/// (0, Nyquist) given as a fraction of Nyquist.
fn design() -> impl Strategy<Value = (usize, f64, f64, FilterKind)> {
    (1usize..=8, prop_oneof![Just(50.0), Just(100.0), 1.0..5000.0f64], 0.01..0.99f64, kind())
        .prop_map(|(order, fs, frac, kind)| (order, frac * fs / 2.0, fs, kind))
}

/// Any finite f64, from subnormals to ±f64::MAX.
fn any_finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        -1e6..1e6f64,
        any::<f64>().prop_filter("finite", |v| v.is_finite()),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(0.0),
        Just(5e-324),
    ]
}

fn filtered(order: usize, cutoff: f64, fs: f64, kind: FilterKind, x: &[f64]) -> Result<Vec<f64>, SignalError> {
    let f = Butterworth::design(order, cutoff, fs, kind).expect("valid design");
    f.filtfilt(x)
}

proptest! {
    // No regression files: the tests directory has no lib.rs for proptest to put them beside.
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn filter_constant_never_panics((order, cutoff, fs, kind) in design(), c in any_finite(), n in 16usize..600) {
        let x = vec![c; n];
        match filtered(order, cutoff, fs, kind, &x) {
            Ok(y) => {
                prop_assert_eq!(y.len(), n);
                prop_assert!(y.iter().all(|v| v.is_finite()));
            }
            // Shorter than the default pad: scipy raises too.
            Err(SignalError::TooShort { len, needed, .. }) => {
                prop_assert_eq!(len, n);
                prop_assert!(n <= needed);
            }
            // Only a numerically unstable (b, a) form may refuse.
            Err(SignalError::InvalidSetting { name, .. }) => prop_assert_eq!(name, "filter coefficients"),
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }

    #[test]
    fn filter_signal_never_panics(
        (order, cutoff, fs, kind) in design(),
        x in prop::collection::vec(-1e6..1e6f64, 16..2000),
    ) {
        match filtered(order, cutoff, fs, kind, &x) {
            Ok(y) => {
                prop_assert_eq!(y.len(), x.len());
                prop_assert!(y.iter().all(|v| v.is_finite()));
            }
            Err(SignalError::TooShort { len, needed, .. }) => {
                prop_assert_eq!(len, x.len());
                prop_assert!(x.len() <= needed);
            }
            Err(SignalError::InvalidSetting { name, .. }) => prop_assert_eq!(name, "filter coefficients"),
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }

    /// Where the (b, a) form is well-conditioned (the pipeline's range), a
    /// constant comes back unchanged and a low-pass keeps the mean of a
    /// long signal.
    #[test]
    fn filter_constant_is_kept(order in 1usize..=4, cutoff in 2.0..20.0f64, c in -1e6..1e6f64, n in 16usize..600) {
        let f = Butterworth::design(order, cutoff, 50.0, FilterKind::LowPass).expect("valid design");
        let y = f.filtfilt(&vec![c; n]).expect("long enough");
        prop_assert_eq!(y.len(), n);
        for v in &y {
            prop_assert!((v - c).abs() <= 1e-12 * c.abs().max(1.0), "{} vs {}", v, c);
        }
    }

    #[test]
    fn filter_padlen_any_length(
        (order, cutoff, fs, kind) in design(),
        x in prop::collection::vec(-1e6..1e6f64, 1..200),
        padlen in 0usize..250,
    ) {
        let f = Butterworth::design(order, cutoff, fs, kind).expect("valid design");
        match f.filtfilt_with_padlen(&x, padlen) {
            Ok(y) => {
                prop_assert!(x.len() > padlen);
                prop_assert_eq!(y.len(), x.len());
            }
            Err(SignalError::TooShort { .. }) => prop_assert!(x.len() <= padlen),
            Err(SignalError::InvalidSetting { name, .. }) => prop_assert_eq!(name, "filter coefficients"),
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }
}
