//! A loaded session: a crew paired with its recording (docs/formats.md),
//! read from a full manifest ([`Session::from_manifest`]) or a PowerLine
//! export ([`crate::ExportSession`]), and screened for implausible data
//! before any model sees it.

use std::path::{Path, PathBuf};

use rowdyn_dynamics::{
    Crew, CrewLimits, CrewModel, CrewStroke, DynamicsError, GateFrameCheck, ModelConstants, ModelOverrides, ProcessSettings, Provenance,
};
use rowdyn_signal::{
    parse_powerline, parse_powerline_header, read_csv, read_powerline_export, screen_recording, Channel, GapPolicy, ReadOptions, Recording,
    ScreenReport,
};

use crate::checks::powerline_options;
use crate::error::invalid;
use crate::{file, trace, Assumed, DataFormat, FileKind, Manifest, SessionError};

/// A loaded session: the crew, the resolved model constants and the recording (SI units).
#[derive(Debug, Clone)]
pub struct Session {
    /// The session's name from the manifest.
    pub name: String,
    /// The manifest's path.
    pub manifest_path: PathBuf,
    /// The data file the recording was read from.
    pub data_path: PathBuf,
    /// The data file's layout.
    pub format: DataFormat,
    /// What was done with empty cells in used channels.
    pub gaps: GapPolicy,
    /// The crew.
    pub crew: Crew,
    /// The `Model(...)` block as written (omitted fields `None`).
    pub model: ModelOverrides,
    /// Model constants, defaults resolved.
    pub constants: ModelConstants,
    /// The options the recording was read with.
    pub read_options: ReadOptions,
    /// The recording, windowed if the manifest says so.
    pub recording: Recording,
    /// What loading decided that a user should know (e.g. where `v_avg`
    /// came from, a column of the export no rower uses).
    pub notes: Vec<String>,
    /// The values nobody gave, each once: the class defaults of an export
    /// opened without a manifest (hull, oars, rigging, masses, the sides of
    /// a sweep crew), the model constants a manifest left to docs/model.md.
    pub assumed: Vec<Assumed>,
    /// What the plausibility screen after reading found (and repaired under
    /// `bad_data: DropStrokes`).
    pub screen: ScreenReport,
    /// The manifest's plausible crew constants, kept for the checks on the
    /// model ([`CrewLimits::check_power`]).
    pub crew_limits: CrewLimits,
    /// The gate force's frame as the data show it (docs/model.md §9); the
    /// recording's `F_Y` has been turned to §3's convention by it.
    pub gate_frame: GateFrameCheck,
}

impl Session {
    /// Reads the data file of an already loaded manifest.
    ///
    /// # Errors
    /// A data file that cannot be read or parsed, named with line and column.
    pub fn from_manifest(mut manifest: Manifest) -> Result<Session, SessionError> {
        check_format(&manifest)?;
        let recording = match manifest.format {
            DataFormat::Csv => read_csv(&manifest.data_path, &manifest.read_options)?,
            DataFormat::PowerLineTrace => {
                let options = manifest.powerline_options();
                let path = &manifest.data_path;
                let bytes = rowdyn_signal::read_input(path, rowdyn_signal::InputKind::Data)?;
                // The crew against the header rows first: a missing channel is
                // named with its seat and gate, an unknown column in a note.
                let header = parse_powerline_header(path, &bytes, &options)?;
                let notes = trace::check_crew(path, &header, &manifest.crew)?;
                manifest.notes.extend(notes);
                parse_powerline(path, &bytes, &options)?
            }
            DataFormat::PowerLineExport => {
                read_powerline_export(&manifest.data_path)?.recording(&powerline_options(&manifest.crew, &manifest.read_options))?
            }
        };
        Session::screened(manifest, recording)
    }

    /// The session of `manifest` and its freshly read `recording`, after the
    /// plausibility screen (values, time axis, dead channels) every reader's
    /// recording goes through, with `v_avg` from the manifest's piece if it
    /// gives one.
    pub(crate) fn screened(manifest: Manifest, mut recording: Recording) -> Result<Session, SessionError> {
        let used: Vec<Channel> = manifest.read_options.channels.iter().map(|c| c.channel).collect();
        let screen = screen_recording(&mut recording, &used, &manifest.limits, manifest.bad_data)?;
        let excluded = crate::consistency::screen(&manifest, &mut recording)?;
        let mut constants = manifest.constants;
        let mut notes = manifest.notes;
        let gate_frame = GateFrameCheck::of(&manifest.crew, &recording);
        if gate_frame.apply(&manifest.crew, &mut recording) > 0 || !gate_frame.disagreeing.is_empty() {
            notes.push(gate_frame.describe());
        }
        notes.extend(excluded);
        if let Some(piece) = manifest.piece {
            let speed = piece_speed(&manifest.manifest_path, &piece, manifest.read_options.window_s, &recording)?;
            constants.v_avg = speed.v_avg;
            constants.v_avg_source = Provenance::Piece;
            notes.push(speed.note);
        }
        Ok(Session {
            notes,
            name: manifest.name,
            manifest_path: manifest.manifest_path,
            data_path: manifest.data_path,
            format: manifest.format,
            gaps: manifest.read_options.gaps,
            crew: manifest.crew,
            model: manifest.model,
            constants,
            read_options: manifest.read_options,
            recording,
            screen,
            crew_limits: manifest.crew_limits,
            assumed: manifest.assumed,
            gate_frame,
        })
    }

    /// The whole chain for this session: filter, cut and average its
    /// recording, then [`CrewModel::from_stroke`].
    ///
    /// # Errors
    /// Too few strokes, a missing channel, a filter that cannot be designed
    /// at the sample rate, or a crew whose handle power cannot drive the
    /// boat at the measured speed ([`CrewLimits::check_power`]), or an
    /// accelerometer whose speed swing the speed channel contradicts
    /// ([`CrewLimits::check_accel`]), or channels that contradict each
    /// other (a sensor fault, docs/model.md §2.10).
    pub fn crew_model(&self, settings: &ProcessSettings) -> Result<CrewModel, DynamicsError> {
        let stroke = CrewStroke::from_recording(&self.crew, &self.recording, settings)?;
        self.model_of(stroke)
    }

    /// The model of one averaged stroke of this session's recording — the
    /// whole recording's ([`Session::crew_model`]) or a steady segment's
    /// (`CrewStroke::segments`, docs/model.md §2.9) — with the same checks:
    /// [`CrewModel::from_stroke`], then the energy checks of §1.1 and the
    /// sensor-fault checks of §2.10 on that average.
    ///
    /// # Errors
    /// As [`Session::crew_model`], from the model on.
    pub fn model_of(&self, stroke: CrewStroke) -> Result<CrewModel, DynamicsError> {
        let model = CrewModel::from_stroke(&self.crew, &self.constants, stroke)?;
        let context = self.manifest_path.display().to_string();
        self.crew_limits.check_power(&model, &context)?;
        self.crew_limits.check_accel(&model, &context)?;
        crate::consistency::check(&model, &context)?;
        Ok(model)
    }
}

/// The manifest's `format:` must fit the file its `data` names; a file
/// rowdyn does not recognise is left to the reader, whose message names the
/// line and column.
fn check_format(manifest: &Manifest) -> Result<(), SessionError> {
    let Some(kind) = FileKind::of(&manifest.data_path) else {
        return Ok(());
    };
    if kind.fits(manifest.format) {
        return Ok(());
    }
    let declared = match manifest.format {
        DataFormat::Csv => "rowdyn's canonical CSV (`format: Csv`, also when `format` is left out)",
        DataFormat::PowerLineTrace => "a PowerLine trace export (`format: PowerLineTrace`)",
        DataFormat::PowerLineExport => "a sectioned PowerLine CSV export (`format: PowerLineExport`)",
    };
    Err(SessionError::Format {
        path: manifest.manifest_path.clone(),
        problem: format!(
            "the manifest reads `data` {} as {declared}, but it is {}{}",
            manifest.data_path.display(),
            kind.describe(),
            kind.fix()
        ),
    })
}

/// The mean speed a piece's distance gives, and the note that says so.
struct PieceSpeed {
    v_avg: f64,
    note: String,
}

/// Slowest and fastest mean speeds a piece may imply (m/s): outside them the
/// distance or the window is wrong (a paddle is over 1 m/s, no boat rows 8 m/s).
const PIECE_SPEED_RANGE_MPS: (f64, f64) = (0.5, 8.0);

/// `v_avg = distance / duration` over the window (or the whole recording):
/// the duration is the recorded span, which must cover the window.
fn piece_speed(path: &Path, piece: &file::Piece, window_s: Option<(f64, f64)>, recording: &Recording) -> Result<PieceSpeed, SessionError> {
    let context = format!("{}: piece", path.display());
    let (first, last) = match (recording.time_s.first(), recording.time_s.last()) {
        (Some(a), Some(b)) => (*a, *b),
        _ => return Err(invalid(context, "distance_m", format!("{}", piece.distance_m), "the recording has no samples to time it over")),
    };
    let span = last - first;
    if let Some((from, to)) = window_s {
        // The recorded span must be the window, to within two samples.
        let slack = 2.0 * recording.dt_s();
        if (to - from) - span > slack {
            return Err(invalid(
                context,
                "distance_m",
                format!("{}", piece.distance_m),
                format!(
                    "is the distance over window_s ({from}, {to}), {:.2} s, but the recording covers only {first:.2}–{last:.2} s of it",
                    to - from
                ),
            ));
        }
    }
    let v_avg = piece.distance_m / span;
    let (lo, hi) = PIECE_SPEED_RANGE_MPS;
    if !v_avg.is_finite() || !(lo..=hi).contains(&v_avg) {
        return Err(invalid(
            context,
            "distance_m",
            format!("{}", piece.distance_m),
            format!("over {span:.2} s implies a mean speed of {v_avg:.3} m/s, outside [{lo}, {hi}] m/s: check the distance and window_s"),
        ));
    }
    Ok(PieceSpeed {
        v_avg,
        note: format!("v_avg = {v_avg:.3} m/s from the piece: {:.1} m in {span:.2} s ({first:.2}–{last:.2} s)", piece.distance_m),
    })
}
