#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(dead_code, missing_docs)]
use std::path::PathBuf;

use rowdyn_dynamics::{CrewModel, CrewStroke, FootCorrection, ProcessSettings, Seat};
use rowdyn_rigging::{Axis, CrewChange, Grid, Param, RiggingChange};
use rowdyn_session::Session;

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
    FootCorrection::from_gains_offsets(&lw2x().crew, &[0.99, 0.947], &[-43.5, -52.1]).expect("a correction")
}

/// Thesis table 6.3: inboard −4/0/+4 cm for both rowers of the double.
pub fn inboard_grid() -> Grid {
    let v = vec![-0.04, 0.0, 0.04];
    Grid::new(vec![Axis::new(seat(1), Param::Inboard, v.clone()), Axis::new(seat(2), Param::Inboard, v)], &[seat(1), seat(2)], 1000)
        .unwrap()
}

/// Both rowers' inboard and foot stretcher, wide enough that the stroke
/// rower's stretcher runs out of reach at one end (infeasible rows with
/// reasons); `steps` values an axis.
pub fn wide_grid(steps: usize) -> Grid {
    let axis = |s: usize, param: Param, lo: f64, hi: f64| {
        Axis::new(seat(s), param, (0..steps).map(|k| lo + (hi - lo) * k as f64 / (steps - 1) as f64).collect())
    };
    Grid::new(
        vec![
            axis(1, Param::Inboard, -0.04, 0.04),
            axis(1, Param::FootStretcher, -0.05, 0.05),
            axis(2, Param::Inboard, -0.04, 0.04),
            axis(2, Param::FootStretcher, -0.3, 0.05),
        ],
        &[seat(1), seat(2)],
        u64::MAX,
    )
    .unwrap()
}

pub fn seat(n: usize) -> Seat {
    Seat::new(n).expect("a seat number")
}

/// Changes given bow first, one per rower, keyed by seat 1, 2, ….
pub fn by_seat(changes: &[RiggingChange]) -> CrewChange {
    changes.iter().enumerate().fold(CrewChange::none(), |all, (i, c)| all.with(seat(i + 1), *c))
}
