#!/usr/bin/env python3
"""Throughput of nusselt.orient over arrays, against the C++ loop and a Python loop.

    python python/bench/bench_orient.py [--rows 1000000] [--cpp-bench build/release/bench/nusselt-bench]

Prints, for the class R of nusselt-bench (every coordinate uniform in [-1, 1], x too):
All times are CPU times of the process (time.process_time; Google Benchmark's items_per_second
is per CPU second too), so the ratios hold on a shared machine.
  - nusselt.orient on one call over ROWS rows (the whole call: argument checks, the finiteness
    pass, the loop, the int8 result), best of 5;
  - nusselt-bench orient/filtered/R (robust::Orient in a C++ loop over 4096 cases), when the
    benchmark binary is found (default: build/release/bench/nusselt-bench of the repository);
  - a Python loop calling nusselt.orient row by row (on 20000 rows, per-row time);
and the ratios against the issue's targets (array >= 50 % of the C++ loop's throughput, >= 100x
the Python loop). A report, not a test: it exits 0 whatever the figures (exit 1 only when the C++
benchmark was asked for and could not run).
"""

from __future__ import annotations

import argparse
import json
import pathlib
import subprocess
import sys
import time

import numpy as np

import nusselt

REPO = pathlib.Path(__file__).resolve().parents[2]


def best_of(fn, repeats):
    """The best CPU time of this process over `repeats` runs of fn (seconds). CPU time, as
    Google Benchmark's items_per_second uses, so that a loaded machine does not skew the ratio."""
    best = float("inf")
    for _ in range(repeats):
        t = time.process_time()
        fn()
        best = min(best, time.process_time() - t)
    return best


def cpp_rate(binary: pathlib.Path) -> float:
    out = subprocess.run(
        [str(binary), "--benchmark_filter=^orient/filtered/R$", "--benchmark_format=json",
         "--benchmark_min_time=0.5", "--benchmark_repetitions=3",
         "--benchmark_report_aggregates_only=true"],
        capture_output=True, text=True, check=True,
    ).stdout
    runs = json.loads(out)["benchmarks"]
    rates = [r["items_per_second"] for r in runs if r.get("aggregate_name") in ("median", None)]
    return max(rates)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", type=int, default=1_000_000)
    ap.add_argument("--loop-rows", type=int, default=20_000)
    ap.add_argument("--cpp-bench", type=pathlib.Path, default=None)
    args = ap.parse_args()

    rng = np.random.default_rng(20240602)
    x, a, b, c = rng.uniform(-1.0, 1.0, (4, args.rows, 3))
    nusselt.orient(x, a, b, c)  # warm up
    t_array = best_of(lambda: nusselt.orient(x, a, b, c), 5)
    array_rate = args.rows / t_array

    m = min(args.loop_rows, args.rows)
    rows = [(x[i], a[i], b[i], c[i]) for i in range(m)]
    t_loop = best_of(lambda: [nusselt.orient(*r) for r in rows], 2)
    loop_rate = m / t_loop

    print(f"nusselt.orient, {args.rows} rows in one call: {t_array * 1e3:.2f} ms, "
          f"{array_rate / 1e6:.1f} M rows/s ({t_array / args.rows * 1e9:.2f} ns/row)")
    print(f"Python loop calling nusselt.orient row by row ({m} rows): {loop_rate / 1e3:.1f} k rows/s "
          f"({t_loop / m * 1e6:.2f} us/row)")
    print(f"array / Python loop: {array_rate / loop_rate:.0f}x (target >= 100x)", flush=True)

    binary = args.cpp_bench or REPO / "build" / "release" / "bench" / "nusselt-bench"
    if binary.is_file():
        try:
            rate = cpp_rate(binary)
        except (subprocess.CalledProcessError, ValueError, KeyError) as e:
            print(f"nusselt-bench failed: {e}", file=sys.stderr)
            return 1
        print(f"nusselt-bench orient/filtered/R (C++ loop): {rate / 1e6:.1f} M calls/s "
              f"({1e9 / rate:.2f} ns/call)")
        print(f"array / C++ loop: {array_rate / rate:.0%} (target >= 50%)")
    elif args.cpp_bench:
        print(f"{binary}: not found", file=sys.stderr)
        return 1
    else:
        print(f"(no C++ figure: {binary} not built; configure with -DNUSSELT_BUILD_BENCH=ON)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
