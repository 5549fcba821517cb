//! The summary of `rowdyn analyze` (and of each segment under
//! `--segments`): the strokes, the boat- and rower-motion methods with their
//! skill, synchrony, the coach's tables, the blade section and the export's
//! sources, from the facade's [`AnalysisReport`] and its tables.

use rowdyn_dynamics::{BoatAccelResult, NEGATIVE_SKILL_NOTE};

use super::{assumed_lines, say, table_lines, TextColumn, TextTable};
use crate::table::number;
use crate::{AnalysisReport, BladeSection, Cell, SegmentedReport, Table};

/// A skill as the terminal lines it up: `  0.41`, `-0.12  worse than a constant`, `     —  (why)`.
fn skill_text(skill: &Cell) -> String {
    match skill {
        Cell::Skill(Some(s)) if *s < 0.0 => format!("{s:>6.2}  {NEGATIVE_SKILL_NOTE}"),
        Cell::Dash(why) => format!("{:>6}  ({why})", "—"),
        other => format!("{other:>6}"),
    }
}

/// A method cell by its JSON key, as the rest of the terminal names methods.
fn method_name(method: &Cell) -> String {
    match method {
        Cell::Method { ident, detail, .. } => format!("{ident}{detail}"),
        other => other.to_string(),
    }
}

fn boat_methods(out: &mut Vec<String>, table: &Table, sd_mps2: f64) {
    say!(out, "boat acceleration             RMSE (m/s²)   skill   (skill = 1 − RMSE/SD; measured SD {sd_mps2:.3} m/s²)");
    for row in &table.rows {
        let [method, rmse, skill, note] = row.as_slice() else { continue };
        let note = match note {
            Cell::Empty => String::new(),
            Cell::Skipped(_) => format!("  {note}"),
            other => format!("  ({other})"),
        };
        say!(out, "  {:<26}  {rmse:>9}  {}{note}", method_name(method), skill_text(skill));
    }
}

/// The rower-motion methods: per seat the return error (cm), then the
/// `m_sys` RMSE and skill each method gives, in seat blocks that fit.
fn rower_methods(out: &mut Vec<String>, table: &Table, report: &AnalysisReport, width: Option<usize>) {
    say!(out, "rower motion: return error per seat (cm), and the m_sys boat acceleration each gives");
    let n = report.seats.len();
    let (skipped, rows): (Vec<&Vec<Cell>>, Vec<&Vec<Cell>>) =
        table.rows.iter().partition(|row| matches!(row.get(1), Some(Cell::Skipped(_))));
    let mut text = TextTable::new("seats").key(TextColumn::left("method", rows.iter().map(|row| method_name(&row[0])).collect()));
    for (i, seat) in report.seats.iter().enumerate() {
        let cells = rows.iter().map(|row| format!("{:.2}", row[1 + i].value().unwrap_or(f64::NAN))).collect();
        text = text.group(seat.to_string(), vec![TextColumn::right(format!("seat {seat}"), cells)]);
    }
    let text = text
        .tail(TextColumn::right("m_sys RMSE (m/s²)", rows.iter().map(|row| row[n + 1].to_string()).collect()))
        .tail(TextColumn::left("skill", rows.iter().map(|row| skill_text(&row[n + 2])).collect()));
    out.extend(text.lines(width));
    for row in skipped {
        say!(out, "  {:<9} {}", method_name(&row[0]), row[1]);
    }
}

/// The summary of one analysis, as `rowdyn analyze` prints it: `name`
/// heads it; tables keep to `width` (`None`: every row on one line).
#[must_use]
pub fn analysis_summary(name: &str, report: &AnalysisReport, width: Option<usize>) -> Vec<String> {
    let mut out = Vec::new();
    summary(&mut out, name, report, width);
    if let Some(extras) = &report.export {
        out.extend(super::export_lines(extras));
    }
    out
}

fn summary(out: &mut Vec<String>, name: &str, report: &AnalysisReport, width: Option<usize>) {
    let a = &report.analysis;
    say!(out, "{name}");
    say!(
        out,
        "strokes: {} detected, {} kept, {} dropped · {:.1} str/min · period {:.3} s · {} samples per stroke",
        a.strokes.detected,
        a.strokes.kept,
        a.strokes.dropped,
        a.strokes.rate_spm,
        a.strokes.period_s,
        a.strokes.samples
    );
    say!(
        out,
        "mean speed {:.3} m/s (v_avg {:.3} m/s, {:?}) · m_sys model {} m/s",
        a.mean_speed_mps,
        a.v_avg_mps,
        a.v_avg_source,
        number(a.modelled_mean_speed_mps, 3)
    );
    for note in &a.notes {
        say!(out, "note: {note}");
    }
    out.extend(assumed_lines(&report.assumed));
    say!(out);
    boat_methods(out, &report.boat_methods_table(), a.measured_accel_sd_mps2);
    say!(out);
    rower_methods(out, &report.rower_methods_table(), report, width);
    if let Some(total) = &a.rower_motion.crew.crew_total {
        say!(out, "  crew: {}", total.describe());
    }
    if let (Some(p), Some(fit)) = (&a.rower_motion.kinematic.parameters, &a.rower_motion.kinematic.fit) {
        let cv = match (fit.cross_validated_skill, &fit.cross_validation_skipped) {
            (Some(s), _) => format!("cross-validated skill {s:.2}{}", if s < 0.0 { " (worse than a constant)" } else { "" }),
            (None, Some(why)) => format!("not cross-validated: {why}"),
            (None, None) => "not cross-validated".to_owned(),
        };
        let shape = p
            .rowers
            .first()
            .map_or(String::new(), |r| format!("share {:.3}, early {:+.3}, late {:+.3}, arms {:.3} m", r.share, r.early, r.late, r.arms_m));
        let shared = if fit.sharing == "crew" { shape } else { format!("per rower (seat 1: {shape})") };
        say!(
            out,
            "  kinematic: CoM = {shared}, back-arms window +{:.2} s; in-sample skill {}, {cv}",
            p.window_s,
            number(fit.in_sample_skill, 2)
        );
    }
    say!(out, "  {}", a.accel_bias.describe());
    say!(out);
    let work: Vec<String> = a.handle_work_j.iter().map(|w| format!("{w:.0}")).collect();
    say!(out, "handle work per stroke (J): {}", work.join("  "));
    if let Some(line) = a.data.summary_line() {
        say!(out, "{line}");
    }
    synchrony(out, report, width);
    out.extend(coach_lines(report));
    out.extend(blade_lines(&report.blade));
}

/// The coach's table over the kept strokes, in blocks of seats.
#[must_use]
pub fn coach_lines(report: &AnalysisReport) -> Vec<String> {
    let mut out = Vec::new();
    if let Some(why) = &report.coach_skipped {
        say!(out);
        say!(out, "coach's table: skipped: {why}");
    }
    for table in report.coach_tables() {
        say!(out);
        out.extend(table_lines(&table));
    }
    out
}

fn synchrony(out: &mut Vec<String>, report: &AnalysisReport, width: Option<usize>) {
    let a = &report.analysis;
    let Some(first) = a.synchrony.first() else {
        return;
    };
    say!(out);
    say!(
        out,
        "synchrony, relative to the stroke seat {} (mean ± SD over the strokes; + = later; ms but the angle):",
        first.relative_to_seat
    );
    let rows = report.synchrony_table().rows;
    let column = |header: &str, k: usize| {
        TextColumn::right(header, rows.iter().map(|row| row.get(k).map(ToString::to_string).unwrap_or_default()).collect())
    };
    let strokes = rows
        .iter()
        .map(|row| match row.get(7) {
            Some(Cell::Count { value, note }) => format!("{value}{}", note.as_ref().map(|n| format!(" ({n})")).unwrap_or_default()),
            other => other.map(ToString::to_string).unwrap_or_default(),
        })
        .collect();
    out.extend(
        TextTable::new("seats")
            .key(column("seat", 0))
            .lead(column("catch", 1))
            .lead(column("finish", 2))
            .lead(column("peak force", 3))
            .lead(column("70 % of peak", 4))
            .lead(column("catch→70 %", 5))
            .lead(column("angle at peak (°)", 6))
            .lead(TextColumn::left("strokes", strokes))
            .lines(width),
    );
    match (&a.signatures, &a.signatures_skipped) {
        (Some(sig), _) => {
            let cells: Vec<String> =
                sig.seats.iter().zip(&sig.matrix.mean_rms_difference).map(|(s, d)| format!("seat {s} {d:.3}")).collect();
            let odd = sig.odd_one_out_seat.map(|s| format!(" · least like the others: seat {s}")).unwrap_or_default();
            say!(out, "force-curve signatures, mean RMS difference to the others (units of the mean force): {}{odd}", cells.join(", "));
        }
        (None, Some(reason)) => say!(out, "force-curve signatures: skipped: {reason}"),
        (None, None) => {}
    }
}

/// The summary of `rowdyn analyze --segments`: a table of the steady
/// segments, then the longest one's summary.
#[must_use]
pub fn segments_summary(name: &str, result: &SegmentedReport, width: Option<usize>) -> Vec<String> {
    let mut lines = Vec::new();
    let out = &mut lines;
    say!(out, "{name}: {} steady segment{}", result.segments.len(), if result.segments.len() == 1 { "" } else { "s" });
    let t = &result.recording_strokes;
    say!(
        out,
        "strokes in the recording: {} detected, {} kept, {} dropped, {} inside steady segments",
        t.detected,
        t.kept,
        t.dropped,
        t.in_segments
    );
    say!(out);
    say!(out, "boat acceleration per method: m_sys and f_foots RMSE (skill), m/s²; kinematic RMSE (skill, cv):");
    let pair = |r: &BoatAccelResult| match (r.rmse_mps2, r.skill) {
        (Some(e), Some(s)) => format!("{e:.3} ({s:+.2}{})", if s < 0.0 { "!" } else { "" }),
        (Some(e), None) => format!("{e:.3}"),
        _ => "—".to_owned(),
    };
    let mut negative = false;
    let mut methods: [Vec<String>; 3] = Default::default();
    for r in &result.segments {
        let cells = match &r.boat_accel {
            Some(b) => {
                negative |= [&b.m_sys, &b.f_foots, &b.m_sys_kinematic].iter().any(|x| x.skill.is_some_and(|s| s < 0.0));
                let cv = b.kinematic_cross_validated_skill.map_or(String::new(), |s| format!(", {s:+.2}"));
                let kinematic = match (b.m_sys_kinematic.rmse_mps2, b.m_sys_kinematic.skill) {
                    (Some(e), Some(s)) => format!("{e:.3} ({s:+.2}{cv})"),
                    _ => "—".to_owned(),
                };
                [pair(&b.m_sys), pair(&b.f_foots), kinematic]
            }
            None => ["—".to_owned(), "—".to_owned(), "—".to_owned()],
        };
        for (column, cell) in methods.iter_mut().zip(cells) {
            column.push(cell);
        }
    }
    let column =
        |header: &str, cell: &dyn Fn(&crate::SegmentRow) -> String| TextColumn::right(header, result.segments.iter().map(cell).collect());
    let [m_sys, f_foots, kinematic] = methods;
    out.extend(
        TextTable::new("segments")
            .key(column("start (s)", &|r| format!("{:.1}", r.start_s)))
            .lead(column("end (s)", &|r| format!("{:.1}", r.end_s)))
            .lead(column("strokes", &|r| r.strokes.to_string()))
            .lead(column("str/min", &|r| format!("{:.1}", r.rate_spm)))
            .lead(column("m/s", &|r| number(r.mean_speed_mps, 3)))
            .lead(TextColumn::right("m_sys", m_sys))
            .lead(TextColumn::right("f_foots", f_foots))
            .lead(TextColumn::right("kinematic", kinematic))
            .lead(TextColumn::left(
                "",
                result.segments.iter().map(|r| r.skipped.as_deref().map(|s| format!("skipped: {s}")).unwrap_or_default()).collect(),
            ))
            .lines(width),
    );
    if negative {
        say!(out, "  (!: negative skill, {NEGATIVE_SKILL_NOTE})");
    }
    say!(out);
    say!(out, "longest segment:");
    summary(out, name, &result.longest, width);
    if let Some(extras) = &result.longest.export {
        out.extend(super::export_lines(extras));
    }
    lines
}

/// The blade section (docs/model.md §8) as a table, after a blank line.
#[must_use]
pub fn blade_lines(b: &BladeSection) -> Vec<String> {
    let mut out = Vec::new();
    say!(out);
    say!(
        out,
        "blade ({}, fitted on drive samples above {:.0} % of the peak blade force; rower motion: {})",
        b.law.name(),
        100.0 * b.threshold_share,
        b.rower_motion
    );
    if let Some(reason) = &b.skipped {
        say!(out, "  skipped: {reason}");
        return out;
    }
    say!(out, "  seat  C2 (N·s²/m²)  pointwise   ± s.e.     R²  samples  mean slip (m/s)  efficiency");
    for r in &b.rowers {
        say!(
            out,
            "  {:>4}  {:>13}  {:>9}  {:>7}  {:>5}  {:>7}  {:>15}  {:>10}",
            r.seat.to_string(),
            number(r.c2_n_s2_per_m2, 1),
            number(r.c2_pointwise_n_s2_per_m2, 1),
            number(r.c2_std_error_n_s2_per_m2, 2),
            number(r.r_squared, 3),
            r.samples.map_or("—".to_owned(), |n| n.to_string()),
            number(r.mean_slip_mps, 3),
            number(r.blade_efficiency, 3)
        );
    }
    match (b.speed_factor, &b.speed_factor_skipped) {
        (Some(f), _) => say!(
            out,
            "  speed-matching factor {f:.4} ({} strokes simulated): C2 = pointwise × factor reproduces the measured mean speed",
            b.speed_factor_iterations.unwrap_or(0)
        ),
        (None, Some(reason)) => say!(out, "  speed-matching factor skipped: {reason}"),
        _ => {}
    }
    for w in &b.warnings {
        say!(out, "  warning: {w}");
    }
    let closure_share = match (b.closure_j, b.w_handle_j) {
        (Some(c), Some(h)) if h != 0.0 => format!(" ({:+.1} %)", 100.0 * c / h),
        _ => String::new(),
    };
    say!(
        out,
        "  energy per stroke (J): W_handle {} W_slip {} W_prop {} W_drag {} W_crew {}",
        number(b.w_handle_j, 1),
        number(b.w_slip_j, 1),
        number(b.w_prop_j, 1),
        number(b.w_drag_j, 1),
        number(b.w_crew_j, 1)
    );
    say!(out, "  closure W_handle − W_slip − W_drag − W_crew: {} J{closure_share}", number(b.closure_j, 1));
    out
}
