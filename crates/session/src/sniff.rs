//! What a file is, by its content rather than its name: a RON file (a
//! manifest), rowdyn's canonical CSV, a PowerLine trace export or a
//! sectioned PowerLine CSV export. A session may be opened from either
//! PowerLine export itself, and a manifest's `format:` is checked against the
//! file its `data` names, so that a mismatch names the format the file has
//! instead of failing on its first line.

use std::path::Path;

use rowdyn_signal::{is_powerline_export, is_powerline_trace, Channel};

use crate::DataFormat;

/// What a file holds, as far as its first 64 KiB tell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum FileKind {
    /// A RON file: `Session(…)`, `Sweep(…)`, … (a manifest, as far as rowdyn knows).
    Ron,
    /// rowdyn's canonical CSV (docs/formats.md, "CSV"): one header row
    /// naming at least one canonical channel (`boat_accel`, `r1_port_angle`, …).
    Csv,
    /// A PowerLine trace export: channel names, then the seat of each column.
    PowerLineTrace {
        /// `,` or tab.
        separator: char,
    },
    /// A sectioned PowerLine CSV export (`===== Crew Info`, …, `Periodic`).
    PowerLineExport,
    /// None of these (a CSV under other headers, a file of another kind).
    Other,
}

/// How much of a file the detection reads: a whole manifest, the header
/// rows of any export (an even number of bytes, so that UTF-16 text is not cut in half).
const HEAD_BYTES: u64 = 64 * 1024;

impl FileKind {
    /// What the file at `path` is; `None` when it cannot be read (the
    /// reader that opens it then names the problem).
    pub fn of(path: &Path) -> Option<FileKind> {
        // Not opened unless a regular file: opening a FIFO waits for a writer.
        let head = rowdyn_signal::input::read_head(path, HEAD_BYTES).ok()?;
        Some(FileKind::of_bytes(&head))
    }

    /// What a file that starts with `head` is.
    pub fn of_bytes(head: &[u8]) -> FileKind {
        // The sectioned export first: its Periodic section is a trace export's
        // layout, but only after its markers.
        if is_powerline_export(head) {
            return FileKind::PowerLineExport;
        }
        // Decoded once: the head of a data file is 64 KiB.
        let line = first_line(head);
        if is_powerline_trace(head) {
            let separator = line.map_or(',', |l| if l.contains('\t') { '\t' } else { ',' });
            return FileKind::PowerLineTrace { separator };
        }
        let Some(line) = line else {
            return FileKind::Other;
        };
        if looks_like_ron(head) {
            return FileKind::Ron;
        }
        let canonical = line.split(',').map(|c| c.trim().trim_matches('"').trim()).any(|c| c != "time" && c.parse::<Channel>().is_ok());
        if canonical {
            FileKind::Csv
        } else {
            FileKind::Other
        }
    }

    /// The file kind in words, for messages: `a PowerLine trace export (two
    /// header rows, tab-separated)`.
    pub fn describe(self) -> String {
        match self {
            FileKind::Ron => "a RON file (a manifest?), not a data file".to_owned(),
            FileKind::Csv => "rowdyn's canonical CSV (one header row of channel names such as `boat_accel`)".to_owned(),
            FileKind::PowerLineTrace { separator } => {
                format!("a PowerLine trace export (two header rows, {}-separated)", if separator == '\t' { "tab" } else { "comma" })
            }
            FileKind::PowerLineExport => "a sectioned PowerLine CSV export (section markers such as `===== Periodic`)".to_owned(),
            FileKind::Other => "not a format rowdyn knows".to_owned(),
        }
    }

    /// The `format:` a manifest gives for a data file of this kind.
    pub fn data_format(self) -> Option<DataFormat> {
        match self {
            FileKind::Csv => Some(DataFormat::Csv),
            FileKind::PowerLineTrace { .. } => Some(DataFormat::PowerLineTrace),
            FileKind::PowerLineExport => Some(DataFormat::PowerLineExport),
            FileKind::Ron | FileKind::Other => None,
        }
    }

    /// What to write instead, for a manifest whose `data` is a file of this
    /// kind: `: use `format: PowerLineTrace``.
    pub(crate) fn fix(self) -> &'static str {
        match self {
            FileKind::Csv => ": use `format: Csv` (or leave `format` out)",
            FileKind::PowerLineTrace { .. } => {
                ": use `format: PowerLineTrace` in a full manifest (`rowdyn init` writes one), or give the export itself as the session"
            }
            FileKind::PowerLineExport => {
                ": use `format: PowerLineExport` (docs/formats.md, \"PowerLine CSV exports\"), or give the export itself as the session"
            }
            FileKind::Ron => ": `data` names the data file (a CSV or a PowerLine export), not a manifest",
            FileKind::Other => "",
        }
    }

    /// Whether a manifest saying `format` may name a file of this kind: a
    /// kind rowdyn does not recognise is left to the reader, whose message
    /// names the line and column.
    pub(crate) fn fits(self, format: DataFormat) -> bool {
        match self {
            FileKind::Other => true,
            FileKind::Ron => false,
            kind => kind.data_format() == Some(format),
        }
    }
}

/// The first non-blank line of `head`, decoded as every reader decodes.
///
/// Line by line: a line end is a character of its own in UTF-8, so each
/// line decodes as it would within the whole text, and only the lines up to
/// the first non-blank one are converted.
fn first_line(head: &[u8]) -> Option<String> {
    let text = rowdyn_signal::decode_text(head).ok()?;
    // `decode_text` leaves `\n` line ends; `str::lines` would also drop a `\r` before one.
    let mut lines = text.split(|&b| b == b'\n').map(|l| String::from_utf8_lossy(l.strip_suffix(b"\r").unwrap_or(l)));
    let first = lines.next()?;
    let first = first.strip_prefix('\u{feff}').map_or(first.clone(), |rest| rest.to_owned().into());
    std::iter::once(first).chain(lines).find(|l| !l.trim().is_empty()).map(|l| l.into_owned())
}

/// Whether the text is RON: after comments and `#![enable(…)]` attributes,
/// a struct name (or none) and an opening parenthesis.
fn looks_like_ron(head: &[u8]) -> bool {
    let Ok(text) = rowdyn_signal::decode_text(head) else { return false };
    let text = String::from_utf8_lossy(&text);
    let mut rest = text.trim_start_matches('\u{feff}').trim_start();
    loop {
        if let Some(after) = rest.strip_prefix("//") {
            rest = after.split_once('\n').map_or("", |(_, r)| r).trim_start();
        } else if let Some(after) = rest.strip_prefix("/*") {
            rest = after.split_once("*/").map_or("", |(_, r)| r).trim_start();
        } else if let Some(after) = rest.strip_prefix("#![") {
            rest = after.split_once(']').map_or("", |(_, r)| r).trim_start();
        } else {
            break;
        }
    }
    let name_len = rest.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).unwrap_or(rest.len());
    rest[name_len..].trim_start().starts_with('(')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_by_content() {
        assert_eq!(FileKind::of_bytes(b"// a crew\n#![enable(implicit_some)]\nSession(name: \"x\")"), FileKind::Ron);
        assert_eq!(FileKind::of_bytes(b"time,boat_accel,r1_port_angle\n0,1,2\n"), FileKind::Csv);
        assert_eq!(
            FileKind::of_bytes(b"Time\tGateAngle\tGateForceX\tAccel\t\n\t1\t1\tBoat\t\n0\t1\t2\t3\t\n"),
            FileKind::PowerLineTrace { separator: '\t' }
        );
        assert_eq!(
            FileKind::of_bytes(b"Time,P GateAngle,S GateAngle,Accel,\n,1,1,Boat,\n0,1,2,3,\n"),
            FileKind::PowerLineTrace { separator: ',' }
        );
        assert_eq!(FileKind::of_bytes(b"===== Crew Info\nPosition,Name\n"), FileKind::PowerLineExport);
        // A trace whose seat row is missing is no trace export by content.
        assert_eq!(FileKind::of_bytes(b"Time,GateAngle,Accel\n0,1,2\n"), FileKind::Other);
        assert_eq!(FileKind::of_bytes(b"GateForceX P1,Accel\n1,2\n"), FileKind::Other);
        assert_eq!(FileKind::of_bytes(b""), FileKind::Other);
    }

    #[test]
    fn utf16_and_a_byte_order_mark() {
        let text = "Time\tP GateAngle\tAccel\n\t1\tBoat\n0\t1\t2\n";
        let mut utf16 = vec![0xFF, 0xFE];
        utf16.extend(text.encode_utf16().flat_map(u16::to_le_bytes));
        assert_eq!(FileKind::of_bytes(&utf16), FileKind::PowerLineTrace { separator: '\t' });
        let bom = [b"\xEF\xBB\xBF".as_slice(), text.as_bytes()].concat();
        assert_eq!(FileKind::of_bytes(&bom), FileKind::PowerLineTrace { separator: '\t' });
    }
}
