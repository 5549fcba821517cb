//! `rowdyn calibrate` and `rowdyn fit-params`.

use std::path::PathBuf;

use rowdyn::calibration::{fit_parameters, BootstrapSettings, Calibration, CalibrationSettings, Objective, ParameterFitSettings};
use rowdyn::dynamics::{CorrectionProfile, CrewModel, Variant};

use crate::output::{say, write_json};

/// The objective on the command line.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum ObjectiveArg {
    /// The thesis' (4.21) `RMSE + Σ|return error|`, as a second-order-cone program.
    Thesis,
    /// Weighted bounded least squares (acceleration rows 1/√M, return rows 1).
    Lsq,
    /// Least squares that also asks each rower to end the stroke at rest
    /// relative to the boat (u̇_r(T) = 0): separates the rowers' corrections
    /// where the thesis objective cannot (see the README).
    Balanced,
}

/// Measured or modelled boat acceleration in the rowers' equations.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum VariantArg {
    /// The measured boat acceleration.
    Measured,
    /// The modelled boat acceleration.
    Modelled,
}

impl From<VariantArg> for Variant {
    fn from(v: VariantArg) -> Variant {
        match v {
            VariantArg::Measured => Variant::Measured,
            VariantArg::Modelled => Variant::Modelled,
        }
    }
}

impl From<ObjectiveArg> for Objective {
    fn from(o: ObjectiveArg) -> Objective {
        match o {
            ObjectiveArg::Thesis => Objective::Thesis,
            ObjectiveArg::Lsq => Objective::LeastSquares,
            ObjectiveArg::Balanced => Objective::Balanced,
        }
    }
}

/// The calibration settings for an objective and variant (the library's
/// defaults otherwise, which are the command line's).
pub fn settings(objective: ObjectiveArg, variant: VariantArg) -> CalibrationSettings {
    CalibrationSettings { objective: objective.into(), variant: variant.into(), ..CalibrationSettings::default() }
}

/// `calibrate --json`: the calibration and how the correction is spread over the stroke.
#[derive(serde::Serialize)]
struct CalibrationJson<'a> {
    correction_profile: CorrectionProfile,
    #[serde(flatten)]
    result: &'a Calibration,
}

/// Arguments of `calibrate`.
#[derive(Debug, clap::Args)]
pub struct CalibrateArgs {
    /// One session, or several of the same crew for one joint correction.
    #[arg(required = true)]
    sessions: Vec<PathBuf>,
    /// The objective.
    #[arg(long, value_enum, default_value = "balanced")]
    objective: ObjectiveArg,
    /// Measured or modelled boat acceleration in the rowers' equations.
    #[arg(long, value_enum, default_value = "measured")]
    variant: VariantArg,
    /// Write the result as JSON to FILE (`-` = stdout).
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Bootstrap resamples for confidence intervals (0: none).
    #[arg(long, default_value_t = 1000)]
    bootstrap: usize,
    /// Seed of the bootstrap.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// "Smart compensation" (thesis §6): the correction descends linearly
    /// over the stroke instead of applying to the whole of it.
    #[arg(long)]
    smart_compensation: bool,
}

fn load_models(paths: &[PathBuf]) -> anyhow::Result<Vec<(String, CrewModel)>> {
    paths
        .iter()
        .map(|path| {
            let session = rowdyn::load(path)?;
            let model = rowdyn::model(&session)?;
            // A gate-only crew: one line saying why there is nothing to do (exit 1).
            rowdyn::check_calibratable(&session, &model)?;
            Ok((session.name, model))
        })
        .collect()
}

/// Runs `calibrate`.
pub fn run(args: &CalibrateArgs) -> anyhow::Result<()> {
    let mut models = load_models(&args.sessions)?;
    if args.smart_compensation {
        for (_, model) in &mut models {
            model.correction_profile = CorrectionProfile::Descending;
        }
    }
    let sessions: Vec<(&str, &CrewModel)> = models.iter().map(|(n, m)| (n.as_str(), m)).collect();
    let settings = settings(args.objective, args.variant);
    let boot = BootstrapSettings { resamples: args.bootstrap, seed: args.seed, ..BootstrapSettings::default() };
    let result = rowdyn::calibrate(&sessions, &settings, Some(&boot))?;
    match &args.json {
        Some(target) => write_json(&CalibrationJson { correction_profile: models[0].1.correction_profile, result: &result }, target),
        None => {
            print_calibration(&models, &result);
            Ok(())
        }
    }
}

fn print_calibration(models: &[(String, CrewModel)], c: &Calibration) {
    let names: Vec<&str> = models.iter().map(|(n, _)| n.as_str()).collect();
    say!("{}", names.join(" + "));
    say!(
        "objective {} ({:?} variant): {:.4} · clarabel {} in {} iterations",
        c.objective_name,
        c.variant,
        c.objective,
        c.solver.status,
        c.solver.iterations
    );
    say!();
    say!("  seat  name        gain    95 % CI              offset (N)   95 % CI (N)        foot force change");
    let crew = &models[0].1.crew;
    for (r, rower) in c.rowers.iter().zip(&crew.rowers) {
        let ci = |v: Option<[f64; 2]>, d: usize| v.map_or("—".to_owned(), |[a, b]| format!("[{a:.d$}, {b:.d$}]"));
        say!(
            "  {:>4}  {:<10}  {:.4}{}  {:<19}  {:>9.1}{}  {:<17}  {:+.1} %",
            r.seat,
            rower.name,
            r.gain,
            if r.gain_at_bound { "*" } else { " " },
            ci(r.gain_ci, 4),
            r.offset_n,
            if r.offset_at_bound { "*" } else { " " },
            ci(r.offset_n_ci, 1),
            r.foot_force_change_pct
        );
    }
    if c.rowers.iter().any(|r| r.gain_at_bound || r.offset_at_bound) {
        say!("  (* on a bound)");
    }
    say!();
    let cm = |v: &[f64]| v.iter().map(|e| format!("{:.1}", e * 100.0)).collect::<Vec<_>>().join(" / ");
    say!("boat-acceleration RMSE  {:.3} → {:.3} m/s²", c.rmse_mps2_before, c.rmse_mps2_after);
    say!("return error (cm)       {} → {}", cm(&c.return_error_m_before), cm(&c.return_error_m_after));
    if let Some(sessions) = &c.sessions {
        say!();
        for s in sessions {
            say!(
                "  {:<28} {:.1} str/min  RMSE {:.3} → {:.3}  return error {} cm",
                s.name,
                s.rate_spm,
                s.rmse_mps2_before,
                s.rmse_mps2_after,
                cm(&s.return_error_m_after)
            );
        }
    }
}

/// Arguments of `fit-params`.
#[derive(Debug, clap::Args)]
pub struct FitParamsArgs {
    /// The session manifest.
    session: PathBuf,
    /// The foot-force objective re-solved at every step.
    #[arg(long, value_enum, default_value = "balanced")]
    objective: ObjectiveArg,
    /// Write the result as JSON to FILE (`-` = stdout).
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
}

/// Runs `fit-params`.
pub fn run_fit(args: &FitParamsArgs) -> anyhow::Result<()> {
    let models = load_models(std::slice::from_ref(&args.session))?;
    let model = &models[0].1;
    let fit = fit_parameters(
        model,
        &ParameterFitSettings { calibration: settings(args.objective, VariantArg::Measured), ..ParameterFitSettings::default() },
    )?;
    match &args.json {
        Some(target) => write_json(&fit, target),
        None => {
            say!("{}: model parameters minimising the boat-acceleration RMSE", models[0].0);
            say!("  parameter              start      fitted     bounds");
            for p in &fit.parameters {
                say!("  {:<20} {:>9.4}  {:>9.4}{}  [{}, {}]", p.name, p.initial, p.value, if p.at_bound { "*" } else { " " }, p.lo, p.hi);
            }
            say!(
                "RMSE {:.4} → {:.4} m/s² in {} iterations ({})",
                fit.rmse_mps2_before,
                fit.rmse_mps2_after,
                fit.iterations,
                if fit.converged { "converged" } else { "not converged" }
            );
            if !fit.on_bounds.is_empty() {
                say!("on a bound (*): {} — the data do not pin these down; treat them with care.", fit.on_bounds.join(", "));
            }
            Ok(())
        }
    }
}
