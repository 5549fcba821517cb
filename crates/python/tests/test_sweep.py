"""rowdyn.sweep: the same rows as `rowdyn sweep --out` and the same report
as `--json`, straight into numpy."""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any, Dict, List

import numpy as np
import pytest

import rowdyn
from conftest import FIXTURES, SWEEPS, cli_json, ids, untimed

def read_csv(path: Path) -> Dict[str, List[str]]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: [r[k] for r in rows[1:]] for k, name in enumerate(rows[0])}


# The change's band over an estimated mean speed (docs/model.md §9) is in the
# CSV only so far; these sessions give their speed, so its columns are empty.
BAND_COLUMNS = ("mean_speed_change_low_mps", "mean_speed_change_high_mps")

# The last decimal the CSV writes, by kind of column (docs/cli.md `sweep --out`).
CSV_UNIT = {"speed": 1e-6, "work": 1e-2, "ratio": 1e-4, "axis": 1e-9}


def unit_of(name: str) -> str:
    if name.endswith("_mps"):
        return "speed"
    if name.endswith("_j"):
        return "work"
    if name == "blade_law_ratio":
        return "ratio"
    return "axis"


def assert_same_table(t: rowdyn.SweepTable, table: Dict[str, List[str]]) -> None:
    for name in BAND_COLUMNS:
        assert all(c == "" for c in table.pop(name)), name
    assert t.columns == list(table)
    assert len(t) == len(table["feasible"])
    for name, cells in table.items():
        column = t[name]
        if name in ("feasible", "creates_energy"):
            # (`creates_energy` is empty on an infeasible row, False in the table.)
            assert column.dtype == bool and list(column) == [c == "true" for c in cells], name
        elif name in ("reason", "rower_motion"):
            assert [r or "" for r in column] == cells, name
        else:
            want = np.array([float(c) if c else math.nan for c in cells])
            # The CSV writes the precision the model resolves (docs/cli.md
            # `sweep --out`); the table keeps every digit: equal to half a
            # unit of the CSV's last decimal, and empty exactly where NaN.
            assert np.array_equal(np.isnan(column), np.isnan(want)), name
            ok = ~np.isnan(want)
            assert np.all(np.abs(column[ok] - want[ok]) <= 0.5 * CSV_UNIT[unit_of(name)] * (1 + 1e-9) + 1e-12), name


@pytest.mark.parametrize("path", SWEEPS, ids=ids(SWEEPS))
def test_a_sweep_file_equals_the_cli(path: Path, tmp_path: Path) -> None:
    out = tmp_path / "sweep.csv"
    expected = cli_json(["sweep", path, "--out", out, "--threads", "2", "--columns", "all"])
    t = rowdyn.sweep(path, threads=2)
    assert_same_table(t, read_csv(out))
    assert untimed(t.to_dict()) == untimed(expected)
    assert t.summary.threads == 2 and t.summary.configurations_per_s > 0
    assert t.best == expected["best"]


def test_refine_equals_the_cli(tmp_path: Path) -> None:
    path = FIXTURES / "sweeps/lw2x_inboard.ron"
    expected = cli_json(["sweep", path, "--out", tmp_path / "s.csv", "--threads", "1", "--refine"])
    t = rowdyn.sweep(path, threads=1, refine=True)
    assert t.summary.refined == expected["refined"]
    assert all(a.bound == "Upper" for a in t.summary.refined.axes)


SESSION_SWEEP = """Sweep(
    session: "{session}",
    calibrate: {calibrate},
    grid: [
        Axis(rower: 1, param: Inboard, values: [-0.04, 0.0, 0.04]),
        Axis(rower: 2, param: FootStretcher, values: [-0.3, -0.02, 0.0, 0.03]),
        Axis(rower: 2, param: OarLength, values: [-0.05, 0.05]),
    ],
    mode: {mode},
)
"""


@pytest.mark.parametrize("mode", ["Hydrodynamic", "ForceConstrained", "PowerConstrained", "PeriodicDrag"])
@pytest.mark.parametrize("calibrate", [True, False])
def test_a_session_and_a_grid_equal_the_same_sweep_file(double: Path, tmp_path: Path, mode: str, calibrate: bool) -> None:
    file = tmp_path / "sweep.ron"
    file.write_text(SESSION_SWEEP.format(session=double, calibrate=str(calibrate).lower(), mode=mode))
    out = tmp_path / "sweep.csv"
    expected = cli_json(["sweep", file, "--out", out, "--threads", "2", "--columns", "all"])
    grid = {
        "r1_inboard": [-0.04, 0.0, 0.04],
        "r2_foot_stretcher": np.array([-0.3, -0.02, 0.0, 0.03]),
        "r2_oar_length": (-0.05, 0.05),
    }
    t = rowdyn.sweep(rowdyn.Session.load(double), grid=grid, mode=mode, calibrate=calibrate, threads=2)
    assert_same_table(t, read_csv(out))
    report = untimed(t.to_dict())
    assert report.pop("sweep") is None
    assert report == {k: v for k, v in untimed(expected).items() if k != "sweep"}
    assert 0 < t.summary.feasible < len(t)
    assert all(r for r in t.reasons) and (t.reason_codes >= 0).sum() == len(t) - t.summary.feasible


def test_no_mode_is_the_one_default_as_in_a_sweep_file_without_mode(double: Path, tmp_path: Path) -> None:
    # The §7 modes only when named: no `mode` is Hydrodynamic, in Python as in a sweep file.
    file = tmp_path / "default.ron"
    file.write_text(f'Sweep(session: "{double}", calibrate: true, grid: [Axis(rower: 1, param: Inboard, values: [0.0, 0.02])])\n')
    from_file = rowdyn.sweep(file, threads=2)
    t = rowdyn.sweep(rowdyn.Session.load(double), grid={"r1_inboard": [0.0, 0.02]}, threads=2)
    assert t.summary.mode == "Hydrodynamic" == from_file.summary.mode
    assert list(t["mean_speed_mps"]) == list(from_file["mean_speed_mps"])


@pytest.mark.parametrize("mode", ["ForceConstrained", "Hydrodynamic"])
def test_a_whole_crew_axis_is_every_seat_moved_together(double: Path, mode: str) -> None:
    # `all_inboard`, as `Axis(rower: All, …)` in a sweep file (docs/formats.md).
    s = rowdyn.Session.load(double)
    values = [-0.02, 0.0, 0.02]
    crew = rowdyn.sweep(s, grid={"all_inboard": values}, mode=mode, threads=2)
    each = rowdyn.sweep(s, grid={"r1_inboard": values, "r2_inboard": values}, mode=mode, threads=2)
    assert crew.columns[0] == "all_inboard" and len(crew) == 3
    diagonal = [0, 4, 8]  # both seats on the same value, last axis fastest
    assert np.allclose(crew["mean_speed_mps"], each["mean_speed_mps"][diagonal], rtol=0, atol=1e-9)
    for seat in (1, 2):
        assert np.allclose(crew[f"work_r{seat}_j"], each[f"work_r{seat}_j"][diagonal], rtol=0, atol=1e-6)
    with pytest.raises(ValueError, match="sculling crew has no sides"):
        rowdyn.sweep(s, grid={"port_inboard": values})


def test_to_pandas(double: Path) -> None:
    pd = pytest.importorskip("pandas")
    t = rowdyn.sweep(rowdyn.Session.load(double), grid={"r2_foot_stretcher": [-0.3, 0.0, 0.02]})
    df = t.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == t.columns and len(df) == 3
    assert df["reason"].dtype == "category"
    assert df["reason"].isna().tolist() == [False, True, True]
    assert "out of reach" in df["reason"][0]
    assert np.array_equal(df["mean_speed_mps"].to_numpy(), t["mean_speed_mps"], equal_nan=True)


def test_bad_grids_are_value_errors(double: Path) -> None:
    s = rowdyn.Session.load(double)
    with pytest.raises(ValueError, match="axis r3_inboard: unknown rower 3"):
        rowdyn.sweep(s, grid={"r3_inboard": [0.0]})
    with pytest.raises(ValueError, match="axis `r1_gearing` is not"):
        rowdyn.sweep(s, grid={"r1_gearing": [0.0]})
    with pytest.raises(ValueError, match="axis r1_inboard: `values` is empty"):
        rowdyn.sweep(s, grid={"r1_inboard": []})
    with pytest.raises(ValueError, match="possible values: Hydrodynamic, ForceConstrained"):
        rowdyn.sweep(s, grid={"r1_inboard": [0.0]}, mode="Fast")
    with pytest.raises(ValueError, match="needs a grid"):
        rowdyn.sweep(s)
    with pytest.raises(ValueError, match="cap"):
        rowdyn.sweep(s, grid={"r1_inboard": np.zeros(100), "r2_inboard": np.zeros(100)}, max_configurations=1000)


@pytest.mark.parametrize("mode,steps", [("ForceConstrained", 7), ("Hydrodynamic", 3)])
def test_threads_do_not_change_the_table(double: Path, mode: str, steps: int) -> None:
    s = rowdyn.Session.load(double)
    grid = {f"r{seat}_{p}": np.linspace(-0.04, 0.04, steps) for seat in (1, 2) for p in ("inboard", "foot_stretcher")}
    one, two = rowdyn.sweep(s, grid=grid, mode=mode, threads=1), rowdyn.sweep(s, grid=grid, mode=mode, threads=2)
    for name in one.columns:
        if one[name].dtype == object:
            assert list(one[name]) == list(two[name]), name
        else:
            assert np.array_equal(one[name], two[name], equal_nan=True), name
    assert one.best == two.best


def test_a_big_grid_comes_back_as_numpy_buffers(double: Path) -> None:
    # Without a CSV round trip: the columns are arrays owning the Rust buffers.
    s = rowdyn.Session.load(double)
    grid = {f"r{seat}_{p}": np.linspace(-0.04, 0.04, 21) for seat in (1, 2) for p in ("inboard", "foot_stretcher")}
    t = rowdyn.sweep(s, grid=grid, mode="ForceConstrained")
    assert len(t) == 21**4
    speed = t["mean_speed_mps"]
    assert isinstance(speed, np.ndarray) and speed.dtype == np.float64 and speed.flags["C_CONTIGUOUS"]
    k = int(np.nanargmax(speed))
    assert k == t.best.index and speed[k] == t.best.mean_speed_mps
    # Row-major, last axis fastest: row k's axis values are the best's.
    assert [t[c][k] for c in t.columns[:4]] == t.best["values"]
    assert t.columns[-1] == "rower_motion" and set(t["rower_motion"]) == {"forces"}
    assert t.summary.energy_creating == int(t["creates_energy"].sum())
