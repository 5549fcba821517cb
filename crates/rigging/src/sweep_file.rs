//! The `Sweep(...)` RON file (FORMAT.md) and the grid it describes.

use std::path::{Path, PathBuf};

use rowdyn_dynamics::{read_ron_file, CrewModel, ProcessSettings, Session};
use serde::{Deserialize, Serialize};

use crate::{Param, RiggingError};

/// The default cap on the number of configurations of one grid.
pub const DEFAULT_MAX_CONFIGURATIONS: u64 = 50_000_000;

/// Which rigging model a sweep uses (MODEL.md §7, §8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Mode {
    /// The thesis' force-constrained rower: handle force, handle path, rower
    /// motion and drag kept from the baseline (also read as `Thesis`).
    #[default]
    #[serde(alias = "Thesis")]
    ForceConstrained,
    /// Beyond the thesis: drag `C1·v'|v'|` from the predicted speed and the
    /// `v_init` that makes the stroke periodic, `v'(T) = v'(0)`.
    PeriodicDrag,
    /// Beyond the thesis: every rower's handle force scaled so that her handle
    /// work per stroke stays at her baseline.
    PowerConstrained,
    /// The blade slips (MODEL.md §8): a forward simulation of the stroke in
    /// which the blade force follows the blade's own speed through the water
    /// by the law fitted on the session, each rower keeps her handle work per
    /// stroke, and the stroke is periodic. The default of sweep files.
    Hydrodynamic,
}

impl Mode {
    /// The mode's name in the file.
    pub fn name(self) -> &'static str {
        match self {
            Mode::ForceConstrained => "ForceConstrained",
            Mode::PeriodicDrag => "PeriodicDrag",
            Mode::PowerConstrained => "PowerConstrained",
            Mode::Hydrodynamic => "Hydrodynamic",
        }
    }

    /// The mode of a sweep file that names none: [`Mode::Hydrodynamic`], the
    /// one whose predictions keep the energy balance (MODEL.md §8).
    pub fn sweep_default() -> Mode {
        Mode::Hydrodynamic
    }
}

/// One `Axis(...)` as written: `from`/`to`/`steps` or `values`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Axis", deny_unknown_fields)]
pub struct AxisSpec {
    /// Seat number of the rower.
    pub rower: usize,
    /// The parameter.
    pub param: Param,
    /// First value (change from the session's rigging, m).
    #[serde(default)]
    pub from: Option<f64>,
    /// Last value (m).
    #[serde(default)]
    pub to: Option<f64>,
    /// Number of evenly spaced values from `from` to `to` inclusive.
    #[serde(default)]
    pub steps: Option<usize>,
    /// Explicit values (m), instead of `from`/`to`/`steps`.
    #[serde(default)]
    pub values: Option<Vec<f64>>,
}

/// A `Sweep(...)` file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Sweep", deny_unknown_fields)]
pub struct SweepSpec {
    /// The session manifest, relative to the sweep file's folder.
    pub session: PathBuf,
    /// Use the calibrated foot force first (the caller supplies the correction).
    #[serde(default = "yes")]
    pub calibrate: bool,
    /// The grid axes.
    pub grid: Vec<AxisSpec>,
    /// The rigging model (default [`Mode::Hydrodynamic`]).
    #[serde(default = "Mode::sweep_default")]
    pub mode: Mode,
    /// The thesis' literal (5.3), see [`crate::RiggingOptions::thesis_5_3`].
    #[serde(default)]
    pub thesis_5_3: bool,
    /// Cap on the number of configurations (default [`DEFAULT_MAX_CONFIGURATIONS`]).
    #[serde(default)]
    pub max_configurations: Option<u64>,
}

fn yes() -> bool {
    true
}

/// One grid axis: a rower's parameter and its values (changes, m).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Axis {
    /// Seat number.
    pub rower: usize,
    /// The parameter.
    pub param: Param,
    /// The values, in order.
    pub values: Vec<f64>,
}

impl Axis {
    /// The CSV column name `r{seat}_{param}`.
    pub fn column(&self) -> String {
        format!("r{}_{}", self.rower, self.param.column())
    }

    /// From an `Axis(...)`; errors name the axis.
    pub fn from_spec(spec: &AxisSpec) -> Result<Axis, String> {
        let name = format!("axis r{}_{}", spec.rower, spec.param.column());
        let values = match (&spec.values, spec.from, spec.to, spec.steps) {
            (Some(v), None, None, None) => {
                if v.is_empty() {
                    return Err(format!("{name}: `values` is empty"));
                }
                v.clone()
            }
            (None, Some(from), Some(to), Some(steps)) => {
                if steps == 0 {
                    return Err(format!("{name}: steps = 0; give at least 1"));
                }
                if !from.is_finite() || !to.is_finite() {
                    return Err(format!("{name}: from = {from}, to = {to} must be finite"));
                }
                if from > to {
                    return Err(format!("{name}: from = {from} is larger than to = {to}"));
                }
                if steps == 1 {
                    #[allow(clippy::float_cmp)] // exactly one value: from and to as written
                    if from != to {
                        return Err(format!("{name}: steps = 1 needs from = to (got {from} and {to})"));
                    }
                    vec![from]
                } else {
                    let h = (to - from) / (steps - 1) as f64;
                    (0..steps).map(|k| if k + 1 == steps { to } else { from + h * k as f64 }).collect()
                }
            }
            (Some(_), ..) => return Err(format!("{name}: give either `values` or `from`, `to` and `steps`, not both")),
            _ => return Err(format!("{name}: give `from`, `to` and `steps` together, or `values`")),
        };
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(format!("{name}: value {v} is not finite"));
        }
        Ok(Axis { rower: spec.rower, param: spec.param, values })
    }
}

/// A checked grid: the product of its axes, last axis fastest.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Grid {
    /// The axes, in file order.
    pub axes: Vec<Axis>,
}

impl Grid {
    /// Checks `axes` against the crew's `seats`: every rower exists, no
    /// rower's parameter twice, at most `max_configurations` configurations.
    pub fn new(axes: Vec<Axis>, seats: &[usize], max_configurations: u64) -> Result<Grid, RiggingError> {
        let mut total: u64 = 1;
        for (k, a) in axes.iter().enumerate() {
            if !seats.contains(&a.rower) {
                return Err(RiggingError::Grid(format!("axis {}: unknown rower {} (the crew has seats {seats:?})", a.column(), a.rower)));
            }
            if axes[..k].iter().any(|b| b.rower == a.rower && b.param == a.param) {
                return Err(RiggingError::Grid(format!("axis {} appears twice", a.column())));
            }
            if a.values.is_empty() {
                return Err(RiggingError::Grid(format!("axis {} has no values", a.column())));
            }
            total = total.saturating_mul(a.values.len() as u64);
        }
        if total > max_configurations {
            return Err(RiggingError::Grid(format!(
                "the grid has {total} configurations, more than the cap of {max_configurations} (set `max_configurations` to allow more)"
            )));
        }
        Ok(Grid { axes })
    }

    /// Number of configurations.
    pub fn configurations(&self) -> u64 {
        self.axes.iter().map(|a| a.values.len() as u64).product()
    }

    /// The axis values of configuration `index`.
    pub fn values(&self, index: u64) -> Vec<f64> {
        let mut rest = index;
        let mut out = vec![0.0; self.axes.len()];
        for (k, a) in self.axes.iter().enumerate().rev() {
            let n = a.values.len() as u64;
            out[k] = a.values[(rest % n) as usize];
            rest /= n;
        }
        out
    }
}

/// A loaded sweep file.
#[derive(Debug, Clone)]
pub struct SweepFile {
    /// The sweep file's path.
    pub path: PathBuf,
    /// Its contents.
    pub spec: SweepSpec,
    /// The session manifest, resolved against the sweep file's folder.
    pub session_path: PathBuf,
}

impl SweepFile {
    /// Reads a `Sweep(...)` file; RON errors carry line and column.
    pub fn load(path: &Path) -> Result<SweepFile, RiggingError> {
        let spec: SweepSpec = read_ron_file(path)?;
        let session_path =
            if spec.session.is_absolute() { spec.session.clone() } else { path.parent().unwrap_or(Path::new(".")).join(&spec.session) };
        Ok(SweepFile { path: path.to_owned(), spec, session_path })
    }

    fn problem(&self, problem: String) -> RiggingError {
        RiggingError::SweepFile { path: self.path.clone(), problem }
    }

    /// Errors unless the mode is implemented (all three modes are now; kept
    /// so that callers check before building a model).
    pub fn check_mode(&self) -> Result<(), RiggingError> {
        match self.spec.mode {
            Mode::ForceConstrained | Mode::PeriodicDrag | Mode::PowerConstrained | Mode::Hydrodynamic => Ok(()),
        }
    }

    /// The checked grid for a crew with `seats`; errors name the file and axis.
    pub fn grid(&self, seats: &[usize]) -> Result<Grid, RiggingError> {
        if self.spec.grid.is_empty() {
            return Err(self.problem("grid: no axes".to_owned()));
        }
        let axes =
            self.spec.grid.iter().map(Axis::from_spec).collect::<Result<Vec<_>, _>>().map_err(|p| self.problem(format!("grid: {p}")))?;
        let cap = self.spec.max_configurations.unwrap_or(DEFAULT_MAX_CONFIGURATIONS);
        Grid::new(axes, seats, cap).map_err(|e| self.problem(format!("grid: {e}")))
    }

    /// Loads the session and builds the crew model on its averaged stroke
    /// (default processing settings, `v_avg` from a calibrated speed channel
    /// as `analyze` and `calibrate` take it).
    pub fn load_crew_model(&self) -> Result<CrewModel, RiggingError> {
        let session = Session::load(&self.session_path)?;
        Ok(CrewModel::from_session(&session, &ProcessSettings::default())?)
    }
}
