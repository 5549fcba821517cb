"""rowdyn.calibrate: the CLI's `calibrate --json` to the last bit."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import rowdyn
from conftest import FIXTURES, cli_json, untimed

OUTING = FIXTURES / "sessions/lw2x_outing/lw2x_outing.ron"


@pytest.mark.parametrize("objective", ["balanced", "thesis", "lsq"])
def test_one_session_with_bootstrap_equals_the_cli(double: Path, objective: str) -> None:
    c = rowdyn.calibrate([rowdyn.Session.load(double)], objective=objective, bootstrap=40, seed=7)
    expected = cli_json(["calibrate", double, "--objective", objective, "--bootstrap", "40", "--seed", "7"])
    assert untimed(c.to_dict()) == untimed(expected)
    assert c.bootstrap.seconds > 0
    assert c.objective_name == objective
    assert all(r.gain_ci is not None for r in c.rowers)


def test_the_twin_sensor_error_is_found(double: Path) -> None:
    c = rowdyn.calibrate(rowdyn.Session.load(double), bootstrap=0)
    truth = rowdyn.synth(FIXTURES / "twins/lw2x_32.ron")[1]
    assert np.allclose(c.gains, truth.foot_gain, atol=0.01)
    assert np.allclose(c.offsets_n, truth.foot_offset_n, atol=2.0)
    assert c.rmse_mps2_after < c.rmse_mps2_before
    assert "seat 1" in repr(c)


def test_several_sessions_jointly_equal_the_cli(double: Path) -> None:
    sessions = [rowdyn.Session.load(double), rowdyn.Session.load(OUTING)]
    c = rowdyn.calibrate(sessions, bootstrap=0)
    assert untimed(c.to_dict()) == untimed(cli_json(["calibrate", double, OUTING, "--bootstrap", "0"]))
    assert [s.name for s in c.sessions] == ["lw2x_32", "lw2x_outing"]


def test_smart_compensation_and_the_modelled_variant_equal_the_cli(double: Path) -> None:
    s = rowdyn.Session.load(double)
    c = rowdyn.calibrate([s], bootstrap=0, smart_compensation=True, variant="modelled")
    assert untimed(c.to_dict()) == untimed(cli_json(["calibrate", double, "--bootstrap", "0", "--smart-compensation", "--variant", "modelled"]))
    assert c.correction_profile == "Descending"


def test_bad_arguments(double: Path) -> None:
    s = rowdyn.Session.load(double)
    with pytest.raises(ValueError, match="possible values: balanced, thesis, lsq"):
        rowdyn.calibrate([s], objective="best")
    with pytest.raises(ValueError, match="at least one session"):
        rowdyn.calibrate([])
