//! A sweep file made ready to run: its session's model, the calibrated
//! correction and the rigging model in the file's mode.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use rowdyn_calibration::{calibrate as calibrate_model, Calibration, CalibrationError, CalibrationSettings};
use rowdyn_dynamics::{CrewModel, DataReport, FootCorrection, ProcessSettings, RowerMotionMethod};
use rowdyn_rigging::{
    optimise_bounded, refine_best, run_sweep_columns, run_sweep_table, run_sweep_table_until, run_sweep_with_progress, Axis, AxisEnd,
    CrewChange, CsvColumns, Grid, Mode, OptimiseOptions, Outcome, Param, RefineOptions, RefinedBest, RiggingError, RiggingModel,
    RiggingOptions, SweepFile, SweepProgress, SweepSpec, SweepSummary, SweepTable,
};
use serde::Serialize;

use crate::table::{change_text, Cell, Column, Table};
use crate::{Error, OpenOptions, Session};

/// The Parquet sweep table's key of the session's assumed values (JSON, as
/// `rowdyn sweep --json`'s `assumed`).
#[cfg(feature = "parquet")]
pub const KEY_ASSUMED: &str = "rowdyn.assumed";
/// The Parquet sweep table's key of the sweep's notes (JSON list of text).
#[cfg(feature = "parquet")]
pub const KEY_NOTES: &str = "rowdyn.notes";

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
    /// Every value the session assumed rather than read, once (empty for a
    /// crew model given in memory, [`PreparedSweep::new`]).
    pub assumed: Vec<crate::Assumed>,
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

    /// As [`PreparedSweep::load`] for a sweep file already in memory.
    ///
    /// # Errors
    /// As [`PreparedSweep::load`].
    pub fn from_file(file: SweepFile) -> Result<PreparedSweep, Error> {
        let session = Session::open(&file.session_path, &OpenOptions::default())?;
        // A sweep's model error is the session's own message, without the analysing step.
        let model = session.loaded().crew_model(&ProcessSettings::default())?;
        Ok(PreparedSweep { assumed: session.assumed().to_vec(), ..PreparedSweep::new(file, model)? })
    }

    /// The sweep `file` describes, of its session's crew `model` (already
    /// built, e.g. from a session in memory): checks the grid, calibrates
    /// when the file says `calibrate: true`, builds the rigging model.
    ///
    /// # Errors
    /// As [`PreparedSweep::load`], without the loading.
    pub fn new(file: SweepFile, model: CrewModel) -> Result<PreparedSweep, Error> {
        let crew: Vec<_> = model.crew.rowers.iter().map(|r| (r.seat, r.side)).collect();
        let grid = file.grid_for(&crew)?;
        let prepared = PreparedRigging::new(&model, sweep_options(&file.spec), file.spec.calibrate, &file.session_path, |source| {
            Error::CalibrateSweep { sweep: file.path.clone(), session: file.session_path.clone(), source: Box::new(source) }
        })?;
        let PreparedRigging { calibration, correction, rigging, rower_motion, notes } = prepared;
        Ok(PreparedSweep { file, model, grid, calibration, correction, rigging, rower_motion, notes, assumed: Vec::new() })
    }

    /// The rigging model of this sweep's baseline (the same crew model,
    /// correction and rower motion) in another `mode`: what `rowdyn serve`
    /// offers beside the file's own mode. A gate-only crew gets the `crew`
    /// rower motion in every mode, as [`PreparedSweep::new`] gives it.
    ///
    /// # Errors
    /// As [`RiggingModel::with_options`]: e.g. `Hydrodynamic` without a boat speed.
    pub fn rigging_in(&self, mode: Mode) -> Result<RiggingModel, RiggingError> {
        if mode == self.rigging.mode() {
            return Ok(self.rigging.clone());
        }
        rigging_on(&self.model, &self.correction, self.rower_motion, RiggingOptions { mode, ..sweep_options(&self.file.spec) })
    }

    /// One configuration of the crew.
    ///
    /// # Errors
    /// A seat the crew lacks, or an infeasible configuration with its reason.
    pub fn evaluate(&self, change: &CrewChange) -> Result<Outcome, RiggingError> {
        self.rigging.evaluate(change)
    }

    /// The whole grid on `threads` threads (0: all cores), streamed to
    /// `writer` as CSV (docs/cli.md `sweep --out`); `progress` is told how many
    /// configurations are done.
    ///
    /// # Errors
    /// A failed write or thread pool.
    pub fn run(&self, threads: usize, writer: &mut impl Write, progress: &(dyn Fn(u64) + Sync)) -> Result<SweepSummary, Error> {
        Ok(run_sweep_with_progress(&self.rigging, &self.grid, threads, writer, progress)?)
    }
}

impl PreparedSweep {
    /// The CSV columns `spec` names (docs/cli.md `--columns`: column names and
    /// the groups `default`, `all`, `axes`, `work`, `audit`, `band`), or the
    /// default ones without a spec.
    ///
    /// # Errors
    /// A name that is neither a column of this sweep nor a group.
    pub fn columns(&self, spec: Option<&str>) -> Result<CsvColumns, Error> {
        let seats = self.rigging.seats();
        match spec {
            None => Ok(CsvColumns::default_for(&self.grid, &seats)),
            Some(spec) => Ok(CsvColumns::parse(spec, &self.grid, &seats).map_err(RiggingError::from)?),
        }
    }

    /// [`PreparedSweep::run`] in `columns`, telling `progress` how the tables
    /// and the rows advance.
    ///
    /// # Errors
    /// A failed write or thread pool.
    pub fn run_observed(
        &self,
        columns: &CsvColumns,
        threads: usize,
        writer: &mut impl Write,
        progress: &SweepProgress<'_>,
    ) -> Result<SweepSummary, RiggingError> {
        run_sweep_columns(&self.rigging, &self.grid, columns, threads, writer, progress)
    }

    /// [`PreparedSweep::run_observed`] as Parquet (docs/formats.md, the
    /// Parquet sweep table): the same columns and rows at full `f64`
    /// precision, with the session's assumed values ([`KEY_ASSUMED`]) and the
    /// sweep's notes ([`KEY_NOTES`]) as JSON in the file's key-value
    /// metadata beside the rigging crate's own (version, mode, summary).
    ///
    /// # Errors
    /// A failed write or thread pool.
    #[cfg(feature = "parquet")]
    pub fn run_parquet<W: Write + Send>(
        &self,
        columns: &CsvColumns,
        threads: usize,
        writer: &mut W,
        progress: &SweepProgress<'_>,
    ) -> Result<SweepSummary, RiggingError> {
        let json = |value: Result<String, serde_json::Error>| value.map_err(|e| RiggingError::Io(std::io::Error::other(e)));
        let metadata = [
            (KEY_ASSUMED.to_owned(), json(serde_json::to_string(&self.assumed))?),
            (KEY_NOTES.to_owned(), json(serde_json::to_string(&self.notes))?),
        ];
        rowdyn_rigging::run_sweep_parquet(&self.rigging, &self.grid, columns, threads, writer, progress, &metadata)
    }

    /// The whole grid on `threads` threads (0: all cores) into column
    /// buffers: the rows [`PreparedSweep::run`] writes as CSV, held in memory.
    ///
    /// # Errors
    /// A grid too large for memory, or a thread pool that cannot start.
    pub fn run_table(&self, threads: usize, progress: &(dyn Fn(u64) + Sync)) -> Result<SweepTable, Error> {
        Ok(run_sweep_table(&self.rigging, &self.grid, threads, progress)?)
    }

    /// [`PreparedSweep::run_table`] that stops as soon as `stop` is set (by
    /// another thread: a front end's Ctrl-C or cancel button).
    ///
    /// # Errors
    /// As [`PreparedSweep::run_table`], and [`RiggingError::Stopped`] once stopped.
    pub fn run_table_until(&self, threads: usize, progress: &(dyn Fn(u64) + Sync), stop: &AtomicBool) -> Result<SweepTable, Error> {
        Ok(run_sweep_table_until(&self.rigging, &self.grid, threads, progress, stop)?)
    }

    /// Configurations of the grid.
    pub fn configurations(&self) -> u64 {
        self.grid.configurations()
    }

    /// Bytes [`PreparedSweep::run_table`]'s table will take (with the band's
    /// columns when the session's speed has a band): checked by a front end
    /// against its memory limit before the sweep starts.
    pub fn table_bytes(&self) -> u64 {
        let band = matches!(self.rigging.speed_band(), Some(Ok(_)));
        SweepTable::bytes_for(self.configurations(), self.grid.axes.len(), self.model.rowers.len(), band)
    }

    /// What `rowdyn sweep --json` reports about a finished sweep (docs/cli.md).
    pub fn report(&self, summary: SweepSummary, threads: usize, refined: Option<RefinedBest>) -> SweepReport {
        let best_on_bounds = summary
            .best
            .as_ref()
            .map(|best| {
                let end = |e: AxisEnd| if e == AxisEnd::Upper { "upper end" } else { "lower end" };
                self.grid.ends_on_bounds(&best.values).into_iter().map(|(axis, e)| format!("{axis} ({})", end(e))).collect()
            })
            .unwrap_or_default();
        SweepReport {
            sweep: (!self.file.path.as_os_str().is_empty()).then(|| self.file.path.clone()),
            session: self.file.session_path.clone(),
            calibrated: self.calibration.is_some(),
            correction: self.correction.clone(),
            notes: self.notes.clone(),
            threads,
            configurations_per_s: summary.configurations as f64 / summary.elapsed_s.max(1e-9),
            columns: self.grid.axes.iter().map(|a| a.column()).collect(),
            summary,
            best_on_bounds,
            refined,
            data: DataReport::of(&self.model.stroke),
            assumed: self.assumed.clone(),
            params: self.grid.axes.iter().map(|a| a.param).collect(),
        }
    }
}

/// A finished sweep as `rowdyn sweep --json` reports it (docs/cli.md; the
/// Python package returns the same).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepReport {
    /// The sweep file (`None` for a sweep built in memory, [`SweepFile::in_memory`]).
    pub sweep: Option<PathBuf>,
    /// Its session manifest.
    pub session: PathBuf,
    /// Whether the foot forces were calibrated first (`false` when the
    /// file asks for it but the crew has no foot sensors: see `notes`).
    pub calibrated: bool,
    /// The correction the rigging model used.
    pub correction: FootCorrection,
    /// What a user should know ([`PreparedSweep::notes`]).
    pub notes: Vec<String>,
    /// Worker threads.
    pub threads: usize,
    /// Configurations evaluated per second of wall time.
    pub configurations_per_s: f64,
    /// What the sweep did.
    #[serde(flatten)]
    pub summary: SweepSummary,
    /// The axes' column names, in axis order.
    pub columns: Vec<String>,
    /// Axes on which the fastest configuration sits at the end of its range
    /// (the optimum may lie outside the grid).
    pub best_on_bounds: Vec<String>,
    /// The refined optimum, when asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub refined: Option<RefinedBest>,
    /// What was done to the session's data.
    pub data: DataReport,
    /// Every value the session assumed rather than read, once.
    pub assumed: Vec<crate::Assumed>,
    /// The axes' parameters, in axis order (for printing a change in its
    /// unit: cm for lengths, % for factors).
    #[serde(skip)]
    pub params: Vec<Param>,
}

/// The blade fit's warnings (rowers whose recorded blade the law does not
/// describe), as sweep notes.
fn blade_warnings(rigging: &RiggingModel) -> Vec<String> {
    rigging.blade_fit().map(|f| f.warnings.iter().map(|w| format!("blade law: {w}")).collect()).unwrap_or_default()
}

/// The rigging options a sweep file asks for.
fn sweep_options(spec: &SweepSpec) -> RiggingOptions {
    RiggingOptions { thesis_5_3: spec.thesis_5_3, mode: spec.mode, blade_law: spec.blade_law, ..RiggingOptions::default() }
}

/// The rigging model with `options` on a baseline whose rower motion is
/// `rower_motion`: the foot forces corrected by `correction`, or the crew's
/// motion from the boat.
fn rigging_on(
    model: &CrewModel,
    correction: &FootCorrection,
    rower_motion: RowerMotionMethod,
    options: RiggingOptions,
) -> Result<RiggingModel, RiggingError> {
    match rower_motion {
        RowerMotionMethod::Crew => RiggingModel::for_crew_motion(model, options),
        _ => RiggingModel::with_options(model, correction, options),
    }
}

/// A rigging model made ready for what-ifs: the foot forces calibrated
/// first (the balanced objective) when asked, and for a crew with gate
/// sensors only (no foot-stretcher force for some rower) the `crew` rower
/// motion, the crew's total motion from the measured boat acceleration, so
/// that its unchanged rigging reproduces the measured mean speed.
#[derive(Debug, Clone)]
pub struct PreparedRigging {
    /// The calibration, when asked for and possible.
    pub calibration: Option<Calibration>,
    /// The correction the rigging model uses (the calibrated one, or none).
    pub correction: FootCorrection,
    /// The rigging model.
    pub rigging: RiggingModel,
    /// Where the baseline's rower motion comes from: `forces` or `crew`.
    pub rower_motion: RowerMotionMethod,
    /// What a user should know (a calibration that was not possible, the blade law's warnings).
    pub notes: Vec<String>,
}

impl PreparedRigging {
    fn new(
        model: &CrewModel,
        options: RiggingOptions,
        calibrate: bool,
        session_path: &Path,
        calibration_failed: impl FnOnce(CalibrationError) -> Error,
    ) -> Result<PreparedRigging, Error> {
        if !model.stroke.has_all_foot_forces() {
            let mut notes = vec![format!(
                "{}: no foot-stretcher force for every rower: the baseline's rower motion is the `crew` method's \
                 (the crew's total motion from the measured boat acceleration, split by handle path)",
                session_path.display()
            )];
            if calibrate {
                notes.push("`calibrate: true` ignored: there are no foot-force sensors to calibrate".to_owned());
            }
            let rigging = RiggingModel::for_crew_motion(model, options)?;
            notes.extend(blade_warnings(&rigging));
            let correction = FootCorrection::identity(&model.crew);
            return Ok(PreparedRigging { calibration: None, correction, rigging, rower_motion: RowerMotionMethod::Crew, notes });
        }
        let calibration =
            if calibrate { Some(calibrate_model(model, &CalibrationSettings::default()).map_err(calibration_failed)?) } else { None };
        let correction = calibration.as_ref().map_or_else(|| FootCorrection::identity(&model.crew), Calibration::correction);
        let rigging = RiggingModel::with_options(model, &correction, options)?;
        let notes = blade_warnings(&rigging);
        Ok(PreparedRigging { calibration, correction, rigging, rower_motion: RowerMotionMethod::Forces, notes })
    }
}

impl Session {
    /// The rigging model of this session with `options` (its mode), the
    /// foot forces calibrated first when `calibrate` ([`PreparedRigging`]).
    ///
    /// # Errors
    /// The model cannot be built, the calibration fails, or the session's own
    /// rigging fails a check.
    pub fn prepare_rigging(&self, options: RiggingOptions, calibrate: bool) -> Result<PreparedRigging, Error> {
        let path = self.path().to_owned();
        PreparedRigging::new(self.model()?, options, calibrate, &path, |source| Error::Calibrate {
            path: path.clone(),
            source: Box::new(source),
        })
    }

    /// The rigging model of this session with `options`, its rowers' motion
    /// from their foot forces corrected by `correction`.
    ///
    /// # Errors
    /// A correction of another crew, a channel the mode needs, or a baseline
    /// rigging that fails a check.
    pub fn rigging_model(&self, options: RiggingOptions, correction: &FootCorrection) -> Result<RiggingModel, Error> {
        Ok(RiggingModel::with_options(self.model()?, correction, options)?)
    }

    /// The rigging model of this session with other `options` (e.g. another
    /// mode) on `prepared`'s baseline: its correction and its rower motion,
    /// so that a gate-only crew gets the `crew` motion in every mode.
    ///
    /// # Errors
    /// As [`Session::rigging_model`]: e.g. `Hydrodynamic` without a boat speed.
    pub fn rigging_like(&self, prepared: &PreparedRigging, options: RiggingOptions) -> Result<RiggingModel, Error> {
        Ok(rigging_on(self.model()?, &prepared.correction, prepared.rower_motion, options)?)
    }

    /// A sweep of this session described by `spec` (its `session` field is
    /// replaced by this session's path), as a sweep file would run it.
    ///
    /// # Errors
    /// As [`PreparedSweep::new`].
    pub fn sweep(&self, spec: SweepSpec) -> Result<PreparedSweep, Error> {
        let path = self.path().to_owned();
        let file = SweepFile::in_memory(SweepSpec { session: path.clone(), ..spec }, path);
        PreparedSweep::new(file, self.model()?.clone())
    }
}

/// `rowdyn sweep --optimise --json`.
#[derive(Debug, Clone, Serialize)]
pub struct OptimiseReport {
    /// The sweep file.
    pub sweep: PathBuf,
    /// Its session manifest.
    pub session: PathBuf,
    /// Whether the file asks for calibrated foot forces.
    pub calibrated: bool,
    /// The rigging model's mode.
    pub mode: Mode,
    /// The unchanged rigging's mean speed (m/s).
    pub baseline_mean_speed_mps: f64,
    /// The axes' column names, in axis order.
    pub columns: Vec<String>,
    /// The optimum within the axes' ranges.
    pub optimised: RefinedBest,
    /// What was done to the session's data.
    pub data: DataReport,
    /// Every value the session assumed rather than read, once.
    pub assumed: Vec<crate::Assumed>,
}

/// Two axes of a sweep evaluated against each other, the other axes at
/// their value closest to no change ([`Grid::slice`]): the heat maps' data.
#[derive(Debug, Clone)]
pub struct SweepSlice {
    /// The x axis.
    pub x: Axis,
    /// The y axis.
    pub y: Axis,
    /// How many other axes were held at no change.
    pub others: usize,
    /// Mean boat speed (m/s) per cell, row by row along y; `None` where infeasible.
    pub speed_mps: Vec<Vec<Option<f64>>>,
    /// The crew's handle work per stroke (J) per cell.
    pub work_j: Vec<Vec<Option<f64>>>,
    /// Cells that create energy: implied blade slip negative or closure beyond tolerance (docs/model.md §8).
    pub creates_energy: Vec<Vec<bool>>,
    /// How many cells create energy.
    pub energy_creating_cells: usize,
    /// The first five cells that create energy, with their implied slip and closure.
    pub energy_creating: Table,
    /// The first five infeasible cells, with their reasons.
    pub infeasible: Table,
}

/// Cells listed in a slice's tables.
const LISTED_CELLS: usize = 5;

impl PreparedSweep {
    /// The index of the axis named `column` (e.g. `r1_inboard`).
    ///
    /// # Errors
    /// [`Error::NoAxis`] listing the axes.
    pub fn axis(&self, column: &str) -> Result<usize, Error> {
        self.grid
            .axes
            .iter()
            .position(|a| a.column() == column)
            .ok_or_else(|| Error::NoAxis { column: column.to_owned(), axes: self.grid.axes.iter().map(|a| a.column()).collect() })
    }

    /// Every pair of values of axes `x` and `y`, evaluated.
    ///
    /// # Errors
    /// Axes that are not two different axes of the grid.
    pub fn slice(&self, x: usize, y: usize) -> Result<SweepSlice, Error> {
        let slice = self.grid.slice(x, y).map_err(RiggingError::from)?;
        let (ax, ay) = (slice.x, slice.y);
        let describe =
            |xv: f64, yv: f64| format!("{} {}, {} {}", ax.column(), change_text(ax.param, xv), ay.column(), change_text(ay.param, yv));
        let (mut speed, mut work, mut marked) = (Vec::new(), Vec::new(), Vec::new());
        let (mut infeasible, mut energy_creating, mut energy_creating_cells) = (Vec::new(), Vec::new(), 0);
        for yv in &ay.values {
            let (mut speed_row, mut work_row, mut marked_row) = (Vec::new(), Vec::new(), Vec::new());
            for xv in &ax.values {
                match self.rigging.evaluate(&slice.change(*xv, *yv)) {
                    Ok(o) => {
                        speed_row.push(Some(o.mean_speed_mps));
                        work_row.push(Some(o.rowers.iter().map(|r| r.work_j).sum::<f64>()));
                        marked_row.push(o.audit.creates_energy);
                        if o.audit.creates_energy {
                            energy_creating_cells += 1;
                            if energy_creating.len() < LISTED_CELLS {
                                energy_creating.push(vec![
                                    Cell::text(describe(*xv, *yv)),
                                    Cell::text(format!("{:.1} J", o.audit.implied_slip_j)),
                                    Cell::text(format!("{:+.1} J", o.audit.closure_j)),
                                ]);
                            }
                        }
                    }
                    Err(e) => {
                        speed_row.push(None);
                        work_row.push(None);
                        marked_row.push(false);
                        if infeasible.len() < LISTED_CELLS {
                            infeasible.push(vec![Cell::text(describe(*xv, *yv)), Cell::text(e.to_string())]);
                        }
                    }
                }
            }
            speed.push(speed_row);
            work.push(work_row);
            marked.push(marked_row);
        }
        let columns = |rest: &[&str]| std::iter::once("configuration").chain(rest.iter().copied()).map(Column::new).collect::<Vec<_>>();
        Ok(SweepSlice {
            x: ax.clone(),
            y: ay.clone(),
            others: slice.others,
            speed_mps: speed,
            work_j: work,
            creates_energy: marked,
            energy_creating_cells,
            energy_creating: Table::new(
                "sweep-energy-creating",
                format!("Configurations of the heat map that create energy ({energy_creating_cells} cells; first five)"),
                columns(&["implied blade slip", "closure"]),
                energy_creating,
            ),
            infeasible: Table::new("sweep-infeasible", "Infeasible configurations (first five)", columns(&["reason"]), infeasible),
        })
    }

    /// The fastest configuration within the axes' ranges by the bounded
    /// optimiser, skipping the grid (`rowdyn sweep --optimise`).
    ///
    /// # Errors
    /// [`Error::Optimise`] naming the sweep file.
    pub fn optimise(&self, threads: usize) -> Result<OptimiseReport, Error> {
        let optimised = optimise_bounded(&self.rigging, &self.grid, &OptimiseOptions { threads, ..OptimiseOptions::default() })
            .map_err(|source| Error::Optimise { path: self.file.path.clone(), source: Box::new(source) })?;
        Ok(OptimiseReport {
            sweep: self.file.path.clone(),
            session: self.file.session_path.clone(),
            calibrated: self.file.spec.calibrate,
            mode: self.rigging.mode(),
            baseline_mean_speed_mps: self.rigging.baseline_mean_speed_mps(),
            columns: self.grid.axes.iter().map(|a| a.column()).collect(),
            optimised,
            data: DataReport::of(&self.model.stroke),
            assumed: self.assumed.clone(),
        })
    }

    /// The grid's fastest configuration refined within the axes' ranges
    /// (successive step halving, `rowdyn sweep --refine`).
    ///
    /// # Errors
    /// No feasible configuration, or a thread pool that cannot start.
    pub fn refine(&self, threads: usize) -> Result<RefinedBest, Error> {
        Ok(refine_best(&self.rigging, &self.grid, &RefineOptions { threads, ..RefineOptions::default() })?)
    }
}
