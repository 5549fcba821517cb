#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(dead_code, missing_docs)]
use std::path::PathBuf;

use rowdyn_dynamics::{CrewModel, CrewStroke, FootCorrection, ProcessSettings, Session};
use rowdyn_rigging::{Axis, Grid, Param};

pub fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/sessions").join(name)
}

pub fn model(dir: &str, file: &str) -> CrewModel {
    let session = Session::load(&fixture(dir).join(file)).expect("session");
    let stroke = CrewStroke::from_recording(&session.crew, &session.recording, &ProcessSettings::default()).expect("stroke");
    CrewModel::new(&session.crew, &session.constants, stroke).expect("model")
}

pub fn lw2x() -> CrewModel {
    model("lw2x_32", "lw2x_32.ron")
}

/// The calibrated correction of the lw2x_32 twin (until the calibration crate lands).
pub fn lw2x_correction() -> FootCorrection {
    FootCorrection { gain: vec![0.99, 0.947], offset_n: vec![-43.5, -52.1] }
}

/// Thesis table 6.3: inboard −4/0/+4 cm for both rowers of the double.
pub fn inboard_grid() -> Grid {
    let v = vec![-0.04, 0.0, 0.04];
    Grid::new(
        vec![Axis { rower: 1, param: Param::Inboard, values: v.clone() }, Axis { rower: 2, param: Param::Inboard, values: v }],
        &[1, 2],
        1000,
    )
    .unwrap()
}
