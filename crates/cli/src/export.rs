//! What `analyze` prints for a whole PowerLine CSV export after the summary:
//! the file's sections, where every value came from, and rowdyn vs
//! PowerLine (the facade's [`rowdyn::ExportExtras`] and its tables).

use rowdyn::{marker_name, section_status, ExportExtras};

use crate::output::{cell, say};

/// Prints the sources, the sections and the comparison after the summary.
pub fn print(x: &ExportExtras) {
    say!();
    say!("PowerLine export {} ({} markers, separator {}):", x.export.file.display(), marker_name(x.export.markers), x.export.separator);
    let listed: Vec<String> =
        x.export.sections.iter().map(|s| format!("{} (line {}, {})", s.name, s.line, section_status(s.status))).collect();
    say!("  sections: {}", listed.join(", "));
    for p in &x.export.problems {
        say!("  note: line {}: {}: {}", p.line, p.section, p.problem);
    }
    for n in &x.sources.notes {
        say!("  note: {n}");
    }
    say!("values (value, source):");
    for row in &x.sources_table().rows {
        let source = row[2].to_string();
        say!("  {:<30} {}{}", row[0], row[1], if source.is_empty() { String::new() } else { format!("  [{source}]") });
    }
    match &x.powerline {
        Some(c) => {
            say!();
            say!(
                "rowdyn vs PowerLine (Aperiodic 0x800A, line {}): {} strokes matched of {} rowdyn / {} PowerLine ({} outside the window); rate Δ mean {} max {} str/min",
                c.table_line,
                c.matched,
                c.rowdyn_strokes,
                c.logger_strokes,
                c.logger_strokes_outside,
                cell(c.rate_spm.map(|r| r.mean_difference), 2),
                cell(c.rate_spm.map(|r| r.max_abs_difference), 2)
            );
            let table = rowdyn::comparison_table(c);
            let header: Vec<String> = table.columns.iter().map(ToString::to_string).collect();
            say!("  {}", header.join(" | "));
            for row in &table.rows {
                let cells: Vec<String> = row.iter().map(ToString::to_string).collect();
                say!("  {}", cells.join(" | "));
            }
        }
        None => say!("rowdyn vs PowerLine: skipped: {}", x.powerline_skipped.as_deref().unwrap_or("")),
    }
}
