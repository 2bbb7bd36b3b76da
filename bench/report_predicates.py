#!/usr/bin/env python3
"""Summarise a `nusselt-bench --benchmark_format=json` run and check issue #2's ratios.

Usage:
  nusselt-bench --benchmark_repetitions=5 --benchmark_out=bench.json --benchmark_out_format=json
  bench/report_predicates.py bench.json

For every benchmark <predicate>/<implementation>/<class> the time per call is the real_time of its
`median` aggregate when the run had repetitions, else the real_time of its single run (the median
of the runs when there are several and no aggregate). The script prints, in markdown,
  - a table of these medians in ns per call: rows predicate/class, columns implementations;
  - the share of calls each robust/ stage resolved (counters share_* of `filtered` and `exact`);
  - the ratio checks of issue #2, each with its value and PASS or FAIL.
Exit status: 0 when every check passes, 1 when one fails or cannot be made (a benchmark missing or
failed), 2 on unreadable input. Standard library only.
"""

import argparse
import json
import sys

PREDICATES = ["orient", "plane_side", "implicit_side", "compare_along_arc"]
IMPLEMENTATIONS = ["naive", "filtered", "exact", "cgal_epeck", "cgal_epick"]
CLASSES = ["R", "D", "Z", "X"]
STAGES = ["triage", "shortcut", "refine", "expansion", "gmp"]

# (numerator, factor, denominator): pass when median(numerator) <= factor * median(denominator).
CHECKS = [
    ("orient/filtered/R", 2.0, "orient/naive/R"),
    ("orient/filtered/Z", 25.0, "orient/naive/R"),
    ("orient/filtered/D", 0.4, "orient/cgal_epeck/D"),
    ("implicit_side/filtered/R", 2.5, "implicit_side/naive/R"),
    ("implicit_side/filtered/D", 0.2, "implicit_side/cgal_epeck/D"),
]

NS_PER_UNIT = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def run_name(entry):
    return entry.get("run_name") or entry["name"]


def load(path):
    """Returns (context, {name: entry}) with one representative entry per benchmark name."""
    with open(path, encoding="utf-8") as f:
        data = json.load(f)
    medians, iterations, errors = {}, {}, {}
    for entry in data.get("benchmarks", []):
        name = run_name(entry)
        if entry.get("error_occurred"):
            errors[name] = entry.get("error_message", "error")
            continue
        if entry.get("run_type") == "aggregate":
            if entry.get("aggregate_name") == "median":
                medians[name] = entry
        else:
            iterations.setdefault(name, []).append(entry)
    chosen = {}
    for name, entries in iterations.items():
        if len(entries) == 1:
            chosen[name] = entries[0]
        else:
            # Repetitions without a median aggregate: take the entry at the median time (the
            # upper median for an even count, so the value is a real measurement).
            ordered = sorted(entries, key=lambda e: e["real_time"] * NS_PER_UNIT[e["time_unit"]])
            chosen[name] = ordered[len(ordered) // 2]
    chosen.update(medians)
    return data.get("context", {}), chosen, errors


def ns_per_call(entry):
    return entry["real_time"] * NS_PER_UNIT[entry.get("time_unit", "ns")]


def format_ns(value):
    if value >= 1e5:
        return f"{value / 1e3:.0f} µs"
    if value >= 1e4:
        return f"{value / 1e3:.1f} µs"
    if value >= 100:
        return f"{value:.0f}"
    return f"{value:.1f}"


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("json_file", help="output of nusselt-bench --benchmark_format=json")
    args = parser.parse_args(argv)
    try:
        context, runs, errors = load(args.json_file)
    except (OSError, ValueError, KeyError) as e:
        print(f"report_predicates.py: cannot read {args.json_file}: {e}", file=sys.stderr)
        return 2

    print("## nusselt-bench: median ns per call\n")
    for key in ("date", "host_name", "num_cpus", "mhz_per_cpu", "library_build_type",
                "nusselt_build", "nusselt_seed", "nusselt_cases"):
        if key in context:
            print(f"- {key}: {context[key]}")
    if "caches" in context:
        caches = ", ".join(f"L{c['level']} {c['type']} {c['size'] // 1024} KiB"
                           for c in context["caches"])
        print(f"- caches: {caches}")
    reps = {e.get("repetitions") for e in runs.values() if e.get("repetitions")}
    if reps:
        print(f"- repetitions: {', '.join(str(r) for r in sorted(reps))} "
              "(medians of the repetitions)")
    print()

    columns = [i for i in IMPLEMENTATIONS
               if any(f"{p}/{i}/{c}" in runs for p in PREDICATES for c in CLASSES)]
    print("| predicate/class | " + " | ".join(columns) + " |")
    print("|---|" + "---:|" * len(columns))
    for p in PREDICATES:
        for c in CLASSES:
            cells = []
            for i in columns:
                name = f"{p}/{i}/{c}"
                if name in runs:
                    cells.append(format_ns(ns_per_call(runs[name])))
                elif name in errors:
                    cells.append("error")
                else:
                    cells.append("—")
            if any(cell != "—" for cell in cells):
                print(f"| {p}/{c} | " + " | ".join(cells) + " |")
    print("\n(ns per call unless marked µs; — not run)\n")

    share_rows = []
    for p in PREDICATES:
        for i in ("filtered", "exact"):
            for c in CLASSES:
                entry = runs.get(f"{p}/{i}/{c}")
                if entry and any(k.startswith("share_") for k in entry):
                    share_rows.append((f"{p}/{i}/{c}", entry))
    if share_rows:
        # Known stages in chain order, then any stage this script does not know yet.
        found = {k[len("share_"):] for _, e in share_rows for k in e if k.startswith("share_")}
        stages = [s for s in STAGES if s in found] + sorted(found - set(STAGES))
        print("### Share of calls resolved by each stage\n")
        print("| benchmark | " + " | ".join(stages) + " |")
        print("|---|" + "---:|" * len(stages))
        for name, entry in share_rows:
            cells = [f"{100 * entry[f'share_{s}']:.2f}%" if f"share_{s}" in entry else "—"
                     for s in stages]
            print(f"| {name} | " + " | ".join(cells) + " |")
        print()

    if errors:
        print("### Benchmarks that failed\n")
        for name, message in sorted(errors.items()):
            print(f"- {name}: {message}")
        print()

    print("### Ratio checks (issue #2)\n")
    failed = 0
    for lhs, factor, rhs in CHECKS:
        if lhs not in runs or rhs not in runs:
            missing = ", ".join(n for n in (lhs, rhs) if n not in runs)
            print(f"- FAIL: {lhs} <= {factor:g} x {rhs}: cannot check, missing {missing}")
            failed += 1
            continue
        a, b = ns_per_call(runs[lhs]), ns_per_call(runs[rhs])
        ratio = a / b
        ok = a <= factor * b
        failed += not ok
        print(f"- {'PASS' if ok else 'FAIL'}: {lhs} = {a:.2f} ns, {rhs} = {b:.2f} ns, "
              f"ratio {ratio:.3f} (limit {factor:g})")
    print()
    print("All checks pass." if failed == 0 else f"{failed} check(s) failed.")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
