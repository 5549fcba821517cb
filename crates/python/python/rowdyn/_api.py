"""The functions and the Session class of the ``rowdyn`` package: each
checks its arguments, calls the native module (``rowdyn._native``) and wraps
its answer; one function per command of the command line, with its defaults."""

from __future__ import annotations

import os
import tempfile
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import _checks, _native, _warn
from ._results import Analysis, Calibration, FitParams, LineupRanking, LineUps, Optimised, Record, Segments, Strokes, SweepTable, _records

from typing import Literal

from ._native import Session as _NativeSession

PathLike = Union[str, "os.PathLike[str]"]
Variant = Literal["measured", "modelled"]
Objective = Literal["balanced", "thesis", "lsq"]
Mode = Literal["Hydrodynamic", "ForceConstrained", "PowerConstrained", "PeriodicDrag", "Thesis"]
BladeLaw = Literal["Pope", "Cabrera"]
#: ``progress``: ``None``, ``True`` (a tqdm bar where tqdm is installed) or ``callback(done, total)``.
Progress = Union[None, bool, Callable[[int, int], Any]]
Correction = Union[Calibration, Mapping[int, Tuple[float, float]], Sequence[Tuple[int, float, float]]]

_VARIANTS = ("measured", "modelled")
_OBJECTIVES = ("balanced", "thesis", "lsq")
_MODES = ("Hydrodynamic", "ForceConstrained", "PowerConstrained", "PeriodicDrag")
_BLADE_LAWS = ("Pope", "Cabrera")
_FORMATS = ("csv", "powerline")


def _progress(progress: Progress, unit: str) -> Tuple[Optional[Callable[[int, int], Any]], Any]:
    """The callback for ``progress`` and the bar to close after (``None``)."""
    if progress is None or progress is False:
        return None, None
    if progress is True:
        try:
            from tqdm.auto import tqdm  # type: ignore[import-not-found, import-untyped, unused-ignore]
        except ImportError:
            return None, None
        bar = tqdm(unit=unit)

        def update(done: int, total: int) -> None:
            if total and bar.total != total:
                bar.total = total
            bar.n = done
            bar.refresh()

        return update, bar
    if callable(progress):
        return progress, None
    raise TypeError(f"progress must be None, True or a callable(done, total), not {type(progress).__name__} ({progress!r})")


def _correction(correction: Optional[Correction]) -> Tuple[Optional[List[Tuple[int, float, float]]], str]:
    if correction is None:
        return None, "Constant"
    if isinstance(correction, Calibration):
        return correction.correction, str(correction.to_dict().get("correction_profile", "Constant"))
    bad = TypeError(
        "correction must be a rowdyn.Calibration, {seat: (gain, offset_n)} or [(seat, gain, offset_n), ...], "
        f"not {type(correction).__name__} ({correction!r})"
    )
    if isinstance(correction, (str, bytes)):
        raise bad
    try:
        entries = [(seat, *value) for seat, value in correction.items()] if isinstance(correction, Mapping) else list(correction)
    except TypeError:
        raise bad from None
    out = []
    for entry in entries:
        if isinstance(entry, (str, bytes)) or not hasattr(entry, "__len__") or len(entry) != 3:
            raise ValueError(f"correction: {entry!r} is not (seat, gain, offset_n)")
        seat, gain, offset = entry
        out.append(
            (
                _checks.integer("correction seat", seat, minimum=1),
                _checks.number("correction gain", gain),
                _checks.number("correction offset_n", offset),
            )
        )
    return out, "Constant"


def _reopen(source: str, piece: Optional[int], drop_bad_strokes: bool) -> "Session":
    """Unpickles a :class:`Session`: opens it again from its file."""
    return Session.load(source, piece=piece, drop_bad_strokes=drop_bad_strokes)


class Session:
    """A session: a manifest (RON) and its data file (canonical CSV or a
    PowerLine trace), a PowerLine trace export on its own, or a whole
    PowerLine CSV export, loaded and screened as the command line reads it.

    Open one with :meth:`Session.load` (or get one from :func:`synth`); it
    is not constructed directly. A session pickles as its path and options
    and is opened again from its file on unpickling (for multiprocessing
    and joblib; the file must still be there).

    Methods: :meth:`analyze` (``rowdyn analyze``), :meth:`segments`
    (``analyze --segments``), :meth:`strokes` (``rowdyn strokes``),
    :meth:`coach`, :meth:`fit_params` (``rowdyn fit-params``); functions
    :func:`calibrate`, :func:`sweep` and :func:`match` take sessions.
    """

    __slots__ = ("_native",)
    _native: _NativeSession

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("rowdyn.Session is not constructed directly: open one with rowdyn.Session.load(path) (or rowdyn.synth(...))")

    @classmethod
    def _wrap(cls, native: _NativeSession) -> "Session":
        session = object.__new__(cls)
        object.__setattr__(session, "_native", native)
        return session

    def __reduce__(self) -> Tuple[Any, Tuple[str, Optional[int], bool]]:
        return _reopen, (os.fspath(self._native.source), self._native.piece, self._native.drop_bad_strokes)

    @classmethod
    def load(cls, path: PathLike, *, piece: Optional[int] = None, drop_bad_strokes: bool = False) -> "Session":
        """Loads a session as ``rowdyn analyze PATH`` does.

        Parameters
        ----------
        path : str or os.PathLike
            A manifest (RON) and the data file it names; a PowerLine trace
            export on its own (crew and class from its channels, every
            other value a class default listed in :attr:`assumed`); or a
            whole PowerLine CSV export (the ``.csv`` itself, or a manifest
            with ``format: PowerLineExport``).
        piece : int, optional
            An export's piece, 1-based (``--piece N``; default the
            manifest's ``piece``, else the longest).
        drop_bad_strokes : bool
            Drop and count the strokes with an implausible value or across a
            hole in the time axis instead of refusing the file
            (``--drop-bad-strokes``).

        Returns
        -------
        Session

        Raises
        ------
        FileNotFoundError, OSError
            A file cannot be read.
        ValueError
            Bad data, naming the file, line, column, field or rower and the limit crossed.
        TypeError
            An argument of the wrong kind.

        Examples
        --------
        >>> s = rowdyn.Session.load("fixtures/sessions/lw2x_32/lw2x_32.ron")
        >>> s.name, s.sample_rate_hz
        ('lw2x_32', 50.0)
        """
        source = _checks.path("path", path)
        piece = _checks.optional_integer("piece", piece, minimum=1)
        drop = _checks.flag("drop_bad_strokes", drop_bad_strokes)
        return cls._wrap(_native.Session.load(source, piece, drop))

    @property
    def is_export(self) -> bool:
        """Whether this is a whole PowerLine CSV export (then
        :meth:`analyze` adds ``sources``, ``export`` and ``powerline``)."""
        return bool(self._native.is_export)

    @property
    def name(self) -> str:
        """The session's name."""
        return str(self._native.name)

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
        crew: Record = _records(self._native.crew)
        return crew

    @property
    def constants(self) -> Record:
        """The model constants in use (``v_avg``, ``C1``, …) and their sources."""
        constants: Record = _records(self._native.constants)
        return constants

    @property
    def assumed(self) -> List[Record]:
        """Every value assumed rather than read, once: ``[{field, value,
        why}]``, as ``rowdyn analyze --json``'s ``assumed`` (empty when the
        manifest gives everything)."""
        assumed: List[Record] = _records(self._native.assumed)
        return assumed

    @property
    def sample_rate_hz(self) -> float:
        """Sample rate of the recording (Hz)."""
        return float(self._native.sample_rate_hz)

    @property
    def rows(self) -> int:
        """Rows of the recording."""
        return int(self._native.rows)

    @property
    def time_s(self) -> npt.NDArray[np.float64]:
        """The recording's time axis (s)."""
        return np.asarray(self._native.time_s, dtype=np.float64)

    @property
    def channels(self) -> List[str]:
        """The recording's channel names (docs/formats.md), then any extra columns."""
        return list(self._native.channels)

    def channel(self, name: str) -> npt.NDArray[np.float64]:
        """One channel of the recording in SI units (``KeyError`` if absent)."""
        if not isinstance(name, str):
            raise TypeError(f"name must be a channel name (str), not {type(name).__name__} ({name!r})")
        return np.asarray(self._native.channel(name), dtype=np.float64)

    def analyze(
        self,
        variant: Variant = "measured",
        correction: Optional[Correction] = None,
        slip_threshold_n: Optional[float] = None,
    ) -> Analysis:
        """Cuts, averages and models the session and runs every method:
        ``rowdyn analyze --json [--variant …] [--slip-threshold-n N]`` plus
        the averaged curves.

        Parameters
        ----------
        variant : {"measured", "modelled"}
            The boat acceleration in the rowers' equations.
        correction : Calibration or {seat: (gain, offset_n)} or [(seat, gain, offset_n)], optional
            A foot-force correction to apply.
        slip_threshold_n : float, optional
            The gate force (N) at which the coach's table's slips start and
            end (``a.coach``; default 100 N sculling, 200 N sweep).

        Returns
        -------
        Analysis
            The JSON's keys as attributes, the averaged curves as arrays.

        Warns
        -----
        RowdynWarning
            For every note that qualifies a number (a method worse than a
            constant, a blade that does not slip by the fitted law, values
            assumed, …).

        Examples
        --------
        >>> a = rowdyn.Session.load("fixtures/sessions/lw2x_32/lw2x_32.ron").analyze()
        >>> round(a.strokes.rate_spm, 1), a.strokes.kept, a.angle_rad.shape[0]
        (32.0, 20, 2)
        """
        variant = _checks.choice("variant", variant, _VARIANTS)  # type: ignore[assignment]
        rowers, profile = _correction(correction)
        threshold = _checks.optional_number("slip_threshold_n", slip_threshold_n, positive=True)
        data, curves, summary = self._native.analyze(variant, rowers, profile, threshold)
        _warn.emit(_warn.analysis_notes(data))
        return Analysis(data, curves, summary)

    def segments(self, variant: Variant = "measured", slip_threshold_n: Optional[float] = None) -> Segments:
        """The whole recording split into parts, each analysed: ``rowdyn
        analyze --segments --json`` (an export's pieces, else steady-pace
        segments; the longest in full as ``longest``).

        Examples
        --------
        >>> seg = rowdyn.Session.load("fixtures/sessions/lw2x_outing/lw2x_outing.ron").segments()
        >>> [round(r) for r in seg.table["rate_spm"]]
        [24, 28, 32]
        """
        variant = _checks.choice("variant", variant, _VARIANTS)  # type: ignore[assignment]
        threshold = _checks.optional_number("slip_threshold_n", slip_threshold_n, positive=True)
        data = self._native.segments(variant, threshold)
        _warn.emit(_warn.segments_notes(data))
        return Segments(data)

    def strokes(self, calibrate: bool = False, segments: bool = False, slip_threshold_n: Optional[float] = None) -> Strokes:
        """Every kept stroke on its own: ``rowdyn strokes [--calibrate]
        [--segments] --json``; ``.table``/``.to_pandas()`` is its
        ``--csv`` table.

        ``calibrate``: calibrate the foot forces first (each segment on its
        own); ``segments``: the strokes of every steady segment of the whole
        recording (a ``segment`` column).

        Examples
        --------
        >>> st = rowdyn.Session.load("fixtures/sessions/lw2x_32/lw2x_32.ron").strokes()
        >>> len(st.table["stroke"]), list(st.table)[:3]
        (20, ['stroke', 'catch_index', 'start_s'])
        """
        calibrate = _checks.flag("calibrate", calibrate)
        segments = _checks.flag("segments", segments)
        threshold = _checks.optional_number("slip_threshold_n", slip_threshold_n, positive=True)
        return Strokes(self._native.strokes(calibrate, segments, threshold))

    def coach(self, slip_threshold_n: Optional[float] = None) -> Record:
        """The coach's per-seat table (docs/model.md §3.1): ``seats`` (the
        mean, SD, SE and strokes of every metric, SI units) and ``strokes``
        (every kept stroke, a sculler's gates also on their own), with the
        slip threshold it used: ``rowdyn strokes --json``'s ``coach``."""
        threshold = _checks.optional_number("slip_threshold_n", slip_threshold_n, positive=True)
        coach: Record = _records(self._native.coach(threshold))
        return coach

    def fit_params(self, objective: Objective = "balanced") -> FitParams:
        """The model parameters (%rb, %added, C1, v_avg) that minimise the
        boat-acceleration RMSE within bounds: ``rowdyn fit-params --json
        [--objective …]``."""
        objective = _checks.choice("objective", objective, _OBJECTIVES)  # type: ignore[assignment]
        data = self._native.fit_params(objective)
        if data.get("on_bounds"):
            _warn.emit([f"on a bound: {', '.join(data['on_bounds'])} — the data do not pin these down; treat them with care"])
        return FitParams(data)

    def __repr__(self) -> str:
        return repr(self._native)


def _session(name: str, value: object) -> _NativeSession:
    if not isinstance(value, Session):
        hint = " (load it first: rowdyn.Session.load(path))" if isinstance(value, (str, os.PathLike)) else ""
        raise TypeError(f"{name} must be a rowdyn.Session{hint}, not {type(value).__name__} ({value!r})")
    return value._native


def calibrate(
    sessions: Union[Session, Sequence[Session]],
    objective: Objective = "balanced",
    variant: Variant = "measured",
    bootstrap: int = 1000,
    seed: int = 0,
    smart_compensation: bool = False,
    *,
    progress: Progress = None,
) -> Calibration:
    """Foot-force gain and offset per rower, jointly over ``sessions`` of one
    crew: ``rowdyn calibrate --json [--objective …] [--bootstrap N] [--seed S]``.

    Parameters
    ----------
    sessions : Session or sequence of Session
        One session, or several of the same crew for one joint correction.
    objective : {"balanced", "thesis", "lsq"}
    variant : {"measured", "modelled"}
    bootstrap : int
        Resamples for the 95 % intervals (0: none; else at least the
        minimum of a percentile interval, at most the limit).
    seed : int
        Seed of the bootstrap (0 … 2⁶⁴ − 1).
    smart_compensation : bool
        The thesis' correction that descends over the drive.
    progress : None, True or callable(done, total)
        Told the resamples done (``True``: a tqdm bar where tqdm is installed).

    Returns
    -------
    Calibration

    Raises
    ------
    KeyboardInterrupt
        On Ctrl-C, within about 0.1 s (the bootstrap's workers stop at
        the next resample).
    ValueError, TypeError
        A bad argument, naming it.

    Examples
    --------
    >>> s = rowdyn.Session.load("fixtures/sessions/lw2x_32/lw2x_32.ron")
    >>> [round(float(g), 3) for g in rowdyn.calibrate(s, bootstrap=0).gains]
    [0.99, 0.947]
    """
    if isinstance(sessions, Session):
        sessions = [sessions]
    if isinstance(sessions, (str, bytes, os.PathLike)) or not isinstance(sessions, Sequence):
        raise TypeError(
            "sessions must be a rowdyn.Session or a list of them (load them with rowdyn.Session.load(path)), "
            f"not {type(sessions).__name__} ({sessions!r})"
        )
    native = [_session(f"sessions[{k}]", s) for k, s in enumerate(sessions)]
    objective = _checks.choice("objective", objective, _OBJECTIVES)  # type: ignore[assignment]
    variant = _checks.choice("variant", variant, _VARIANTS)  # type: ignore[assignment]
    resamples = _checks.bootstrap(bootstrap)
    callback, bar = _progress(progress, "resamples")
    try:
        data = _native.calibrate(
            native,
            objective,
            variant,
            resamples,
            _checks.seed(seed),
            _checks.flag("smart_compensation", smart_compensation),
            _checks.LIMITS["max_resamples"],
            callback,
        )
    finally:
        if bar is not None:
            bar.close()
    _warn.emit(_warn.calibration_notes(data))
    return Calibration(data)


def sweep(
    source: Union[PathLike, Session],
    grid: Optional[Mapping[str, npt.ArrayLike]] = None,
    *,
    mode: Optional[Mode] = None,
    calibrate: bool = True,
    thesis_5_3: bool = False,
    blade_law: BladeLaw = "Pope",
    max_configurations: Optional[int] = None,
    threads: Optional[int] = None,
    refine: bool = False,
    progress: Progress = None,
    max_memory_bytes: Optional[int] = None,
) -> SweepTable:
    """A rigging sweep, evaluated in parallel straight into numpy arrays.

    ``sweep("sweep.ron")`` runs a sweep file as ``rowdyn sweep`` does (its
    mode, calibration and grid); ``sweep(session, grid={...})`` sweeps a
    loaded session.

    Parameters
    ----------
    source : str, os.PathLike or Session
        A sweep file, or a session with ``grid``.
    grid : mapping of str to 1-D array_like
        Axis names ``r{seat}_{param}`` to their values, in axis order:
        ``inboard``, ``foot_stretcher``, ``span``, ``oar_length`` are
        changes in m (e.g. ``np.linspace(-0.04, 0.04, 41)``);
        ``blade_area`` and ``power`` factors; ``catch_shift`` a shift of
        the catch in **ms** (the column ``r{seat}_catch_shift_ms``).
        ``all_{param}`` moves every rower together by one value (a sweep
        file's ``Axis(rower: All, …)``), ``port_{param}`` and
        ``starboard_{param}`` one side of a sweep crew.
    mode : {"Hydrodynamic", "ForceConstrained", "PowerConstrained", "PeriodicDrag"}, optional
        ``None``: the one default, ``Hydrodynamic`` (as a sweep file
        without ``mode``); the §7 modes only when named (``"Thesis"`` is
        read as ``"ForceConstrained"``, as in a sweep file).
    calibrate : bool
        Calibrate the foot forces first (balanced objective), as
        ``calibrate: true`` in a sweep file (a crew without foot sensors is
        not calibrated: ``summary.notes`` says so).
    blade_law : {"Pope", "Cabrera"}
    max_configurations : int, optional
        The grid's cap (the sweep file's ``max_configurations``).
    threads : int, optional
        Worker threads (default: all cores; at most the limit, 16 or four
        per core, as ``--threads``).
    refine : bool
        Also refine the optimum (``summary.refined``).
    progress : None, True or callable(done, total)
        Told the configurations done every 50 ms (``True``: a tqdm bar
        where tqdm is installed).
    max_memory_bytes : int, optional
        Refuse (``MemoryError``, before any work) a table larger than this
        (default the limit ``max_table_bytes``, 4 GiB).

    Returns
    -------
    SweepTable

    Raises
    ------
    KeyboardInterrupt
        On Ctrl-C, within about 0.1 s (the workers stop; nothing is returned).
    MemoryError
        The table would take more than ``max_memory_bytes``.
    ValueError, TypeError
        A bad argument, naming it.

    Warns
    -----
    RowdynWarning
        The sweep's notes, configurations that create energy, a change the
        speed's band cannot resolve.

    Examples
    --------
    >>> s = rowdyn.Session.load("fixtures/sessions/lw2x_32/lw2x_32.ron")
    >>> t = rowdyn.sweep(s, grid={"r1_inboard": np.linspace(-0.02, 0.02, 3)}, mode="ForceConstrained")
    >>> len(t), t.columns[:3]
    (3, ['r1_inboard', 'feasible', 'mean_speed_mps'])
    """
    threads = _checks.threads(threads)
    refine = _checks.flag("refine", refine)
    limit = _checks.optional_integer("max_memory_bytes", max_memory_bytes, minimum=1)
    limit = _checks.LIMITS["max_table_bytes"] if limit is None else limit
    assumed: Optional[List[Any]] = None
    callback, bar = _progress(progress, "configurations")
    try:
        if isinstance(source, Session):
            if grid is None:
                raise ValueError("sweep(session, grid=...) needs a grid: {'r1_inboard': [-0.02, 0.0, 0.02], ...}")
            axes = _axes(grid)
            summary, columns, reasons = _native.sweep_session(
                source._native,
                axes,
                None if mode is None else _checks.choice("mode", mode, _MODES, aliases=("Thesis",)),
                _checks.flag("calibrate", calibrate),
                _checks.flag("thesis_5_3", thesis_5_3),
                _checks.choice("blade_law", blade_law, _BLADE_LAWS),
                _checks.optional_integer("max_configurations", max_configurations, minimum=1),
                threads,
                refine,
                _checks.LIMITS["max_threads"],
                limit,
                callback,
            )
            assumed = source._native.assumed
        else:
            if grid is not None:
                raise ValueError("a sweep file has its own grid: call sweep(path) or sweep(session, grid=...)")
            path = _checks.path("source", source)
            summary, columns, reasons = _native.sweep_file(path, threads, refine, _checks.LIMITS["max_threads"], limit, callback)
    finally:
        if bar is not None:
            bar.close()
    table = SweepTable(summary, columns, reasons, assumed)
    _warn.emit(_warn.sweep_notes(summary))
    return table


def _axes(grid: Mapping[str, npt.ArrayLike]) -> List[Tuple[str, List[float]]]:
    if not isinstance(grid, Mapping):
        raise TypeError(f"grid must be a mapping of axis names to values, not {type(grid).__name__}")
    axes = []
    for name, values in grid.items():
        if not isinstance(name, str):
            raise TypeError(f"grid: axis names are str like 'r1_inboard', not {type(name).__name__} ({name!r})")
        axes.append((name, _checks.axis_values(name, values)))
    return axes


def optimise(
    source: Union[PathLike, Session],
    grid: Optional[Mapping[str, npt.ArrayLike]] = None,
    *,
    mode: Optional[Mode] = None,
    calibrate: bool = True,
    thesis_5_3: bool = False,
    blade_law: BladeLaw = "Pope",
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Optimised:
    """The fastest configuration within the axes' ranges by the bounded
    optimiser, without the grid: ``rowdyn sweep SWEEP --optimise --json``
    (for many axes, e.g. an eight's). ``source`` and ``grid`` as in
    :func:`sweep` (only each axis' range counts); returns ``optimised``
    (``values``, ``mean_speed_mps``, the band ``mean_speed_change_band``
    and ``resolved`` when the speed is estimated, ``evaluations``)."""
    threads = _checks.threads(threads)
    callback, bar = _progress(progress, "evaluations")
    try:
        if isinstance(source, Session):
            if grid is None:
                raise ValueError("optimise(session, grid=...) needs a grid: {'r1_inboard': [-0.02, 0.02], ...}")
            data = _native.optimise(
                None,
                source._native,
                _axes(grid),
                None if mode is None else _checks.choice("mode", mode, _MODES, aliases=("Thesis",)),
                _checks.flag("calibrate", calibrate),
                _checks.flag("thesis_5_3", thesis_5_3),
                _checks.choice("blade_law", blade_law, _BLADE_LAWS),
                None,
                threads,
                _checks.LIMITS["max_threads"],
                callback,
            )
        else:
            if grid is not None:
                raise ValueError("a sweep file has its own grid: call optimise(path) or optimise(session, grid=...)")
            data = _native.optimise(_checks.path("source", source), threads=threads, max_threads=_checks.LIMITS["max_threads"], progress=callback)
    finally:
        if bar is not None:
            bar.close()
    if (data.get("optimised") or {}).get("resolved") is False:
        _warn.emit(["optimised: the change's band over the mean speed's band spans zero — not resolved"])
    return Optimised(data)


def synth(
    crew: PathLike, out: Optional[PathLike] = None, format: Literal["csv", "powerline"] = "csv", gates_only: bool = False
) -> Tuple[Session, Record]:
    """Simulates a synthetic twin crew file (``fixtures/twins/*.ron``) to its
    periodic steady state, writes it as a session as
    ``rowdyn synth CREW --out OUT [--format csv|powerline] [--gates-only]``
    does, and returns the loaded session and its truth (``truth.json``: the
    sensor error calibration should find, the true signals).

    Without ``out`` the files go to a temporary folder that is removed once
    the session is loaded (the session is in memory; it cannot be pickled,
    its files being gone).
    """
    crew_path = _checks.path("crew", crew)
    format = _checks.choice("format", format, _FORMATS)  # type: ignore[assignment]
    gates = _checks.flag("gates_only", gates_only)
    if out is not None:
        session, truth, _ = _native.synth(crew_path, _checks.path("out", out), format, gates)
        return Session._wrap(session), _records(truth)
    with tempfile.TemporaryDirectory(prefix="rowdyn-synth-") as tmp:
        session, truth, _ = _native.synth(crew_path, tmp, format, gates)
    return Session._wrap(session), _records(truth)


def match(sessions: Sequence[PathLike], *, boat_class: Optional[str] = None, top: int = 5) -> LineUps:
    """The line-ups of rowers from ``sessions`` (paths, one boat class and
    seat count) whose force-curve signatures are closest: ``rowdyn match
    SESSIONS… [--class CLASS] [--top N] --json``."""
    if isinstance(sessions, (str, bytes, os.PathLike)) or not isinstance(sessions, Sequence):
        raise TypeError(f"sessions must be a list of session paths, not {type(sessions).__name__} ({sessions!r})")
    paths = [_checks.path(f"sessions[{k}]", p) for k, p in enumerate(sessions)]
    if boat_class is not None and not isinstance(boat_class, str):
        raise TypeError(f"boat_class must be a boat class like '2x' (str), not {type(boat_class).__name__} ({boat_class!r})")
    return LineUps(_native.match_sessions(paths, boat_class, _checks.integer("top", top, minimum=1)))


def lineup(
    sessions: Sequence[PathLike] = (),
    *,
    boat_class: str,
    squads: Sequence[PathLike] = (),
    rate_spm: Optional[float] = None,
    fixed: Optional[Mapping[int, str]] = None,
    keep_timing: bool = False,
    max_rate_difference_spm: float = 4.0,
    own_rigging: bool = False,
    top: int = 5,
    progress: Progress = None,
) -> LineupRanking:
    """Virtual seat racing: every rower of ``sessions`` (any classes) and of
    the squad files ``squads`` put into a ``boat_class`` boat, every
    line-up simulated forward and ranked by its predicted speed: ``rowdyn
    lineup SESSIONS… --class CLASS [--squad FILE] [--rate SPM] [--fix
    SEAT=NAME] [--keep-timing] [--max-rate-difference SPM] [--own-rigging]
    [--top N] --json``. ``fixed`` maps seats (1 = bow) to rower names."""
    for name, value in (("sessions", sessions), ("squads", squads)):
        if isinstance(value, (str, bytes, os.PathLike)) or not isinstance(value, Sequence):
            raise TypeError(f"{name} must be a list of paths, not {type(value).__name__} ({value!r})")
    paths = [_checks.path(f"sessions[{k}]", p) for k, p in enumerate(sessions)]
    squad_paths = [_checks.path(f"squads[{k}]", p) for k, p in enumerate(squads)]
    if not isinstance(boat_class, str):
        raise TypeError(f"boat_class must be a boat class like '4x' (str), not {type(boat_class).__name__} ({boat_class!r})")
    if fixed is not None and not isinstance(fixed, Mapping):
        raise TypeError(f"fixed must map seats to rower names, e.g. {{4: 'Ada'}}, not {type(fixed).__name__} ({fixed!r})")
    seats = [(_checks.integer("fixed seat", seat, minimum=1), name) for seat, name in (fixed or {}).items()]
    for _, name in seats:
        if not isinstance(name, str):
            raise TypeError(f"fixed: rower names are str, not {type(name).__name__} ({name!r})")
    callback, bar = _progress(progress, "line-ups")
    try:
        data, notes = _native.lineup(
            paths,
            squad_paths,
            boat_class,
            _checks.optional_number("rate_spm", rate_spm, positive=True),
            seats,
            _checks.flag("keep_timing", keep_timing),
            _checks.number("max_rate_difference_spm", max_rate_difference_spm, positive=True),
            _checks.flag("own_rigging", own_rigging),
            _checks.integer("top", top, minimum=1),
            callback,
        )
    finally:
        if bar is not None:
            bar.close()
    _warn.emit(notes)
    return LineupRanking(data)


def get_limits() -> Dict[str, int]:
    """The caps on work in force: ``max_threads``, ``max_resamples``,
    ``max_samples``, ``max_table_bytes`` (the command line's defaults until
    :func:`set_limits`)."""
    return dict(_checks.LIMITS)


set_limits = _checks.set_limits
