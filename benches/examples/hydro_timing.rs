//! Timed runs of mode `Hydrodynamic` (docs/model.md §8) for profiling, e.g.
//! under `valgrind --tool=callgrind`, whose instruction counts are
//! repeatable on a busy machine: `cargo run --release -p rowdyn-benches
//! --features timing --example hydro_timing -- WHAT [N]`, WHAT one of
//! `double` (N configurations of the double, inboard +2 cm and stretcher
//! +3 cm, from the baseline), `eight` (N configurations of the shipped
//! gate-only eight at 28 str/min, every inboard +1 cm, from the baseline)
//! or `grid` (its 3⁸ inboard grid on N threads, to a sink).

use std::time::Instant;

use rowdyn_benches::{eight_hydro_sweep, session_model};
use rowdyn_calibration::{calibrate, CalibrationSettings};
use rowdyn_rigging::{run_sweep, Mode, RiggingChange, RiggingModel, RiggingOptions};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let what = args.first().map_or("double", String::as_str);
    let n: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(100);
    match what {
        "double" => {
            let (_, model) = session_model("lw2x_32_blade/lw2x_32_blade.ron");
            let correction = calibrate(&model, &CalibrationSettings::default()).expect("calibration").correction();
            let options = RiggingOptions { mode: Mode::Hydrodynamic, ..RiggingOptions::default() };
            let rigging = RiggingModel::with_options(&model, &correction, options).expect("hydrodynamic model");
            let change = RiggingChange { inboard_m: 0.02, foot_stretcher_m: 0.03, ..RiggingChange::NONE };
            configurations(&rigging, &[change; 2], n);
        }
        "eight" => {
            let sweep = eight_hydro_sweep();
            let change = RiggingChange { inboard_m: 0.01, ..RiggingChange::NONE };
            configurations(&sweep.rigging, &[change; 8], n);
        }
        "grid" => {
            let sweep = eight_hydro_sweep();
            let start = Instant::now();
            let summary = run_sweep(&sweep.rigging, &sweep.grid, n, &mut std::io::sink()).expect("sweep");
            println!("3⁸ grid on {n} threads: {:.3} s, {} feasible", start.elapsed().as_secs_f64(), summary.feasible);
        }
        other => eprintln!("unknown {other}: double, eight or grid"),
    }
}

fn configurations(rigging: &RiggingModel, changes: &[RiggingChange], n: usize) {
    let hydro = rigging.hydro().expect("hydro");
    let start = Instant::now();
    let mut last = None;
    for _ in 0..n {
        last = Some(hydro.summary(changes, None).expect("feasible"));
    }
    let s = last.expect("at least one");
    let steps = hydro.baseline_state().result.steps;
    println!(
        "{n} configurations: {:.1} µs each, {} strokes, {:.6} m/s; the baseline's stroke takes {steps} steps",
        1e6 * start.elapsed().as_secs_f64() / n as f64,
        s.iterations,
        s.mean_speed_mps
    );
}
