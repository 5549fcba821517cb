//! `rowdyn sweep SWEEP.ron`: a rigging grid, evaluated in parallel, streamed to CSV.

use std::io::{BufWriter, Write};
use std::path::PathBuf;

use anyhow::Context;
use rowdyn::rigging::{Bound, EnergyAudit, Mode, RefinedBest, RiggingError, SweepProgress};
use rowdyn::table::change_text;
use rowdyn::{PreparedSweep, SweepReport};

use crate::output::{write_json, AtomicFile, UsageError};
use crate::report::write_figures;

/// Arguments of `sweep`.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// The sweep file (RON, docs/formats.md).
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
            None => {
                for line in crate::assumed::lines(&report.assumed) {
                    crate::output::note!("{line}");
                }
                crate::output::note!(
                    "mode {} · baseline mean speed {:.4} m/s · {} evaluations",
                    report.mode.name(),
                    report.baseline_mean_speed_mps,
                    report.optimised.evaluations
                );
                print_refined("optimum", &report.optimised, report.baseline_mean_speed_mps);
            }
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
    let summary = match &args.out {
        Some(path) => {
            let mut out = AtomicFile::create(path)?;
            let summary = prepared
                .run_observed(&columns, threads, out.writer(), &progress)
                .with_context(|| format!("{}: writing the sweep table", path.display()))?;
            out.commit()?;
            summary
        }
        None => {
            let stdout = std::io::stdout();
            let mut writer = BufWriter::with_capacity(1 << 20, stdout.lock());
            match prepared.run_observed(&columns, threads, &mut writer, &progress).and_then(|s| Ok(writer.flush().map(|()| s)?)) {
                Ok(summary) => summary,
                // `rowdyn sweep … | head`: the reader has all it wants.
                Err(RiggingError::Io(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => return Ok(()),
                Err(e) => return Err(anyhow::Error::new(e).context("cannot write the sweep table to standard output")),
            }
        }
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
        None => print_summary(&report),
    }
    Ok(())
}

fn print_summary(report: &SweepReport) {
    let s = &report.summary;
    for line in crate::assumed::lines(&report.assumed) {
        crate::output::note!("{line}");
    }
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
        "mode {} · baseline {:.4} m/s (rower motion: {}{})",
        s.mode.name(),
        s.baseline_mean_speed_mps,
        s.rower_motion,
        if report.calibrated { ", calibrated foot forces" } else { "" }
    );
    if let Some(a) = &s.baseline_audit {
        crate::output::note!("  baseline energy per stroke: {}", audit_line(a));
    }
    match &s.speed_band {
        Some(b) if b.skipped.is_none() => crate::output::note!(
            "  every row also solved at the mean speed's band ends {:.3} and {:.3} m/s (columns mean_speed_change_low_mps, mean_speed_change_high_mps)",
            b.low_mps,
            b.high_mps
        ),
        Some(b) => crate::output::note!("  no band for the changes: {}", b.skipped.as_deref().unwrap_or_default()),
        None => {}
    }
    if s.energy_creating > 0 {
        crate::output::note!(
            "  {} of {} feasible configurations create energy (implied blade slip < 0, or a closure beyond 1 % of W_handle: column creates_energy): \
             their speed is not paid for by an energy balance",
            s.energy_creating, s.feasible
        );
    }
    if let Some(best) = &s.best {
        let changes: Vec<String> =
            report.columns.iter().zip(&best.values).zip(&report.params).map(|((c, v), p)| format!("{c} {}", change_text(*p, *v))).collect();
        crate::output::note!(
            "fastest: {} → {:.4} m/s ({:+.4} m/s)",
            changes.join(", "),
            best.mean_speed_mps,
            best.mean_speed_mps - s.baseline_mean_speed_mps
        );
        crate::output::note!("  handle work {} J", best.work_j.iter().map(|w| format!("{w:.0}")).collect::<Vec<_>>().join(" / "));
        if let Some(band) = &best.mean_speed_change_band {
            crate::output::note!("  over the mean speed's band: {}", band_text(band));
        }
        if let Some(a) = &best.audit {
            crate::output::note!("  its energy per stroke: {}", audit_line(a));
        }
        if let Some(half) = best.gain_at_half_step_mps {
            crate::output::note!("{}", resolution_line(best.mean_speed_mps - s.baseline_mean_speed_mps, half));
        }
        if let Some(r) = &report.refined {
            print_refined("refined optimum", r, s.baseline_mean_speed_mps);
        }
        if !report.best_on_bounds.is_empty() {
            crate::output::note!(
                "  at the edge of the grid: {} — the optimum may lie beyond; widen those axes",
                report.best_on_bounds.join(", ")
            );
        }
    }
}

/// One line of an energy audit (docs/model.md §8).
fn audit_line(a: &EnergyAudit) -> String {
    let mut line = format!(
        "W_handle {:.1} J = W_slip {:.1} + W_drag {:.1} + W_crew {:.1} (closure {:+.2e} J), W_prop {:.1} J",
        a.w_handle_j, a.w_slip_j, a.w_drag_j, a.w_crew_j, a.closure_j, a.w_prop_j
    );
    if let Some(r) = a.blade_law_ratio {
        line.push_str(&format!(", blade-law ratio {r:.3}"));
    }
    if a.creates_energy {
        line.push_str(&format!(
            " — CREATES ENERGY (implied slip {:.1} J, closure {:+.1} % of W_handle)",
            a.implied_slip_j,
            100.0 * a.closure_share()
        ));
    }
    line
}

/// Whether a gain solved at the model's steps (`gain`) and at half of
/// them (`half`) is within the simulation's resolution: the half-step gain
/// no more than twice what the steps moved it (or of the other sign).
fn within_resolution(gain: f64, half: f64) -> bool {
    half.abs() <= 2.0 * (gain - half).abs()
}

/// The gain of a `Hydrodynamic` answer checked at half the simulation's
/// steps, and whether that leaves it distinguishable from no change.
fn resolution_line(gain: f64, half: f64) -> String {
    let moved = (gain - half).abs();
    let mut line = format!("  at half the simulation's steps: {half:+.4} m/s (the steps move this gain by {moved:.1e} m/s)");
    if within_resolution(gain, half) {
        line.push_str(" — within the simulation's resolution: the model cannot tell it from the session's rigging");
    }
    line
}

/// A change's band over the mean speed's band, "not resolved" when it spans zero.
fn band_text(band: &rowdyn::rigging::ChangeBand) -> String {
    let verdict = if band.resolved() { "" } else { " — not resolved: the band spans zero, the data cannot tell whether it is faster" };
    format!("{:+.4} … {:+.4} m/s{verdict}", band.low_mps, band.high_mps)
}

fn print_refined(label: &str, r: &RefinedBest, baseline: f64) {
    let axes: Vec<String> = r
        .axes
        .iter()
        .map(|a| {
            let edge = match a.bound {
                Bound::Lower => " (on the lower bound)",
                Bound::Upper => " (on the upper bound)",
                _ => "",
            };
            format!("{} {}{edge}", a.name(), change_text(a.param, a.value_m))
        })
        .collect();
    crate::output::note!("{label}: {} → {:.4} m/s ({:+.4} m/s)", axes.join(", "), r.mean_speed_mps, r.mean_speed_mps - baseline);
    if let Some(band) = &r.mean_speed_change_band {
        crate::output::note!("  over the mean speed's band: {}", band_text(band));
    }
    if let Some(a) = &r.audit {
        crate::output::note!("  its energy per stroke: {}", audit_line(a));
    }
    if let Some(half) = r.gain_at_half_step_mps {
        crate::output::note!("{}", resolution_line(r.mean_speed_mps - baseline, half));
        let start = &r.grid_best;
        if let (Some(start_half), true) = (start.gain_at_half_step_mps, start.values != r.values) {
            // The search moved on from its start: by more than the steps could?
            let (ahead, ahead_half) = (r.mean_speed_mps - start.mean_speed_mps, half - start_half);
            if ahead_half <= 0.0 || within_resolution(ahead, ahead_half) {
                crate::output::note!(
                    "  its gain over its start ({ahead:+.1e} m/s; {ahead_half:+.1e} at half the steps) is within the simulation's resolution: \
                     the model cannot tell the two apart"
                );
            }
        }
    }
    if r.axes.iter().any(|a| a.bound.on_bound()) {
        crate::output::note!("  an axis on a bound: the optimum may lie beyond the range searched");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_gain_the_steps_could_make_is_within_the_resolution() {
        let clear = resolution_line(0.0165, 0.01652);
        assert!(clear.contains("+0.0165 m/s") && clear.contains("2.0e-5 m/s") && !clear.contains("resolution"), "{clear}");
        // The half-step gain no more than twice what the steps moved it, or of the other sign.
        assert!(resolution_line(3e-4, 1.5e-4).contains("within the simulation's resolution"));
        assert!(resolution_line(1e-4, -2e-5).contains("within the simulation's resolution"));
    }
}
