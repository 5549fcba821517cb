//! `rowdyn synth CREW.ron --out DIR [--format csv|powerline] [--gates-only]`.

use std::path::Path;

use rowdyn::signal::{Channel, ChannelKind};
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
        let (mut recording, truth) = twin.record_outing()?;
        for rower in &twin.crew.rowers {
            for kind in ChannelKind::ROWER {
                recording.remove(&Channel::rower(kind, rower.seat));
            }
        }
        match format {
            Format::Powerline => twin.write_powerline_recording(out, &recording, truth.mean_speed_mps)?,
            Format::Csv => twin.write_csv_recording(out, &recording, truth.mean_speed_mps)?,
        }
    } else {
        match format {
            Format::Csv => twin.write_session(out)?,
            Format::Powerline => twin.write_powerline_session(out)?,
        }
    };
    eprintln!("wrote {}", manifest.display());
    Ok(())
}
