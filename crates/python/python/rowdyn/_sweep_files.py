"""``rowdyn.read_sweep``: a table that ``rowdyn sweep --out`` wrote (CSV or
Parquet, docs/formats.md) as the :class:`SweepTable` that ``rowdyn.sweep``
returns: the same column buffers, reasons by code, summary and assumed
values (what the file holds of them)."""

from __future__ import annotations

import csv
import json
import os
from typing import Any, Dict, List, Tuple, Union

import numpy as np

from ._results import SweepTable

PathLike = Union[str, "os.PathLike[str]"]

# Parquet files start (and end) with these four bytes.
_PARQUET_MAGIC = b"PAR1"
# Columns of text and of flags (docs/cli.md `sweep --out`); every other is a number.
_FLAGS = ("feasible", "creates_energy")
_TEXTS = ("reason", "rower_motion")


def read_sweep(path: PathLike) -> SweepTable:
    """A sweep table written by ``rowdyn sweep --out FILE`` (CSV, or Parquet
    with ``--out FILE.parquet``), told apart by the file's first bytes.

    The columns are the file's (those ``--columns`` chose), as
    :func:`rowdyn.sweep` gives them: numbers as ``float64`` (``NaN`` where
    the file has an empty cell or a null), ``feasible`` and
    ``creates_energy`` as ``bool`` (``False`` where empty), ``reason`` as
    codes into :attr:`SweepTable.reasons`. From Parquet the numbers are the
    sweep's own to the last bit, and :attr:`SweepTable.summary` and
    :attr:`SweepTable.assumed` are the file's metadata (``rowdyn.summary``,
    ``rowdyn.assumed``); needs pyarrow (``pip install pyarrow``). A CSV holds
    the numbers at the model's precision and no summary: its summary counts
    the rows (``configurations``, ``feasible``, ``energy_creating`` where
    those columns are there).

    Raises ``OSError`` for a file that cannot be read and ``ValueError`` for
    one that is not a sweep table.
    """
    with open(path, "rb") as f:
        magic = f.read(4)
    if magic == _PARQUET_MAGIC:
        names, cells, metadata = _parquet(path)
        summary = json.loads(metadata.get("rowdyn.summary", "{}"))
        assumed = json.loads(metadata.get("rowdyn.assumed", "[]"))
    else:
        names, cells = _csv(path)
        summary, assumed = {}, []
    if "feasible" not in names:
        raise ValueError(f"{os.fspath(path)}: not a sweep table (no `feasible` column; columns: {', '.join(names)})")
    columns, reasons = _columns(names, cells)
    if not summary:
        summary = _counts(columns)
    return SweepTable(summary, columns, reasons, assumed)


def _parquet(path: PathLike) -> Tuple[List[str], Dict[str, Any], Dict[str, str]]:
    """The file's column names, its columns (numbers as numpy, ``NaN`` for
    null; texts and flags as lists with ``None``) and its key-value metadata."""
    try:
        import pyarrow.parquet as pq  # type: ignore[import-untyped, unused-ignore]
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("rowdyn.read_sweep of a Parquet file needs pyarrow: pip install pyarrow") from e
    table = pq.read_table(path)
    metadata = {k.decode(): v.decode() for k, v in (table.schema.metadata or {}).items()}
    cells: Dict[str, Any] = {}
    for name in table.column_names:
        column = table.column(name)
        if name in _FLAGS or name in _TEXTS:
            cells[name] = column.to_pylist()
        else:
            cells[name] = column.to_numpy().astype(np.float64)
    return list(table.column_names), cells, metadata


def _csv(path: PathLike) -> Tuple[List[str], Dict[str, Any]]:
    """The CSV's header and its columns as text (empty cells as ``None``)."""
    with open(path, newline="", encoding="utf-8") as f:
        rows = csv.reader(f)
        try:
            names = next(rows)
        except StopIteration:
            raise ValueError(f"{os.fspath(path)}: empty file, not a sweep table") from None
        lists: List[List[Any]] = [[] for _ in names]
        for line, row in enumerate(rows, start=2):
            if len(row) != len(names):
                raise ValueError(f"{os.fspath(path)}:{line}: {len(row)} fields, the header has {len(names)}")
            for k, cell in enumerate(row):
                lists[k].append(cell if cell != "" else None)
    cells: Dict[str, Any] = {}
    for name, values in zip(names, lists):
        if name in _FLAGS:
            cells[name] = [None if v is None else v == "true" for v in values]
        elif name in _TEXTS:
            cells[name] = values
        else:
            cells[name] = np.array([np.nan if v is None else float(v) for v in values], dtype=np.float64)
    return names, cells


def _columns(names: List[str], cells: Dict[str, Any]) -> Tuple[Dict[str, Any], List[str]]:
    """The columns as :class:`SweepTable` holds them, and the reasons."""
    columns: Dict[str, Any] = {}
    reasons: List[str] = []
    for name in names:
        values = cells[name]
        if name in _FLAGS:
            columns[name] = np.array([bool(v) for v in values], dtype=bool)
        elif name == "reason":
            codes: Dict[str, int] = {}
            for r in values:
                if r is not None and r not in codes:
                    codes[r] = len(codes)
            reasons = list(codes)
            columns[name] = np.array([-1 if r is None else codes[r] for r in values], dtype=np.int32)
        elif name == "rower_motion":
            # The same on every row: one string, as rowdyn.sweep gives it.
            columns[name] = values[0] if len(values) else ""
        else:
            columns[name] = np.asarray(values, dtype=np.float64)
    return columns, reasons


def _counts(columns: Dict[str, Any]) -> Dict[str, Any]:
    """What a CSV tells of its sweep: rows, feasible rows, energy-creating rows."""
    feasible = columns["feasible"]
    counts: Dict[str, Any] = {"configurations": int(len(feasible)), "feasible": int(feasible.sum())}
    if "creates_energy" in columns:
        counts["energy_creating"] = int(columns["creates_energy"].sum())
    return counts
