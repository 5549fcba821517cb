//! The `Sweep(...)` RON file (docs/formats.md): as written, and the grid it
//! describes.

use std::path::{Path, PathBuf};

use rowdyn_dynamics::{CrewModel, ProcessSettings, Seat, Side};
use rowdyn_session::{read_ron_file, ron_options, Session};
use serde::{Deserialize, Serialize};

use crate::error::{AxisName, GridError, RiggingError};
use crate::grid::{Axis, Grid};
use crate::mode::Mode;
use crate::param::Param;
use crate::rowers::{AxisRowers, RowerGroup};

/// The default cap on the number of configurations of one grid.
pub const DEFAULT_MAX_CONFIGURATIONS: u64 = 50_000_000;

/// One `Axis(...)` as written: `from`/`to`/`steps` or `values`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Axis", deny_unknown_fields)]
pub struct AxisSpec {
    /// Seat of the rower (`rower: 3`), or a group moved together by the
    /// axis' one value (`rower: All`, `Port`, `Starboard`).
    pub rower: AxisRowers,
    /// The parameter.
    pub param: Param,
    /// First value (change from the session's rigging, m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<f64>,
    /// Last value (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<f64>,
    /// Number of evenly spaced values from `from` to `to` inclusive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<usize>,
    /// Explicit values (m), instead of `from`/`to`/`steps`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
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
    /// The rigging model (default [`Mode::default`], the slipping blade).
    #[serde(default)]
    pub mode: Mode,
    /// The thesis' literal (5.3), see [`crate::RiggingOptions::thesis_5_3`].
    #[serde(default)]
    pub thesis_5_3: bool,
    /// The blade law fitted on the session (default Pope; `Cabrera` for
    /// lift and drag), see [`crate::RiggingOptions::blade_law`].
    #[serde(default)]
    pub blade_law: rowdyn_dynamics::BladeLaw,
    /// Cap on the number of configurations (default [`DEFAULT_MAX_CONFIGURATIONS`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_configurations: Option<u64>,
}

impl SweepSpec {
    /// The file's text (docs/formats.md): the sweep's fields one a line,
    /// each axis on a line of its own, written by the serde types and the
    /// RON options (optional fields bare) that [`SweepFile::load`] reads it
    /// with, so that it reads back as the same spec.
    ///
    /// # Errors
    /// The serializer's error (none is expected for a spec in memory).
    pub fn to_ron(&self) -> Result<String, ron::Error> {
        let config = ron::ser::PrettyConfig::new().depth_limit(2).struct_names(true);
        ron_options().to_string_pretty(self, config)
    }
}

fn yes() -> bool {
    true
}

impl AxisSpec {
    /// The axis' name as written (a group's before its seats are known).
    pub fn name(&self) -> AxisName {
        match self.rower {
            AxisRowers::Seat(seat) => AxisName::of_seat(seat, self.param),
            AxisRowers::Group(group) => AxisName { seat: Seat::BOW, param: self.param, group: Some(group) },
        }
    }
}

impl Axis {
    /// From an `Axis(...)`, of at most [`DEFAULT_MAX_CONFIGURATIONS`] values,
    /// for a crew of `(seat, side)` (bow first; the side `None` for a sculler).
    ///
    /// # Errors
    /// As [`Axis::from_spec_within`].
    pub fn from_spec(spec: &AxisSpec, crew: &[(Seat, Option<Side>)]) -> Result<Axis, GridError> {
        Axis::from_spec_within(spec, DEFAULT_MAX_CONFIGURATIONS, crew)
    }

    /// From an `Axis(...)` of at most `max_values` values; `steps` is
    /// checked before any value is made, so `steps: 18446744073709551615`
    /// costs nothing. A group (`rower: All`, `Port`, `Starboard`) is the
    /// crew's rowers in it, bow first.
    ///
    /// # Errors
    /// A [`GridError`] naming the axis: no values, `steps = 0`, more steps
    /// than `max_values`, `from > to`, a value that is not finite, both or
    /// neither of the two forms, or a group with no rower in the crew.
    pub fn from_spec_within(spec: &AxisSpec, max_values: u64, crew: &[(Seat, Option<Side>)]) -> Result<Axis, GridError> {
        let values = spec.values_within(max_values)?;
        match spec.rower {
            AxisRowers::Seat(seat) => Ok(Axis::new(seat, spec.param, values)),
            AxisRowers::Group(group) => {
                let why = || match group {
                    RowerGroup::All => "the crew has no rowers".to_owned(),
                    _ if crew.iter().all(|(_, side)| side.is_none()) => "a sculling crew has no sides; name the seats".to_owned(),
                    _ => format!("no rower of the crew rows on {}", group.column()),
                };
                Axis::of_group(group, group.seats(crew), spec.param, values).ok_or_else(|| GridError::EmptyGroup {
                    axis: spec.name(),
                    group,
                    why: why(),
                })
            }
        }
    }
}

impl AxisSpec {
    /// The axis' values, at most `max_values` of them (see [`Axis::from_spec_within`]).
    ///
    /// # Errors
    /// As [`Axis::from_spec_within`], but for the group.
    pub fn values_within(&self, max_values: u64) -> Result<Vec<f64>, GridError> {
        let spec = self;
        let axis = spec.name();
        if let Some(steps) = spec.steps.filter(|&s| s as u64 > max_values) {
            return Err(GridError::TooManySteps { axis, steps: steps as u64, cap: max_values });
        }
        let values = match (&spec.values, spec.from, spec.to, spec.steps) {
            (Some(v), None, None, None) => {
                if v.is_empty() {
                    return Err(GridError::Empty { axis });
                }
                v.clone()
            }
            (None, Some(from), Some(to), Some(steps)) => {
                if steps == 0 {
                    return Err(GridError::ZeroSteps { axis });
                }
                if let Some(value) = [from, to].into_iter().find(|v| !v.is_finite()) {
                    return Err(GridError::NotFinite { axis, value });
                }
                if from > to {
                    return Err(GridError::Reversed { axis, from, to });
                }
                if steps == 1 {
                    #[allow(clippy::float_cmp)] // exactly one value: from and to as written
                    if from != to {
                        return Err(GridError::OneStep { axis, from, to });
                    }
                    vec![from]
                } else {
                    let h = (to - from) / (steps - 1) as f64;
                    (0..steps).map(|k| if k + 1 == steps { to } else { from + h * k as f64 }).collect()
                }
            }
            (Some(_), ..) => return Err(GridError::Ambiguous { axis }),
            _ => return Err(GridError::Incomplete { axis }),
        };
        if let Some(value) = values.iter().copied().find(|v| !v.is_finite()) {
            return Err(GridError::NotFinite { axis, value });
        }
        Ok(values)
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
    /// Reads a `Sweep(...)` file.
    ///
    /// # Errors
    /// The file cannot be read, or is not a valid `Sweep(...)` (RON errors carry line and column).
    pub fn load(path: &Path) -> Result<SweepFile, RiggingError> {
        let spec: SweepSpec = read_ron_file(path)?;
        let session_path =
            if spec.session.is_absolute() { spec.session.clone() } else { path.parent().unwrap_or(Path::new(".")).join(&spec.session) };
        Ok(SweepFile { path: path.to_owned(), spec, session_path })
    }

    /// A sweep of the session at `session_path` described in memory (no
    /// file: its `path` is empty and grid errors name only the axis).
    pub fn in_memory(spec: SweepSpec, session_path: PathBuf) -> SweepFile {
        SweepFile { path: PathBuf::new(), spec, session_path }
    }

    fn problem(&self, problem: GridError) -> RiggingError {
        if self.path.as_os_str().is_empty() {
            return RiggingError::Grid(problem);
        }
        RiggingError::SweepFile { path: self.path.clone(), problem }
    }

    /// The checked grid for a crew with `seats` and no sides (a sculling
    /// crew's; see [`SweepFile::grid_for`]).
    ///
    /// # Errors
    /// As [`SweepFile::grid_for`].
    pub fn grid(&self, seats: &[Seat]) -> Result<Grid, RiggingError> {
        let crew: Vec<(Seat, Option<Side>)> = seats.iter().map(|s| (*s, None)).collect();
        self.grid_for(&crew)
    }

    /// The checked grid for a crew of `(seat, side)`, bow first (the side
    /// `None` for a sculler), whose sides the `Port` and `Starboard` axes move.
    ///
    /// # Errors
    /// [`RiggingError::SweepFile`] naming the file and the axis.
    pub fn grid_for(&self, crew: &[(Seat, Option<Side>)]) -> Result<Grid, RiggingError> {
        let seats: Vec<Seat> = crew.iter().map(|(s, _)| *s).collect();
        let cap = self.spec.max_configurations.unwrap_or(DEFAULT_MAX_CONFIGURATIONS);
        // The grid's size as written, before any axis' values are made: ten
        // axes of 10⁵ steps each must not allocate first and count after.
        let declared = self
            .spec
            .grid
            .iter()
            .map(|a| a.values.as_ref().map_or(a.steps.unwrap_or(1), Vec::len).max(1) as u64)
            .fold(1_u64, u64::saturating_mul);
        if declared > cap && self.spec.grid.iter().all(|a| a.steps.is_none_or(|s| s as u64 <= cap)) {
            return Err(self.problem(GridError::TooLarge { configurations: declared, cap }));
        }
        let axes = self
            .spec
            .grid
            .iter()
            .map(|a| Axis::from_spec_within(a, cap, crew))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|p| self.problem(p))?;
        Grid::new(axes, &seats, cap).map_err(|e| self.problem(e))
    }

    /// Loads the session and builds the crew model on its averaged stroke
    /// (default processing settings, `v_avg` from a calibrated speed channel
    /// as `analyze` and `calibrate` take it).
    ///
    /// # Errors
    /// The session cannot be loaded or analysed.
    pub fn load_crew_model(&self) -> Result<CrewModel, RiggingError> {
        let session = Session::load(&self.session_path)?;
        Ok(session.crew_model(&ProcessSettings::default())?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_written_sweep_reads_back_as_the_same_spec_with_no_extension_header() {
        let seat = Seat::new(3).expect("seat 3");
        let spec = SweepSpec {
            session: PathBuf::from("../sessions/a \"quoted\" name.ron"),
            calibrate: false,
            grid: vec![
                AxisSpec { rower: seat.into(), param: Param::Span, from: Some(-0.02), to: Some(0.02), steps: Some(5), values: None },
                AxisSpec {
                    rower: AxisRowers::Group(RowerGroup::All),
                    param: Param::BladeArea,
                    from: None,
                    to: None,
                    steps: None,
                    values: Some(vec![0.9, 1.1]),
                },
            ],
            mode: Mode::PowerConstrained,
            thesis_5_3: true,
            blade_law: rowdyn_dynamics::BladeLaw::Cabrera,
            max_configurations: Some(12),
        };
        let text = spec.to_ron().expect("writes");
        // The reader's own options: optional fields bare, no `#![enable(...)]` line.
        assert!(text.starts_with("Sweep(\n") && !text.contains("#!") && !text.contains("Some("), "{text}");
        assert!(text.contains("\n        Axis(rower: 3, param: Span, from: -0.02, to: 0.02, steps: 5),\n"), "{text}");
        assert!(text.contains("\n        Axis(rower: All, param: BladeArea, values: [0.9, 1.1]),\n"), "{text}");
        let back: SweepSpec = rowdyn_session::parse_ron(Path::new("written.ron"), &text).expect("reads back");
        assert_eq!(back, spec);
    }
}
