//! PowerLine trace exports (docs/formats.md, "Real logger exports"): the
//! crew their header rows describe, and the check of a crew against them.
//!
//! Without a manifest the channels say how many rowers there are (the seat
//! row), and whether they scull (`P `/`S ` prefixes) or row sweep
//! (unprefixed gate channels); the rest comes from the class table
//! ([`crate::defaults`]) and is listed as assumed: whether a four or a pair
//! carries a cox (it cannot be seen), the sides of a sweep crew (the
//! standard rig), the hull, the oars, the rigging and the masses.
//!
//! With a manifest or without, every rower's gates are checked against the
//! header before the data is read, so that a missing channel names the seat,
//! the gate and what the file has instead, and a column rowdyn does not know
//! is named in a note rather than dropped in silence.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use rowdyn_dynamics::{BoatClass, Crew, Side};
use rowdyn_signal::{AngleUnit, Channel, ChannelKind, ForceUnit, LengthUnit, TraceColumn, TraceHeader};

use crate::assumed::{number, Assumed, PerSeat};
use crate::defaults::{class_defaults, why, DEFAULT_COX_KG, DEFAULT_ROWER_KG};
use crate::{file, DataFormat, SessionError};

pub(crate) mod init;

/// The gate channels every gate needs, and their PowerLine names.
const GATE_KINDS: [(ChannelKind, &str); 3] =
    [(ChannelKind::GateAngle, "GateAngle"), (ChannelKind::GateForceX, "GateForceX"), (ChannelKind::GateForceY, "GateForceY")];

/// A problem of the header rows, at `line` and `column`.
fn layout(path: &Path, line: u64, column: usize, problem: String) -> SessionError {
    SessionError::TraceLayout { path: path.to_owned(), line, column, problem }
}

/// Whether a column is one of a gate's channels (angle, forces, angle rate).
fn is_gate(c: &TraceColumn) -> bool {
    c.channel.is_some_and(|ch| ch.kind().is_gate())
}

/// The side in words: `port`, `starboard`.
fn side_word(side: Side) -> &'static str {
    match side {
        Side::Port => "port",
        Side::Starboard => "starboard",
    }
}

/// The other side.
fn other(side: Side) -> Side {
    match side {
        Side::Port => Side::Starboard,
        Side::Starboard => Side::Port,
    }
}

/// `1, 2, 4–9`: runs of three seats or more as a range.
fn seat_list(seats: &[usize]) -> String {
    if seats.is_empty() {
        return "none".to_owned();
    }
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for &s in seats {
        match runs.last_mut() {
            Some((_, last)) if *last + 1 == s => *last = s,
            _ => runs.push((s, s)),
        }
    }
    let mut parts = Vec::new();
    for (first, last) in runs {
        if last >= first + 2 {
            parts.push(format!("{first}–{last}"));
        } else {
            parts.extend((first..=last).map(|s| s.to_string()));
        }
    }
    parts.join(", ")
}

/// `` `GateForceX` (column 14), `GateForceY` (column 15) ``.
fn named_columns(columns: &[&TraceColumn]) -> String {
    columns.iter().map(|c| format!("`{}` (column {})", c.name, c.number)).collect::<Vec<_>>().join(", ")
}

/// The columns of each seat as the seat row numbers them (raw numbers).
fn by_seat(header: &TraceHeader) -> BTreeMap<usize, Vec<&TraceColumn>> {
    let mut seats: BTreeMap<usize, Vec<&TraceColumn>> = BTreeMap::new();
    for c in &header.columns {
        if let Some(seat) = c.seat {
            seats.entry(seat).or_default().push(c);
        }
    }
    seats
}

/// The crew a trace export's header rows describe, before the class table.
#[derive(Debug, Clone)]
pub(crate) struct TraceCrew {
    /// The boat class.
    pub(crate) class: BoatClass,
    /// What was seen, and what of the class was assumed (`None`: nothing).
    class_assumed: Option<String>,
    /// A sweep crew whose every seat has one gate, prefixed `P ` or `S `:
    /// the side of each seat as the prefixes say (else the standard rig is assumed).
    sides: Option<BTreeMap<usize, Side>>,
}

impl TraceCrew {
    /// The crew of `header`: seats 1..N without a gap (a single's one seat
    /// may be a sensor number), every seat's gate channels prefixed `P `/`S `
    /// (sculls) or none of them (sweep), a class of 1, 2, 4 or 8 rowers.
    ///
    /// # Errors
    /// [`SessionError::TraceLayout`] naming the line, the column and the seats.
    pub(crate) fn infer(path: &Path, header: &TraceHeader) -> Result<TraceCrew, SessionError> {
        let seats = by_seat(header);
        let numbers = seat_numbers(path, header, &seats)?;
        let SeatGates { sweep_seats, one_sided } = SeatGates::of(path, &seats)?;
        let rowers = numbers.len();
        // Every seat one gate, prefixed, both sides present: a sweep crew
        // whose export names each gate's side (a sculling export missing a
        // side has one side only, and is named as such by `check_crew`).
        let sides_seen: BTreeSet<Side> = one_sided.values().copied().collect();
        let prefixed_sweep = rowers >= 2 && one_sided.len() == rowers && sides_seen.len() == 2;
        let sculling = sweep_seats.is_empty() && !prefixed_sweep;
        let (name, class_assumed) = match (sculling, rowers) {
            (true, 1) => ("1x", None),
            (true, 2) => ("2x", None),
            (true, 4) => ("4x", Some("4 seats, P/S-prefixed gate channels (sculls); a cox cannot be seen: a quad without one (4x+ with)")),
            (true, 8) => ("8x", None),
            (false, 2) => ("2-", Some("2 seats, one gate each (sweep); a cox cannot be seen: a pair without one (2+ with)")),
            (false, 4) => ("4-", Some("4 seats, one gate each (sweep); a cox cannot be seen: a four without one (4+ with)")),
            (false, 8) => ("8+", None),
            (false, 1) => {
                return Err(layout(
                    path,
                    1,
                    seats.values().next().and_then(|c| c.first()).map_or(1, |c| c.number),
                    "one seat whose gate channels carry no `P `/`S ` prefix: a single sculls (`P GateAngle`, `S GateAngle`, …), \
                     and a sweep boat has two rowers or more"
                        .to_owned(),
                ))
            }
            (_, n) => {
                return Err(layout(
                    path,
                    2,
                    header.time_column,
                    format!(
                        "gate channels for {n} seats ({}): no boat class has {n} rowers (1x, 2x, 2-, 4x, 4-, 8+, 8x); \
                         give the crew in a manifest (docs/formats.md)",
                        seat_list(&numbers)
                    ),
                ))
            }
        };
        let class = BoatClass::parse(name, &path.display().to_string())?;
        Ok(TraceCrew { class, class_assumed: class_assumed.map(str::to_owned), sides: prefixed_sweep.then_some(one_sided) })
    }

    /// What the channels said, in words: `8 seats, gate channels without
    /// P/S prefixes (sweep)`.
    pub(crate) fn seen(&self) -> String {
        let class = self.class;
        format!(
            "{} seat{}, {} ({})",
            class.rowers,
            if class.rowers == 1 { "" } else { "s" },
            match (class.sculling, self.sides.is_some()) {
                (true, _) => "P/S-prefixed gate channels",
                (false, true) => "one gate per seat, its side from its P/S prefix",
                (false, false) => "gate channels without P/S prefixes",
            },
            if class.sculling { "sculls" } else { "sweep" }
        )
    }

    /// The manifest this crew amounts to, every value from the class table,
    /// and the list of what was assumed. `data` is the export as the
    /// manifest names it.
    pub(crate) fn manifest(&self, name: &str, data: PathBuf) -> (file::Session, Vec<Assumed>) {
        let class = self.class;
        let defaults = class_defaults(class);
        let mut assumed = Vec::new();
        if let Some(why) = &self.class_assumed {
            assumed.push(Assumed::new("boat.class", class.name(), why.clone()));
        }
        assumed.push(Assumed::new("boat.mass_kg", number(defaults.boat_mass_kg), why::BOAT_MASS));
        assumed.push(Assumed::new("boat.length_m", number(defaults.boat_length_m), why::BOAT_LENGTH));
        if class.coxed {
            assumed.push(Assumed::new(
                "boat.cox_kg",
                number(DEFAULT_COX_KG),
                format!("the class `{}` carries a cox: {}", class.name(), why::COX),
            ));
        }
        let oar = defaults.oar;
        for (field, value) in [
            ("mass_kg", oar.mass_kg),
            ("length_m", oar.length_m),
            ("handle_center_m", oar.handle_center_m),
            ("blade_center_m", oar.blade_center_m),
        ] {
            assumed.push(Assumed::new(format!("oar.{field}"), number(value), why::OAR));
        }
        let span_key = if class.sculling { "span_m" } else { "spread_m" };
        let mut per_seat = PerSeat::default();
        let mut rowers = Vec::with_capacity(class.rowers);
        for seat in 1..=class.rowers {
            let read_side = self.sides.as_ref().and_then(|sides| sides.get(&seat).copied());
            let side = (!class.sculling).then(|| read_side.unwrap_or_else(|| standard_side(seat)));
            per_seat.push("mass_kg", seat, number(DEFAULT_ROWER_KG), why::ROWER_MASS);
            if let (Some(side), None) = (side, read_side) {
                per_seat.push("side", seat, format!("{side:?}"), why::SIDES);
            }
            per_seat.push("inboard_m", seat, number(defaults.inboard_m), why::RIGGING);
            per_seat.push(span_key, seat, number(defaults.span_m), why::RIGGING);
            rowers.push(file::Rower {
                seat,
                name: Some(format!("seat {seat}")),
                mass_kg: DEFAULT_ROWER_KG,
                side,
                rigging: file::Rigging {
                    inboard_m: defaults.inboard_m,
                    span_m: class.sculling.then_some(defaults.span_m),
                    spread_m: (!class.sculling).then_some(defaults.span_m),
                    foot_stretcher_m: Some(0.0),
                    oar_length_m: None,
                },
            });
        }
        per_seat.finish(class.rowers, &mut assumed);
        let session = file::Session {
            name: name.to_owned(),
            data,
            sample_rate_hz: None,
            units: Some(file::Units { force: Some(ForceUnit::Kgf), angle: Some(AngleUnit::Deg), length: Some(LengthUnit::Mm) }),
            boat: file::Boat {
                class: class.name(),
                mass_kg: defaults.boat_mass_kg,
                length_m: defaults.boat_length_m,
                width_m: None,
                cox_kg: class.coxed.then_some(DEFAULT_COX_KG),
            },
            oar: Some(file::Oar {
                mass_kg: Some(oar.mass_kg),
                length_m: Some(oar.length_m),
                handle_center_m: Some(oar.handle_center_m),
                blade_center_m: Some(oar.blade_center_m),
            }),
            rowers,
            model: None,
            columns: None,
            window_s: None,
            format: Some(DataFormat::PowerLineTrace),
            gaps: None,
            bad_data: None,
            limits: None,
            crew_limits: None,
            piece: None,
        };
        (session, assumed)
    }
}

/// The seats `seats` numbers, bow first: 1..N without a gap (a single's one
/// seat may be a sensor number).
///
/// # Errors
/// [`SessionError::TraceLayout`]: no seat, or a gap.
fn seat_numbers(path: &Path, header: &TraceHeader, seats: &BTreeMap<usize, Vec<&TraceColumn>>) -> Result<Vec<usize>, SessionError> {
    let numbers: Vec<usize> = seats.keys().copied().collect();
    let Some(&highest) = numbers.last() else {
        return Err(layout(
            path,
            2,
            header.time_column,
            "the seat row numbers no seat: without a manifest the crew is read from the gate channels of seats 1, 2, … \
             (row 2 gives each column's seat, `Boat` or nothing)"
                .to_owned(),
        ));
    };
    if numbers.len() > 1 {
        let missing: Vec<usize> = (1..=highest).filter(|s| !seats.contains_key(s)).collect();
        if let Some(&gap) = missing.first() {
            let after = seats.range(gap..).next().and_then(|(_, c)| c.first()).map_or(1, |c| c.number);
            return Err(layout(
                path,
                2,
                after,
                format!(
                    "the seat row numbers the seats {}: {} no column (seats count 1, 2, … from the bow without a gap); \
                     a vacant seat needs a manifest (docs/formats.md)",
                    seat_list(&numbers),
                    match missing.as_slice() {
                        [one] => format!("seat {one} has"),
                        more => format!("seats {} have", seat_list(more)),
                    }
                ),
            ));
        }
    }
    Ok(numbers)
}

/// Which seats row with a sweep oar and which sculls are one-sided, as
/// their gate channels' `P `/`S ` prefixes say (every other seat sculls).
struct SeatGates {
    /// Seats whose gates carry no prefix.
    sweep_seats: Vec<usize>,
    /// Seats whose prefixed gates are all of one side.
    one_sided: BTreeMap<usize, Side>,
}

impl SeatGates {
    /// The gates of every seat in `seats`.
    ///
    /// # Errors
    /// [`SessionError::TraceLayout`]: a seat without a gate channel, a seat
    /// with prefixed and plain gates, or sculling and sweep seats in one boat.
    fn of(path: &Path, seats: &BTreeMap<usize, Vec<&TraceColumn>>) -> Result<SeatGates, SessionError> {
        let mut sculling_seats = Vec::new();
        let mut sweep_seats = Vec::new();
        // Seats whose prefixed gates are all of one side.
        let mut one_sided: BTreeMap<usize, Side> = BTreeMap::new();
        for (&seat, columns) in seats {
            let gates: Vec<&TraceColumn> = columns.iter().copied().filter(|c| is_gate(c)).collect();
            if gates.is_empty() {
                return Err(layout(
                    path,
                    1,
                    columns.first().map_or(1, |c| c.number),
                    format!(
                        "seat {seat} has {} but no gate channel (`GateAngle`, `GateForceX`, `GateForceY`, `P `/`S ` prefixed for sculls)",
                        named_columns(columns)
                    ),
                ));
            }
            let (prefixed, plain): (Vec<&TraceColumn>, Vec<&TraceColumn>) =
                gates.iter().partition(|c| c.channel.is_some_and(|ch| ch.side().is_some()));
            match (prefixed.is_empty(), plain.is_empty()) {
                (false, true) => {
                    sculling_seats.push(seat);
                    let sides: BTreeSet<Side> = prefixed.iter().filter_map(|c| c.channel.and_then(|ch| ch.side())).collect();
                    if let (1, Some(&side)) = (sides.len(), sides.first()) {
                        one_sided.insert(seat, side);
                    }
                }
                (true, false) => sweep_seats.push(seat),
                _ => {
                    return Err(layout(
                        path,
                        1,
                        plain.first().map_or(1, |c| c.number),
                        format!(
                            "seat {seat} has gate channels with a `P `/`S ` prefix ({}) and without ({}): a sculler's gates are \
                             prefixed, a sweep rower's single gate is not",
                            named_columns(&prefixed),
                            named_columns(&plain)
                        ),
                    ))
                }
            }
        }
        if !sculling_seats.is_empty() && !sweep_seats.is_empty() {
            let first_sweep = seats.get(&sweep_seats[0]).and_then(|c| c.first()).map_or(1, |c| c.number);
            return Err(layout(
                path,
                1,
                first_sweep,
                format!(
                    "the gate channels of seat {} carry `P `/`S ` prefixes (sculls), those of seat {} none (sweep): \
                     one boat is either; give the crew in a manifest (docs/formats.md)",
                    seat_list(&sculling_seats),
                    seat_list(&sweep_seats)
                ),
            ));
        }
        Ok(SeatGates { sweep_seats, one_sided })
    }
}

/// The standard rig of a sweep crew: the bow seat starboard, then
/// alternating, so that the stroke seat of an even crew rows port.
pub(crate) fn standard_side(seat: usize) -> Side {
    if seat % 2 == 1 {
        Side::Starboard
    } else {
        Side::Port
    }
}

/// A sculling crew whose export holds one side's gates only (every `S `
/// channel missing, or every `P ` one): named as one problem of the whole
/// export, not as seat 1's, since it is how the export was made (a side's
/// sensors not fitted or not exported), not a fault of one gate.
fn check_one_sided(path: &Path, header: &TraceHeader, crew: &Crew) -> Result<(), SessionError> {
    if crew.rowers.is_empty() || crew.rowers.iter().any(|r| r.side.is_some()) {
        return Ok(());
    }
    let gates_of = |side: Side| -> Vec<&TraceColumn> {
        header
            .columns
            .iter()
            .filter(|c| {
                is_gate(c) && c.channel.is_some_and(|ch| ch.side() == Some(side) && crew.rowers.iter().any(|r| ch.seat() == Some(r.seat)))
            })
            .collect()
    };
    for side in [Side::Port, Side::Starboard] {
        let this = gates_of(side);
        let that = gates_of(other(side));
        if !this.is_empty() || that.is_empty() {
            continue;
        }
        let prefix = |s: Side| if s == Side::Port { "P " } else { "S " };
        let seats: Vec<usize> = crew.rowers.iter().map(|r| r.seat.number()).collect();
        let wanted: Vec<String> = GATE_KINDS.iter().map(|(_, name)| format!("`{}{name}`", prefix(side))).collect();
        return Err(layout(
            path,
            1,
            that[0].number,
            format!(
                "the export has only the {} gates (`{}` channels) of seat {}: no {} gate has a channel ({}); a sculler rows two \
                 gates, each needs its angle and both forces — export both sides' sensors",
                side_word(other(side)),
                prefix(other(side)).trim(),
                seat_list(&seats),
                side_word(side),
                wanted.join(", ")
            ),
        ));
    }
    Ok(())
}

/// Checks every rower's gates against the header rows (named with the
/// crew's sides and a single's seat, as the reader will read them) and
/// returns the notes on the columns no rower uses: channels rowdyn does not
/// know, seats the crew lacks.
///
/// # Errors
/// [`SessionError::TraceLayout`]: a rower without a column, a gate missing
/// a channel, a sculler with one gate, a sweep rower whose prefix is the other side's.
pub(crate) fn check_crew(path: &Path, header: &TraceHeader, crew: &Crew) -> Result<Vec<String>, SessionError> {
    let present: BTreeSet<Channel> = header.columns.iter().filter_map(|c| c.channel).collect();
    let numbers: Vec<usize> = by_seat(header).keys().copied().collect();
    check_one_sided(path, header, crew)?;
    for rower in &crew.rowers {
        let seat = rower.seat;
        let columns: Vec<&TraceColumn> =
            header.columns.iter().filter(|c| c.channel.is_some_and(|ch| ch.seat() == Some(seat)) && is_gate(c)).collect();
        for &side in rower.gate_sides() {
            let missing: Vec<&str> = GATE_KINDS
                .iter()
                .filter(|(kind, _)| !present.contains(&Channel::gate(*kind, seat, Some(side))))
                .map(|(_, name)| *name)
                .collect();
            if missing.is_empty() {
                continue;
            }
            let who = format!("rower {seat} ({})", rower.name);
            let sculler = rower.side.is_none();
            let prefix = |s: Side| if s == Side::Port { "P " } else { "S " };
            let wanted: Vec<String> =
                missing.iter().map(|m| if sculler { format!("`{}{m}`", prefix(side)) } else { format!("`{m}`") }).collect();
            if columns.is_empty() {
                let higher = numbers.iter().any(|&n| n > seat.number());
                return Err(layout(
                    path,
                    2,
                    1,
                    format!(
                        "{who} has no gate channel: the seat row numbers the seats {}{}",
                        seat_list(&numbers),
                        if higher { format!(" (seat {seat} is skipped)") } else { String::new() }
                    ),
                ));
            }
            let same_side: Vec<&TraceColumn> =
                columns.iter().copied().filter(|c| c.channel.is_some_and(|ch| ch.side() == Some(side))).collect();
            let first = columns[0].number;
            let problem = if !same_side.is_empty() {
                let gate = if sculler { format!("{} gate", side_word(side)) } else { "gate".to_owned() };
                format!(
                    "{who}'s {gate} has {} but no {}: every gate needs its angle and both forces",
                    named_columns(&same_side),
                    wanted.join(", ")
                )
            } else if columns.iter().any(|c| c.channel.is_some_and(|ch| ch.side().is_none())) {
                format!(
                    "{who} sculls (class `{}`), but the gate channels of seat {seat} ({}) carry no `P `/`S ` prefix: a sweep \
                     rower's single gate; check the class",
                    crew.boat.class.name(),
                    named_columns(&columns)
                )
            } else if sculler {
                format!(
                    "{who} has the {} gate's {} but no {} gate ({}): a sculler rows two gates",
                    side_word(other(side)),
                    named_columns(&columns),
                    side_word(side),
                    wanted.join(", ")
                )
            } else {
                format!(
                    "{who} rows {side:?}, but the gate channels of seat {seat} ({}) are the other side's (`{}` prefix)",
                    named_columns(&columns),
                    prefix(other(side)).trim()
                )
            };
            return Err(layout(path, 1, first, problem));
        }
    }
    let mut notes = Vec::new();
    let unknown: Vec<String> = header
        .columns
        .iter()
        .filter(|c| !c.known)
        .map(|c| {
            let owner = match (c.seat, c.boat) {
                (Some(s), _) => format!("seat {s}, "),
                (None, true) => "Boat, ".to_owned(),
                _ => String::new(),
            };
            format!("`{}` ({owner}column {}, read as `{}`)", c.name, c.number, c.key)
        })
        .collect();
    if !unknown.is_empty() {
        notes.push(format!(
            "{} {} no PowerLine channel rowdyn knows: kept unconverted and not used",
            unknown.join(", "),
            if unknown.len() == 1 { "is" } else { "are" }
        ));
    }
    let crew_seats: BTreeSet<usize> = crew.rowers.iter().map(|r| r.seat.number()).collect();
    let unused: Vec<usize> = header
        .columns
        .iter()
        .filter_map(|c| c.channel.and_then(|ch| ch.seat()).map(|s| s.number()))
        .filter(|s| !crew_seats.contains(s))
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    if !unused.is_empty() {
        notes.push(format!(
            "the columns of seat {} are not used: the crew has {} rower{}",
            seat_list(&unused),
            crew.rowers.len(),
            if crew.rowers.len() == 1 { "" } else { "s" }
        ));
    }
    Ok(notes)
}
