//! Shared set-up of the rowdyn benchmarks (`cargo bench -p rowdyn-benches`):
//! the fixture sessions, loaded and modelled once outside the timed loops.

use std::path::{Path, PathBuf};

use rowdyn_dynamics::{CrewModel, ProcessSettings};

use rowdyn_session::Session;
use rowdyn_twin::TwinSpec;

/// The workspace's `fixtures/` folder.
pub fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures")
}

/// A fixture twin crew by file name, e.g. `lw2x_32.ron`.
pub fn twin_spec(name: &str) -> TwinSpec {
    TwinSpec::load(&fixtures().join("twins").join(name)).expect("fixture twin")
}

/// A fixture session, e.g. `lw2x_32/lw2x_32.ron`, loaded and modelled.
pub fn session_model(path: &str) -> (Session, CrewModel) {
    let session = Session::load(&fixtures().join("sessions").join(path)).expect("fixture session");
    let model = session.crew_model(&ProcessSettings::default()).expect("model");
    (session, model)
}

/// A fresh temporary folder for a benchmark's files.
pub fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rowdyn-bench-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

/// A squad of `sessions × 4` scullers for virtual seat racing: the shipped
/// quad twin `w4x_34` with slipping blades (`C2 = 60`) recorded `sessions`
/// times at 32, 33, 34, … str/min, every copy's rowers with other masses,
/// peak forces and force shapes, each session analysed, calibrated and its
/// rowers taken out of it (docs/model.md §8, "A crew from rowers recorded apart").
pub fn lineup_squad(sessions: usize) -> Vec<rowdyn_rigging::lineup::LineupRower> {
    let mut squad = Vec::new();
    for s in 0..sessions {
        let mut spec = twin_spec("w4x_34.ron");
        spec.name = format!("quad_{s}");
        spec.rate_spm = 32.0 + (s % 3) as f64;
        spec.seed = 40 + s as u64;
        spec.blade = Some(rowdyn_twin::TwinBlade { law: rowdyn_dynamics::BladeLaw::Pope, c2_n_s2_per_m2: 60.0 });
        for (k, r) in spec.rowers.iter_mut().enumerate() {
            let j = (s * 4 + k) as f64;
            r.name = format!("s{s}r{k}");
            r.mass_kg += (j * 3.7) % 9.0 - 4.0;
            r.stroke.peak_handle_force_n += (j * 17.0) % 60.0 - 30.0;
            r.stroke.force_skew = -0.2 + (j * 0.13) % 0.6;
        }
        let twin = rowdyn_twin::Twin::new(spec).expect("twin");
        let (recording, truth) = twin.record().expect("recording");
        let mut constants = twin.constants.clone();
        constants.v_avg = truth.mean_speed_mps;
        constants.v_avg_source = rowdyn_dynamics::Provenance::Manifest;
        let stroke = rowdyn_dynamics::CrewStroke::from_recording(&twin.crew, &recording, &ProcessSettings::default()).expect("stroke");
        let model = CrewModel::new(&twin.crew, &constants, stroke).expect("model");
        let correction =
            rowdyn_calibration::calibrate(&model, &rowdyn_calibration::CalibrationSettings::default()).expect("calibration").correction();
        let rigging = rowdyn_rigging::RiggingModel::with_options(&model, &correction, rowdyn_rigging::RiggingOptions::default())
            .expect("hydrodynamic model");
        squad.extend(rowdyn_rigging::lineup::LineupRower::from_session(&model, &rigging, &format!("quad_{s}")).expect("rowers"));
    }
    squad
}
