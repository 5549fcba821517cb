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
    t = rowdyn.read_sweep("sweep.parquet")  # rowdyn sweep … --out sweep.parquet

Every number that a function returns is the value the command line's
``--json`` prints (the same Rust structs are serialised), so a notebook and
the CLI agree to the last bit. Errors are ``ValueError`` for bad data and
``OSError`` (``FileNotFoundError``, …) for files, with the command line's
message naming the file, line, column, field or rower; a bad argument is a
``TypeError`` or ``ValueError`` naming it, the value and what is allowed.
Notes that qualify a number are :class:`RowdynWarning` warnings. Heavy work
releases the GIL, runs on every core and stops on Ctrl-C
(``KeyboardInterrupt``); long calls take a ``progress`` callback.
"""

from __future__ import annotations

from ._api import Session, calibrate, get_limits, lineup, match, optimise, set_limits, sweep, synth
from ._native import __version__
from ._sweep_files import read_sweep
from ._results import Analysis, Calibration, FitParams, LineupRanking, LineUps, Optimised, Record, Segments, Strokes, SweepTable
from ._warn import RowdynWarning

__all__ = [
    "Analysis",
    "Calibration",
    "FitParams",
    "LineupRanking",
    "LineUps",
    "Optimised",
    "Record",
    "RowdynWarning",
    "Segments",
    "Session",
    "Strokes",
    "SweepTable",
    "__version__",
    "calibrate",
    "get_limits",
    "lineup",
    "match",
    "optimise",
    "read_sweep",
    "set_limits",
    "sweep",
    "synth",
]

for _name in __all__:
    if _name != "__version__":
        # Documented as rowdyn.X (help(), reprs, pickles), wherever it is defined.
        globals()[_name].__module__ = __name__
del _name


def __dir__() -> "list[str]":
    return sorted(__all__)
