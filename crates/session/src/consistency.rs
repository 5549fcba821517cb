//! The sensor-fault checks on a loaded session (docs/model.md §2.10): the
//! raw recording's right after the plausibility screen, the averaged
//! model's after the energy checks. The checks themselves are
//! `rowdyn_dynamics::faults`; this is where loading calls them.

use rowdyn_dynamics::{faults, CrewModel, DynamicsError};
use rowdyn_signal::Recording;

use crate::{Manifest, SessionError};

/// Stuck stretches and duplicated channels of the freshly screened
/// `recording`: an error under `bad_data: Reject`; under `DropStrokes` the
/// stretches are excluded and each one is a note.
pub(crate) fn screen(manifest: &Manifest, recording: &mut Recording) -> Result<Vec<String>, SessionError> {
    let context = manifest.manifest_path.display().to_string();
    let report = faults::screen_faults(&manifest.crew, recording, manifest.bad_data, &context)?;
    Ok(report.excluded.iter().map(|f| format!("excluded: {f}")).collect())
}

/// The averaged model's consistency across channels.
pub(crate) fn check(model: &CrewModel, context: &str) -> Result<(), DynamicsError> {
    faults::check_model(model, context)
}
