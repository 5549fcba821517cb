//! The coach's per-seat table (docs/model.md §3.1) as every front end shows
//! it: measured on the model's kept strokes with its slip threshold stated,
//! and as [`Table`]s that the terminal and the HTML report render alike —
//! over the kept strokes in blocks of at most [`COACH_SEATS_PER_TABLE`]
//! seats, and stroke by stroke one seat a table, so that the text of an
//! eight stays within 100 columns.

use rowdyn_dynamics::{
    coach_table, coach_table_of, CoachSettings, CoachStroke, CoachTable, CoachUnit, CrewGates, CrewModel, SeatCoachSummary, SideCheck,
    COACH_METRICS,
};
use rowdyn_signal::Side;
use serde::{Serialize, Serializer};

use crate::{Cell, Column, Error, Table};

/// Seats per table over the kept strokes.
pub const COACH_SEATS_PER_TABLE: usize = 4;

/// The metrics of the stroke-by-stroke tables, by key, with their column
/// labels: every metric but the total arc (finish − catch) and the stroke
/// period (drive time over rhythm), which the JSON keeps.
const STROKE_COLUMNS: [(&str, &str); 12] = [
    ("catch_angle_rad", "catch"),
    ("finish_angle_rad", "finish"),
    ("catch_slip_rad", "c.slip"),
    ("release_slip_rad", "r.slip"),
    ("effective_arc_rad", "eff.arc"),
    ("drive_time_s", "drive"),
    ("rhythm_pct", "rhythm"),
    ("peak_force_n", "peak"),
    ("angle_at_peak_force_rad", "@peak"),
    ("mean_drive_force_n", "mean F"),
    ("work_j", "work"),
    ("mean_power_w", "power"),
];

/// The coach's table of `model`'s kept strokes, or why the recording cannot
/// give it (a gate channel or the boat's acceleration missing), so that the
/// rest of an answer still stands.
///
/// # Errors
/// [`Error::Dynamics`] for a slip threshold that is not a force above 0: a
/// mistake of the caller, not a property of the recording.
pub(crate) fn coach(model: &CrewModel, settings: &CoachSettings) -> Result<Result<CoachTable, String>, Error> {
    coach_of(model, &CrewGates::of(&model.stroke, &model.crew), settings)
}

/// [`coach`] of the gates of `model` measured once for every section.
pub(crate) fn coach_of(model: &CrewModel, gates: &CrewGates, settings: &CoachSettings) -> Result<Result<CoachTable, String>, Error> {
    settings.slip_threshold(&model.crew.boat.class)?;
    Ok(coach_table_of(&model.crew, gates, settings).map_err(|e| e.to_string()))
}

/// How the table was measured, in words: the threshold and where it came
/// from, and which force it is.
pub fn coach_threshold_note(table: &CoachTable) -> String {
    format!(
        "slips at a gate force of {:.0} N ({}; --slip-threshold-n sets it); force: {}",
        table.slip_threshold_n, table.slip_threshold_source, table.force
    )
}

fn side_text(side: Option<Side>, check: SideCheck) -> String {
    let side = match side {
        Some(Side::Port) => "port",
        Some(Side::Starboard) => "stbd",
        None => "sculls",
    };
    match (side, check) {
        ("sculls", _) => side.to_owned(),
        (_, SideCheck::Unchecked) => format!("{side}, unchecked"),
        (_, SideCheck::Agrees) => format!("{side}, checked"),
        (_, SideCheck::Contradicts) => format!("{side}? data disagree"),
    }
}

fn notes(table: &CoachTable) -> Vec<String> {
    let mut notes = vec![coach_threshold_note(table)];
    if table.seats.iter().any(|s| s.gates > 1) {
        notes.push(format!("a sculler: {}", table.sculler_gates));
    }
    for s in table.seats.iter().filter(|s| s.side_check == SideCheck::Contradicts) {
        notes.push(format!("seat {}: the gate forces say the other side than the manifest's", s.seat));
    }
    notes
}

/// The table over the kept strokes, mean ± SD, in blocks of at most
/// [`COACH_SEATS_PER_TABLE`] seats: one row per metric (its unit in the
/// label, angles in degrees), one column per seat.
pub fn coach_tables(table: &CoachTable) -> Vec<Table> {
    let blocks: Vec<&[SeatCoachSummary]> = table.seats.chunks(COACH_SEATS_PER_TABLE).collect();
    let several = blocks.len() > 1;
    let tables = blocks
        .into_iter()
        .enumerate()
        .map(|(k, seats)| {
            let mut columns = vec![Column::new("quantity")];
            columns.extend(seats.iter().map(|s| Column::new(format!("seat {}", s.seat))));
            let mut rows = vec![
                row("side", seats.iter().map(|s| Cell::text(side_text(s.side, s.side_check)))),
                row("strokes", seats.iter().map(|s| Cell::Count { value: s.strokes, note: None })),
            ];
            for (i, metric) in COACH_METRICS.iter().enumerate() {
                let label = format!("{} ({})", metric.label, metric.unit.shown_unit());
                let (scale, decimals) = (metric.unit.shown(1.0), metric.unit.shown_decimals());
                rows.push(row(&label, seats.iter().map(|s| Cell::average(s.metrics.get(i).copied().flatten(), scale, decimals))));
            }
            let seats_text = match (seats.first(), seats.last()) {
                (Some(a), Some(b)) if several => format!(", seats {}–{}", a.seat, b.seat),
                _ => String::new(),
            };
            let id = if several { format!("coach-{}", k + 1) } else { "coach".to_owned() };
            let caption = format!("The coach's table{seats_text}, mean ± SD over the kept strokes");
            Table::new(id, caption, columns, rows)
        })
        .collect();
    with_notes(tables, table)
}

/// Stroke by stroke, one table per seat (a sculler's gates combined): one
/// row per kept stroke, every metric but the total arc and the stroke
/// period (which the JSON keeps), in the units of [`coach_tables`].
pub fn coach_stroke_tables(table: &CoachTable) -> Vec<Table> {
    let metrics: Vec<(usize, &str, CoachUnit)> = STROKE_COLUMNS
        .iter()
        .filter_map(|(key, label)| COACH_METRICS.iter().position(|m| m.key == *key).map(|i| (i, *label, COACH_METRICS[i].unit)))
        .collect();
    let tables = table
        .seats
        .iter()
        .enumerate()
        .map(|(i, seat)| {
            let mut columns = vec![Column::new("stroke")];
            columns.extend(metrics.iter().map(|(_, label, _)| Column::new(*label)));
            let rows = table.strokes.iter().map(|stroke| stroke_row(stroke, i, &metrics)).collect();
            let caption = format!("Seat {} ({}), stroke by stroke", seat.seat, side_text(seat.side, seat.side_check));
            Table::new(format!("coach-seat-{}", seat.seat), caption, columns, rows)
        })
        .collect();
    let mut tables = with_notes(tables, table);
    if let Some(last) = tables.last_mut() {
        last.notes.push("angles °, drive s, rhythm %, forces N, work J, power W; total arc and stroke period in --json".to_owned());
    }
    tables
}

fn stroke_row(stroke: &CoachStroke, seat: usize, metrics: &[(usize, &str, CoachUnit)]) -> Vec<Cell> {
    let measured = stroke.seats.get(seat).and_then(|s| s.metrics);
    let mut row = vec![Cell::Count { value: stroke.stroke, note: None }];
    row.extend(metrics.iter().map(|(i, _, unit)| {
        let value = measured.as_ref().and_then(|m| (COACH_METRICS[*i].value)(m)).map(|v| unit.shown(v));
        Cell::number(value, unit.shown_decimals())
    }));
    row
}

/// The notes of the table under the last of `tables`, once for all of them.
fn with_notes(mut tables: Vec<Table>, table: &CoachTable) -> Vec<Table> {
    if let Some(last) = tables.last_mut() {
        last.notes = notes(table);
    }
    tables
}

fn row(label: &str, cells: impl Iterator<Item = Cell>) -> Vec<Cell> {
    std::iter::once(Cell::text(label)).chain(cells).collect()
}

/// `analyze --json`'s `coach`: the table over the kept strokes (each
/// seat's mean, SD, SE and strokes per metric) and how it was measured;
/// the strokes one by one are `strokes --json`'s.
pub(crate) fn summary_only<S: Serializer>(coach: &Option<CoachTable>, serializer: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Summary<'a> {
        slip_threshold_n: f64,
        slip_threshold_source: &'a str,
        force: &'a str,
        sculler_gates: &'a str,
        kept_strokes: usize,
        seats: &'a [SeatCoachSummary],
    }
    coach
        .as_ref()
        .map(|c| Summary {
            slip_threshold_n: c.slip_threshold_n,
            slip_threshold_source: c.slip_threshold_source,
            force: c.force,
            sculler_gates: c.sculler_gates,
            kept_strokes: c.kept_strokes,
            seats: &c.seats,
        })
        .serialize(serializer)
}

impl crate::Session {
    /// The coach's per-seat table of the session's kept strokes (docs/model.md
    /// §3.1), every stroke and the mean over them, measured by `settings`.
    ///
    /// # Errors
    /// The model cannot be built; the slip threshold is not a force above 0;
    /// the recording lacks a gate channel or the boat's acceleration.
    pub fn coach(&self, settings: &CoachSettings) -> Result<CoachTable, Error> {
        let model = self.model()?;
        Ok(coach_table(&model.crew, &model.stroke, settings)?)
    }
}
