"""Shared set-up of the Python tests: the shipped fixtures and the ``rowdyn``
command line they are compared against.

The CLI binary is ``$ROWDYN_CLI`` or the newer of ``target/debug/rowdyn``
(``cargo test --workspace`` builds it) and ``target/release/rowdyn`` of
``$CARGO_TARGET_DIR`` (default the workspace's ``target``); without one the
comparisons are skipped with a message and every other test runs.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any, List, Optional, Sequence

import pytest

ROOT = Path(__file__).resolve().parents[3]
FIXTURES = ROOT / "fixtures"
SESSIONS = sorted(FIXTURES.glob("sessions/*/*.ron"))
SWEEPS = sorted(FIXTURES.glob("sweeps/*.ron"))
TWINS = sorted(FIXTURES.glob("twins/*.ron"))


def _cli_path() -> Optional[Path]:
    if os.environ.get("ROWDYN_CLI"):
        return Path(os.environ["ROWDYN_CLI"])
    # The newest build: `cargo test --workspace` makes target/debug/rowdyn,
    # and a stale release binary must not stand in for it.
    target = Path(os.environ.get("CARGO_TARGET_DIR") or ROOT / "target")
    built = [p for p in (target / profile / "rowdyn" for profile in ("debug", "release")) if p.exists()]
    return max(built, key=lambda p: p.stat().st_mtime) if built else None


CLI = _cli_path()
NO_CLI = "no rowdyn binary to compare with: set ROWDYN_CLI or run `cargo build -p rowdyn-cli`"


def run_cli(args: Sequence[Any], check: bool = True) -> subprocess.CompletedProcess:
    """Runs the command line; with ``check`` it must succeed. Without a
    binary the calling test is skipped (the comparisons need one; every
    other test runs)."""
    if CLI is None:
        pytest.skip(NO_CLI)
    done = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True, cwd=ROOT)
    if check and done.returncode != 0:
        raise AssertionError(f"rowdyn {' '.join(map(str, args))} failed ({done.returncode}):\n{done.stderr}")
    return done


def cli_json(args: Sequence[Any]) -> Any:
    """The JSON the command line prints with ``--json -``."""
    return json.loads(run_cli([*args, "--json", "-"]).stdout)


def cli_error(args: Sequence[Any]) -> str:
    """The command line's error message for ``args`` (exit 1), without ``error: ``."""
    done = run_cli(args, check=False)
    assert done.returncode == 1, f"exit {done.returncode}: {done.stderr}"
    assert done.stderr.startswith("error: "), done.stderr
    return done.stderr[len("error: ") :].rstrip("\n")


# Wall-clock fields: equal in kind, not in value.
TIMING = ("seconds", "elapsed_s", "configurations_per_s")


def untimed(value: Any) -> Any:
    """`value` without its wall-clock fields (at any depth)."""
    if isinstance(value, dict):
        return {k: untimed(v) for k, v in value.items() if k not in TIMING}
    if isinstance(value, list):
        return [untimed(v) for v in value]
    return value


def ids(paths: List[Path]) -> List[str]:
    return [p.stem for p in paths]


@pytest.fixture(scope="session")
def double() -> Path:
    return FIXTURES / "sessions" / "lw2x_32" / "lw2x_32.ron"
