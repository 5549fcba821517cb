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

/// Refuses a text (an SVG, the page) that shows a non-finite number: `NaN`
/// or `inf` as a word.
///
/// # Errors
/// [`ReportError::NonFinite`] naming the figure.
pub fn check_finite_text(name: &str, text: &str) -> Result<(), ReportError> {
    let bytes = text.as_bytes();
    for word in ["NaN", "inf"] {
        let mut from = 0;
        while let Some(at) = text[from..].find(word) {
            let start = from + at;
            let end = start + word.len();
            let before = start.checked_sub(1).map(|k| bytes[k]);
            let after = bytes.get(end).copied();
            let letter = |b: Option<u8>| b.is_some_and(|b| b.is_ascii_alphanumeric() || b == b'_');
            if !letter(before) && !letter(after) {
                return Err(ReportError::NonFinite { figure: name.to_owned(), word });
            }
            from = end;
        }
    }
    Ok(())
}
