"""Benchmarks of the Python package (run by hand, not in CI):

    python crates/python/bench/bench.py [--runs N]

* a 41⁴ = 2.8 M-configuration sweep of the shipped double into numpy (both
  rowers' inboard ±4 cm and foot stretcher ±5 cm, calibrated, 2 threads:
  the grid of `cargo bench -p rowdyn-benches --bench rigging`), median of N;
* `Session.analyze()` of the double (cut, average, model, every method,
  JSON numbers and curves into Python objects), to compare with the
  criterion bench `analyze_double_without_io` of the command line's code.
"""

from __future__ import annotations

import argparse
import statistics
import time
import timeit
from pathlib import Path

import numpy as np

import rowdyn

ROOT = Path(__file__).resolve().parents[3]
DOUBLE = ROOT / "fixtures/sessions/lw2x_32/lw2x_32.ron"


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    s = rowdyn.Session.load(DOUBLE)

    grid = {}
    for seat in (1, 2):
        grid[f"r{seat}_inboard"] = np.linspace(-0.04, 0.04, 41)
        grid[f"r{seat}_foot_stretcher"] = np.linspace(-0.05, 0.05, 41)
    times = []
    for _ in range(args.runs):
        start = time.perf_counter()
        t = rowdyn.sweep(s, grid=grid, mode="ForceConstrained", threads=args.threads)
        times.append(time.perf_counter() - start)
    assert len(t) == 41**4
    median = statistics.median(times)
    print(
        f"sweep 41^4 = {len(t)} configurations into numpy, {args.threads} threads: "
        f"median {median:.3f} s (min {min(times):.3f}, max {max(times):.3f}; {len(t) / median / 1e6:.2f} M configurations/s)"
    )

    number = 200
    runs = timeit.repeat(lambda: s.analyze(), number=number, repeat=max(args.runs, 5))
    per_call = [r / number for r in runs]
    print(f"Session.analyze() of the double: median {statistics.median(per_call) * 1e3:.3f} ms (min {min(per_call) * 1e3:.3f} ms)")
    native = timeit.repeat(lambda: s._native.analyze("measured", None, "Constant"), number=number, repeat=max(args.runs, 5))
    print(f"  of which the native call: median {statistics.median(native) / number * 1e3:.3f} ms")


if __name__ == "__main__":
    main()
