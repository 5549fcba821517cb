//! What `rowdyn analyze` prints for a whole PowerLine CSV export after the
//! summary: the file's sections, where every value came from, and rowdyn
//! vs PowerLine ([`ExportExtras`] and its tables).

use super::say;
use crate::table::number;
use crate::{marker_name, section_status, ExportExtras};

/// The sources, the sections and the comparison, after a blank line.
#[must_use]
pub fn export_lines(x: &ExportExtras) -> Vec<String> {
    let mut out = Vec::new();
    say!(out);
    say!(
        out,
        "PowerLine export {} ({} markers, separator {}):",
        x.export.file.display(),
        marker_name(x.export.markers),
        x.export.separator
    );
    let listed: Vec<String> =
        x.export.sections.iter().map(|s| format!("{} (line {}, {})", s.name, s.line, section_status(s.status))).collect();
    say!(out, "  sections: {}", listed.join(", "));
    for p in &x.export.problems {
        say!(out, "  note: line {}: {}: {}", p.line, p.section, p.problem);
    }
    for n in &x.sources.notes {
        say!(out, "  note: {n}");
    }
    say!(out, "values (value, source):");
    for row in &x.sources_table().rows {
        let source = row[2].to_string();
        say!(out, "  {:<30} {}{}", row[0], row[1], if source.is_empty() { String::new() } else { format!("  [{source}]") });
    }
    match &x.powerline {
        Some(c) => {
            say!(out);
            say!(
            out,
                "rowdyn vs PowerLine (Aperiodic 0x800A, line {}): {} strokes matched of {} rowdyn / {} PowerLine ({} outside the window); rate Δ mean {} max {} str/min",
                c.table_line,
                c.matched,
                c.rowdyn_strokes,
                c.logger_strokes,
                c.logger_strokes_outside,
                number(c.rate_spm.map(|r| r.mean_difference), 2),
                number(c.rate_spm.map(|r| r.max_abs_difference), 2)
            );
            let table = crate::comparison_table(c);
            let header: Vec<String> = table.columns.iter().map(ToString::to_string).collect();
            say!(out, "  {}", header.join(" | "));
            for row in &table.rows {
                let cells: Vec<String> = row.iter().map(ToString::to_string).collect();
                say!(out, "  {}", cells.join(" | "));
            }
        }
        None => say!(out, "rowdyn vs PowerLine: skipped: {}", x.powerline_skipped.as_deref().unwrap_or("")),
    }
    out
}
