//! `rowdyn sweep SWEEP.ron`: a rigging grid, evaluated in parallel, streamed to CSV.

use std::io::{BufWriter, IsTerminal, Write};
use std::path::PathBuf;

use anyhow::Context;
use rowdyn::rigging::{CsvColumns, Mode, RiggingError, SweepProgress, SweepSummary};
use rowdyn::PreparedSweep;

use crate::output::{note_lines, write_json, AtomicFile, UsageError};
use crate::report::write_figures;

/// Arguments of `sweep`.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// The sweep file (RON, docs/formats.md).
    sweep: PathBuf,
    /// Write the table here (default: standard output); a name ending in
    /// `.parquet` writes Parquet (see --format).
    #[arg(long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
    /// The table's format: `csv` (text at the model's precision) or
    /// `parquet` (binary, full f64 precision); default: by --out's
    /// extension, else csv.
    #[arg(long, value_name = "FORMAT", value_enum, conflicts_with = "optimise")]
    format: Option<TableFormat>,
    /// Write a JSON summary to FILE (`-` = stdout).
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// After the grid, refine the fastest configuration within the axes'
    /// ranges (successive step halving) and say which axes end on a bound.
    #[arg(long)]
    refine: bool,
    /// Skip the grid: find the fastest configuration within the axes'
    /// ranges with the bounded optimiser (for many axes, e.g. an eight's
    /// inboards) and say which axes end on a bound.
    #[arg(long, alias = "optimize", conflicts_with_all = ["refine", "out", "plots"])]
    optimise: bool,
    /// Write heat maps of mean speed and handle work (SVG) into DIR.
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
    /// The two axes of the heat maps, by column name (default: the first two).
    #[arg(long, value_name = "X,Y", value_delimiter = ',')]
    heatmap: Option<Vec<String>>,
    /// A one-axis sweep's line plot: the modes to draw a line of (default:
    /// the sweep file's own), e.g. `Hydrodynamic,ForceConstrained`.
    #[arg(long, value_name = "MODE,…", value_delimiter = ',', value_parser = parse_mode)]
    modes: Option<Vec<Mode>>,
    /// The table's columns: names and the groups default, all, axes, work,
    /// audit, band, comma-separated (default: `default`; docs/cli.md).
    #[arg(long, value_name = "SPEC", conflicts_with = "optimise")]
    columns: Option<String>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Print every table row on one line, however wide (default: tables
    /// split into seat blocks and text wrapped to 100 columns).
    #[arg(long)]
    pub wide: bool,
    /// The cap on `--threads`.
    #[command(flatten)]
    pub caps: crate::limits::ThreadCap,
}

/// A mode by its name in sweep files.
fn parse_mode(name: &str) -> Result<Mode, String> {
    const MODES: [Mode; 4] = [Mode::Hydrodynamic, Mode::ForceConstrained, Mode::PowerConstrained, Mode::PeriodicDrag];
    MODES.into_iter().find(|m| m.name() == name).ok_or_else(|| format!("one of {}", MODES.map(Mode::name).join(", ")))
}

/// The format of the sweep table (`--format`, or `--out`'s extension).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TableFormat {
    /// Comma-separated text, numbers at the model's precision.
    Csv,
    /// Apache Parquet, numbers at full `f64` precision.
    Parquet,
}

impl TableFormat {
    /// `--format`, else `.parquet` on `--out` (any case), else CSV.
    fn of(format: Option<TableFormat>, out: Option<&std::path::Path>) -> TableFormat {
        let by_name = out.and_then(|p| p.extension()).is_some_and(|e| e.eq_ignore_ascii_case("parquet"));
        format.unwrap_or(if by_name { TableFormat::Parquet } else { TableFormat::Csv })
    }
}

/// What `--plots` draws: heat maps over two axes, or a one-axis sweep's line.
enum Plots {
    HeatMaps(usize, usize),
    Line,
}

/// Runs `sweep`.
pub fn run(args: &SweepArgs) -> anyhow::Result<()> {
    // Usage first: one machine-readable stream per standard output.
    // (`--optimise` writes no table.)
    if !args.optimise && args.out.is_none() && args.json.as_deref().is_some_and(|j| j.as_os_str() == "-") {
        return Err(UsageError(
            "--json - with the table on standard output would mix CSV and JSON in one stream: give --out FILE.csv, or --json FILE"
                .to_owned(),
        )
        .into());
    }
    // Without --out the table goes to standard output.
    let table = if args.optimise { None } else { Some(args.out.as_deref().unwrap_or(std::path::Path::new("-"))) };
    crate::checks::one_standard_output(&[("--out", table), ("--json", args.json.as_deref())], None)?;
    crate::checks::plots_folder(args.plots.as_deref())?;
    if args.heatmap.is_some() && args.plots.is_none() {
        return Err(UsageError("--heatmap needs --plots DIR".to_owned()).into());
    }
    if args.modes.is_some() && args.plots.is_none() {
        return Err(UsageError("--modes needs --plots DIR (the line plot of a one-axis sweep)".to_owned()).into());
    }
    let threads = crate::limits::threads(args.threads)?;
    let prepared = PreparedSweep::load(&args.sweep)?;
    let inputs = vec![args.sweep.clone(), prepared.file.session_path.clone(), prepared.model.stroke.filtered.source.clone()];
    crate::checks::outputs_are_not(&inputs, &[("--out", args.out.as_deref()), ("--json", args.json.as_deref())])?;
    if args.optimise {
        let report = prepared.optimise(threads)?;
        crate::finite::check_finite(&report)?;
        match &args.json {
            Some(target) => write_json(&report, target)?,
            None => note_lines(&rowdyn::text::optimise_summary(&report)),
        }
        return Ok(());
    }
    let grid = &prepared.grid;
    // Everything that can be refused is refused before the table is written.
    let columns = prepared.columns(args.columns.as_deref()).map_err(|e| UsageError(format!("--columns: {e}")))?;
    let plots = match (&args.plots, &args.heatmap) {
        (None, _) => None,
        (Some(_), Some(axes)) if axes.len() == 2 => Some(Plots::HeatMaps(prepared.axis(&axes[0])?, prepared.axis(&axes[1])?)),
        (Some(_), Some(_)) => return Err(UsageError("--heatmap takes two axis names, e.g. r1_inboard,r2_inboard".to_owned()).into()),
        (Some(_), None) if grid.axes.len() >= 2 => Some(Plots::HeatMaps(0, 1)),
        (Some(_), None) => Some(Plots::Line),
    };
    if matches!(plots, Some(Plots::HeatMaps(x, y)) if x == y) {
        return Err(UsageError("--heatmap needs two different axes".to_owned()).into());
    }
    if args.modes.is_some() && !matches!(plots, Some(Plots::Line)) {
        return Err(UsageError(format!("--modes: a line plot needs a sweep of one axis; this one has {}", grid.axes.len())).into());
    }
    let total = grid.configurations();
    let bar = crate::progress::bar(total, "configurations");
    let tables_bar = std::sync::Mutex::new(None::<indicatif::ProgressBar>);
    let on_tables = |done: u64, of: u64| {
        if let Ok(mut slot) = tables_bar.lock() {
            let b = slot.get_or_insert_with(|| crate::progress::bar(of, "table entries"));
            b.set_position(done);
            if done >= of {
                b.finish_and_clear();
            }
        }
    };
    let on_rows = |done: u64| bar.set_position(done);
    let progress = SweepProgress { tables: &on_tables, rows: &on_rows };
    let format = TableFormat::of(args.format, args.out.as_deref());
    let Some(summary) = write_table(&prepared, args, format, &columns, threads, &progress)? else {
        // `rowdyn sweep … | head`: the reader has all it wants.
        return Ok(());
    };
    bar.finish_and_clear();
    if let (Some(dir), Some(plots)) = (&args.plots, plots) {
        let figures = match plots {
            Plots::HeatMaps(x, y) => rowdyn_report::sweep_figures(&prepared.slice(x, y)?).to_vec(),
            Plots::Line => vec![rowdyn_report::sweep_line_figure(&prepared.line(args.modes.as_deref().unwrap_or_default())?)],
        };
        let written = write_figures(&figures, dir)?;
        crate::output::note!("wrote {}", written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "));
    }
    let refined = if args.refine { Some(prepared.refine(threads)?) } else { None };
    let report = prepared.report(summary, threads, refined);
    crate::finite::check_finite(&report)?;
    match &args.json {
        Some(target) => write_json(&report, target)?,
        None => note_lines(&rowdyn::text::sweep_summary(&report)),
    }
    Ok(())
}

/// Writes the table in `format` to `--out` (atomically) or standard
/// output; `None` when standard output's reader closed the pipe early.
fn write_table(
    prepared: &PreparedSweep,
    args: &SweepArgs,
    format: TableFormat,
    columns: &CsvColumns,
    threads: usize,
    progress: &SweepProgress<'_>,
) -> anyhow::Result<Option<SweepSummary>> {
    let to_stdout = args.out.as_deref().is_none_or(|p| p.as_os_str() == "-");
    if format == TableFormat::Parquet && to_stdout && std::io::stdout().is_terminal() {
        return Err(UsageError(
            "Parquet is binary: not written to a terminal; give --out FILE.parquet, or redirect standard output to a file or a pipe"
                .to_owned(),
        )
        .into());
    }
    let run = |writer: &mut (dyn WriteSend + '_)| -> Result<SweepSummary, RiggingError> {
        match format {
            TableFormat::Csv => prepared.run_observed(columns, threads, &mut &mut *writer, progress),
            TableFormat::Parquet => parquet(prepared, columns, threads, writer, progress),
        }
    };
    match args.out.as_deref().filter(|_| !to_stdout) {
        Some(path) => {
            let mut out = AtomicFile::create(path)?;
            let summary = run(out.writer()).with_context(|| format!("{}: writing the sweep table", path.display()))?;
            out.commit()?;
            Ok(Some(summary))
        }
        None => {
            // Parquet needs a writer it can hand between threads: `Stdout`, not its lock.
            let mut writer = BufWriter::with_capacity(1 << 20, std::io::stdout());
            match run(&mut writer).and_then(|s| Ok(writer.flush().map(|()| s)?)) {
                Ok(summary) => Ok(Some(summary)),
                Err(RiggingError::Io(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(None),
                Err(e) => Err(anyhow::Error::new(e).context("cannot write the sweep table to standard output")),
            }
        }
    }
}

/// A writer the Parquet writer can move between the sweep's threads.
trait WriteSend: Write + Send {}
impl<W: Write + Send> WriteSend for W {}

#[cfg(feature = "parquet")]
fn parquet(
    prepared: &PreparedSweep,
    columns: &CsvColumns,
    threads: usize,
    writer: &mut (dyn WriteSend + '_),
    progress: &SweepProgress<'_>,
) -> Result<SweepSummary, RiggingError> {
    prepared.run_parquet(columns, threads, &mut &mut *writer, progress)
}

/// Built without the `parquet` feature: the table format is refused by name.
#[cfg(not(feature = "parquet"))]
fn parquet(
    _: &PreparedSweep,
    _: &CsvColumns,
    _: usize,
    _: &mut (dyn WriteSend + '_),
    _: &SweepProgress<'_>,
) -> Result<SweepSummary, RiggingError> {
    Err(RiggingError::Io(std::io::Error::new(
        std::io::ErrorKind::Unsupported,
        "this rowdyn was built without Parquet (cargo feature `parquet` of rowdyn-cli): write CSV, or rebuild with --features parquet",
    )))
}
