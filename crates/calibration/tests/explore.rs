mod common;
use rowdyn_calibration::*;
use rowdyn_dynamics::Variant;

#[test]
fn explore() {
    for name in ["lw2x_32", "w4x_34", "m2-_36", "m1x_30"] {
        for noisy in [false, true] {
            let spec = if noisy {
                common::spec(name)
            } else {
                let mut s = common::spec(name);
                s.noise = Default::default();
                s
            };
            let (model, truth) = common::model(spec.clone());
            let (cmodel, _) = common::model(common::clean(spec));
            for variant in [Variant::Measured, Variant::Modelled] {
                for objective in [Objective::Thesis, Objective::LeastSquares] {
                    let settings = CalibrationSettings { variant, objective, ..Default::default() };
                    let c = calibrate(&model, &settings).unwrap();
                    let (ge, oe) = common::errors(&c.parameters(), &truth);
                    let map = AffineResiduals::from_model(&model, variant, "x").unwrap();
                    let tp = common::truth_parameters(&truth);
                    let cc = calibrate(&cmodel, &settings).unwrap();
                    let (cg, co) = common::errors(
                        &cc.parameters(),
                        &rowdyn_dynamics::Truth {
                            foot_gain: vec![1.0; truth.foot_gain.len()],
                            foot_offset_n: vec![0.0; truth.foot_gain.len()],
                            ..truth.clone()
                        },
                    );
                    println!("{name} noisy={noisy} {variant:?} {objective:?}: gain err {ge:.4} offset err {oe:.2} | rmse {:.4} -> {:.4} (truth {:.4}) ret@truth {:?} | clean gain err {cg:.4} off {co:.2} | {} it {} | p {:?}",
                        c.rmse_mps2_before, c.rmse_mps2_after, map.rmse(&tp), map.return_residual(&tp), c.solver.status, c.solver.iterations, c.parameters());
                }
            }
        }
    }
}
