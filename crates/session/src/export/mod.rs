//! A session from a whole PowerLine CSV export (docs/formats.md, "PowerLine CSV
//! exports"): the crew, the boat class, the piece and its mean speed come
//! from the file; what the file lacks comes from a small manifest
//! (`format: PowerLineExport`) or from the class defaults; every
//! value says where it came from ([`Source`]).
//!
//! | value | from the file | else |
//! |---|---|---|
//! | rowers (seats) | Boat Info `Seats`, else the Periodic channels' seats | manifest `rowers` |
//! | sweep / sculling | Boat Info rig type, else Rig Info, else `P `/`S ` channels | manifest `class` |
//! | coxed, cox mass | Boat Info `Coxed`, Crew Info `Cox` row | manifest `cox_kg`, else 55 kg |
//! | name, mass of each rower | Crew Info | manifest `Rower(...)` (a manifest value wins) |
//! | side of a sweep rower | Rig Info | manifest `side` |
//! | oar length, inboard, span/spread | Parameter Info (`Oar Length`, `Inboard`, `Span`, `Spread`) | manifest, else class default |
//! | window | the chosen Piece's Start and End | manifest `window_s` wins |
//! | `v_avg` | the Piece's Distance / (End − Start) | manifest `Model(v_avg)` wins |
//! | boat mass, length, oar mass and centres | — | manifest, else class default |

use std::path::{Path, PathBuf};

use rowdyn_dynamics::{ModelConstants, ModelOverrides, Provenance, Seat, Side};
use rowdyn_signal::{is_powerline_export, read_powerline_export, BadDataPolicy, ExportPiece, PowerLineExport, SignalError};
use serde::{Deserialize, Serialize};

use crate::checks::powerline_options;
use crate::error::invalid;
use crate::file::ExportSession as RawExportSession;
use crate::{parse_ron, ron_options, DataFormat, FileKind, Manifest, Session, SessionError};

mod parameters;
mod resolve;

/// Where a value of a session came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Source {
    /// The data file (a section of the export).
    File,
    /// The manifest.
    Manifest,
    /// rowdyn's class default (module documentation).
    Default,
}

/// A value and where it came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sourced<T> {
    /// The value (SI units).
    pub value: T,
    /// Where it came from.
    pub source: Source,
}

fn sourced<T>(value: T, source: Source) -> Sourced<T> {
    Sourced { value, source }
}

/// One rower's values and their sources.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowerSources {
    /// Seat, 1 = bow.
    pub seat: Seat,
    /// Name.
    pub name: Sourced<String>,
    /// Body mass (kg).
    pub mass_kg: Sourced<f64>,
    /// Side of a sweep rower.
    pub side: Option<Sourced<Side>>,
    /// Inboard (m).
    pub inboard_m: Sourced<f64>,
    /// Span (sculling) or spread (sweep) (m).
    pub span_m: Sourced<f64>,
    /// A sweep rower's spread: `span_m` by the name rowers use (JSON
    /// `spread_m`, only for a sweep rower).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spread_m: Option<Sourced<f64>>,
    /// Oar length (m).
    pub oar_length_m: Sourced<f64>,
    /// Foot-stretcher position (m).
    pub foot_stretcher_m: Sourced<f64>,
}

/// Every value of an export session that came from the file, the manifest or a default.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExportSources {
    /// The manifest, if one was given.
    pub manifest: Option<PathBuf>,
    /// Boat class, e.g. `8+`.
    pub class: Sourced<String>,
    /// Hull mass (kg).
    pub boat_mass_kg: Sourced<f64>,
    /// Hull length (m).
    pub boat_length_m: Sourced<f64>,
    /// Cox mass (kg).
    pub cox_kg: Sourced<f64>,
    /// Oar mass (kg).
    pub oar_mass_kg: Sourced<f64>,
    /// Handle tip to handle centre (m).
    pub oar_handle_center_m: Sourced<f64>,
    /// Blade tip to blade centre (m).
    pub oar_blade_center_m: Sourced<f64>,
    /// Per rower, bow first.
    pub rowers: Vec<RowerSources>,
    /// The analysed piece (1-based), if any.
    pub piece: Option<usize>,
    /// The analysed window on the recording's time axis (s), if any.
    pub window_s: Option<Sourced<(f64, f64)>>,
    /// `v_avg` before the analysis (m/s); a calibrated speed channel may
    /// still replace a default or manifest value (see the analysis' `v_avg_source`).
    pub v_avg_mps: Sourced<f64>,
    /// What else the reader decided: the piece chosen, values not used, …
    pub notes: Vec<String>,
}

/// How to load an export session.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ExportOptions {
    /// Analyse this piece (1-based); default: the manifest's `piece`, else the longest.
    pub piece: Option<usize>,
    /// Keep the whole recording (no piece window), e.g. to analyse every piece in turn.
    pub whole_recording: bool,
    /// What to do with implausible samples (default [`BadDataPolicy::Reject`]),
    /// applied as the recording is read and screened.
    pub bad_data: Option<BadDataPolicy>,
}

/// A session from a PowerLine CSV export, with its file and the sources of its values.
#[derive(Debug, Clone)]
pub struct ExportSession {
    /// The session, ready to analyse (its recording windowed to the piece).
    pub session: Session,
    /// The export's sections, pieces and PowerLine's own stroke table.
    pub export: PowerLineExport,
    /// Where every value came from.
    pub sources: ExportSources,
}

impl ExportSession {
    /// Whether `path` is a PowerLine CSV export itself or a manifest with
    /// `format: PowerLineExport` (reads at most the first 64 KiB of a data file).
    pub fn detect(path: &Path) -> bool {
        // Not opened unless a regular file: opening a FIFO waits for a writer.
        let Ok(head) = rowdyn_signal::input::read_head(path, 64 * 1024) else {
            return false;
        };
        if is_powerline_export(&head) {
            return true;
        }
        #[derive(Deserialize)]
        #[serde(rename = "Session")]
        struct Probe {
            #[serde(default)]
            format: Option<DataFormat>,
        }
        let Ok(text) = std::str::from_utf8(&head) else {
            return false;
        };
        // A manifest is small: read it whole for the probe.
        let looks_like_ron = text.contains("Session");
        looks_like_ron
            && rowdyn_signal::read_input(path, rowdyn_signal::InputKind::Text)
                .ok()
                .and_then(|bytes| String::from_utf8(bytes).ok())
                .is_some_and(|full| ron_options().from_str::<Probe>(&full).is_ok_and(|p| p.format == Some(DataFormat::PowerLineExport)))
    }

    /// Loads an export session from the export itself (`path` is the CSV:
    /// no manifest) or from a small manifest with `format: PowerLineExport`.
    ///
    /// # Errors
    ///
    /// The manifest or the export cannot be read; a value the model needs is
    /// in neither (naming the seat, the section and what to add to the
    /// manifest); the Periodic data is missing or malformed.
    pub fn load(path: &Path, options: &ExportOptions) -> Result<ExportSession, SessionError> {
        let (manifest, export, sources) = ExportSession::load_manifest(path, options)?;
        let recording = export.recording(&powerline_options(&manifest.crew, &manifest.read_options))?;
        let session = Session::screened(manifest, recording)?;
        Ok(ExportSession { session, export, sources })
    }

    /// The manifest an export session resolves to (crew, constants, read
    /// options with the piece's window), the export's sections and the sources.
    ///
    /// # Errors
    ///
    /// As [`ExportSession::load`], except for the Periodic data's cells.
    pub fn load_manifest(path: &Path, options: &ExportOptions) -> Result<(Manifest, PowerLineExport, ExportSources), SessionError> {
        // The export itself is data; anything else is a manifest, with a manifest's cap.
        let head = rowdyn_signal::read_input(path, rowdyn_signal::InputKind::Data).map_err(SessionError::from_input)?;
        if is_powerline_export(&head) {
            let export = PowerLineExport::parse(path, head)?;
            return resolve::resolve(path, None, None, export, options);
        }
        rowdyn_signal::input::check_input(path, rowdyn_signal::InputKind::Text)?;
        let text = String::from_utf8(head).map_err(|e| SessionError::Manifest {
            path: path.to_owned(),
            line: 1,
            column: 1,
            problem: format!("not UTF-8 text: {e}"),
        })?;
        let raw: RawExportSession = parse_ron(path, &text)?;
        if raw.data.as_os_str().is_empty() {
            return Err(invalid(path.display().to_string(), "data", "\"\"", "must name the PowerLine export"));
        }
        let data_path = path.parent().unwrap_or(Path::new("")).join(&raw.data);
        // A trace export or a CSV named here would fail on its first line
        // ("no section marker"): name what it is instead.
        if let Some(kind) = FileKind::of(&data_path).filter(|k| !k.fits(DataFormat::PowerLineExport)) {
            return Err(SessionError::Format {
                path: path.to_owned(),
                problem: format!("`format: PowerLineExport`, but `data` {} is {}{}", data_path.display(), kind.describe(), kind.fix()),
            });
        }
        let export = read_powerline_export(&data_path)?;
        resolve::resolve(&data_path, Some(path), Some(raw), export, options)
    }

    /// The session of piece `number` (1-based) of a session loaded with
    /// `whole_recording`: its window of the recording, `v_avg` from its
    /// distance and duration (unless the manifest gives `v_avg`).
    ///
    /// # Errors
    ///
    /// No such piece, or its window holds no samples.
    pub fn piece_session(&self, number: usize) -> Result<Session, SessionError> {
        let piece = self.export.piece(number)?;
        let (from, to) = piece.window_s();
        let time = &self.session.recording.time_s;
        let start = time.partition_point(|&t| t < from);
        let end = time.partition_point(|&t| t <= to);
        if start >= end {
            return Err(SignalError::Time {
                path: self.session.data_path.clone(),
                problem: format!(
                    "piece {number} ({from} s to {to} s, line {}) holds no samples of the Periodic data ({} s to {} s)",
                    piece.line,
                    time.first().copied().unwrap_or(0.0),
                    time.last().copied().unwrap_or(0.0)
                ),
            }
            .into());
        }
        let mut session = self.session.clone();
        session.recording = self.session.recording.slice(start, end);
        session.read_options.window_s = Some((from, to));
        session.constants = piece_constants(&session.model, &session.constants, piece);
        Ok(session)
    }
}

/// The constants with `v_avg` from `piece`, unless the manifest gives it.
fn piece_constants(model: &ModelOverrides, constants: &ModelConstants, piece: &ExportPiece) -> ModelConstants {
    match (model.v_avg, piece.mean_speed_mps()) {
        (None, Some(v)) => ModelConstants { v_avg: v, v_avg_source: Provenance::File, ..constants.clone() },
        (None, None) => ModelConstants { v_avg: 4.5, v_avg_source: Provenance::Default, ..constants.clone() },
        _ => constants.clone(),
    }
}
