//! The precision a sweep table is written at (docs/cli.md `sweep --out`):
//! what the model resolves, not the 17 significant digits of an `f64`.
//!
//! * Mean speeds and speed changes (m/s): 6 decimals, 1 µm/s. The
//!   `Hydrodynamic` engine's fixed steps leave a ripple of a few 1e-5 m/s
//!   between neighbouring configurations (measured by
//!   [`crate::RiggingModel::gain_at_half_step`] and the test
//!   `the_mean_speed_is_smooth_in_the_inboard`); the §7 engines are exact to
//!   rounding but rest on a measured stroke whose mean speed is known to a
//!   few mm/s at best. 1 µm/s is ten times finer than the finest of these.
//! * Works and the energy audit (J): 2 decimals, 0.01 J: a stroke's handle
//!   work is ~10² to 10³ J and the audit's closure tolerance is 1 % of it
//!   ([`crate::CLOSURE_TOLERANCE_SHARE`]), so 0.01 J is 10³ times finer.
//! * The blade-law ratio: 4 decimals (a ratio near 1; its test is ±10 %).
//! * Axis values: as the grid holds them, to 9 decimals with trailing
//!   zeros dropped (1 nm of rigging; a grid built as `from + k·step` would
//!   otherwise print `0.030000000000000002`).
//!
//! [`crate::SweepTable`] keeps every number at full `f64` precision; only
//! the text is rounded.

use std::fmt::Write as _;

/// Decimals of a speed (m/s): 1 µm/s.
pub const SPEED_DECIMALS: u32 = 6;
/// Decimals of a work or an audit term (J): 0.01 J.
pub const WORK_DECIMALS: u32 = 2;
/// Decimals of the blade-law ratio.
pub const RATIO_DECIMALS: u32 = 4;
/// Decimals of an axis value, before trailing zeros are dropped.
pub const AXIS_DECIMALS: u32 = 9;

/// The largest scaled magnitude written through an integer: below 2⁵², so
/// `value·10^decimals + ½` is exact and truncates to the nearest integer.
const EXACT_INTEGER: f64 = 4.0e15;

/// `10^k` for the decimals written through an integer.
const POWERS_OF_TEN: [u64; 13] = [
    1,
    10,
    100,
    1_000,
    10_000,
    100_000,
    1_000_000,
    10_000_000,
    100_000_000,
    1_000_000_000,
    10_000_000_000,
    100_000_000_000,
    1_000_000_000_000,
];

/// Appends `value` with exactly `decimals` digits after the point, rounded
/// to nearest (`-0.0000001` at 6 decimals is `0.000000`, with no sign).
///
/// Why by hand: the standard library's `{:.6}` formats exactly (Grisu with a
/// Dragon fallback) and `ryu` only writes the shortest round-trip form;
/// neither writes a fixed number of decimals at the cost of one integer's
/// digits, which is what a table of millions of rows needs. A value
/// beyond 4·10¹⁵ at that scale (never a speed or a work), or more than 12
/// decimals, falls back to `{:.N}`.
pub fn push_fixed(out: &mut String, value: f64, decimals: u32) {
    let Some(&unit) = POWERS_OF_TEN.get(decimals as usize) else {
        let _ = write!(out, "{value:.prec$}", prec = decimals as usize);
        return;
    };
    let scaled = value * unit as f64;
    if !scaled.is_finite() || scaled.abs() >= EXACT_INTEGER {
        let _ = write!(out, "{value:.prec$}", prec = decimals as usize);
        return;
    }
    // Half away from zero, as `f64::round`, by the truncating cast (no libm
    // call): exact below 2⁵² where adding ½ is exact.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let magnitude = (scaled.abs() + 0.5) as u64;
    // The digits from the last into one buffer, appended at once: the
    // `decimals` of the fraction (zeros included), the point, the integer
    // part (at least `0`), the sign. At most 16 digits (below 4·10¹⁵), a
    // point and a sign.
    let mut digits = [0u8; 24];
    let mut at = digits.len();
    let mut rest = magnitude;
    let mut push = |byte: u8| {
        at -= 1;
        digits[at] = byte;
    };
    for _ in 0..decimals {
        push(b'0' + (rest % 10) as u8);
        rest /= 10;
    }
    if decimals > 0 {
        push(b'.');
    }
    loop {
        push(b'0' + (rest % 10) as u8);
        rest /= 10;
        if rest == 0 {
            break;
        }
    }
    if scaled < 0.0 && magnitude > 0 {
        push(b'-');
    }
    // ASCII by construction: byte by byte, no UTF-8 check or copy call.
    out.extend(digits[at..].iter().map(|&b| char::from(b)));
}

/// Appends `value` as [`push_fixed`] at `decimals`, then drops trailing zeros
/// (and a trailing point): `0.01` for `0.010000000`, `-0.04` for `-0.04`, `0`
/// for `0` and for anything that rounds to it.
pub fn push_trimmed(out: &mut String, value: f64, decimals: u32) {
    let start = out.len();
    push_fixed(out, value, decimals);
    if out[start..].contains('.') {
        let kept = out.trim_end_matches('0').trim_end_matches('.').len();
        out.truncate(kept);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fixed(value: f64, decimals: u32) -> String {
        let mut s = String::new();
        push_fixed(&mut s, value, decimals);
        s
    }

    fn trimmed(value: f64, decimals: u32) -> String {
        let mut s = String::new();
        push_trimmed(&mut s, value, decimals);
        s
    }

    #[test]
    fn fixed_decimals_round_to_nearest() {
        assert_eq!(fixed(4.410095614457064, 6), "4.410096");
        assert_eq!(fixed(624.4057703169146, 2), "624.41");
        assert_eq!(fixed(-80.85325869196845, 2), "-80.85");
        assert_eq!(fixed(-0.0000001, 6), "0.000000");
        assert_eq!(fixed(0.000123, 6), "0.000123");
        assert_eq!(fixed(-0.000123, 6), "-0.000123");
        assert_eq!(fixed(1.9873271791004141, 4), "1.9873");
        assert_eq!(fixed(12.0, 0), "12");
        assert_eq!(fixed(0.0, 2), "0.00");
    }

    #[test]
    fn fixed_agrees_with_the_standard_library_away_from_ties() {
        // Pseudo-random values over the magnitudes a table holds; a tie at
        // the last decimal is where the two may differ by one unit.
        let mut x = 0.123_456_789_f64;
        for k in 0..20_000 {
            x = (x * 9301.0 + 49297.0) % 233_280.0;
            let value = (x / 233_280.0 - 0.5) * 10f64.powi(k % 7 - 2);
            for decimals in [2, 4, 6] {
                let ours = fixed(value, decimals);
                let std = format!("{value:.prec$}", prec = decimals as usize);
                let (a, b): (f64, f64) = (ours.parse().unwrap_or(f64::NAN), std.parse().unwrap_or(f64::NAN));
                let unit = 10f64.powi(-(decimals as i32));
                assert!((a - b).abs() <= unit * 1.000_001, "{value} at {decimals}: {ours} vs {std}");
                assert!((a - value).abs() <= 0.5 * unit * (1.0 + 1e-9) + value.abs() * 1e-15, "{value}: {ours}");
            }
        }
    }

    #[test]
    fn huge_values_fall_back_to_the_standard_format() {
        assert_eq!(fixed(1e300, 2), format!("{:.2}", 1e300));
        assert_eq!(fixed(-2e16, 2), format!("{:.2}", -2e16));
        assert_eq!(fixed(0.1, 15), format!("{:.15}", 0.1));
    }

    #[test]
    fn trimmed_drops_trailing_zeros_and_the_sign_of_zero() {
        assert_eq!(trimmed(0.030000000000000002, 9), "0.03");
        assert_eq!(trimmed(-0.04, 9), "-0.04");
        assert_eq!(trimmed(0.0, 9), "0");
        assert_eq!(trimmed(-1e-12, 9), "0");
        assert_eq!(trimmed(10.0, 9), "10");
        assert_eq!(trimmed(0.0125, 9), "0.0125");
        assert_eq!(trimmed(-25.5, 9), "-25.5");
    }
}
