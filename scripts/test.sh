#!/usr/bin/env bash
# scripts/test.sh — the test command: set up, build everything with tests, run the test suite.
#
#   scripts/test.sh [--preset release|debug|asan | --asan] [-- extra ctest arguments...]
#
# 1. installs missing Debian 12 packages (scripts/deps.sh tests; as root, else it says what to run),
# 2. configures the preset (default release; build/<preset>) with tests, verify/ and (except under
#    asan, whose preset turns it off) bench/, and builds all targets,
# 3. runs `ctest --preset <preset> -j<jobs> --output-on-failure` plus any arguments after `--`
#    (e.g. `scripts/test.sh --asan -- -R robust`).
# NUSSELT_JOBS sets build and test parallelism (default: the number of cores).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${NUSSELT_JOBS:-$(nproc 2>/dev/null || echo 2)}"
preset=release
ctest_args=()

usage() {
  echo "usage: $0 [--preset release|debug|asan | --asan] [-- ctest arguments...]" >&2
  exit 2
}

while [[ $# -gt 0 ]]; do
  case "$1" in
    --preset)
      [[ $# -ge 2 ]] || usage
      preset="$2"
      shift 2
      ;;
    --preset=*)
      preset="${1#--preset=}"
      shift
      ;;
    --asan)
      preset=asan
      shift
      ;;
    --)
      shift
      ctest_args=("$@")
      break
      ;;
    -h | --help) usage ;;
    *)
      echo "test.sh: unknown argument '$1'" >&2
      usage
      ;;
  esac
done

case "$preset" in
  release | debug) features=(-DNUSSELT_BUILD_TESTS=ON -DNUSSELT_BUILD_VERIFY=ON -DNUSSELT_BUILD_BENCH=ON) ;;
  asan) features=(-DNUSSELT_BUILD_TESTS=ON -DNUSSELT_BUILD_VERIFY=ON -DNUSSELT_BUILD_BENCH=OFF) ;;
  *)
    echo "test.sh: unknown preset '$preset' (release, debug or asan)" >&2
    exit 2
    ;;
esac

echo "==> deps (tests profile)"
bash "$root/scripts/deps.sh" tests

echo "==> configure (preset $preset)"
(cd "$root" && cmake --preset "$preset" "${features[@]}" >/dev/null)

echo "==> build (preset $preset, all targets, -j$jobs)"
(cd "$root" && cmake --build --preset "$preset" --parallel "$jobs")

echo "==> test (ctest --preset $preset -j$jobs)"
cd "$root"
ctest --preset "$preset" -j"$jobs" --output-on-failure "${ctest_args[@]}"
