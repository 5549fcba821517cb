//! Times the bootstrap of a twin crew: `cargo run --release -p rowdyn-calibration --example bootstrap_timing [twin] [resamples] [balanced]`.

use std::path::PathBuf;

use rowdyn_calibration::{bootstrap, BootstrapSettings, CalibrationSettings, Objective};
use rowdyn_dynamics::{CrewModel, CrewStroke, ProcessSettings};
use rowdyn_twin::{Twin, TwinSpec};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "lw2x_32".to_owned());
    let resamples: usize = args.next().map(|s| s.parse()).transpose()?.unwrap_or(1000);
    let settings = if args.next().as_deref() == Some("balanced") {
        CalibrationSettings::default()
    } else {
        CalibrationSettings::default().with_objective(Objective::Thesis)
    };
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/twins").join(format!("{name}.ron"));
    let twin = Twin::new(TwinSpec::load(&path)?)?;
    let (recording, truth) = twin.record()?;
    let mut constants = twin.constants.clone();
    constants.v_avg = truth.mean_speed_mps;
    let stroke = CrewStroke::from_recording(&twin.crew, &recording, &ProcessSettings::default())?;
    let model = CrewModel::new(&twin.crew, &constants, stroke)?;
    let started = std::time::Instant::now();
    let result = bootstrap(&[(name.as_str(), &model)], &settings, &BootstrapSettings { resamples, ..Default::default() })?;
    let total = started.elapsed().as_secs_f64();
    let summary = result.bootstrap.as_ref().ok_or("no bootstrap summary")?;
    println!(
        "{name}: {resamples} resamples on {} threads in {:.3} s (resampling loop {:.3} s), {} failed",
        rayon::current_num_threads(),
        total,
        summary.seconds,
        summary.failed
    );
    if let Some(f) = &summary.first_failure {
        println!("  first failure: {f}");
    }
    for (r, (g, o)) in result.rowers.iter().zip(truth.foot_gain.iter().zip(&truth.foot_offset_n)) {
        println!(
            "  seat {}: gain {:.4} {:?} (true {g}), offset {:.2} N {:?} (true {o})",
            r.seat, r.gain, r.gain_ci, r.offset_n, r.offset_n_ci
        );
    }
    Ok(())
}
