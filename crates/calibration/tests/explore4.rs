mod common;
use rowdyn_calibration::*;
use rowdyn_dynamics::*;

#[test]
fn explore4() {
    for name in ["lw2x_32", "w4x_34", "m2-_36", "m1x_30"] {
        for noisy in [false, true] {
            let spec = if noisy { common::spec(name) } else { common::clean(common::spec(name)) };
            let (model, truth) = common::model(spec);
            for variant in [Variant::Measured, Variant::Modelled] {
                for objective in [Objective::Thesis, Objective::LeastSquares] {
                    for w in [None, Some(1.0)] {
                        let settings = CalibrationSettings { variant, objective, velocity_weight_s: w, ..Default::default() };
                        let cal = calibrate(&model, &settings).unwrap();
                        let (g, o) = common::errors(&cal.parameters(), &truth);
                        let map = AffineResiduals::from_model(&model, variant, "x").unwrap();
                        let tp = common::truth_parameters(&truth);
                        println!("{name} noisy={noisy} {variant:?} {objective:?} w={w:?}: gain {g:.4} off {o:.2}  rmse@truth {:.5} after {:.5} ratio {:.3} | ret {:.1e} vel {:.1e} | vel@truth {:?}", map.rmse(&tp), cal.rmse_mps2_after, cal.rmse_mps2_after / map.rmse(&tp),
                      cal.return_error_m_after.iter().fold(0.0f64, |a, b| a.max(b.abs())), cal.return_velocity_mps_after.iter().fold(0.0f64, |a, b| a.max(b.abs())), map.velocity_residual(&tp));
                    }
                }
            }
        }
    }
}
