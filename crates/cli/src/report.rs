//! `rowdyn report SESSION.ron --out DIR [--sweep SWEEP.ron]`, and the figures
//! of `analyze --plots` and `sweep --plots` written into a folder.

use std::path::{Path, PathBuf};

use anyhow::Context;
use rowdyn::dynamics::CoachSettings;
use rowdyn::{OpenOptions, Session};
use rowdyn_report::{Figure, ReportFile};

/// Arguments of `report`.
#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// The session manifest, or a whole PowerLine CSV export.
    session: PathBuf,
    /// Output folder (created).
    #[arg(long)]
    out: PathBuf,
    /// Add a rigging section from this sweep file.
    #[arg(long, value_name = "SWEEP.ron")]
    sweep: Option<PathBuf>,
    /// Bootstrap resamples for the calibration's confidence intervals (0: none).
    #[arg(long, default_value_t = 200)]
    resamples: usize,
    /// The gate force (N, ⊥ the oar) at which the coach's table's slips
    /// start and end; default 100 N sculling, 200 N sweep.
    #[arg(long, value_name = "N", value_parser = crate::checks::slip_threshold)]
    slip_threshold_n: Option<f64>,
    /// The cap on `--resamples`.
    #[command(flatten)]
    pub caps: crate::limits::ResampleCap,
}

/// Runs `report`.
pub fn run(args: &ReportArgs) -> anyhow::Result<()> {
    crate::limits::check_resamples("--resamples", args.resamples)?;
    crate::checks::plots_folder(Some(&args.out))?;
    // A page or figure named like an input in the same folder is refused
    // (the rule of every file output, [`crate::output::protect_inputs`]).
    let mut inputs = crate::checks::session_inputs(std::slice::from_ref(&args.session));
    if let Some(sweep) = &args.sweep {
        inputs.push(sweep.clone());
        if let Ok(file) = rowdyn::rigging::SweepFile::load(sweep) {
            inputs.extend(crate::checks::session_inputs(std::slice::from_ref(&file.session_path)));
        }
    }
    crate::checks::outputs_are_not(&inputs, &[])?;
    let coach = crate::checks::coach(args.slip_threshold_n);
    let page = build(&args.session, &args.out, args.sweep.as_deref(), args.resamples, &coach)?;
    crate::output::note!("wrote {}", page.display());
    Ok(())
}

/// Builds the whole report of the session at `session` into `out`; returns the page's path.
pub fn build(session: &Path, out: &Path, sweep: Option<&Path>, resamples: usize, coach: &CoachSettings) -> anyhow::Result<PathBuf> {
    let session = Session::open(session, &OpenOptions::default())?;
    crate::output::protect_inputs(&session.inputs());
    let files = rowdyn_report::session_report(&session, sweep, resamples, coach)?.render()?;
    write_files(&files, out)?;
    Ok(out.join("index.html"))
}

/// Writes every file into `dir` (created); returns their paths.
fn write_files(files: &[ReportFile], dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create the folder", dir.display()))?;
    files
        .iter()
        .map(|f| {
            let path = dir.join(&f.name);
            crate::output::write_file(&path, f.contents.as_bytes()).with_context(|| format!("{}: cannot write", path.display()))?;
            Ok(path)
        })
        .collect()
}

/// Writes every figure as `DIR/NAME.svg`; returns the paths.
pub fn write_figures(figures: &[Figure], dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let files = figures
        .iter()
        .map(|f| Ok(ReportFile { name: format!("{}.svg", f.name), contents: f.checked_svg()? }))
        .collect::<Result<Vec<_>, rowdyn_report::ReportError>>()?;
    write_files(&files, dir)
}
