"""Bad arguments fail at the boundary, as numpy and scipy fail: a TypeError
for the wrong kind, a ValueError for a value out of range, naming the
parameter (and the value), with the command line's caps."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any, Callable, List, Tuple, Type

import numpy as np
import pytest

import rowdyn
from conftest import FIXTURES

DOUBLE = FIXTURES / "sessions/lw2x_32/lw2x_32.ron"
SWEEP_FILE = FIXTURES / "sweeps/lw2x_inboard.ron"


@pytest.fixture(scope="module")
def s() -> rowdyn.Session:
    return rowdyn.Session.load(DOUBLE)


GRID = {"r1_inboard": [0.0, 0.01]}

# (case, call on the session, exception, words the message must contain)
Case = Tuple[str, Callable[[rowdyn.Session], Any], Type[Exception], Tuple[str, ...]]
CASES: List[Case] = [
    ("threads_huge", lambda s: rowdyn.sweep(s, grid=GRID, mode="ForceConstrained", threads=100000), ValueError, ("threads=100000", "limit")),
    ("threads_negative", lambda s: rowdyn.sweep(s, grid=GRID, threads=-2), ValueError, ("threads=-2", "at least 1")),
    ("threads_zero", lambda s: rowdyn.sweep(s, grid=GRID, threads=0), ValueError, ("threads=0",)),
    ("threads_float", lambda s: rowdyn.sweep(s, grid=GRID, threads=2.5), TypeError, ("threads", "int", "float")),
    ("threads_file", lambda s: rowdyn.sweep(SWEEP_FILE, threads=100000), ValueError, ("threads=100000",)),
    ("bootstrap_negative", lambda s: rowdyn.calibrate(s, bootstrap=-5), ValueError, ("bootstrap=-5",)),
    ("bootstrap_huge", lambda s: rowdyn.calibrate(s, bootstrap=10**9), ValueError, ("bootstrap=1000000000", "limit")),
    ("bootstrap_too_few", lambda s: rowdyn.calibrate(s, bootstrap=5), ValueError, ("bootstrap 5", "at least")),
    ("bootstrap_str", lambda s: rowdyn.calibrate(s, bootstrap="200"), TypeError, ("bootstrap", "str")),
    ("seed_negative", lambda s: rowdyn.calibrate(s, bootstrap=0, seed=-1), ValueError, ("seed=-1",)),
    ("seed_float", lambda s: rowdyn.calibrate(s, bootstrap=0, seed=1.5), TypeError, ("seed",)),
    ("calibrate_a_path", lambda s: rowdyn.calibrate("x.ron"), TypeError, ("sessions", "Session.load")),
    ("calibrate_list_of_paths", lambda s: rowdyn.calibrate(["x.ron"]), TypeError, ("sessions[0]", "Session.load")),
    ("objective", lambda s: rowdyn.calibrate(s, objective="best"), ValueError, ("objective", "'best'", "balanced")),
    ("piece_negative", lambda s: rowdyn.Session.load(DOUBLE, piece=-1), ValueError, ("piece=-1", "at least 1")),
    ("piece_str", lambda s: rowdyn.Session.load(DOUBLE, piece="2"), TypeError, ("piece", "str")),
    ("load_not_a_path", lambda s: rowdyn.Session.load(42), TypeError, ("path", "int")),
    ("drop_bad_strokes_str", lambda s: rowdyn.Session.load(DOUBLE, drop_bad_strokes="yes"), TypeError, ("drop_bad_strokes",)),
    ("session_direct", lambda s: rowdyn.Session("x.ron"), TypeError, ("Session.load",)),
    ("correction_str", lambda s: s.analyze(correction="c"), TypeError, ("correction",)),
    ("correction_entry", lambda s: s.analyze(correction=[(1, 1.0)]), ValueError, ("correction", "(seat, gain, offset_n)")),
    ("correction_gain_str", lambda s: s.analyze(correction={1: ("1", 0.0)}), TypeError, ("correction gain",)),
    ("variant", lambda s: s.analyze(variant="thesis"), ValueError, ("variant", "measured")),
    ("slip_threshold_str", lambda s: s.analyze(slip_threshold_n="100"), TypeError, ("slip_threshold_n", "str")),
    ("slip_threshold_negative", lambda s: s.coach(slip_threshold_n=-3.0), ValueError, ("slip_threshold_n=-3.0", "above 0")),
    ("slip_threshold_nan", lambda s: s.analyze(slip_threshold_n=float("nan")), ValueError, ("slip_threshold_n", "finite")),
    ("grid_2d", lambda s: rowdyn.sweep(s, grid={"r1_inboard": np.zeros((2, 3))}), ValueError, ("r1_inboard", "1-D", "(2, 3)")),
    ("grid_scalar", lambda s: rowdyn.sweep(s, grid={"r1_inboard": 0.02}), ValueError, ("r1_inboard", "1-D")),
    ("grid_strings", lambda s: rowdyn.sweep(s, grid={"r1_inboard": ["0.01", "0.02"]}), TypeError, ("r1_inboard", "numbers")),
    ("grid_a_string", lambda s: rowdyn.sweep(s, grid={"r1_inboard": "0.01"}), TypeError, ("r1_inboard",)),
    ("grid_nan", lambda s: rowdyn.sweep(s, grid={"r1_inboard": [0.0, np.nan]}), ValueError, ("r1_inboard", "finite")),
    ("grid_not_a_mapping", lambda s: rowdyn.sweep(s, grid=[("r1_inboard", [0.0])]), TypeError, ("grid", "mapping")),
    ("mode", lambda s: rowdyn.sweep(s, grid=GRID, mode="Fast"), ValueError, ("mode", "'Fast'", "Hydrodynamic")),
    ("mode_lowercase", lambda s: rowdyn.sweep(s, grid=GRID, mode="hydrodynamic"), ValueError, ("mode",)),
    ("blade_law", lambda s: rowdyn.sweep(s, grid=GRID, blade_law="pope"), ValueError, ("blade_law", "Pope")),
    ("calibrate_flag", lambda s: rowdyn.sweep(s, grid=GRID, calibrate="no"), TypeError, ("calibrate",)),
    ("max_configurations", lambda s: rowdyn.sweep(s, grid=GRID, max_configurations=0), ValueError, ("max_configurations=0",)),
    ("max_memory_bytes", lambda s: rowdyn.sweep(s, grid=GRID, max_memory_bytes=-1), ValueError, ("max_memory_bytes=-1",)),
    ("progress", lambda s: rowdyn.sweep(s, grid=GRID, progress="bar"), TypeError, ("progress",)),
    ("sweep_file_with_grid", lambda s: rowdyn.sweep(SWEEP_FILE, grid=GRID), ValueError, ("own grid",)),
    ("sweep_not_a_path", lambda s: rowdyn.sweep(3.5), TypeError, ("source",)),
    ("synth_format", lambda s: rowdyn.synth(FIXTURES / "twins/m1x_30.ron", format="xlsx"), ValueError, ("format", "csv")),
    ("match_a_path", lambda s: rowdyn.match("a.ron"), TypeError, ("sessions",)),
    ("match_top", lambda s: rowdyn.match([DOUBLE], top=0), ValueError, ("top=0",)),
    ("fit_params_objective", lambda s: s.fit_params(objective="x"), ValueError, ("objective", "'x'", "lsq")),
    ("strokes_calibrate", lambda s: s.strokes(calibrate=1), TypeError, ("calibrate",)),
    ("channel_name", lambda s: s.channel(3), TypeError, ("name",)),
    ("optimise_threads", lambda s: rowdyn.optimise(s, grid=GRID, threads=100000), ValueError, ("threads=100000", "limit")),
    ("optimise_no_grid", lambda s: rowdyn.optimise(s), ValueError, ("needs a grid",)),
    ("set_limits_unknown", lambda s: rowdyn.set_limits(max_cores=3), TypeError, ("max_cores",)),
]


@pytest.mark.parametrize("case,call,exc,words", CASES, ids=[c[0] for c in CASES])
def test_a_bad_argument_names_itself(
    s: rowdyn.Session, case: str, call: Callable[[rowdyn.Session], Any], exc: Type[Exception], words: Tuple[str, ...]
) -> None:
    started = time.perf_counter()
    with pytest.raises(exc) as caught:
        call(s)
    # At once: before any work starts.
    assert time.perf_counter() - started < 2.0, case
    assert type(caught.value) is exc, f"{type(caught.value).__name__}: {caught.value}"
    for word in words:
        assert word in str(caught.value), (word, str(caught.value))


def test_thesis_is_read_as_force_constrained_as_in_a_sweep_file(s: rowdyn.Session) -> None:
    thesis = rowdyn.sweep(s, grid=GRID, mode="Thesis", threads=1)
    force = rowdyn.sweep(s, grid=GRID, mode="ForceConstrained", threads=1)
    assert thesis.summary.mode == "ForceConstrained"
    assert np.array_equal(thesis["mean_speed_mps"], force["mean_speed_mps"])


def test_numpy_integers_and_floats_are_numbers(s: rowdyn.Session) -> None:
    t = rowdyn.sweep(s, grid={"r1_inboard": np.array([0, 1], dtype=np.int64) * 0.01}, mode="ForceConstrained", threads=np.int64(1))
    assert len(t) == 2
    assert s.coach(slip_threshold_n=np.float64(150.0)).slip_threshold_n == 150.0


def test_the_limits_are_the_command_lines_and_can_be_raised(s: rowdyn.Session) -> None:
    limits = rowdyn.get_limits()
    assert limits["max_threads"] >= 16 and limits["max_resamples"] == 100_000
    try:
        rowdyn.set_limits(max_threads=limits["max_threads"] + 4)
        t = rowdyn.sweep(s, grid=GRID, mode="ForceConstrained", threads=limits["max_threads"] + 1)
        assert t.summary.threads == limits["max_threads"] + 1
    finally:
        rowdyn.set_limits(max_threads=limits["max_threads"])
    with pytest.raises(ValueError, match="threads"):
        rowdyn.sweep(s, grid=GRID, threads=limits["max_threads"] + 1)


def test_a_table_beyond_the_memory_limit_is_refused_before_the_work(s: rowdyn.Session, tmp_path: Path) -> None:
    grid = {f"r{seat}_{p}": np.linspace(-0.04, 0.04, 41) for seat in (1, 2) for p in ("inboard", "foot_stretcher")}
    started = time.perf_counter()
    with pytest.raises(MemoryError, match="max_memory_bytes"):
        rowdyn.sweep(s, grid=grid, max_memory_bytes=10_000_000)
    assert time.perf_counter() - started < 2.0
