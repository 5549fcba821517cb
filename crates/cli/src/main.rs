//! `rowdyn`: the command-line tool (commands, flags and JSON keys: CLI.md).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use rowdyn_cli::{analyze, calibrate, lineup, report, serve, strokes, sweep, synth};

/// Forward dynamic model of a rowing crew: analyse a recording, calibrate the
/// foot-force sensors, sweep the rigging.
#[derive(Debug, Parser)]
#[command(name = "rowdyn", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Cut, average and model a session; compare every method with the measured boat.
    Analyze(analyze::AnalyzeArgs),
    /// Fit the foot-force gain and offset of every rower (one session, or
    /// several of the same crew jointly).
    Calibrate(calibrate::CalibrateArgs),
    /// Fit the model parameters (%rb, %added, C1, v_avg) within bounds.
    FitParams(calibrate::FitParamsArgs),
    /// Every kept stroke on its own: rate, speed, each rower's work and peak
    /// force, the m_sys model's RMSE and skill, catch timing; one row per stroke.
    Strokes(strokes::StrokesArgs),
    /// Compare every rower of several sessions by her force-curve signature
    /// and list the line-ups whose signatures are closest.
    Match(lineup::MatchArgs),
    /// Evaluate a grid of rigging changes; stream the table to CSV.
    Sweep(sweep::SweepArgs),
    /// Write an HTML report with figures (one self-contained folder).
    Report(report::command::ReportArgs),
    /// Serve the live rigging explorer for a session on a local web page.
    Serve(serve::ServeArgs),
    /// Simulate a synthetic twin crew and write it as a session (+ truth.json).
    Synth {
        /// The twin crew file (RON).
        crew: PathBuf,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Layout of the data file: the canonical CSV or a PowerLine trace export.
        #[arg(long, value_enum, default_value = "csv")]
        format: synth::Format,
        /// Leave out the foot-stretcher and seat channels (a boat with gate sensors only).
        #[arg(long)]
        gates_only: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Analyze(args) => analyze::run(&args),
        Command::Calibrate(args) => calibrate::run(&args),
        Command::FitParams(args) => calibrate::run_fit(&args),
        Command::Strokes(args) => strokes::run(&args),
        Command::Match(args) => lineup::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Report(args) => report::command::run(&args),
        Command::Serve(args) => serve::run(&args),
        Command::Synth { crew, out, format, gates_only } => synth::run(&crew, &out, format, gates_only),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error}");
            for cause in error.chain().skip(1) {
                eprintln!("  caused by: {cause}");
            }
            ExitCode::from(1)
        }
    }
}
