//! Everything the commands write goes through here: JSON, tables, CSV
//! streams, figures and report pages, to a file or standard output.
//!
//! The rules (docs/cli.md, "Outputs"):
//!
//! * **A file is complete or absent.** It is written to a temporary file in
//!   the target's folder and renamed over the target at the end
//!   ([`AtomicFile`]); an error or an interrupt (Ctrl-C: [`install_interrupt_handler`])
//!   removes the temporary file, so nothing that looks finished is left.
//! * **Every write error is an error** (exit 1), also on standard output
//!   (`--json - > /dev/full`), except a closed pipe (`rowdyn … | head`),
//!   which ends the output quietly.
//! * **No input is overwritten**: [`refuse_inputs`] compares an output with
//!   the run's inputs (manifest, data file, sweep file) by identity.
//! * **Nothing non-finite is written**: JSON is checked by
//!   [`crate::finite::check_finite`], figures by [`check_svg`], before a byte goes out.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;

use anyhow::Context;
use serde::Serialize;

/// `println!` for results: a closed standard output (`rowdyn … | head`)
/// ends the output quietly; any other write error is remembered and turns
/// the command's exit status into 1 ([`finish_stdout`]).
macro_rules! say {
    () => {{
        $crate::output::stdout_line(format_args!(""));
    }};
    ($($arg:tt)*) => {{
        $crate::output::stdout_line(format_args!($($arg)*));
    }};
}
pub(crate) use say;

/// `eprintln!` for notes and progress lines: a failing standard error
/// (`2>/dev/full`) must not panic the run; the result still counts.
macro_rules! note {
    ($($arg:tt)*) => {{
        $crate::output::stderr_line(format_args!($($arg)*));
    }};
}
pub(crate) use note;

/// A usage error found after parsing (conflicting flags): exit status 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// The first error writing to standard output, other than a broken pipe.
static STDOUT_ERROR: Mutex<Option<String>> = Mutex::new(None);
/// Standard output was closed by the reader: stop writing to it.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// The text width of this run's summaries: [`TEXT_WIDTH`] unless `--wide`.
static WIDE: AtomicBool = AtomicBool::new(false);

/// Columns a text summary keeps to: tables are split into seat
/// blocks to fit ([`rowdyn::text::TextTable`]), prose is wrapped at spaces.
pub const TEXT_WIDTH: usize = rowdyn::text::TEXT_WIDTH;

/// `--wide`: every table on one line per row, nothing wrapped.
pub fn set_wide(wide: bool) {
    WIDE.store(wide, Ordering::Relaxed);
}

/// The width to keep to, `None` under `--wide`.
pub fn text_width() -> Option<usize> {
    (!WIDE.load(Ordering::Relaxed)).then_some(TEXT_WIDTH)
}

/// Writes one line to standard output (the `say!` macro), wrapped to
/// [`text_width`].
pub fn stdout_line(args: std::fmt::Arguments<'_>) {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return;
    }
    let text = fit_line(&args.to_string());
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|()| out.write_all(b"\n")) {
        note_stdout_error(&e);
    }
}

/// Writes one line to standard error (the `note!` macro), wrapped to
/// [`text_width`]; a failing standard error is ignored.
pub fn stderr_line(args: std::fmt::Arguments<'_>) {
    let text = fit_line(&args.to_string());
    let _ = writeln!(std::io::stderr(), "{text}");
}

/// A line of text as it is printed: [`rowdyn::text::fit_line`] at [`text_width`].
pub fn fit_line(text: &str) -> String {
    rowdyn::text::fit_line(text, text_width())
}

/// Lines of a summary on standard output, each as `say!` writes it.
pub fn say_lines(lines: &[String]) {
    for line in lines {
        say!("{line}");
    }
}

/// Lines of a summary on standard error, each as `note!` writes it.
pub fn note_lines(lines: &[String]) {
    for line in lines {
        note!("{line}");
    }
}

fn note_stdout_error(e: &std::io::Error) {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        STDOUT_CLOSED.store(true, Ordering::Relaxed);
        return;
    }
    if let Ok(mut slot) = STDOUT_ERROR.lock() {
        slot.get_or_insert_with(|| e.to_string());
    }
}

/// Writes `bytes` to standard output, remembering an error like [`stdout_line`].
pub fn stdout_bytes(bytes: &[u8]) {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return;
    }
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(bytes) {
        note_stdout_error(&e);
    }
}

/// Flushes standard output and reports the first write error of the run.
///
/// # Errors
///
/// `cannot write to standard output: …` for any error but a broken pipe.
pub fn finish_stdout() -> anyhow::Result<()> {
    if !STDOUT_CLOSED.load(Ordering::Relaxed) {
        if let Err(e) = std::io::stdout().flush() {
            note_stdout_error(&e);
        }
    }
    match STDOUT_ERROR.lock().ok().and_then(|mut slot| slot.take()) {
        Some(e) => anyhow::bail!("cannot write to standard output: {e}"),
        None => Ok(()),
    }
}

/// Temporary files being written, removed by the interrupt handler.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static COUNTER: AtomicU64 = AtomicU64::new(0);
/// Folders another crate writes into by the same rule (`rowdyn synth`'s
/// twin): their temporary files of this process are removed on an interrupt.
static WATCHED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// The files this run reads, which no output may replace ([`protect_inputs`]).
static INPUTS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// The exit status of a run stopped by Ctrl-C, SIGTERM or SIGHUP: 130
/// (128 + SIGINT, as shells report Ctrl-C; the handler cannot tell the
/// three apart). The output it was writing is not there: see [`install_interrupt_handler`].
pub const INTERRUPTED_EXIT: i32 = 130;

/// Installs the handler of Ctrl-C (SIGINT), SIGTERM and SIGHUP: remove every
/// temporary file, print one line that says the output is incomplete, exit
/// with [`INTERRUPTED_EXIT`]. The list of temporary files stays locked
/// until the exit, so no new one can be started meanwhile. An output
/// written in place (standard output, a FIFO, a device) cannot be taken
/// back: the line and the exit status say it is incomplete.
pub fn install_interrupt_handler() {
    let _ = ctrlc::set_handler(|| {
        let pending = PENDING.lock();
        if let Ok(pending) = &pending {
            for path in pending.iter() {
                let _ = std::fs::remove_file(path);
            }
        }
        if let Ok(watched) = WATCHED.lock() {
            watched.iter().for_each(|dir| remove_temporaries(dir));
        }
        let _ = writeln!(
            std::io::stderr(),
            "rowdyn: interrupted (Ctrl-C, SIGTERM or SIGHUP): the output is incomplete; no temporary file was left, and no file that looks complete"
        );
        std::process::exit(INTERRUPTED_EXIT);
    });
}

/// Watches `dir`, which another crate writes into by the output rule
/// (temporary names `.NAME.rowdyn-PID-N.tmp`): an interrupt removes this
/// process's temporary files there.
pub fn watch_folder(dir: &Path) {
    if let Ok(mut watched) = WATCHED.lock() {
        watched.push(dir.to_owned());
    }
}

/// Whether `name` is a temporary file of process `pid` by the output rule.
fn is_temporary_of(name: &str, pid: u32) -> bool {
    name.starts_with('.') && name.ends_with(".tmp") && name.contains(&format!(".rowdyn-{pid}-"))
}

fn remove_temporaries(dir: &Path) {
    let pid = std::process::id();
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        if entry.file_name().to_str().is_some_and(|n| is_temporary_of(n, pid)) {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Adds `paths` to the run's inputs: from now on [`AtomicFile::create`]
/// (every file output) refuses to write over any of them, whatever path
/// names them. Commands also check their flags before the work starts
/// ([`refuse_inputs`], naming the flag); this is the rule for every other
/// file a command writes (figures, report pages).
pub fn protect_inputs(paths: &[PathBuf]) {
    if let Ok(mut inputs) = INPUTS.lock() {
        for path in paths {
            if !inputs.contains(path) {
                inputs.push(path.clone());
            }
        }
    }
}

/// An error when `target` is one of the run's protected inputs.
fn refuse_protected(target: &Path) -> anyhow::Result<()> {
    let inputs = INPUTS.lock().map(|i| i.clone()).unwrap_or_default();
    refuse_inputs(target, "output", &inputs)
}

/// An output file. A regular file (or a new one) is written under a
/// temporary name in its target's folder and renamed over the target by
/// [`AtomicFile::commit`]; dropped uncommitted, the temporary file is removed.
/// Anything else that exists — a device such as `/dev/null`, a FIFO, or a
/// link to one — is written in place: renaming over it would replace the
/// device with a regular file (as root, the machine's `/dev/null`). `-` is
/// standard output.
pub struct AtomicFile {
    target: PathBuf,
    /// The temporary file, when the target is written by rename.
    temp: Option<PathBuf>,
    writer: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Opens the output for `target`: a temporary file next to a regular
    /// target, the target itself when it is a device or FIFO, standard output for `-`.
    ///
    /// # Errors
    ///
    /// The folder does not exist or is not writable, or `target` is a folder.
    pub fn create(target: &Path) -> anyhow::Result<AtomicFile> {
        if target.is_dir() {
            anyhow::bail!("{}: is a folder, not a file", target.display());
        }
        refuse_protected(target)?;
        if let Some(file) = in_place(target)? {
            return Ok(AtomicFile { target: target.to_owned(), temp: None, writer: Some(BufWriter::with_capacity(1 << 20, file)) });
        }
        let folder = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
            _ => PathBuf::from("."),
        };
        let name = target.file_name().map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
        let temp = folder.join(format!(".{name}.rowdyn-{}-{}.tmp", std::process::id(), COUNTER.fetch_add(1, Ordering::Relaxed)));
        if let Ok(mut pending) = PENDING.lock() {
            pending.push(temp.clone());
        }
        let file = match File::create(&temp) {
            Ok(f) => f,
            Err(e) => {
                forget(&temp);
                return Err(anyhow::Error::new(e).context(format!("{}: cannot create", target.display())));
            }
        };
        Ok(AtomicFile { target: target.to_owned(), temp: Some(temp), writer: Some(BufWriter::with_capacity(1 << 20, file)) })
    }

    /// The writer of the output.
    #[allow(clippy::expect_used)]
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        // `commit` takes `self`: until then the writer is there.
        self.writer.as_mut().expect("the writer lives until commit")
    }

    /// Flushes the output; a regular file is synced and renamed over the target.
    ///
    /// # Errors
    ///
    /// Any write, sync or rename error, naming the target.
    pub fn commit(mut self) -> anyhow::Result<()> {
        let what = || format!("{}: cannot write", self.target.display());
        let writer = self.writer.take();
        let Some(temp) = self.temp.take() else {
            if let Some(mut writer) = writer {
                writer.flush().with_context(what)?;
            }
            return Ok(());
        };
        let result = (|| {
            if let Some(writer) = writer {
                let file = writer.into_inner().map_err(|e| anyhow::Error::new(e.into_error())).with_context(what)?;
                file.sync_all().with_context(what)?;
            }
            std::fs::rename(&temp, &self.target).with_context(what)
        })();
        if result.is_err() {
            let _ = std::fs::remove_file(&temp);
        }
        forget(&temp);
        result
    }
}

/// The file to write in place for `target`, if it is standard output (`-`)
/// or an existing non-regular file (device, FIFO, or a link to one).
fn in_place(target: &Path) -> anyhow::Result<Option<File>> {
    if target.as_os_str() == "-" {
        #[cfg(unix)]
        {
            use std::os::fd::AsFd as _;
            let fd = std::io::stdout().as_fd().try_clone_to_owned().context("cannot write to standard output")?;
            return Ok(Some(File::from(fd)));
        }
    }
    match std::fs::metadata(target) {
        Ok(meta) if !meta.is_file() => {
            let file = std::fs::OpenOptions::new()
                .write(true)
                .open(target)
                .with_context(|| format!("{}: cannot open for writing", target.display()))?;
            Ok(Some(file))
        }
        _ => Ok(None),
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        drop(self.writer.take());
        if let Some(temp) = self.temp.take() {
            let _ = std::fs::remove_file(&temp);
            forget(&temp);
        }
    }
}

fn forget(temp: &Path) {
    if let Ok(mut pending) = PENDING.lock() {
        pending.retain(|p| p != temp);
    }
}

/// Writes `bytes` to `target` through an [`AtomicFile`].
///
/// # Errors
///
/// Any error creating, writing or renaming, naming the target.
pub fn write_file(target: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let mut file = AtomicFile::create(target)?;
    file.writer().write_all(bytes).with_context(|| format!("{}: cannot write", target.display()))?;
    file.commit()
}

/// Writes `value` as pretty JSON to `target` (`-` = stdout), after checking
/// that it holds no non-finite number.
///
/// # Errors
///
/// A non-finite number (naming its key), or any write error.
pub fn write_json<T: Serialize>(value: &T, target: &Path) -> anyhow::Result<()> {
    crate::finite::check_finite(value)?;
    let text = serde_json::to_string_pretty(value).context("cannot encode the result as JSON")?;
    if target.as_os_str() == "-" {
        stdout_bytes(text.as_bytes());
        stdout_bytes(b"\n");
        finish_stdout()
    } else {
        write_file(target, (text + "\n").as_bytes())
    }
}

/// Refuses to write `output` when it is one of `inputs` (by identity: the
/// same file through any path, link or hard link).
///
/// # Errors
///
/// `refusing to overwrite …, an input of this run`.
pub fn refuse_inputs(output: &Path, flag: &str, inputs: &[PathBuf]) -> anyhow::Result<()> {
    if output.as_os_str() == "-" {
        return Ok(());
    }
    for input in inputs {
        if same_file(output, input) {
            return Err(UsageError(format!(
                "{flag} {}: refusing to overwrite {}, an input of this run",
                output.display(),
                input.display()
            ))
            .into());
        }
    }
    Ok(())
}

/// Whether `a` and `b` name the same existing file.
pub fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(ma), Ok(mb)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return ma.dev() == mb.dev() && ma.ino() == mb.ino();
        }
        false
    }
    #[cfg(not(unix))]
    {
        matches!((std::fs::canonicalize(a), std::fs::canonicalize(b)), (Ok(x), Ok(y)) if x == y)
    }
}

/// Refuses an SVG that shows a non-finite number (`NaN`, `inf` as a word):
/// the report's own check ([`rowdyn_report::check_finite_text`]).
///
/// # Errors
///
/// Names the figure.
pub fn check_svg(name: &str, svg: &str) -> anyhow::Result<()> {
    Ok(rowdyn_report::check_finite_text(name, svg)?)
}

/// A [`rowdyn::Table`] as text ([`rowdyn::text::table_lines`]).
pub fn print_table(table: &rowdyn::Table) {
    say_lines(&rowdyn::text::table_lines(table));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_uncommitted_file_leaves_nothing() {
        let dir = std::env::temp_dir().join(format!("rowdyn-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let target = dir.join("out.csv");
        {
            let mut f = AtomicFile::create(&target).expect("create");
            f.writer().write_all(b"a,b\n").expect("write");
        }
        assert!(!target.exists());
        assert_eq!(std::fs::read_dir(&dir).map(|d| d.count()).unwrap_or(99), 0, "no temporary file left");
        write_file(&target, b"x\n").expect("write");
        assert_eq!(std::fs::read(&target).ok(), Some(b"x\n".to_vec()));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    #[cfg(unix)]
    fn a_device_is_written_in_place_not_replaced() {
        // Through a link in a folder of its own: were the device replaced
        // by rename, only the link would go, never the machine's /dev/null.
        let dir = std::env::temp_dir().join(format!("rowdyn-device-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let link = dir.join("null");
        let _ = std::fs::remove_file(&link);
        std::os::unix::fs::symlink("/dev/null", &link).expect("link");
        write_file(&link, b"discarded\n").expect("write through the link");
        let mut f = AtomicFile::create(&link).expect("open");
        f.writer().write_all(b"x").expect("write");
        f.commit().expect("commit");
        let kept = std::fs::symlink_metadata(&link).is_ok_and(|m| m.file_type().is_symlink());
        assert!(kept, "the link to the device was replaced by a file");
        assert_eq!(std::fs::read_dir(&dir).map(|d| d.count()).unwrap_or(99), 1, "no temporary file left");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn temporary_names_are_recognised_per_process() {
        let name = ".lw2x_32.csv.rowdyn-4242-0.tmp";
        assert!(is_temporary_of(name, 4242));
        assert!(!is_temporary_of(name, 424));
        assert!(!is_temporary_of("lw2x_32.csv", 4242));
    }

    #[test]
    fn svg_words_are_checked() {
        assert!(check_svg("f", "<text>infeasible</text><path d=\"M 1 2\"/>").is_ok());
        assert!(check_svg("f", "<text>RMSE inf</text>").is_err());
        assert!(check_svg("f", "<path d=\"M NaN 2\"/>").is_err());
    }
}
