//! Reading canonical CSV data files (docs/formats.md, "CSV").
//!
//! The reader loads the whole file into memory and walks it once, byte by
//! byte, splitting rows at `\n` and cells at `,`. Only the columns a
//! [`ReadOptions`] asks for are parsed; every other cell is skipped (it is only
//! checked for being empty, to count ignored gaps). Values go straight into
//! one preallocated `Vec<f64>` per channel, already converted to SI.
//!
//! Why not the `csv` crate: a canonical file holds nothing but numbers, so
//! quoting never occurs in data rows and a splitter needs no state machine.
//! Measured on a 270 000 × 21 file (40.6 MB, one core, release build; the
//! ignored test `throughput` in `tests/read_csv.rs`): this single pass —
//! splitting *and* parsing — takes ~77 ms (~74 M cells/s), while
//! `csv::Reader::read_byte_record` takes ~52 ms to split the rows alone and
//! ~190 ms with `str::parse`. Most of the gain is parsing plain decimals
//! straight from the buffer (`plain_decimal_cell`, eight bytes at a time:
//! `decimal.rs`) instead of cutting each cell out first and handing it to
//! the general float parser.
//! Headers may be quoted (`"GateForceX P1"`), as spreadsheets write them.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

pub(crate) use crate::decimal::{parse_f64, plain_decimal_at};
use crate::gaps::{fill_nan_runs, GapProblem};
use crate::{Channel, Recording, SignalError, SourceColumn, Units, MAX_GAP_SAMPLES};

/// What to do with empty cells in channels the analysis uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum GapPolicy {
    /// An empty cell is an error naming file, line and column.
    #[default]
    Reject,
    /// Gaps of at most 5 samples are filled linearly and counted.
    Interpolate,
}

/// A channel to read and whether it must be present.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ChannelRequest {
    /// The channel, e.g. `r1_port_gate_fx`.
    pub channel: Channel,
    /// Missing required channels are errors; missing optional ones are skipped.
    pub required: bool,
}

impl ChannelRequest {
    /// A channel that must be in the file.
    pub fn required(channel: Channel) -> ChannelRequest {
        ChannelRequest { channel, required: true }
    }

    /// A channel that is read when the file has it and skipped otherwise.
    pub fn optional(channel: Channel) -> ChannelRequest {
        ChannelRequest { channel, required: false }
    }
}

/// How to read a data file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReadOptions {
    /// Units of the file's columns.
    pub units: Units,
    /// Channel → the file's own header, where it differs from the canonical name.
    pub columns: BTreeMap<Channel, String>,
    /// Channels to read.
    pub channels: Vec<ChannelRequest>,
    /// Sample rate; required when the file has no time column.
    pub sample_rate_hz: Option<f64>,
    /// Only keep samples with `from ≤ t ≤ to` (s).
    pub window_s: Option<(f64, f64)>,
    /// Empty-cell policy.
    pub gaps: GapPolicy,
}

/// Reads a canonical CSV file into a [`Recording`] in SI units.
///
/// The file has one header row; rows are comma separated with `.` as the
/// decimal mark. CRLF line endings, a UTF-8 byte-order mark, whitespace
/// around cells and trailing empty lines are tolerated. Each requested
/// channel is looked up by its canonical name or, where `options.columns`
/// maps it, by the mapped header; columns nobody asked for are not parsed.
///
/// The time axis comes from the `time` column (or the column it is mapped to)
/// when the file has one, in s, and must increase strictly; otherwise sample
/// `k` is at `k / sample_rate_hz`. The sample rate is `options.sample_rate_hz`
/// or, without it, the inverse of the median time step.
///
/// Every problem is an error naming the file and, for a cell, its 1-based
/// line and column and the column's header. Cells are checked in the whole
/// file, also outside `window_s`. With [`GapPolicy::Interpolate`] interior
/// runs of at most [`MAX_GAP_SAMPLES`] empty cells of a channel are filled
/// linearly; `gaps_filled` counts those inside the kept window.
///
/// # Errors
/// An unreadable file, a missing column, a bad or empty cell (file, line, column, header), a truncated row, a time axis that does not increase, a window that keeps nothing.
pub fn read_csv(path: &Path, options: &ReadOptions) -> Result<Recording, SignalError> {
    check_options(options)?;
    let data = crate::input::read_input(path, crate::input::InputKind::Data)?;
    parse_csv(path, &data, options)
}

/// Parses the bytes of a canonical CSV file as [`read_csv`] does; `source`
/// only names the file in messages and in [`Recording::source`].
///
/// # Errors
/// As [`read_csv`], without the I/O.
pub fn parse_csv(source: &Path, data: &[u8], options: &ReadOptions) -> Result<Recording, SignalError> {
    check_options(options)?;
    // UTF-16, a byte-order mark, CR-only line ends: one decoder for every reader.
    let decoded = crate::input::decode_file(source, data)?;
    let data: &[u8] = &decoded;

    // Header row.
    let header_end = data.iter().position(|&b| b == b'\n').unwrap_or(data.len());
    let header_line = &data[..header_end];
    if is_blank(header_line) {
        return Err(SignalError::Empty { path: source.to_owned(), what: "no header row".to_owned() });
    }
    let headers: Vec<String> = header_line.split(|&b| b == b',').map(clean_header).collect();

    // Data rows, without trailing empty lines.
    let body = data.get(header_end + 1..).unwrap_or(&[]);
    let body = match body.iter().rposition(|&b| !b.is_ascii_whitespace()) {
        Some(last) => &body[..=last],
        None => return Err(SignalError::Empty { path: source.to_owned(), what: "a header row but no data rows".to_owned() }),
    };

    let layout = Layout::resolve(source, &headers, options)?;
    let mut parsed = parse_rows(source, &headers, &layout, options.gaps, body)?;
    let rows = parsed.rows;

    // Fill short gaps (only present with `gaps: Interpolate`).
    let mut gap_rows: Vec<Vec<usize>> = vec![Vec::new(); layout.n_channels];
    for (k, target) in layout.targets[..layout.n_channels].iter().enumerate() {
        if parsed.has_gaps[k] {
            gap_rows[k] = fill_gaps(source, &headers, target, &mut parsed.values[k])?;
        }
    }

    // Time axis and sample rate.
    let mut time_s = match layout.time_column {
        Some(column) => {
            let t = parsed.values.pop().unwrap_or_default();
            check_increasing(source, &headers[column], &t)?;
            t
        }
        None => Vec::new(),
    };
    let sample_rate_hz = match options.sample_rate_hz {
        Some(fs) => fs,
        None if layout.time_column.is_some() => median_rate(source, &time_s)?,
        None => {
            return Err(SignalError::Time {
                path: source.to_owned(),
                problem: "the file has no time column (`time`) and no sample rate is given: \
                          set `sample_rate_hz` in the manifest or add a `time` column"
                    .to_owned(),
            })
        }
    };
    if layout.time_column.is_none() {
        time_s = (0..rows).map(|k| k as f64 / sample_rate_hz).collect();
    }

    // Window.
    let (start, end) = match options.window_s {
        Some((from, to)) => {
            let start = time_s.partition_point(|&t| t < from);
            let end = time_s.partition_point(|&t| t <= to);
            if start >= end {
                return Err(SignalError::Time {
                    path: source.to_owned(),
                    problem: format!(
                        "window_s ({from}, {to}) keeps no samples: the recording runs from {} s to {} s",
                        time_s[0],
                        time_s[rows - 1]
                    ),
                });
            }
            (start, end)
        }
        None => (0, rows),
    };
    let keep = |v: &mut Vec<f64>| {
        v.truncate(end);
        v.drain(..start);
    };
    keep(&mut time_s);
    let mut recording = Recording::new(source, sample_rate_hz, time_s);
    recording.first_row = start;
    recording.header_lines = 1;
    recording.time_column = layout.time_column.map(|c| SourceColumn { number: c + 1, header: headers[c].clone() });
    let in_window = |rows: &[usize]| rows.partition_point(|&r| r < end) - rows.partition_point(|&r| r < start);
    recording.empty_cells_ignored = in_window(&parsed.ignored_empty_rows);
    for ((target, mut values), gaps) in layout.targets[..layout.n_channels].iter().zip(parsed.values).zip(gap_rows) {
        keep(&mut values);
        let filled = in_window(&gaps);
        if filled > 0 {
            recording.gaps_filled.insert(target.channel, filled);
        }
        recording.columns.insert(target.channel, SourceColumn { number: target.column + 1, header: headers[target.column].clone() });
        recording.insert(target.channel, values)?;
    }
    Ok(recording)
}

pub(crate) fn check_options(options: &ReadOptions) -> Result<(), SignalError> {
    if let Some(fs) = options.sample_rate_hz {
        if !fs.is_finite() || fs <= 0.0 {
            return Err(SignalError::InvalidSetting {
                name: "sample_rate_hz".to_owned(),
                value: format!("{fs}"),
                limit: "must be a finite number > 0".to_owned(),
            });
        }
    }
    if let Some((from, to)) = options.window_s {
        if !from.is_finite() || !to.is_finite() || from >= to {
            return Err(SignalError::InvalidSetting {
                name: "window_s".to_owned(),
                value: format!("({from}, {to})"),
                limit: "must be two finite times (s) with from < to".to_owned(),
            });
        }
    }
    Ok(())
}

/// One column to parse into one channel.
struct Target {
    /// The channel ([`Channel::TIME`] for the time axis).
    channel: Channel,
    /// 0-based column index in the file.
    column: usize,
    /// Factor to SI.
    factor: f64,
    /// Whether `gaps: Interpolate` may fill this channel (not the time axis).
    fillable: bool,
}

/// Which columns feed which channels.
struct Layout {
    /// The requested channels found in the file, in request order, then the
    /// time axis (if the file has one) last.
    targets: Vec<Target>,
    /// How many of `targets` are channels (the rest is the time axis).
    n_channels: usize,
    /// The time column, 0-based.
    time_column: Option<usize>,
    /// What to do with each parsed column, sorted by column.
    plan: Vec<Slot>,
}

/// One parsed column → one output vector (hot-loop copy of a [`Target`]).
#[derive(Clone, Copy)]
struct Slot {
    column: usize,
    /// Index into `Layout::targets` and the output vectors.
    target: usize,
    factor: f64,
    fillable: bool,
}

impl Layout {
    fn resolve(source: &Path, headers: &[String], options: &ReadOptions) -> Result<Layout, SignalError> {
        let find = |column: &str| -> Result<Option<usize>, SignalError> {
            let mut found = headers.iter().enumerate().filter(|(_, h)| h.as_str() == column).map(|(k, _)| k);
            let first = found.next();
            if let (Some(a), Some(b)) = (first, found.next()) {
                return Err(SignalError::Malformed {
                    path: source.to_owned(),
                    line: 1,
                    column_number: b + 1,
                    problem: format!("the header `{column}` appears twice (columns {} and {})", a + 1, b + 1),
                });
            }
            Ok(first)
        };
        let missing = |column: &str, channel: Channel| SignalError::MissingColumn {
            path: source.to_owned(),
            column: column.to_owned(),
            channel,
            hint: header_hint(headers, column),
        };

        // A channel asked for twice is read once, required if either asks so.
        let mut required: BTreeMap<Channel, bool> = BTreeMap::new();
        for request in &options.channels {
            *required.entry(request.channel).or_insert(false) |= request.required;
        }
        let mut targets: Vec<Target> = Vec::with_capacity(options.channels.len() + 1);
        for request in &options.channels {
            let channel = request.channel;
            if channel == Channel::TIME || targets.iter().any(|t| t.channel == channel) {
                continue;
            }
            let canonical = channel.to_string();
            let column_name = options.columns.get(&channel).map_or(canonical.as_str(), String::as_str);
            match find(column_name)? {
                Some(column) => targets.push(Target { channel, column, factor: options.units.factor(channel.quantity()), fillable: true }),
                None if required[&channel] => return Err(missing(column_name, channel)),
                None => {}
            }
        }
        let n_channels = targets.len();
        // An explicitly mapped time column must exist; the canonical one may be absent.
        let time_column = match options.columns.get(&Channel::TIME) {
            Some(mapped) => Some(find(mapped)?.ok_or_else(|| missing(mapped, Channel::TIME))?),
            None => find("time")?,
        };
        if let Some(column) = time_column {
            targets.push(Target { channel: Channel::TIME, column, factor: 1.0, fillable: false });
        }
        let mut plan: Vec<Slot> =
            targets.iter().enumerate().map(|(k, t)| Slot { column: t.column, target: k, factor: t.factor, fillable: t.fillable }).collect();
        plan.sort_by_key(|s| (s.column, s.target));
        Ok(Layout { targets, n_channels, time_column, plan })
    }
}

/// A few of the file's headers, for a missing-column message.
fn header_hint(headers: &[String], column: &str) -> String {
    const SHOWN: usize = 6;
    let close = headers.iter().find(|h| {
        let squash = |s: &str| s.chars().filter(|c| !c.is_whitespace() && *c != '_').collect::<String>().to_lowercase();
        squash(h) == squash(column)
    });
    let mut hint = String::new();
    if let Some(h) = close {
        hint.push_str(&format!("; did you mean `{h}`?"));
    }
    let shown: Vec<String> = headers.iter().take(SHOWN).map(|h| format!("`{h}`")).collect();
    hint.push_str(&format!("; the header has {} columns: {}", headers.len(), shown.join(", ")));
    if headers.len() > SHOWN {
        hint.push_str(", …");
    }
    hint.push_str(" (map names with `columns` in the manifest)");
    hint
}

/// Data files from this size (bytes) are parsed in two halves at once.
///
/// Rows are independent, so the two halves of a file, split at a line end,
/// parse on two cores into two sets of columns that are then joined: the
/// values, counts and the first error in file order are those of one pass.
/// Below this size the half a core saves (~2 ms for the 620 kB of a 40 s
/// quad) no longer pays for waking a second thread (tens of µs).
const PARALLEL_BYTES: usize = 128 * 1024;

/// Parses every data row of `body`: in one pass, or in two halves on two cores.
fn parse_rows(source: &Path, headers: &[String], layout: &Layout, gaps: GapPolicy, body: &[u8]) -> Result<Parsed, SignalError> {
    let rows_hint = count_newlines(body) + 1;
    let parser = |rows| Parser::new(source, headers, layout, gaps, rows);
    let split = (body.len() >= PARALLEL_BYTES)
        .then(|| memchr::memchr(b'\n', &body[body.len() / 2..]).map(|p| body.len() / 2 + p + 1))
        .flatten()
        .filter(|&at| at < body.len());
    let Some(at) = split else {
        return parser(rows_hint).run(body, 0);
    };
    let (first, second) = body.split_at(at);
    // Every row of the first half ends at one of its line ends.
    let first_rows = count_newlines(first);
    let (a, b) = rayon::join(|| parser(rows_hint).run(first, 0), || parser(rows_hint - first_rows).run(second, first_rows));
    let (mut a, b) = (a?, b?);
    for (column, more) in a.values.iter_mut().zip(b.values) {
        column.extend_from_slice(&more);
    }
    for (gap, more) in a.has_gaps.iter_mut().zip(b.has_gaps) {
        *gap |= more;
    }
    a.ignored_empty_rows.extend(b.ignored_empty_rows);
    a.rows += b.rows;
    Ok(a)
}

/// What the single pass over the data rows produced.
struct Parsed {
    rows: usize,
    /// One vector per plan target (channels in `Layout::targets` order, then time).
    values: Vec<Vec<f64>>,
    /// Whether a channel has NaN-marked gaps to fill.
    has_gaps: Vec<bool>,
    /// Row index of every empty cell in a column nobody asked for.
    ignored_empty_rows: Vec<usize>,
}

struct Parser<'a> {
    source: &'a Path,
    headers: &'a [String],
    layout: &'a Layout,
    gaps: GapPolicy,
    values: Vec<Vec<f64>>,
    has_gaps: Vec<bool>,
    ignored_empty_rows: Vec<usize>,
}

/// Why a cell is not a number.
#[derive(Clone, Copy)]
pub(crate) enum CellProblem {
    Empty,
    NotANumber,
    Infinite,
    Unparsable,
}

impl<'a> Parser<'a> {
    fn new(source: &'a Path, headers: &'a [String], layout: &'a Layout, gaps: GapPolicy, rows_hint: usize) -> Self {
        let n = layout.plan.len();
        Parser {
            source,
            headers,
            layout,
            gaps,
            values: (0..n).map(|_| Vec::with_capacity(rows_hint)).collect(),
            has_gaps: vec![false; n],
            ignored_empty_rows: Vec::new(),
        }
    }

    /// The single pass over the data rows in `body`, the first of them data row `first_row` of the file.
    fn run(mut self, body: &[u8], first_row: usize) -> Result<Parsed, SignalError> {
        let n_columns = self.headers.len();
        let plan = &self.layout.plan;
        let interpolate = self.gaps == GapPolicy::Interpolate;
        let mut i = 0usize;
        let mut row = first_row;
        let len = body.len();
        while i < len {
            let line_start = i;
            let mut column = 0usize;
            let mut next = 0usize; // index into plan
            loop {
                let start = i;
                if next < plan.len() && plan[next].column == column {
                    // Most cells are plain decimals directly followed by their
                    // separator: parse them straight from the buffer, without
                    // finding the cell's end first.
                    let (value, end) = match plain_decimal_cell(body, start) {
                        Some((v, end)) => (Ok(v), end),
                        None => {
                            let end = cell_end(body, start);
                            (parse_cell(&body[start..end]), end)
                        }
                    };
                    i = end;
                    while next < plan.len() && plan[next].column == column {
                        let slot = plan[next];
                        match value {
                            Ok(v) => self.values[slot.target].push(v * slot.factor),
                            Err(CellProblem::Empty) if interpolate && slot.fillable => {
                                self.has_gaps[slot.target] = true;
                                self.values[slot.target].push(f64::NAN);
                            }
                            Err(problem) => return Err(self.cell_error(body, line_start, row, column, &body[start..end], problem)),
                        }
                        next += 1;
                    }
                } else {
                    i = cell_end(body, start);
                    let cell = &body[start..i];
                    if column < n_columns {
                        if is_blank(cell) {
                            self.ignored_empty_rows.push(row);
                        }
                    } else if !is_blank(cell) {
                        return Err(SignalError::Malformed {
                            path: self.source.to_owned(),
                            line: line_number(row),
                            column_number: column + 1,
                            problem: format!(
                                "the row has more cells than the header's {n_columns} columns \
                                 (is `,` used as the decimal mark? it must be `.`)"
                            ),
                        });
                    }
                }
                column += 1;
                if i >= len || body[i] == b'\n' {
                    i += 1;
                    break;
                }
                i += 1;
            }
            if column < n_columns {
                return Err(self.truncated(row, column));
            }
            row += 1;
        }
        Ok(Parsed { rows: row - first_row, values: self.values, has_gaps: self.has_gaps, ignored_empty_rows: self.ignored_empty_rows })
    }

    fn truncated(&self, row: usize, found: usize) -> SignalError {
        SignalError::TruncatedRow { path: self.source.to_owned(), line: line_number(row), found, expected: self.headers.len() }
    }

    /// The error for a bad cell, unless the real problem is a cut-off row.
    #[cold]
    fn cell_error(&self, body: &[u8], line_start: usize, row: usize, column: usize, cell: &[u8], problem: CellProblem) -> SignalError {
        let line_end = body[line_start..].iter().position(|&b| b == b'\n').map_or(body.len(), |p| line_start + p);
        let cells = body[line_start..line_end].split(|&b| b == b',').count();
        if cells < self.headers.len() {
            return self.truncated(row, cells);
        }
        bad_cell(self.source, self.headers, row, column, cell, problem)
    }
}

fn bad_cell(source: &Path, headers: &[String], row: usize, column: usize, cell: &[u8], problem: CellProblem) -> SignalError {
    let problem = match problem {
        CellProblem::Empty => "empty cell".to_owned(),
        CellProblem::NotANumber => "`NaN` is not a measured value".to_owned(),
        CellProblem::Infinite => "infinite value".to_owned(),
        CellProblem::Unparsable => "not a number".to_owned(),
    };
    SignalError::BadCell {
        path: source.to_owned(),
        line: line_number(row),
        column_number: column + 1,
        column: headers[column].clone(),
        cell: shorten(trim(cell)),
        problem,
    }
}

/// 1-based file line of data row `row` (the header is line 1).
fn line_number(row: usize) -> u64 {
    row as u64 + 2
}

/// Parses one numeric cell: trimmed, possibly quoted, finite.
#[inline]
pub(crate) fn parse_cell(cell: &[u8]) -> Result<f64, CellProblem> {
    let cell = trim(cell);
    if cell.is_empty() {
        return Err(CellProblem::Empty);
    }
    match parse_f64(cell) {
        Some(v) if v.is_finite() => Ok(v),
        Some(v) if v.is_nan() => Err(CellProblem::NotANumber),
        Some(_) => Err(CellProblem::Infinite),
        None => match cell.strip_prefix(b"\"").and_then(|c| c.strip_suffix(b"\"")) {
            // A quoted number, as some spreadsheets write.
            Some(inner) => parse_cell(inner),
            None => Err(CellProblem::Unparsable),
        },
    }
}

/// The fast path of [`parse_f64`] straight on the file's buffer: a plain
/// decimal ending at a `,`, a line end or the end of the data (see
/// [`plain_decimal_at`]).
#[inline(always)]
fn plain_decimal_cell(data: &[u8], start: usize) -> Option<(f64, usize)> {
    plain_decimal_at::<b','>(data, start)
}

/// Number of `\n` bytes, to preallocate the channels exactly.
///
/// Counting into a `u8` per 255-byte chunk lets the compiler use byte-wide
/// vector compares and adds; `filter().count()` widens every byte to 64 bits
/// and took a fifth of the parse time.
pub(crate) fn count_newlines(data: &[u8]) -> usize {
    data.chunks(255).map(|chunk| usize::from(chunk.iter().fold(0u8, |n, &b| n + u8::from(b == b'\n')))).sum()
}

/// The position of the `,` or `\n` that ends the cell starting at `start`.
#[inline]
fn cell_end(data: &[u8], start: usize) -> usize {
    data[start..].iter().position(|&b| b == b',' || b == b'\n').map_or(data.len(), |p| start + p)
}

#[inline]
fn trim(cell: &[u8]) -> &[u8] {
    match (cell.first(), cell.last()) {
        (Some(a), Some(b)) if !a.is_ascii_whitespace() && !b.is_ascii_whitespace() => cell,
        _ => cell.trim_ascii(),
    }
}

#[inline]
fn is_blank(cell: &[u8]) -> bool {
    cell.iter().all(u8::is_ascii_whitespace)
}

/// A header cell: trimmed, surrounding quotes removed.
fn clean_header(cell: &[u8]) -> String {
    let cell = cell.trim_ascii();
    let cell = cell.strip_prefix(b"\"").and_then(|c| c.strip_suffix(b"\"")).unwrap_or(cell).trim_ascii();
    crate::text::escape_controls(&String::from_utf8_lossy(cell)).into_owned()
}

/// A cell's text for a message, cut to a readable length, control characters escaped.
fn shorten(cell: &[u8]) -> String {
    crate::text::shown(cell, 40)
}

/// Fills the NaN-marked gaps of one channel linearly; returns the rows filled.
fn fill_gaps(source: &Path, headers: &[String], target: &Target, values: &mut [f64]) -> Result<Vec<usize>, SignalError> {
    fill_nan_runs(values).map_err(|gap| {
        let problem = match gap {
            GapProblem::AtEdge { start, .. } => format!(
                "empty cell at the {} of the file: `gaps: Interpolate` only fills gaps with values on both sides",
                if start { "start" } else { "end" }
            ),
            GapProblem::TooLong { first, last } => format!(
                "{} empty cells in a row (lines {}–{}): `gaps: Interpolate` fills at most {MAX_GAP_SAMPLES}",
                last - first + 1,
                line_number(first),
                line_number(last)
            ),
        };
        SignalError::BadCell {
            path: PathBuf::from(source),
            line: line_number(gap.row()),
            column_number: target.column + 1,
            column: headers[target.column].clone(),
            cell: String::new(),
            problem,
        }
    })
}

/// The time column must increase strictly.
fn check_increasing(source: &Path, header: &str, time_s: &[f64]) -> Result<(), SignalError> {
    if let Some(k) = time_s.windows(2).position(|w| w[1] <= w[0]) {
        return Err(SignalError::Time {
            path: source.to_owned(),
            problem: format!(
                "line {}: time column `{header}` goes from {} to {}: it must increase strictly",
                line_number(k + 1),
                time_s[k],
                time_s[k + 1]
            ),
        });
    }
    Ok(())
}

/// Sample rate from the median time step.
pub(crate) fn median_rate(source: &Path, time_s: &[f64]) -> Result<f64, SignalError> {
    let mut steps: Vec<f64> = time_s.windows(2).map(|w| w[1] - w[0]).collect();
    if steps.is_empty() {
        return Err(SignalError::Time {
            path: source.to_owned(),
            problem: "one data row gives no time step: set `sample_rate_hz` in the manifest".to_owned(),
        });
    }
    let mid = steps.len() / 2;
    let (_, median, _) = steps.select_nth_unstable_by(mid, f64::total_cmp);
    Ok(1.0 / *median)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_parse_with_whitespace_and_quotes() {
        assert!(matches!(parse_cell(b" 1.5\r"), Ok(v) if (v - 1.5).abs() < 1e-15));
        assert!(matches!(parse_cell(b"\"-2e3\""), Ok(v) if (v + 2000.0).abs() < 1e-12));
        assert!(matches!(parse_cell(b"  "), Err(CellProblem::Empty)));
        assert!(matches!(parse_cell(b"NaN"), Err(CellProblem::NotANumber)));
        assert!(matches!(parse_cell(b"-inf"), Err(CellProblem::Infinite)));
        assert!(matches!(parse_cell(b"1,5"), Err(CellProblem::Unparsable)));
        assert!(matches!(parse_cell(b"\xff"), Err(CellProblem::Unparsable)));
    }

    #[test]
    fn newlines_are_counted() {
        let data: Vec<u8> = (0..10_000u32).map(|k| if k % 7 == 0 { b'\n' } else { b'1' }).collect();
        assert_eq!(count_newlines(&data), data.iter().filter(|&&b| b == b'\n').count());
    }

    #[test]
    fn gaps_fill_linearly_in_the_sample_index() {
        let target = Target { channel: Channel::BOAT_ACCEL, column: 0, factor: 1.0, fillable: true };
        let headers = vec!["x".to_owned()];
        let mut v = vec![0.0, f64::NAN, f64::NAN, 3.0];
        let filled = fill_gaps(Path::new("f.csv"), &headers, &target, &mut v).expect("interior gap");
        assert_eq!(filled, vec![1, 2]);
        assert!((v[1] - 1.0).abs() < 1e-15 && (v[2] - 2.0).abs() < 1e-15);
    }
}
