//! `rowdyn analyze SESSION.ron`.

use std::path::PathBuf;

use rowdyn::dynamics::{AnalysisOptions, BoatAccelResult, NEGATIVE_SKILL_NOTE};
use rowdyn::{AnalysisReport, Cell, OpenOptions, SegmentedReport, Session, Table};

use crate::output::{cell, say, write_json};
use crate::text_table::{TextColumn, TextTable};

/// Arguments of `analyze`.
#[derive(Debug, clap::Args)]
pub struct AnalyzeArgs {
    /// The session manifest, or a whole PowerLine CSV export (no manifest needed).
    session: PathBuf,
    /// Write the result as JSON to FILE (`-` = stdout) instead of a summary.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Write the figures (SVG) into DIR.
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
    /// Split the whole recording (ignoring `window_s`) into steady-pace
    /// segments and analyse each; the top-level result is the longest one.
    /// For a PowerLine CSV export with pieces, the segments are its pieces.
    #[arg(long)]
    segments: bool,
    /// Analyse piece N (1-based) of a PowerLine CSV export (default: the manifest's `piece`, else the longest).
    #[arg(long, value_name = "N", conflicts_with = "segments")]
    piece: Option<usize>,
    /// Use the modelled boat acceleration in the rowers' equations.
    #[arg(long, value_enum, default_value = "measured")]
    variant: crate::calibrate::VariantArg,
    /// Drop (and count) the strokes that contain an implausible value or
    /// cross a hole in the time axis, instead of refusing the recording
    /// (the manifest's `bad_data: DropStrokes`).
    #[arg(long)]
    drop_bad_strokes: bool,
    /// The gate force (N, ⊥ the oar) at which the coach's table's catch and
    /// release slips start and end; default 100 N sculling, 200 N sweep.
    #[arg(long, value_name = "N", value_parser = crate::checks::slip_threshold)]
    slip_threshold_n: Option<f64>,
    /// Print every table row on one line, however wide (default: tables
    /// split into seat blocks and text wrapped to 100 columns).
    #[arg(long)]
    pub wide: bool,
}

/// Runs `analyze`.
pub fn run(args: &AnalyzeArgs) -> anyhow::Result<()> {
    let options = AnalysisOptions { variant: args.variant.into(), correction: None, coach: crate::checks::coach(args.slip_threshold_n) };
    let open = OpenOptions { piece: args.piece, whole_recording: args.segments, bad_data: crate::checks::bad_data(args.drop_bad_strokes) };
    let session = Session::open(&args.session, &open)?;
    crate::checks::outputs_are_not_inputs(&session, &[("--json", args.json.as_deref())])?;
    if args.segments {
        let result = session.segments(&options)?;
        for note in &result.notes {
            crate::output::note!("{note}");
        }
        return match &args.json {
            Some(target) => write_json(&result, target),
            None => {
                print_segments(session.name(), &result);
                if let Some(extras) = &result.longest.export {
                    crate::export::print(extras);
                }
                Ok(())
            }
        };
    }
    crate::checks::plots_folder(args.plots.as_deref())?;
    let report = session.analyse(&options)?;
    crate::finite::check_finite(&report)?;
    if let Some(dir) = &args.plots {
        let figures = rowdyn_report::session_figures(session.model()?, &report.analysis, None);
        let written = crate::report::write_figures(&figures, dir)?;
        crate::output::note!("wrote {} figures into {}", written.len(), dir.display());
    }
    match &args.json {
        Some(target) => write_json(&report, target),
        None => {
            print_summary(session.name(), &report);
            if let Some(extras) = &report.export {
                crate::export::print(extras);
            }
            Ok(())
        }
    }
}

/// A skill as the terminal lines it up: `  0.41`, `-0.12  worse than a constant`, `     —  (why)`.
fn skill_cell(skill: &Cell) -> String {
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

fn print_boat_methods(table: &Table, sd_mps2: f64) {
    say!("boat acceleration             RMSE (m/s²)   skill   (skill = 1 − RMSE/SD; measured SD {sd_mps2:.3} m/s²)");
    for row in &table.rows {
        let [method, rmse, skill, note] = row.as_slice() else { continue };
        let note = match note {
            Cell::Empty => String::new(),
            Cell::Skipped(_) => format!("  {note}"),
            other => format!("  ({other})"),
        };
        say!("  {:<26}  {rmse:>9}  {}{note}", method_name(method), skill_cell(skill));
    }
}

/// The rower-motion methods: per seat the return error (cm), then the
/// `m_sys` RMSE and skill each method gives, in seat blocks that fit.
fn print_rower_methods(table: &Table, report: &AnalysisReport) {
    say!("rower motion: return error per seat (cm), and the m_sys boat acceleration each gives");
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
        .tail(TextColumn::left("skill", rows.iter().map(|row| skill_cell(&row[n + 2])).collect()));
    text.print();
    for row in skipped {
        say!("  {:<9} {}", method_name(&row[0]), row[1]);
    }
}

fn print_summary(name: &str, report: &AnalysisReport) {
    let a = &report.analysis;
    say!("{name}");
    say!(
        "strokes: {} detected, {} kept, {} dropped · {:.1} str/min · period {:.3} s · {} samples per stroke",
        a.strokes.detected,
        a.strokes.kept,
        a.strokes.dropped,
        a.strokes.rate_spm,
        a.strokes.period_s,
        a.strokes.samples
    );
    say!(
        "mean speed {:.3} m/s (v_avg {:.3} m/s, {:?}) · m_sys model {} m/s",
        a.mean_speed_mps,
        a.v_avg_mps,
        a.v_avg_source,
        cell(a.modelled_mean_speed_mps, 3)
    );
    for note in &a.notes {
        say!("note: {note}");
    }
    crate::assumed::print(&report.assumed);
    say!();
    print_boat_methods(&report.boat_methods_table(), a.measured_accel_sd_mps2);
    say!();
    print_rower_methods(&report.rower_methods_table(), report);
    if let Some(total) = &a.rower_motion.crew.crew_total {
        say!("  crew: {}", total.describe());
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
        say!("  kinematic: CoM = {shared}, back-arms window +{:.2} s; in-sample skill {}, {cv}", p.window_s, cell(fit.in_sample_skill, 2));
    }
    say!("  {}", a.accel_bias.describe());
    say!();
    let work: Vec<String> = a.handle_work_j.iter().map(|w| format!("{w:.0}")).collect();
    say!("handle work per stroke (J): {}", work.join("  "));
    if let Some(line) = a.data.summary_line() {
        say!("{line}");
    }
    print_synchrony(report);
    print_coach(report);
    crate::blade::print_blade_section(&report.blade);
}

/// The coach's table over the kept strokes, in blocks of seats.
fn print_coach(report: &AnalysisReport) {
    if let Some(why) = &report.coach_skipped {
        say!();
        say!("coach's table: skipped: {why}");
    }
    for table in report.coach_tables() {
        say!();
        crate::output::print_table(&table);
    }
}

fn print_synchrony(report: &AnalysisReport) {
    let a = &report.analysis;
    let Some(first) = a.synchrony.first() else {
        return;
    };
    say!();
    say!("synchrony, relative to the stroke seat {} (mean ± SD over the strokes; + = later; ms but the angle):", first.relative_to_seat);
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
    TextTable::new("seats")
        .key(column("seat", 0))
        .lead(column("catch", 1))
        .lead(column("finish", 2))
        .lead(column("peak force", 3))
        .lead(column("70 % of peak", 4))
        .lead(column("catch→70 %", 5))
        .lead(column("angle at peak (°)", 6))
        .lead(TextColumn::left("strokes", strokes))
        .print();
    match (&a.signatures, &a.signatures_skipped) {
        (Some(sig), _) => {
            let cells: Vec<String> =
                sig.seats.iter().zip(&sig.matrix.mean_rms_difference).map(|(s, d)| format!("seat {s} {d:.3}")).collect();
            let odd = sig.odd_one_out_seat.map(|s| format!(" · least like the others: seat {s}")).unwrap_or_default();
            say!("force-curve signatures, mean RMS difference to the others (units of the mean force): {}{odd}", cells.join(", "));
        }
        (None, Some(reason)) => say!("force-curve signatures: skipped: {reason}"),
        (None, None) => {}
    }
}

fn print_segments(name: &str, result: &SegmentedReport) {
    say!("{name}: {} steady segment{}", result.segments.len(), if result.segments.len() == 1 { "" } else { "s" });
    let t = &result.recording_strokes;
    say!(
        "strokes in the recording: {} detected, {} kept, {} dropped, {} inside steady segments",
        t.detected,
        t.kept,
        t.dropped,
        t.in_segments
    );
    say!();
    say!("boat acceleration per method: m_sys and f_foots RMSE (skill), m/s²; kinematic RMSE (skill, cv):");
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
        |header: &str, cell: &dyn Fn(&rowdyn::SegmentRow) -> String| TextColumn::right(header, result.segments.iter().map(cell).collect());
    let [m_sys, f_foots, kinematic] = methods;
    TextTable::new("segments")
        .key(column("start (s)", &|r| format!("{:.1}", r.start_s)))
        .lead(column("end (s)", &|r| format!("{:.1}", r.end_s)))
        .lead(column("strokes", &|r| r.strokes.to_string()))
        .lead(column("str/min", &|r| format!("{:.1}", r.rate_spm)))
        .lead(column("m/s", &|r| cell(r.mean_speed_mps, 3)))
        .lead(TextColumn::right("m_sys", m_sys))
        .lead(TextColumn::right("f_foots", f_foots))
        .lead(TextColumn::right("kinematic", kinematic))
        .lead(TextColumn::left(
            "",
            result.segments.iter().map(|r| r.skipped.as_deref().map(|s| format!("skipped: {s}")).unwrap_or_default()).collect(),
        ))
        .print();
    if negative {
        say!("  (!: negative skill, {NEGATIVE_SKILL_NOTE})");
    }
    say!();
    say!("longest segment:");
    print_summary(name, &result.longest);
}
