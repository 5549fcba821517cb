//! Bounded reading of input files (docs/formats.md, "Input size limits").
//!
//! Every file rowdyn reads — a recording, a PowerLine export, a manifest, a
//! sweep or twin file — is read whole into memory, and the parsed channels
//! take about twice the file's size again. Reading must therefore stop at a
//! stated size rather than when memory runs out: `data: /dev/zero`, a
//! manifest given as `/dev/urandom` or a named pipe would otherwise be read
//! forever. So an input must be a regular file (a symbolic link to one is
//! followed), no larger than its kind's cap; the cap is also enforced while
//! reading, for a file that grows (or a `/proc` file that reports size 0).
//!
//! The caps are [`DEFAULT_MAX_DATA_MB`] and [`DEFAULT_MAX_TEXT_MB`] MiB,
//! set for every front end (command line, Python, explorer) by the
//! environment variables [`MAX_DATA_MB_VAR`] and [`MAX_TEXT_MB_VAR`].

use std::io::Read as _;
use std::path::Path;

use crate::SignalError;

/// The default cap on a data file (a recording or PowerLine export), MiB:
/// two hours of an eight at 100 Hz with every channel is about 300 MiB.
pub const DEFAULT_MAX_DATA_MB: u64 = 1024;

/// The default cap on a manifest, sweep or twin file, MiB (the shipped ones are a few KiB).
pub const DEFAULT_MAX_TEXT_MB: u64 = 16;

/// The environment variable that sets the data-file cap (MiB, a positive whole number).
pub const MAX_DATA_MB_VAR: &str = "ROWDYN_MAX_DATA_MB";

/// The environment variable that sets the manifest-file cap (MiB, a positive whole number).
pub const MAX_TEXT_MB_VAR: &str = "ROWDYN_MAX_TEXT_MB";

/// What an input file is, for its cap and its messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    /// A recording or a PowerLine export.
    Data,
    /// A manifest, sweep file or twin crew (RON).
    Text,
}

impl InputKind {
    fn variable(self) -> &'static str {
        match self {
            InputKind::Data => MAX_DATA_MB_VAR,
            InputKind::Text => MAX_TEXT_MB_VAR,
        }
    }

    fn default_mb(self) -> u64 {
        match self {
            InputKind::Data => DEFAULT_MAX_DATA_MB,
            InputKind::Text => DEFAULT_MAX_TEXT_MB,
        }
    }

    fn name(self) -> &'static str {
        match self {
            InputKind::Data => "a data file",
            InputKind::Text => "a manifest (RON) file",
        }
    }

    /// The cap in bytes: the environment variable's value in MiB, or the default.
    ///
    /// # Errors
    /// [`SignalError::InvalidSetting`] when the variable is set but not a positive whole number.
    pub fn max_bytes(self) -> Result<u64, SignalError> {
        let variable = self.variable();
        let mb = match std::env::var(variable) {
            Err(_) => self.default_mb(),
            Ok(text) => match text.trim().parse::<u64>() {
                Ok(mb) if mb > 0 => mb,
                _ => {
                    return Err(SignalError::InvalidSetting {
                        name: variable.to_owned(),
                        value: format!("{text:?}"),
                        limit: "must be a positive whole number of MiB".to_owned(),
                    })
                }
            },
        };
        Ok(mb.saturating_mul(1024 * 1024))
    }
}

/// What a path that is not a regular file is, in words; `None` for a regular file.
fn not_regular(file_type: std::fs::FileType) -> Option<&'static str> {
    if file_type.is_file() {
        return None;
    }
    if file_type.is_dir() {
        return Some("a directory");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if file_type.is_char_device() {
            return Some("a character device");
        }
        if file_type.is_block_device() {
            return Some("a block device");
        }
        if file_type.is_fifo() {
            return Some("a named pipe (FIFO)");
        }
        if file_type.is_socket() {
            return Some("a socket");
        }
    }
    Some("not a regular file")
}

/// Checks that `path` is a regular file (links followed) within `kind`'s
/// cap, without opening it (opening a FIFO would wait for a writer).
///
/// # Errors
/// [`SignalError::Io`] when it cannot be inspected, [`SignalError::NotAFile`]
/// for a device, FIFO, socket or directory, [`SignalError::TooLarge`] above the cap.
pub fn check_input(path: &Path, kind: InputKind) -> Result<u64, SignalError> {
    let metadata = std::fs::metadata(path).map_err(|source| SignalError::Io { path: path.to_owned(), source })?;
    if let Some(what) = not_regular(metadata.file_type()) {
        return Err(SignalError::NotAFile { path: path.to_owned(), what, kind: kind.name() });
    }
    let cap = kind.max_bytes()?;
    if metadata.len() > cap {
        return Err(too_large(path, kind, metadata.len(), cap));
    }
    Ok(cap)
}

fn too_large(path: &Path, kind: InputKind, bytes: u64, cap: u64) -> SignalError {
    SignalError::TooLarge { path: path.to_owned(), bytes, cap, kind: kind.name(), variable: kind.variable() }
}

/// Reads the whole of `path`, a regular file no larger than `kind`'s cap.
///
/// # Errors
/// As [`check_input`]; [`SignalError::TooLarge`] also when the file grows
/// past the cap while it is read; [`SignalError::Io`] for a read error.
pub fn read_input(path: &Path, kind: InputKind) -> Result<Vec<u8>, SignalError> {
    let cap = check_input(path, kind)?;
    let io = |source| SignalError::Io { path: path.to_owned(), source };
    let file = std::fs::File::open(path).map_err(io)?;
    let hint = file.metadata().map(|m| m.len()).unwrap_or(0).min(cap);
    let mut data = Vec::with_capacity(usize::try_from(hint).unwrap_or(0));
    // One byte past the cap tells a file that grew from one that fits exactly.
    file.take(cap.saturating_add(1)).read_to_end(&mut data).map_err(io)?;
    if data.len() as u64 > cap {
        return Err(too_large(path, kind, data.len() as u64, cap));
    }
    Ok(data)
}

/// The first `limit` bytes of `path` at most, a regular file (for sniffing a format).
///
/// # Errors
/// As [`check_input`] for the file's type (its size is not checked); [`SignalError::Io`].
pub fn read_head(path: &Path, limit: u64) -> Result<Vec<u8>, SignalError> {
    let metadata = std::fs::metadata(path).map_err(|source| SignalError::Io { path: path.to_owned(), source })?;
    if let Some(what) = not_regular(metadata.file_type()) {
        return Err(SignalError::NotAFile { path: path.to_owned(), what, kind: InputKind::Data.name() });
    }
    let io = |source| SignalError::Io { path: path.to_owned(), source };
    let file = std::fs::File::open(path).map_err(io)?;
    let mut head = Vec::new();
    file.take(limit).read_to_end(&mut head).map_err(io)?;
    Ok(head)
}

/// [`crate::decode_text`] of the file `source`, its error naming the file: what
/// every reader does first.
///
/// # Errors
/// [`SignalError::Encoding`].
pub(crate) fn decode_file<'a>(source: &Path, bytes: &'a [u8]) -> Result<std::borrow::Cow<'a, [u8]>, SignalError> {
    crate::decode_text(bytes).map_err(|error| SignalError::Encoding { path: source.to_owned(), source: error })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_and_directories_are_refused_by_name() {
        let dir = std::env::temp_dir();
        match read_input(&dir, InputKind::Data) {
            Err(SignalError::NotAFile { what, .. }) => assert_eq!(what, "a directory"),
            other => panic!("{other:?}"),
        }
        #[cfg(unix)]
        for device in ["/dev/zero", "/dev/urandom"] {
            match read_input(Path::new(device), InputKind::Text) {
                Err(e @ SignalError::NotAFile { .. }) => {
                    assert!(e.to_string().contains("a character device"), "{e}");
                }
                other => panic!("{device}: {other:?}"),
            }
        }
    }

    #[test]
    fn a_file_within_the_cap_is_read_whole() {
        let path = std::env::temp_dir().join(format!("rowdyn-input-{}.txt", std::process::id()));
        std::fs::write(&path, b"time,boat_accel\n0,1\n").expect("write");
        assert_eq!(read_input(&path, InputKind::Data).expect("read"), b"time,boat_accel\n0,1\n");
        assert_eq!(read_head(&path, 4).expect("head"), b"time");
        let _ = std::fs::remove_file(&path);
    }

    #[test]
    fn the_caps_are_stated() {
        let error = too_large(Path::new("big.csv"), InputKind::Data, 3 << 30, 1 << 30);
        let message = error.to_string();
        for part in ["big.csv", "3072.0 MiB", "1024 MiB", MAX_DATA_MB_VAR] {
            assert!(message.contains(part), "{message} lacks {part}");
        }
    }
}
