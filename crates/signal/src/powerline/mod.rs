//! Reading Peach PowerLine "trace data" exports (docs/formats.md, "Real logger
//! exports: PowerLine trace data").
//!
//! An export has two header rows: channel names (`GateAngle`, `P GateForceX`,
//! `Speed`, …) and the seat each column belongs to (`1`…`8`, `Boat`, or empty
//! for the time column). Cells are separated by commas or tabs (detected
//! from the first header row), a trailing separator may end each line, and
//! time is in milliseconds.
//!
//! Every column becomes a channel under its canonical name (docs/formats.md,
//! "CSV"): `r{seat}_{port|stbd}_{gate_fx|gate_fy|angle|angle_vel}`,
//! `r{seat}_foot_fx`, `r{seat}_foot_fz`, `r{seat}_seat_pos`,
//! `r{seat}_seat_vel`, `boat_accel`, `boat_speed`, `boat_distance`; columns
//! rowdyn does not use are kept too, unconverted, as `boat_roll`,
//! `boat_pitch`, `boat_yaw`, `normalized_time`, `r{seat}_stretcher_rl`, … (the
//! header in snake case). Empty cells of channels nobody asked for are
//! stored as NaN and counted in [`Recording::empty_cells_ignored`].
//!
//! The data rows are walked once, like the canonical CSV reader, with the
//! same exact fast decimal parser (see `read.rs`), generalised to either
//! separator. The header rows become columns in `layout.rs`.

mod layout;

use std::collections::BTreeMap;
use std::path::Path;

use crate::gaps::{fill_nan_runs, GapProblem};
use crate::read::{count_newlines, median_rate, parse_cell, plain_decimal_at, CellProblem};
use crate::{Channel, ChannelRequest, GapPolicy, Recording, Seat, Side, SignalError, SourceColumn, Units, MAX_GAP_SAMPLES};
use layout::{Layout, Owner};

/// How to read a PowerLine trace export.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PowerLineOptions {
    /// Units of the force, angle and length columns (time is always ms;
    /// acceleration m/s², speed m/s, distance m).
    pub units: Units,
    /// The channels the analysis uses. Missing required
    /// ones are errors; empty cells in any of them are errors unless
    /// `gaps: Interpolate`. All other columns are read too but their empty
    /// cells are only counted.
    pub channels: Vec<ChannelRequest>,
    /// Seat (after the single-rower remap) → side, for sweep rowers whose gate
    /// channels carry no `P `/`S ` prefix. An unprefixed gate channel of a
    /// seat not listed here is kept as `r{seat}_gate_fx` etc.
    pub sweep_sides: BTreeMap<Seat, Side>,
    /// The crew is a single rower: when the file holds exactly one seat
    /// number (possibly a sensor number), it is mapped to seat 1.
    pub single_rower: bool,
    /// Sample rate; without it, the inverse of the median time step.
    pub sample_rate_hz: Option<f64>,
    /// Only keep samples with `from ≤ t ≤ to`, on the file's own time axis (s).
    pub window_s: Option<(f64, f64)>,
    /// Empty-cell policy for the used channels.
    pub gaps: GapPolicy,
}

/// Reads a PowerLine trace export into a [`Recording`] in SI units.
///
/// See the module documentation for the layout and channel names. Every
/// problem is an error naming the file and, where it applies, the 1-based
/// line and column: a missing second header row, a seat that is not a
/// number, a channel repeated for one seat, a time axis that does not
/// increase, bad or (in used channels) empty cells, truncated rows.
///
/// # Errors
/// Every problem names the file and, where it applies, line and column: unreadable file, header rows, seats, channels, time axis, cells.
pub fn read_powerline(path: &Path, options: &PowerLineOptions) -> Result<Recording, SignalError> {
    check_options(options)?;
    let data = crate::input::read_input(path, crate::input::InputKind::Data)?;
    parse_powerline(path, &data, options)
}

/// Parses the bytes of a PowerLine trace export as [`read_powerline`] does;
/// `source` only names the file in messages and in [`Recording::source`].
///
/// # Errors
/// As [`read_powerline`], without the I/O.
pub fn parse_powerline(source: &Path, data: &[u8], options: &PowerLineOptions) -> Result<Recording, SignalError> {
    check_options(options)?;
    // UTF-16 (the Windows clipboard export), a byte-order mark, CR-only line
    // ends: one decoder for every reader.
    let decoded = crate::input::decode_file(source, data)?;
    let data: &[u8] = &decoded;
    parse_powerline_at(source, data, options, 1)
}

/// [`parse_powerline`] of a trace embedded in a larger file (the `Periodic`
/// section of a sectioned export), already decoded to UTF-8 with `\n` line
/// ends: `data` starts with the channel-name row, which is line `first_line`
/// of the file, so that every message names the file's own line.
pub(crate) fn parse_powerline_at(
    source: &Path,
    data: &[u8],
    options: &PowerLineOptions,
    first_line: u64,
) -> Result<Recording, SignalError> {
    check_options(options)?;
    let empty = |what: &str| SignalError::Empty { path: source.to_owned(), what: what.to_owned() };

    // Header rows.
    let Some(HeaderRows { sep, names, seat_cells, body }) = header_rows(data) else {
        return Err(empty("no header row"));
    };
    let n_columns = names.len();
    let layout = Layout::resolve(source, &names, &seat_cells, options, first_line)?;

    let body = match body.iter().rposition(|&b| !b.is_ascii_whitespace()) {
        Some(last) => &body[..=last],
        None => return Err(empty("two header rows but no data rows")),
    };

    // The single pass.
    let interpolate = options.gaps == GapPolicy::Interpolate;
    let Scanned { rows: row, mut values, has_gaps, ignored_rows } =
        if sep == b'\t' { scan::<b'\t'>(source, body, &layout, interpolate)? } else { scan::<b','>(source, body, &layout, interpolate)? };
    let columns = &layout.columns;

    // Gaps.
    let mut gap_rows: Vec<Vec<usize>> = vec![Vec::new(); n_columns];
    for k in 0..n_columns {
        if has_gaps[k] {
            gap_rows[k] = fill_gaps(source, &layout, k, &mut values[k])?;
        }
    }

    // Time axis.
    let time_column = layout.time_column;
    // ms → s by one correctly rounded division (`28100` → the double nearest 28.1).
    let time_s: Vec<f64> = std::mem::take(&mut values[time_column]).into_iter().map(|ms| ms / 1e3).collect();
    if let Some(k) = time_s.windows(2).position(|w| w[1] <= w[0]) {
        return Err(SignalError::Malformed {
            path: source.to_owned(),
            line: line_number(first_line, k + 1),
            column_number: time_column + 1,
            problem: format!(
                "time `{}` goes from {} ms to {} ms: it must increase strictly",
                names[time_column],
                (time_s[k] * 1e6).round() / 1e3,
                (time_s[k + 1] * 1e6).round() / 1e3
            ),
        });
    }
    let sample_rate_hz = match options.sample_rate_hz {
        Some(fs) => fs,
        None => median_rate(source, &time_s)?,
    };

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
                        time_s[row - 1]
                    ),
                });
            }
            (start, end)
        }
        None => (0, row),
    };
    let in_window = |rows: &[usize]| rows.partition_point(|&r| r < end) - rows.partition_point(|&r| r < start);
    let mut recording = Recording::new(source, sample_rate_hz, time_s[start..end].to_vec());
    recording.first_row = start;
    recording.header_lines = 2;
    recording.time_in_ms = true;
    recording.time_column = Some(SourceColumn { number: time_column + 1, header: layout.columns[time_column].label.clone() });
    recording.empty_cells_ignored = in_window(&ignored_rows);
    for (k, (mut v, gaps)) in values.into_iter().zip(gap_rows).enumerate() {
        if k == time_column {
            continue;
        }
        v.truncate(end);
        v.drain(..start);
        match columns[k].target {
            Some(channel) => {
                let filled = in_window(&gaps);
                if filled > 0 {
                    recording.gaps_filled.insert(channel, filled);
                }
                recording.columns.insert(channel, SourceColumn { number: k + 1, header: columns[k].label.clone() });
                recording.insert(channel, v)?;
            }
            None => recording.insert_extra(columns[k].channel.clone(), v)?,
        }
    }
    Ok(recording)
}

/// The two header rows of a trace export and the text after them.
struct HeaderRows<'a> {
    sep: u8,
    /// Channel names, trailing empty cells (a trailing separator) removed.
    names: Vec<String>,
    seat_cells: Vec<String>,
    body: &'a [u8],
}

/// Splits decoded text into the channel-name row, the seat row and the
/// data; `None` when the first line is blank.
fn header_rows(data: &[u8]) -> Option<HeaderRows<'_>> {
    let line1_end = data.iter().position(|&b| b == b'\n').unwrap_or(data.len());
    let line1 = &data[..line1_end];
    if line1.iter().all(u8::is_ascii_whitespace) {
        return None;
    }
    let sep = if line1.contains(&b'\t') { b'\t' } else { b',' };
    let rest = data.get(line1_end + 1..).unwrap_or(&[]);
    let line2_end = rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
    let line2 = &rest[..line2_end];
    let body = rest.get(line2_end + 1..).unwrap_or(&[]);
    let mut names: Vec<String> = split(line1, sep).map(clean).collect();
    while names.last().is_some_and(String::is_empty) {
        names.pop();
    }
    let seat_cells: Vec<String> = split(line2, sep).map(clean).collect();
    Some(HeaderRows { sep, names, seat_cells, body })
}

/// One column of a trace export as its two header rows describe it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TraceColumn {
    /// 1-based column number.
    pub number: usize,
    /// The channel name as written (row 1), e.g. `P GateAngle`.
    pub name: String,
    /// The seat number as written in row 2 (`None` for `Boat` and the time column).
    pub seat: Option<usize>,
    /// Whether row 2 says `Boat`.
    pub boat: bool,
    /// The channel rowdyn reads it as; an unprefixed gate channel has no
    /// side here (`r3_gate_fx`), since only a crew says which side a sweep
    /// rower's gate is on. `None` for the time column and the channels
    /// rowdyn has no name for.
    pub channel: Option<Channel>,
    /// The name it is kept under: the canonical one, or the header in
    /// snake case (`normalized_time`, `r3_stretcher_rl`); `time` for the time column.
    pub key: String,
    /// Whether the name is one PowerLine writes (docs/formats.md, "Real
    /// logger exports"), used by rowdyn or not; an unknown name is still
    /// read, unconverted, under [`TraceColumn::key`].
    pub known: bool,
}

/// What the two header rows of a PowerLine trace export say, read without its data.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TraceHeader {
    /// The cell separator, `,` or tab.
    pub separator: char,
    /// 1-based column number of the time column.
    pub time_column: usize,
    /// Every column, in file order.
    pub columns: Vec<TraceColumn>,
}

/// PowerLine channel names that rowdyn reads but does not use, beside those
/// it maps to a channel (docs/formats.md, "Real logger exports").
const KNOWN_UNUSED: [&str; 3] = ["Stretcher RL", "Stretcher TB", "Normalized Time"];

/// Reads the two header rows of a PowerLine trace export (decoded as every
/// reader decodes: UTF-16, a byte-order mark, any line ends) with the same
/// checks as [`parse_powerline`]: a time column, a seat row that is not
/// data, seat numbers, no channel twice for one seat. The columns are named
/// as [`parse_powerline`] with `options` names them (the sweep rowers'
/// sides, a single's seat), but no channel is required: what a crew lacks
/// is for its caller to say.
///
/// # Errors
/// As [`parse_powerline`] for the header rows, naming the file, line and column.
pub fn parse_powerline_header(source: &Path, data: &[u8], options: &PowerLineOptions) -> Result<TraceHeader, SignalError> {
    let decoded = crate::input::decode_file(source, data)?;
    let Some(HeaderRows { sep, names, seat_cells, .. }) = header_rows(&decoded) else {
        return Err(SignalError::Empty { path: source.to_owned(), what: "no header row".to_owned() });
    };
    let naming = PowerLineOptions { channels: Vec::new(), ..options.clone() };
    let layout = Layout::resolve(source, &names, &seat_cells, &naming, 1)?;
    let columns = layout
        .columns
        .iter()
        .zip(&names)
        .enumerate()
        .map(|(k, (c, name))| {
            let base = name.strip_prefix("P ").or_else(|| name.strip_prefix("S ")).map_or(name.as_str(), str::trim);
            TraceColumn {
                number: k + 1,
                name: name.clone(),
                seat: match c.owner {
                    Owner::Seat(s) if !c.is_time => Some(s),
                    _ => None,
                },
                boat: c.owner == Owner::Boat,
                channel: c.target,
                key: c.channel.clone(),
                known: c.is_time || c.target.is_some() || KNOWN_UNUSED.contains(&base),
            }
        })
        .collect();
    Ok(TraceHeader { separator: char::from(sep), time_column: layout.time_column + 1, columns })
}

/// Whether `data` (the start of a file) looks like a PowerLine trace
/// export: its first line holds a `Time` column and at least one channel
/// name PowerLine writes, and its second line is a seat row (seat numbers,
/// `Boat` or empty cells, at least one seat number, none under `Time`), not data.
pub fn is_powerline_trace(data: &[u8]) -> bool {
    let Ok(decoded) = crate::decode_text(data) else { return false };
    let Some(HeaderRows { names, seat_cells, .. }) = header_rows(&decoded) else { return false };
    let Some(time) = names.iter().position(|n| n.eq_ignore_ascii_case("time")) else { return false };
    // The time column has no seat: a number under it is a data row.
    let time = seat_cells.get(time).is_none_or(String::is_empty);
    let channels = names.iter().any(|n| {
        let base = n.strip_prefix("P ").or_else(|| n.strip_prefix("S ")).map_or(n.as_str(), str::trim);
        matches!(base, "GateAngle" | "GateForceX" | "GateForceY" | "GateAngleVel" | "Accel")
    });
    let seat_row = seat_cells.iter().all(|c| c.is_empty() || c.eq_ignore_ascii_case("boat") || c.parse::<usize>().is_ok())
        && seat_cells.iter().any(|c| c.parse::<usize>().is_ok());
    time && channels && seat_row
}

/// What the pass over the data rows produced: one vector per column.
struct Scanned {
    rows: usize,
    values: Vec<Vec<f64>>,
    has_gaps: Vec<bool>,
    /// Row of every empty cell in an unused channel.
    ignored_rows: Vec<usize>,
}

/// The single pass over the data rows, for one separator.
fn scan<const SEP: u8>(source: &Path, body: &[u8], layout: &Layout, interpolate: bool) -> Result<Scanned, SignalError> {
    let n_columns = layout.columns.len();
    let rows_hint = count_newlines(body) + 1;
    let mut values: Vec<Vec<f64>> = (0..n_columns).map(|_| Vec::with_capacity(rows_hint)).collect();
    let factors: Vec<f64> = layout.columns.iter().map(|c| c.factor).collect();
    let mut has_gaps = vec![false; n_columns];
    let mut ignored_rows: Vec<usize> = Vec::new();
    let len = body.len();
    let mut i = 0usize;
    let mut row = 0usize;
    while i < len {
        let line_start = i;
        let mut column = 0usize;
        loop {
            let start = i;
            if column < n_columns {
                if let Some((v, end)) = plain_decimal_at::<SEP>(body, start) {
                    values[column].push(v * factors[column]);
                    i = end;
                } else {
                    let end = cell_end(body, start, SEP);
                    i = end;
                    let c = &layout.columns[column];
                    match parse_cell(&body[start..end]) {
                        Ok(v) => values[column].push(v * c.factor),
                        Err(CellProblem::Empty) if !c.used => {
                            ignored_rows.push(row);
                            values[column].push(f64::NAN);
                        }
                        Err(CellProblem::Empty) if interpolate && !c.is_time => {
                            has_gaps[column] = true;
                            values[column].push(f64::NAN);
                        }
                        Err(problem) => {
                            let cells = split(&body[line_start..line_end(body, line_start)], SEP).count();
                            if cells < n_columns {
                                return Err(truncated(source, layout.first_line, row, cells, n_columns));
                            }
                            return Err(bad_cell(source, layout, row, column, &body[start..end], problem));
                        }
                    }
                }
            } else {
                i = cell_end(body, start, SEP);
                if !body[start..i].iter().all(u8::is_ascii_whitespace) {
                    return Err(SignalError::Malformed {
                        path: source.to_owned(),
                        line: line_number(layout.first_line, row),
                        column_number: column + 1,
                        problem: format!("the row has more cells than the header's {n_columns} channels"),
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
            return Err(truncated(source, layout.first_line, row, column, n_columns));
        }
        row += 1;
    }
    Ok(Scanned { rows: row, values, has_gaps, ignored_rows })
}

fn check_options(options: &PowerLineOptions) -> Result<(), SignalError> {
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

fn split(line: &[u8], sep: u8) -> impl Iterator<Item = &[u8]> {
    line.split(move |&b| b == sep)
}

/// A header cell: trimmed (also of `\r`), surrounding quotes removed.
fn clean(cell: &[u8]) -> String {
    let cell = cell.trim_ascii();
    let cell = cell.strip_prefix(b"\"").and_then(|c| c.strip_suffix(b"\"")).unwrap_or(cell).trim_ascii();
    crate::text::escape_controls(&String::from_utf8_lossy(cell)).into_owned()
}

/// 1-based file line of data row `row`: two header rows from `first_line`.
fn line_number(first_line: u64, row: usize) -> u64 {
    first_line + 2 + row as u64
}

fn line_end(data: &[u8], start: usize) -> usize {
    data[start..].iter().position(|&b| b == b'\n').map_or(data.len(), |p| start + p)
}

#[inline]
fn cell_end(data: &[u8], start: usize, sep: u8) -> usize {
    data[start..].iter().position(|&b| b == sep || b == b'\n').map_or(data.len(), |p| start + p)
}

fn truncated(source: &Path, first_line: u64, row: usize, found: usize, expected: usize) -> SignalError {
    SignalError::TruncatedRow { path: source.to_owned(), line: line_number(first_line, row), found, expected }
}

#[cold]
fn bad_cell(source: &Path, layout: &Layout, row: usize, column: usize, cell: &[u8], problem: CellProblem) -> SignalError {
    let c = &layout.columns[column];
    let problem = match problem {
        CellProblem::Empty if c.is_time => "empty time cell".to_owned(),
        CellProblem::Empty => {
            format!("empty cell in channel `{}`, which the analysis uses (set `gaps: Interpolate` to fill short gaps)", c.channel)
        }
        CellProblem::NotANumber => "`NaN` is not a measured value".to_owned(),
        CellProblem::Infinite => "infinite value".to_owned(),
        CellProblem::Unparsable => "not a number".to_owned(),
    };
    SignalError::BadCell {
        path: source.to_owned(),
        line: line_number(layout.first_line, row),
        column_number: column + 1,
        column: c.label.clone(),
        cell: crate::text::shown(cell.trim_ascii(), 40),
        problem,
    }
}

/// Fills NaN-marked gaps of a used channel linearly; returns the rows filled.
fn fill_gaps(source: &Path, layout: &Layout, column: usize, values: &mut [f64]) -> Result<Vec<usize>, SignalError> {
    let c = &layout.columns[column];
    fill_nan_runs(values).map_err(|gap| {
        let problem = match gap {
            GapProblem::AtEdge { start, .. } => format!(
                "empty cell in channel `{}` at the {} of the file: `gaps: Interpolate` only fills gaps with values on both sides",
                c.channel,
                if start { "start" } else { "end" }
            ),
            GapProblem::TooLong { first, last } => format!(
                "{} empty cells in a row in channel `{}` (lines {}–{}): `gaps: Interpolate` fills at most {MAX_GAP_SAMPLES}",
                last - first + 1,
                c.channel,
                line_number(layout.first_line, first),
                line_number(layout.first_line, last)
            ),
        };
        SignalError::BadCell {
            path: source.to_owned(),
            line: line_number(layout.first_line, gap.row()),
            column_number: column + 1,
            column: c.label.clone(),
            cell: String::new(),
            problem,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::layout::{boat_channel, seat_channel};
    use super::*;

    #[test]
    fn fast_path_agrees_with_std_for_both_separators() {
        for s in ["0", "-0", "5.", ".5", "-55.0000", "4.100000", "28100", "123456789012345", "1e3", "", "-", "1.2.3"] {
            let reference = s.parse::<f64>().ok().map(f64::to_bits);
            for sep in [b',', b'\t'] {
                let mut cell = s.as_bytes().to_vec();
                cell.push(sep);
                let fast = if sep == b',' { plain_decimal_at::<b','>(&cell, 0) } else { plain_decimal_at::<b'\t'>(&cell, 0) };
                let fast = fast.map(|(v, end)| {
                    assert_eq!(end, s.len());
                    v.to_bits()
                });
                if let Some(fast) = fast {
                    assert_eq!(Some(fast), reference, "`{s}`");
                }
            }
        }
        assert!(plain_decimal_at::<b'\t'>(b"1.5,2", 0).is_none(), "a comma does not end a cell of a tab file");
    }

    #[test]
    fn names_map_to_canonical_channels() {
        let seat = |n| Seat::new(n).expect("a seat");
        let mut options = PowerLineOptions::default();
        options.sweep_sides.insert(seat(2), Side::Port);
        let name = |seat, n: &str| seat_channel(seat, n, &options).0;
        assert_eq!(name(seat(1), "P GateAngle"), "r1_port_angle");
        assert_eq!(name(seat(1), "S GateForceY"), "r1_stbd_gate_fy");
        assert_eq!(name(seat(2), "GateAngleVel"), "r2_port_angle_vel");
        assert_eq!(name(seat(3), "GateForceX"), "r3_gate_fx");
        assert_eq!(name(seat(2), "Stretcher Z"), "r2_foot_fz");
        assert_eq!(seat_channel(seat(2), "Stretcher RL", &options), ("r2_stretcher_rl".to_owned(), None));
        assert_eq!(boat_channel("Roll Angle"), ("boat_roll".to_owned(), Some(Channel::BOAT_ROLL)));
        assert_eq!(boat_channel("Normalized Time"), ("normalized_time".to_owned(), None));
    }
}
