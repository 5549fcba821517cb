"""Bad input: the exception Python raises names what the command line names,
with the same message (the CLI prints it after `error: `), and its type says
whether a file could not be read (OSError) or the data is wrong (ValueError)."""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Callable, List, Tuple, Type

import pytest

import rowdyn
from conftest import FIXTURES, cli_error

DOUBLE_DIR = FIXTURES / "sessions/lw2x_32"


def copy_double(tmp_path: Path, edit_csv: Callable[[List[str]], List[str]] = lambda rows: rows, edit_ron: Callable[[str], str] = lambda t: t) -> Path:
    """The double's session in `tmp_path`, its CSV rows and manifest edited."""
    rows = (DOUBLE_DIR / "lw2x_32.csv").read_text().splitlines()
    (tmp_path / "lw2x_32.csv").write_text("\n".join(edit_csv(rows)) + "\n")
    manifest = tmp_path / "lw2x_32.ron"
    manifest.write_text(edit_ron((DOUBLE_DIR / "lw2x_32.ron").read_text()))
    return manifest


def set_cell(rows: List[str], line: int, column: int, value: str) -> List[str]:
    cells = rows[line - 1].split(",")
    cells[column - 1] = value
    rows[line - 1] = ",".join(cells)
    return rows


def bad_sessions(tmp_path: Path) -> List[Tuple[str, Path, Type[Exception], str]]:
    """(case, manifest, exception, a word the message must contain)."""
    cases = []

    def case(name: str, exc: Type[Exception], word: str, **edits) -> None:  # type: ignore[no-untyped-def]
        folder = tmp_path / name
        folder.mkdir()
        cases.append((name, copy_double(folder, **edits), exc, word))

    case("not_a_number", ValueError, ":120:", edit_csv=lambda r: set_cell(r, 120, 5, "abc"))
    case("no_boat_accel", ValueError, "boat_accel", edit_csv=lambda r: [",".join(c for k, c in enumerate(l.split(",")) if k != 1) for l in r])
    case("ragged_row", ValueError, "lw2x_32.csv:300:20", edit_csv=lambda r: r[:299] + [r[299] + ",9"] + r[300:])
    case("too_few_strokes", ValueError, "strokes", edit_csv=lambda r: r[:60])
    case("manifest_syntax", ValueError, "lw2x_32.ron:4:", edit_ron=lambda t: t.replace('name: "lw2x_32",', 'name: lw2x_32",'))
    case("negative_mass", ValueError, "mass_kg", edit_ron=lambda t: t.replace("mass_kg: 59.0", "mass_kg: -59.0", 1))
    case("unknown_field", ValueError, "colour", edit_ron=lambda t: t.replace('name: "lw2x_32",', 'name: "lw2x_32", colour: 3,'))
    case("missing_data_file", FileNotFoundError, "nowhere.csv", edit_ron=lambda t: t.replace('data: "lw2x_32.csv"', 'data: "nowhere.csv"'))
    return cases


def test_every_bad_session_raises_the_cli_message(tmp_path: Path) -> None:
    for name, manifest, exc, word in bad_sessions(tmp_path):
        expected = cli_error(["analyze", manifest])
        with pytest.raises(Exception) as caught:
            rowdyn.Session.load(manifest).analyze()
        assert type(caught.value) is exc, f"{name}: {type(caught.value).__name__}: {caught.value}"
        assert str(caught.value) == expected, name
        assert word in expected, f"{name}: {expected}"
        assert "panicked" not in expected


def test_a_missing_session_is_file_not_found_with_the_path() -> None:
    path = "no/such/session.ron"
    expected = cli_error(["analyze", path])
    with pytest.raises(FileNotFoundError) as caught:
        rowdyn.Session.load(path)
    assert str(caught.value) == expected
    assert path in str(caught.value) and caught.value.errno == 2


def test_a_folder_as_session_is_an_os_error(tmp_path: Path) -> None:
    expected = cli_error(["analyze", tmp_path])
    with pytest.raises(OSError) as caught:
        rowdyn.Session.load(tmp_path)
    assert str(caught.value) == expected


def test_calibrating_different_crews_is_a_value_error_naming_them() -> None:
    double, quad = FIXTURES / "sessions/lw2x_32/lw2x_32.ron", FIXTURES / "sessions/w4x_34/w4x_34.ron"
    expected = cli_error(["calibrate", "--bootstrap", "0", double, quad])
    with pytest.raises(ValueError) as caught:
        rowdyn.calibrate([rowdyn.Session.load(double), rowdyn.Session.load(quad)], bootstrap=0)
    assert str(caught.value) == expected
    assert "seat" in expected or "rowers" in expected


def test_calibrating_a_crew_without_foot_forces_is_a_value_error() -> None:
    gates = FIXTURES / "sessions/m8+_36_gates/m8__36_powerline.ron"
    expected = cli_error(["calibrate", "--bootstrap", "0", gates])
    with pytest.raises(ValueError) as caught:
        rowdyn.calibrate([rowdyn.Session.load(gates)], bootstrap=0)
    assert str(caught.value) == expected


@pytest.mark.parametrize(
    "grid, word",
    [
        ("Axis(rower: 3, param: Inboard, values: [0.0])", "unknown rower 3"),
        ("Axis(rower: 1, param: Inboard, from: 0.0, to: 0.1, steps: 0)", "steps = 0"),
        ("Axis(rower: 1, param: Inboard, from: 0.1, to: 0.0, steps: 3)", "larger than to"),
        ("Axis(rower: 1, param: Inboard, values: [0.0]), Axis(rower: 1, param: Inboard, values: [0.1])", "twice"),
        ("Axis(rower: 1, param: Gearing, values: [0.0])", "Gearing"),
    ],
)
def test_bad_sweep_files_raise_the_cli_message(tmp_path: Path, grid: str, word: str) -> None:
    path = tmp_path / "bad.ron"
    path.write_text(f'Sweep(session: "{DOUBLE_DIR / "lw2x_32.ron"}", calibrate: true,\n grid: [{grid}], mode: ForceConstrained)\n')
    expected = cli_error(["sweep", path, "--out", tmp_path / "out.csv"])
    with pytest.raises(ValueError) as caught:
        rowdyn.sweep(path)
    assert str(caught.value) == expected
    assert word in expected


def test_a_sweep_of_a_missing_session_is_file_not_found(tmp_path: Path) -> None:
    path = tmp_path / "lost.ron"
    path.write_text('Sweep(session: "gone/x.ron", grid: [Axis(rower: 1, param: Inboard, values: [0.0])])\n')
    expected = cli_error(["sweep", path, "--out", tmp_path / "out.csv"])
    with pytest.raises(FileNotFoundError) as caught:
        rowdyn.sweep(path)
    assert str(caught.value) == expected and "gone/x.ron" in expected


def test_a_missing_twin_and_a_bad_twin(tmp_path: Path) -> None:
    expected = cli_error(["synth", "no/twin.ron", "--out", tmp_path / "a"])
    with pytest.raises(FileNotFoundError) as caught:
        rowdyn.synth("no/twin.ron", out=tmp_path / "b")
    assert str(caught.value) == expected
    bad = tmp_path / "bad_twin.ron"
    bad.write_text((FIXTURES / "twins/m1x_30.ron").read_text().replace("rate_spm: 30.0", "rate_spm: -30.0"))
    expected = cli_error(["synth", bad, "--out", tmp_path / "c"])
    with pytest.raises(ValueError) as caught:
        rowdyn.synth(bad, out=tmp_path / "d")
    assert str(caught.value) == expected
