//! What can stop a report.

/// Why a report or a figure could not be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// The facade could not give what the report shows.
    #[error(transparent)]
    Facade(#[from] rowdyn::Error),
    /// A figure or the page would show a non-finite number.
    #[error("figure `{figure}`: refusing to draw a non-finite number (`{word}`); the data behind it are not plausible")]
    NonFinite {
        /// The figure (or `index.html`).
        figure: String,
        /// `NaN` or `inf`.
        word: &'static str,
    },
}
