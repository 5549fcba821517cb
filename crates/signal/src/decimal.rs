//! Plain decimal numbers straight from a file's buffer, bit-identical to
//! `str::parse::<f64>` (docs/formats.md, "CSV": `.` as the decimal mark).
//!
//! Logger cells are short plain decimals (`-60.106`, `4.100000`), for which
//! Clinger's fast path is exact: with at most 15 significant digits the
//! digits form an integer `m < 2⁵³` and `10^k` (k ≤ 15) is exact too, so the
//! one correctly rounded IEEE division `m / 10^k` *is* the correctly rounded
//! value of the decimal. Everything else (exponents, more digits, `NaN`,
//! `inf`, garbage) goes to `str::parse` (Eisel–Lemire); non-UTF-8 bytes are
//! not a number. Unit tests and property tests check the two agree bit for bit.
//!
//! The digits are read eight bytes at a time where the buffer allows
//! ("SWAR": one 64-bit load finds where the digit run ends, and three
//! multiplications turn up to eight digits into their integer), the way
//! `fast_float` and simdjson read them. Why hand-written rather than a crate
//! such as `lexical-core` or `fast-float2`: their general parsers still
//! cut the cell first and handle exponents, and what makes reading fast here
//! is finding the cell's end *while* reading its digits, on a buffer that
//! holds a whole file; the integer-to-float step is one division either
//! way. Measured on the 40 s quad (70 000 cells, callgrind): the byte loop
//! took ~135 instructions a cell, this ~60.

/// Exact powers of ten in `f64` (10²² is the largest exactly representable).
const POW10: [f64; 23] =
    [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22];

/// Powers of ten as integers, to join an integer and a fraction part.
const POW10_U64: [u64; 9] = [1, 10, 100, 1_000, 10_000, 100_000, 1_000_000, 10_000_000, 100_000_000];

/// Parses a decimal number, bit-identical to `str::parse::<f64>`.
#[inline]
pub(crate) fn parse_f64(cell: &[u8]) -> Option<f64> {
    match plain_decimal_at::<b','>(cell, 0) {
        Some((value, end)) if end == cell.len() => Some(value),
        _ => std::str::from_utf8(cell).ok()?.parse::<f64>().ok(),
    }
}

/// The exact fast path for either separator (`,` for CSV, `,` or tab for
/// PowerLine): a plain decimal (`[+-]digits[.digits]`, 1–15 digits) starting
/// at `start` and ending at `sep`, a line end (`\n` or `\r\n`) or the end of
/// the data; its value and the position of that separator, or `None` (then
/// the cell is cut and parsed in full).
#[inline(always)]
pub(crate) fn plain_decimal_at<const SEP: u8>(data: &[u8], start: usize) -> Option<(f64, usize)> {
    let (negative, j) = match data.get(start) {
        Some(b'-') => (true, start + 1),
        Some(b'+') => (false, start + 1),
        _ => (false, start),
    };
    let (mantissa, n_digits, n_fraction, j) = match digits_by_eight(data, j) {
        Some(found) => found,
        None => digits_by_byte(data, j),
    };
    if !(1..=15).contains(&n_digits) {
        return None;
    }
    let j = match data.get(j) {
        None | Some(b'\n') => j,
        Some(&b) if b == SEP => j,
        Some(b'\r') if matches!(data.get(j + 1), None | Some(b'\n')) => j + 1,
        _ => return None,
    };
    // Exact: mantissa < 10¹⁵ < 2⁵³ and n_fraction ≤ 15. Through `i64`, which
    // x86-64 converts in one instruction (`u64` takes a sequence of four).
    let value = (mantissa as i64) as f64 / POW10[n_fraction];
    Some((if negative { -value } else { value }, j))
}

/// `digits[.digits]` from `j` one byte at a time: the mantissa of all
/// digits (wrapping past 19 digits, which the caller rejects), the number
/// of digits, of fraction digits, and the position after the last digit.
#[inline]
fn digits_by_byte(data: &[u8], j: usize) -> (u64, usize, usize, usize) {
    let (mantissa, n_integer, j) = digits_from(data, j, 0);
    if data.get(j) == Some(&b'.') {
        let (mantissa, n_fraction, j) = digits_from(data, j + 1, mantissa);
        return (mantissa, n_integer + n_fraction, n_fraction, j);
    }
    (mantissa, n_integer, 0, j)
}

/// The digits from `j` appended to `mantissa` (wrapping), their number and
/// the position after the last.
#[inline]
fn digits_from(data: &[u8], mut j: usize, mut mantissa: u64) -> (u64, usize, usize) {
    let start = j;
    while let Some(&b) = data.get(j) {
        let digit = b.wrapping_sub(b'0');
        if digit > 9 {
            break;
        }
        mantissa = mantissa.wrapping_mul(10).wrapping_add(u64::from(digit));
        j += 1;
    }
    (mantissa, j - start, j)
}

/// [`digits_by_byte`] eight bytes at a time, when both digit runs are
/// shorter than eight and the buffer holds eight bytes from each run's
/// start; `None` otherwise (the caller then reads byte by byte).
#[inline(always)]
fn digits_by_eight(data: &[u8], j: usize) -> Option<(u64, usize, usize, usize)> {
    let word = load8(data, j)?;
    let int_len = digit_run(word);
    if int_len == 8 {
        return None;
    }
    let int_part = eight_digits(word, int_len);
    let after = j + int_len;
    if data[after] != b'.' {
        return Some((int_part, int_len, 0, after));
    }
    let word = load8(data, after + 1)?;
    let frac_len = digit_run(word);
    if frac_len == 8 {
        return None;
    }
    let mantissa = int_part * POW10_U64[frac_len] + eight_digits(word, frac_len);
    Some((mantissa, int_len + frac_len, frac_len, after + 1 + frac_len))
}

/// The eight bytes at `at`, little-endian (the first byte lowest), if there are eight.
#[inline(always)]
fn load8(data: &[u8], at: usize) -> Option<u64> {
    let bytes: [u8; 8] = data.get(at..at.checked_add(8)?)?.try_into().ok()?;
    Some(u64::from_le_bytes(bytes))
}

/// How many of the eight bytes of `word`, from the first, are ASCII digits (0–8).
#[inline(always)]
fn digit_run(word: u64) -> usize {
    const HIGH_NIBBLES: u64 = 0xF0F0_F0F0_F0F0_F0F0;
    const LOW_NIBBLES: u64 = 0x0F0F_0F0F_0F0F_0F0F;
    const LOW7: u64 = 0x7F7F_7F7F_7F7F_7F7F;
    const HIGH_BITS: u64 = 0x8080_8080_8080_8080;
    // A byte of `not_digit` is non-zero exactly when that byte is no digit:
    // its high nibble is not 3, or its low nibble is above 9 (adding 6 then
    // carries into the high nibble). No step carries from one byte to the next.
    let not_digit = ((word & HIGH_NIBBLES) ^ 0x3030_3030_3030_3030) | (((word & LOW_NIBBLES) + 0x0606_0606_0606_0606) & HIGH_NIBBLES);
    // The high bit of each non-zero byte.
    let flags = (((not_digit & LOW7) + LOW7) | not_digit) & HIGH_BITS;
    (flags.trailing_zeros() / 8) as usize
}

/// The integer the first `len` (0–7) bytes of `word` spell, all digits.
#[inline(always)]
fn eight_digits(word: u64, len: usize) -> u64 {
    if len == 0 {
        return 0;
    }
    // Digit values in the first `len` bytes, moved to the last `len` bytes of
    // an eight-digit number whose leading digits are 0.
    let values = (word & 0x0F0F_0F0F_0F0F_0F0F) & (u64::MAX >> (64 - 8 * len));
    let v = values << (8 * (8 - len));
    // Pairs, then quadruples, then all eight (fast_float's parse_eight_digits).
    let v = v * 10 + (v >> 8);
    let low = (v & 0x0000_00FF_0000_00FF).wrapping_mul(100 + (1_000_000 << 32));
    let high = ((v >> 16) & 0x0000_00FF_0000_00FF).wrapping_mul(1 + (10_000 << 32));
    u64::from(((low.wrapping_add(high)) >> 32) as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn std_parse(s: &str) -> Option<f64> {
        s.parse::<f64>().ok()
    }

    #[test]
    fn digit_runs_and_their_values() {
        for s in ["", "1", "12", "123", "1234", "12345", "123456", "1234567", "12345678", "909", "0000007"] {
            let mut bytes = s.as_bytes().to_vec();
            bytes.resize(8, b',');
            let word = u64::from_le_bytes(bytes.clone().try_into().unwrap_or([0; 8]));
            let run = digit_run(word);
            assert_eq!(run, s.len(), "`{s}`");
            if run < 8 {
                assert_eq!(eight_digits(word, run), s.parse::<u64>().unwrap_or(0), "`{s}`");
            }
        }
        // Every byte that is no digit ends a run, including those next to '0'..'9'.
        for b in (0u8..=255).filter(|b| !b.is_ascii_digit()) {
            let word = u64::from_le_bytes([b'1', b'2', b, b'3', b'4', b'5', b'6', b'7']);
            assert_eq!(digit_run(word), 2, "byte {b:#x}");
        }
    }

    #[test]
    fn fast_path_agrees_with_std_on_edge_cases() {
        for s in [
            "0",
            "-0",
            "+0",
            "-0.000",
            "5.",
            ".5",
            "-.5",
            ".",
            "-",
            "+",
            "",
            "1e3",
            "1.5E-3",
            "123456789012345",
            "1234567890123456",
            "0.000000000000001",
            "9007199254740993",
            "999999999999999.9",
            "1.2.3",
            "--1",
            "1-",
            "0x10",
            " 1",
            "inf",
            "NaN",
            "00000000000000000001.5",
            "4.100000",
            "-60.106",
            "28100",
            "1234567.1234567",
            "12345678.1234567",
            "1234567.12345678",
            "0.12345678901234",
            "-59.79726,1.5",
        ] {
            let (fast, reference) = (parse_f64(s.as_bytes()), std_parse(s));
            assert_eq!(fast.map(f64::to_bits), reference.map(f64::to_bits), "`{s}`");
        }
    }

    #[test]
    fn eight_byte_reads_agree_with_byte_reads_in_a_long_buffer() {
        // The same cells with and without eight readable bytes after them.
        for cell in ["-59.79726", "4.100000", "7", "12345678.5", "1.12345678", "0.5", "123.", ".25", "-.", "1234567.1234567"] {
            let alone = plain_decimal_at::<b','>(cell.as_bytes(), 0).map(|(v, e)| (v.to_bits(), e));
            let padded = format!("{cell},1.0,2.0,3.0");
            let long = plain_decimal_at::<b','>(padded.as_bytes(), 0).map(|(v, e)| (v.to_bits(), e));
            assert_eq!(alone, long, "`{cell}`");
        }
    }

    #[test]
    fn plain_decimals_end_at_their_separator() {
        let cell = |s: &str, at: usize| plain_decimal_at::<b','>(s.as_bytes(), at).map(|(v, end)| (v.to_bits(), end));
        assert_eq!(cell("1.5,2", 0), Some((1.5f64.to_bits(), 3)));
        assert_eq!(cell("1.5,-2\r\n", 4), Some(((-2.0f64).to_bits(), 7)));
        assert_eq!(cell("7\r", 0), Some((7.0f64.to_bits(), 2)));
        assert_eq!(cell("1.5 ,2", 0), None, "whitespace goes to the full parser");
        assert_eq!(cell("1.5\r,2", 0), None);
        assert_eq!(cell("1e3,", 0), None);
        assert_eq!(cell(",", 0), None);
        assert_eq!(cell("-12.375,4.5,6.25,7.125\n", 0), Some(((-12.375f64).to_bits(), 7)));
        assert_eq!(cell("-12.375\r\n4.5,6.25,7.125\n", 0), Some(((-12.375f64).to_bits(), 8)));
        assert_eq!(cell("-12.375 ,4.5,6.25,7.125\n", 0), None);
    }

    proptest::proptest! {
        #[test]
        fn fast_path_agrees_with_std(v in -1e7f64..1e7, decimals in 0usize..12) {
            let s = format!("{v:.decimals$}");
            proptest::prop_assert_eq!(parse_f64(s.as_bytes()).map(f64::to_bits), std_parse(&s).map(f64::to_bits), "`{}`", s);
        }

        #[test]
        fn fast_path_agrees_with_std_on_digit_strings(s in "[+-]?[0-9]{0,9}(\\.[0-9]{0,9})?") {
            proptest::prop_assert_eq!(parse_f64(s.as_bytes()).map(f64::to_bits), std_parse(&s).map(f64::to_bits), "`{}`", s);
        }

        #[test]
        fn cells_in_a_row_agree_with_std(cells in proptest::collection::vec("[+-]?[0-9]{0,10}(\\.[0-9]{0,10})?", 1..6), end in 0usize..3) {
            // A row of cells read in place, each followed by the rest of the row.
            let ending = ["", "\n", "\r\n"][end];
            let row = format!("{}{ending}", cells.join(","));
            let mut at = 0;
            for (k, cell) in cells.iter().enumerate() {
                let fast = plain_decimal_at::<b','>(row.as_bytes(), at).map(|(v, sep)| (v.to_bits(), sep));
                let digits = cell.bytes().filter(u8::is_ascii_digit).count();
                // The separator's position; a CRLF row end is passed to its LF.
                let sep = at + cell.len() + usize::from(k + 1 == cells.len() && end == 2);
                let expected = (1..=15).contains(&digits).then(|| (std_parse(cell).map_or(0, f64::to_bits), sep));
                proptest::prop_assert_eq!(fast, expected, "`{}` in `{}`", cell, row);
                at += cell.len() + 1;
            }
        }
    }
}
