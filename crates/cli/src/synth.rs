//! `rowdyn synth CREW.ron --out DIR`.

use std::path::Path;

use rowdyn_dynamics::{Twin, TwinSpec};

/// Simulates the twin and writes its session.
pub fn run(crew: &Path, out: &Path) -> anyhow::Result<()> {
    let twin = Twin::new(TwinSpec::load(crew)?)?;
    let manifest = twin.write_session(out)?;
    eprintln!("wrote {} (+ CSV and truth.json)", manifest.display());
    Ok(())
}
