//! `rowdyn calibrate` and `rowdyn fit-params`.

use std::path::{Path, PathBuf};

use rowdyn::calibration::{BootstrapSettings, Calibration, CalibrationSettings, Objective, ParameterFitSettings};
use rowdyn::dynamics::{CorrectionProfile, Variant};
use rowdyn::{CalibrateOptions, OpenOptions, Session, SessionData};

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
    /// where the thesis objective cannot (see docs/model.md §6.1).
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
    /// Drop (and count) the strokes that contain an implausible value or
    /// cross a hole in the time axis (the manifest's `bad_data: DropStrokes`).
    #[arg(long)]
    drop_bad_strokes: bool,
    /// Print every table row on one line, however wide (default: tables
    /// split into seat blocks and text wrapped to 100 columns).
    #[arg(long)]
    pub wide: bool,
    /// The cap on `--bootstrap`.
    #[command(flatten)]
    pub caps: crate::limits::ResampleCap,
}

/// Opens every session; refuses outputs that are inputs.
fn open(paths: &[PathBuf], drop_bad_strokes: bool, outputs: &[(&str, Option<&Path>)]) -> anyhow::Result<Vec<Session>> {
    let options = OpenOptions { bad_data: crate::checks::bad_data(drop_bad_strokes), ..OpenOptions::default() };
    paths
        .iter()
        .map(|path| {
            let session = Session::open(path, &options)?;
            crate::checks::outputs_are_not_inputs(&session, outputs)?;
            Ok(session)
        })
        .collect()
}

fn print_data(data: &[SessionData]) {
    for d in data {
        if let Some(line) = d.report.summary_line() {
            if data.len() > 1 {
                say!("{}: {line}", d.session);
            } else {
                say!("{line}");
            }
        }
    }
}

/// Runs `calibrate`.
pub fn run(args: &CalibrateArgs) -> anyhow::Result<()> {
    crate::limits::check_resamples("--bootstrap", args.bootstrap)?;
    let sessions = open(&args.sessions, args.drop_bad_strokes, &[("--json", args.json.as_deref())])?;
    let sessions: Vec<&Session> = sessions.iter().collect();
    let options = CalibrateOptions {
        settings: settings(args.objective, args.variant),
        bootstrap: (args.bootstrap > 0).then(|| BootstrapSettings {
            resamples: args.bootstrap,
            seed: args.seed,
            ..BootstrapSettings::default()
        }),
        profile: if args.smart_compensation { CorrectionProfile::Descending } else { CorrectionProfile::Constant },
    };
    let bar = (args.bootstrap > 0).then(|| crate::progress::bar(args.bootstrap as u64, "resamples"));
    let report = rowdyn::calibrate_jointly(&sessions, &options, &|done| bar.iter().for_each(|b| b.set_position(done as u64)));
    bar.iter().for_each(indicatif::ProgressBar::finish_and_clear);
    let report = report?;
    crate::finite::check_finite(&report)?;
    match &args.json {
        Some(target) => write_json(&report, target),
        None => {
            for data in &report.data {
                if sessions.len() > 1 && !data.assumed.is_empty() {
                    say!("{}:", data.session);
                }
                crate::output::say_lines(&rowdyn::text::assumed_lines(&data.assumed));
            }
            print_calibration(&sessions, &report.calibration);
            print_data(&report.data);
            Ok(())
        }
    }
}

fn print_calibration(sessions: &[&Session], c: &Calibration) {
    let names: Vec<&str> = sessions.iter().map(|s| s.name()).collect();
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
    if let Some(b) = &c.bootstrap {
        say!("intervals: {} % {} bootstrap over {} resamples ({} failed)", b.level * 100.0, b.method, b.resamples, b.failed);
        if !b.estimate_outside_interval.is_empty() {
            say!(
                "warning: the estimate lies outside its own interval for {}: the interval says little",
                b.estimate_outside_interval.join(", ")
            );
        }
    }
    say!("  seat  name        gain    95 % CI              offset (N)   95 % CI (N)        foot force change");
    let crew = sessions[0].crew();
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
    for warning in &c.warnings {
        say!("  warning: {warning}");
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
    /// Drop (and count) the strokes that contain an implausible value or
    /// cross a hole in the time axis (the manifest's `bad_data: DropStrokes`).
    #[arg(long)]
    drop_bad_strokes: bool,
}

/// Runs `fit-params`.
pub fn run_fit(args: &FitParamsArgs) -> anyhow::Result<()> {
    let sessions = open(std::slice::from_ref(&args.session), args.drop_bad_strokes, &[("--json", args.json.as_deref())])?;
    let json = sessions[0].fit_parameters(&ParameterFitSettings {
        calibration: settings(args.objective, VariantArg::Measured),
        ..ParameterFitSettings::default()
    })?;
    crate::finite::check_finite(&json)?;
    let fit = &json.fit;
    match &args.json {
        Some(target) => write_json(&json, target),
        None => {
            crate::output::say_lines(&rowdyn::text::assumed_lines(&json.assumed));
            say!("{}: model parameters minimising the boat-acceleration RMSE", sessions[0].name());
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
            print_data(std::slice::from_ref(&SessionData {
                session: sessions[0].name().to_owned(),
                report: json.data.clone(),
                assumed: Vec::new(),
            }));
            Ok(())
        }
    }
}
