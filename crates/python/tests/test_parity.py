"""Every command of the command line that returns data has its Python
function, with the command line's numbers: strokes (the per-stroke table),
segments, fit-params, match, a trace export opened without a manifest, and
the sweep's band columns on a session whose speed is estimated."""

from __future__ import annotations

import csv
import math
import warnings
from pathlib import Path
from typing import Dict, List

import numpy as np
import pytest

import rowdyn
from conftest import FIXTURES, cli_json, untimed

OUTING = FIXTURES / "sessions/lw2x_outing/lw2x_outing.ron"
TRACE = FIXTURES / "sessions/m1x_24_real/m1x_24_real.txt"


@pytest.fixture(autouse=True)
def _quiet() -> None:
    warnings.simplefilter("ignore", rowdyn.RowdynWarning)


def read_csv(path: Path) -> Dict[str, List[str]]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: [r[k] for r in rows[1:]] for k, name in enumerate(rows[0])}


def assert_table_equals_csv(table: Dict[str, np.ndarray], path: Path) -> None:
    expected = read_csv(path)
    assert list(table) == list(expected)
    for name, cells in expected.items():
        want = np.array([float(c) if c else math.nan for c in cells])
        # The CLI writes every digit (Rust's shortest round trip): equal to the bit.
        assert np.array_equal(np.asarray(table[name], dtype=float), want, equal_nan=True), name


@pytest.mark.parametrize("calibrate", [False, True])
def test_strokes_equal_the_cli(double: Path, tmp_path: Path, calibrate: bool) -> None:
    out = tmp_path / "strokes.csv"
    flags = ["--calibrate"] if calibrate else []
    expected = cli_json(["strokes", double, "--csv", out, *flags])
    st = rowdyn.Session.load(double).strokes(calibrate=calibrate)
    assert st.to_dict() == expected
    assert_table_equals_csv(st.table, out)
    assert len(st.to_pandas()) == len(expected["rows"])


def test_the_strokes_of_every_segment_equal_the_cli(tmp_path: Path) -> None:
    out = tmp_path / "strokes.csv"
    expected = cli_json(["strokes", OUTING, "--segments", "--csv", out])
    st = rowdyn.Session.load(OUTING).strokes(segments=True)
    assert st.to_dict() == expected
    assert_table_equals_csv(st.table, out)
    assert set(st.table["segment"]) == {s["segment"] for s in expected["segments"] if s.get("strokes")}


def test_segments_equal_the_cli_and_find_the_outings_paces() -> None:
    expected = cli_json(["analyze", OUTING, "--segments"])
    seg = rowdyn.Session.load(OUTING).segments()
    assert seg.to_dict() == expected
    # An outing of three paces is three segments, not one average.
    assert len(seg.segments) >= 3
    assert len(set(round(r) for r in seg.table["rate_spm"])) >= 3
    assert list(seg.to_pandas()["rate_spm"]) == [s["rate_spm"] for s in expected["segments"]]


def test_the_pieces_of_an_export_are_its_segments() -> None:
    export = FIXTURES / "sessions/m2-_pieces/m2__pieces_export.csv"
    assert rowdyn.Session.load(export).segments().to_dict() == cli_json(["analyze", export, "--segments"])


@pytest.mark.parametrize("objective", ["balanced", "lsq"])
def test_fit_params_equal_the_cli(double: Path, objective: str) -> None:
    expected = cli_json(["fit-params", double, "--objective", objective])
    fit = rowdyn.Session.load(double).fit_params(objective=objective)
    assert untimed(fit.to_dict()) == untimed(expected)
    assert set(fit.values) == {p["name"] for p in expected["parameters"]}


def test_match_equals_the_cli() -> None:
    sessions = sorted(FIXTURES.glob("sessions/w4x_match/*.ron")) + [FIXTURES / "sessions/w4x_34/w4x_34.ron"]
    expected = cli_json(["match", *sessions, "--class", "2x", "--top", "3"])
    got = rowdyn.match(sessions, boat_class="2x", top=3)
    assert got.to_dict() == expected and len(got.lineups) == 3


def test_a_trace_export_opens_without_a_manifest_as_the_cli_opens_it() -> None:
    expected = cli_json(["analyze", TRACE])
    s = rowdyn.Session.load(TRACE)
    a = s.analyze()
    assert a.to_dict() == expected
    assert a.assumed == expected["assumed"] == s.assumed


def test_the_band_columns_of_an_estimated_speed_equal_the_cli_csv(tmp_path: Path) -> None:
    sweep = tmp_path / "band.ron"
    sweep.write_text(
        f'Sweep(session: "{TRACE}", calibrate: true, grid: [Axis(rower: 1, param: Inboard, values: [-0.02, 0.0, 0.02])])\n'
    )
    out = tmp_path / "band.csv"
    expected = cli_json(["sweep", sweep, "--out", out, "--threads", "2", "--columns", "all"])
    t = rowdyn.sweep(rowdyn.Session.load(TRACE), grid={"r1_inboard": [-0.02, 0.0, 0.02]}, threads=2)
    from_file = rowdyn.sweep(sweep, threads=2)
    assert expected["summary"]["speed_band"] if "summary" in expected else expected["speed_band"]
    csv_table = read_csv(out)
    for table in (t, from_file):
        for name in ("mean_speed_change_low_mps", "mean_speed_change_high_mps"):
            assert name in table.columns
            want = np.array([float(c) if c else math.nan for c in csv_table[name]])
            got = table[name]
            assert np.array_equal(np.isnan(got), np.isnan(want)), name
            ok = ~np.isnan(want)
            assert np.all(np.abs(got[ok] - want[ok]) <= 0.5e-6 * (1 + 1e-9) + 1e-12), name
        # No change is the baseline at every end of the band (to the solver's tolerance).
        k = int(np.flatnonzero(table["r1_inboard"] == 0.0)[0])
        assert abs(table["mean_speed_change_low_mps"][k]) < 1e-8 and abs(table["mean_speed_change_high_mps"][k]) < 1e-8
    assert t.assumed == rowdyn.Session.load(TRACE).assumed


def test_lineup_equals_the_cli(tmp_path: Path) -> None:
    quad, _ = rowdyn.synth(FIXTURES / "twins/w4x_sync_blade.ron", out=tmp_path / "quad")
    double = FIXTURES / "sessions/lw2x_32_blade/lw2x_32_blade.ron"
    expected = cli_json(["lineup", double, quad.path, "--class", "4x", "--rate", "32", "--top", "3"])
    got = rowdyn.lineup([double, quad.path], boat_class="4x", rate_spm=32, top=3)
    assert untimed(got.to_dict()) == untimed(expected)
    assert len(got.lineups) == 3


def test_optimise_equals_the_cli(tmp_path: Path, double: Path) -> None:
    path = FIXTURES / "sweeps/lw2x_inboard.ron"
    expected = cli_json(["sweep", path, "--optimise", "--threads", "1"])
    got = rowdyn.optimise(path, threads=1)
    assert untimed(got.to_dict()) == untimed(expected)
    # A session and the file's grid: the same optimum.
    file = tmp_path / "opt.ron"
    file.write_text(
        f'Sweep(session: "{double}", calibrate: true, mode: ForceConstrained, '
        "grid: [Axis(rower: 1, param: Inboard, values: [-0.04, 0.04]), Axis(rower: 2, param: Inboard, values: [-0.04, 0.04])])\n"
    )
    from_file = cli_json(["sweep", file, "--optimise", "--threads", "1"])
    grid = {"r1_inboard": [-0.04, 0.04], "r2_inboard": [-0.04, 0.04]}
    session = rowdyn.optimise(rowdyn.Session.load(double), grid=grid, mode="ForceConstrained", threads=1).to_dict()
    assert untimed({k: v for k, v in session.items() if k != "sweep"}) == untimed({k: v for k, v in from_file.items() if k != "sweep"})
