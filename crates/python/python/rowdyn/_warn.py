"""The notes that qualify a number, as Python warnings: what the command
line prints as ``note:`` or ``warning:`` beside a result (a method worse
than a constant, a blade that does not slip by the fitted law, a speed or
another value assumed, a rigging gain the speed's band cannot resolve, …)
goes through :func:`warnings.warn` with the category :class:`RowdynWarning`,
so a notebook shows it under the cell and ``warnings.simplefilter("error",
rowdyn.RowdynWarning)`` makes it an exception. The result itself still
carries every note in its JSON."""

from __future__ import annotations

import warnings
from typing import Any, Iterable, List, Mapping


class RowdynWarning(UserWarning):
    """A note of rowdyn that qualifies a number it returned (the command
    line's ``note:``/``warning:`` lines)."""


def emit(notes: Iterable[str], stacklevel: int = 3) -> None:
    """Warns once per distinct note, in order."""
    seen = set()
    for note in notes:
        if note and note not in seen:
            seen.add(note)
            warnings.warn(note, RowdynWarning, stacklevel=stacklevel)


def _skill_notes(methods: Mapping[str, Any], what: str) -> List[str]:
    notes = []
    for name, result in methods.items():
        skill = result.get("skill") if isinstance(result, Mapping) else None
        if isinstance(skill, (int, float)) and skill < 0:
            notes.append(f"{what} {name}: skill {skill:.2f}, worse than a constant")
    return notes


def assumed_note(assumed: Iterable[Mapping[str, Any]]) -> List[str]:
    """One note naming every assumed value (``assumed`` of the JSON)."""
    fields = [f"{a.get('field')} = {a.get('value')}" for a in assumed]
    if not fields:
        return []
    return [f"{len(fields)} values assumed, not in the files (see .assumed; give them in the manifest): {'; '.join(fields)}"]


def analysis_notes(data: Mapping[str, Any]) -> List[str]:
    """The notes of ``rowdyn analyze --json`` that qualify its numbers."""
    notes: List[str] = list(data.get("notes") or [])
    notes += _skill_notes(data.get("boat_accel") or {}, "boat acceleration")
    blade = data.get("blade") or {}
    notes += [f"blade fit: {w}" for w in blade.get("warnings") or []]
    notes += assumed_note(data.get("assumed") or [])
    return notes


def segments_notes(data: Mapping[str, Any]) -> List[str]:
    """The notes of ``rowdyn analyze --segments --json``."""
    return list(data.get("notes") or []) + analysis_notes(data.get("longest") or {})


def calibration_notes(data: Mapping[str, Any]) -> List[str]:
    """The notes of ``rowdyn calibrate --json``."""
    notes: List[str] = list(data.get("notes") or []) + list(data.get("warnings") or [])
    if data.get("on_bounds"):
        notes.append(f"on a bound: {', '.join(map(str, data['on_bounds']))} — the data do not pin these down")
    return notes


def sweep_notes(summary: Mapping[str, Any]) -> List[str]:
    """The notes of ``rowdyn sweep --json`` that qualify its numbers."""
    notes: List[str] = list(summary.get("notes") or [])
    creating = summary.get("energy_creating") or 0
    if creating:
        notes.append(
            f"{creating} of {summary.get('feasible')} feasible configurations create energy (column creates_energy): "
            "their speed is not paid for by an energy balance"
        )
    band = summary.get("speed_band")
    if band and band.get("skipped"):
        notes.append(f"no band for the changes: {band['skipped']}")
    for key in ("best", "refined"):
        best = summary.get(key) or {}
        if best.get("resolved") is False:
            notes.append(f"{key}: the change's band over the mean speed's band spans zero — not resolved")
    return notes
