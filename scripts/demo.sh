#!/usr/bin/env bash
# scripts/demo.sh — the main job: set up, build and run the nusselt demo.
#
#   scripts/demo.sh [nusselt demo options...]     e.g. scripts/demo.sh --out /tmp --json
#
# 1. installs missing Debian 12 packages (scripts/deps.sh build; as root, else it says what to run),
# 2. configures the `release` preset (build/release) and builds only the `nusselt` executable,
# 3. runs `build/release/localpass/nusselt demo` in the current directory, so demo-orient.png lands
#    there unless --out DIR is given.
# NUSSELT_JOBS sets the build parallelism (default: the number of cores).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${NUSSELT_JOBS:-$(nproc 2>/dev/null || echo 2)}"

echo "==> deps (build profile)"
bash "$root/scripts/deps.sh" build

echo "==> configure (preset release)"
# The demo needs neither the tests nor verify/ and bench/; scripts/test.sh turns them back on in
# the same build folder.
(cd "$root" && cmake --preset release -DNUSSELT_BUILD_TESTS=OFF -DNUSSELT_BUILD_VERIFY=OFF \
  -DNUSSELT_BUILD_BENCH=OFF >/dev/null)

echo "==> build (target nusselt, -j$jobs)"
(cd "$root" && cmake --build --preset release --target nusselt --parallel "$jobs")

echo "==> run: nusselt demo $*"
exec "$root/build/release/localpass/nusselt" demo "$@"
