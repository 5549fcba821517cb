"""rowdyn.synth: the files `rowdyn synth` writes, the truth, and the session loaded back."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import rowdyn
from conftest import FIXTURES, cli_json, run_cli


@pytest.mark.parametrize("fmt", ["csv", "powerline"])
@pytest.mark.parametrize("gates_only", [False, True])
def test_synth_writes_what_the_cli_writes(tmp_path: Path, fmt: str, gates_only: bool) -> None:
    twin = FIXTURES / "twins/m1x_30.ron"
    flags = ["--format", fmt] + (["--gates-only"] if gates_only else [])
    run_cli(["synth", twin, "--out", tmp_path / "cli", *flags])
    s, truth = rowdyn.synth(twin, out=tmp_path / "py", format=fmt, gates_only=gates_only)
    cli_files = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert cli_files == sorted(p.name for p in (tmp_path / "py").iterdir())
    for name in cli_files:
        assert (tmp_path / "cli" / name).read_bytes() == (tmp_path / "py" / name).read_bytes(), name
    manifest = next(p for p in (tmp_path / "cli").iterdir() if p.suffix == ".ron")
    assert s.analyze().to_dict() == cli_json(["analyze", manifest])
    if not gates_only:
        assert truth == json.loads((tmp_path / "cli" / "truth.json").read_text())
    assert truth.rate_spm == 30.0 and len(truth.foot_gain) == 1


def test_synth_without_a_folder_keeps_the_session_in_memory() -> None:
    s, truth = rowdyn.synth(FIXTURES / "twins/lw2x_32.ron")
    assert not Path(s.path).exists()
    a = s.analyze()
    assert abs(a.strokes.rate_spm - truth.rate_spm) < 0.1
    assert a.strokes.kept >= 15
