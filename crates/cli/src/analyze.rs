//! `rowdyn analyze SESSION.ron`.

use std::path::PathBuf;

use anyhow::Context;
use rowdyn::dynamics::{
    Analysis, AnalysisOptions, BoatAccelResult, CrewModel, ExportOptions, ExportSession, ProcessSettings, Provenance, Session, Variant,
};
use rowdyn::signal::SteadySettings;
use serde::Serialize;

use crate::blade::{blade_section, print_blade_section, BladeSection};
use crate::output::{cell, say, write_json};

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
    variant: VariantArg,
    /// Drop (and count) the strokes that contain an implausible value or
    /// cross a hole in the time axis, instead of refusing the recording
    /// (the manifest's `bad_data: DropStrokes`).
    #[arg(long)]
    drop_bad_strokes: bool,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum VariantArg {
    Measured,
    Modelled,
}

/// One steady segment's row (CLI.md, `analyze --segments --json`).
#[derive(Debug, Serialize)]
struct SegmentRow {
    /// The export's piece this segment is (`--segments` on a PowerLine CSV export).
    #[serde(skip_serializing_if = "Option::is_none")]
    piece: Option<usize>,
    start_s: f64,
    end_s: f64,
    strokes: usize,
    rate_spm: f64,
    mean_speed_mps: Option<f64>,
    v_avg_source: Option<Provenance>,
    boat_accel: Option<SegmentAccel>,
    #[serde(skip_serializing_if = "Option::is_none")]
    skipped: Option<String>,
}

#[derive(Debug, Serialize)]
struct SegmentAccel {
    m_sys: BoatAccelResult,
    f_foots: BoatAccelResult,
}

/// `analyze --json`: the analysis and the blade fit (MODEL.md §8).
#[derive(Debug, Serialize)]
struct AnalysisOutput {
    #[serde(flatten)]
    analysis: Analysis,
    blade: BladeSection,
}

#[derive(Debug, Serialize)]
struct SegmentedAnalysis {
    #[serde(flatten)]
    longest: AnalysisOutput,
    /// Strokes of the whole recording.
    recording_strokes: StrokeTotals,
    segments: Vec<SegmentRow>,
}

#[derive(Debug, Serialize)]
struct StrokeTotals {
    detected: usize,
    kept: usize,
    dropped: usize,
    in_segments: usize,
}

/// Runs `analyze`.
pub fn run(args: &AnalyzeArgs) -> anyhow::Result<()> {
    let variant = match args.variant {
        VariantArg::Measured => Variant::Measured,
        VariantArg::Modelled => Variant::Modelled,
    };
    let options = AnalysisOptions { variant, correction: None };
    if ExportSession::detect(&args.session) {
        return run_export(args, &options);
    }
    if args.piece.is_some() {
        anyhow::bail!("{}: --piece needs a PowerLine CSV export (or a manifest with `format: PowerLineExport`)", args.session.display());
    }
    if args.segments {
        return run_segments(args, &options);
    }
    let session = crate::checks::load_session(&args.session, args.drop_bad_strokes, None)?;
    crate::checks::outputs_are_not_inputs(&session, &[("--json", args.json.as_deref())])?;
    crate::checks::plots_folder(args.plots.as_deref())?;
    let model = rowdyn::model(&session)?;
    let analysis = rowdyn::analyse(&model, &options);
    crate::finite::check_finite(&analysis)?;
    if let Some(dir) = &args.plots {
        let figures = crate::report::figures::session_figures(&model, &analysis, None);
        let written = crate::report::figures::write_figures(&figures, dir)?;
        crate::output::note!("wrote {} figures into {}", written.len(), dir.display());
    }
    let output = AnalysisOutput { blade: blade_section(&model), analysis };
    crate::finite::check_finite(&output.blade)?;
    match &args.json {
        Some(target) => write_json(&output, target),
        None => {
            print_summary(&session, &output.analysis);
            print_blade_section(&output.blade);
            Ok(())
        }
    }
}

fn print_summary(session: &Session, a: &Analysis) {
    say!("{}", session.name);
    say!(
        "strokes: {} detected, {} kept, {} dropped · rate {:.1} str/min · period {:.3} s · {} samples per stroke",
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
    say!();
    say!("boat acceleration             RMSE (m/s²)");
    let rows = [
        ("f_foots (m_hull*)", &a.boat_accel.f_foots),
        ("f_foots (thesis m_b*)", &a.boat_accel.f_foots_thesis_mass),
        ("m_sys", &a.boat_accel.m_sys),
    ];
    for (name, r) in rows {
        let note = match (&r.skipped, r.rower_motion) {
            (Some(reason), _) => format!("  skipped: {reason}"),
            (None, Some(m)) => format!("  (rower motion: {m})"),
            _ => String::new(),
        };
        say!("  {name:<26}  {:>9}{note}", cell(r.rmse_mps2, 3));
    }
    say!();
    let seats: Vec<String> = session.crew.rowers.iter().map(|r| format!("seat {}", r.seat)).collect();
    say!("rower motion   return error (cm): {}   m_sys RMSE (m/s²)", seats.join("  "));
    let rows = [
        ("forces", &a.rower_motion.forces),
        ("system", &a.rower_motion.system),
        ("handle", &a.rower_motion.handle),
        ("seat", &a.rower_motion.seat),
    ];
    for (name, r) in rows {
        match &r.return_error_m {
            Some(errors) => {
                let cells: Vec<String> = errors.iter().map(|e| format!("{:>7.2}", e * 100.0)).collect();
                say!("  {name:<8}  {}   {:>9}", cells.join(" "), cell(r.m_sys_rmse_mps2, 3));
            }
            None => say!("  {name:<8}  skipped: {}", r.skipped.as_deref().unwrap_or("")),
        }
    }
    say!();
    let work: Vec<String> = a.handle_work_j.iter().map(|w| format!("{w:.0}")).collect();
    say!("handle work per stroke (J): {}", work.join("  "));
    if let Some(line) = a.data.summary_line() {
        say!("{line}");
    }
    print_synchrony(a);
}

/// `±` cell of a spread, in its own unit.
fn spread(s: Option<rowdyn::dynamics::Spread>, scale: f64, decimals: usize) -> String {
    match s {
        Some(s) => format!("{:+.decimals$} ± {:.decimals$}", s.mean * scale, s.sd * scale),
        None => "—".to_owned(),
    }
}

fn print_synchrony(a: &Analysis) {
    let Some(first) = a.synchrony.first() else {
        return;
    };
    say!();
    say!("synchrony, relative to the stroke seat {} (mean ± SD over the strokes; + = later):", first.relative_to_seat);
    say!("  seat   catch (ms)    finish (ms)   peak force (ms)  70 % of peak (ms)  catch→70 % (ms)  angle at peak (°)  strokes");
    for s in &a.synchrony {
        say!(
            "  {:>4}  {:>12}  {:>12}  {:>15}  {:>17}  {:>15}  {:>17}  {:>7}{}",
            s.seat.number(),
            spread(s.catch_ms, 1.0, 1),
            spread(s.finish_ms, 1.0, 1),
            spread(s.peak_force_ms, 1.0, 1),
            spread(s.force_70_ms, 1.0, 1),
            spread(s.rise_to_70_ms, 1.0, 0),
            spread(s.angle_at_peak_rad, 180.0 / std::f64::consts::PI, 1),
            s.strokes,
            if s.skipped > 0 { format!(" ({} skipped)", s.skipped) } else { String::new() }
        );
    }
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

fn run_segments(args: &AnalyzeArgs, options: &AnalysisOptions) -> anyhow::Result<()> {
    let mut manifest = rowdyn::dynamics::Manifest::load(&args.session)?;
    manifest.read_options.window_s = None;
    if args.drop_bad_strokes {
        manifest.bad_data = rowdyn::signal::BadDataPolicy::DropStrokes;
    }
    let session = rowdyn::dynamics::Session::from_manifest(manifest)?;
    crate::checks::outputs_are_not_inputs(&session, &[("--json", args.json.as_deref())])?;
    let settings = ProcessSettings::default();
    let split = rowdyn::dynamics::CrewStroke::segments(&session.crew, &session.recording, &settings, &SteadySettings::default())
        .with_context(|| format!("{}: splitting the recording into steady segments", args.session.display()))?;
    let time = &session.recording.time_s;
    let at = |k: usize| time.get(k).copied().unwrap_or(k as f64 * session.recording.dt_s());
    let mut rows = Vec::new();
    let mut longest: Option<(usize, AnalysisOutput)> = None;
    for (segment, stroke) in split.segments {
        let mut row = SegmentRow {
            piece: None,
            start_s: at(segment.start_sample),
            end_s: at(segment.end_sample),
            strokes: segment.strokes,
            rate_spm: segment.rate_spm,
            mean_speed_mps: None,
            v_avg_source: None,
            boat_accel: None,
            skipped: None,
        };
        match stroke.and_then(|stroke| CrewModel::from_stroke(&session.crew, &session.constants, stroke)) {
            Ok(model) => {
                let analysis = rowdyn::analyse(&model, options);
                row.mean_speed_mps = Some(analysis.mean_speed_mps);
                row.v_avg_source = Some(analysis.v_avg_source);
                row.boat_accel =
                    Some(SegmentAccel { m_sys: analysis.boat_accel.m_sys.clone(), f_foots: analysis.boat_accel.f_foots.clone() });
                if longest.as_ref().is_none_or(|(n, _)| segment.strokes > *n) {
                    longest = Some((segment.strokes, AnalysisOutput { blade: blade_section(&model), analysis }));
                }
            }
            Err(e) => row.skipped = Some(e.to_string()),
        }
        rows.push(row);
    }
    let in_segments = rows.iter().map(|r| r.strokes).sum();
    let (_, longest) = longest.with_context(|| {
        format!(
            "{}: no steady segment of at least {} strokes within ±{} str/min was found in {} strokes",
            args.session.display(),
            SteadySettings::default().min_strokes,
            SteadySettings::default().tolerance_spm,
            split.strokes.detected()
        )
    })?;
    let result = SegmentedAnalysis {
        longest,
        recording_strokes: StrokeTotals {
            detected: split.strokes.detected(),
            kept: split.strokes.kept.len(),
            dropped: split.strokes.dropped.len(),
            in_segments,
        },
        segments: rows,
    };
    crate::finite::check_finite(&result)?;
    match &args.json {
        Some(target) => write_json(&result, target),
        None => {
            print_segments(&session, &result);
            Ok(())
        }
    }
}

fn print_segments(session: &Session, result: &SegmentedAnalysis) {
    say!("{}: {} steady segment{}", session.name, result.segments.len(), if result.segments.len() == 1 { "" } else { "s" });
    let t = &result.recording_strokes;
    say!(
        "strokes in the recording: {} detected, {} kept, {} dropped, {} inside steady segments",
        t.detected,
        t.kept,
        t.dropped,
        t.in_segments
    );
    say!();
    say!("  start (s)    end (s)  strokes  rate (str/min)  speed (m/s)  m_sys RMSE  f_foots RMSE");
    for r in &result.segments {
        let (m_sys, f_foots) = match &r.boat_accel {
            Some(b) => (cell(b.m_sys.rmse_mps2, 3), cell(b.f_foots.rmse_mps2, 3)),
            None => ("—".to_owned(), "—".to_owned()),
        };
        say!(
            "  {:>9.1}  {:>9.1}  {:>7}  {:>14.1}  {:>11}  {:>10}  {:>12}{}",
            r.start_s,
            r.end_s,
            r.strokes,
            r.rate_spm,
            cell(r.mean_speed_mps, 3),
            m_sys,
            f_foots,
            r.skipped.as_deref().map(|s| format!("  skipped: {s}")).unwrap_or_default()
        );
    }
    say!();
    say!("longest segment:");
    print_summary(session, &result.longest.analysis);
    print_blade_section(&result.longest.blade);
}

/// `analyze` of a PowerLine CSV export: the analysis plus where every value
/// came from, the file's sections and pieces, and rowdyn vs PowerLine.
#[derive(Debug, Serialize)]
struct ExportAnalysis {
    #[serde(flatten)]
    analysis: Analysis,
    blade: BladeSection,
    #[serde(flatten)]
    extras: crate::export::ExportExtras,
}

/// `analyze --segments` of an export with pieces: one segment per piece.
#[derive(Debug, Serialize)]
struct ExportSegments {
    #[serde(flatten)]
    longest: AnalysisOutput,
    #[serde(flatten)]
    extras: crate::export::ExportExtras,
    recording_strokes: StrokeTotals,
    segments: Vec<SegmentRow>,
}

fn run_export(args: &AnalyzeArgs, options: &AnalysisOptions) -> anyhow::Result<()> {
    let settings = ProcessSettings::default();
    let probe = rowdyn::load_export(&args.session, &ExportOptions { piece: args.piece, whole_recording: args.segments })?;
    if args.segments && probe.export.pieces.is_empty() {
        eprintln!("{}: the export has no pieces: steady-pace segments of the whole recording", args.session.display());
        return run_segments(args, options);
    }
    if !args.segments {
        let session = &probe.session;
        let model = rowdyn::model_with(session, &settings)?;
        let analysis = rowdyn::analyse(&model, options);
        let extras = crate::export::extras(&probe, session, &model)?;
        if let Some(dir) = &args.plots {
            let figures = crate::report::figures::session_figures(&model, &analysis, None);
            let written = crate::report::figures::write_figures(&figures, dir)?;
            eprintln!("wrote {} figures into {}", written.len(), dir.display());
        }
        return match &args.json {
            Some(target) => write_json(&ExportAnalysis { blade: blade_section(&model), analysis, extras }, target),
            None => {
                print_summary(session, &analysis);
                print_blade_section(&blade_section(&model));
                crate::export::print(&extras);
                Ok(())
            }
        };
    }
    // --segments: every piece on its own.
    let mut rows = Vec::new();
    let mut longest: Option<(usize, Analysis, Session, CrewModel)> = None;
    let mut totals = StrokeTotals { detected: 0, kept: 0, dropped: 0, in_segments: 0 };
    for piece in &probe.export.pieces {
        let session = probe.piece_session(piece.number)?;
        let (start_s, end_s) = piece.window_s();
        let mut row = SegmentRow {
            piece: Some(piece.number),
            start_s,
            end_s,
            strokes: 0,
            rate_spm: piece.rating_spm.unwrap_or(f64::NAN),
            mean_speed_mps: None,
            v_avg_source: None,
            boat_accel: None,
            skipped: None,
        };
        match rowdyn::model_with(&session, &settings) {
            Ok(model) => {
                let analysis = rowdyn::analyse(&model, options);
                row.strokes = analysis.strokes.kept;
                row.rate_spm = analysis.strokes.rate_spm;
                row.mean_speed_mps = Some(analysis.mean_speed_mps);
                row.v_avg_source = Some(analysis.v_avg_source);
                row.boat_accel =
                    Some(SegmentAccel { m_sys: analysis.boat_accel.m_sys.clone(), f_foots: analysis.boat_accel.f_foots.clone() });
                totals.detected += analysis.strokes.detected;
                totals.kept += analysis.strokes.kept;
                totals.dropped += analysis.strokes.dropped;
                if longest.as_ref().is_none_or(|(n, ..)| analysis.strokes.kept > *n) {
                    longest = Some((analysis.strokes.kept, analysis, session, model));
                }
            }
            Err(e) => row.skipped = Some(e.to_string()),
        }
        if !row.rate_spm.is_finite() {
            row.rate_spm = 0.0;
        }
        rows.push(row);
    }
    totals.in_segments = totals.kept;
    let (_, analysis, session, model) =
        longest.with_context(|| format!("{}: none of the export's {} pieces could be analysed", args.session.display(), rows.len()))?;
    let extras = crate::export::extras(&probe, &session, &model)?;
    let longest = AnalysisOutput { blade: blade_section(&model), analysis };
    let result = ExportSegments { longest, extras, recording_strokes: totals, segments: rows };
    match &args.json {
        Some(target) => write_json(&result, target),
        None => {
            let segmented =
                SegmentedAnalysis { longest: result.longest, recording_strokes: result.recording_strokes, segments: result.segments };
            print_segments(&session, &segmented);
            crate::export::print(&result.extras);
            Ok(())
        }
    }
}
