"""The sweep table's files (docs/formats.md): the CLI's Parquet read by
pandas and polars with the CSV's values to its precision, and
``rowdyn.read_sweep`` giving the table ``rowdyn.sweep`` gives."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import rowdyn
from conftest import FIXTURES, run_cli
from test_sweep import CSV_UNIT, read_csv, unit_of

pd = pytest.importorskip("pandas")
pytest.importorskip("pyarrow")

GRID = FIXTURES / "sweeps/lw2x_grid.ron"

# The grid's energy-creating rows are the point of another test.
pytestmark = pytest.mark.filterwarnings("ignore::rowdyn.RowdynWarning")


def files(tmp_path: Path, columns: str = "all") -> tuple:
    csv_path, parquet_path = tmp_path / "sweep.csv", tmp_path / "sweep.parquet"
    run_cli(["sweep", GRID, "--out", csv_path, "--threads", "2", "--columns", columns])
    run_cli(["sweep", GRID, "--out", parquet_path, "--threads", "2", "--columns", columns])
    return csv_path, parquet_path


def assert_frame_is_the_csv(frame, cells) -> None:
    """A DataFrame of the Parquet file against the CSV's text: numbers equal
    to half a unit of the CSV's last decimal, null exactly where empty."""
    assert list(frame.columns) == list(cells)
    for name, text in cells.items():
        values = frame[name].tolist()
        if name in ("feasible", "creates_energy"):
            assert [("" if v is None or v is pd.NA or (isinstance(v, float) and math.isnan(v)) else str(v).lower()) for v in values] == text, name
        elif name in ("reason", "rower_motion"):
            assert [("" if v is None or (isinstance(v, float) and math.isnan(v)) else v) for v in values] == text, name
        else:
            got = np.array([math.nan if v is None else v for v in values], dtype=float)
            want = np.array([float(c) if c else math.nan for c in text])
            assert np.array_equal(np.isnan(got), np.isnan(want)), name
            ok = ~np.isnan(want)
            assert np.all(np.abs(got[ok] - want[ok]) <= 0.5 * CSV_UNIT[unit_of(name)] * (1 + 1e-9) + 1e-12), name


def test_pandas_reads_the_parquet_with_the_csvs_values(tmp_path: Path) -> None:
    csv_path, parquet_path = files(tmp_path)
    assert_frame_is_the_csv(pd.read_parquet(parquet_path), read_csv(csv_path))


def test_polars_reads_the_parquet_with_the_csvs_values(tmp_path: Path) -> None:
    pl = pytest.importorskip("polars")
    csv_path, parquet_path = files(tmp_path)
    frame = pl.read_parquet(parquet_path)
    assert frame.height == len(read_csv(csv_path)["feasible"])
    assert_frame_is_the_csv(frame.to_pandas(), read_csv(csv_path))


def test_the_parquet_metadata_names_the_sweep(tmp_path: Path) -> None:
    import pyarrow.parquet as pq

    _, parquet_path = files(tmp_path, "default")
    meta = {k.decode(): v.decode() for k, v in pq.read_schema(parquet_path).metadata.items()}
    assert meta["rowdyn.version"] == rowdyn.__version__
    assert meta["rowdyn.mode"] == "ForceConstrained" and meta["rowdyn.rower_motion"] == "forces"
    summary = json.loads(meta["rowdyn.summary"])
    assert summary["configurations"] == 9 * 11 * 9 * 11 and summary["mode"] == "ForceConstrained"
    assert isinstance(json.loads(meta["rowdyn.assumed"]), list) and isinstance(json.loads(meta["rowdyn.notes"]), list)
    # `--columns default`: the CSV's default columns, by name.
    assert pq.read_schema(parquet_path).names == list(read_csv(files(tmp_path, "default")[0]))


def test_read_sweep_of_parquet_is_the_sweeps_table_to_the_bit(tmp_path: Path) -> None:
    _, parquet_path = files(tmp_path)
    t = rowdyn.sweep(GRID, threads=2)
    back = rowdyn.read_sweep(parquet_path)
    # The file has every column asked for; the in-memory table the band's only with a band.
    assert [c for c in back.columns if c in t.columns] == t.columns
    for name in t.columns:
        a, b = t[name], back[name]
        if a.dtype.kind == "f":
            assert np.array_equal(a, b, equal_nan=True), name
        else:
            assert list(a) == list(b), name
    assert back.summary["best"] == t.summary["best"] and back.summary["feasible"] == t.summary["feasible"]
    assert back.assumed == t.assumed
    assert list(back.to_pandas()["reason"].astype(object).fillna("")) == [r or "" for r in t["reason"]]


def test_read_sweep_of_csv_is_the_sweeps_table_to_its_precision(tmp_path: Path) -> None:
    csv_path, _ = files(tmp_path)
    t = rowdyn.sweep(GRID, threads=2)
    back = rowdyn.read_sweep(csv_path)
    assert len(back) == len(t) and back.summary["feasible"] == t.summary["feasible"]
    for name in t.columns:
        a, b = t[name], back[name]
        if a.dtype.kind == "f":
            assert np.array_equal(np.isnan(a), np.isnan(b)), name
            ok = ~np.isnan(a)
            assert np.all(np.abs(a[ok] - b[ok]) <= 0.5 * CSV_UNIT[unit_of(name)] * (1 + 1e-9) + 1e-12), name
        else:
            assert list(a) == list(b), name


def test_read_sweep_refuses_what_is_not_a_sweep_table(tmp_path: Path) -> None:
    other = tmp_path / "other.csv"
    other.write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="not a sweep table"):
        rowdyn.read_sweep(other)
    with pytest.raises(FileNotFoundError):
        rowdyn.read_sweep(tmp_path / "missing.parquet")
