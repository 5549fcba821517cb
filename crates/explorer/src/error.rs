//! Why an explorer could not be opened.

use std::path::PathBuf;

use rowdyn::rigging::Mode;

/// Why a session cannot be explored.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExplorerError {
    /// The session's file cannot be found.
    #[error("{}: cannot open", .path.display())]
    Open {
        /// The session as given.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// Opening, modelling or calibrating the session.
    #[error(transparent)]
    Facade(#[from] rowdyn::Error),
    /// A rigging mode the explorer must offer cannot be built.
    #[error("{}: the {} rigging model", .path.display(), .mode.name())]
    Mode {
        /// The session.
        path: PathBuf,
        /// The mode.
        mode: Mode,
        /// Why.
        #[source]
        source: Box<rowdyn::Error>,
    },
    /// The session's description cannot be encoded (it always can).
    #[error("encoding the session description")]
    Encode(#[source] serde_json::Error),
}
