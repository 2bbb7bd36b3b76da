#!/usr/bin/env bash
# scripts/deps.sh — install the Debian 12 packages nusselt needs, if any are missing.
#
#   scripts/deps.sh [build|tests|fuzz]...     (default: build)
#
# Profiles:
#   build  compiler, CMake, Ninja and the libraries of the core and the nusselt CLI
#   tests  build + GoogleTest, CGAL, MPFR, Google Benchmark (verify/ and bench/), Python's venv
#          module and headers (scripts/test.sh builds the Python package python/), and matplotlib
#          and NumPy for /usr/bin/python3 (the plots of `nusselt-bench curves`, scripts/report.sh)
#   fuzz   tests + clang and its runtime libraries (libFuzzer, ASan, UBSan) for the harnesses
#
# Checks each package with `dpkg -s`. When everything is installed it prints nothing and exits 0.
# When something is missing and we run as root, it runs `apt-get update` once and then
# `apt-get install -y --no-install-recommends` for the missing packages only. When not root, it
# prints the exact command to run and exits 1.
set -euo pipefail

build_pkgs=(cmake ninja-build g++ pkg-config libgmp-dev libglm-dev libcli11-dev nlohmann-json3-dev
  libtinyobjloader-dev libpugixml-dev libpng-dev)
tests_pkgs=(googletest libgtest-dev libcgal-dev libmpfr-dev libbenchmark-dev python3-venv python3-dev
  python3-matplotlib python3-numpy)
fuzz_pkgs=(clang libclang-rt-14-dev)

usage() {
  echo "usage: $0 [build|tests|fuzz]..." >&2
  exit 2
}

profiles=("$@")
[[ ${#profiles[@]} -eq 0 ]] && profiles=(build)

wanted=()
for profile in "${profiles[@]}"; do
  case "$profile" in
    build) wanted+=("${build_pkgs[@]}") ;;
    tests) wanted+=("${build_pkgs[@]}" "${tests_pkgs[@]}") ;;
    fuzz) wanted+=("${build_pkgs[@]}" "${tests_pkgs[@]}" "${fuzz_pkgs[@]}") ;;
    -h | --help) usage ;;
    *)
      echo "deps.sh: unknown profile '$profile'" >&2
      usage
      ;;
  esac
done

if ! command -v dpkg >/dev/null 2>&1; then
  echo "deps.sh: dpkg not found; this script supports Debian 12 (bookworm). Install by hand:" >&2
  echo "  ${wanted[*]}" >&2
  exit 1
fi

# A package counts as present only in the state "install ok installed" (dpkg -s also knows
# packages that were removed but left their configuration files).
installed() {
  dpkg -s "$1" 2>/dev/null | grep -q '^Status: install ok installed$'
}

missing=()
declare -A seen=()
for pkg in "${wanted[@]}"; do
  [[ -n "${seen[$pkg]:-}" ]] && continue
  seen[$pkg]=1
  installed "$pkg" || missing+=("$pkg")
done

[[ ${#missing[@]} -eq 0 ]] && exit 0

if [[ $(id -u) -ne 0 ]]; then
  echo "deps.sh: missing Debian packages: ${missing[*]}" >&2
  echo "deps.sh: run as root (or with sudo):" >&2
  echo "  apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends ${missing[*]}" >&2
  exit 1
fi

echo "==> deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
