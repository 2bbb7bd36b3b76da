#!/usr/bin/env bash
# scripts/demo.sh — the main job: set up, build, and render the built-in living room.
#
#   scripts/demo.sh [--out DIR] [--width W] [--height H] [--threads N]
#   scripts/demo.sh orient [nusselt demo options...]   the floating-point robustness demo
#
# 1. installs missing Debian 12 packages (scripts/deps.sh build; as root, else it says what to run),
# 2. configures the `release` preset (build/release) and builds only the `nusselt` executable,
# 3. renders builtin:living-room into DIR (default ./nusselt-demo):
#    - `nusselt radiosity` — the coarse global pass over the octree's patches (DIR/solution.json,
#      and DIR/radiosity.png, a flat-shaded preview of the patch solution);
#    - `nusselt render --tolerance 0` — the exact local pass (paper fig. 4): DIR/exact.*;
#    - `nusselt render --tolerance 0.2 --bound conservative --stop guaranteed` — the
#      error-bounded pass (fig. 6) whose error is at most 0.2 / 2 of H at every pixel: DIR/tol.*;
#    and prints the figures of both passes (from DIR/exact.json and DIR/tol.json) and the largest
#    relative difference between the two images.
#    The default 64 x 48 takes about 5 minutes on 2 cores (Release): the global pass about 2,
#    the exact pass about 2, the error-bounded pass about 1.
# NUSSELT_JOBS sets the build parallelism (default: the number of cores).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${NUSSELT_JOBS:-$(nproc 2>/dev/null || echo 2)}"

mode=render
if [[ "${1:-}" == orient ]]; then
  mode=orient
  shift
fi
out=nusselt-demo width=64 height=48 threads="$jobs"
if [[ $mode == render ]]; then
  while [[ $# -gt 0 ]]; do
    case "$1" in
      --out) out="$2"; shift 2 ;;
      --width) width="$2"; shift 2 ;;
      --height) height="$2"; shift 2 ;;
      --threads) threads="$2"; shift 2 ;;
      -h | --help) sed -n '2,20p' "$0"; exit 0 ;;
      *) echo "demo.sh: unknown argument '$1' (see scripts/demo.sh --help)" >&2; exit 2 ;;
    esac
  done
fi

echo "==> deps (build profile)"
bash "$root/scripts/deps.sh" build

echo "==> configure (preset release)"
# The demo needs neither the tests nor verify/ and bench/; scripts/test.sh turns them back on in
# the same build folder.
(cd "$root" && cmake --preset release -DNUSSELT_BUILD_TESTS=OFF -DNUSSELT_BUILD_VERIFY=OFF \
  -DNUSSELT_BUILD_BENCH=OFF >/dev/null)

echo "==> build (target nusselt, -j$jobs)"
(cd "$root" && cmake --build --preset release --target nusselt --parallel "$jobs")
nusselt="$root/build/release/localpass/nusselt"

if [[ $mode == orient ]]; then
  echo "==> run: nusselt demo $*"
  exec "$nusselt" demo "$@"
fi

mkdir -p "$out"
echo "==> global pass: nusselt radiosity --builtin living-room"
"$nusselt" radiosity --builtin living-room --threads "$threads" --out "$out/solution.json" \
  --preview "$out/radiosity.png"
common=(--builtin living-room --solution "$out/solution.json" --width "$width" --height "$height"
  --threads "$threads")
echo "==> exact local pass: nusselt render --tolerance 0 (${width} x ${height})"
"$nusselt" render "${common[@]}" --tolerance 0 --out "$out/exact"
echo "==> error-bounded local pass: nusselt render --tolerance 0.2 --bound conservative --stop guaranteed"
"$nusselt" render "${common[@]}" --tolerance 0.2 --bound conservative --stop guaranteed \
  --out "$out/tol"

echo "==> figures"
python3 - "$out" <<'PY'
import json, struct, sys
out = sys.argv[1]
def pfm(path):
    with open(path, "rb") as f:
        data = f.read()
    parts = data.split(b"\n", 3)
    w, h = map(int, parts[1].split())
    return struct.unpack("<%df" % (3 * w * h), parts[3][: 12 * w * h])
for name in ("exact", "tol"):
    s = json.load(open(f"{out}/{name}.json"))
    keys = ("width", "height", "patches", "seconds", "seconds_per_pixel", "patches_projected_mean",
            "patches_projected_max", "fully_covered_fraction", "bound_tightness", "bound_violations")
    print(f"{name:5s} " + ", ".join(f"{k} {s[k]:.4g}" if isinstance(s.get(k), float) else f"{k} {s.get(k)}"
                                   for k in keys if k in s))
e, t = pfm(f"{out}/exact.pfm"), pfm(f"{out}/tol.pfm")
rel = [abs(b - a) / a for a, b in zip(e, t) if a > 0]
print(f"tolerance 0.2 vs exact: max relative difference {max(rel):.4f}, mean {sum(rel) / len(rel):.4f} "
      f"over {len(rel)} pixel channels")
PY
echo "==> images: $out/exact.png $out/tol.png $out/exact.patches.png $out/tol.patches.png $out/radiosity.png"
