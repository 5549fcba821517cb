//! Scans least-squares weights on noisy twins (development aid):
//! `cargo run --release -p rowdyn-calibration --example weight_scan [seeds]`.

use std::path::PathBuf;

use rowdyn_calibration::{calibrate, AffineResiduals, CalibrationSettings, Objective, Weights};
use rowdyn_dynamics::{CrewModel, CrewStroke, ProcessSettings, Truth, Twin, TwinSpec, Variant};

fn model(name: &str, seed: u64) -> Result<(CrewModel, Truth), Box<dyn std::error::Error>> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/twins").join(format!("{name}.ron"));
    let mut spec = TwinSpec::load(&path)?;
    spec.seed = seed;
    let twin = Twin::new(spec)?;
    let (recording, truth) = twin.record()?;
    let mut constants = twin.constants.clone();
    constants.v_avg = truth.mean_speed_mps;
    let stroke = CrewStroke::from_recording(&twin.crew, &recording, &ProcessSettings::default())?;
    Ok((CrewModel::new(&twin.crew, &constants, stroke)?, truth))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let seeds: u64 = std::env::args().nth(1).map(|s| s.parse()).transpose()?.unwrap_or(6);
    for name in ["m1x_30", "lw2x_32", "m2-_36", "w4x_34"] {
        let models: Vec<(CrewModel, Truth)> = (0..seeds).map(|s| model(name, 1000 + s)).collect::<Result<_, _>>()?;
        for (objective, a, v) in [
            (Objective::Thesis, 1.0, None),
            (Objective::Thesis, 1.0, Some(1.0)),
            (Objective::Thesis, 1.0, Some(0.1)),
            (Objective::LeastSquares, 1.0, None),
            (Objective::LeastSquares, 1.0, Some(1.0)),
            (Objective::LeastSquares, 10.0, Some(1.0)),
            (Objective::LeastSquares, 30.0, Some(1.0)),
            (Objective::LeastSquares, 100.0, Some(1.0)),
            (Objective::LeastSquares, 10.0, Some(0.3)),
            (Objective::LeastSquares, 30.0, Some(3.0)),
        ] {
            let (mut worst_g, mut worst_o, mut worst_ratio) = (0.0f64, 0.0f64, 0.0f64);
            for (m, t) in &models {
                let settings = CalibrationSettings {
                    objective,
                    velocity_weight_s: v,
                    weights: Weights { acceleration: Some(a / (m.samples() as f64).sqrt()), return_error: 1.0 },
                    ..Default::default()
                };
                let c = calibrate(m, &settings)?;
                let p = c.parameters();
                let tp: Vec<f64> = t.foot_gain.iter().zip(&t.foot_offset_n).flat_map(|(g, o)| [*g, *o]).collect();
                for k in 0..p.len() {
                    if k % 2 == 0 {
                        worst_g = worst_g.max((p[k] - tp[k]).abs());
                    } else {
                        worst_o = worst_o.max((p[k] - tp[k]).abs());
                    }
                }
                let map = AffineResiduals::from_model(m, Variant::Measured, "x")?;
                worst_ratio = worst_ratio.max(c.rmse_mps2_after / map.rmse(&tp));
            }
            println!("{name:<8} {:<6} acc×{a:<5} vel {v:<10?}: worst |Δg| {worst_g:.4}, |Δo| {worst_o:5.2} N, RMSE/RMSE(truth) ≤ {worst_ratio:.3}", objective.name());
        }
    }
    Ok(())
}
