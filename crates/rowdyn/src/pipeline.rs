//! The steps under [`crate::Session`]'s methods: model, analyse, calibrate,
//! fit the model parameters.

use std::sync::atomic::AtomicBool;

use rowdyn_calibration::{
    bootstrap_until, calibrate_joint, fit_parameters, kinematic_model, BootstrapSettings, Calibration, CalibrationSettings,
    KinematicSettings, ParameterFit, ParameterFitSettings,
};
use rowdyn_dynamics::{Analysis, AnalysisOptions, CorrectionProfile, CrewGates, CrewModel, DataReport, ProcessSettings};
use rowdyn_session::Session as Loaded;
use serde::Serialize;

use crate::{Error, Session};

/// The crew model of a loaded session with the default signal chain
/// (docs/model.md §2): filtered, cut at the stroke seat's catches, averaged,
/// `v_avg` from a calibrated speed channel where there is one.
///
/// # Errors
/// [`Error::Analyse`] naming the session (too few strokes, a channel missing…).
pub fn model(session: &Loaded) -> Result<CrewModel, Error> {
    model_with(session, &ProcessSettings::default())
}

/// [`model`] with other signal-chain settings.
///
/// # Errors
/// [`Error::Analyse`] naming the session.
pub fn model_with(session: &Loaded, settings: &ProcessSettings) -> Result<CrewModel, Error> {
    session.crew_model(settings).map_err(|source| Error::Analyse { path: session.manifest_path.clone(), source: Box::new(source) })
}

/// Every method of the model on `model`, with its quality measures.
/// Methods that lack a channel are reported as skipped.
///
/// The `kinematic` rower model is fitted here first (with the default
/// [`KinematicSettings`], crew-shared, cross-validated, by the solver of
/// `options.kinematic_solver`) unless `model`
/// already carries one; a fit that fails is reported in its place.
pub fn analyse(model: &CrewModel, options: &AnalysisOptions) -> Analysis {
    analyse_with(model, options, &CrewGates::of(&model.stroke, &model.crew))
}

/// [`analyse`] with the crew's gates measured once (`gates` of
/// [`CrewGates::of`] on `model`'s stroke and crew).
pub(crate) fn analyse_with(model: &CrewModel, options: &AnalysisOptions, gates: &CrewGates) -> Analysis {
    if model.kinematic.is_some() {
        return Analysis::run_with(model, options, gates);
    }
    let settings = KinematicSettings { method: options.kinematic_solver, ..KinematicSettings::default() };
    match kinematic_model(model, &settings) {
        Ok(kinematic) => {
            let fitted = CrewModel { kinematic: Some(kinematic), ..model.clone() };
            Analysis::run_with(&fitted, options, gates)
        }
        Err(e) => {
            let mut analysis = Analysis::run_with(model, options, gates);
            let reason = format!("the kinematic fit failed: {e}");
            analysis.rower_motion.kinematic.skipped = Some(reason.clone());
            analysis.boat_accel.m_sys_kinematic.skipped = Some(reason);
            analysis
        }
    }
}

/// How to calibrate the foot forces.
#[derive(Debug, Clone, Default)]
pub struct CalibrateOptions {
    /// Objective, variant, bounds.
    pub settings: CalibrationSettings,
    /// Bootstrap intervals (none without, or with 0 resamples).
    pub bootstrap: Option<BootstrapSettings>,
    /// How the correction is spread over the stroke (thesis §6: `Descending`
    /// is the "smart compensation").
    pub profile: CorrectionProfile,
}

/// One session's `data` entry: gaps filled, strokes dropped, dead channels.
#[derive(Debug, Clone, Serialize)]
pub struct SessionData {
    /// The session's name.
    pub session: String,
    /// What was done to its data.
    #[serde(flatten)]
    pub report: DataReport,
    /// Every value the session assumed rather than read, once (docs/cli.md,
    /// "Assumed values"); empty for a manifest that gives everything.
    pub assumed: Vec<crate::Assumed>,
}

/// `rowdyn calibrate --json`: the calibration, how the correction is spread
/// over the stroke, and what was done to every session's data.
#[derive(Debug, Clone, Serialize)]
pub struct CalibrationReport {
    /// How the correction is spread over the stroke.
    pub correction_profile: CorrectionProfile,
    /// The joint gain and offset per rower, with their quality.
    #[serde(flatten)]
    pub calibration: Calibration,
    /// Per session, in the order given.
    pub data: Vec<SessionData>,
}

/// One gain and offset per rower over one or several sessions of the same
/// crew (`rowdyn calibrate`), with bootstrap intervals when asked for;
/// `progress` is told how many resamples are done. A single session's
/// result has no per-session list.
///
/// # Errors
/// [`Error::NothingToCalibrate`] for a session without foot-force sensors;
/// [`Error::Calibration`]: crews that differ, a program clarabel cannot solve.
pub fn calibrate_jointly(
    sessions: &[&Session],
    options: &CalibrateOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<CalibrationReport, Error> {
    calibrate_jointly_until(sessions, options, progress, &AtomicBool::new(false))
}

/// [`calibrate_jointly`] whose bootstrap stops as soon as `stop` is set (by
/// another thread: a front end's Ctrl-C or cancel button).
///
/// # Errors
/// As [`calibrate_jointly`], and [`Error::Calibration`] with
/// `CalibrationError::Stopped` once stopped.
pub fn calibrate_jointly_until(
    sessions: &[&Session],
    options: &CalibrateOptions,
    progress: &(dyn Fn(usize) + Sync),
    stop: &AtomicBool,
) -> Result<CalibrationReport, Error> {
    let mut models = Vec::with_capacity(sessions.len());
    for session in sessions {
        let model = session.model()?;
        check_calibratable(session.loaded(), model)?;
        models.push((session.name(), CrewModel { correction_profile: options.profile, ..model.clone() }));
    }
    let pairs: Vec<(&str, &CrewModel)> = models.iter().map(|(n, m)| (*n, m)).collect();
    let mut calibration = solve(&pairs, options, progress, stop)?;
    if sessions.len() == 1 {
        calibration.sessions = None;
    }
    let data = models
        .iter()
        .zip(sessions)
        .map(|((name, model), session)| SessionData {
            session: (*name).to_owned(),
            report: DataReport::of(&model.stroke),
            assumed: session.assumed().to_vec(),
        })
        .collect();
    Ok(CalibrationReport { correction_profile: options.profile, calibration, data })
}

fn solve(
    sessions: &[(&str, &CrewModel)],
    options: &CalibrateOptions,
    progress: &(dyn Fn(usize) + Sync),
    stop: &AtomicBool,
) -> Result<Calibration, Error> {
    Ok(match &options.bootstrap {
        Some(boot) if boot.resamples > 0 => bootstrap_until(sessions, &options.settings, boot, progress, stop)?,
        _ => calibrate_joint(sessions, &options.settings)?,
    })
}

/// Whether `model` (of `session`) has foot forces to calibrate. A foot
/// sensor that is there but dead is a sensor fault, not a gate-only boat:
/// the calibration itself says which rower is then not identifiable.
///
/// # Errors
/// [`Error::NothingToCalibrate`] naming the session and the channels it lacks.
pub fn check_calibratable(session: &Loaded, model: &CrewModel) -> Result<(), Error> {
    let dead = &model.stroke.filtered.dead_channels;
    let missing: Vec<rowdyn_signal::Channel> = model
        .rowers
        .iter()
        .filter(|r| r.foot_n.is_none())
        .map(|r| rowdyn_signal::Channel::foot_force(r.seat))
        .filter(|c| !dead.contains_key(c))
        .collect();
    if missing.is_empty() {
        Ok(())
    } else {
        Err(Error::NothingToCalibrate { path: session.manifest_path.clone(), missing })
    }
}

/// The calibration of one loaded session's `model`, the error naming its manifest.
///
/// # Errors
/// [`Error::NothingToCalibrate`] for a crew without foot-force sensors,
/// [`Error::Calibrate`] naming the session.
pub fn calibrate_session(
    session: &Loaded,
    model: &CrewModel,
    settings: &CalibrationSettings,
    resamples: Option<&BootstrapSettings>,
) -> Result<Calibration, Error> {
    check_calibratable(session, model)?;
    let options = CalibrateOptions { settings: *settings, bootstrap: resamples.cloned(), profile: model.correction_profile };
    let mut result = solve(&[(session.name.as_str(), model)], &options, &|_| {}, &AtomicBool::new(false)).map_err(|e| match e {
        Error::Calibration(source) => Error::Calibrate { path: session.manifest_path.clone(), source },
        other => other,
    })?;
    result.sessions = None;
    Ok(result)
}

/// `rowdyn fit-params --json`: the fit and what was done to the data.
#[derive(Debug, Clone, Serialize)]
pub struct FitReport {
    /// The fitted parameters.
    #[serde(flatten)]
    pub fit: ParameterFit,
    /// What was done to the session's data.
    pub data: DataReport,
    /// Every value the session assumed rather than read, once.
    pub assumed: Vec<crate::Assumed>,
}

impl Session {
    /// The foot-force calibration of this session alone, the error naming it.
    ///
    /// # Errors
    /// As [`calibrate_session`].
    pub fn calibrate(&self, settings: &CalibrationSettings, resamples: Option<&BootstrapSettings>) -> Result<Calibration, Error> {
        calibrate_session(self.loaded(), self.model()?, settings, resamples)
    }

    /// The model parameters (%rb, %added, C1, v_avg) that minimise the
    /// boat-acceleration RMSE within bounds (`rowdyn fit-params`).
    ///
    /// # Errors
    /// [`Error::NothingToCalibrate`] for a gate-only crew, [`Error::Calibration`]
    /// for bounds that make no sense or a solver failure.
    pub fn fit_parameters(&self, settings: &ParameterFitSettings) -> Result<FitReport, Error> {
        let model = self.model()?;
        check_calibratable(self.loaded(), model)?;
        Ok(FitReport { fit: fit_parameters(model, settings)?, data: DataReport::of(&model.stroke), assumed: self.assumed().to_vec() })
    }
}
