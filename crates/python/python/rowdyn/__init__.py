"""rowdyn from Python: the forward dynamic model of a rowing crew.

The same pipeline as the ``rowdyn`` command line (load → analyse → calibrate
→ sweep), called in-process through the Rust library, with the command
line's own numbers::

    import rowdyn

    s = rowdyn.Session.load("fixtures/sessions/lw2x_32/lw2x_32.ron")
    a = s.analyze()                      # rowdyn analyze --json, plus the curves
    a.boat_accel.m_sys.rmse_mps2         # a number of the JSON
    a.time_s, a.handle_force_n           # averaged curves as numpy arrays
    c = rowdyn.calibrate([s], bootstrap=200)
    t = rowdyn.sweep("fixtures/sweeps/lw2x_grid.ron")
    t["mean_speed_mps"].max(), t.to_pandas()

Every number that a function returns is the value the command line's
``--json`` prints (the same Rust structs are serialised), so a notebook and
the CLI agree to the last bit. Errors are ``ValueError`` for bad data and
``OSError`` (``FileNotFoundError``, …) for files, with the command line's
message naming the file, line, column, field or rower. Heavy work releases
the GIL and runs on every core.
"""

from __future__ import annotations

import os
import tempfile
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._native import __version__

__all__ = [
    "Analysis",
    "Calibration",
    "Record",
    "Session",
    "SweepTable",
    "__version__",
    "calibrate",
    "sweep",
    "synth",
]

PathLike = Union[str, "os.PathLike[str]"]


class Record(dict):  # type: ignore[type-arg]
    """A JSON object of the command line's output with attribute access.

    ``r.rmse_mps2`` is ``r["rmse_mps2"]``; it is a plain ``dict`` otherwise
    (``==`` against ``json.load`` of the CLI's file holds).
    """

    __slots__ = ()

    def __getattr__(self, name: str) -> Any:
        try:
            return self[name]
        except KeyError:
            raise AttributeError(f"no key {name!r} (keys: {', '.join(self)})") from None

    def __dir__(self) -> List[str]:
        return sorted(set(super().__dir__()) | {k for k in self if k.isidentifier()})


def _records(value: Any) -> Any:
    """Dicts (also inside lists) as :class:`Record`."""
    if isinstance(value, dict):
        return Record((k, _records(v)) for k, v in value.items())
    if isinstance(value, list):
        return [_records(v) for v in value]
    return value


def _plain(value: Any) -> Any:
    """A deep copy of ``value`` with plain dicts and lists."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain(v) for v in value]
    return value


class _JsonResult:
    """Keys of the command line's JSON as attributes."""

    __slots__ = ("_data",)

    def __init__(self, data: Dict[str, Any]) -> None:
        self._data: Record = _records(data)

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__"):
            raise AttributeError(name)
        try:
            return self._data[name]
        except KeyError:
            raise AttributeError(f"{type(self).__name__} has no {name!r} (JSON keys: {', '.join(self._data)})") from None

    def __dir__(self) -> List[str]:
        return sorted(set(super().__dir__()) | set(self._data))

    def keys(self) -> List[str]:
        """The JSON's top-level keys."""
        return list(self._data)

    def to_dict(self) -> Dict[str, Any]:
        """The command line's JSON (``--json``) as plain dicts and lists."""
        return _plain(self._data)


_CURVES = (
    "time_s",
    "time_closed_s",
    "seats",
    "angle_rad",
    "angle_sd_rad",
    "gate_force_n",
    "gate_force_sd_n",
    "gate_force_y_n",
    "gate_force_total_n",
    "handle_force_n",
    "handle_force_y_n",
    "blade_force_n",
    "foot_force_n",
    "seat_position_m",
    "handle_position_m",
    "handle_power_w",
    "boat_accel_measured_mps2",
    "boat_accel_modelled_mps2",
    "m_sys_accel_by_motion_mps2",
    "rower_position_m",
    "boat_speed_mps",
    "boat_speed_modelled_mps",
    "drag_n",
)


class Analysis(_JsonResult):
    """``rowdyn analyze --json`` of a session, with the averaged curves.

    The JSON's keys are attributes (``a.strokes.rate_spm``,
    ``a.boat_accel.m_sys.rmse_mps2``, ``a.rower_motion.forces.return_error_m``,
    ``a.mean_speed_mps``, ``a.handle_work_j`` …); :meth:`to_dict` is the
    JSON itself. The averaged stroke, from the catch, is in numpy arrays
    (SI units; per-rower arrays have one row per rower, bow first, in the
    order of ``seats``):

    ==============================  =========================================
    ``time_s``                      ``M`` sample times (s)
    ``time_closed_s``               ``M + 1`` times, the closed stroke (s)
    ``angle_rad``                   gate angle of each rower's oar (port and
                                    starboard averaged for a sculler), ``(N, M)``
    ``angle_sd_rad``                its ±1 SD over the kept strokes
    ``gate_force_n``                gate force along the hull of one oar
    ``gate_force_sd_n``             its ±1 SD
    ``gate_force_y_n``              gate force across the hull of one oar
    ``gate_force_total_n``          ``Σ F_gate,X`` of the rower's oars
    ``handle_force_n``              handle force along the hull, all her oars
    ``handle_force_y_n``            handle force across the hull
    ``blade_force_n``               blade force along the hull, all her oars
    ``foot_force_n``                measured foot-stretcher force (``NaN`` row
                                    where there is no sensor)
    ``seat_position_m``             seat position (``NaN`` row where none)
    ``handle_position_m``           ``u_handle = l_in*·sin θ``
    ``handle_power_w``              handle power
    ``boat_accel_measured_mps2``    the measured boat acceleration, ``(M,)``
    ``boat_accel_modelled_mps2``    ``{"f_foots", "f_foots_thesis_mass",
                                    "m_sys", "m_sys_kinematic"}`` → ``(M,)``
                                    (``None``: skipped)
    ``m_sys_accel_by_motion_mps2``  ``m_sys`` driven by each rower-motion
                                    method ``{"forces", "system", "handle",
                                    "seat", "crew", "kinematic"}`` → ``(M,)``
                                    or ``None``
    ``rower_position_m``            each rower's displacement relative to the
                                    boat per method → ``(N, M + 1)`` or ``None``
    ``boat_speed_mps``              measured boat speed ``v_meas + v_avg``
    ``boat_speed_modelled_mps``     the ``m_sys`` model's speed, ``(M + 1,)``
    ``drag_n``                      hull drag ``C1·v_b²``
    ==============================  =========================================
    """

    __slots__ = ("_curves",)

    def __init__(self, data: Dict[str, Any], curves: Dict[str, Any]) -> None:
        super().__init__(data)
        self._curves = curves

    def __getattr__(self, name: str) -> Any:
        curves = object.__getattribute__(self, "_curves")
        if name in curves:
            return curves[name]
        return super().__getattr__(name)

    def __dir__(self) -> List[str]:
        return sorted(set(super().__dir__()) | set(self._curves))

    @property
    def curves(self) -> Dict[str, Any]:
        """Every averaged curve by name (the table in the class docs)."""
        return dict(self._curves)

    def __repr__(self) -> str:
        s = self._data["strokes"]
        return f"Analysis({s['kept']} strokes at {s['rate_spm']:.1f} str/min, {s['samples']} samples per stroke)"


class Calibration(_JsonResult):
    """``rowdyn calibrate --json``: one gain and offset per rower.

    ``c.rowers`` lists each rower's ``gain``, ``offset_n`` and their
    bootstrap intervals; ``c.rmse_mps2_before``/``after``, ``c.solver``…
    are the JSON's keys. Pass it as ``Session.analyze(correction=c)`` to see
    the calibrated model.
    """

    __slots__ = ()

    @property
    def gains(self) -> np.ndarray:
        """Gain per rower, bow first."""
        return np.array([r["gain"] for r in self._data["rowers"]])

    @property
    def offsets_n(self) -> np.ndarray:
        """Offset per rower (N), bow first."""
        return np.array([r["offset_n"] for r in self._data["rowers"]])

    @property
    def correction(self) -> List[Tuple[int, float, float]]:
        """``(seat, gain, offset_n)`` per rower."""
        return [(r["seat"], r["gain"], r["offset_n"]) for r in self._data["rowers"]]

    def __repr__(self) -> str:
        rows = ", ".join(f"seat {s}: {g:.4f} / {o:+.1f} N" for s, g, o in self.correction)
        return f"Calibration({self._data['objective_name']}: {rows})"


Correction = Union[Calibration, Mapping[int, Tuple[float, float]], Sequence[Tuple[int, float, float]]]


def _correction(correction: Optional[Correction]) -> Tuple[Optional[List[Tuple[int, float, float]]], str]:
    if correction is None:
        return None, "Constant"
    if isinstance(correction, Calibration):
        return correction.correction, str(correction.to_dict().get("correction_profile", "Constant"))
    if isinstance(correction, Mapping):
        return [(int(seat), float(g), float(o)) for seat, (g, o) in correction.items()], "Constant"
    return [(int(seat), float(g), float(o)) for seat, g, o in correction], "Constant"


class Session:
    """A session: a manifest (RON) and its data file (canonical CSV or a
    PowerLine trace), or a whole PowerLine CSV export, loaded and screened
    as the command line reads it.
    """

    __slots__ = ("_native",)

    def __init__(self, native: "_native.Session") -> None:
        self._native = native

    @classmethod
    def load(cls, path: PathLike, *, piece: Optional[int] = None, drop_bad_strokes: bool = False) -> "Session":
        """Loads the manifest at ``path`` and the data file it names, or a
        whole PowerLine CSV export (the ``.csv`` itself, or a manifest with
        ``format: PowerLineExport``), as ``rowdyn analyze PATH`` does.

        ``piece``: an export's piece, 1-based (``--piece N``; default the
        manifest's ``piece``, else the longest). ``drop_bad_strokes``: drop
        and count the strokes with an implausible value or across a hole in
        the time axis instead of refusing the file (``--drop-bad-strokes``,
        the manifest's ``bad_data: DropStrokes``).

        Raises ``FileNotFoundError``/``OSError`` when a file cannot be read,
        ``ValueError`` naming the file, line, column, field or rower and the
        limit crossed for bad data.
        """
        return cls(_native.Session.load(os.fspath(path), piece, drop_bad_strokes))

    @property
    def is_export(self) -> bool:
        """Whether this is a whole PowerLine CSV export (then
        :meth:`analyze` adds ``sources``, ``export`` and ``powerline``)."""
        return self._native.is_export

    @property
    def name(self) -> str:
        """The session's name."""
        return self._native.name

    @property
    def path(self) -> str:
        """The manifest's path."""
        return os.fspath(self._native.path)

    @property
    def data_path(self) -> str:
        """The data file's path."""
        return os.fspath(self._native.data_path)

    @property
    def crew(self) -> Record:
        """The crew as the manifest describes it: ``boat``, ``oar`` and
        ``rowers`` (seat, name, mass_kg, side, rigging), bow first."""
        return _records(self._native.crew)

    @property
    def constants(self) -> Record:
        """The model constants in use (``v_avg``, ``C1``, …) and their sources."""
        return _records(self._native.constants)

    @property
    def sample_rate_hz(self) -> float:
        """Sample rate of the recording (Hz)."""
        return self._native.sample_rate_hz

    @property
    def rows(self) -> int:
        """Rows of the recording."""
        return self._native.rows

    @property
    def time_s(self) -> np.ndarray:
        """The recording's time axis (s)."""
        return self._native.time_s

    @property
    def channels(self) -> List[str]:
        """The recording's channel names (docs/formats.md), then any extra columns."""
        return self._native.channels

    def channel(self, name: str) -> np.ndarray:
        """One channel of the recording in SI units (``KeyError`` if absent)."""
        return self._native.channel(name)

    def analyze(
        self,
        variant: str = "measured",
        correction: Optional[Correction] = None,
        slip_threshold_n: Optional[float] = None,
    ) -> Analysis:
        """Cuts, averages and models the session and runs every method:
        ``rowdyn analyze --json [--variant …] [--slip-threshold-n N]`` plus
        the averaged curves.

        ``variant``: ``"measured"`` or ``"modelled"`` boat acceleration in
        the rowers' equations. ``correction``: a foot-force correction to
        apply, a :class:`Calibration` or ``{seat: (gain, offset_n)}``.
        ``slip_threshold_n``: the gate force (N) at which the coach's
        table's slips start and end (``a.coach``; default 100 N sculling,
        200 N sweep).
        """
        rowers, profile = _correction(correction)
        data, curves = self._native.analyze(variant, rowers, profile, slip_threshold_n)
        return Analysis(data, curves)

    def coach(self, slip_threshold_n: Optional[float] = None) -> Record:
        """The coach's per-seat table (docs/model.md §3.1): ``seats`` (the
        mean, SD, SE and strokes of every metric, SI units) and ``strokes``
        (every kept stroke, a sculler's gates also on their own), with the
        slip threshold it used: ``rowdyn strokes --json``'s ``coach``."""
        return _records(self._native.coach(slip_threshold_n))

    def __repr__(self) -> str:
        return repr(self._native)


def calibrate(
    sessions: Union[Session, Sequence[Session]],
    objective: str = "balanced",
    variant: str = "measured",
    bootstrap: int = 1000,
    seed: int = 0,
    smart_compensation: bool = False,
) -> Calibration:
    """Foot-force gain and offset per rower, jointly over ``sessions`` of one
    crew: ``rowdyn calibrate --json [--objective …] [--bootstrap N] [--seed S]``.

    ``objective``: ``"balanced"`` (default), ``"thesis"`` or ``"lsq"``;
    ``bootstrap``: resamples for the 95 % intervals (0: none).
    """
    if isinstance(sessions, Session):
        sessions = [sessions]
    native = [s._native for s in sessions]
    return Calibration(_native.calibrate(native, objective, variant, bootstrap, seed, smart_compensation))


class SweepTable:
    """A rigging sweep's table, one numpy array per column (the columns of
    ``rowdyn sweep --out``: the axes ``r{seat}_{param}``, ``feasible``,
    ``mean_speed_mps``, ``work_r{seat}_j``, ``reason``, the energy audit
    ``w_handle_j`` … ``blade_law_ratio`` and ``rower_motion``), in grid order
    (last axis fastest). Infeasible rows have ``NaN`` speed, work and audit
    numbers and ``False`` for ``creates_energy``; ``blade_law_ratio`` is
    ``NaN`` where the CSV leaves it empty.

    ``t["mean_speed_mps"]`` is a column, ``t.summary`` the report of
    ``rowdyn sweep --json`` (``best``, ``baseline_mean_speed_mps``,
    ``best_on_bounds``, …), ``t.to_pandas()`` a DataFrame.
    """

    __slots__ = ("_columns", "_names", "reasons", "summary")

    def __init__(self, summary: Dict[str, Any], columns: Dict[str, np.ndarray], reasons: List[str]) -> None:
        rows = len(columns["feasible"])
        # `rower_motion` is the same on every row: it comes as one string.
        self._columns = {
            name: np.full(rows, value, dtype=object) if isinstance(value, str) else value for name, value in columns.items()
        }
        self._names = list(columns)
        #: The distinct reasons rows are infeasible, indexed by ``reason_codes``.
        self.reasons: List[str] = reasons
        #: ``rowdyn sweep --json`` of this sweep.
        self.summary: Record = _records(summary)

    @property
    def columns(self) -> List[str]:
        """Column names, as in the CSV header."""
        return list(self._names)

    @property
    def reason_codes(self) -> np.ndarray:
        """Per row, the index into :attr:`reasons`, ``-1`` when feasible."""
        return self._columns["reason"]

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "reason":
            codes = self._columns["reason"]
            lookup = np.array([None, *self.reasons], dtype=object)
            return lookup[codes + 1]
        try:
            return self._columns[name]
        except KeyError:
            raise KeyError(f"no column {name!r} (columns: {', '.join(self._names)})") from None

    def __len__(self) -> int:
        return len(self._columns["feasible"])

    def __iter__(self) -> Iterator[str]:
        return iter(self._names)

    def __contains__(self, name: object) -> bool:
        return name in self._columns

    @property
    def best(self) -> Optional[Record]:
        """The fastest feasible configuration (``None`` if none is feasible)."""
        return self.summary.get("best")

    def to_dict(self) -> Dict[str, Any]:
        """The ``rowdyn sweep --json`` report as plain dicts and lists."""
        return _plain(self.summary)

    def to_pandas(self) -> "Any":
        """The table as a pandas DataFrame (``reason`` categorical); needs pandas."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("SweepTable.to_pandas needs pandas: pip install pandas") from e
        data: Dict[str, Any] = {}
        for name in self._names:
            if name == "reason":
                data[name] = pd.Categorical.from_codes(self._columns["reason"], categories=pd.Index(self.reasons, dtype=object))
            else:
                data[name] = self._columns[name]
        return pd.DataFrame(data, copy=False)

    def __repr__(self) -> str:
        s = self.summary
        return f"SweepTable({s['configurations']} configurations, {s['feasible']} feasible, columns {', '.join(self._names)})"


def sweep(
    source: Union[PathLike, Session],
    grid: Optional[Mapping[str, Sequence[float]]] = None,
    *,
    mode: Optional[str] = None,
    calibrate: bool = True,
    thesis_5_3: bool = False,
    blade_law: str = "Pope",
    max_configurations: Optional[int] = None,
    threads: Optional[int] = None,
    refine: bool = False,
) -> SweepTable:
    """A rigging sweep, evaluated in parallel straight into numpy arrays.

    ``sweep("sweep.ron")`` runs a sweep file as ``rowdyn sweep`` does
    (its mode, calibration and grid). ``sweep(session, grid={...})`` sweeps
    a loaded session: ``grid`` maps axis names ``r{seat}_{param}`` (param
    ``inboard``, ``foot_stretcher``, ``span`` or ``oar_length``, changes in
    m, e.g. ``np.linspace(-0.04, 0.04, 41)``; ``blade_area`` or ``power``,
    factors; ``catch_shift``, s) to their values, in axis order; ``mode`` is
    ``"Hydrodynamic"`` (the default, ``None``: the library's one default, as
    in a sweep file without ``mode``), ``"ForceConstrained"``,
    ``"PowerConstrained"`` or ``"PeriodicDrag"`` (the §7 modes, only when
    named);
    ``blade_law`` ``"Pope"`` or ``"Cabrera"`` (as ``blade_law`` in a sweep
    file); ``calibrate`` calibrates the foot forces first (the balanced
    objective), as ``calibrate: true`` in a sweep file (a crew without foot
    sensors is not calibrated: ``summary.notes`` says so).
    ``threads``: worker threads (default: all cores); ``refine``: also refine
    the optimum (``summary.refined``).
    """
    if isinstance(source, Session):
        if grid is None:
            raise ValueError("sweep(session, grid=...) needs a grid: {'r1_inboard': [-0.02, 0.0, 0.02], ...}")
        axes = [(str(name), [float(v) for v in np.asarray(values, dtype=float).ravel()]) for name, values in grid.items()]
        summary, columns, reasons = _native.sweep_session(
            source._native, axes, mode, calibrate, thesis_5_3, blade_law, max_configurations, threads, refine
        )
    else:
        if grid is not None:
            raise ValueError("a sweep file has its own grid: call sweep(path) or sweep(session, grid=...)")
        summary, columns, reasons = _native.sweep_file(os.fspath(source), threads, refine)
    return SweepTable(summary, columns, reasons)


def synth(
    crew: PathLike, out: Optional[PathLike] = None, format: str = "csv", gates_only: bool = False
) -> Tuple[Session, Record]:
    """Simulates a synthetic twin crew file (``fixtures/twins/*.ron``) to its
    periodic steady state, writes it as a session as
    ``rowdyn synth CREW --out OUT [--format csv|powerline] [--gates-only]``
    does, and returns the loaded session and its truth (``truth.json``: the
    sensor error calibration should find, the true signals).

    Without ``out`` the files go to a temporary folder that is removed once
    the session is loaded (the session is in memory).
    """
    if out is not None:
        session, truth, _ = _native.synth(os.fspath(crew), os.fspath(out), format, gates_only)
        return Session(session), _records(truth)
    with tempfile.TemporaryDirectory(prefix="rowdyn-synth-") as tmp:
        session, truth, _ = _native.synth(os.fspath(crew), tmp, format, gates_only)
    return Session(session), _records(truth)
