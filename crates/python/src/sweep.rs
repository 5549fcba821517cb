//! `rowdyn.sweep(...)`: a rigging grid evaluated in parallel straight into
//! numpy column buffers (no CSV in between), with `rowdyn sweep --json`'s report.

use std::path::PathBuf;
use std::sync::atomic::Ordering;

use pyo3::exceptions::{PyMemoryError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rowdyn::dynamics::{BladeLaw, Seat};
use rowdyn::limits::WorkLimits;
use rowdyn::rigging::{AxisRowers, AxisSpec, Mode, Param, RowerGroup, SweepSpec, SweepTable, BAND_COLUMNS};
use rowdyn::PreparedSweep;

use crate::convert::{array1, json_value, to_python};
use crate::errors::{bad_choice, IntoPyResult};
use crate::interrupt::interruptible;
use crate::session::PySession;

/// What a sweep hands to Python: the report and the columns.
type Swept<'py> = (Bound<'py, PyAny>, Bound<'py, PyDict>, Vec<String>);

fn parse_mode(mode: &str) -> PyResult<Mode> {
    const MODES: [Mode; 4] = [Mode::Hydrodynamic, Mode::ForceConstrained, Mode::PowerConstrained, Mode::PeriodicDrag];
    // `Thesis`: the old name of `ForceConstrained`, as a sweep file reads it (docs/formats.md).
    if mode == "Thesis" {
        return Ok(Mode::ForceConstrained);
    }
    MODES.into_iter().find(|m| m.name() == mode).ok_or_else(|| bad_choice("mode", mode, &MODES.map(Mode::name)))
}

fn parse_blade_law(law: &str) -> PyResult<BladeLaw> {
    const LAWS: [BladeLaw; 2] = [BladeLaw::Pope, BladeLaw::Cabrera];
    LAWS.into_iter().find(|l| l.name() == law).ok_or_else(|| bad_choice("blade_law", law, &LAWS.map(BladeLaw::name)))
}

/// An axis column name `r{seat}_{param}` (docs/cli.md `sweep --out`), or
/// `all_{param}`, `port_{param}`, `starboard_{param}` for a group moved
/// together, as who it moves and the parameter.
fn parse_axis(name: &str) -> PyResult<(AxisRowers, Param)> {
    let bad = || {
        let params: Vec<&str> = Param::ALL.iter().map(|p| p.column()).collect();
        pyo3::exceptions::PyValueError::new_err(format!(
            "grid: axis `{name}` is not `r{{seat}}_{{param}}`, `all_{{param}}`, `port_{{param}}` or `starboard_{{param}}` \
             with param one of {} (e.g. r1_inboard, all_inboard)",
            params.join(", ")
        ))
    };
    let (who, param) = name.split_once('_').ok_or_else(bad)?;
    let rower = match RowerGroup::from_column(who) {
        Some(group) => AxisRowers::Group(group),
        None => AxisRowers::Seat(who.strip_prefix('r').and_then(|n| n.parse::<usize>().ok()).and_then(Seat::new).ok_or_else(bad)?),
    };
    let param = Param::ALL.into_iter().find(|p| p.column() == param).ok_or_else(bad)?;
    Ok((rower, param))
}

/// The worker threads for `threads` (`None`: every core), checked against
/// `max_threads` as `rowdyn sweep --threads` checks it.
pub(crate) fn threads_checked(threads: Option<usize>, max_threads: usize) -> PyResult<usize> {
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    match threads {
        None => Ok(cores.min(max_threads).max(1)),
        Some(0) => Err(PyValueError::new_err("threads=0: give at least 1 (or None for all cores)")),
        Some(n) if n > max_threads => Err(PyValueError::new_err(format!(
            "threads={n}: more than the limit of {max_threads} threads on this {cores}-core machine (raise it with rowdyn.set_limits(max_threads=N))"
        ))),
        Some(n) => Ok(n),
    }
}

/// The limits and the watcher of one sweep call.
pub(crate) struct Run<'py> {
    /// Worker threads (checked).
    pub(crate) threads: usize,
    /// Also refine the optimum.
    pub(crate) refine: bool,
    /// Most bytes the table may take.
    pub(crate) max_table_bytes: u64,
    /// `progress(done, total)`, in configurations.
    pub(crate) progress: Option<Bound<'py, PyAny>>,
}

/// Prepares the sweep (`prepare`), checks its table's memory, runs it into
/// columns and builds the report, on a worker thread that Ctrl-C stops.
fn run<'py>(py: Python<'py>, call: Run<'py>, prepare: impl FnOnce() -> PyResult<PreparedSweep> + Send + 'static) -> PyResult<Swept<'py>> {
    let Run { threads, refine, max_table_bytes, progress } = call;
    let (table, report) = interruptible(py, progress, move |watch| {
        let prepared = prepare()?;
        let bytes = prepared.table_bytes();
        if bytes > max_table_bytes {
            return Err(PyMemoryError::new_err(format!(
                "a table of {} configurations takes about {:.2} GB, more than the limit of {:.2} GB (max_memory_bytes; rowdyn.set_limits(max_table_bytes=N)): sweep fewer values or write the CSV with `rowdyn sweep --out`",
                prepared.configurations(),
                bytes as f64 / 1e9,
                max_table_bytes as f64 / 1e9
            )));
        }
        watch.total.store(prepared.configurations(), Ordering::Relaxed);
        let table = prepared.run_table_until(threads, &|done| watch.done(done), &watch.stop).py()?;
        let refined = if refine { Some(prepared.refine(threads).py()?) } else { None };
        let report = prepared.report(table.summary.clone(), threads, refined);
        Ok((table, json_value(&report)?))
    })?;
    let report = to_python(py, &report)?;
    let SweepTable { columns, axis_values, feasible, mean_speed_mps, work_j, reason_code, reasons, audit, rower_motion, band, .. } = table;
    let out = PyDict::new(py);
    let mut names = columns.into_iter();
    for values in axis_values {
        out.set_item(names.next(), array1(py, values))?;
    }
    out.set_item(names.next(), numpy::PyArray1::from_vec(py, feasible))?;
    out.set_item(names.next(), array1(py, mean_speed_mps))?;
    for values in work_j {
        out.set_item(names.next(), array1(py, values))?;
    }
    out.set_item(names.next(), numpy::PyArray1::from_vec(py, reason_code))?;
    // The audit columns, in `AUDIT_COLUMNS` order.
    for values in [audit.w_handle_j, audit.w_slip_j, audit.w_prop_j, audit.w_drag_j, audit.w_crew_j, audit.closure_j, audit.implied_slip_j]
    {
        out.set_item(names.next(), array1(py, values))?;
    }
    out.set_item(names.next(), numpy::PyArray1::from_vec(py, audit.creates_energy))?;
    out.set_item(names.next(), array1(py, audit.blade_law_ratio))?;
    // The same on every row: the Python layer makes it a column.
    out.set_item(names.next(), rower_motion)?;
    // The band's columns only when the session's speed has a band (the CSV leaves them empty otherwise).
    if let Some(columns) = band {
        for (name, values) in BAND_COLUMNS.iter().zip(columns) {
            out.set_item(name, array1(py, values))?;
        }
    }
    Ok((report, out, reasons))
}

/// The sweep file at `path` (docs/formats.md), as `rowdyn sweep`: returns the
/// `--json` report, the columns (the reason column as codes into the list
/// of reasons) and the reasons.
#[pyfunction]
#[pyo3(signature = (path, threads = None, refine = false, max_threads = None, max_table_bytes = None, progress = None))]
pub fn sweep_file<'py>(
    py: Python<'py>,
    path: PathBuf,
    threads: Option<usize>,
    refine: bool,
    max_threads: Option<usize>,
    max_table_bytes: Option<u64>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Swept<'py>> {
    let threads = threads_checked(threads, max_threads.unwrap_or_else(WorkLimits::default_max_threads))?;
    let max_table_bytes = max_table_bytes.unwrap_or(WorkLimits::DEFAULT_MAX_TABLE_BYTES);
    run(py, Run { threads, refine, max_table_bytes, progress }, move || PreparedSweep::load(&path).py())
}

/// A sweep of `session` over `axes` (`(column name, values)`, in order) in
/// `mode` (`None`: [`Mode::default`], as a sweep file without `mode`),
/// calibrated first when `calibrate` (as a sweep file says it).
#[pyfunction]
#[pyo3(signature = (session, axes, mode = None, calibrate = true, thesis_5_3 = false, blade_law = "Pope", max_configurations = None, threads = None, refine = false, max_threads = None, max_table_bytes = None, progress = None))]
#[allow(clippy::too_many_arguments)] // the keyword arguments of `rowdyn.sweep`
pub fn sweep_session<'py>(
    py: Python<'py>,
    session: Bound<'py, PySession>,
    axes: Vec<(String, Vec<f64>)>,
    mode: Option<&str>,
    calibrate: bool,
    thesis_5_3: bool,
    blade_law: &str,
    max_configurations: Option<u64>,
    threads: Option<usize>,
    refine: bool,
    max_threads: Option<usize>,
    max_table_bytes: Option<u64>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Swept<'py>> {
    let spec = session_spec(&axes, mode, calibrate, thesis_5_3, blade_law, max_configurations)?;
    let threads = threads_checked(threads, max_threads.unwrap_or_else(WorkLimits::default_max_threads))?;
    let max_table_bytes = max_table_bytes.unwrap_or(WorkLimits::DEFAULT_MAX_TABLE_BYTES);
    let session = std::sync::Arc::clone(&session.get().inner);
    run(py, Run { threads, refine, max_table_bytes, progress }, move || session.sweep(spec).py())
}

/// The sweep file's spec of a grid over a session in memory (`axes`:
/// `(column name, values)`, in order; `mode` `None`: [`Mode::default`]).
pub(crate) fn session_spec(
    axes: &[(String, Vec<f64>)],
    mode: Option<&str>,
    calibrate: bool,
    thesis_5_3: bool,
    blade_law: &str,
    max_configurations: Option<u64>,
) -> PyResult<SweepSpec> {
    let grid = axes
        .iter()
        .map(|(name, values)| {
            let (rower, param) = parse_axis(name)?;
            Ok(AxisSpec { rower, param, from: None, to: None, steps: None, values: Some(values.clone()) })
        })
        .collect::<PyResult<Vec<_>>>()?;
    // The session's own path replaces this one.
    Ok(SweepSpec {
        session: PathBuf::new(),
        calibrate,
        grid,
        mode: mode.map(parse_mode).transpose()?.unwrap_or_default(),
        thesis_5_3,
        blade_law: parse_blade_law(blade_law)?,
        max_configurations,
    })
}

/// The fastest configuration within the axes' ranges by the bounded
/// optimiser, skipping the grid (`rowdyn sweep --optimise --json`): of the
/// sweep file at `path`, or of `session` over `axes` as `sweep_session`.
#[pyfunction]
#[pyo3(signature = (path = None, session = None, axes = Vec::new(), mode = None, calibrate = true, thesis_5_3 = false, blade_law = "Pope", max_configurations = None, threads = None, max_threads = None, progress = None))]
#[allow(clippy::too_many_arguments)] // the keyword arguments of `rowdyn.optimise`
pub fn optimise<'py>(
    py: Python<'py>,
    path: Option<PathBuf>,
    session: Option<Bound<'py, PySession>>,
    axes: Vec<(String, Vec<f64>)>,
    mode: Option<&str>,
    calibrate: bool,
    thesis_5_3: bool,
    blade_law: &str,
    max_configurations: Option<u64>,
    threads: Option<usize>,
    max_threads: Option<usize>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let threads = threads_checked(threads, max_threads.unwrap_or_else(WorkLimits::default_max_threads))?;
    let prepare: Box<dyn FnOnce() -> PyResult<PreparedSweep> + Send> = match (path, session) {
        (Some(path), None) => Box::new(move || PreparedSweep::load(&path).py()),
        (None, Some(session)) => {
            let spec = session_spec(&axes, mode, calibrate, thesis_5_3, blade_law, max_configurations)?;
            let session = std::sync::Arc::clone(&session.get().inner);
            Box::new(move || session.sweep(spec).py())
        }
        _ => return Err(PyValueError::new_err("optimise: give a sweep file or a session and its axes")),
    };
    let json = interruptible(py, progress, move |_| json_value(&prepare()?.optimise(threads).py()?))?;
    to_python(py, &json)
}
