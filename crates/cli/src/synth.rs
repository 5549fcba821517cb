//! `rowdyn synth CREW.ron --out DIR [--format csv|powerline|powerline-export] [--markers equals|spreadsheet] [--gates-only]`.

use std::path::{Path, PathBuf};

use rowdyn::signal::MarkerStyle;
use rowdyn_twin::{ExportStyle, SessionLayout, Twin, TwinSpec};

/// Layout of the written data file.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Format {
    /// The canonical CSV of docs/formats.md.
    Csv,
    /// A PowerLine "trace data" export (tab-separated, two header rows, ms).
    Powerline,
    /// A whole PowerLine CSV export (sections: crew, rig, boat, pieces,
    /// PowerLine's per-stroke table from the twin's own strokes, Periodic
    /// data) with a small manifest giving only what the export lacks.
    PowerlineExport,
}

/// Section markers of a PowerLine CSV export.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Markers {
    /// `===== Crew Info`, as PowerLine writes them.
    Equals,
    /// `#ERROR!,Crew Info`, as after a spreadsheet opened and saved the file.
    Spreadsheet,
}

impl Markers {
    fn style(self) -> ExportStyle {
        let markers = match self {
            Markers::Equals => MarkerStyle::Equals,
            Markers::Spreadsheet => MarkerStyle::Spreadsheet,
        };
        ExportStyle { markers, separator: ',' }
    }
}

/// Simulates the twin and writes its session.
pub fn run(crew: &Path, out: &Path, format: Format, markers: Markers, gates_only: bool) -> anyhow::Result<()> {
    let spec = TwinSpec::load(crew)?;
    check_size(crew, &spec)?;
    crate::checks::plots_folder(Some(out))?;
    refuse_own_crew_file(crew, out, &spec.name, layout(format, markers))?;
    crate::output::watch_folder(out);
    let spinner = crate::progress::spinner(&format!("simulating and writing {}", spec.name));
    let result = write(out, format, markers, gates_only, spec);
    spinner.finish_and_clear();
    result
}

/// The twin's files in `layout`.
fn layout(format: Format, markers: Markers) -> SessionLayout {
    match format {
        Format::Csv => SessionLayout::Csv,
        Format::Powerline => SessionLayout::PowerLineTrace,
        Format::PowerlineExport => SessionLayout::PowerLineExport(markers.style()),
    }
}

/// `rowdyn synth twin.ron --out .`: a twin named like its file would write
/// its manifest over the crew file it was made from.
fn refuse_own_crew_file(crew: &Path, out: &Path, name: &str, layout: SessionLayout) -> anyhow::Result<()> {
    let files = layout.files(name);
    let written: Vec<PathBuf> = [files.data, files.manifest, files.truth].iter().map(|f| out.join(f)).collect();
    for path in &written {
        crate::output::refuse_inputs(path, "--out", &[crew.to_owned()])?;
    }
    Ok(())
}

/// Bounded work: the recording a twin asks for must fit the limits
/// (`--max-samples`) and a logger's sample rate.
fn check_size(crew: &Path, spec: &TwinSpec) -> anyhow::Result<()> {
    let max_rate = rowdyn::signal::Plausibility::default().max_sample_rate_hz;
    let fs = spec.sample_rate_hz;
    if !(fs.is_finite() && fs > 0.0 && fs <= max_rate) {
        anyhow::bail!(
            "{}: sample_rate_hz = {fs}: a logger records at most {max_rate} Hz (and rowdyn would refuse to read it back)",
            crew.display()
        );
    }
    let duration: f64 = if spec.pieces.is_empty() { spec.duration_s } else { spec.pieces.iter().map(|p| p.duration_s).sum() };
    let limit = crate::limits::get().max_samples;
    let samples = duration * fs;
    if !(samples.is_finite() && samples <= limit as f64) {
        anyhow::bail!(
            "{}: {duration} s at {fs} Hz is {samples:.3e} samples, more than the limit of {limit} (raise it with --max-samples N)",
            crew.display()
        );
    }
    Ok(())
}

fn write(out: &Path, format: Format, markers: Markers, gates_only: bool, spec: TwinSpec) -> anyhow::Result<()> {
    let twin = Twin::new(spec)?;
    let manifest = if gates_only {
        twin.write_gates_only_session(out, layout(format, markers))?
    } else {
        match format {
            Format::Csv => twin.write_session(out)?,
            Format::Powerline => twin.write_powerline_session(out)?,
            Format::PowerlineExport => twin.write_powerline_export(out, markers.style())?,
        }
    };
    crate::output::note!("wrote {}", manifest.display());
    Ok(())
}
