use rowdyn_dynamics::faults::{accel, foot, gates::GateMeasures};
use rowdyn_dynamics::{CrewModel, CrewStroke, ProcessSettings};
use rowdyn_session::Session;

#[test]
fn measure_fixtures() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/sessions");
    let mut paths: Vec<_> = std::fs::read_dir(&root)
        .unwrap()
        .flat_map(|d| std::fs::read_dir(d.unwrap().path()).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    paths.sort();
    for path in paths {
        let session = match Session::load(&path) {
            Ok(s) => s,
            Err(e) => {
                println!("{}: LOAD {e}", path.display());
                continue;
            }
        };
        let stroke = CrewStroke::from_recording(&session.crew, &session.recording, &ProcessSettings::default()).unwrap();
        let model = CrewModel::from_stroke(&session.crew, &session.constants, stroke).unwrap();
        println!("== {}", path.display());
        let g = GateMeasures::of(&model);
        for m in &g.gates {
            println!(
                "  gate r{}{:?} y/x {:.3} lean {:?} share {:.3} work {:.0} peak {:.0}",
                m.seat,
                m.side,
                m.y_to_x,
                m.lean.map(|(a, b)| (format!("{a:.2}"), format!("{b:.2}"))),
                m.work_share,
                m.work_n_rad,
                m.peak_fx_n
            );
        }
        let dt = model.dt_s();
        println!("  work {:?}", model.rowers.iter().map(|r| r.handle_work_j(dt).round()).collect::<Vec<_>>());
        println!(
            "  speed corr {:?} force corr {:?} drive gain {:?}",
            accel::speed_correlation(&model),
            accel::force_correlation(&model),
            accel::drive_gain(&model)
        );
        println!("  foot {:?}", foot::foot_lags(&model).iter().map(|(s, l, r)| format!("{s}:{:.0}ms/{r:.2}", l * 1e3)).collect::<Vec<_>>());
        println!("  faults {:?}", rowdyn_dynamics::faults::model_faults(&model).iter().map(|f| f.to_string()).collect::<Vec<_>>());
        match session.crew_model(&ProcessSettings::default()) {
            Ok(_) => {}
            Err(e) => println!("  CREW_MODEL ERR {e}"),
        }
    }
}
