//! `rowdyn synth CREW.ron --out DIR [--format csv|powerline] [--gates-only]`.

use std::path::Path;

use rowdyn_twin::{Twin, TwinSpec};

/// Layout of the written data file.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Format {
    /// The canonical CSV of FORMAT.md.
    Csv,
    /// A PowerLine "trace data" export (tab-separated, two header rows, ms).
    Powerline,
}

/// Simulates the twin and writes its session.
pub fn run(crew: &Path, out: &Path, format: Format, gates_only: bool) -> anyhow::Result<()> {
    let twin = Twin::new(TwinSpec::load(crew)?)?;
    let manifest = if gates_only {
        twin.write_gates_only_session(out, matches!(format, Format::Powerline))?
    } else {
        match format {
            Format::Csv => twin.write_session(out)?,
            Format::Powerline => twin.write_powerline_session(out)?,
        }
    };
    eprintln!("wrote {}", manifest.display());
    Ok(())
}
