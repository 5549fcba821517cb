//! What an analysis of a whole PowerLine CSV export adds to the analysis
//! (`rowdyn analyze EXPORT.csv --json`): where every value came from (file /
//! manifest / default), the file's sections and pieces, and "rowdyn vs
//! PowerLine" — rowdyn's per-stroke metrics against PowerLine's own
//! `Aperiodic 0x800A` table. The command line and the Python package print
//! the same structs; [`ExportExtras::sources_table`] and its siblings show them.

use std::path::PathBuf;

use rowdyn_dynamics::{compare_with_logger, stroke_metrics, CrewModel, LoggerComparison};

use rowdyn_session::{ExportSources, Session, Source};
use rowdyn_signal::{ExportProblem, ExportSection, MarkerStyle, PowerLineExport};
use serde::Serialize;

use crate::Error;

/// One piece of the export (JSON `export.pieces`).
#[derive(Debug, Clone, Serialize)]
pub struct PieceRow {
    /// 1-based number.
    pub number: usize,
    /// PowerLine's label (`#`).
    pub label: String,
    /// Start and end on the recording's time axis (s).
    pub start_s: f64,
    /// End (s).
    pub end_s: f64,
    /// The `Duration` cell (s).
    pub duration_s: Option<f64>,
    /// The `Distance` cell (m).
    pub distance_m: Option<f64>,
    /// The `Rating` cell (strokes/min).
    pub rating_spm: Option<f64>,
    /// Distance / (End − Start) (m/s).
    pub mean_speed_mps: Option<f64>,
    /// 1-based line.
    pub line: u64,
}

/// The export's structure (JSON `export`).
#[derive(Debug, Clone, Serialize)]
pub struct ExportSummary {
    /// The data file.
    pub file: PathBuf,
    /// `equals`, `spreadsheet` or `mixed`.
    pub markers: MarkerStyle,
    /// `,` or tab.
    pub separator: String,
    /// Every section, read, skipped or malformed.
    pub sections: Vec<ExportSection>,
    /// Lines before the first marker, skipped.
    pub preamble_lines: usize,
    /// Every piece.
    pub pieces: Vec<PieceRow>,
    /// Malformed sections and warnings, with their lines.
    pub problems: Vec<ExportProblem>,
}

/// Everything an export adds to the analysis.
#[derive(Debug, Clone, Serialize)]
pub struct ExportExtras {
    /// Where every value came from.
    pub sources: ExportSources,
    /// The export's sections and pieces.
    pub export: ExportSummary,
    /// rowdyn vs PowerLine, stroke by stroke; `null` when the export has no
    /// readable `Aperiodic 0x800A` table (then `powerline_skipped` says why).
    pub powerline: Option<LoggerComparison>,
    /// Why there is no comparison.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub powerline_skipped: Option<String>,
}

/// The extras of a loaded export (`ExportSession`'s `export` and
/// `sources`) analysed as `session` (one piece of it) by `model`.
///
/// # Errors
///
/// [`Error::Dynamics`]: rowdyn's per-stroke metrics cannot be computed (a channel is missing).
pub fn export_extras(e: &PowerLineExport, sources: &ExportSources, session: &Session, model: &CrewModel) -> Result<ExportExtras, Error> {
    let summary = ExportSummary {
        file: session.data_path.clone(),
        markers: e.markers,
        separator: if e.separator == '\t' { "tab".to_owned() } else { e.separator.to_string() },
        sections: e.sections.clone(),
        preamble_lines: e.preamble_lines,
        pieces: e
            .pieces
            .iter()
            .map(|p| PieceRow {
                number: p.number,
                label: p.label.clone(),
                start_s: p.window_s().0,
                end_s: p.window_s().1,
                duration_s: p.duration_s,
                distance_m: p.distance_m,
                rating_spm: p.rating_spm,
                mean_speed_mps: p.mean_speed_mps(),
                line: p.line,
            })
            .collect(),
        problems: e.problems.clone(),
    };
    let (powerline, powerline_skipped) = match &e.strokes {
        Some(table) => {
            let metrics = stroke_metrics(&session.crew, &model.stroke)?;
            (Some(compare_with_logger(&session.crew, &metrics, table)), None)
        }
        None => {
            let why = match e.section(rowdyn_signal::SectionKind::StrokeTable) {
                Some(s) => format!("its `{}` section (line {}) is malformed: {}", s.name, s.line, s.note.as_deref().unwrap_or("")),
                None => "the export has no `Aperiodic 0x800A` section".to_owned(),
            };
            (None, Some(why))
        }
    };
    // For one piece of a whole recording (`--segments`), the piece's window and number.
    let mut sources = sources.clone();
    if session.read_options.window_s != sources.window_s.as_ref().map(|w| w.value) {
        sources.window_s = session.read_options.window_s.map(|w| rowdyn_session::Sourced { value: w, source: Source::File });
        sources.piece = e.pieces.iter().find(|p| Some(p.window_s()) == session.read_options.window_s).map(|p| p.number);
    }
    sources.v_avg_mps = rowdyn_session::Sourced {
        value: session.constants.v_avg,
        source: match session.constants.v_avg_source {
            rowdyn_dynamics::Provenance::File => Source::File,
            rowdyn_dynamics::Provenance::Manifest => Source::Manifest,
            _ => Source::Default,
        },
    };
    Ok(ExportExtras { sources, export: summary, powerline, powerline_skipped })
}
