//! `rowdyn sweep SWEEP.ron`: a rigging grid, evaluated in parallel, streamed to CSV.

use std::io::{BufWriter, Write};
use std::path::PathBuf;

use anyhow::Context;
use rowdyn::dynamics::{DataReport, FootCorrection};
use rowdyn::rigging::{
    refine_best, run_sweep_observed, AxisEnd, Bound, RefineOptions, RefinedBest, RiggingError, SweepProgress, SweepSummary,
};
use rowdyn::PreparedSweep;
use serde::Serialize;

use crate::output::{write_json, AtomicFile, UsageError};
use crate::report::figures::write_figures;
use crate::report::heat_map::{axis_index, sweep_maps};

/// Arguments of `sweep`.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// The sweep file (RON, FORMAT.md).
    sweep: PathBuf,
    /// Write the table here (default: standard output).
    #[arg(long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
    /// Write a JSON summary to FILE (`-` = stdout).
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// After the grid, refine the fastest configuration within the axes'
    /// ranges (successive step halving) and say which axes end on a bound.
    #[arg(long)]
    refine: bool,
    /// Write heat maps of mean speed and handle work (SVG) into DIR.
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
    /// The two axes of the heat maps, by column name (default: the first two).
    #[arg(long, value_name = "X,Y", value_delimiter = ',')]
    heatmap: Option<Vec<String>>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
}

#[derive(Debug, Serialize)]
struct SweepReport {
    sweep: PathBuf,
    session: PathBuf,
    calibrated: bool,
    correction: FootCorrection,
    notes: Vec<String>,
    threads: usize,
    configurations_per_s: f64,
    #[serde(flatten)]
    summary: SweepSummary,
    columns: Vec<String>,
    /// Axes on which the fastest configuration sits at the end of its range
    /// (the optimum may lie outside the grid).
    best_on_bounds: Vec<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    refined: Option<RefinedBest>,
    /// What was done to the session's data.
    data: DataReport,
}

/// Runs `sweep`.
pub fn run(args: &SweepArgs) -> anyhow::Result<()> {
    // Usage first: one machine-readable stream per standard output.
    if args.out.is_none() && args.json.as_deref().is_some_and(|j| j.as_os_str() == "-") {
        return Err(UsageError(
            "--json - with the table on standard output would mix CSV and JSON in one stream: give --out FILE.csv, or --json FILE"
                .to_owned(),
        )
        .into());
    }
    crate::checks::plots_folder(args.plots.as_deref())?;
    if args.heatmap.is_some() && args.plots.is_none() {
        return Err(UsageError("--heatmap needs --plots DIR".to_owned()).into());
    }
    let threads = crate::limits::threads(args.threads)?;
    let prepared = PreparedSweep::load(&args.sweep)?;
    let inputs = vec![args.sweep.clone(), prepared.file.session_path.clone(), prepared.model.stroke.filtered.source.clone()];
    crate::checks::outputs_are_not(&inputs, &[("--out", args.out.as_deref()), ("--json", args.json.as_deref())])?;
    let data = DataReport::of(&prepared.model.stroke);
    let PreparedSweep { file, grid, correction, rigging, .. } = &prepared;
    // Everything that can be refused is refused before the table is written.
    let heat_axes = match (&args.plots, &args.heatmap) {
        (None, _) => None,
        (Some(_), Some(axes)) if axes.len() == 2 => Some((axis_index(grid, &axes[0])?, axis_index(grid, &axes[1])?)),
        (Some(_), Some(_)) => return Err(UsageError("--heatmap takes two axis names, e.g. r1_inboard,r2_inboard".to_owned()).into()),
        (Some(_), None) if grid.axes.len() >= 2 => Some((0, 1)),
        (Some(_), None) => anyhow::bail!("{}: a heat map needs two axes; the sweep has {}", args.sweep.display(), grid.axes.len()),
    };
    if heat_axes.is_some_and(|(x, y)| x == y) {
        return Err(UsageError("--heatmap needs two different axes".to_owned()).into());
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
    let summary = match &args.out {
        Some(path) => {
            let mut out = AtomicFile::create(path)?;
            let summary = run_sweep_observed(rigging, grid, threads, out.writer(), &progress)
                .with_context(|| format!("{}: writing the sweep table", path.display()))?;
            out.commit()?;
            summary
        }
        None => {
            let stdout = std::io::stdout();
            let mut writer = BufWriter::with_capacity(1 << 20, stdout.lock());
            match run_sweep_observed(rigging, grid, threads, &mut writer, &progress).and_then(|s| Ok(writer.flush().map(|()| s)?)) {
                Ok(summary) => summary,
                // `rowdyn sweep … | head`: the reader has all it wants.
                Err(RiggingError::Io(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => return Ok(()),
                Err(e) => return Err(anyhow::Error::new(e).context("cannot write the sweep table to standard output")),
            }
        }
    };
    bar.finish_and_clear();
    let best_on_bounds = summary
        .best
        .as_ref()
        .map(|best| {
            let end = |e: AxisEnd| if e == AxisEnd::Upper { "upper end" } else { "lower end" };
            grid.ends_on_bounds(&best.values).into_iter().map(|(axis, e)| format!("{axis} ({})", end(e))).collect()
        })
        .unwrap_or_default();
    if let (Some(dir), Some((x, y))) = (&args.plots, heat_axes) {
        let maps = sweep_maps(rigging, grid, x, y)?;
        let written = write_figures(&[maps.speed, maps.work], dir)?;
        crate::output::note!("wrote {}", written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "));
    }
    let refined =
        if args.refine { Some(refine_best(rigging, grid, &RefineOptions { threads, ..RefineOptions::default() })?) } else { None };
    let report = SweepReport {
        refined,
        best_on_bounds,
        sweep: args.sweep.clone(),
        session: file.session_path.clone(),
        calibrated: prepared.calibration.is_some(),
        correction: correction.clone(),
        notes: prepared.notes.clone(),
        threads,
        configurations_per_s: summary.configurations as f64 / summary.elapsed_s.max(1e-9),
        columns: grid.axes.iter().map(|a| a.column()).collect(),
        summary,
        data,
    };
    crate::finite::check_finite(&report)?;
    match &args.json {
        Some(target) => write_json(&report, target)?,
        None => print_summary(&report),
    }
    Ok(())
}

fn print_summary(report: &SweepReport) {
    let s = &report.summary;
    for note in &report.notes {
        crate::output::note!("note: {note}");
    }
    crate::output::note!(
        "{} configurations ({} feasible) in {:.2} s on {} threads ({:.0} configurations/s)",
        s.configurations,
        s.feasible,
        s.elapsed_s,
        report.threads,
        report.configurations_per_s
    );
    crate::output::note!(
        "baseline mean speed {:.4} m/s (rower motion: {}{})",
        s.baseline_mean_speed_mps,
        s.rower_motion,
        if report.calibrated { ", calibrated foot forces" } else { "" }
    );
    if let Some(best) = &s.best {
        let changes: Vec<String> = report.columns.iter().zip(&best.values).map(|(c, v)| format!("{c} {:+.1} cm", v * 100.0)).collect();
        crate::output::note!(
            "fastest: {} → {:.4} m/s ({:+.4} m/s), handle work {} J",
            changes.join(", "),
            best.mean_speed_mps,
            best.mean_speed_mps - s.baseline_mean_speed_mps,
            best.work_j.iter().map(|w| format!("{w:.0}")).collect::<Vec<_>>().join(" / ")
        );
        if let Some(r) = &report.refined {
            let axes: Vec<String> = r
                .axes
                .iter()
                .map(|a| {
                    let edge = match a.bound {
                        Bound::Lower => " (on the lower bound)",
                        Bound::Upper => " (on the upper bound)",
                        _ => "",
                    };
                    let axis = rowdyn::rigging::AxisName { seat: a.seat, param: a.param };
                    format!("{axis} {:+.2} cm{edge}", a.value_m * 100.0)
                })
                .collect();
            crate::output::note!("refined optimum: {} → {:.4} m/s", axes.join(", "), r.mean_speed_mps);
        }
        if !report.best_on_bounds.is_empty() {
            crate::output::note!(
                "  at the edge of the grid: {} — the optimum may lie beyond; widen those axes",
                report.best_on_bounds.join(", ")
            );
        }
    }
}
