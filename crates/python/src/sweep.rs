//! `rowdyn.sweep(...)`: a rigging grid evaluated in parallel straight into
//! numpy column buffers (no CSV in between), with `rowdyn sweep --json`'s report.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use rowdyn::dynamics::{BladeLaw, Seat};
use rowdyn::rigging::{AxisSpec, Mode, Param, SweepSpec, SweepTable};
use rowdyn::PreparedSweep;

use crate::convert::{array1, json_value, to_python};
use crate::errors::{bad_choice, heavy, IntoPyResult};
use crate::session::PySession;

/// What a sweep hands to Python: the report and the columns.
type Swept<'py> = (Bound<'py, PyAny>, Bound<'py, PyDict>, Vec<String>);

fn parse_mode(mode: &str) -> PyResult<Mode> {
    const MODES: [Mode; 4] = [Mode::Hydrodynamic, Mode::ForceConstrained, Mode::PowerConstrained, Mode::PeriodicDrag];
    MODES.into_iter().find(|m| m.name() == mode).ok_or_else(|| bad_choice("mode", mode, &MODES.map(Mode::name)))
}

fn parse_blade_law(law: &str) -> PyResult<BladeLaw> {
    const LAWS: [BladeLaw; 2] = [BladeLaw::Pope, BladeLaw::Cabrera];
    LAWS.into_iter().find(|l| l.name() == law).ok_or_else(|| bad_choice("blade_law", law, &LAWS.map(BladeLaw::name)))
}

/// An axis column name `r{seat}_{param}` (docs/cli.md `sweep --out`) as seat and parameter.
fn parse_axis(name: &str) -> PyResult<(Seat, Param)> {
    let bad = || {
        let params: Vec<&str> = Param::ALL.iter().map(|p| p.column()).collect();
        pyo3::exceptions::PyValueError::new_err(format!(
            "grid: axis `{name}` is not `r{{seat}}_{{param}}` with param one of {} (e.g. r1_inboard)",
            params.join(", ")
        ))
    };
    let rest = name.strip_prefix('r').ok_or_else(bad)?;
    let (seat, param) = rest.split_once('_').ok_or_else(bad)?;
    let seat = seat.parse::<usize>().ok().and_then(Seat::new).ok_or_else(bad)?;
    let param = Param::ALL.into_iter().find(|p| p.column() == param).ok_or_else(bad)?;
    Ok((seat, param))
}

fn threads_or_all(threads: Option<usize>) -> PyResult<usize> {
    match threads {
        None => Ok(std::thread::available_parallelism().map_or(1, usize::from)),
        Some(0) => Err(pyo3::exceptions::PyValueError::new_err("threads 0: give at least 1 (or leave it out for all cores)")),
        Some(n) => Ok(n),
    }
}

/// Runs `prepared` into columns (GIL released) and builds the report.
fn run<'py>(py: Python<'py>, prepared: PreparedSweep, threads: usize, refine: bool) -> PyResult<Swept<'py>> {
    let (table, report) = heavy(py, move || {
        let table = prepared.run_table(threads, &|_| {}).py()?;
        let refined = if refine { Some(prepared.refine(threads).py()?) } else { None };
        let report = prepared.report(table.summary.clone(), threads, refined);
        Ok((table, json_value(&report)?))
    })?;
    let report = to_python(py, &report)?;
    let SweepTable { columns, axis_values, feasible, mean_speed_mps, work_j, reason_code, reasons, audit, rower_motion, .. } = table;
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
    Ok((report, out, reasons))
}

/// The sweep file at `path` (docs/formats.md), as `rowdyn sweep`: returns the
/// `--json` report, the columns (the reason column as codes into the list
/// of reasons) and the reasons.
#[pyfunction]
#[pyo3(signature = (path, threads = None, refine = false))]
pub fn sweep_file<'py>(py: Python<'py>, path: PathBuf, threads: Option<usize>, refine: bool) -> PyResult<Swept<'py>> {
    let prepared = heavy(py, || PreparedSweep::load(&path).py())?;
    run(py, prepared, threads_or_all(threads)?, refine)
}

/// A sweep of `session` over `axes` (`(column name, values)`, in order) in
/// `mode` (`None`: [`Mode::default`], as a sweep file without `mode`),
/// calibrated first when `calibrate` (as a sweep file says it).
#[pyfunction]
#[pyo3(signature = (session, axes, mode = None, calibrate = true, thesis_5_3 = false, blade_law = "Pope", max_configurations = None, threads = None, refine = false))]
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
) -> PyResult<Swept<'py>> {
    let grid = axes
        .iter()
        .map(|(name, values)| {
            let (rower, param) = parse_axis(name)?;
            Ok(AxisSpec { rower, param, from: None, to: None, steps: None, values: Some(values.clone()) })
        })
        .collect::<PyResult<Vec<_>>>()?;
    // The session's own path replaces this one.
    let spec = SweepSpec {
        session: PathBuf::new(),
        calibrate,
        grid,
        mode: mode.map(parse_mode).transpose()?.unwrap_or_default(),
        thesis_5_3,
        blade_law: parse_blade_law(blade_law)?,
        max_configurations,
    };
    let session = std::sync::Arc::clone(&session.get().inner);
    let prepared = heavy(py, move || session.sweep(spec).py())?;
    run(py, prepared, threads_or_all(threads)?, refine)
}
