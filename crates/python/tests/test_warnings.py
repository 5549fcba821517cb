"""Every note that qualifies a number is a RowdynWarning (a UserWarning),
so a notebook shows it under the cell; the result still carries it."""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest

import rowdyn
from conftest import FIXTURES

TRACE = FIXTURES / "sessions/m1x_24_real/m1x_24_real.txt"


def test_the_category_is_a_user_warning() -> None:
    assert issubclass(rowdyn.RowdynWarning, UserWarning)


def test_a_blade_that_does_not_slip_by_the_law_warns(double: Path) -> None:
    # The README: `analyze` on lw2x_32 ends with the warning that its blades do not slip by Pope's law.
    with pytest.warns(rowdyn.RowdynWarning, match="blade fit") as caught:
        a = rowdyn.Session.load(double).analyze()
    assert any(w in str(c.message) for c in caught for w in a.blade.warnings)


def test_a_method_worse_than_a_constant_warns(double: Path) -> None:
    with pytest.warns(rowdyn.RowdynWarning, match="worse than a constant"):
        a = rowdyn.Session.load(double).analyze()
    assert min(m["skill"] for m in a.boat_accel.values() if m.get("skill") is not None) < 0


def test_assumed_values_and_an_estimated_speed_warn() -> None:
    s = rowdyn.Session.load(TRACE)
    assert s.assumed and {"field", "value", "why"} <= set(s.assumed[0])
    with pytest.warns(rowdyn.RowdynWarning) as caught:
        a = s.analyze()
    messages = [str(c.message) for c in caught]
    assert any("values assumed" in m for m in messages), messages
    assert a.assumed == s.assumed
    for note in a.notes:
        assert note in messages


def test_a_sweep_whose_gain_the_band_cannot_resolve_warns() -> None:
    s = rowdyn.Session.load(TRACE)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        t = rowdyn.sweep(s, grid={"r1_inboard": [0.0, 0.02]}, threads=2)
    messages = [str(c.message) for c in caught if issubclass(c.category, rowdyn.RowdynWarning)]
    for note in t.summary.notes:
        assert note in messages
    if t.best and t.summary.best.get("resolved") is False:
        assert any("not resolved" in m for m in messages)


def test_warnings_can_be_made_errors(double: Path) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error", rowdyn.RowdynWarning)
        with pytest.raises(rowdyn.RowdynWarning):
            rowdyn.Session.load(double).analyze()


def test_a_clean_session_does_not_warn() -> None:
    blade = FIXTURES / "sessions/lw2x_32_blade/lw2x_32_blade.ron"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        rowdyn.Session.load(blade).coach()
    assert not [c for c in caught if issubclass(c.category, rowdyn.RowdynWarning)]
