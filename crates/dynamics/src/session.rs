//! Session manifests: a crew paired with its recording (FORMAT.md).
//! STUB: owned by the loading helper.

use std::path::{Path, PathBuf};

use rowdyn_signal::Recording;

use crate::{Crew, DynamicsError, ModelConstants};

/// A loaded session: the crew, the resolved model constants and the recording (SI units).
#[derive(Debug, Clone)]
pub struct Session {
    /// The session's name from the manifest.
    pub name: String,
    /// The manifest's path.
    pub manifest_path: PathBuf,
    /// The crew.
    pub crew: Crew,
    /// Model constants, defaults resolved.
    pub constants: ModelConstants,
    /// The recording, windowed if the manifest says so.
    pub recording: Recording,
}

impl Session {
    /// Loads a manifest and the data file it names.
    pub fn load(path: &Path) -> Result<Session, DynamicsError> {
        let _ = path;
        unimplemented!()
    }
}
