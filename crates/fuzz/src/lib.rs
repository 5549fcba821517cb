//! # rowdyn-fuzz
//!
//! A seeded mutation fuzzer for the readers (canonical CSV, PowerLine
//! export, RON manifest, sweep file) and for `analyze` as a whole, on stable
//! Rust (no nightly, so no `cargo fuzz`).
//!
//! Inputs are the shipped fixtures, mutated 1–4 times each by byte edits,
//! logger-shaped damage (glitch values such as `1e300` and `3.4e38` in a
//! cell, dropped or repeated rows, constant channels, edited time stamps) and
//! re-encodings (UTF-16 LE/BE with and without a byte-order mark, CRLF,
//! CR-only, a UTF-8 byte-order mark), and sensor faults that look like data
//! (docs/model.md §2.10: a channel frozen or reading 0 for a stretch, scaled
//! ×2.5 or inverted, two columns swapped, one channel copied into another,
//! a channel shifted in time, time stamps that jump back), which the
//! [`Target::Faults`] inputs run through the plausibility screen and the
//! raw-recording fault checks and the `analyze` inputs through the averaged
//! model's ([`rowdyn::dynamics::faults`]). The oracle: no input panics, and every
//! input that is accepted yields only finite numbers (every channel of a
//! recording, every number of an analysis, as [`rowdyn::finite::check_finite`]
//! sees them). Input `k` of seed `s` is reproducible on its own:
//! [`Fuzzer::input`].
//!
//! Run it with `cargo run --release -p rowdyn-fuzz --example fuzz -- --inputs N`;
//! a short run is part of the command line's tests (`crates/cli/tests/fuzz.rs`).
//!
//! ## Example
//!
//! ```
//! use rowdyn_fuzz::{Corpus, Fuzzer, Tally};
//!
//! # let fixtures = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures");
//! let corpus = Corpus::load_with(&fixtures, 20)?;
//! let fuzzer = Fuzzer::new(&corpus, 7).with_analyze_share(0);
//! let mut tally = Tally::default();
//! for k in 0..50 {
//!     let (target, verdict) = fuzzer.run(k);
//!     tally.add(k, target, verdict);
//! }
//! let (inputs, non_finite, crashed) = tally.totals();
//! assert_eq!((inputs, non_finite, crashed), (50, 0, 0));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![deny(missing_docs)]

use std::panic::AssertUnwindSafe;
use std::path::{Path, PathBuf};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rowdyn::dynamics::{Analysis, AnalysisOptions, CrewModel, CrewStroke, ProcessSettings};
use rowdyn::session::Manifest;
use rowdyn::signal::{parse_csv, parse_powerline, screen_recording, BadDataPolicy, Recording};

/// What is fuzzed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// The canonical CSV reader and the plausibility screen.
    Csv,
    /// The PowerLine trace reader and the plausibility screen.
    PowerLine,
    /// A session manifest (RON).
    Manifest,
    /// A sweep file (RON) and its grid.
    SweepFile,
    /// Load → screen → strokes → model → every method, on a whole session.
    Analyze,
    /// A canonical CSV of a whole session with sensor faults: the reader,
    /// the plausibility screen and the raw-recording fault checks under
    /// both bad-data policies.
    Faults,
}

impl Target {
    /// Every target.
    pub const ALL: [Target; 6] = [Target::Csv, Target::PowerLine, Target::Manifest, Target::SweepFile, Target::Analyze, Target::Faults];

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Target::Csv => "csv",
            Target::PowerLine => "powerline",
            Target::Manifest => "manifest",
            Target::SweepFile => "sweep-file",
            Target::Analyze => "analyze",
            Target::Faults => "faults",
        }
    }
}

/// What one input did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Verdict {
    /// Accepted, every number finite.
    Accepted,
    /// Refused with an error (the normal outcome of bad input).
    Refused,
    /// Accepted, but a number is not finite (a bug), with where.
    NonFinite(String),
    /// Panicked (a bug), with the message.
    Crashed(String),
}

/// The fixtures the inputs are made from.
pub struct Corpus {
    csv: Vec<u8>,
    csv_manifest: String,
    analyze_csv: Vec<u8>,
    powerline: Vec<u8>,
    sweep: String,
    csv_path: PathBuf,
    manifest_path: PathBuf,
    powerline_path: PathBuf,
    /// The two manifests, parsed once.
    csv_parsed: Manifest,
    powerline_parsed: Manifest,
}

/// The first `rows` lines after `header_lines` of `text`.
fn head(text: &str, lines: usize) -> Vec<u8> {
    let mut out = String::new();
    for line in text.lines().take(lines) {
        out.push_str(line);
        out.push('\n');
    }
    out.into_bytes()
}

impl Corpus {
    /// Reads the fixtures from the repository's `fixtures/` folder.
    ///
    /// # Errors
    ///
    /// A fixture cannot be read.
    pub fn load(fixtures: &Path) -> std::io::Result<Corpus> {
        Corpus::load_with(fixtures, 100)
    }

    /// As [`Corpus::load`] with `reader_rows` data rows in the reader seeds
    /// (fewer rows: more inputs per second; the structure is the same).
    ///
    /// # Errors
    ///
    /// A fixture cannot be read.
    pub fn load_with(fixtures: &Path, reader_rows: usize) -> std::io::Result<Corpus> {
        let csv = std::fs::read_to_string(fixtures.join("sessions/lw2x_32/lw2x_32.csv"))?;
        let powerline = std::fs::read_to_string(fixtures.join("sessions/m8+_36_gates/m8__36.txt"))?;
        let csv_manifest = std::fs::read_to_string(fixtures.join("sessions/lw2x_32/lw2x_32.ron"))?;
        let powerline_manifest = std::fs::read_to_string(fixtures.join("sessions/m8+_36_gates/m8__36_powerline.ron"))?;
        let parse = |text: &str| Manifest::parse(Path::new("fuzz/session.ron"), text).map_err(std::io::Error::other);
        Ok(Corpus {
            // Readers: a hundred rows keep an input fast; analyze: 12 s, six strokes.
            csv: head(&csv, reader_rows + 1),
            analyze_csv: head(&csv, 601),
            csv_parsed: parse(&csv_manifest)?,
            powerline_parsed: parse(&powerline_manifest)?,
            csv_manifest,
            powerline: head(&powerline, reader_rows + 2),
            sweep: std::fs::read_to_string(fixtures.join("sweeps/lw2x_grid.ron"))?,
            csv_path: PathBuf::from("fuzz/lw2x_32.csv"),
            manifest_path: PathBuf::from("fuzz/lw2x_32.ron"),
            powerline_path: PathBuf::from("fuzz/m8__36.txt"),
        })
    }
}

/// The fuzzer: a corpus and a seed.
pub struct Fuzzer<'a> {
    corpus: &'a Corpus,
    seed: u64,
    /// Inputs per 1000 that run `analyze` as a whole (default 150).
    analyze_permille: u32,
    /// Inputs per 1000 that run the sensor-fault checks (default 150).
    faults_permille: u32,
}

const SPECIAL: [&str; 24] = [
    "1e300",
    "-1e300",
    "3.4e38",
    "-3.4e38",
    "1e308",
    "2e308",
    "NaN",
    "inf",
    "-inf",
    "-0",
    "0",
    "",
    " ",
    "\0",
    "\r",
    ",",
    "\t",
    "\"",
    "\u{feff}",
    "1e-320",
    "99999999999999999999",
    "-",
    ".",
    "1.5e",
];

impl<'a> Fuzzer<'a> {
    /// A fuzzer over `corpus` with `seed`.
    pub fn new(corpus: &'a Corpus, seed: u64) -> Fuzzer<'a> {
        Fuzzer { corpus, seed, analyze_permille: 150, faults_permille: 150 }
    }

    /// The same fuzzer with `permille` of the inputs running the sensor-fault
    /// checks on a whole session ([`Target::Faults`]).
    pub fn with_faults_share(self, permille: u32) -> Fuzzer<'a> {
        Fuzzer { faults_permille: permille.min(1000), ..self }
    }

    /// The same fuzzer with `permille` of the inputs running `analyze` as a
    /// whole (the rest split over the readers).
    pub fn with_analyze_share(self, permille: u32) -> Fuzzer<'a> {
        Fuzzer { analyze_permille: permille.min(1000), ..self }
    }

    /// The target and bytes of input `k` (reproducible on its own).
    pub fn input(&self, k: u64) -> (Target, Vec<u8>, Option<String>) {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(k);
        // Reader inputs are cheap; a share goes to analyze as a whole.
        let draw = rng.random_range(0..1000);
        let target = if draw < self.analyze_permille {
            Target::Analyze
        } else if draw < self.analyze_permille.saturating_add(self.faults_permille) {
            Target::Faults
        } else {
            match rng.random_range(0..17) {
                0..=6 => Target::Csv,
                7..=11 => Target::PowerLine,
                12..=14 => Target::Manifest,
                _ => Target::SweepFile,
            }
        };
        let c = self.corpus;
        let (mut bytes, manifest) = match target {
            Target::Csv => (c.csv.clone(), None),
            Target::PowerLine => (c.powerline.clone(), None),
            Target::Manifest => (c.csv_manifest.clone().into_bytes(), None),
            Target::SweepFile => (c.sweep.clone().into_bytes(), None),
            Target::Analyze => {
                let manifest = if rng.random_range(0..4) == 0 { mutate_text(&c.csv_manifest, &mut rng) } else { c.csv_manifest.clone() };
                (c.analyze_csv.clone(), Some(manifest))
            }
            Target::Faults => (c.analyze_csv.clone(), None),
        };
        let rounds = rng.random_range(1..=4);
        for _ in 0..rounds {
            // Whole sessions get sensor faults as often as any other damage
            // (always, for the fault checks' own target).
            let fault = match target {
                Target::Faults => rng.random_range(0..4) != 0,
                Target::Analyze => rng.random::<bool>(),
                _ => false,
            };
            if fault {
                channel_fault(&mut bytes, &mut rng);
            } else {
                mutate(&mut bytes, &mut rng, target);
            }
        }
        (target, bytes, manifest)
    }

    /// Runs input `k`.
    pub fn run(&self, k: u64) -> (Target, Verdict) {
        let (target, bytes, manifest) = self.input(k);
        (target, self.judge(target, &bytes, manifest.as_deref()))
    }

    /// Runs one input of `target` under the oracle.
    pub fn judge(&self, target: Target, bytes: &[u8], manifest: Option<&str>) -> Verdict {
        let outcome = std::panic::catch_unwind(AssertUnwindSafe(|| self.exercise(target, bytes, manifest)));
        match outcome {
            Ok(Ok(None)) => Verdict::Accepted,
            Ok(Ok(Some(where_))) => Verdict::NonFinite(where_),
            Ok(Err(())) => Verdict::Refused,
            Err(panic) => Verdict::Crashed(
                panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                    .unwrap_or_default(),
            ),
        }
    }

    /// `Ok(None)`: accepted and finite; `Ok(Some(where))`: a non-finite
    /// number; `Err(())`: refused.
    fn exercise(&self, target: Target, bytes: &[u8], manifest: Option<&str>) -> Result<Option<String>, ()> {
        let c = self.corpus;
        match target {
            Target::Csv => {
                let m = &c.csv_parsed;
                let mut rec = parse_csv(&c.csv_path, bytes, &m.read_options).map_err(|_| ())?;
                let used: Vec<rowdyn::signal::Channel> = m.read_options.channels.iter().map(|r| r.channel).collect();
                screen_recording(&mut rec, &used, &m.limits, m.bad_data).map_err(|_| ())?;
                Ok(non_finite_channel(&rec))
            }
            Target::PowerLine => {
                let m = &c.powerline_parsed;
                let options = m.powerline_options();
                let mut rec = parse_powerline(&c.powerline_path, bytes, &options).map_err(|_| ())?;
                let used: Vec<rowdyn::signal::Channel> = m.read_options.channels.iter().map(|r| r.channel).collect();
                screen_recording(&mut rec, &used, &m.limits, m.bad_data).map_err(|_| ())?;
                // Unused channels keep empty cells as NaN by design, and so does the
                // pitch (it only cross-checks the accelerometer bias, its NaNs
                // left out and counted); check the others.
                Ok(used
                    .iter()
                    .filter(|n| **n != rowdyn::signal::Channel::BOAT_PITCH)
                    .find(|n| rec.channel(n).is_ok_and(|v| v.iter().any(|x| !x.is_finite())))
                    .map(|n| n.to_string()))
            }
            Target::Manifest => {
                let text = rowdyn::signal::text::decode_to_string(bytes).map_err(|_| ())?;
                let m = Manifest::parse(&c.manifest_path, &text).map_err(|_| ())?;
                let all = m.crew.rowers.iter().map(|r| r.mass_kg).chain(m.constants.fields().map(|(_, v)| v));
                Ok(all.into_iter().any(|v| !v.is_finite()).then(|| "manifest constants".to_owned()))
            }
            Target::SweepFile => {
                let text = rowdyn::signal::text::decode_to_string(bytes).map_err(|_| ())?;
                let spec: rowdyn::rigging::SweepSpec = rowdyn::session::parse_ron(Path::new("fuzz/sweep.ron"), &text).map_err(|_| ())?;
                let file = rowdyn::rigging::SweepFile { path: PathBuf::from("fuzz/sweep.ron"), session_path: PathBuf::new(), spec };
                let seats: Vec<rowdyn::signal::Seat> = [1, 2].into_iter().filter_map(rowdyn::signal::Seat::new).collect();
                let grid = file.grid(&seats).map_err(|_| ())?;
                let values = grid.axes.iter().flat_map(|a| a.values.iter());
                Ok(values.into_iter().any(|v| !v.is_finite()).then(|| "grid values".to_owned()))
            }
            Target::Analyze => {
                let parsed;
                let m = match manifest {
                    Some(text) if text != c.csv_manifest => {
                        parsed = Manifest::parse(&c.manifest_path, text).map_err(|_| ())?;
                        &parsed
                    }
                    _ => &c.csv_parsed,
                };
                let mut rec = parse_csv(&c.csv_path, bytes, &m.read_options).map_err(|_| ())?;
                let used: Vec<rowdyn::signal::Channel> = m.read_options.channels.iter().map(|r| r.channel).collect();
                screen_recording(&mut rec, &used, &m.limits, m.bad_data).map_err(|_| ())?;
                let stroke = CrewStroke::from_recording(&m.crew, &rec, &ProcessSettings::default()).map_err(|_| ())?;
                let model = CrewModel::from_stroke(&m.crew, &m.constants, stroke).map_err(|_| ())?;
                let faults = rowdyn::dynamics::faults::model_faults(&model);
                if let Err(e) = rowdyn::finite::check_finite(&faults) {
                    return Ok(Some(format!("sensor faults: {e}")));
                }
                let analysis = Analysis::run(&model, &AnalysisOptions::default());
                Ok(rowdyn::finite::check_finite(&analysis).err().map(|e| e.to_string()))
            }
            Target::Faults => {
                let m = &c.csv_parsed;
                let mut rec = parse_csv(&c.csv_path, bytes, &m.read_options).map_err(|_| ())?;
                let used: Vec<rowdyn::signal::Channel> = m.read_options.channels.iter().map(|r| r.channel).collect();
                screen_recording(&mut rec, &used, &m.limits, m.bad_data).map_err(|_| ())?;
                let screen = rowdyn::dynamics::faults::screen_faults;
                // Under `Reject` a fault is an error; under `DropStrokes` its
                // stretch is excluded and the recording must stay finite.
                let rejected = screen(&m.crew, &mut rec.clone(), BadDataPolicy::Reject, "fuzz");
                let report = screen(&m.crew, &mut rec, BadDataPolicy::DropStrokes, "fuzz").map_err(|_| ())?;
                if let Err(e) = rowdyn::finite::check_finite(&report) {
                    return Ok(Some(format!("fault report: {e}")));
                }
                if rejected.is_ok() && !report.excluded.is_empty() {
                    return Ok(Some("a stuck stretch excluded under DropStrokes passed under Reject".to_owned()));
                }
                Ok(non_finite_channel(&rec))
            }
        }
    }
}

fn non_finite_channel(rec: &Recording) -> Option<String> {
    rec.channels().find(|(_, v)| v.iter().any(|x| !x.is_finite())).map(|(n, _)| n.to_string())
}

/// One mutation of a RON text (keeps it text).
fn mutate_text(text: &str, rng: &mut ChaCha8Rng) -> String {
    let mut bytes = text.as_bytes().to_vec();
    mutate(&mut bytes, rng, Target::Manifest);
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Line boundaries `(start, end)` of `bytes` (end excludes the `\n`).
fn lines(bytes: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (k, &b) in bytes.iter().enumerate() {
        if b == b'\n' {
            out.push((start, k));
            start = k + 1;
        }
    }
    if start < bytes.len() {
        out.push((start, bytes.len()));
    }
    out
}

/// The cells `(start, end)` of line `(a, b)`, split at `,` or tab.
fn cells(bytes: &[u8], (a, b): (usize, usize)) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = a;
    for (k, &byte) in bytes.iter().enumerate().take(b).skip(a) {
        if byte == b',' || byte == b'\t' {
            out.push((start, k));
            start = k + 1;
        }
    }
    out.push((start, b));
    out
}

fn special(rng: &mut ChaCha8Rng) -> &'static str {
    SPECIAL[rng.random_range(0..SPECIAL.len())]
}

/// One random mutation of `bytes`: byte-level damage and re-encodings for
/// every target; for the delimited ones also the damage a logger does to
/// rows, columns and time stamps.
fn mutate(bytes: &mut Vec<u8>, rng: &mut ChaCha8Rng, target: Target) {
    let structured = matches!(target, Target::Csv | Target::PowerLine | Target::Analyze);
    let kind = rng.random_range(0..if structured { 16 } else { 9 });
    match kind {
        0..=5 => damage_bytes(bytes, rng, kind),
        6..=8 => reencode(bytes, rng, kind),
        9..=12 => damage_rows(bytes, rng, kind),
        13 | 14 => damage_column(bytes, rng, kind, target),
        _ => damage_time_stamps(bytes, rng),
    }
}

/// A position in `0..len` (0 for an empty text).
fn at(rng: &mut ChaCha8Rng, len: usize) -> usize {
    if len == 0 {
        0
    } else {
        rng.random_range(0..len)
    }
}

/// A bit or byte changed, a special token inserted, bytes dropped,
/// repeated or cut off.
fn damage_bytes(bytes: &mut Vec<u8>, rng: &mut ChaCha8Rng, kind: u32) {
    let len = bytes.len();
    match kind {
        0 if len > 0 => {
            let k = at(rng, len);
            bytes[k] ^= 1 << rng.random_range(0..8);
        }
        1 if len > 0 => {
            let k = at(rng, len);
            bytes[k] = rng.random();
        }
        2 => {
            let k = at(rng, len + 1).min(len);
            let token = special(rng).as_bytes().to_vec();
            bytes.splice(k..k, token);
        }
        3 if len > 0 => {
            let a = at(rng, len);
            let b = (a + rng.random_range(1..64)).min(len);
            bytes.drain(a..b);
        }
        4 if len > 0 => {
            let a = at(rng, len);
            let b = (a + rng.random_range(1..256)).min(len);
            let piece = bytes[a..b].to_vec();
            let k = at(rng, len);
            bytes.splice(k..k, piece);
        }
        5 if len > 0 => {
            let k = at(rng, len);
            bytes.truncate(k);
        }
        _ => {}
    }
}

/// The text as UTF-16 (either byte order, with or without a mark), with
/// CR LF or CR line ends, or behind a UTF-8 byte order mark.
fn reencode(bytes: &mut Vec<u8>, rng: &mut ChaCha8Rng, kind: u32) {
    let len = bytes.len();
    match kind {
        6 => {
            let text = String::from_utf8_lossy(bytes).into_owned();
            let (little, bom) = (rng.random::<bool>(), rng.random::<bool>());
            let mut out = Vec::with_capacity(2 * text.len() + 2);
            if bom {
                out.extend(if little { [0xFF, 0xFE] } else { [0xFE, 0xFF] });
            }
            for u in text.encode_utf16() {
                out.extend(if little { u.to_le_bytes() } else { u.to_be_bytes() });
            }
            *bytes = out;
        }
        7 => {
            let crlf = rng.random::<bool>();
            let mut out = Vec::with_capacity(len + len / 20);
            for &b in bytes.iter() {
                if b == b'\n' {
                    out.extend_from_slice(if crlf { b"\r\n" } else { b"\r" });
                } else {
                    out.push(b);
                }
            }
            *bytes = out;
        }
        8 => {
            bytes.splice(0..0, *b"\xEF\xBB\xBF");
        }
        _ => {}
    }
}

/// A glitch value in a cell, a hole of missing rows, a row repeated.
fn damage_rows(bytes: &mut Vec<u8>, rng: &mut ChaCha8Rng, kind: u32) {
    match kind {
        9 | 10 => {
            // A glitch value in a cell.
            let ls = lines(bytes);
            if ls.len() > 2 {
                let line = ls[rng.random_range(1..ls.len())];
                let cs = cells(bytes, line);
                let (a, b) = cs[rng.random_range(0..cs.len())];
                let token = special(rng).as_bytes().to_vec();
                bytes.splice(a..b, token);
            }
        }
        11 => {
            // Rows missing: a hole.
            let ls = lines(bytes);
            if ls.len() > 10 {
                let first = rng.random_range(2..ls.len() - 1);
                let last = (first + rng.random_range(1..ls.len() / 2)).min(ls.len() - 1);
                let (a, b) = (ls[first].0, ls[last].0);
                bytes.drain(a..b);
            }
        }
        12 => {
            // A row repeated or two rows swapped (time goes backwards).
            let ls = lines(bytes);
            if ls.len() > 4 {
                let (a, b) = ls[rng.random_range(2..ls.len())];
                let mut row = bytes[a..b].to_vec();
                row.push(b'\n');
                let (k, _) = ls[rng.random_range(2..ls.len())];
                bytes.splice(k..k, row);
            }
        }
        _ => {}
    }
}

/// A whole column constant (a dead sensor) or scaled (a unit mix-up).
fn damage_column(bytes: &mut Vec<u8>, rng: &mut ChaCha8Rng, kind: u32, target: Target) {
    let ls = lines(bytes);
    if ls.len() > 3 {
        let columns = cells(bytes, ls[0]).len();
        let column = rng.random_range(0..columns);
        let scale = [0.0, 1000.0, 1e-3, 57.3, -1.0][rng.random_range(0..5)];
        let mut out = Vec::with_capacity(bytes.len());
        for (k, &line) in ls.iter().enumerate() {
            let cs = cells(bytes, line);
            let mut pieces: Vec<Vec<u8>> = cs.iter().map(|&(a, b)| bytes[a..b].to_vec()).collect();
            let data_row = k > 1 || (k == 1 && target != Target::PowerLine);
            if data_row && column < pieces.len() {
                let v = std::str::from_utf8(&pieces[column]).ok().and_then(|s| s.trim().parse::<f64>().ok());
                if let Some(v) = v {
                    pieces[column] = if kind == 13 { b"0".to_vec() } else { format!("{}", v * scale).into_bytes() };
                }
            }
            let sep = if bytes[line.0..line.1].contains(&b'\t') { b'\t' } else { b',' };
            out.extend_from_slice(&pieces.join(&sep));
            out.push(b'\n');
        }
        *bytes = out;
    }
}

/// Time stamps scaled (ms/s confusion) or one stamp nudged.
fn damage_time_stamps(bytes: &mut Vec<u8>, rng: &mut ChaCha8Rng) {
    let ls = lines(bytes);
    if ls.len() > 3 {
        let nudge = rng.random::<bool>();
        let factor = [1000.0, 1e-3, 2.0, 0.5][rng.random_range(0..4)];
        let target_line = rng.random_range(1..ls.len());
        let mut out = Vec::with_capacity(bytes.len());
        for (k, &line) in ls.iter().enumerate() {
            let cs = cells(bytes, line);
            let mut pieces: Vec<Vec<u8>> = cs.iter().map(|&(a, b)| bytes[a..b].to_vec()).collect();
            if k >= 1 && (!nudge || k == target_line) {
                if let Some(v) = std::str::from_utf8(&pieces[0]).ok().and_then(|s| s.trim().parse::<f64>().ok()) {
                    pieces[0] = format!("{}", if nudge { v + 0.013 } else { v * factor }).into_bytes();
                }
            }
            let sep = if bytes[line.0..line.1].contains(&b'\t') { b'\t' } else { b',' };
            out.extend_from_slice(&pieces.join(&sep));
            out.push(b'\n');
        }
        *bytes = out;
    }
}

/// The cells of a delimited text: rows of cells, and the separator.
fn table(bytes: &[u8]) -> (Vec<Vec<Vec<u8>>>, u8) {
    let ls = lines(bytes);
    let sep = match ls.first() {
        Some(&(a, b)) if bytes[a..b].contains(&b'\t') => b'\t',
        _ => b',',
    };
    let rows = ls.iter().map(|&line| cells(bytes, line).iter().map(|&(a, b)| bytes[a..b].to_vec()).collect()).collect();
    (rows, sep)
}

fn untable(rows: &[Vec<Vec<u8>>], sep: u8) -> Vec<u8> {
    let mut out = Vec::new();
    for row in rows {
        out.extend_from_slice(&row.join(&sep));
        out.push(b'\n');
    }
    out
}

fn number(cell: &[u8]) -> Option<f64> {
    std::str::from_utf8(cell).ok().and_then(|s| s.trim().parse::<f64>().ok())
}

/// One sensor fault that looks like data (docs/model.md §2.10), on the data
/// rows of a CSV with a header row: every cell stays a plausible number.
fn channel_fault(bytes: &mut Vec<u8>, rng: &mut ChaCha8Rng) {
    let (mut rows, sep) = table(bytes);
    if rows.len() < 12 {
        return;
    }
    let columns = rows[0].len();
    if columns < 3 {
        return;
    }
    let data = 1..rows.len();
    let n = rows.len() - 1;
    // A data column (not the time), and a stretch of a tenth to a half of the rows.
    let column = rng.random_range(1..columns);
    let start = rng.random_range(1..=n / 2);
    let end = (start + rng.random_range(n / 10..=n / 2)).min(rows.len());
    let kind = rng.random_range(0..7);
    match kind {
        // Frozen at its last value, or reading exactly 0.
        0 | 1 => {
            let held = rows[start - 1].get(column).cloned().unwrap_or_else(|| b"0".to_vec());
            for row in &mut rows[start..end] {
                if let Some(cell) = row.get_mut(column) {
                    *cell = if kind == 0 { held.clone() } else { b"0".to_vec() };
                }
            }
        }
        // A wrong calibration constant, or a sensor wired with the wrong sign.
        2 => {
            let scale = [2.5, 0.4, -1.0, 2.0][rng.random_range(0..4)];
            for row in &mut rows[data] {
                if let Some(v) = row.get(column).and_then(|c| number(c)) {
                    row[column] = format!("{}", v * scale).into_bytes();
                }
            }
        }
        // Two columns swapped (a gate's X and Y), or one copied into another
        // (a `columns` map that sends a channel to another rower's column).
        3 | 4 => {
            let other = rng.random_range(1..columns);
            for row in &mut rows[data] {
                if column < row.len() && other < row.len() {
                    if kind == 3 {
                        row.swap(column, other);
                    } else {
                        row[other] = row[column].clone();
                    }
                }
            }
        }
        // A channel late by a few samples (a gate wired to another seat's logger).
        5 => {
            let lag = rng.random_range(1..=5).min(n - 1);
            let values: Vec<Vec<u8>> = rows[1..].iter().map(|r| r.get(column).cloned().unwrap_or_default()).collect();
            for (k, row) in rows[1..].iter_mut().enumerate() {
                if column < row.len() {
                    row[column] = values[(k + n - lag) % n].clone();
                }
            }
        }
        // Time stamps that jump back part-way (an export spliced from two files).
        _ => {
            let back = [0.5, 2.0, 10.0][rng.random_range(0..3)];
            for row in &mut rows[start..] {
                if let Some(t) = row.first().and_then(|c| number(c)) {
                    row[0] = format!("{:.3}", t - back).into_bytes();
                }
            }
        }
    }
    *bytes = untable(&rows, sep);
}

/// Counts of one run.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Tally {
    /// Per target: (inputs, accepted, refused, non-finite, crashed).
    pub by_target: Vec<(Target, [u64; 5])>,
    /// The first failing inputs: index, target, verdict.
    pub failures: Vec<(u64, Target, Verdict)>,
}

impl Tally {
    /// Adds one verdict.
    pub fn add(&mut self, k: u64, target: Target, verdict: Verdict) {
        if self.by_target.is_empty() {
            self.by_target = Target::ALL.iter().map(|t| (*t, [0; 5])).collect();
        }
        if let Some((_, c)) = self.by_target.iter_mut().find(|(t, _)| *t == target) {
            c[0] += 1;
            match &verdict {
                Verdict::Accepted => c[1] += 1,
                Verdict::Refused => c[2] += 1,
                Verdict::NonFinite(_) => c[3] += 1,
                Verdict::Crashed(_) => c[4] += 1,
            }
        }
        if matches!(verdict, Verdict::NonFinite(_) | Verdict::Crashed(_)) && self.failures.len() < 100 {
            self.failures.push((k, target, verdict));
        }
    }

    /// Adds another tally.
    pub fn merge(&mut self, other: Tally) {
        if self.by_target.is_empty() {
            self.by_target = other.by_target;
        } else {
            for ((_, a), (_, b)) in self.by_target.iter_mut().zip(&other.by_target) {
                for (x, y) in a.iter_mut().zip(b) {
                    *x += y;
                }
            }
        }
        self.failures.extend(other.failures);
        self.failures.truncate(100);
    }

    /// Inputs run, non-finite outputs and crashes in total.
    pub fn totals(&self) -> (u64, u64, u64) {
        self.by_target.iter().fold((0, 0, 0), |(n, f, c), (_, t)| (n + t[0], f + t[3], c + t[4]))
    }
}
