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
    squad_of_twins("w4x_34.ron", "quad", sessions, 32.0)
}

/// A squad of `sessions × 8` sweep rowers (half port, half starboard by the
/// eight's alternating rig) from the shipped eight twin `m8+_36`, recorded
/// at 35, 36, 37, … str/min, as [`lineup_squad`] varies its quads.
pub fn sweep_lineup_squad(sessions: usize) -> Vec<rowdyn_rigging::lineup::LineupRower> {
    squad_of_twins("m8+_36.ron", "eight", sessions, 35.0)
}

/// The rowers of `sessions` recordings of the fixture twin `file` with
/// slipping blades (`C2 = 60`): session `s` is named `{tag}_{s}`, rows at
/// `first_rate_spm` plus `s mod 3` str/min with its own noise seed, and
/// every rower `s{s}r{k}` has her own mass, peak force and force skew;
/// each session analysed, calibrated and its rowers taken out of it.
pub fn squad_of_twins(file: &str, tag: &str, sessions: usize, first_rate_spm: f64) -> Vec<rowdyn_rigging::lineup::LineupRower> {
    let mut squad = Vec::new();
    for s in 0..sessions {
        let mut spec = twin_spec(file);
        spec.name = format!("{tag}_{s}");
        spec.rate_spm = first_rate_spm + (s % 3) as f64;
        spec.seed = 40 + s as u64;
        spec.blade = Some(rowdyn_twin::TwinBlade { law: rowdyn_dynamics::BladeLaw::Pope, c2_n_s2_per_m2: 60.0 });
        let crew = spec.rowers.len();
        for (k, r) in spec.rowers.iter_mut().enumerate() {
            let j = (s * crew + k) as f64;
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
        squad.extend(rowdyn_rigging::lineup::LineupRower::from_session(&model, &rigging, &format!("{tag}_{s}")).expect("rowers"));
    }
    squad
}

/// The shipped gate-only eight at 28 str/min (`m8+_28_gates`) with a 3⁸ grid
/// of every seat's inboard −1/0/+1 cm in mode `Hydrodynamic`, prepared as
/// `rowdyn sweep` prepares it (a sweep file in a scratch folder).
pub fn eight_hydro_sweep() -> rowdyn::PreparedSweep {
    let session = fixtures().join("sessions/m8+_28_gates/m8__28_gates_powerline.ron");
    let axes: String = (1..=8).map(|seat| format!("        Axis(rower: {seat}, param: Inboard, values: [-0.01, 0.0, 0.01]),\n")).collect();
    let text = format!("Sweep(\n    session: {session:?},\n    calibrate: false,\n    grid: [\n{axes}    ],\n    mode: Hydrodynamic,\n)\n");
    let path = scratch("eight-hydro").join("inboard_Hydrodynamic.ron");
    std::fs::write(&path, text).expect("sweep file");
    rowdyn::PreparedSweep::load(&path).expect("the eight's sweep")
}
