#!/usr/bin/python3
"""bench/test/check_report_test.py — scripts/check_report.py accepts a well-formed report folder
and rejects each kind of defect it promises to catch (exit 1, naming the file).

    check_report_test.py PATH/TO/check_report.py

The folder is written here from scratch (tables in the columns of issue 11, PNGs encoded here with
zlib), not taken from a run, so every case is decided by what the checker reads.
"""

import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

CURVES = ("bound,stop,tolerance,patches_projected_mean,patches_projected_fraction,"
          "voxels_projected_mean,max_rel_error,mean_rel_error,p99_rel_error,seconds,"
          "bound_tightness")
METHODS = [("eq7", "paper"), ("conservative", "guaranteed")]
TOLERANCES = [0.1, 0.2, 0.5]


def png(w, h):
    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body +
                struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))
    raw = b"".join(b"\x00" + bytes(3 * w) for _ in range(h))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def curve_rows():
    rows = []
    for b, s in METHODS:
        for i, t in enumerate(TOLERANCES):
            # fraction falls with the tolerance, error below it
            rows.append({"bound": b, "stop": s, "tolerance": t, "patches_projected_mean": 900 - 100 * i,
                         "patches_projected_fraction": 0.9 - 0.1 * i, "voxels_projected_mean": 40.0,
                         "max_rel_error": t / 3, "mean_rel_error": t / 10, "p99_rel_error": t / 4,
                         "seconds": 1.5, "bound_tightness": 0.3})
    return rows


def write_report(d, rows):
    cols = CURVES.split(",")
    os.makedirs(os.path.join(d, "error_maps"), exist_ok=True)
    with open(os.path.join(d, "curves.csv"), "w") as f:
        f.write(CURVES + "\n")
        for r in rows:
            f.write(",".join(str(r[c]) for c in cols) + "\n")
    with open(os.path.join(d, "curves.json"), "w") as f:
        json.dump(rows, f)
    with open(os.path.join(d, "error_vs_time.csv"), "w") as f:
        f.write("method,parameter,seconds,max_rel_error,mean_rel_error,p99_rel_error\n")
        for n in (16, 64):
            f.write(f"monte-carlo,{n},0.1,0.5,0.1,0.4\n")
    with open(os.path.join(d, "bound_ratios.csv"), "w") as f:
        f.write("bound,ratio\neq7,0.001\n")
    with open(os.path.join(d, "scaling.csv"), "w") as f:
        f.write("max_patch_size,patches,pass,seconds_per_pixel,patches_projected_mean\n"
                "4,1406,exact,0.03,1700\n")
    run = {k: 0 for k in ("command", "scene", "width", "height", "threads", "build", "tolerances",
                          "methods", "mc_rays", "octree", "radiosity", "exact", "bound_study",
                          "scaling", "stages", "stage_groups", "seconds_total")}
    with open(os.path.join(d, "run.json"), "w") as f:
        json.dump(run, f)
    with open(os.path.join(d, "microbench.json"), "w") as f:
        json.dump({"benchmarks": []}, f)
    with open(os.path.join(d, "equal_time.json"), "w") as f:
        json.dump({k: 1 for k in ("computed", "tolerance", "seconds", "max_rel_error",
                                  "mc_max_rel_error_at_seconds", "ratio_mc_over_bounded",
                                  "mc_rays_for_same_max_error",
                                  "bounded_lower_max_error_at_equal_time")}, f)
    with open(os.path.join(d, "report.md"), "w") as f:
        f.write("# report\n")
    for name in ("curves.png", "error_vs_time.png", "bound_ratios.png", "scaling.png",
                 "exact.png", "error_maps/eq7_paper.png", "error_maps/conservative_guaranteed.png",
                 "error_maps/monte-carlo_64.png"):
        with open(os.path.join(d, name), "wb") as f:
            f.write(png(3, 2))


def main(argv):
    checker = argv[1]
    failures = []
    base = tempfile.mkdtemp(prefix="check_report_test.")

    def run(name, mutate, want):
        d = os.path.join(base, name)
        rows = curve_rows()
        mutate_rows = mutate.get("rows")
        if mutate_rows:
            mutate_rows(rows)
        write_report(d, rows)
        if mutate.get("files"):
            mutate["files"](d)
        p = subprocess.run([sys.executable, checker, d], capture_output=True, text=True)
        ok = p.returncode == want and (want == 0 or mutate["names"] in p.stderr)
        print(f"{'ok  ' if ok else 'FAIL'} {name}: exit {p.returncode} (want {want})"
              + ("" if ok else "\n" + p.stderr))
        if not ok:
            failures.append(name)

    def g(rows, t):
        return next(r for r in rows if r["stop"] == "guaranteed" and r["tolerance"] == t)

    def trunc(path):
        def f(d):
            data = open(os.path.join(d, path), "rb").read()
            open(os.path.join(d, path), "wb").write(data[:-5])
        return f

    def flip_byte(path, at):
        def f(d):
            data = bytearray(open(os.path.join(d, path), "rb").read())
            data[at] ^= 1
            open(os.path.join(d, path), "wb").write(bytes(data))
        return f

    run("valid", {}, 0)
    run("error above the tolerance",
        {"rows": lambda rows: g(rows, 0.2).update(max_rel_error=0.2000001), "names": "curves.csv"},
        1)
    run("fraction increasing",
        {"rows": lambda rows: g(rows, 0.5).update(patches_projected_fraction=0.85),
         "names": "curves.csv"}, 1)
    run("missing file", {"files": lambda d: os.remove(os.path.join(d, "scaling.png")),
                         "names": "scaling.png: missing"}, 1)
    run("missing error map",
        {"files": lambda d: os.remove(os.path.join(d, "error_maps", "conservative_guaranteed.png")),
         "names": "conservative_guaranteed.png: missing"}, 1)
    run("truncated PNG", {"files": trunc("exact.png"), "names": "exact.png"}, 1)
    run("bad PNG CRC", {"files": flip_byte("curves.png", 20), "names": "curves.png"}, 1)
    run("missing column",
        {"files": lambda d: open(os.path.join(d, "curves.csv"), "w").write(
            CURVES.replace(",bound_tightness", "") + "\n"), "names": "curves.csv"}, 1)
    run("JSON not parsing",
        {"files": lambda d: open(os.path.join(d, "equal_time.json"), "w").write("{"),
         "names": "equal_time.json"}, 1)
    run("curves.json differs",
        {"files": lambda d: open(os.path.join(d, "curves.json"), "w").write("[]"),
         "names": "curves.json"}, 1)
    shutil.rmtree(base)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
