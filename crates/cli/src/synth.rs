//! `rowdyn synth CREW.ron --out DIR [--format csv|powerline|powerline-export] [--markers equals|spreadsheet] [--gates-only]`.

use std::path::Path;

use rowdyn::signal::{Channel, ChannelKind, MarkerStyle};
use rowdyn_twin::{ExportStyle, Twin, TwinSpec};

/// Layout of the written data file.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Format {
    /// The canonical CSV of FORMAT.md.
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
            Format::PowerlineExport => twin.write_powerline_export_recording(out, &recording, markers.style())?,
        }
    } else {
        match format {
            Format::Csv => twin.write_session(out)?,
            Format::Powerline => twin.write_powerline_session(out)?,
            Format::PowerlineExport => twin.write_powerline_export(out, markers.style())?,
        }
    };
    eprintln!("wrote {}", manifest.display());
    Ok(())
}
