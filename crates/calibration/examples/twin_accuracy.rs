//! Accuracy of the foot-force calibration on synthetic twins over many noise
//! seeds (development aid for the report):
//! `cargo run --release -p rowdyn-calibration --example twin_accuracy [seeds] [balanced]`.

use std::path::PathBuf;

use rowdyn_calibration::{calibrate, calibrate_joint, CalibrationSettings, Objective};
use rowdyn_dynamics::{CrewModel, CrewStroke, ProcessSettings, Variant};
use rowdyn_twin::{Truth, Twin, TwinSpec};

fn spec(name: &str) -> Result<TwinSpec, Box<dyn std::error::Error>> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/twins").join(format!("{name}.ron"));
    Ok(TwinSpec::load(&path)?)
}

fn model(spec: TwinSpec) -> Result<(CrewModel, Truth), Box<dyn std::error::Error>> {
    let twin = Twin::new(spec)?;
    let (recording, truth) = twin.record()?;
    let mut constants = twin.constants.clone();
    constants.v_avg = truth.mean_speed_mps;
    let stroke = CrewStroke::from_recording(&twin.crew, &recording, &ProcessSettings::default())?;
    Ok((CrewModel::new(&twin.crew, &constants, stroke)?, truth))
}

fn errors(p: &[f64], truth: &Truth) -> (f64, f64) {
    let g = p.iter().step_by(2).zip(&truth.foot_gain).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let o = p.iter().skip(1).step_by(2).zip(&truth.foot_offset_n).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    (g, o)
}

fn summary(label: &str, e: &mut [(f64, f64)]) {
    let mut g: Vec<f64> = e.iter().map(|x| x.0).collect();
    let mut o: Vec<f64> = e.iter().map(|x| x.1).collect();
    g.sort_by(f64::total_cmp);
    o.sort_by(f64::total_cmp);
    let hit = e.iter().filter(|(a, b)| *a <= 0.02 && *b <= 5.0).count();
    let hit_joint = e.iter().filter(|(a, b)| *a <= 0.012 && *b <= 3.5).count();
    println!(
        "{label:<40} max|Δg| median {:.4} worst {:.4} | max|Δo| median {:5.2} worst {:6.2} N | within ±0.02/±5 N: {hit}/{n}, within ±0.012/±3.5 N: {hit_joint}/{n}",
        g[g.len() / 2],
        g[g.len() - 1],
        o[o.len() / 2],
        o[o.len() - 1],
        n = e.len()
    );
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let seeds: u64 = std::env::args().nth(1).map(|s| s.parse()).transpose()?.unwrap_or(10);
    let balanced = std::env::args().nth(2).as_deref() == Some("balanced");
    let settings = if balanced { CalibrationSettings::default() } else { CalibrationSettings::default().with_objective(Objective::Thesis) };
    println!("settings: {}", if balanced { "CalibrationSettings::default()" } else { "thesis objective (default)" });
    for name in ["m1x_30", "lw2x_32", "m2-_36", "w4x_34"] {
        let forms = if balanced {
            vec![(Variant::Measured, Objective::LeastSquares), (Variant::Modelled, Objective::LeastSquares)]
        } else {
            vec![
                (Variant::Measured, Objective::Thesis),
                (Variant::Modelled, Objective::Thesis),
                (Variant::Measured, Objective::LeastSquares),
            ]
        };
        for (variant, objective) in forms {
            let s = CalibrationSettings { variant, objective, ..settings };
            let mut e = Vec::new();
            for seed in 0..seeds {
                let mut sp = spec(name)?;
                sp.seed = 1000 + seed;
                let (m, t) = model(sp)?;
                e.push(errors(&calibrate(&m, &s)?.parameters(), &t));
            }
            summary(&format!("{name} single {variant:?} {}", objective.name()), &mut e);
        }
        if name == "m1x_30" {
            continue;
        }
        for fractions in [[0.42, 0.42, 0.42], [0.36, 0.40, 0.44]] {
            let (mut single, mut joint) = (Vec::new(), Vec::new());
            for seed in 0..seeds {
                let mut models = Vec::new();
                let mut truth = None;
                for (k, (rate, fraction)) in [24.0, 28.0, 32.0].iter().zip(fractions).enumerate() {
                    let mut sp = spec(name)?;
                    sp.rate_spm = *rate;
                    sp.drive_fraction = fraction;
                    sp.seed = 2000 + 10 * seed + k as u64;
                    let (m, t) = model(sp)?;
                    single.push(errors(&calibrate(&m, &settings)?.parameters(), &t));
                    models.push((format!("{rate}"), m));
                    truth = Some(t);
                }
                let refs: Vec<(&str, &CrewModel)> = models.iter().map(|(n, m)| (n.as_str(), m)).collect();
                let truth = truth.ok_or("no truth")?;
                joint.push(errors(&calibrate_joint(&refs, &settings)?.parameters(), &truth));
            }
            summary(&format!("{name} 24/28/32 df {fractions:?} single"), &mut single);
            summary(&format!("{name} 24/28/32 df {fractions:?} joint"), &mut joint);
        }
    }
    Ok(())
}
