use rowdyn::dynamics::{CrewModel, CrewStroke, ProcessSettings};
use rowdyn_twin::{Twin, TwinSpec};

fn fixtures() -> std::path::PathBuf { std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures") }

#[test]
fn probe() {
    for name in ["m8+_36.ron", "w4x_34.ron", "m2-_36.ron", "lw2x_32.ron"] {
        let twin = Twin::new(TwinSpec::load(&fixtures().join("twins").join(name)).unwrap()).unwrap();
        let (mut rec, truth) = twin.record().unwrap();
        twin.gates_only(&mut rec);
        let stroke = CrewStroke::from_recording(&twin.crew, &rec, &ProcessSettings::default()).unwrap();
        let mut c = twin.constants.clone(); c.v_avg = truth.mean_speed_mps;
        let model = CrewModel::from_stroke(&twin.crew, &c, stroke).unwrap();
        let total = model.crew_total();
        let m = model.samples();
        let grid = truth.rower_position_m[0].len();
        let mass: f64 = model.masses.rower_star_kg.iter().sum();
        let mut se = 0.0;
        for k in 0..m {
            let x = k as f64 / m as f64 * grid as f64;
            let j = x.floor() as usize % grid; let f = x - x.floor();
            let tr: f64 = truth.rower_position_m.iter().zip(&model.masses.rower_star_kg).map(|(p, ms)| ms * (p[j] * (1.0 - f) + p[(j + 1) % grid] * f)).sum::<f64>() / mass;
            se += (total.motion.position_m[k] - tr).powi(2);
        }
        let a = rowdyn::analyse(&model, &Default::default());
        let k = &a.rower_motion.kinematic;
        println!("{name}: crew RMS {:.4} m, return {:.4} m, vel {:.4}, closing C1 {:?} (true {:.3}) v {:?} (true {:.3}) | kin in {:?} cv {:?} m_sys_handle skill {:?} params {:?} bias {:?}",
            (se / m as f64).sqrt(), total.return_error_m, total.return_velocity_mps, total.closing_drag_c1, truth.drag_c1, total.closing_v_avg_mps, truth.mean_speed_mps,
            k.fit.as_ref().map(|f| f.in_sample_skill), k.fit.as_ref().map(|f| f.cross_validated_skill), a.boat_accel.m_sys.skill, k.parameters, a.accel_bias.removed_mps2);
    }
}
