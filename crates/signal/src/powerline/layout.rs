//! The two header rows of a trace export read into its columns: the
//! channel names (row 1) and the seat of each (row 2), each column under its
//! canonical channel name or, for a channel rowdyn has no name for, its
//! header in snake case; the channels asked for checked against them.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use super::PowerLineOptions;
use crate::read::parse_f64;
use crate::{Channel, ChannelKind, Seat, Side, SignalError};

/// One column of the export.
pub(super) struct Column {
    /// Canonical channel name (`time` for the time column), or the snake-case
    /// name of a channel rowdyn has no name for.
    pub(super) channel: String,
    /// The channel, `None` for the time column and unnamed channels (kept as extras).
    pub(super) target: Option<Channel>,
    /// Header and seat as written, for messages: `GateForceX (seat 2)`.
    pub(super) label: String,
    pub(super) factor: f64,
    /// Asked for in `options.channels` (or the time axis).
    pub(super) used: bool,
    pub(super) is_time: bool,
    /// What the seat row says the column belongs to.
    pub(super) owner: Owner,
}

pub(super) struct Layout {
    pub(super) columns: Vec<Column>,
    pub(super) time_column: usize,
    /// File line of the channel-name row (1 for a trace export of its own).
    pub(super) first_line: u64,
}

/// What row 2 says about a column.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Owner {
    None,
    Boat,
    Seat(usize),
}

impl Layout {
    pub(super) fn resolve(
        source: &Path,
        names: &[String],
        seat_cells: &[String],
        options: &PowerLineOptions,
        first_line: u64,
    ) -> Result<Layout, SignalError> {
        let time_column = names.iter().position(|n| n.eq_ignore_ascii_case("time")).ok_or_else(|| SignalError::MissingColumn {
            path: source.to_owned(),
            column: "Time".to_owned(),
            channel: Channel::TIME,
            hint: format!(
                "; the first header row has {} channels, starting with `{}`",
                names.len(),
                names.first().map_or("", String::as_str)
            ),
        })?;
        let header = Header { source, names, first_line };
        let owners = header.owners(seat_cells, time_column)?;
        let seats: BTreeSet<usize> = owners.iter().filter_map(|o| if let Owner::Seat(s) = o { Some(*s) } else { None }).collect();
        let remap = if options.single_rower && seats.len() == 1 { seats.first().copied() } else { None };

        let used: BTreeSet<Channel> = options.channels.iter().map(|c| c.channel).collect();
        let mut columns: Vec<Column> = Vec::with_capacity(names.len());
        let mut seen: BTreeMap<String, usize> = BTreeMap::new();
        for (k, (name, &owner)) in names.iter().zip(&owners).enumerate() {
            let ((channel, target), label) =
                if k == time_column { (("time".to_owned(), None), name.clone()) } else { header.channel_of(k, owner, remap, options)? };
            if let Some(&first) = seen.get(&channel) {
                let whose = match owner {
                    Owner::Seat(s) => format!("seat {s}"),
                    Owner::Boat => "the boat".to_owned(),
                    Owner::None => "no seat".to_owned(),
                };
                return Err(header.malformed(
                    first_line,
                    k + 1,
                    format!("channel `{name}` appears twice for {whose} (columns {} and {}; both would be `{channel}`)", first + 1, k + 1),
                ));
            }
            seen.insert(channel.clone(), k);
            let is_time = k == time_column;
            // Channels rowdyn has no name for are kept unconverted.
            let factor = target.map_or(1.0, |c| options.units.factor(c.quantity()));
            columns.push(Column {
                used: is_time || target.is_some_and(|c| used.contains(&c)),
                is_time,
                channel,
                target,
                label,
                factor,
                owner,
            });
        }
        check_required(source, options, &seen, &seats, remap.is_some())?;
        Ok(Layout { columns, time_column, first_line })
    }
}

/// The two header rows of a trace: the channel names (row 1, at file line
/// `first_line`) and, read by [`Header::owners`], the seat of each (row 2).
struct Header<'a> {
    source: &'a Path,
    names: &'a [String],
    first_line: u64,
}

impl Header<'_> {
    fn malformed(&self, line: u64, column: usize, problem: String) -> SignalError {
        SignalError::Malformed { path: self.source.to_owned(), line, column_number: column, problem }
    }

    /// Row 2: the seat of every column (`1`…`8`, `Boat`, or empty, and empty
    /// for the time column); a row that looks like data is a missing row 2.
    fn owners(&self, seat_cells: &[String], time_column: usize) -> Result<Vec<Owner>, SignalError> {
        let (names, first_line) = (self.names, self.first_line);
        let looks_like_data = seat_cells.get(time_column).is_some_and(|c| parse_f64(c.as_bytes()).is_some())
            || (seat_cells.iter().any(|c| c.contains('.') || c.starts_with('-'))
                && seat_cells.iter().all(|c| c.is_empty() || parse_f64(c.as_bytes()).is_some()));
        let time_seat = seat_cells.get(time_column).map_or("", String::as_str);
        if !looks_like_data && !time_seat.is_empty() {
            return Err(self.malformed(
                first_line + 1,
                time_column + 1,
                format!("the seat row's cell of the time column `{}` must be empty, not `{time_seat}`", names[time_column]),
            ));
        }
        if looks_like_data {
            return Err(self.malformed(
                first_line + 1,
                time_column + 1,
                "the second header row (the seat of each column: `1`…`8`, `Boat`, or empty for the time column) \
                 is missing: line 2 looks like data"
                    .to_owned(),
            ));
        }
        if let Some(extra) = seat_cells.iter().skip(names.len()).position(|c| !c.is_empty()) {
            return Err(self.malformed(
                first_line + 1,
                names.len() + extra + 1,
                format!("the seat row has more cells than the {} channels", names.len()),
            ));
        }
        let mut owners = Vec::with_capacity(names.len());
        for (k, _) in names.iter().enumerate() {
            let cell = seat_cells.get(k).map_or("", String::as_str);
            let owner = if cell.is_empty() {
                Owner::None
            } else if cell.eq_ignore_ascii_case("boat") {
                Owner::Boat
            } else {
                match cell.parse::<usize>() {
                    Ok(seat) => Owner::Seat(seat),
                    Err(_) => {
                        return Err(self.malformed(
                            first_line + 1,
                            k + 1,
                            format!("seat `{cell}` of channel `{}` is not a seat number (expected `1`…`8`, `Boat`, or empty)", names[k]),
                        ))
                    }
                }
            };
            owners.push(owner);
        }
        Ok(owners)
    }

    /// Column `k`'s channel name, the channel when rowdyn has one, and its
    /// label in messages; a single rower's seat is read as seat 1 (`remap`).
    fn channel_of(
        &self,
        k: usize,
        owner: Owner,
        remap: Option<usize>,
        options: &PowerLineOptions,
    ) -> Result<((String, Option<Channel>), String), SignalError> {
        let name = &self.names[k];
        Ok(match owner {
            Owner::Seat(raw) => {
                let number = if remap == Some(raw) { 1 } else { raw };
                let seat = Seat::new(number).ok_or_else(|| {
                    self.malformed(
                        self.first_line + 1,
                        k + 1,
                        format!("seat `{raw}` of channel `{name}` is not a seat number: seats count 1, 2, … from the bow"),
                    )
                })?;
                (seat_channel(seat, name, options), format!("{name} (seat {raw})"))
            }
            Owner::Boat => (boat_channel(name), format!("{name} (Boat)")),
            Owner::None => ((snake(name), None), name.clone()),
        })
    }
}

/// Every required channel has a column (`seen`: channel name → column);
/// else the error lists what the columns map to.
fn check_required(
    source: &Path,
    options: &PowerLineOptions,
    seen: &BTreeMap<String, usize>,
    seats: &BTreeSet<usize>,
    remapped: bool,
) -> Result<(), SignalError> {
    for request in options.channels.iter().filter(|r| r.required) {
        if !seen.contains_key(&request.channel.to_string()) {
            let mut found: Vec<&str> = seen.keys().map(String::as_str).filter(|c| *c != "time").collect();
            found.truncate(12);
            return Err(SignalError::MissingColumn {
                path: source.to_owned(),
                column: request.channel.to_string(),
                channel: request.channel,
                hint: format!(
                    "; the PowerLine export's columns map to {}{} (seats {:?}{})",
                    found.iter().map(|c| format!("`{c}`")).collect::<Vec<_>>().join(", "),
                    if seen.len() > 13 { ", …" } else { "" },
                    seats,
                    if remapped { ", read as seat 1" } else { "" }
                ),
            });
        }
    }
    Ok(())
}

/// The channel of a seat's column (name, and the channel when rowdyn has one).
pub(super) fn seat_channel(seat: Seat, name: &str, options: &PowerLineOptions) -> (String, Option<Channel>) {
    let (side, base) = if let Some(base) = name.strip_prefix("P ") {
        (Some(Side::Port), base.trim())
    } else if let Some(base) = name.strip_prefix("S ") {
        (Some(Side::Starboard), base.trim())
    } else {
        (options.sweep_sides.get(&seat).copied(), name)
    };
    let gate = match base {
        "GateAngle" => Some(ChannelKind::GateAngle),
        "GateForceX" => Some(ChannelKind::GateForceX),
        "GateForceY" => Some(ChannelKind::GateForceY),
        "GateAngleVel" => Some(ChannelKind::GateAngleVelocity),
        _ => None,
    };
    let channel = match (gate, name) {
        (Some(kind), _) => Channel::gate(kind, seat, side),
        (None, "StretcherForceX") => Channel::rower(ChannelKind::FootForceX, seat),
        (None, "Stretcher Z") => Channel::rower(ChannelKind::FootForceZ, seat),
        (None, "Seat Posn") => Channel::rower(ChannelKind::SeatPosition, seat),
        (None, "Seat Posn Vel") => Channel::rower(ChannelKind::SeatVelocity, seat),
        (None, other) => return (format!("r{seat}_{}", snake(other)), None),
    };
    (channel.to_string(), Some(channel))
}

/// The channel of a boat column (name, and the channel when rowdyn has one).
pub(super) fn boat_channel(name: &str) -> (String, Option<Channel>) {
    let channel = match name {
        "Accel" => Channel::BOAT_ACCEL,
        "Speed" => Channel::BOAT_SPEED,
        "Distance" => Channel::BOAT_DISTANCE,
        "Roll Angle" => Channel::BOAT_ROLL,
        "Pitch Angle" => Channel::BOAT_PITCH,
        "Yaw Angle" => Channel::BOAT_YAW,
        "Normalized Time" => return ("normalized_time".to_owned(), None),
        other => return (format!("boat_{}", snake(other)), None),
    };
    (channel.to_string(), Some(channel))
}

/// `Stretcher RL` → `stretcher_rl`.
fn snake(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.is_empty() && !out.ends_with('_') {
            out.push('_');
        }
    }
    while out.ends_with('_') {
        out.pop();
    }
    if out.is_empty() {
        out.push_str("unnamed");
    }
    out
}
