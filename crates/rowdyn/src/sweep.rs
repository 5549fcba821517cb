//! A sweep file made ready to run: its session's model, the calibrated
//! correction and the rigging model in the file's mode.

use std::io::Write;
use std::path::Path;

use rowdyn_calibration::{calibrate, Calibration, CalibrationSettings};
use rowdyn_dynamics::{CrewModel, FootCorrection, RowerMotionMethod};
use rowdyn_rigging::{run_sweep_with_progress, CrewChange, Grid, Outcome, RiggingError, RiggingModel, SweepFile, SweepSummary};

use crate::Error;

/// A sweep file ready to run (`rowdyn sweep`, the report's rigging section,
/// `rowdyn serve`): its session's crew model, the grid, the foot-force
/// correction (calibrated first, with the default balanced objective, when
/// the file says `calibrate: true`) and the rigging model in the file's mode.
///
/// A crew with gate sensors only (no foot-stretcher force for some rower)
/// has nothing to calibrate: its baseline takes the rowers' motion from the
/// `crew` method (the crew's total motion from the measured boat
/// acceleration), so the sweep runs in every mode and its unchanged rigging
/// reproduces the measured mean speed; [`PreparedSweep::notes`] says so.
#[derive(Debug, Clone)]
pub struct PreparedSweep {
    /// The sweep file.
    pub file: SweepFile,
    /// Its session's crew model.
    pub model: CrewModel,
    /// The checked grid.
    pub grid: Grid,
    /// The calibration, with `calibrate: true`.
    pub calibration: Option<Calibration>,
    /// The correction the rigging model uses (the calibrated one, or none).
    pub correction: FootCorrection,
    /// The rigging model.
    pub rigging: RiggingModel,
    /// Where the baseline's rower motion comes from: `forces` or `crew`.
    pub rower_motion: RowerMotionMethod,
    /// What a user should know (e.g. a calibration that was not possible).
    pub notes: Vec<String>,
}

impl PreparedSweep {
    /// Loads the sweep file at `path`, its session, and everything a sweep needs.
    ///
    /// # Errors
    /// The sweep file or its session cannot be loaded, its grid does not fit
    /// the crew ([`Error::Rigging`]), or the calibration fails ([`Error::CalibrateSweep`]).
    pub fn load(path: &Path) -> Result<PreparedSweep, Error> {
        PreparedSweep::from_file(SweepFile::load(path)?)
    }

    /// As [`PreparedSweep::load`] for a sweep file already in memory (e.g.
    /// `rowdyn serve`'s, made for a session manifest).
    ///
    /// # Errors
    /// As [`PreparedSweep::load`].
    pub fn from_file(file: SweepFile) -> Result<PreparedSweep, Error> {
        let path = file.path.as_path();
        let model = file.load_crew_model()?;
        let grid = file.grid(&model.crew.seats())?;
        if !model.stroke.has_all_foot_forces() {
            let mut notes = vec![format!(
                "{}: no foot-stretcher force for every rower: the baseline's rower motion is the `crew` method's \
                 (the crew's total motion from the measured boat acceleration, split by handle path)",
                file.session_path.display()
            )];
            if file.spec.calibrate {
                notes.push("`calibrate: true` ignored: there are no foot-force sensors to calibrate".to_owned());
            }
            let rigging = RiggingModel::for_sweep_crew_motion(&model, &file)?;
            let correction = FootCorrection::identity(&model.crew);
            return Ok(PreparedSweep {
                file,
                model,
                grid,
                calibration: None,
                correction,
                rigging,
                rower_motion: RowerMotionMethod::Crew,
                notes,
            });
        }
        let calibration = if file.spec.calibrate {
            Some(calibrate(&model, &CalibrationSettings::default()).map_err(|source| Error::CalibrateSweep {
                sweep: path.to_owned(),
                session: file.session_path.clone(),
                source: Box::new(source),
            })?)
        } else {
            None
        };
        let correction = calibration.as_ref().map_or_else(|| FootCorrection::identity(&model.crew), Calibration::correction);
        let rigging = RiggingModel::for_sweep(&model, &correction, &file)?;
        Ok(PreparedSweep {
            file,
            model,
            grid,
            calibration,
            correction,
            rigging,
            rower_motion: RowerMotionMethod::Forces,
            notes: Vec::new(),
        })
    }

    /// One configuration of the crew.
    ///
    /// # Errors
    /// A seat the crew lacks, or an infeasible configuration with its reason.
    pub fn evaluate(&self, change: &CrewChange) -> Result<Outcome, RiggingError> {
        self.rigging.evaluate(change)
    }

    /// The whole grid on `threads` threads (0: all cores), streamed to
    /// `writer` as CSV (CLI.md `sweep --out`); `progress` is told how many
    /// configurations are done.
    ///
    /// # Errors
    /// A failed write or thread pool.
    pub fn run(&self, threads: usize, writer: &mut impl Write, progress: &(dyn Fn(u64) + Sync)) -> Result<SweepSummary, Error> {
        Ok(run_sweep_with_progress(&self.rigging, &self.grid, threads, writer, progress)?)
    }
}
