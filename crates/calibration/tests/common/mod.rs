//! Shared helpers of the calibration tests: twin crews with a known foot-force error.
#![allow(dead_code)]

use std::path::PathBuf;

use rowdyn_dynamics::{CrewModel, CrewStroke, Noise, ProcessSettings, SensorError, Truth, Twin, TwinSpec};

/// A fixture twin spec, `fixtures/twins/{name}.ron`.
pub fn spec(name: &str) -> TwinSpec {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/twins").join(format!("{name}.ron"));
    TwinSpec::load(&path).expect("fixture twin spec")
}

/// `spec` at another rate with another seed.
pub fn at_rate(mut spec: TwinSpec, rate_spm: f64, seed: u64) -> TwinSpec {
    spec.rate_spm = rate_spm;
    spec.seed = seed;
    spec.name = format!("{}@{rate_spm}", spec.name);
    spec
}

/// `spec` without noise and without sensor error.
pub fn clean(mut spec: TwinSpec) -> TwinSpec {
    spec.noise = Noise::default();
    for r in &mut spec.rowers {
        r.sensor = SensorError::default();
    }
    spec
}

/// Simulates the twin and builds its model; `v_avg` is the twin's true mean speed
/// (what its session manifest would say).
pub fn model(spec: TwinSpec) -> (CrewModel, Truth) {
    let twin = Twin::new(spec).expect("twin");
    let (recording, truth) = twin.record().expect("record");
    let mut constants = twin.constants.clone();
    constants.v_avg = truth.mean_speed_mps;
    let stroke = CrewStroke::from_recording(&twin.crew, &recording, &ProcessSettings::default()).expect("stroke");
    (CrewModel::new(&twin.crew, &constants, stroke).expect("model"), truth)
}

/// The true parameter vector `[g_1, o_1, …]`.
pub fn truth_parameters(truth: &Truth) -> Vec<f64> {
    truth.foot_gain.iter().zip(&truth.foot_offset_n).flat_map(|(g, o)| [*g, *o]).collect()
}

/// Largest |gain error| and |offset error| of `p` against the truth.
pub fn errors(p: &[f64], truth: &Truth) -> (f64, f64) {
    let t = truth_parameters(truth);
    let g = p.iter().zip(&t).step_by(2).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let o = p.iter().zip(&t).skip(1).step_by(2).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    (g, o)
}
