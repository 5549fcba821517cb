//! The report's sections for a whole PowerLine CSV export: where each value
//! came from, the file's sections, and rowdyn vs PowerLine.

use rowdyn::table::number;
use rowdyn::ExportExtras;

use crate::Section;

/// The sources and sections of the export, then rowdyn vs PowerLine.
pub fn export_sections(x: &ExportExtras) -> Vec<Section> {
    let mut text =
        vec!["Values taken from the PowerLine export are marked `file`; the manifest's `manifest`; rowdyn's class defaults `default`."
            .to_owned()];
    text.extend(x.sources.notes.iter().cloned());
    text.extend(x.export.problems.iter().map(|p| format!("Line {}: {}: {}", p.line, p.section, p.problem)));
    let export = Section {
        title: "The PowerLine export".to_owned(),
        text,
        tables: vec![x.sources_table(), x.sections_table()],
        ..Section::default()
    };
    let comparison = match &x.powerline {
        Some(c) => Section {
            title: "rowdyn vs PowerLine".to_owned(),
            text: vec![format!(
                "PowerLine's own per-stroke metrics (Aperiodic 0x800A, line {}) against rowdyn's, stroke by stroke: {} strokes matched of {} analysed \
                 ({} PowerLine strokes outside the window). Δ = rowdyn − PowerLine; rowdyn's power is the handle power (5.1), PowerLine's the swivel power. \
                 Rate Δ mean {} str/min, largest {}.",
                c.table_line,
                c.matched,
                c.rowdyn_strokes,
                c.logger_strokes_outside,
                number(c.rate_spm.map(|r| r.mean_difference), 2),
                number(c.rate_spm.map(|r| r.max_abs_difference), 2)
            )],
            tables: vec![rowdyn::comparison_table(c)],
            ..Section::default()
        },
        None => Section::text("rowdyn vs PowerLine", vec![format!("Not possible: {}.", x.powerline_skipped.as_deref().unwrap_or(""))]),
    };
    vec![export, comparison]
}
