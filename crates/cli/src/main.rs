//! `rowdyn`: the command-line tool (commands, flags and JSON keys: docs/cli.md).

use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use rowdyn_cli::limits::GivenCaps;

use rowdyn_cli::{analyze, calibrate, init, lineup, report, serve, strokes, sweep, synth};

/// Forward dynamic model of a rowing crew: analyse a recording, calibrate the
/// foot-force sensors, sweep the rigging.
#[derive(Debug, Parser)]
#[command(name = "rowdyn", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    // The work limits before the command's name, where they were global
    // flags: still read, hidden from the help pages (each command lists the
    // caps it has; docs/cli.md).
    #[arg(long, value_name = "N", hide = true)]
    max_resamples: Option<usize>,
    #[arg(long, value_name = "N", hide = true)]
    max_threads: Option<usize>,
    #[arg(long, value_name = "N", hide = true)]
    max_samples: Option<u64>,
}

impl Cli {
    /// The caps given before the command's name.
    fn caps_before(&self) -> GivenCaps {
        GivenCaps { resamples: self.max_resamples, threads: self.max_threads, samples: self.max_samples }
    }
}

impl Command {
    /// The caps given to the command itself (only the ones it has).
    fn caps(&self) -> GivenCaps {
        match self {
            Command::Calibrate(args) => GivenCaps { resamples: args.caps.max_resamples, ..GivenCaps::default() },
            Command::Report(args) => GivenCaps { resamples: args.caps.max_resamples, ..GivenCaps::default() },
            Command::Sweep(args) => GivenCaps { threads: args.caps.max_threads, ..GivenCaps::default() },
            Command::Synth { caps, .. } => GivenCaps { samples: caps.max_samples, ..GivenCaps::default() },
            _ => GivenCaps::default(),
        }
    }

    /// `--wide`, of the commands with text tables.
    fn wide(&self) -> bool {
        match self {
            Command::Analyze(args) => args.wide,
            Command::Calibrate(args) => args.wide,
            Command::Strokes(args) => args.wide,
            Command::Sweep(args) => args.wide,
            _ => false,
        }
    }
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Cut, average and model a session; compare every method with the measured boat.
    Analyze(analyze::AnalyzeArgs),
    /// Write the manifest of a PowerLine trace export: what its channels
    /// say, every other value a class default marked `// assumed`, to edit.
    Init(init::InitArgs),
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
    /// Virtual seat racing: rowers taken out of their sessions (any
    /// classes) put into a target boat, every line-up simulated forward and
    /// ranked by its predicted speed, with each rower's contribution and
    /// the seat races.
    Lineup(lineup::LineupArgs),
    /// Evaluate a grid of rigging changes; stream the table to CSV.
    Sweep(sweep::SweepArgs),
    /// Write an HTML report with figures (one self-contained folder).
    Report(report::ReportArgs),
    /// Serve the live rigging explorer for a session on a local web page.
    Serve(serve::ServeArgs),
    /// Simulate a synthetic twin crew and write it as a session (+ truth.json).
    Synth {
        /// The twin crew file (RON).
        crew: PathBuf,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Layout of the data file: the canonical CSV, a PowerLine trace export or a whole PowerLine CSV export.
        #[arg(long, value_enum, default_value = "csv")]
        format: synth::Format,
        /// Section markers of `--format powerline-export`.
        #[arg(long, value_enum, default_value = "equals")]
        markers: synth::Markers,
        /// Leave out the foot-stretcher and seat channels (a boat with gate sensors only).
        #[arg(long)]
        gates_only: bool,
        /// The cap on the twin's samples.
        #[command(flatten)]
        caps: rowdyn_cli::limits::SampleCap,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // `serve` stops on Ctrl-C or SIGTERM itself (tokio); every other command
    // removes its half-written files and exits 130.
    if !matches!(cli.command, Command::Serve(_)) {
        rowdyn_cli::output::install_interrupt_handler();
    }
    rowdyn_cli::limits::set(cli.command.caps().over(cli.caps_before()));
    rowdyn_cli::output::set_wide(cli.command.wide());
    let result = match cli.command {
        Command::Analyze(args) => analyze::run(&args),
        Command::Init(args) => init::run(&args),
        Command::Calibrate(args) => calibrate::run(&args),
        Command::FitParams(args) => calibrate::run_fit(&args),
        Command::Strokes(args) => strokes::run(&args),
        Command::Match(args) => lineup::run(&args),
        Command::Lineup(args) => lineup::run_lineup(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Report(args) => report::run(&args),
        Command::Serve(args) => serve::run(&args),
        Command::Synth { crew, out, format, markers, gates_only, .. } => synth::run(&crew, &out, format, markers, gates_only),
    };
    // A result written to a full disk or a closed terminal is no result.
    let result = result.and_then(|()| rowdyn_cli::output::finish_stdout());
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            // One line per cause, control characters escaped: a NUL or an
            // escape sequence from a file must not garble the terminal.
            let escape = |text: String| rowdyn::signal::text::escape_controls(&text).into_owned();
            let mut stderr = std::io::stderr().lock();
            let _ = writeln!(stderr, "error: {}", escape(error.to_string()));
            for cause in error.chain().skip(1) {
                let _ = writeln!(stderr, "  caused by: {}", escape(cause.to_string()));
            }
            let usage = error.chain().any(|e| e.is::<rowdyn_cli::output::UsageError>());
            ExitCode::from(if usage { 2 } else { 1 })
        }
    }
}
