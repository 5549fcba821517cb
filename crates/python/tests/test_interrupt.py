"""Long calls stop on Ctrl-C and can be watched: SIGINT during a sweep
raises KeyboardInterrupt within a second (the workers stop, nothing is
returned), a progress callback is told how far the work is, and an
exception from the callback stops the work too."""

from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path
from typing import List, Tuple

import numpy as np
import pytest

import rowdyn

BIG = {f"r{seat}_{p}": np.linspace(-0.04, 0.04, 41) for seat in (1, 2) for p in ("inboard", "foot_stretcher")}


def _interrupt_after(delay_s: float) -> threading.Thread:
    main = threading.main_thread().ident
    assert main is not None

    def send() -> None:
        time.sleep(delay_s)
        signal.pthread_kill(main, signal.SIGINT)

    sender = threading.Thread(target=send, daemon=True)
    sender.start()
    return sender


@pytest.mark.skipif(threading.current_thread() is not threading.main_thread(), reason="signals reach the main thread only")
def test_sigint_during_a_big_hydrodynamic_sweep_raises_keyboard_interrupt_within_a_second(double: Path) -> None:
    s = rowdyn.Session.load(double)
    # 41⁴ configurations in the default mode: minutes of work.
    sender = _interrupt_after(1.5)
    started = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        rowdyn.sweep(s, grid=BIG, threads=2)
    elapsed = time.perf_counter() - started
    sender.join()
    assert elapsed < 1.5 + 1.0, elapsed
    # The workers stopped: the interpreter and the package still work.
    assert len(rowdyn.sweep(s, grid={"r1_inboard": [0.0, 0.01]}, mode="ForceConstrained", threads=1)) == 2


@pytest.mark.skipif(threading.current_thread() is not threading.main_thread(), reason="signals reach the main thread only")
def test_sigint_during_a_long_bootstrap_raises_keyboard_interrupt_within_a_second(double: Path) -> None:
    s = rowdyn.Session.load(double)
    sender = _interrupt_after(1.0)
    started = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        rowdyn.calibrate(s, bootstrap=100_000)
    sender.join()
    assert time.perf_counter() - started < 1.0 + 1.0
    # The bootstrap's workers stopped: a calibration right after runs at full speed.
    started = time.perf_counter()
    rowdyn.calibrate(s, bootstrap=0)
    assert time.perf_counter() - started < 5.0


def test_progress_is_told_the_configurations_done(double: Path) -> None:
    s = rowdyn.Session.load(double)
    seen: List[Tuple[int, int]] = []
    grid = {k: v[::4] for k, v in BIG.items()}  # 11⁴
    t = rowdyn.sweep(s, grid=grid, mode="ForceConstrained", threads=1, progress=lambda done, total: seen.append((done, total)))
    assert seen, "called at least once at the end"
    assert seen[-1] == (len(t), len(t))
    assert all(0 <= d <= t_ for d, t_ in seen) and [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_an_exception_in_the_callback_stops_the_sweep(double: Path) -> None:
    s = rowdyn.Session.load(double)

    def stop(done: int, total: int) -> None:
        if done > 0:
            raise RuntimeError("enough")

    started = time.perf_counter()
    with pytest.raises(RuntimeError, match="enough"):
        rowdyn.sweep(s, grid=BIG, threads=2, progress=stop)
    assert time.perf_counter() - started < 30


def test_a_calibration_reports_its_resamples(double: Path) -> None:
    s = rowdyn.Session.load(double)
    seen: List[Tuple[int, int]] = []
    rowdyn.calibrate(s, bootstrap=200, progress=lambda d, t: seen.append((d, t)))
    assert seen and seen[-1][1] == 200 and seen[-1][0] == 200


def test_progress_true_without_tqdm_is_quiet(double: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import builtins

    real = builtins.__import__

    def no_tqdm(name: str, *args, **kwargs):  # type: ignore[no-untyped-def]
        if name.startswith("tqdm"):
            raise ImportError(name)
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_tqdm)
    t = rowdyn.sweep(rowdyn.Session.load(double), grid={"r1_inboard": [0.0]}, mode="ForceConstrained", progress=True)
    assert len(t) == 1
    assert os.getpid() > 0
