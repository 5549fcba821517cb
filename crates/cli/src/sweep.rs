//! `rowdyn sweep SWEEP.ron`: a rigging grid, evaluated in parallel, streamed to CSV.

use std::io::{BufWriter, IsTerminal, Write};
use std::path::PathBuf;

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use rowdyn::dynamics::FootCorrection;
use rowdyn::rigging::{refine_best, AxisEnd, Bound, RefineOptions, RefinedBest, SweepSummary};
use rowdyn::PreparedSweep;
use serde::Serialize;

use crate::output::write_json;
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
}

/// Runs `sweep`.
pub fn run(args: &SweepArgs) -> anyhow::Result<()> {
    let prepared = PreparedSweep::load(&args.sweep)?;
    let PreparedSweep { file, grid, correction, rigging, .. } = &prepared;
    let threads = args.threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from)).max(1);
    let total = grid.configurations();
    let bar = if std::io::stderr().is_terminal() {
        let bar = ProgressBar::new(total);
        if let Ok(style) = ProgressStyle::with_template("{spinner} {bar:40} {pos}/{len} configurations · {per_sec} · eta {eta}") {
            bar.set_style(style);
        }
        bar
    } else {
        ProgressBar::hidden()
    };
    let progress = |done: u64| bar.set_position(done);
    let summary = match &args.out {
        Some(path) => {
            let file = std::fs::File::create(path).with_context(|| format!("{}: cannot create", path.display()))?;
            let mut writer = BufWriter::with_capacity(1 << 20, file);
            let summary = prepared.run(threads, &mut writer, &progress)?;
            writer.flush().with_context(|| format!("{}: cannot write", path.display()))?;
            summary
        }
        None => {
            let stdout = std::io::stdout();
            let mut writer = BufWriter::with_capacity(1 << 20, stdout.lock());
            let summary = prepared.run(threads, &mut writer, &progress)?;
            writer.flush().context("cannot write to standard output")?;
            summary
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
    if let Some(dir) = &args.plots {
        let (x, y) = match &args.heatmap {
            Some(axes) if axes.len() == 2 => (axis_index(grid, &axes[0])?, axis_index(grid, &axes[1])?),
            Some(_) => anyhow::bail!("--heatmap takes two axis names, e.g. r1_inboard,r2_inboard"),
            None if grid.axes.len() >= 2 => (0, 1),
            None => anyhow::bail!("{}: a heat map needs two axes; the sweep has {}", args.sweep.display(), grid.axes.len()),
        };
        if x == y {
            anyhow::bail!("--heatmap needs two different axes");
        }
        let maps = sweep_maps(rigging, grid, x, y)?;
        let written = write_figures(&[maps.speed, maps.work], dir)?;
        eprintln!("wrote {}", written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "));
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
    };
    match &args.json {
        Some(target) => write_json(&report, target)?,
        None => print_summary(&report),
    }
    Ok(())
}

fn print_summary(report: &SweepReport) {
    let s = &report.summary;
    for note in &report.notes {
        eprintln!("note: {note}");
    }
    eprintln!(
        "{} configurations ({} feasible) in {:.2} s on {} threads ({:.0} configurations/s)",
        s.configurations, s.feasible, s.elapsed_s, report.threads, report.configurations_per_s
    );
    eprintln!(
        "baseline mean speed {:.4} m/s (rower motion: {}{})",
        s.baseline_mean_speed_mps,
        s.rower_motion,
        if report.calibrated { ", calibrated foot forces" } else { "" }
    );
    if let Some(best) = &s.best {
        let changes: Vec<String> = report.columns.iter().zip(&best.values).map(|(c, v)| format!("{c} {:+.1} cm", v * 100.0)).collect();
        eprintln!(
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
            eprintln!("refined optimum: {} → {:.4} m/s", axes.join(", "), r.mean_speed_mps);
        }
        if !report.best_on_bounds.is_empty() {
            eprintln!("  at the edge of the grid: {} — the optimum may lie beyond; widen those axes", report.best_on_bounds.join(", "));
        }
    }
}
