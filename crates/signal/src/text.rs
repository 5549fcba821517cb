//! Text encodings of the files rowdyn reads: one place that turns whatever a
//! logger, a spreadsheet or a Windows editor saved into UTF-8 with `\n` line
//! ends, and one place that makes text safe to show in a message.
//!
//! Every reader (canonical CSV, PowerLine export, RON manifests, sweep files,
//! twin specs) calls [`decode_text`] first. What it accepts:
//!
//! * UTF-8, with or without a byte-order mark (`EF BB BF`, stripped);
//! * UTF-16 little- or big-endian, with a byte-order mark (`FF FE` / `FE FF`)
//!   or without one — recognised by its zero bytes: text that holds ASCII
//!   characters has a zero in every other byte, which no UTF-8 text has;
//! * Windows-1252 (the "ANSI" code page of Western Windows), the fallback for
//!   bytes that are not valid UTF-8 (e.g. a `°` saved as the single byte `B0`);
//! * line ends `\n`, `\r\n` and a lone `\r` (classic Mac, some exports), all
//!   turned into `\n`.
//!
//! Plain UTF-8 with `\n` line ends — what every shipped file and every file
//! rowdyn writes is — comes back borrowed, without a copy: the check is one
//! pass for a `\r` and one UTF-8 validation, both vectorised by the standard
//! library, so the fast CSV path stays fast.
//!
//! ```
//! use rowdyn_signal::decode_text;
//!
//! // UTF-16 LE with a BOM and CRLF line ends, as Windows' clipboard export is often saved.
//! let utf16: Vec<u8> = "\u{feff}Time\tAccel\r\n0\t1\r\n"
//!     .encode_utf16()
//!     .flat_map(u16::to_le_bytes)
//!     .collect();
//! assert_eq!(&*decode_text(&utf16)?, b"Time\tAccel\n0\t1\n");
//! // Plain UTF-8 is not copied.
//! assert!(matches!(decode_text(b"a,b\n1,2\n")?, std::borrow::Cow::Borrowed(_)));
//! # Ok::<(), rowdyn_signal::TextError>(())
//! ```

use std::borrow::Cow;

/// Why bytes could not be decoded as text.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum TextError {
    /// UTF-16 text (by its byte-order mark or its zero bytes) with an odd number of bytes.
    #[error("the file looks like UTF-16 ({endian}) but has an odd number of bytes ({len}): it is cut off")]
    OddUtf16Length {
        /// `little-endian` or `big-endian`.
        endian: &'static str,
        /// The number of bytes.
        len: usize,
    },
    /// UTF-16 text with a lone surrogate.
    #[error("the file looks like UTF-16 ({endian}) but byte {offset} starts an unpaired surrogate: it is not valid UTF-16")]
    BadUtf16 {
        /// `little-endian` or `big-endian`.
        endian: &'static str,
        /// Byte offset of the bad code unit.
        offset: usize,
    },
}

/// The text encodings [`decode_text`] recognises.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    /// UTF-8 (with or without a byte-order mark).
    Utf8,
    /// UTF-16, little-endian.
    Utf16Le,
    /// UTF-16, big-endian.
    Utf16Be,
    /// Windows-1252 (bytes that are not valid UTF-8).
    Windows1252,
}

/// The encoding of `bytes` as [`decode_text`] sees it.
pub fn detect_encoding(bytes: &[u8]) -> Encoding {
    if bytes.starts_with(b"\xEF\xBB\xBF") {
        return Encoding::Utf8;
    }
    if bytes.starts_with(b"\xFF\xFE") {
        return Encoding::Utf16Le;
    }
    if bytes.starts_with(b"\xFE\xFF") {
        return Encoding::Utf16Be;
    }
    // Without a mark: count the zero bytes at even and odd offsets of the
    // first few kilobytes. ASCII in UTF-16 LE is `x 00 x 00 …`.
    let head = &bytes[..bytes.len().min(4096)];
    if head.contains(&0) {
        let (mut even, mut odd) = (0usize, 0usize);
        for (k, &b) in head.iter().enumerate() {
            if b == 0 {
                if k % 2 == 0 {
                    even += 1;
                } else {
                    odd += 1;
                }
            }
        }
        let pairs = head.len() / 2;
        // Most characters of a data file are ASCII: far more than a third
        // of the code units carry a zero high byte.
        if pairs > 0 && odd * 3 > pairs && even * 10 < odd {
            return Encoding::Utf16Le;
        }
        if pairs > 0 && even * 3 > pairs && odd * 10 < even {
            return Encoding::Utf16Be;
        }
    }
    if std::str::from_utf8(bytes).is_ok() {
        Encoding::Utf8
    } else {
        Encoding::Windows1252
    }
}

/// Decodes the bytes of a text file into UTF-8 with `\n` line ends.
///
/// See the module documentation for what is recognised. The result is
/// borrowed (no copy) when `bytes` are UTF-8 without a byte-order mark and
/// without a `\r`; a UTF-8 byte-order mark alone is stripped without a copy.
///
/// # Errors
///
/// [`TextError`] when the bytes are UTF-16 (by their mark or zero bytes) but
/// cut off (an odd length) or hold an unpaired surrogate. Anything else
/// decodes: bytes that are neither UTF-16 nor UTF-8 are read as Windows-1252.
pub fn decode_text(bytes: &[u8]) -> Result<Cow<'_, [u8]>, TextError> {
    match detect_encoding(bytes) {
        Encoding::Utf8 => {
            let body = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
            if body.contains(&b'\r') {
                Ok(Cow::Owned(normalise_line_ends(body)))
            } else {
                Ok(Cow::Borrowed(body))
            }
        }
        Encoding::Utf16Le => {
            decode_utf16(bytes.strip_prefix(b"\xFF\xFE").unwrap_or(bytes), "little-endian", u16::from_le_bytes, bytes.len())
        }
        Encoding::Utf16Be => decode_utf16(bytes.strip_prefix(b"\xFE\xFF").unwrap_or(bytes), "big-endian", u16::from_be_bytes, bytes.len()),
        Encoding::Windows1252 => {
            let mut text = String::with_capacity(bytes.len() + bytes.len() / 8);
            for &b in bytes {
                text.push(windows_1252(b));
            }
            Ok(Cow::Owned(normalise_line_ends(text.as_bytes())))
        }
    }
}

/// [`decode_text`] into a `String`, for RON files (manifests, sweep files,
/// twin specs). A file that decodes to invalid UTF-8 cannot happen (every
/// branch of [`decode_text`] yields UTF-8), but is reported rather than assumed.
///
/// # Errors
///
/// As [`decode_text`].
pub fn decode_to_string(bytes: &[u8]) -> Result<String, TextError> {
    let decoded = decode_text(bytes)?;
    Ok(String::from_utf8_lossy(&decoded).into_owned())
}

fn decode_utf16(body: &[u8], endian: &'static str, unit: fn([u8; 2]) -> u16, total: usize) -> Result<Cow<'static, [u8]>, TextError> {
    if !body.len().is_multiple_of(2) {
        return Err(TextError::OddUtf16Length { endian, len: total });
    }
    let skipped = total - body.len();
    let units = body.chunks_exact(2).map(|c| unit([c[0], c[1]]));
    let mut text = String::with_capacity(body.len() / 2 + 16);
    for (k, c) in char::decode_utf16(units).enumerate() {
        match c {
            Ok('\u{feff}') if k == 0 => {}
            Ok(c) => text.push(c),
            Err(_) => return Err(TextError::BadUtf16 { endian, offset: skipped + 2 * k }),
        }
    }
    Ok(Cow::Owned(normalise_line_ends(text.as_bytes())))
}

/// `\r\n` and a lone `\r` → `\n`.
fn normalise_line_ends(bytes: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(bytes.len());
    let mut k = 0;
    while k < bytes.len() {
        let b = bytes[k];
        if b == b'\r' {
            out.push(b'\n');
            if bytes.get(k + 1) == Some(&b'\n') {
                k += 1;
            }
        } else {
            out.push(b);
        }
        k += 1;
    }
    out
}

/// One byte of Windows-1252.
fn windows_1252(b: u8) -> char {
    const HIGH: [char; 32] = [
        '€', '\u{81}', '‚', 'ƒ', '„', '…', '†', '‡', 'ˆ', '‰', 'Š', '‹', 'Œ', '\u{8d}', 'Ž', '\u{8f}', '\u{90}', '‘', '’', '“', '”', '•',
        '–', '—', '˜', '™', 'š', '›', 'œ', '\u{9d}', 'ž', 'Ÿ',
    ];
    match b {
        0x80..=0x9F => HIGH[usize::from(b - 0x80)],
        _ => char::from(b),
    }
}

/// `text` made safe for a one-line message: every control character (NUL,
/// tab, line ends, escape, …) is written as an escape (`\0`, `\t`, `\n`,
/// `\u{1b}`), so that a message can neither break the terminal nor hide
/// what was in the file.
pub fn escape_controls(text: &str) -> Cow<'_, str> {
    if !text.chars().any(char::is_control) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        match c {
            '\0' => out.push_str("\\0"),
            c if c.is_control() => out.extend(c.escape_default()),
            c => out.push(c),
        }
    }
    Cow::Owned(out)
}

/// Bytes of a cell or header as text for a message: lossy UTF-8, control
/// characters escaped, at most `max_chars` characters (then `…`).
pub fn shown(bytes: &[u8], max_chars: usize) -> String {
    let text = String::from_utf8_lossy(bytes);
    let escaped = escape_controls(&text);
    if escaped.chars().count() <= max_chars {
        escaped.into_owned()
    } else {
        format!("{}…", escaped.chars().take(max_chars).collect::<String>())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn utf16(text: &str, le: bool, bom: bool) -> Vec<u8> {
        let mut out = Vec::new();
        if bom {
            out.extend(if le { [0xFF, 0xFE] } else { [0xFE, 0xFF] });
        }
        for u in text.encode_utf16() {
            out.extend(if le { u.to_le_bytes() } else { u.to_be_bytes() });
        }
        out
    }

    #[test]
    fn plain_utf8_is_borrowed() {
        let text = b"time,boat_accel\n0,1\n";
        assert!(matches!(decode_text(text), Ok(Cow::Borrowed(t)) if t == text));
        assert!(matches!(decode_text(b"\xEF\xBB\xBFa\n"), Ok(Cow::Borrowed(b"a\n"))));
        assert!(matches!(decode_text(b""), Ok(Cow::Borrowed(b""))));
    }

    #[test]
    fn line_ends_become_newlines() {
        assert_eq!(&*decode_text(b"a\r\nb\rc\n\r").unwrap_or_default(), b"a\nb\nc\n\n");
    }

    #[test]
    fn utf16_with_and_without_a_mark_in_both_byte_orders() {
        let text = "Time\tGateAngle °\r\n28100\t-55.0\r\n";
        for le in [true, false] {
            for bom in [true, false] {
                let bytes = utf16(text, le, bom);
                let decoded = decode_text(&bytes).expect("decodes");
                assert_eq!(std::str::from_utf8(&decoded), Ok("Time\tGateAngle °\n28100\t-55.0\n"), "le {le} bom {bom}");
            }
        }
    }

    #[test]
    fn cut_off_or_broken_utf16_is_an_error() {
        let mut bytes = utf16("Time\n1\n", true, true);
        bytes.push(b'x');
        assert!(matches!(decode_text(&bytes), Err(TextError::OddUtf16Length { .. })));
        let mut bytes = utf16("Time", true, true);
        bytes.extend([0x00, 0xD8, b'a', 0]);
        assert!(matches!(decode_text(&bytes), Err(TextError::BadUtf16 { offset: 10, .. })));
    }

    #[test]
    fn windows_1252_is_the_fallback() {
        let decoded = decode_text(b"Angle (\xB0)\x80\r\n").expect("decodes");
        assert_eq!(std::str::from_utf8(&decoded), Ok("Angle (°)€\n"));
    }

    #[test]
    fn a_few_nul_bytes_are_not_utf16() {
        assert_eq!(detect_encoding(b"time,a\n0,\x001\n0.02,2\n"), Encoding::Utf8);
    }

    #[test]
    fn control_characters_are_escaped() {
        assert_eq!(escape_controls("a\0b\tc\u{1b}[2J"), "a\\0b\\tc\\u{1b}[2J");
        assert!(matches!(escape_controls("plain °"), Cow::Borrowed(_)));
        assert_eq!(shown(b"abcdef", 3), "abc…");
    }
}
