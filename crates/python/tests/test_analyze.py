"""Session.analyze: the CLI's JSON to the last bit, and the averaged curves
against the figures ``rowdyn analyze --plots`` draws."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np
import pytest

import rowdyn
from conftest import FIXTURES, SESSIONS, cli_json, ids, run_cli

METHODS = ("forces", "system", "handle", "seat", "crew", "kinematic")


@pytest.mark.parametrize("variant", ["measured", "modelled"])
@pytest.mark.parametrize("path", SESSIONS, ids=ids(SESSIONS))
def test_every_number_equals_the_cli_json(path: Path, variant: str) -> None:
    a = rowdyn.Session.load(path).analyze(variant=variant)
    expected = cli_json(["analyze", path, "--variant", variant])
    assert a.to_dict() == expected
    # …and the same numbers as attributes.
    assert a.strokes.rate_spm == expected["strokes"]["rate_spm"]
    assert a.boat_accel.m_sys.rmse_mps2 == expected["boat_accel"]["m_sys"]["rmse_mps2"]
    assert a.rower_motion.handle.return_error_m == expected["rower_motion"]["handle"]["return_error_m"]
    assert a.mean_speed_mps == expected["mean_speed_mps"]
    assert a.handle_work_j == expected["handle_work_j"]
    assert set(a.keys()) == set(expected)


def test_session_properties(double: Path) -> None:
    s = rowdyn.Session.load(double)
    assert s.name == "lw2x_32"
    assert s.sample_rate_hz == 50.0
    assert [r.seat for r in s.crew.rowers] == [1, 2]
    assert s.crew.boat["class"]["rowers"] == 2
    assert s.rows == len(s.time_s) > 1000
    assert "r1_port_angle" in s.channels and "boat_accel" in s.channels
    angle = s.channel("r1_port_angle")
    assert angle.shape == s.time_s.shape and np.all(np.abs(angle) < 2.0)  # radians, not degrees
    with pytest.raises(KeyError, match="no `r9_port_angle` channel"):
        s.channel("r9_port_angle")
    assert "lw2x_32" in repr(s)


@pytest.mark.parametrize("path", SESSIONS, ids=ids(SESSIONS))
def test_every_curve_has_the_stroke_length(path: Path) -> None:
    s = rowdyn.Session.load(path)
    a = s.analyze()
    m = a.strokes.samples
    n = len(s.crew.rowers)
    assert a.time_s.shape == (m,) and a.time_closed_s.shape == (m + 1,)
    assert a.time_s[0] == 0.0 and math.isclose(a.time_closed_s[-1], a.strokes.period_s, rel_tol=1e-12)
    assert list(a.seats) == [r.seat for r in s.crew.rowers]
    for name in (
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
    ):
        assert getattr(a, name).shape == (n, m), name
    for name in ("angle_rad", "gate_force_n", "handle_force_n", "blade_force_n", "handle_power_w"):
        assert np.all(np.isfinite(getattr(a, name))), name
    assert a.boat_accel_measured_mps2.shape == (m,)
    assert a.boat_speed_mps.shape == (m,) and a.drag_n.shape == (m,)
    for method, result in a.boat_accel.items():
        series = a.boat_accel_modelled_mps2[method]
        assert (series is None) == (result["rmse_mps2"] is None), method
        if series is not None:
            assert series.shape == (m,)
            rmse = float(np.sqrt(np.mean((series - a.boat_accel_measured_mps2) ** 2)))
            assert math.isclose(rmse, result["rmse_mps2"], rel_tol=1e-9), method
    for method in METHODS:
        p = a.rower_position_m[method]
        assert (p is None) == (a.rower_motion[method]["return_error_m"] is None), method
        if p is not None:
            assert p.shape == (n, m + 1)
            # The return error is where the closed stroke ends.
            assert np.allclose(p[:, -1] - p[:, 0], a.rower_motion[method]["return_error_m"], atol=1e-12), method
            assert a.m_sys_accel_by_motion_mps2[method].shape == (m,)
    if a.boat_speed_modelled_mps is not None:
        assert a.boat_speed_modelled_mps.shape == (m + 1,)
        assert math.isclose(float(np.mean(a.boat_speed_modelled_mps[:m])), a.modelled_mean_speed_mps, rel_tol=1e-9)
    assert math.isclose(float(np.mean(a.boat_speed_mps)), a.mean_speed_mps, rel_tol=1e-9)
    # Handle work is the integral of the power over the stroke (periodic trapezoid = rectangle sum).
    dt = a.time_s[1]
    assert np.allclose(a.handle_power_w.sum(axis=1) * dt, a.handle_work_j, rtol=1e-9)


def test_gate_only_crew_has_nan_rows_and_no_foot_methods() -> None:
    a = rowdyn.Session.load(FIXTURES / "sessions/m8+_36_gates/m8__36_powerline.ron").analyze()
    assert np.all(np.isnan(a.foot_force_n)) and np.all(np.isnan(a.seat_position_m))
    assert a.boat_accel_modelled_mps2["f_foots"] is None
    assert a.rower_position_m["forces"] is None and a.rower_position_m["handle"].shape[0] == 8
    assert a.boat_accel.m_sys.rower_motion == "handle"


def test_a_calibration_applies_as_the_correction(double: Path) -> None:
    s = rowdyn.Session.load(double)
    c = rowdyn.calibrate([s], bootstrap=0)
    before, after = s.analyze(), s.analyze(correction=c)
    assert after.boat_accel.f_foots.rmse_mps2 < before.boat_accel.f_foots.rmse_mps2
    assert max(map(abs, after.rower_motion.forces.return_error_m)) < 0.05
    # The same as the correction given by seat.
    by_seat = s.analyze(correction={seat: (g, o) for seat, g, o in c.correction})
    assert by_seat.to_dict() == after.to_dict()
    with pytest.raises(ValueError, match="rower 2"):
        s.analyze(correction={1: (1.0, 0.0)})


def test_bad_arguments_are_value_errors(double: Path) -> None:
    s = rowdyn.Session.load(double)
    with pytest.raises(ValueError, match="possible values: measured, modelled"):
        s.analyze(variant="guessed")


# --- the figures' series -------------------------------------------------

# The chart geometry of crates/cli/src/report/svg.rs.
WIDTH, HEIGHT, LEFT, RIGHT, TOP, BOTTOM = 720.0, 420.0, 72.0, 20.0, 44.0, 58.0
Series = Tuple[np.ndarray, np.ndarray, Optional[np.ndarray]]  # x, y (lower), upper for bands


def bounds(series: Sequence[Series]) -> Tuple[float, float, float, float]:
    """Chart::bounds: the data range over every series, y padded by 5 %."""
    xs = np.concatenate([s[0] for s in series])
    ys = np.concatenate([s[1] for s in series] + [s[2] for s in series if s[2] is not None])
    xs, ys = xs[np.isfinite(xs)], ys[np.isfinite(ys)]
    x0, x1 = (xs.min(), xs.max()) if xs.size else (0.0, 1.0)
    y0, y1 = (ys.min(), ys.max()) if ys.size else (0.0, 1.0)
    if x1 <= x0:
        x1 = x0 + 1.0
    if y1 <= y0:
        y0, y1 = y0 - 1.0, y1 + 1.0
    pad = 0.05 * (y1 - y0)
    return x0, x1, y0 - pad, y1 + pad


def pixels(s: Series, b: Tuple[float, float, float, float]) -> np.ndarray:
    x0, x1, y0, y1 = b
    x, y = s[0], s[1]
    keep = np.isfinite(x) & np.isfinite(y)
    pw, ph = WIDTH - LEFT - RIGHT, HEIGHT - TOP - BOTTOM
    return np.column_stack([LEFT + (x[keep] - x0) / (x1 - x0) * pw, TOP + (1.0 - (y[keep] - y0) / (y1 - y0)) * ph])


def svg_paths(svg: str) -> Dict[str, np.ndarray]:
    """Every line series of an SVG figure: id → its points (px)."""
    out = {}
    for m in re.finditer(r'<path id="([^"]+)" class="series line" d="([^"]*)"', svg):
        points = re.findall(r"[ML](-?[\d.]+),(-?[\d.]+)", m.group(2))
        out[m.group(1)] = np.array(points, dtype=float).reshape(-1, 2)
    return out


def expected_figures(a: rowdyn.Analysis) -> Dict[str, Tuple[List[Series], Dict[str, Series]]]:
    """The series figures.rs draws, from the Python curves: per figure, every
    series (for the bounds) and the line series by id."""
    t, t1 = a.time_s, a.time_closed_s
    figures: Dict[str, Tuple[List[Series], Dict[str, Series]]] = {}

    def figure(name: str) -> Tuple[List[Series], Dict[str, Series]]:
        return figures.setdefault(name, ([], {}))

    for i, seat in enumerate(a.seats):
        for name, mean, sd, scale in (
            ("gate-force", a.gate_force_n[i], a.gate_force_sd_n[i], 1.0),
            ("gate-angle", a.angle_rad[i], a.angle_sd_rad[i], 180.0 / math.pi),
        ):
            every, lines = figure(name)
            every.append((t, (mean - sd) * scale, (mean + sd) * scale))
            line = (t, mean * scale, None)
            every.append(line)
            lines[f"{name}-r{seat}"] = line
    # Force against displacement: the seat method's positions, else the handle method's.
    source = a.rower_position_m["seat"] if a.rower_position_m["seat"] is not None else a.rower_position_m["handle"]
    if source is not None:
        every, lines = figure("force-displacement")
        for i, seat in enumerate(a.seats):
            u = source[i, : len(t)]
            if not np.all(np.isnan(a.foot_force_n[i])):
                line = (u, a.foot_force_n[i], None)
                every.append(line)
                lines[f"force-displacement-r{seat}-foot"] = line
            line = (u, a.handle_force_n[i], None)
            every.append(line)
            lines[f"force-displacement-r{seat}-handle"] = line
    every, lines = figure("boat-accel")
    lines["boat-accel-measured"] = (t, a.boat_accel_measured_mps2, None)
    for method, key in (("f_foots", "f-foots"), ("m_sys", "m-sys"), ("m_sys_kinematic", "m-sys-kinematic")):
        series = a.boat_accel_modelled_mps2[method]
        if series is not None:
            lines[f"boat-accel-{key}"] = (t, series, None)
    every.extend(lines.values())
    for i, seat in enumerate(a.seats):
        every, lines = figure(f"rower-motion-r{seat}")
        for method in METHODS:
            p = a.rower_position_m[method]
            if p is not None:
                lines[f"rower-motion-r{seat}-{method}"] = (t1, p[i], None)
        handle = a.handle_position_m[i] - a.handle_position_m[i][0]
        lines[f"rower-motion-r{seat}-handle-path"] = (t1, np.append(handle, 0.0), None)
        every.extend(lines.values())
    every, lines = figure("boat-speed")
    lines["boat-speed-measured"] = (t, a.boat_speed_mps, None)
    if a.boat_speed_modelled_mps is not None:
        lines["boat-speed-m-sys"] = (t1, a.boat_speed_modelled_mps, None)
    every.extend(lines.values())
    return figures


@pytest.mark.parametrize(
    "path",
    [FIXTURES / "sessions/lw2x_32/lw2x_32.ron", FIXTURES / "sessions/m2-_36/m2__36.ron", FIXTURES / "sessions/m8+_36_gates/m8__36_powerline.ron"],
    ids=["double", "pair", "eight-gates-only"],
)
def test_curves_match_the_figures_series(path: Path, tmp_path: Path) -> None:
    run_cli(["analyze", path, "--plots", tmp_path])
    a = rowdyn.Session.load(path).analyze()
    checked = 0
    for name, (every, lines) in expected_figures(a).items():
        svg = (tmp_path / f"{name}.svg").read_text()
        drawn = svg_paths(svg)
        b = bounds(every)
        for series_id, series in lines.items():
            assert series_id in drawn, f"{name}: no series {series_id} in the figure (it has {sorted(drawn)})"
            want = pixels(series, b)
            got = drawn[series_id]
            assert got.shape == want.shape, f"{series_id}: {got.shape} points drawn, {want.shape} from Python"
            # The SVG rounds to 0.1 px.
            worst = float(np.max(np.abs(got - want)))
            assert worst <= 0.0501, f"{series_id}: {worst:.3f} px off"
            checked += 1
        # Nothing drawn that Python does not have (bands are checked through the bounds).
        assert set(drawn) <= set(lines), f"{name}: drawn but not in Python: {set(drawn) - set(lines)}"
    assert checked >= 10


def test_the_coachs_table_with_its_threshold(double: Path) -> None:
    s = rowdyn.Session.load(double)
    a = s.analyze()
    assert a.coach.slip_threshold_n == 100.0 and a.coach.slip_threshold_source == "sculling default"
    assert [seat.seat for seat in a.coach.seats] == [1, 2]
    higher = s.analyze(slip_threshold_n=250.0)
    assert higher.coach.slip_threshold_source == "set"
    assert higher.coach.seats[0].catch_slip_rad.mean > a.coach.seats[0].catch_slip_rad.mean
    assert higher.to_dict()["coach"] == cli_json(["analyze", double, "--slip-threshold-n", "250"])["coach"]
    table = s.coach(slip_threshold_n=250.0)
    assert len(table.strokes) == a.strokes.kept
    assert table.seats == higher.to_dict()["coach"]["seats"]
    with pytest.raises(Exception, match="slip_threshold_n"):
        s.coach(slip_threshold_n=-1.0)


@pytest.mark.parametrize("path", SESSIONS, ids=ids(SESSIONS))
def test_the_summary_is_what_the_cli_prints(path: Path) -> None:
    a = rowdyn.Session.load(path).analyze()
    printed = run_cli(["analyze", path]).stdout
    assert a.summary() == printed.rstrip("\n")
    assert str(a) == a.summary() and "strokes:" in a.summary()
