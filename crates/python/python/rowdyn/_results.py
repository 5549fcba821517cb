"""The results: the command line's JSON with attribute access, the
averaged curves and the sweep's columns as numpy arrays, and tables ready
for pandas."""

from __future__ import annotations

import html
from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple

import numpy as np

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


def _is_scalar(value: Any) -> bool:
    return value is None or isinstance(value, (bool, int, float, str))


def _html_table(title: str, rows: Sequence[Tuple[str, Any]]) -> str:
    cells = "".join(f"<tr><th style='text-align:left'>{html.escape(str(k))}</th><td>{html.escape(str(v))}</td></tr>" for k, v in rows)
    return f"<table><caption>{html.escape(title)}</caption>{cells}</table>"


def _to_pandas(columns: Dict[str, Any], what: str) -> Any:
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(f"{what}.to_pandas needs pandas: pip install pandas") from e
    return pd.DataFrame(columns)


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
        data: Dict[str, Any] = _plain(self._data)
        return data

    def _repr_html_(self) -> str:
        """A notebook's view: the JSON's top-level numbers and texts."""
        return _html_table(type(self).__name__, [(k, v) for k, v in self._data.items() if _is_scalar(v)])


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

    __slots__ = ("_curves", "_summary")

    def __init__(self, data: Dict[str, Any], curves: Dict[str, Any], summary: str = "") -> None:
        super().__init__(data)
        self._curves = curves
        self._summary = summary

    def summary(self) -> str:
        """The text ``rowdyn analyze`` prints for the same analysis, line for
        line (tables kept to 100 columns): the strokes, every method's
        skill, synchrony, the coach's tables and the blade section."""
        return self._summary

    def __str__(self) -> str:
        return self._summary or repr(self)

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



class SweepTable:
    """A rigging sweep's table, one numpy array per column (the columns of
    ``rowdyn sweep --out``: the axes ``r{seat}_{param}``, ``feasible``,
    ``mean_speed_mps``, ``work_r{seat}_j``, ``reason``, the energy audit
    ``w_handle_j`` … ``blade_law_ratio`` and ``rower_motion``), in grid order
    (last axis fastest). Infeasible rows have ``NaN`` speed, work and audit
    numbers and ``False`` for ``creates_energy``; ``blade_law_ratio`` is
    ``NaN`` where the CSV leaves it empty. When the session's mean speed or
    C1 is estimated (it has a band, ``t.summary.speed_band``), every row is
    also solved at the band's ends: the columns
    ``mean_speed_change_low_mps`` and ``mean_speed_change_high_mps`` (the
    change against the baseline at each end, ``NaN`` where infeasible);
    otherwise these columns are absent (the CSV leaves them empty).

    ``t["mean_speed_mps"]`` is a column, ``t.summary`` the report of
    ``rowdyn sweep --json`` (``best``, ``baseline_mean_speed_mps``,
    ``best_on_bounds``, …), ``t.to_pandas()`` a DataFrame.
    """

    __slots__ = ("_columns", "_names", "reasons", "summary", "assumed")

    def __init__(
        self, summary: Dict[str, Any], columns: Dict[str, np.ndarray], reasons: List[str], assumed: Optional[List[Any]] = None
    ) -> None:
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
        #: The values its session assumed rather than read (``Session.assumed``).
        self.assumed: List[Record] = _records(assumed or [])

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
            reasons: np.ndarray = lookup[codes + 1]
            return reasons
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
        data: Dict[str, Any] = _plain(self.summary)
        return data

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

    def _repr_html_(self) -> str:
        s = self.summary
        rows = [(k, s.get(k)) for k in ("mode", "configurations", "feasible", "energy_creating", "baseline_mean_speed_mps")]
        best = s.get("best")
        if best:
            rows.append(("best", f"{best['values']} → {best['mean_speed_mps']:.4f} m/s"))
        return _html_table("SweepTable", rows)

    def __repr__(self) -> str:
        s = self.summary
        return f"SweepTable({s['configurations']} configurations, {s['feasible']} feasible, columns {', '.join(self._names)})"




class Strokes(_JsonResult):
    """``rowdyn strokes --json``: every kept stroke on its own (``rows``,
    ``skipped``, the trends) and the coach's table (``coach``).

    :attr:`table` is the per-stroke table of ``rowdyn strokes --csv``, one
    numpy array per column (``stroke``, ``catch_index``, ``start_s``,
    ``duration_s``, ``rate_spm``, ``mean_speed_mps``, ``work_r{seat}_j``,
    ``peak_force_r{seat}_n``, ``m_sys_rmse_mps2``, ``skill``,
    ``catch_r{seat}_ms``, ``peak_gate_force_r{seat}_n``; with
    ``segments=True`` a ``segment`` column first), :meth:`to_pandas` the
    same as a DataFrame.
    """

    __slots__ = ()

    def _parts(self) -> List[Tuple[Optional[int], Dict[str, Any]]]:
        if "segments" in self._data:
            return [(s["segment"], s["strokes"]) for s in self._data["segments"] if s.get("strokes")]
        return [(None, self._data)]

    @property
    def table(self) -> Dict[str, np.ndarray]:
        """The per-stroke table, one array per column (``NaN`` where the CSV is empty)."""
        parts = self._parts()
        if not parts:
            return {}
        seats = parts[0][1]["seats"]
        names: List[str] = ["segment"] if parts[0][0] is not None else []
        names += ["stroke", "catch_index", "start_s", "duration_s", "rate_spm", "mean_speed_mps"]
        names += [f"work_r{s}_j" for s in seats] + [f"peak_force_r{s}_n" for s in seats]
        names += ["m_sys_rmse_mps2", "skill"] + [f"catch_r{s}_ms" for s in seats]
        names += [f"peak_gate_force_r{s}_n" for s in seats]
        rows: List[List[Any]] = []
        for segment, strokes in parts:
            for r in strokes["rows"]:
                row = [] if segment is None else [segment]
                row += [r["stroke"], r["catch_index"], r["start_s"], r["duration_s"], r["rate_spm"], r["mean_speed_mps"]]
                row += list(r["work_j"]) + list(r["peak_force_n"]) + [r["m_sys_rmse_mps2"], r["skill"]] + list(r["catch_ms"])
                row += list(r["peak_gate_force_n"])
                rows.append(row)
        integers = {"segment", "stroke", "catch_index"}
        out: Dict[str, np.ndarray] = {}
        for k, name in enumerate(names):
            values = [row[k] for row in rows]
            if name in integers:
                out[name] = np.array(values, dtype=np.int64)
            else:
                out[name] = np.array([np.nan if v is None else v for v in values], dtype=np.float64)
        return out

    def to_pandas(self) -> Any:
        """:attr:`table` as a pandas DataFrame; needs pandas."""
        return _to_pandas(self.table, "Strokes")

    def __repr__(self) -> str:
        rows = sum(len(p["rows"]) for _, p in self._parts())
        return f"Strokes({self._data.get('session')!r}: {rows} strokes{', calibrated' if self._data.get('calibrated') else ''})"


class Segments(_JsonResult):
    """``rowdyn analyze --segments --json``: the whole recording split into
    steady-pace segments (or an export's pieces), each analysed
    (``segments``), the longest in full (``longest``) and the ``notes``.

    :attr:`table` has one row per segment: its scalar fields
    (``start_s``, ``end_s``, ``strokes``, ``rate_spm``, ``mean_speed_mps``,
    ``piece``, ``skipped``), :meth:`to_pandas` the same as a DataFrame.
    """

    __slots__ = ()

    @property
    def table(self) -> Dict[str, List[Any]]:
        """One list per scalar field of the segments' rows."""
        rows = self._data["segments"]
        names: List[str] = []
        for row in rows:
            names += [k for k, v in row.items() if _is_scalar(v) and k not in names]
        return {name: [row.get(name) for row in rows] for name in names}

    def to_pandas(self) -> Any:
        """:attr:`table` as a pandas DataFrame; needs pandas."""
        return _to_pandas(self.table, "Segments")

    def __repr__(self) -> str:
        rates = ", ".join(f"{s['rate_spm']:.1f}" for s in self._data["segments"])
        return f"Segments({len(self._data['segments'])} segments at {rates} str/min)"


class FitParams(_JsonResult):
    """``rowdyn fit-params --json``: the model parameters (%rb, %added,
    C1, v_avg) that minimise the boat-acceleration RMSE within bounds
    (``parameters``, ``rmse_mps2_before``/``after``, ``on_bounds``, ``data``)."""

    __slots__ = ()

    @property
    def values(self) -> Dict[str, float]:
        """Each fitted parameter's value by name."""
        return {p["name"]: p["value"] for p in self._data["parameters"]}

    def __repr__(self) -> str:
        return "FitParams(" + ", ".join(f"{k} = {v:.4g}" for k, v in self.values.items()) + ")"


class LineUps(_JsonResult):
    """``rowdyn match --json``: every candidate rower (``candidates``) and
    the line-ups whose force-curve signatures are closest (``lineups``:
    ``rowers`` as indices into the candidates, ``mean_rms_difference``,
    ``mean_correlation``)."""

    __slots__ = ()

    def __repr__(self) -> str:
        return f"LineUps({len(self._data['candidates'])} candidates for a {self._data['class']}, {len(self._data['lineups'])} line-ups)"


class LineupRanking(_JsonResult):
    """``rowdyn lineup --json``: virtual seat racing, the candidates
    (``candidates``, ``excluded``), the line-ups ranked by the speed the
    forward model predicts (``lineups``: ``rowers`` bow to stroke,
    ``mean_speed_mps``, ``band_mps``, ``contribution_mps``) and the seat
    races (``seat_races``)."""

    __slots__ = ()

    def __repr__(self) -> str:
        best = self._data["lineups"][0]["mean_speed_mps"] if self._data["lineups"] else float("nan")
        return f"LineupRanking({len(self._data['candidates'])} candidates for a {self._data['class']}, fastest {best:.4f} m/s)"


class Optimised(_JsonResult):
    """``rowdyn sweep --optimise --json``: the bounded optimiser's fastest
    configuration within the axes' ranges (``optimised``), the mode, the
    baseline's speed and the axes (``columns``)."""

    __slots__ = ()

    def __repr__(self) -> str:
        o = self._data["optimised"]
        values = ", ".join(f"{c} {v:+.4f}" for c, v in zip(self._data["columns"], o["values"]))
        return f"Optimised({values} → {o['mean_speed_mps']:.4f} m/s in {o['evaluations']} evaluations)"
