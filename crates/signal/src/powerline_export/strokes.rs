//! `Aperiodic 0x800A`: PowerLine's own per-stroke metrics.

use std::collections::BTreeMap;

use serde::Serialize;

use super::cells::{key, number};
use super::rows::{RawSection, Row};
use super::section::ExportProblem;
use crate::{Seat, Side};

/// PowerLine's own metrics of one gate in one stroke (`Aperiodic 0x800A`).
/// Every field is `None` where the table has no such column or an empty cell.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PowerLineGateStroke {
    /// Seat (row 2 of the table's header).
    pub seat: Seat,
    /// `P `/`S ` prefix of a sculler's columns; `None` for unprefixed (sweep) columns.
    pub side: Option<Side>,
    /// `SwivelPower` (W).
    pub swivel_power_w: Option<f64>,
    /// `MinAngle`: the catch angle (deg).
    pub min_angle_deg: Option<f64>,
    /// `CatchSlip` (deg).
    pub catch_slip_deg: Option<f64>,
    /// `MaxAngle`: the finish angle (deg).
    pub max_angle_deg: Option<f64>,
    /// `FinishSlip` (deg).
    pub finish_slip_deg: Option<f64>,
    /// `DriveStartT` (ms).
    pub drive_start_ms: Option<f64>,
    /// `RowerSwivelPower` (W).
    pub rower_swivel_power_w: Option<f64>,
    /// `DriveTime` (s).
    pub drive_time_s: Option<f64>,
    /// `RecoveryTime` (s).
    pub recovery_time_s: Option<f64>,
    /// `AngleMaxF`: angle at the maximum force (deg).
    pub angle_max_force_deg: Option<f64>,
    /// `Angle0.7F`: angle at 70 % of the maximum force (deg).
    pub angle_70_force_deg: Option<f64>,
    /// `WorkPCQ1`…`WorkPCQ4`: share of the work per quarter of the drive (%).
    pub work_quarter_pct: [Option<f64>; 4],
    /// `MaxForcePC`: where in the drive the force peaks (%).
    pub max_force_pct: Option<f64>,
}

/// One stroke of `Aperiodic 0x800A`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PowerLineStroke {
    /// 1-based line.
    pub line: u64,
    /// `Time` (ms, the Periodic time axis).
    pub time_ms: f64,
    /// `StrokeNumber`.
    pub stroke_number: Option<f64>,
    /// `Rating` (strokes/min).
    pub rating_spm: Option<f64>,
    /// `AvgBoatSpeed` (m/s).
    pub boat_speed_mps: Option<f64>,
    /// `Dist/Stroke` (m).
    pub distance_per_stroke_m: Option<f64>,
    /// `Average Power` (W).
    pub average_power_w: Option<f64>,
    /// One entry per gate (seat, and side for a sculler), in column order.
    pub gates: Vec<PowerLineGateStroke>,
}

impl PowerLineGateStroke {
    /// A gate with no values yet.
    fn empty(seat: Seat, side: Option<Side>) -> PowerLineGateStroke {
        PowerLineGateStroke {
            seat,
            side,
            swivel_power_w: None,
            min_angle_deg: None,
            catch_slip_deg: None,
            max_angle_deg: None,
            finish_slip_deg: None,
            drive_start_ms: None,
            rower_swivel_power_w: None,
            drive_time_s: None,
            recovery_time_s: None,
            angle_max_force_deg: None,
            angle_70_force_deg: None,
            work_quarter_pct: [None; 4],
            max_force_pct: None,
        }
    }

    /// Where the gate keeps `metric`.
    fn slot(&mut self, metric: GateMetric) -> &mut Option<f64> {
        match metric {
            GateMetric::SwivelPower => &mut self.swivel_power_w,
            GateMetric::MinAngle => &mut self.min_angle_deg,
            GateMetric::CatchSlip => &mut self.catch_slip_deg,
            GateMetric::MaxAngle => &mut self.max_angle_deg,
            GateMetric::FinishSlip => &mut self.finish_slip_deg,
            GateMetric::DriveStart => &mut self.drive_start_ms,
            GateMetric::RowerSwivelPower => &mut self.rower_swivel_power_w,
            GateMetric::DriveTime => &mut self.drive_time_s,
            GateMetric::RecoveryTime => &mut self.recovery_time_s,
            GateMetric::AngleMaxForce => &mut self.angle_max_force_deg,
            GateMetric::Angle70Force => &mut self.angle_70_force_deg,
            GateMetric::WorkQuarter(q) => &mut self.work_quarter_pct[q],
            GateMetric::MaxForcePct => &mut self.max_force_pct,
        }
    }
}

impl PowerLineStroke {
    /// The gate of `seat` on `side` (`None`: an unprefixed sweep gate).
    pub fn gate(&self, seat: Seat, side: Option<Side>) -> Option<&PowerLineGateStroke> {
        self.gates.iter().find(|g| g.seat == seat && g.side == side)
    }
}

/// The `Aperiodic 0x800A` section: PowerLine's per-stroke metrics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PowerLineStrokeTable {
    /// 1-based line of the marker.
    pub line: u64,
    /// One per data row, in file order.
    pub strokes: Vec<PowerLineStroke>,
    /// Columns not read (unknown names), as `name (seat)`.
    pub columns_ignored: Vec<String>,
    /// Rows without a time (blank or summary rows), not read.
    pub rows_skipped: usize,
    /// Drive and recovery times were written in ms (values above 20) and converted.
    pub times_in_ms: bool,
}

/// A column of the stroke table.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Metric {
    Time,
    StrokeNumber,
    Rating,
    BoatSpeed,
    DistancePerStroke,
    AveragePower,
    Gate(GateMetric),
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum GateMetric {
    SwivelPower,
    MinAngle,
    CatchSlip,
    MaxAngle,
    FinishSlip,
    DriveStart,
    RowerSwivelPower,
    DriveTime,
    RecoveryTime,
    AngleMaxForce,
    Angle70Force,
    WorkQuarter(usize),
    MaxForcePct,
}

fn metric(name: &str) -> Option<Metric> {
    Some(match key(name).as_str() {
        "time" => Metric::Time,
        "strokenumber" | "stroke" | "strokeno" => Metric::StrokeNumber,
        "rating" | "strokerate" => Metric::Rating,
        "avgboatspeed" | "averageboatspeed" | "boatspeed" => Metric::BoatSpeed,
        "diststroke" | "distancestroke" | "distperstroke" | "distanceperstroke" => Metric::DistancePerStroke,
        "averagepower" | "avgpower" => Metric::AveragePower,
        "swivelpower" => Metric::Gate(GateMetric::SwivelPower),
        "minangle" => Metric::Gate(GateMetric::MinAngle),
        "catchslip" => Metric::Gate(GateMetric::CatchSlip),
        "maxangle" => Metric::Gate(GateMetric::MaxAngle),
        "finishslip" | "releaseslip" => Metric::Gate(GateMetric::FinishSlip),
        "drivestartt" | "drivestarttime" | "drivestart" => Metric::Gate(GateMetric::DriveStart),
        "rowerswivelpower" => Metric::Gate(GateMetric::RowerSwivelPower),
        "drivetime" => Metric::Gate(GateMetric::DriveTime),
        "recoverytime" => Metric::Gate(GateMetric::RecoveryTime),
        "anglemaxf" | "anglemaxforce" => Metric::Gate(GateMetric::AngleMaxForce),
        "angle07f" | "angle70f" | "angle70pcf" => Metric::Gate(GateMetric::Angle70Force),
        "workpcq1" => Metric::Gate(GateMetric::WorkQuarter(0)),
        "workpcq2" => Metric::Gate(GateMetric::WorkQuarter(1)),
        "workpcq3" => Metric::Gate(GateMetric::WorkQuarter(2)),
        "workpcq4" => Metric::Gate(GateMetric::WorkQuarter(3)),
        "maxforcepc" | "maxforcepct" => Metric::Gate(GateMetric::MaxForcePct),
        _ => return None,
    })
}

/// Which column holds what, from the table's header rows.
struct ColumnPlan {
    /// `(column, metric, seat, side)` of every column read but `Time`.
    columns: Vec<(usize, Metric, Option<Seat>, Option<Side>)>,
    /// The gates (seat, and side for a sculler), in column order.
    gates: Vec<(Seat, Option<Side>)>,
    /// The `Time` column.
    time: usize,
    /// Columns not read (unknown names), as `name (seat)`.
    ignored: Vec<String>,
}

/// Reads the header row and, when there is one, the seat row below it
/// (without it, a repeated gate column takes seats 1, 2, … in order).
fn column_plan(section: &str, header: &Row, seat_row: Option<&Row>) -> Result<ColumnPlan, ExportProblem> {
    let mut columns: Vec<(usize, Metric, Option<Seat>, Option<Side>)> = Vec::new();
    let mut ignored = Vec::new();
    let mut occurrences: BTreeMap<String, usize> = BTreeMap::new();
    let mut gates: Vec<(Seat, Option<Side>)> = Vec::new();
    let mut time = None;
    for (k, raw) in header.cells.iter().enumerate() {
        if raw.is_empty() {
            continue;
        }
        let (side, base) = if let Some(b) = raw.strip_prefix("P ") {
            (Some(Side::Port), b.trim())
        } else if let Some(b) = raw.strip_prefix("S ") {
            (Some(Side::Starboard), b.trim())
        } else {
            (None, raw.as_str())
        };
        let seat_cell = seat_row.map_or("", |r| r.cell(Some(k)));
        match metric(base) {
            Some(Metric::Time) if time.is_none() => time = Some(k),
            Some(Metric::Gate(g)) => {
                let seat = match seat_row {
                    Some(row) => match seat_cell.trim().parse::<usize>().ok().and_then(Seat::new) {
                        Some(s) => s,
                        _ => {
                            return Err(ExportProblem::at(
                                section,
                                row.line,
                                k + 1,
                                format!("seat `{seat_cell}` of column `{raw}` is not a seat number"),
                            ))
                        }
                    },
                    None => {
                        let n = occurrences.entry(raw.clone()).or_insert(0);
                        *n += 1;
                        match Seat::new(*n) {
                            Some(s) => s,
                            None => continue,
                        }
                    }
                };
                if !gates.contains(&(seat, side)) {
                    gates.push((seat, side));
                }
                columns.push((k, Metric::Gate(g), Some(seat), side));
            }
            Some(m) => columns.push((k, m, None, None)),
            None => ignored.push(if seat_cell.is_empty() { raw.clone() } else { format!("{raw} ({seat_cell})") }),
        }
    }
    let time = time.ok_or_else(|| ExportProblem::at(section, header.line, 0, "no `Time` column"))?;
    Ok(ColumnPlan { columns, gates, time, ignored })
}

pub(super) fn parse_stroke_table(section: &RawSection) -> Result<PowerLineStrokeTable, ExportProblem> {
    let name = section.name.as_str();
    let header = section.rows.first().ok_or_else(|| ExportProblem::at(name, section.line, 0, "no header row"))?;
    // Row 2 gives the seat of each column.
    let has_seat_row = section.rows.get(1).is_some_and(|r| {
        r.cells.first().is_none_or(String::is_empty) && r.cells.iter().any(|c| c.trim().parse::<usize>().is_ok() || key(c) == "boat")
    });
    let seat_row = if has_seat_row { section.rows.get(1) } else { None };
    let data = &section.rows[if has_seat_row { 2 } else { 1 }..];
    let mut plan = column_plan(name, header, seat_row)?;
    let mut table = PowerLineStrokeTable {
        line: section.line,
        strokes: Vec::new(),
        columns_ignored: std::mem::take(&mut plan.ignored),
        rows_skipped: 0,
        times_in_ms: false,
    };
    for row in data {
        let Some(time_ms) = number(row.cell(Some(plan.time))) else {
            table.rows_skipped += 1;
            continue;
        };
        // A time axis that runs backwards is the time axis' fault, as in every reader (docs/model.md §2.10).
        if let Some(previous) = table.strokes.last().filter(|p| time_ms <= p.time_ms) {
            return Err(ExportProblem::at(
                name,
                row.line,
                plan.time + 1,
                format!(
                    "time `{}` goes from {} ms to {time_ms} ms: it must increase strictly (the time axis runs backwards)",
                    header.cells[plan.time], previous.time_ms
                ),
            ));
        }
        table.strokes.push(read_stroke(name, header, row, time_ms, &plan)?);
    }
    // Drive and recovery times in ms: no drive lasts 20 s.
    let times = table.strokes.iter().flat_map(|s| s.gates.iter()).flat_map(|g| [g.drive_time_s, g.recovery_time_s]).flatten();
    if times.clone().any(|t| t > 20.0) {
        table.times_in_ms = true;
        for gate in table.strokes.iter_mut().flat_map(|s| s.gates.iter_mut()) {
            for t in [&mut gate.drive_time_s, &mut gate.recovery_time_s].into_iter().flatten() {
                *t /= 1e3;
            }
        }
    }
    Ok(table)
}

/// One data row (its time already read) by the column plan.
fn read_stroke(section: &str, header: &Row, row: &Row, time_ms: f64, plan: &ColumnPlan) -> Result<PowerLineStroke, ExportProblem> {
    let mut stroke = PowerLineStroke {
        line: row.line,
        time_ms,
        stroke_number: None,
        rating_spm: None,
        boat_speed_mps: None,
        distance_per_stroke_m: None,
        average_power_w: None,
        gates: plan.gates.iter().map(|&(seat, side)| PowerLineGateStroke::empty(seat, side)).collect(),
    };
    for &(k, m, seat, side) in &plan.columns {
        let cell = row.cell(Some(k));
        if cell.is_empty() {
            continue;
        }
        let v = number(cell).ok_or_else(|| {
            ExportProblem::at(section, row.line, k + 1, format!("column `{}`: `{cell}` is not a number", header.cells[k]))
        })?;
        match m {
            Metric::Time => {}
            Metric::StrokeNumber => stroke.stroke_number = Some(v),
            Metric::Rating => stroke.rating_spm = Some(v),
            Metric::BoatSpeed => stroke.boat_speed_mps = Some(v),
            Metric::DistancePerStroke => stroke.distance_per_stroke_m = Some(v),
            Metric::AveragePower => stroke.average_power_w = Some(v),
            Metric::Gate(g) => {
                if let Some(gate) = stroke.gates.iter_mut().find(|x| Some(x.seat) == seat && x.side == side) {
                    *gate.slot(g) = Some(v);
                }
            }
        }
    }
    Ok(stroke)
}
