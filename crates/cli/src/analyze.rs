//! `rowdyn analyze SESSION.ron`.

use std::path::PathBuf;

use anyhow::Context;
use rowdyn::dynamics::{Analysis, AnalysisOptions, BoatAccelResult, CrewModel, ProcessSettings, Provenance, Session, Variant};
use rowdyn::signal::SteadySettings;
use serde::Serialize;

use crate::output::{cell, say, write_json};

/// Arguments of `analyze`.
#[derive(Debug, clap::Args)]
pub struct AnalyzeArgs {
    /// The session manifest.
    session: PathBuf,
    /// Write the result as JSON to FILE (`-` = stdout) instead of a summary.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Write the figures (SVG) into DIR.
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
    /// Split the whole recording (ignoring `window_s`) into steady-pace
    /// segments and analyse each; the top-level result is the longest one.
    #[arg(long)]
    segments: bool,
    /// Use the modelled boat acceleration in the rowers' equations.
    #[arg(long, value_enum, default_value = "measured")]
    variant: VariantArg,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum VariantArg {
    Measured,
    Modelled,
}

/// One steady segment's row (CLI.md, `analyze --segments --json`).
#[derive(Debug, Serialize)]
struct SegmentRow {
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

#[derive(Debug, Serialize)]
struct SegmentedAnalysis {
    #[serde(flatten)]
    longest: Analysis,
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
    if args.segments {
        return run_segments(args, &options);
    }
    let session = rowdyn::load(&args.session)?;
    let model = rowdyn::model(&session)?;
    let analysis = rowdyn::analyse(&model, &options);
    if let Some(dir) = &args.plots {
        let figures = crate::report::figures::session_figures(&model, &analysis, None);
        let written = crate::report::figures::write_figures(&figures, dir)?;
        eprintln!("wrote {} figures into {}", written.len(), dir.display());
    }
    match &args.json {
        Some(target) => write_json(&analysis, target),
        None => {
            print_summary(&session, &analysis);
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
    let (session, split) = rowdyn::segments(&args.session, &ProcessSettings::default())?;
    let time = &session.recording.time_s;
    let at = |k: usize| time.get(k).copied().unwrap_or(k as f64 * session.recording.dt_s());
    let mut rows = Vec::new();
    let mut longest: Option<(usize, Analysis)> = None;
    for (segment, stroke) in split.segments {
        let mut row = SegmentRow {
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
                    longest = Some((segment.strokes, analysis));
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
    print_summary(session, &result.longest);
}
