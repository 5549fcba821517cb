//! The one way a session is opened: a manifest, a PowerLine trace behind a
//! manifest, or a whole PowerLine CSV export (the export itself or a small
//! manifest with `format: PowerLineExport`), with the piece and the bad-data
//! policy asked for. Every command, the report, the explorer and the Python
//! package open their sessions here.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use rowdyn_dynamics::{Crew, CrewModel, ModelConstants, ProcessSettings, Provenance};
use rowdyn_session::{Assumed, ExportOptions, ExportSession, Manifest, Session as Loaded};
use rowdyn_signal::BadDataPolicy;
use serde::Serialize;

use crate::Error;

/// How to open a session.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct OpenOptions {
    /// Of a PowerLine CSV export, piece N (1-based); default: the manifest's
    /// `piece`, else the longest. Anything but an export has no pieces.
    pub piece: Option<usize>,
    /// The whole recording: the manifest's `window_s` (or the export's
    /// piece window) ignored, e.g. to split it into steady segments.
    pub whole_recording: bool,
    /// Overrides the manifest's `bad_data:` policy.
    pub bad_data: Option<BadDataPolicy>,
}

/// Where the mean boat speed `v_avg` of the session's model comes from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpeedOrigin {
    /// The speed (m/s).
    pub mean_mps: f64,
    /// Its source: manifest, default, measured speed channel, the piece's
    /// distance, the export.
    pub source: Provenance,
}

/// An opened session: its crew and recording, for an export also its
/// sections, pieces and where every value came from, and (built once, on
/// first use) its crew model on the averaged stroke.
///
/// Every step of the pipeline is a method: [`Session::analyse`],
/// [`Session::segments`], [`Session::strokes`], [`Session::calibrate`],
/// [`Session::prepare_rigging`] and [`Session::sweep`].
#[derive(Debug, Clone)]
pub struct Session {
    loaded: Origin,
    model: OnceLock<CrewModel>,
}

/// What was read: a manifest's session, or an export's with its file.
#[derive(Debug, Clone)]
enum Origin {
    Manifest(Box<Loaded>),
    Export(Box<ExportSession>),
}

impl Session {
    /// Opens the session at `path` (docs/formats.md), whatever it is.
    ///
    /// # Errors
    /// [`Error::Load`] naming the file and the line and column, field,
    /// section or rower; [`Error::PieceOfManifest`] for a piece of anything
    /// but an export.
    pub fn open(path: &Path, options: &OpenOptions) -> Result<Session, Error> {
        let load = |e| Error::Load(Box::new(e));
        if ExportSession::detect(path) {
            let export_options =
                ExportOptions { piece: options.piece, whole_recording: options.whole_recording, bad_data: options.bad_data };
            let export = ExportSession::load(path, &export_options).map_err(load)?;
            return Ok(Session::of(Origin::Export(Box::new(export))));
        }
        if options.piece.is_some() {
            return Err(Error::PieceOfManifest { path: path.to_owned() });
        }
        let mut manifest = Manifest::load(path).map_err(load)?;
        if let Some(policy) = options.bad_data {
            manifest.bad_data = policy;
        }
        if options.whole_recording {
            manifest.read_options.window_s = None;
        }
        Ok(Session::of(Origin::Manifest(Box::new(Loaded::from_manifest(manifest).map_err(load)?))))
    }

    /// A session loaded by other means (e.g. a synthetic twin in memory).
    pub fn from_loaded(session: Loaded) -> Session {
        Session::of(Origin::Manifest(Box::new(session)))
    }

    fn of(loaded: Origin) -> Session {
        Session { loaded, model: OnceLock::new() }
    }

    /// The crew, constants and recording as loaded.
    pub fn loaded(&self) -> &Loaded {
        match &self.loaded {
            Origin::Manifest(s) => s,
            Origin::Export(e) => &e.session,
        }
    }

    /// The export's sections, pieces and sources, for a PowerLine CSV export.
    pub fn export(&self) -> Option<&ExportSession> {
        match &self.loaded {
            Origin::Manifest(_) => None,
            Origin::Export(e) => Some(e),
        }
    }

    /// The session's name.
    pub fn name(&self) -> &str {
        &self.loaded().name
    }

    /// The crew.
    pub fn crew(&self) -> &Crew {
        &self.loaded().crew
    }

    /// The manifest's path (the export's, when there is no manifest).
    pub fn path(&self) -> &Path {
        &self.loaded().manifest_path
    }

    /// The files the session was read from, which no output may overwrite.
    pub fn inputs(&self) -> Vec<PathBuf> {
        vec![self.loaded().manifest_path.clone(), self.loaded().data_path.clone()]
    }

    /// The files the session at `path` is read from (its manifest and the
    /// data file it names), from the manifest alone: what a command checks
    /// its outputs against before the work starts. A file that is not a
    /// readable manifest (an export, or a broken one) is its own only input;
    /// [`Session::inputs`] of the opened session is the complete list.
    pub fn inputs_of(path: &Path) -> Vec<PathBuf> {
        let mut inputs = vec![path.to_owned()];
        if !ExportSession::detect(path) {
            if let Ok(manifest) = Manifest::load(path) {
                inputs.push(manifest.data_path);
            }
        }
        inputs
    }

    /// The crew model on the averaged stroke with the default signal chain
    /// (docs/model.md §2): built on first use, then kept.
    ///
    /// # Errors
    /// [`Error::Analyse`] naming the session (too few strokes, a channel missing…).
    pub fn model(&self) -> Result<&CrewModel, Error> {
        if let Some(model) = self.model.get() {
            return Ok(model);
        }
        let model = self.model_with(&ProcessSettings::default())?;
        Ok(self.model.get_or_init(|| model))
    }

    /// The crew model with other signal-chain settings (not kept).
    ///
    /// # Errors
    /// [`Error::Analyse`] naming the session.
    pub fn model_with(&self, settings: &ProcessSettings) -> Result<CrewModel, Error> {
        crate::model_with(self.loaded(), settings)
    }

    /// The model constants in use.
    pub fn constants(&self) -> &ModelConstants {
        &self.loaded().constants
    }

    /// Where the mean boat speed `v_avg` comes from before the analysis (a
    /// calibrated speed channel may still replace a default: the
    /// analysis' `v_avg_source` says).
    pub fn speed(&self) -> SpeedOrigin {
        SpeedOrigin { mean_mps: self.constants().v_avg, source: self.constants().v_avg_source }
    }

    /// Every value that was assumed rather than read, once, under the
    /// manifest field that would give it (docs/cli.md, "Assumed values"):
    /// the session crate's own list, as `analyze --json` writes it.
    pub fn assumed(&self) -> &[Assumed] {
        &self.loaded().assumed
    }
}
