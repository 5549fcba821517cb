"""The command line's plausibility screen, bad-data policy, data reports and
whole PowerLine exports, from Python: every case of
crates/cli/tests/when_things_go_wrong.rs and crates/cli/tests/export.rs that
a Python call can reach raises the same exception type with the CLI's
message, or returns the CLI's JSON."""

from __future__ import annotations

from pathlib import Path
from typing import Callable, List

import pytest

import rowdyn
from conftest import FIXTURES, cli_error, cli_json, untimed

DOUBLE_DIR = FIXTURES / "sessions/lw2x_32"
EXPORT = FIXTURES / "sessions/m2-_pieces/m2__pieces_export.csv"
EXPORT_MANIFEST = FIXTURES / "sessions/m2-_pieces/m2__pieces_export.ron"


class Case:
    """The double's session, its CSV cells and manifest edited (the CLI
    tests' `Case`): data row `k` is CSV line `k + 2`."""

    def __init__(self, folder: Path) -> None:
        folder.mkdir(parents=True, exist_ok=True)
        self.dir = folder
        lines = (DOUBLE_DIR / "lw2x_32.csv").read_text().splitlines()
        self.header = lines[0].split(",")
        self.rows: List[List[str]] = [line.split(",") for line in lines[1:]]
        self.manifest = (DOUBLE_DIR / "lw2x_32.ron").read_text()

    def column(self, name: str) -> int:
        return self.header.index(name)

    def set(self, name: str, f: Callable[[int, str], str]) -> "Case":
        c = self.column(name)
        for k, row in enumerate(self.rows):
            row[c] = f(k, row[c])
        return self

    def manifest_edit(self, old: str, new: str) -> "Case":
        assert old in self.manifest, old
        self.manifest = self.manifest.replace(old, new, 1)
        return self

    def write(self) -> Path:
        text = ",".join(self.header) + "\n" + "".join(",".join(r) + "\n" for r in self.rows)
        (self.dir / "lw2x_32.csv").write_text(text)
        path = self.dir / "lw2x_32.ron"
        path.write_text(self.manifest)
        return path


def same_error(manifest: Path, cli_args: List[str], call: Callable[[], object], exc: type = ValueError) -> str:
    """`call()` raises `exc` with the message `rowdyn CLI_ARGS MANIFEST` prints."""
    expected = cli_error([*cli_args, manifest])
    with pytest.raises(Exception) as caught:
        call()
    assert type(caught.value) is exc, f"{type(caught.value).__name__}: {caught.value}"
    assert str(caught.value) == expected
    assert "panicked" not in expected
    return expected


@pytest.mark.parametrize("glitch", ["3.4e38", "1e300"])
def test_a_glitched_cell_is_named_with_its_line_column_and_limit(tmp_path: Path, glitch: str) -> None:
    case = Case(tmp_path)
    case.set("r1_port_gate_fx", lambda k, v: glitch if k == 500 else v)
    manifest = case.write()
    line = f"lw2x_32.csv:502:{case.column('r1_port_gate_fx') + 1}"
    message = same_error(manifest, ["analyze"], lambda: rowdyn.Session.load(manifest))
    for part in (line, "`r1_port_gate_fx`", "±5000 N", "limits.force_n", "bad_data: DropStrokes"):
        assert part in message, part
    same_error(manifest, ["calibrate", "--objective", "lsq", "--bootstrap", "0"], lambda: rowdyn.Session.load(manifest))


def test_a_glitch_under_drop_bad_strokes_is_a_counted_exclusion(tmp_path: Path) -> None:
    case = Case(tmp_path)
    case.set("r1_port_gate_fx", lambda k, v: "3.4e38" if k == 500 else v)
    manifest = case.write()
    a = rowdyn.Session.load(manifest, drop_bad_strokes=True).analyze()
    assert a.to_dict() == cli_json(["analyze", "--drop-bad-strokes", manifest])
    assert a.data.implausible_samples == 1
    assert a.data.dropped_strokes_by_reason["an implausible value in `r1_port_gate_fx`"] == 1
    # The same through the manifest, and calibrate's per-session data.
    case.manifest_edit("    rowers:", "    bad_data: DropStrokes,\n    rowers:")
    manifest = case.write()
    s = rowdyn.Session.load(manifest)
    c = rowdyn.calibrate([s], bootstrap=0)
    assert untimed(c.to_dict()) == untimed(cli_json(["calibrate", "--bootstrap", "0", manifest]))
    assert c.data[0]["implausible_samples"] == 1 and c.data[0]["session"] == s.name


def test_a_hole_in_the_time_axis_is_an_error_or_drops_the_strokes_across_it(tmp_path: Path) -> None:
    case = Case(tmp_path)
    del case.rows[1000:1100]
    manifest = case.write()
    message = same_error(manifest, ["analyze"], lambda: rowdyn.Session.load(manifest))
    for part in ("lw2x_32.csv:1002:1", "a hole in the time axis", "19.98 to 22 s", "100 samples missing"):
        assert part in message, part
    a = rowdyn.Session.load(manifest, drop_bad_strokes=True).analyze()
    assert a.to_dict() == cli_json(["analyze", "--drop-bad-strokes", manifest])
    assert a.data.time_axis_breaks == 1


@pytest.mark.parametrize(
    "name, edit, parts",
    [
        ("rate", lambda k, _: f"{k * 0.01:.3f}", ["shows 100 Hz", "sample_rate_hz says 50 Hz"]),
        ("ms", lambda k, _: f"{k * 20}", ["looks like milliseconds", "0.05 Hz"]),
    ],
)
def test_a_time_column_that_disagrees_is_named(tmp_path: Path, name: str, edit: Callable[[int, str], str], parts: List[str]) -> None:
    manifest = Case(tmp_path / name).set("time", edit).write()
    message = same_error(manifest, ["analyze"], lambda: rowdyn.Session.load(manifest))
    assert all(p in message for p in parts), message


def noise(k: int) -> float:
    """The CLI test's σ ≈ 1° pseudo-noise in degrees (same bits)."""
    mask = (1 << 64) - 1
    x = ((k * 0x9E3779B97F4A7C15) & mask) ^ 0x5DEECE66
    u = (((x * 0xBF58476D1CE4E5B9) & mask) >> 11) / float(1 << 53)
    return (u - 0.5) * 3.46


def test_an_angle_of_pure_noise_finds_no_strokes(tmp_path: Path) -> None:
    case = Case(tmp_path)
    # Each angle its own noise (as the CLI test): one noise in four columns
    # is a duplicated channel, a sensor fault named before stroke detection.
    for i, name in enumerate(("r1_port_angle", "r1_stbd_angle", "r2_port_angle", "r2_stbd_angle")):
        case.set(name, lambda k, _, i=i: f"{noise(k + 100_003 * i):.3f}")
    manifest = case.write()
    s = rowdyn.Session.load(manifest)
    message = same_error(manifest, ["analyze"], s.analyze)
    assert "no strokes found in `r2_port_angle`: angle range" in message and "20°" in message
    same_error(manifest, ["calibrate"], lambda: rowdyn.calibrate([s]))


@pytest.mark.parametrize(
    "old, new, parts",
    [
        ("angle: Deg", "angle: Rad", ["`r1_port_angle`", "angle: Deg", "±120 °"]),
        ("mass_kg: 59.0,", "mass_kg: 59000.0,", ["rower 1 (bow)", "`mass_kg` = 59000", "grams"]),
        ("v_avg:", "arms_m: 100.0, v_avg:", ["`arms_m` = 100", "crew_limits.arms_m", "centimetres"]),
    ],
    ids=["radians", "grams", "arms"],
)
def test_impossible_crew_constants_and_units_are_named(tmp_path: Path, old: str, new: str, parts: List[str]) -> None:
    manifest = Case(tmp_path).manifest_edit(old, new).write()
    message = same_error(manifest, ["analyze"], lambda: rowdyn.Session.load(manifest).analyze())
    assert all(p in message for p in parts), message


def test_a_coxed_class_without_a_cox_is_named(tmp_path: Path) -> None:
    case = Case(tmp_path).manifest_edit('class: "2x"', 'class: "2+"').manifest_edit("Rower(seat: 2,", "Rower(seat: 2, side: Port,")
    manifest = case.write()
    message = same_error(manifest, ["analyze"], lambda: rowdyn.Session.load(manifest))
    assert "`cox_kg` = missing" in message and "carries a cox" in message


def test_filled_gaps_are_reported_in_every_output(tmp_path: Path) -> None:
    case = Case(tmp_path)
    case.set("r1_foot_fx", lambda k, v: "" if 700 <= k < 703 else v)
    case.manifest_edit("    rowers:", "    gaps: Interpolate,\n    rowers:")
    manifest = case.write()
    s = rowdyn.Session.load(manifest)
    a = s.analyze()
    assert a.to_dict() == cli_json(["analyze", manifest])
    assert a.data.gaps_filled == 3 and a.data.gaps_filled_by_channel["r1_foot_fx"] == 3
    c = rowdyn.calibrate([s], bootstrap=0)
    assert c.data[0]["gaps_filled"] == 3
    t = rowdyn.sweep(s, grid={"r1_inboard": [-0.01, 0.0, 0.01]})
    assert t.summary.data.gaps_filled == 3


def test_too_few_resamples_for_an_interval_is_the_cli_message(tmp_path: Path) -> None:
    double = DOUBLE_DIR / "lw2x_32.ron"
    done = cli_error_any(["calibrate", "--bootstrap", "5", double])
    with pytest.raises(ValueError) as caught:
        rowdyn.calibrate([rowdyn.Session.load(double)], bootstrap=5)
    # The flag is an argument in Python: `bootstrap 5` for `--bootstrap 5`.
    assert str(caught.value) == done.replace("--bootstrap", "bootstrap")
    with pytest.raises(ValueError, match="threads=0: give at least 1"):
        rowdyn.sweep(FIXTURES / "sweeps/lw2x_inboard.ron", threads=0)


def cli_error_any(args: List[object]) -> str:
    """The CLI's message for a usage error (exit 2) or a failure (exit 1)."""
    from conftest import run_cli

    done = run_cli(args, check=False)
    assert done.returncode in (1, 2), done.stderr
    assert done.stderr.startswith("error: "), done.stderr
    return done.stderr[len("error: ") :].rstrip("\n")


# --- whole PowerLine CSV exports -------------------------------------------


@pytest.mark.parametrize("path", [EXPORT, EXPORT_MANIFEST], ids=["export", "manifest"])
def test_a_whole_export_loads_as_the_cli_reads_it(path: Path) -> None:
    s = rowdyn.Session.load(path)
    assert s.is_export
    a = s.analyze()
    expected = cli_json(["analyze", path])
    assert a.to_dict() == expected
    assert a.sources["class"]["value"] == "2-"
    assert len(a.export.pieces) == 2 and a.powerline.matched >= 12
    assert a.time_s.shape == (a.strokes.samples,)


def test_piece_picks_the_piece_as_the_cli_does() -> None:
    a = rowdyn.Session.load(EXPORT_MANIFEST, piece=2).analyze()
    assert a.to_dict() == cli_json(["analyze", "--piece", "2", EXPORT_MANIFEST])
    assert a.sources.piece == 2 and a.sources.window_s["value"][0] == 30.0
    message = same_error_args(["analyze", "--piece", "3", EXPORT_MANIFEST], lambda: rowdyn.Session.load(EXPORT_MANIFEST, piece=3))
    assert "pieces 1..=2" in message
    with pytest.raises(ValueError, match="piece needs a PowerLine CSV export"):
        rowdyn.Session.load(DOUBLE_DIR / "lw2x_32.ron", piece=1)
    assert not rowdyn.Session.load(DOUBLE_DIR / "lw2x_32.ron").is_export


def same_error_args(args: List[object], call: Callable[[], object]) -> str:
    expected = cli_error(args)
    with pytest.raises(ValueError) as caught:
        call()
    assert str(caught.value) == expected
    return expected


def test_a_truncated_export_is_named(tmp_path: Path) -> None:
    text = EXPORT.read_text(encoding="utf-8", errors="replace").splitlines()
    cut = tmp_path / "cut_export.csv"
    # Keep the sections up to the Periodic header and a few data lines.
    periodic = next(k for k, line in enumerate(text) if line.startswith("===== Periodic"))
    cut.write_text("\n".join(text[: periodic + 6]) + "\n")
    done = cli_error_any(["analyze", cut])
    with pytest.raises(ValueError) as caught:
        rowdyn.Session.load(cut).analyze()
    assert str(caught.value) == done
