#!/usr/bin/env bash
# scripts/report.sh — the benchmark report from a fresh clone: the paper's tolerance curves
# (figure 7) beside a Monte Carlo gather, the bound study, the scaling, micro-benchmarks, plots
# and report.md (bench/src/curves/curves_command.h lists every file).
#
#   scripts/report.sh [--quick] [--out DIR] [-- more nusselt-bench curves options]
#
# 1. installs missing Debian 12 packages (scripts/deps.sh tests: the benchmark libraries and
#    matplotlib for /usr/bin/python3),
# 2. configures and builds nusselt-bench in the release preset (build/release),
# 3. runs `nusselt-bench curves --builtin living-room --width 160 --height 120 --out DIR`
#    (--quick: its CI size), default DIR build/report (build/report-quick with --quick),
# 4. checks the report (scripts/check_report.py DIR: every file exists and parses, the PNGs are
#    valid, conservative:guaranteed holds max_rel_error <= tolerance and a non-increasing
#    patches_projected_fraction); exit 1 when it does not. CI runs `report.sh --quick`.
# NUSSELT_JOBS sets the build parallelism (default: the number of cores).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
jobs="${NUSSELT_JOBS:-$(nproc 2>/dev/null || echo 2)}"
quick=()
out=""
extra=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) quick=(--quick); shift ;;
    --out) [[ $# -ge 2 ]] || { echo "usage: $0 [--quick] [--out DIR] [-- options]" >&2; exit 2; }
      out="$2"; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "usage: $0 [--quick] [--out DIR] [-- options]" >&2; exit 2 ;;
  esac
done
[[ -n "$out" ]] || out="build/report${quick:+-quick}"

bash scripts/deps.sh tests
cmake --preset release -DNUSSELT_BUILD_TESTS=ON -DNUSSELT_BUILD_VERIFY=ON \
  -DNUSSELT_BUILD_BENCH=ON >/dev/null
cmake --build build/release -j"$jobs" --target nusselt-bench

size=(--width 160 --height 120)
[[ ${#quick[@]} -gt 0 ]] && size=()
start=$SECONDS
build/release/bench/nusselt-bench curves --builtin living-room "${size[@]}" "${quick[@]}" \
  --out "$out" "${extra[@]}"
/usr/bin/python3 scripts/check_report.py "$out"
echo "report.sh: $out/report.md in $((SECONDS - start)) s"
