//! `rowdyn.Session`: a loaded session (manifest + data file), and its analysis.

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use rowdyn::calibration::{CalibrationSettings, Objective, ParameterFitSettings};
use rowdyn::dynamics::{
    Analysis, AnalysisOptions, CoachSettings, CorrectionProfile, CrewModel, FootCorrection, RowerCorrection, Seat, Variant,
};
use rowdyn::signal::{BadDataPolicy, Channel, ChannelKind};
use rowdyn::{OpenOptions, Session};

use crate::convert::{array1, array2, json_value, to_python};
use crate::errors::{bad_choice, heavy, IntoPyResult};

/// A session: its crew, its recording and where they came from.
#[pyclass(frozen, name = "Session", module = "rowdyn._native")]
pub struct PySession {
    pub(crate) inner: Arc<Session>,
    /// The path it was opened from and how: what reopens it (a pickle, the
    /// whole recording for segments).
    source: PathBuf,
    options: OpenOptions,
}

impl PySession {
    /// A session as the facade opened it from `source` with `options`.
    pub(crate) fn new(session: Session, source: PathBuf, options: OpenOptions) -> PySession {
        PySession { inner: Arc::new(session), source, options }
    }

    /// The same session opened on its whole recording (`--segments`).
    fn whole(&self) -> PyResult<Session> {
        Session::open(&self.source, &OpenOptions { whole_recording: true, ..self.options }).py()
    }
}

pub(crate) fn parse_objective(objective: &str) -> PyResult<Objective> {
    match objective {
        "balanced" => Ok(Objective::Balanced),
        "thesis" => Ok(Objective::Thesis),
        "lsq" => Ok(Objective::LeastSquares),
        other => Err(bad_choice("objective", other, &["balanced", "thesis", "lsq"])),
    }
}

pub(crate) fn parse_variant(variant: &str) -> PyResult<Variant> {
    match variant {
        "measured" => Ok(Variant::Measured),
        "modelled" => Ok(Variant::Modelled),
        other => Err(bad_choice("variant", other, &["measured", "modelled"])),
    }
}

pub(crate) fn parse_profile(profile: &str) -> PyResult<CorrectionProfile> {
    match profile {
        "Constant" | "constant" => Ok(CorrectionProfile::Constant),
        "Descending" | "descending" => Ok(CorrectionProfile::Descending),
        other => Err(bad_choice("correction_profile", other, &["Constant", "Descending"])),
    }
}

/// A correction given as `(seat, gain, offset_n)` per rower, checked against the crew.
pub(crate) fn correction(session: &Session, rowers: Vec<(usize, f64, f64)>) -> PyResult<FootCorrection> {
    let entries = rowers
        .into_iter()
        .map(|(seat, gain, offset_n)| {
            let seat = Seat::new(seat)
                .ok_or_else(|| pyo3::exceptions::PyValueError::new_err(format!("correction: seat {seat} (seats count from 1)")))?;
            Ok(RowerCorrection { seat, gain, offset_n })
        })
        .collect::<PyResult<Vec<_>>>()?;
    FootCorrection::for_crew(session.crew(), entries).py()
}

#[pymethods]
impl PySession {
    /// Loads a session manifest (RON) and the data file it names (canonical
    /// CSV, PowerLine trace), or a whole PowerLine CSV export (`piece`: its
    /// 1-based piece, default the manifest's or the longest).
    #[staticmethod]
    #[pyo3(signature = (path, piece = None, drop_bad_strokes = false))]
    fn load(py: Python<'_>, path: PathBuf, piece: Option<usize>, drop_bad_strokes: bool) -> PyResult<PySession> {
        let bad_data = drop_bad_strokes.then_some(BadDataPolicy::DropStrokes);
        let options = OpenOptions { piece, bad_data, ..OpenOptions::default() };
        heavy(py, || Ok(PySession::new(Session::open(&path, &options).py()?, path.clone(), options)))
    }

    /// The path the session was opened from (the manifest or the export).
    #[getter]
    fn source(&self) -> PathBuf {
        self.source.clone()
    }

    /// The piece asked for when it was opened.
    #[getter]
    fn piece(&self) -> Option<usize> {
        self.options.piece
    }

    /// Whether it was opened dropping bad strokes.
    #[getter]
    fn drop_bad_strokes(&self) -> bool {
        self.options.bad_data == Some(BadDataPolicy::DropStrokes)
    }

    /// Every value assumed rather than read, once: `[{field, value, why}]`
    /// (`rowdyn analyze --json`'s `assumed`).
    #[getter]
    fn assumed<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner.assumed())
    }

    /// Every kept stroke on its own and the coach's table of the same
    /// strokes (`rowdyn strokes [--calibrate] --json`); with `segments`, of
    /// every steady segment of the whole recording (`--segments`).
    #[pyo3(signature = (calibrate = false, segments = false, slip_threshold_n = None))]
    fn strokes<'py>(&self, py: Python<'py>, calibrate: bool, segments: bool, slip_threshold_n: Option<f64>) -> PyResult<Bound<'py, PyAny>> {
        let coach = CoachSettings { slip_threshold_n };
        let json = if segments {
            let whole = heavy(py, || self.whole())?;
            heavy(py, move || json_value(&whole.segment_strokes(calibrate, &coach).py()?))?
        } else {
            let session = Arc::clone(&self.inner);
            heavy(py, move || json_value(&session.strokes(calibrate, &coach).py()?))?
        };
        to_python(py, &json)
    }

    /// The whole recording split into parts, each analysed (`rowdyn analyze
    /// --segments --json`): an export's pieces, else steady-pace segments.
    #[pyo3(signature = (variant = "measured", slip_threshold_n = None))]
    fn segments<'py>(&self, py: Python<'py>, variant: &str, slip_threshold_n: Option<f64>) -> PyResult<Bound<'py, PyAny>> {
        let options = AnalysisOptions {
            variant: parse_variant(variant)?,
            correction: None,
            coach: CoachSettings { slip_threshold_n },
            ..AnalysisOptions::default()
        };
        let whole = heavy(py, || self.whole())?;
        let json = heavy(py, move || json_value(&whole.segments(&options).py()?))?;
        to_python(py, &json)
    }

    /// The model parameters (%rb, %added, C1, v_avg) minimising the
    /// boat-acceleration RMSE within bounds (`rowdyn fit-params --json`).
    #[pyo3(signature = (objective = "balanced"))]
    fn fit_params<'py>(&self, py: Python<'py>, objective: &str) -> PyResult<Bound<'py, PyAny>> {
        let calibration = CalibrationSettings { objective: parse_objective(objective)?, ..CalibrationSettings::default() };
        let session = Arc::clone(&self.inner);
        let json = heavy(py, move || {
            json_value(&session.fit_parameters(&ParameterFitSettings { calibration, ..ParameterFitSettings::default() }).py()?)
        })?;
        to_python(py, &json)
    }

    /// Whether the session is a whole PowerLine CSV export.
    #[getter]
    fn is_export(&self) -> bool {
        self.inner.export().is_some()
    }

    /// The session's name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// The manifest's path.
    #[getter]
    fn path(&self) -> PathBuf {
        self.inner.path().to_owned()
    }

    /// The data file's path.
    #[getter]
    fn data_path(&self) -> PathBuf {
        self.inner.loaded().data_path.clone()
    }

    /// The crew (boat, oars, rowers with their rigging) as in the manifest.
    #[getter]
    fn crew<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, self.inner.crew())
    }

    /// The model constants in use and where each came from.
    #[getter]
    fn constants<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, self.inner.constants())
    }

    /// Sample rate of the recording (Hz).
    #[getter]
    fn sample_rate_hz(&self) -> f64 {
        self.inner.loaded().recording.sample_rate_hz
    }

    /// Number of rows of the recording.
    #[getter]
    fn rows(&self) -> usize {
        self.inner.loaded().recording.len()
    }

    /// The recording's time axis (s).
    #[getter]
    fn time_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        array1(py, self.inner.loaded().recording.time_s.clone())
    }

    /// The recording's channel names (docs/formats.md), then any extra columns.
    #[getter]
    fn channels(&self) -> Vec<String> {
        let r = &self.inner.loaded().recording;
        r.channels().map(|(c, _)| c.to_string()).chain(r.extras().map(|(n, _)| n.to_owned())).collect()
    }

    /// One channel of the recording (SI units) by its name.
    fn channel<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        let r = &self.inner.loaded().recording;
        let values = match name.parse::<Channel>() {
            Ok(channel) => r.get(&channel),
            Err(_) => None,
        }
        .or_else(|| r.extra(name));
        match values {
            Some(v) => Ok(array1(py, v.to_vec())),
            None => Err(pyo3::exceptions::PyKeyError::new_err(format!(
                "{}: the recording has no `{name}` channel (it has: {})",
                self.inner.loaded().data_path.display(),
                self.channels().join(", ")
            ))),
        }
    }

    /// Cuts, averages and models the session and runs every method
    /// (`rowdyn analyze --json`): returns the JSON as Python objects and the
    /// averaged curves as numpy arrays.
    #[pyo3(signature = (variant = "measured", correction = None, correction_profile = "Constant", slip_threshold_n = None))]
    fn analyze<'py>(
        &self,
        py: Python<'py>,
        variant: &str,
        correction: Option<Vec<(usize, f64, f64)>>,
        correction_profile: &str,
        slip_threshold_n: Option<f64>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyDict>, String)> {
        let variant = parse_variant(variant)?;
        let profile = parse_profile(correction_profile)?;
        let correction = correction.map(|c| self::correction(&self.inner, c)).transpose()?;
        let session = Arc::clone(&self.inner);
        let (model, analysis, json, summary) = heavy(py, move || {
            let model = CrewModel { correction_profile: profile, ..session.model().py()?.clone() };
            // The command line's JSON, through the same structs and guard.
            let coach = CoachSettings { slip_threshold_n };
            let report =
                session.analyse_model(&model, &AnalysisOptions { variant, correction, coach, ..AnalysisOptions::default() }).py()?;
            let json = json_value(&report)?;
            let summary = summary_text(&rowdyn::text::analysis_summary(session.name(), &report, Some(rowdyn::text::TEXT_WIDTH)));
            Ok((model, report.analysis, json, summary))
        })?;
        Ok((to_python(py, &json)?, curves(py, &model, &analysis)?, summary))
    }

    /// The coach's per-seat table (docs/model.md §3.1), every kept stroke
    /// and the mean over them (`rowdyn strokes --json`'s `coach`).
    #[pyo3(signature = (slip_threshold_n = None))]
    fn coach<'py>(&self, py: Python<'py>, slip_threshold_n: Option<f64>) -> PyResult<Bound<'py, PyAny>> {
        let session = Arc::clone(&self.inner);
        let json = heavy(py, move || json_value(&session.coach(&CoachSettings { slip_threshold_n }).py()?))?;
        to_python(py, &json)
    }

    fn __repr__(&self) -> String {
        let s = self.inner.loaded();
        format!(
            "Session({:?}: {} rower{}, {} rows at {} Hz, {})",
            s.name,
            s.crew.rowers.len(),
            if s.crew.rowers.len() == 1 { "" } else { "s" },
            s.recording.len(),
            s.recording.sample_rate_hz,
            s.manifest_path.display()
        )
    }
}

/// A summary's lines as `rowdyn analyze` prints them at its default width.
fn summary_text(lines: &[String]) -> String {
    let fitted: Vec<String> = lines.iter().map(|l| rowdyn::text::fit_line(l, Some(rowdyn::text::TEXT_WIDTH))).collect();
    fitted.join("\n")
}

/// The averaged curves behind the figures of `rowdyn analyze --plots`
/// (`rowdyn-report`'s figures build their series from the same
/// fields): per rower one row, bow first; SI units; `M` samples over the
/// stroke from the catch, rower positions and the modelled speed `M + 1`
/// (the closed stroke).
fn curves<'py>(py: Python<'py>, model: &CrewModel, analysis: &Analysis) -> PyResult<Bound<'py, PyDict>> {
    let m = model.samples();
    let dt = model.dt_s();
    let out = PyDict::new(py);
    out.set_item("time_s", array1(py, (0..m).map(|k| k as f64 * dt).collect()))?;
    out.set_item("time_closed_s", array1(py, (0..=m).map(|k| k as f64 * dt).collect()))?;
    fn averaged(model: &CrewModel, kind: ChannelKind, i: usize) -> Option<&rowdyn::signal::ChannelAverage> {
        model.stroke.averaged.channels.get(&Channel::gate(kind, model.rowers[i].seat, None))
    }
    let per_rower = |f: &dyn for<'a> Fn(&'a CrewModel, usize) -> Option<&'a [f64]>| -> PyResult<Bound<'py, PyAny>> {
        let rows: Vec<Option<&[f64]>> = (0..model.rowers.len()).map(|i| f(model, i)).collect();
        array2(py, &rows, m)
    };
    out.set_item("seats", model.rowers.iter().map(|r| r.seat.number()).collect::<Vec<_>>())?;
    out.set_item("angle_rad", per_rower(&|model, i| averaged(model, ChannelKind::GateAngle, i).map(|a| a.mean.as_slice()))?)?;
    out.set_item("angle_sd_rad", per_rower(&|model, i| averaged(model, ChannelKind::GateAngle, i).map(|a| a.std.as_slice()))?)?;
    out.set_item("gate_force_n", per_rower(&|model, i| averaged(model, ChannelKind::GateForceX, i).map(|a| a.mean.as_slice()))?)?;
    out.set_item("gate_force_sd_n", per_rower(&|model, i| averaged(model, ChannelKind::GateForceX, i).map(|a| a.std.as_slice()))?)?;
    out.set_item("gate_force_y_n", per_rower(&|model, i| averaged(model, ChannelKind::GateForceY, i).map(|a| a.mean.as_slice()))?)?;
    out.set_item("gate_force_total_n", per_rower(&|model, i| Some(&model.rowers[i].gate_x_n))?)?;
    out.set_item("handle_force_n", per_rower(&|model, i| Some(&model.rowers[i].handle_x_n))?)?;
    out.set_item("handle_force_y_n", per_rower(&|model, i| Some(&model.rowers[i].handle_y_n))?)?;
    out.set_item("blade_force_n", per_rower(&|model, i| Some(&model.rowers[i].blade_x_n))?)?;
    out.set_item("foot_force_n", per_rower(&|model, i| model.rowers[i].foot_n.as_deref())?)?;
    out.set_item("seat_position_m", per_rower(&|model, i| model.rowers[i].seat_pos_m.as_deref())?)?;
    out.set_item("handle_position_m", per_rower(&|model, i| Some(&model.rowers[i].handle_position_m))?)?;
    out.set_item("handle_power_w", per_rower(&|model, i| Some(&model.rowers[i].handle_power_w))?)?;
    out.set_item("boat_accel_measured_mps2", array1(py, model.measured_boat_accel().to_vec()))?;
    let accel = PyDict::new(py);
    for (name, result) in [
        ("f_foots", &analysis.boat_accel.f_foots),
        ("f_foots_thesis_mass", &analysis.boat_accel.f_foots_thesis_mass),
        ("m_sys", &analysis.boat_accel.m_sys),
        ("m_sys_kinematic", &analysis.boat_accel.m_sys_kinematic),
    ] {
        accel.set_item(name, result.series.clone().map(|s| array1(py, s)))?;
    }
    out.set_item("boat_accel_modelled_mps2", accel)?;
    let motions = [
        ("forces", &analysis.rower_motion.forces),
        ("system", &analysis.rower_motion.system),
        ("handle", &analysis.rower_motion.handle),
        ("seat", &analysis.rower_motion.seat),
        ("crew", &analysis.rower_motion.crew),
        ("kinematic", &analysis.rower_motion.kinematic),
    ];
    let positions = PyDict::new(py);
    let m_sys = PyDict::new(py);
    for (name, result) in motions {
        let p = match &result.positions_m {
            Some(p) => Some(array2(py, &p.iter().map(|r| Some(r.as_slice())).collect::<Vec<_>>(), m + 1)?),
            None => None,
        };
        positions.set_item(name, p)?;
        m_sys.set_item(name, result.m_sys_series.clone().map(|s| array1(py, s)))?;
    }
    out.set_item("rower_position_m", positions)?;
    out.set_item("m_sys_accel_by_motion_mps2", m_sys)?;
    out.set_item("boat_speed_mps", array1(py, model.boat_speed_mps.clone()))?;
    out.set_item("boat_speed_modelled_mps", analysis.boat_accel.m_sys.series.as_ref().map(|s| array1(py, model.boat_velocity(s))))?;
    out.set_item("drag_n", array1(py, model.drag_n.clone()))?;
    Ok(out)
}
