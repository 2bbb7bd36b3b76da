#!/usr/bin/env python3
"""The exact pass over the octree equals brute force (issue 10's must-show).

Renders SCENE with `nusselt render --direct --write-points` (the exact pass over the octree lit
by the emission, --tolerance 0), picks --samples random pixels (fixed --seed) of those that see a
surface, and runs `nusselt irradiance --direct --brute-force` (every face through one coverage
BSP, the independent reference) at their p, n. Then, per RGB channel:
  - PREFIX.points.json's H (the double the pass computed) must agree with brute force to
    --rel (default 1e-12) relative: |H_octree - H_brute| <= rel * |H_brute|;
  - PREFIX.irradiance.pfm (float32) must be H_brute to float rounding:
    |H_pfm - H_brute| <= (2^-24 (1 + rel) + rel) * |H_brute| (round to nearest float, 2^-24
    relative, of a value within rel of H_brute).
Prints the maximum relative differences, the render's seconds_per_pixel and brute force's
seconds_per_point (both on this machine, same build), and exits 1 when a check fails (2 for a
usage error or a command that failed).

  scripts/check_exact_vs_brute.py SCENE [--nusselt PATH] [--width 48] [--height 36]
      [--samples 200] [--seed 1] [--threads 1] [--rel 1e-12] [--keep DIR] [-- SCENE OPTIONS...]

SCENE is what `nusselt render` takes (a file or builtin:NAME); the words after `--` go to both
commands (for example --allow-non-planar --camera 0,1,3.9,0,1,0,0,1,0,40 for the Cornell box,
whose OBJ has no camera; --camera is given to render only).
"""

import argparse
import json
import os
import random
import shutil
import struct
import subprocess
import sys
import tempfile


def read_pfm(path):
    """(width, height, rows) of a colour PFM; rows[r] is the r-th row from the TOP."""
    with open(path, "rb") as f:
        data = f.read()
    parts = []
    at = 0
    while len(parts) < 4:  # "PF", width, height, scale, separated by whitespace
        while data[at : at + 1].isspace():
            at += 1
        end = at
        while not data[end : end + 1].isspace():
            end += 1
        parts.append(data[at:end].decode("ascii"))
        at = end
    at += 1  # the single whitespace byte after the scale
    if parts[0] != "PF":
        raise ValueError(path + ": not a colour PFM")
    width, height, scale = int(parts[1]), int(parts[2]), float(parts[3])
    fmt = "<" if scale < 0 else ">"
    count = width * height * 3
    values = struct.unpack(fmt + "%df" % count, data[at : at + 4 * count])
    bottom_first = [values[r * width * 3 : (r + 1) * width * 3] for r in range(height)]
    return width, height, bottom_first[::-1]


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.stderr.write("check_exact_vs_brute: failed (%d): %s\n%s" % (r.returncode, " ".join(cmd), r.stderr))
        sys.exit(2)
    return r.stdout


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        at = argv.index("--")
        argv, extra = argv[:at], argv[at + 1 :]
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scene")
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--nusselt", default=os.path.join(here, "..", "build", "release", "localpass", "nusselt"))
    ap.add_argument("--width", type=int, default=48)
    ap.add_argument("--height", type=int, default=36)
    ap.add_argument("--samples", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--rel", type=float, default=1e-12)
    ap.add_argument("--keep", help="write the files into this folder and keep them")
    a = ap.parse_args(argv)

    # --camera is a render option; everything else after -- is a scene option of both commands.
    render_extra, scene_extra = [], []
    i = 0
    while i < len(extra):
        if extra[i] == "--camera" and i + 1 < len(extra):
            render_extra += extra[i : i + 2]
            i += 2
        else:
            scene_extra.append(extra[i])
            i += 1

    work = a.keep or tempfile.mkdtemp(prefix="nusselt-exact-vs-brute-")
    os.makedirs(work, exist_ok=True)
    try:
        prefix = os.path.join(work, "r")
        run([a.nusselt, "render", a.scene, "--direct", "--write-points", "--tolerance", "0",
             "--width", str(a.width), "--height", str(a.height), "--threads", str(a.threads),
             "--out", prefix] + render_extra + scene_extra)
        with open(prefix + ".json") as f:
            summary = json.load(f)
        if summary.get("gather") != "exact":
            sys.stderr.write("check_exact_vs_brute: the render's gather is %r, not exact\n" % summary.get("gather"))
            return 2
        with open(prefix + ".points.json") as f:
            points = json.load(f)
        if not points:
            sys.stderr.write("check_exact_vs_brute: no pixel sees a surface\n")
            return 2
        chosen = random.Random(a.seed).sample(points, min(a.samples, len(points)))
        query = os.path.join(work, "query.json")
        with open(query, "w") as f:
            json.dump([{"p": q["p"], "n": q["n"]} for q in chosen], f)
        brute = json.loads(run([a.nusselt, "irradiance", a.scene, "--points", query, "--direct",
                                "--brute-force"] + scene_extra))
        width, height, rows = read_pfm(prefix + ".irradiance.pfm")
        if (width, height) != (a.width, a.height):
            sys.stderr.write("check_exact_vs_brute: the PFM is %d x %d\n" % (width, height))
            return 2

        pfm_bound = 2.0 ** -24 * (1.0 + a.rel) + a.rel
        worst_points = worst_pfm = 0.0
        failures = []
        nonzero = 0
        for q, b in zip(chosen, brute["points"]):
            col, row = q["pixel"]
            pfm = rows[row][3 * col : 3 * col + 3]
            if any(h != 0.0 for h in b["H"]):
                nonzero += 1
            for k in range(3):
                hb, ho, hp = b["H"][k], q["H"][k], pfm[k]
                for got, bound, name in ((ho, a.rel, "points.json"), (hp, pfm_bound, "irradiance.pfm")):
                    d = abs(got - hb)
                    rel = d / abs(hb) if hb != 0.0 else (0.0 if d == 0.0 else float("inf"))
                    if name == "points.json":
                        worst_points = max(worst_points, rel)
                    else:
                        worst_pfm = max(worst_pfm, rel)
                    if d > bound * abs(hb):
                        failures.append("pixel (%d, %d) p %s n %s channel %d: %s %.17g, brute force %.17g (relative %.3g > %.3g)"
                                        % (col, row, q["p"], q["n"], k, name, got, hb, rel, bound))
        print("scene %s: %d x %d, %d polygons, %d patches, %d pixels see a surface; %d checked (seed %d), %d with H != 0"
              % (a.scene, a.width, a.height, summary["polygons"], summary["patches"], len(points),
                 len(chosen), a.seed, nonzero))
        print("  max relative difference, points.json H vs brute force:    %.3g (bound %.3g)" % (worst_points, a.rel))
        print("  max relative difference, irradiance.pfm vs brute force:   %.3g (bound %.3g = float rounding)" % (worst_pfm, pfm_bound))
        print("  render (exact, --direct) seconds_per_pixel:  %.6g  (%s threads)" % (summary["seconds_per_pixel"], a.threads or "all"))
        print("  brute force seconds_per_point:               %.6g  (1 thread, %d points)" % (brute["seconds_per_point"], len(chosen)))
        if nonzero == 0:
            failures.append("no checked point has H != 0: the check compares nothing")
        for f in failures[:20]:
            print("FAIL " + f)
        if failures:
            print("FAILED: %d comparisons" % len(failures))
            return 1
        print("OK")
        return 0
    finally:
        if not a.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
