//! The summaries a person reads, as lines of text: what `rowdyn analyze`,
//! `rowdyn sweep` and the other commands print, and what the Python
//! package's `summary()` returns, from the same answers and in the same
//! words. A summary is built for a text width (`Some(100)` keeps tables to
//! 100 columns by splitting them into seat blocks; `None` prints every row
//! on one line); [`fit_line`] breaks a long line of prose at that width.
//!
//! ```
//! let table = rowdyn::text::TextTable::new("seats")
//!     .key(rowdyn::text::TextColumn::left("method", vec!["handle".into()]))
//!     .group("1", vec![rowdyn::text::TextColumn::right("x", vec!["1".into()])]);
//! assert_eq!(table.lines(Some(100)), ["  method  x", "  handle  1"]);
//! assert_eq!(rowdyn::text::fit_line("a b c", Some(4)), "a b\n  c");
//! ```

mod analysis;
mod columns;
mod export;
mod sweep;

pub use analysis::{analysis_summary, blade_lines, coach_lines, segments_summary};
pub use columns::{TextColumn, TextTable};
pub use export::export_lines;
pub use sweep::{optimise_summary, refined_lines, sweep_summary};

use crate::{Assumed, Table};

/// Appends one formatted line (or an empty one) to a summary's lines.
macro_rules! say {
    ($out:expr) => {
        $out.push(String::new())
    };
    ($out:expr, $($arg:tt)*) => {
        $out.push(format!($($arg)*))
    };
}
pub(crate) use say;

/// The columns a summary keeps to unless asked for every row on one line.
pub const TEXT_WIDTH: usize = 100;

/// A line of text as it is printed: unchanged within `width`, else broken
/// at spaces into lines of at most that width (a longer word — a path —
/// stays whole), each continuation indented two more than the line.
#[must_use]
pub fn fit_line(text: &str, width: Option<usize>) -> String {
    match width {
        Some(width) if text.lines().any(|l| l.chars().count() > width) => {
            text.lines().map(|l| hang(l, width).join("\n")).collect::<Vec<_>>().join("\n")
        }
        _ => text.to_owned(),
    }
}

/// One line broken at spaces into lines of at most `width` characters,
/// continuations indented by the line's own indent plus two; the spaces
/// between words within a line are kept (aligned columns stay aligned).
fn hang(line: &str, width: usize) -> Vec<String> {
    let indent = line.chars().take_while(|c| *c == ' ').count();
    let continuation = " ".repeat((indent + 2).min(width / 2));
    let mut lines = vec![line[..indent].to_owned()];
    let mut rest = &line[indent..];
    while !rest.is_empty() {
        // The next word and the spaces before it.
        let gap = rest.len() - rest.trim_start_matches(' ').len();
        let word_len = rest[gap..].find(' ').unwrap_or(rest.len() - gap);
        let (spaces, word) = (&rest[..gap], &rest[gap..gap + word_len]);
        rest = &rest[gap + word_len..];
        let Some(current) = lines.last_mut() else { break };
        let bare = current.trim_start().is_empty();
        if !bare && current.chars().count() + spaces.chars().count() + word.chars().count() > width {
            lines.push(format!("{continuation}{word}"));
        } else {
            if !bare {
                current.push_str(spaces);
            }
            current.push_str(word);
        }
    }
    lines
}

/// A [`Table`] as text, as the report shows it as HTML: its caption, a
/// header of its columns with their units, the first column left-aligned
/// and the rest right-aligned to their widest cell, then its notes.
#[must_use]
pub fn table_lines(table: &Table) -> Vec<String> {
    let header: Vec<String> = table.columns.iter().map(ToString::to_string).collect();
    let rows: Vec<Vec<String>> = table.rows.iter().map(|row| row.iter().map(ToString::to_string).collect()).collect();
    let width = |k: usize| rows.iter().filter_map(|r| r.get(k)).chain(header.get(k)).map(|c| c.chars().count()).max().unwrap_or(0);
    let widths: Vec<usize> = (0..header.len()).map(width).collect();
    let line = |cells: &[String]| {
        let text: Vec<String> =
            cells.iter().zip(&widths).enumerate().map(|(k, (c, w))| if k == 0 { format!("{c:<w$}") } else { format!("{c:>w$}") }).collect();
        format!("  {}", text.join("  ")).trim_end().to_owned()
    };
    let mut out = vec![format!("{}:", table.caption), line(&header)];
    out.extend(rows.iter().map(|row| line(row)));
    for note in &table.notes {
        out.extend(wrap(&format!("({note})"), 96).into_iter().map(|line| format!("  {line}")));
    }
    out
}

/// `text` in lines of at most `width` characters, broken at spaces (a
/// longer word stays whole), so that notes keep to the table's columns.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split(' ') {
        let Some(line) = lines.last_mut() else { break };
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(format!(" {word}"));
        } else {
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(word);
        }
    }
    lines
}

/// The "assumed" block of every command's text: each value nobody gave,
/// once, with why (docs/cli.md, "Assumed values"); empty when nothing was
/// assumed: a heading, then one aligned `field = value  why` line per value.
#[must_use]
pub fn assumed_lines(assumed: &[Assumed]) -> Vec<String> {
    if assumed.is_empty() {
        return Vec::new();
    }
    let mut lines = vec![format!(
        "assumed ({} values not in the files; give them in the manifest, `rowdyn init` writes one for a trace export):",
        assumed.len()
    )];
    // Aligned, but a long list of per-seat values does not push every reason off the screen.
    let width = (assumed.iter().map(|a| a.field.chars().count() + a.value.chars().count()).max().unwrap_or(0) + 3).min(36);
    lines.extend(assumed.iter().map(|a| {
        let pair = format!("{} = {}", a.field, a.value);
        format!("  {pair:<width$}  {}", a.why)
    }));
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_line_is_broken_at_spaces_with_a_hanging_indent() {
        let line = format!("  note: {}", "word ".repeat(40).trim_end());
        let lines = hang(&line, 40);
        assert!(lines.len() > 1 && lines.iter().all(|l| l.chars().count() <= 40), "{lines:?}");
        assert!(lines[0].starts_with("  note: word") && lines[1].starts_with("    word"), "{lines:?}");
        assert_eq!(lines.join(" ").split_whitespace().count(), line.split_whitespace().count());
        // Aligned spaces inside a line are kept; a word longer than the width stays whole.
        assert_eq!(hang("a   b", 40), ["a   b"]);
        let path = format!("x {}", "/p".repeat(30));
        assert_eq!(hang(&path, 20), ["x".to_owned(), format!("  {}", "/p".repeat(30))]);
    }
}
