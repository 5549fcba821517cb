//! `rowdyn analyze SESSION.ron`.

use std::path::PathBuf;

use rowdyn_dynamics::{Analysis, AnalysisOptions, CrewModel, CrewStroke, ProcessSettings, Session, Variant};

use crate::output::{cell, write_json};

/// Arguments of `analyze`.
#[derive(Debug, clap::Args)]
pub struct AnalyzeArgs {
    /// The session manifest.
    session: PathBuf,
    /// Write the result as JSON to FILE (`-` = stdout) instead of a summary.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Use the modelled boat acceleration in the rowers' equations.
    #[arg(long, value_enum, default_value = "measured")]
    variant: VariantArg,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum VariantArg {
    Measured,
    Modelled,
}

/// Runs `analyze`.
pub fn run(args: &AnalyzeArgs) -> anyhow::Result<()> {
    let session = Session::load(&args.session)?;
    let settings = ProcessSettings::default();
    let stroke = CrewStroke::from_recording(&session.crew, &session.recording, &settings)?;
    let model = CrewModel::new(&session.crew, &session.constants, stroke)?;
    let variant = match args.variant {
        VariantArg::Measured => Variant::Measured,
        VariantArg::Modelled => Variant::Modelled,
    };
    let analysis = Analysis::run(&model, &AnalysisOptions { variant, correction: None });
    match &args.json {
        Some(target) => write_json(&analysis, target),
        None => {
            print_summary(&session, &analysis);
            Ok(())
        }
    }
}

fn print_summary(session: &Session, a: &Analysis) {
    println!("{}", session.name);
    println!(
        "strokes: {} detected, {} kept, {} dropped · rate {:.1} str/min · period {:.3} s · {} samples per stroke",
        a.strokes.detected, a.strokes.kept, a.strokes.dropped, a.strokes.rate_spm, a.strokes.period_s, a.strokes.samples
    );
    println!("mean speed {:.3} m/s (v_avg {:.3} m/s, {:?})", a.mean_speed_mps, a.v_avg_mps, a.v_avg_source);
    println!();
    println!("boat acceleration             RMSE (m/s²)");
    let rows = [
        ("f_foots (m_hull*)", &a.boat_accel.f_foots),
        ("f_foots (thesis m_b*)", &a.boat_accel.f_foots_thesis_mass),
        ("m_sys", &a.boat_accel.m_sys),
    ];
    for (name, r) in rows {
        let note = match (&r.skipped, r.rower_motion) {
            (Some(reason), _) => format!("  skipped: {reason}"),
            (None, Some(m)) => format!("  (rower motion: {m})"),
            _ => String::new(),
        };
        println!("  {name:<26}  {:>9}{note}", cell(r.rmse_mps2, 3));
    }
    println!();
    let seats: Vec<String> = session.crew.rowers.iter().map(|r| format!("seat {}", r.seat)).collect();
    println!("rower motion   return error (cm): {}   m_sys RMSE (m/s²)", seats.join("  "));
    let rows = [
        ("forces", &a.rower_motion.forces),
        ("system", &a.rower_motion.system),
        ("handle", &a.rower_motion.handle),
        ("seat", &a.rower_motion.seat),
    ];
    for (name, r) in rows {
        match &r.return_error_m {
            Some(errors) => {
                let cells: Vec<String> = errors.iter().map(|e| format!("{:>7.2}", e * 100.0)).collect();
                println!("  {name:<8}  {}   {:>9}", cells.join(" "), cell(r.m_sys_rmse_mps2, 3));
            }
            None => println!("  {name:<8}  skipped: {}", r.skipped.as_deref().unwrap_or("")),
        }
    }
    println!();
    let work: Vec<String> = a.handle_work_j.iter().map(|w| format!("{w:.0}")).collect();
    println!("handle work per stroke (J): {}", work.join("  "));
}
