//! `rowdyn synth CREW.ron --out DIR [--format csv|powerline] [--gates-only]`.

use std::path::Path;

use anyhow::Context;
use rowdyn_dynamics::{write_canonical_csv, Twin, TwinSpec};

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
            for channel in ["foot_fx", "foot_fz", "seat_pos", "seat_vel"] {
                recording.remove(&format!("r{}_{channel}", rower.seat));
            }
        }
        match format {
            Format::Powerline => twin.write_powerline_recording(out, &recording, truth.mean_speed_mps)?,
            Format::Csv => {
                std::fs::create_dir_all(out).with_context(|| format!("{}: cannot create", out.display()))?;
                let stem = out.file_name().map_or_else(|| "twin".to_owned(), |s| s.to_string_lossy().into_owned());
                write_canonical_csv(&recording, &out.join(format!("{stem}.csv")))?;
                let path = out.join(format!("{stem}.ron"));
                std::fs::write(&path, twin.manifest(&format!("{stem}.csv"), truth.mean_speed_mps))
                    .with_context(|| format!("{}: cannot write", path.display()))?;
                path
            }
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
