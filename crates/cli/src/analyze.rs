//! `rowdyn analyze SESSION.ron`.

use std::path::PathBuf;

use rowdyn::dynamics::{AnalysisOptions, KinematicSolver};
use rowdyn::{OpenOptions, Session};

use crate::output::{say_lines, text_width, write_json};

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
    // The text summary shows the kinematic fit to three digits, not its
    // solver's iterations: the exact active-set method gives the same
    // optimum in a fraction of clarabel's time. JSON and figures keep
    // clarabel, whose iteration count the JSON reports.
    let kinematic_solver = if args.json.is_none() && args.plots.is_none() { KinematicSolver::ActiveSet } else { KinematicSolver::Clarabel };
    let options = AnalysisOptions {
        variant: args.variant.into(),
        correction: None,
        coach: crate::checks::coach(args.slip_threshold_n),
        kinematic_solver,
    };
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
                say_lines(&rowdyn::text::segments_summary(session.name(), &result, text_width()));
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
            say_lines(&rowdyn::text::analysis_summary(session.name(), &report, text_width()));
            Ok(())
        }
    }
}
