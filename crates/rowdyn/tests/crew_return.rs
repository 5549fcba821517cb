//! The crew's return error is a check with a stated bound (docs/model.md
//! §9, "Bounds that stop an answer"): within it on every shipped gate-only
//! twin of a real logger, a named finding with its causes ranked on a
//! made-up crew whose accelerometer lags its gates by 100 ms, and then mode
//! `Hydrodynamic` declines where the speed is estimated.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use std::path::PathBuf;

use rowdyn::dynamics::{CrewModel, Provenance, ReturnInput};
use rowdyn::rigging::{Mode, RiggingModel, RiggingOptions};
use rowdyn::{OpenOptions, Session};

fn sessions() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/sessions"))
}

/// Every shipped `*_real*` session: its manifests and its bare exports.
fn real_sessions() -> Vec<PathBuf> {
    let mut found = Vec::new();
    for dir in std::fs::read_dir(sessions()).unwrap() {
        let dir = dir.unwrap().path();
        if !dir.file_name().unwrap().to_string_lossy().contains("_real") {
            continue;
        }
        for file in std::fs::read_dir(&dir).unwrap() {
            let file = file.unwrap().path();
            if file.extension().is_some_and(|e| e == "ron") || file.file_name().unwrap().to_string_lossy().ends_with("_real.txt") {
                found.push(file);
            }
        }
    }
    found.sort();
    found
}

fn hydrodynamic(model: &CrewModel) -> Result<RiggingModel, String> {
    RiggingModel::for_crew_motion(model, RiggingOptions { mode: Mode::Hydrodynamic, ..RiggingOptions::default() })
        .map_err(|e| e.to_string())
}

#[test]
fn every_real_twin_returns_within_its_bound() {
    let files = real_sessions();
    assert!(files.len() >= 8, "{files:?}");
    assert!(files.iter().any(|f| f.extension().is_some_and(|e| e == "txt")), "a bare export among them");
    for file in files {
        let session = Session::open(&file, &OpenOptions::default()).unwrap();
        let model = session.model().unwrap();
        let check = model.crew_return_check();
        let total = model.crew_total();
        assert!((check.return_error_m - total.return_error_m).abs() < 1e-9, "{file:?}: the check's U(T) is the crew method's");
        assert!(check.within && check.return_error_m.abs() <= check.bound_m, "{file:?}: {}", check.message);
        assert!(check.message.contains("within its bound") && check.causes.is_empty(), "{file:?}: {}", check.message);
        // The bound is the floor and the parts combined, every input stated.
        let rss = (rowdyn::dynamics::RETURN_FLOOR_M.powi(2) + check.parts.iter().map(|p| p.change_m.powi(2)).sum::<f64>()).sqrt();
        assert!((rss - check.bound_m).abs() < 1e-12 && check.parts.len() >= 7, "{file:?}");
        assert!(check.parts.windows(2).all(|w| w[0].change_m >= w[1].change_m), "largest part first");
        if model.constants.v_avg_source == Provenance::Estimated {
            hydrodynamic(model).unwrap_or_else(|e| panic!("{file:?}: {e}"));
        }
    }
}

/// The bare real eight with its accelerometer 100 ms behind its gate
/// channels (two logger streams out of step), the mean speed chosen again
/// (`given`: as the manifest's `v_avg`).
fn lagging_accelerometer(given: Option<f64>) -> CrewModel {
    let session = Session::open(&sessions().join("m8+_20_real/m8__20_real.txt"), &OpenOptions::default()).unwrap();
    let model = session.model().unwrap();
    let mut stroke = model.stroke.clone();
    let lag = (0.1 / stroke.dt_s()).round() as usize;
    for series in [&mut stroke.boat_accel, &mut stroke.boat_velocity] {
        series.rotate_right(lag);
    }
    let mut constants = session.constants().clone();
    if let Some(v) = given {
        constants.v_avg = v;
        constants.v_avg_source = Provenance::Manifest;
    }
    CrewModel::from_stroke(session.crew(), &constants, stroke).unwrap()
}

#[test]
fn a_crew_that_does_not_come_back_is_a_finding_and_hydrodynamic_declines() {
    let model = lagging_accelerometer(None);
    assert_eq!(model.constants.v_avg_source, Provenance::Estimated);
    let check = model.crew_return_check();
    assert!(!check.within && check.return_error_m.abs() > check.bound_m, "{}", check.message);
    assert!(check.message.starts_with("finding:") && check.message.contains("beyond its bound"), "{}", check.message);
    // Its causes, ranked by how far each input must move in units of its uncertainty.
    assert!(check.causes.len() >= 3, "{:?}", check.causes);
    assert!(check.causes.windows(2).all(|w| w[0].uncertainties <= w[1].uncertainties));
    for input in [ReturnInput::MeanSpeed, ReturnInput::DragC1, ReturnInput::GateForceScale] {
        let cause = check.causes.iter().find(|c| c.input == input).unwrap_or_else(|| panic!("{input:?} in {:?}", check.causes));
        assert!(cause.uncertainties > 1.0, "{input:?}: a move within its uncertainty would have been within the bound");
    }
    // Each cause does close it.
    let v = check.causes.iter().find(|c| c.input == ReturnInput::MeanSpeed).unwrap();
    let closed = model.crew_return_error_with(&rowdyn::dynamics::InputShift::NONE, 0.0, v.shift);
    assert!(closed.abs() < 1e-6, "{closed}");
    let total = model.crew_total();
    assert!((total.closing_v_avg_mps.unwrap() - model.constants.v_avg - v.shift).abs() < 1e-9, "the closed form's v_avg");
    // Hydrodynamic declines with the finding as its reason; the §7 modes still answer.
    let err = hydrodynamic(&model).unwrap_err();
    assert!(err.contains("mode Hydrodynamic declines") && err.contains("the crew's centre of mass"), "{err}");
    let thesis = RiggingModel::for_crew_motion(&model, RiggingOptions { mode: Mode::ForceConstrained, ..RiggingOptions::default() });
    assert!(thesis.is_ok());
    // The analysis carries it, named.
    let analysis = rowdyn::analyse(&model, &rowdyn::dynamics::AnalysisOptions::default());
    let total = analysis.rower_motion.crew.crew_total.as_ref().unwrap();
    assert!(total.describe().starts_with("finding:"), "{}", total.describe());
    assert_eq!(total.return_check.as_ref().map(|c| c.within), Some(false));
    assert!(analysis.notes.iter().any(|n| n.starts_with("finding: the crew's centre of mass")), "{:?}", analysis.notes);
}

#[test]
fn with_a_given_speed_the_finding_stays_a_warning() {
    let estimated = lagging_accelerometer(None);
    let model = lagging_accelerometer(Some(estimated.constants.v_avg));
    assert_eq!(model.constants.v_avg_source, Provenance::Manifest);
    let check = model.crew_return_check();
    assert!(!check.within, "{}", check.message);
    assert!(check.message.contains("from the manifest"), "{}", check.message);
    if let Err(e) = hydrodynamic(&model) {
        assert!(!e.contains("the crew's centre of mass"), "a given speed is the user's: {e}");
    }
}
