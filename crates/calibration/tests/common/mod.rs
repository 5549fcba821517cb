//! Shared helpers of the calibration tests: twin crews with a known foot-force error.
#![allow(dead_code)]

use std::path::PathBuf;

use rowdyn_dynamics::{CrewModel, CrewStroke, ProcessSettings};
use rowdyn_twin::{Noise, SensorError, Truth, Twin, TwinSpec};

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
    constants.v_avg_source = rowdyn_dynamics::Provenance::Manifest;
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

/// The crew's total corrected foot force summed over every rower's drive
/// (catch to her own finish) under `p`, in N·samples: the quantity the boat
/// acceleration pins even when the split between rowers is poorly determined.
pub fn crew_drive_force(model: &CrewModel, p: &[f64]) -> f64 {
    model
        .rowers
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let finish = r.angle_rad.iter().enumerate().fold((0, f64::NEG_INFINITY), |b, (k, a)| if *a > b.1 { (k, *a) } else { b }).0;
            let foot = r.foot_n.as_deref().expect("foot force");
            foot[..=finish].iter().map(|f| p[2 * i] * f + p[2 * i + 1]).sum::<f64>()
        })
        .sum()
}

/// One line per rower: truth, estimate and error.
pub fn table(label: &str, p: &[f64], truth: &Truth) -> String {
    let mut out = format!("{label}:");
    for (i, (g, o)) in truth.foot_gain.iter().zip(&truth.foot_offset_n).enumerate() {
        out.push_str(&format!(
            "\n    seat {}: gain {:.4} (true {g:.4}, error {:+.4}), offset {:7.2} N (true {o:6.1}, error {:+6.2} N)",
            i + 1,
            p[2 * i],
            p[2 * i] - g,
            p[2 * i + 1],
            p[2 * i + 1] - o
        ));
    }
    out
}
