//! `rowdyn strokes SESSION.ron [--csv FILE] [--json FILE|-] [--segments] [--calibrate]`:
//! every kept stroke evaluated on its own, one row per stroke.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use rowdyn::dynamics::StrokeByStroke;
use rowdyn::{OpenOptions, Session};

use crate::output::{say, write_json};
use rowdyn::table::number;
use rowdyn::text::{TextColumn, TextTable};

/// Arguments of `strokes`.
#[derive(Debug, clap::Args)]
pub struct StrokesArgs {
    /// The session manifest.
    session: PathBuf,
    /// Write the table as CSV to FILE (one row per stroke).
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Write the result as JSON to FILE (`-` = stdout) instead of the table.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Split the whole recording (ignoring `window_s`) into steady-pace
    /// segments and evaluate the strokes of each (a `segment` column).
    #[arg(long)]
    segments: bool,
    /// Calibrate the foot forces first (each segment on its own) and
    /// evaluate every stroke with the correction; default: as measured, like `analyze`.
    #[arg(long)]
    calibrate: bool,
    /// The gate force (N, ⊥ the oar) at which the coach's table's catch and
    /// release slips start and end; default 100 N sculling, 200 N sweep.
    #[arg(long, value_name = "N", value_parser = crate::checks::slip_threshold)]
    slip_threshold_n: Option<f64>,
    /// Print every table row on one line, however wide (default: tables
    /// split into seat blocks and text wrapped to 100 columns).
    #[arg(long)]
    pub wide: bool,
}

/// Runs `strokes`.
pub fn run(args: &StrokesArgs) -> anyhow::Result<()> {
    let outputs = [("--csv", args.csv.as_deref()), ("--json", args.json.as_deref())];
    crate::checks::one_standard_output(&outputs, None)?;
    crate::checks::outputs_are_not(&crate::checks::session_inputs(std::slice::from_ref(&args.session)), &outputs)?;
    let session = Session::open(&args.session, &OpenOptions { whole_recording: args.segments, ..OpenOptions::default() })?;
    crate::checks::outputs_are_not_inputs(&session, &outputs)?;
    if args.segments {
        return run_segments(args, &session);
    }
    let report = session.strokes(args.calibrate, &crate::checks::coach(args.slip_threshold_n))?;
    if let Some(path) = &args.csv {
        write_csv(path, &[(None, &report.strokes)])?;
    }
    match &args.json {
        Some(target) => write_json(&report, target),
        // `--csv -`: the CSV is the table on standard output.
        None if csv_to_stdout(args) => Ok(()),
        None => {
            say!("{}", report.session);
            crate::output::say_lines(&rowdyn::text::assumed_lines(&report.assumed));
            print_table(&report.strokes);
            print_coach(report.coach.as_ref(), report.coach_skipped.as_deref());
            Ok(())
        }
    }
}

fn run_segments(args: &StrokesArgs, session: &Session) -> anyhow::Result<()> {
    let result = session.segment_strokes(args.calibrate, &crate::checks::coach(args.slip_threshold_n))?;
    if let Some(path) = &args.csv {
        let parts: Vec<(Option<usize>, &StrokeByStroke)> =
            result.segments.iter().filter_map(|s| Some((Some(s.segment), s.strokes.as_ref()?))).collect();
        write_csv(path, &parts)?;
    }
    match &args.json {
        Some(target) => write_json(&result, target),
        None if csv_to_stdout(args) => Ok(()),
        None => {
            say!("{}: {} steady segments", result.session, result.segments.len());
            crate::output::say_lines(&rowdyn::text::assumed_lines(&result.assumed));
            for s in &result.segments {
                say!();
                say!("segment {} ({:.1}–{:.1} s, {:.1} str/min)", s.segment, s.start_s, s.end_s, s.rate_spm);
                match (&s.strokes, &s.skipped) {
                    (Some(strokes), _) => {
                        print_table(strokes);
                        print_coach(s.coach.as_ref(), s.coach_skipped.as_deref());
                    }
                    (None, Some(reason)) => say!("  skipped: {reason}"),
                    (None, None) => {}
                }
            }
            Ok(())
        }
    }
}

fn csv_to_stdout(args: &StrokesArgs) -> bool {
    args.csv.as_deref().is_some_and(|p| p.as_os_str() == "-")
}

/// The CSV header of `strokes`' rows (docs/cli.md, "`strokes --json` and `--csv`").
pub fn csv_header(strokes: &StrokeByStroke, segments: bool) -> String {
    let mut h = String::new();
    if segments {
        h.push_str("segment,");
    }
    h.push_str("stroke,catch_index,start_s,duration_s,rate_spm,mean_speed_mps");
    for s in &strokes.seats {
        let _ = write!(h, ",work_r{s}_j");
    }
    for s in &strokes.seats {
        let _ = write!(h, ",peak_force_r{s}_n");
    }
    h.push_str(",m_sys_rmse_mps2,skill");
    for s in &strokes.seats {
        let _ = write!(h, ",catch_r{s}_ms");
    }
    // Added after the first columns, so that readers by position keep theirs.
    for s in &strokes.seats {
        let _ = write!(h, ",peak_gate_force_r{s}_n");
    }
    h
}

fn write_csv(path: &Path, parts: &[(Option<usize>, &StrokeByStroke)]) -> anyhow::Result<()> {
    let segments = parts.iter().any(|(s, _)| s.is_some());
    let mut out = String::new();
    let Some((_, first)) = parts.first() else {
        anyhow::bail!("{}: no strokes to write", path.display());
    };
    out.push_str(&csv_header(first, segments));
    out.push('\n');
    let opt = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
    for (segment, strokes) in parts {
        for r in &strokes.rows {
            if let Some(k) = segment {
                let _ = write!(out, "{k},");
            }
            let _ = write!(out, "{},{},{},{},{},{}", r.stroke, r.catch_index, r.start_s, r.duration_s, r.rate_spm, r.mean_speed_mps);
            for w in &r.work_j {
                let _ = write!(out, ",{w}");
            }
            for f in &r.peak_force_n {
                let _ = write!(out, ",{f}");
            }
            let _ = write!(out, ",{},{}", opt(r.m_sys_rmse_mps2), opt(r.skill));
            for c in &r.catch_ms {
                let _ = write!(out, ",{}", opt(*c));
            }
            for f in &r.peak_gate_force_n {
                let _ = write!(out, ",{f}");
            }
            out.push('\n');
        }
    }
    crate::output::write_file(path, out.as_bytes())
}

/// The coach's table stroke by stroke, one seat a table.
fn print_coach(coach: Option<&rowdyn::dynamics::CoachTable>, skipped: Option<&str>) {
    if let Some(why) = skipped {
        say!();
        say!("coach's table: skipped: {why}");
    }
    for table in coach.map(rowdyn::coach_stroke_tables).unwrap_or_default() {
        say!();
        crate::output::print_table(&table);
    }
}

/// The strokes' table: the stroke's own columns, then per seat her handle
/// work, peak handle and gate force (⊥ the oar) and catch relative to the
/// stroke seat, in seat blocks that fit the text width.
fn stroke_table(s: &StrokeByStroke) -> TextTable {
    let column = |header: &str, value: &dyn Fn(&rowdyn::dynamics::StrokeRow) -> String| {
        TextColumn::right(header, s.rows.iter().map(value).collect())
    };
    let mut table = TextTable::new("seats")
        .key(column("stroke", &|r| r.stroke.to_string()))
        .lead(column("start s", &|r| format!("{:.2}", r.start_s)))
        .lead(column("spm", &|r| format!("{:.1}", r.rate_spm)))
        .lead(column("m/s", &|r| format!("{:.3}", r.mean_speed_mps)))
        .lead(column("RMSE", &|r| number(r.m_sys_rmse_mps2, 2)))
        .lead(column("skill", &|r| number(r.skill, 2)));
    for (i, seat) in s.seats.iter().enumerate() {
        let mut columns = vec![
            column(&format!("W{seat}"), &|r| format!("{:.0}", r.work_j[i])),
            column(&format!("Fh{seat}"), &|r| format!("{:.0}", r.peak_force_n[i])),
            column(&format!("Fg{seat}"), &|r| format!("{:.0}", r.peak_gate_force_n[i])),
        ];
        if *seat != s.stroke_seat {
            columns.push(column(&format!("c{seat}"), &|r| number(r.catch_ms[i], 1)));
        }
        table = table.group(seat.to_string(), columns);
    }
    table
}

fn print_table(s: &StrokeByStroke) {
    say!(
        "strokes: {} detected, {} kept ({} evaluated, {} skipped), {} dropped",
        s.detected,
        s.kept,
        s.rows.len(),
        s.skipped.len(),
        s.dropped
    );
    say!("m_sys rower motion: {} · speed from {}", s.rower_motion, s.speed_source);
    say!("per seat: W handle work (J), peak force ⊥ oar at handle Fh and gate Fg (N), c catch vs seat {} (ms)", s.stroke_seat);
    crate::output::say_lines(&stroke_table(s).lines(crate::output::text_width()));
    for k in &s.skipped {
        say!("  {:>6}  {:>10.2}  skipped: {}", k.stroke, k.start_s, k.reason);
    }
    if let Some(t) = s.speed_trend {
        say!("speed trend {:+.4} m/s per minute", t.slope_per_s * 60.0);
    }
    let trends: Vec<String> =
        s.work_trend.iter().zip(&s.seats).map(|(t, seat)| format!("seat {seat} {}", number(t.map(|t| t.slope_per_s * 60.0), 1))).collect();
    say!("work trend (J per minute): {}", trends.join(", "));
}
