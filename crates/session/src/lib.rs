//! # rowdyn-session
//!
//! Loading a session: a crew paired with its recording. A session file is
//! a RON manifest (docs/formats.md, "Manifest") naming a canonical CSV or a
//! PowerLine trace export, or a whole PowerLine CSV export of sections with
//! an optional small manifest of what it lacks. This crate owns the file
//! schemas as written ([`mod@file`]), their checked form ([`Manifest`]), the
//! export's resolution with the source of every value ([`ExportSession`],
//! [`Source`]), and the loaded [`Session`]: the recording in SI units,
//! screened for implausible data, the crew and its model constants.
//!
//! It sits between the readers and the model: the channels, units and
//! readers are `rowdyn-signal`'s, the crew, its rigging and the checks of
//! what is physically possible are `rowdyn-dynamics`'. Every error names the
//! file and the line and column, the field, the section or the rower
//! ([`SessionError`]).
//!
//! Data flow: [`Session::load`] → [`Session::crew_model`] (the signal chain
//! and the crew model) → `rowdyn_dynamics::Analysis::run`.
//!
//! ## Example: the shipped double, and a misspelt manifest
//!
//! ```
//! use rowdyn_dynamics::ProcessSettings;
//! use rowdyn_session::{DataFormat, Manifest, Session, SessionError};
//! # let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/sessions/lw2x_32/lw2x_32.ron");
//! // A lightweight double recorded as the canonical CSV.
//! let session = Session::load(&path)?;
//! assert_eq!(session.format, DataFormat::Csv);
//! assert_eq!(session.crew.rowers.len(), 2);
//! assert!(session.recording.time_s.len() > 1000);
//!
//! // The crew model of its averaged stroke, checked for a plausible energy balance.
//! let model = session.crew_model(&ProcessSettings::default())?;
//! assert_eq!(model.rowers.len(), 2);
//!
//! // A misspelt field is named with its line and column.
//! let text = std::fs::read_to_string(&path)?.replacen("inboard_m", "inbord_m", 1);
//! let err = Manifest::parse(&path, &text).unwrap_err();
//! assert!(matches!(err, SessionError::Manifest { .. }) && err.to_string().contains("`inbord_m`"), "{err}");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![deny(missing_docs)]

mod assumed;
mod checks;
mod consistency;
mod defaults;
mod error;
mod export;
pub mod file;
mod manifest;
mod open;
mod ron_file;
mod session;
mod sniff;
mod trace;

pub use assumed::Assumed;
pub use defaults::{class_defaults, ClassDefaults, DEFAULT_COX_KG};
pub use error::SessionError;
pub use export::{ExportOptions, ExportSession, ExportSources, RowerSources, Source, Sourced};
pub use file::DataFormat;
pub use manifest::Manifest;
pub use open::init_manifest;
pub use ron_file::{parse_ron, read_ron_file, ron_options};
pub use session::Session;
pub use sniff::FileKind;
