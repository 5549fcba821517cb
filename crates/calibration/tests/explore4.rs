mod common;
use rowdyn_calibration::*;
use rowdyn_dynamics::*;

#[test]
fn explore4() {
    for name in ["lw2x_32", "w4x_34", "m2-_36", "m1x_30"] {
        for (label, ps) in [
            ("default", ProcessSettings::default()),
            ("M=200", ProcessSettings { samples: Some(200), ..Default::default() }),
            ("10Hz", {
                let mut p = ProcessSettings::default();
                p.filter.cutoff_hz = 10.0;
                p
            }),
            ("angles only", ProcessSettings { filter_scope: FilterScope::AnglesOnly, ..Default::default() }),
        ] {
            let spec = common::clean(common::spec(name));
            let twin = Twin::new(spec).unwrap();
            let (rec, truth) = twin.record().unwrap();
            let mut c = twin.constants.clone();
            c.v_avg = truth.mean_speed_mps;
            let model = CrewModel::new(&twin.crew, &c, CrewStroke::from_recording(&twin.crew, &rec, &ps).unwrap()).unwrap();
            for variant in [Variant::Measured, Variant::Modelled] {
                let cal = calibrate(&model, &CalibrationSettings { variant, ..Default::default() }).unwrap();
                let (g, o) = common::errors(&cal.parameters(), &truth);
                let map = AffineResiduals::from_model(&model, variant, "x").unwrap();
                println!(
                    "{name} {label} {variant:?}: gain {g:.4} off {o:.2}  rmse@truth {:.5} after {:.5}",
                    map.rmse(&common::truth_parameters(&truth)),
                    cal.rmse_mps2_after
                );
            }
        }
    }
}
