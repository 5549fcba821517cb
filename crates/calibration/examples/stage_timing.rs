//! Times the stages of one bootstrap resample (development aid).
use std::path::PathBuf;
use std::time::Instant;

use rowdyn_calibration::{solve, AffineResiduals, CalibrationSettings, SolverSettings};
use rowdyn_dynamics::{CrewModel, CrewStroke, ProcessSettings, Twin, TwinSpec, Variant};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let name = std::env::args().nth(1).unwrap_or_else(|| "w4x_34".to_owned());
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/twins").join(format!("{name}.ron"));
    let twin = Twin::new(TwinSpec::load(&path)?)?;
    let (recording, truth) = twin.record()?;
    let mut constants = twin.constants.clone();
    constants.v_avg = truth.mean_speed_mps;
    let stroke = CrewStroke::from_recording(&twin.crew, &recording, &ProcessSettings::default())?;
    let model = CrewModel::new(&twin.crew, &constants, stroke)?;
    let n = 200;
    let kept = model.stroke.strokes.kept.clone();
    let t = Instant::now();
    let mut strokes = Vec::new();
    for _ in 0..n {
        strokes.push(model.stroke.with_strokes(&model.crew, &kept, Some(model.samples()))?);
    }
    println!("with_strokes {:.1} µs", t.elapsed().as_secs_f64() / n as f64 * 1e6);
    let t = Instant::now();
    let mut models = Vec::new();
    for s in strokes {
        models.push(CrewModel::new(&model.crew, &model.constants, s)?);
    }
    println!("CrewModel::new {:.1} µs", t.elapsed().as_secs_f64() / n as f64 * 1e6);
    let t = Instant::now();
    let mut maps = Vec::new();
    for m in &models {
        maps.push(AffineResiduals::from_model(m, Variant::Measured, "x")?);
    }
    println!("from_model {:.1} µs", t.elapsed().as_secs_f64() / n as f64 * 1e6);
    for tol in [1e-8, 1e-9, 1e-10, 1e-11, 1e-12] {
        let settings = CalibrationSettings { solver: SolverSettings { tolerance: tol, max_iterations: 200 }, ..Default::default() };
        let t = Instant::now();
        let mut iters = 0;
        for m in &maps {
            iters += solve(std::slice::from_ref(m), &settings)?.solver.iterations;
        }
        println!("solve tol {tol:e}: {:.1} µs, {:.1} iterations", t.elapsed().as_secs_f64() / n as f64 * 1e6, iters as f64 / n as f64);
    }
    Ok(())
}
