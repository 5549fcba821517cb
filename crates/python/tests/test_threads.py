"""Heavy work runs with the GIL released: another Python thread keeps going."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import numpy as np

import rowdyn


def test_a_sweep_releases_the_gil(double: Path) -> None:
    s = rowdyn.Session.load(double)
    # 25⁴ configurations: about 1 µs each in the dev build (opt-level 1), so
    # the sweep outlasts the 50 ms below with room to spare in a release build
    # too (11⁴ took 13 ms).
    grid = {f"r{seat}_{p}": np.linspace(-0.04, 0.04, 25) for seat in (1, 2) for p in ("inboard", "foot_stretcher")}
    ticks = 0
    done = threading.Event()

    def run() -> None:
        # ForceConstrained: the cheap mode, so the test is about the GIL, not the solver.
        rowdyn.sweep(s, grid=grid, mode="ForceConstrained", threads=1)
        done.set()

    worker = threading.Thread(target=run)
    started = time.perf_counter()
    worker.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    elapsed = time.perf_counter() - started
    # Holding the GIL for the whole sweep would leave this thread one or two ticks.
    assert elapsed > 0.05, elapsed
    assert ticks > 10, (ticks, elapsed)
