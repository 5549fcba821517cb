mod common;
use rowdyn_calibration::*;
use rowdyn_dynamics::{Noise, Variant};

#[test]
fn explore3() {
    let base = common::spec("lw2x_32");
    let full = base.noise;
    let variants = [
        ("none", Noise::default()),
        ("gate", Noise { gate_force_n: full.gate_force_n, ..Noise::default() }),
        ("angle", Noise { angle_deg: full.angle_deg, ..Noise::default() }),
        ("accel", Noise { boat_accel_mps2: full.boat_accel_mps2, ..Noise::default() }),
        ("foot", Noise { foot_force_n: full.foot_force_n, ..Noise::default() }),
        ("all", full),
    ];
    for (label, noise) in variants {
        for seed in [32u64, 1, 2] {
            let mut s = base.clone();
            s.noise = noise;
            s.seed = seed;
            let (model, truth) = common::model(s);
            let c = calibrate(&model, &CalibrationSettings::default()).unwrap();
            let (ge, oe) = common::errors(&c.parameters(), &truth);
            let map = AffineResiduals::from_model(&model, Variant::Measured, "x").unwrap();
            println!(
                "{label} seed {seed}: gain err {ge:.4} off err {oe:.2}  rmse truth {:.4} after {:.4} strokes {}",
                map.rmse(&common::truth_parameters(&truth)),
                c.rmse_mps2_after,
                model.stroke.averaged.strokes
            );
        }
    }
    for name in ["lw2x_32", "w4x_34", "m2-_36"] {
        for seeds in [[1u64, 2, 3], [4, 5, 6]] {
            let mut models = vec![];
            let mut truth = None;
            for (rate, seed) in [24.0, 28.0, 32.0].iter().zip(seeds) {
                let (m, t) = common::model(common::at_rate(common::spec(name), *rate, seed));
                let c = calibrate(&m, &CalibrationSettings::default()).unwrap();
                let (ge, oe) = common::errors(&c.parameters(), &t);
                println!("{name} single {rate}: gain err {ge:.4} off err {oe:.2}");
                models.push((format!("{rate}"), m));
                truth = Some(t);
            }
            let refs: Vec<(&str, &rowdyn_dynamics::CrewModel)> = models.iter().map(|(n, m)| (n.as_str(), m)).collect();
            let c = calibrate_joint(&refs, &CalibrationSettings::default()).unwrap();
            let (ge, oe) = common::errors(&c.parameters(), truth.as_ref().unwrap());
            println!("{name} joint: gain err {ge:.4} off err {oe:.2}");
        }
    }
}
