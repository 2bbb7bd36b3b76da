#!/usr/bin/python3
"""scripts/check_report.py — checks a `nusselt-bench curves` report folder (what CI runs on the
--quick report; scripts/report.sh runs it after every report).

    scripts/check_report.py DIR

Checks, independently of bench/report/report.py (which wrote part of it):
  * every file of the report exists: curves.csv, curves.json, error_vs_time.csv, bound_ratios.csv,
    scaling.csv, run.json, microbench.json, equal_time.json, report.md, the plots curves.png,
    error_vs_time.png, bound_ratios.png, scaling.png, exact.png, and the error maps
    error_maps/BOUND_STOP.png for every method of curves.csv and error_maps/monte-carlo_N.png for
    the largest N of error_vs_time.csv;
  * the CSV files have exactly their header (issue 11's columns for curves.csv) and finite numbers
    in every numeric field; curves.json holds the same rows as curves.csv; the JSON files parse
    and have their required fields;
  * every PNG is a valid PNG: signature, IHDR first, every chunk's CRC, IEND last, and the IDAT
    stream inflates to exactly the size IHDR implies;
  * the must-show properties of conservative:guaranteed: max_rel_error <= tolerance at every
    tolerance, and patches_projected_fraction non-increasing with the tolerance.

Exit status: 0 all hold; 1 any fails (each failure printed as `check_report: PATH: reason`);
2 usage.
"""

import csv
import json
import math
import os
import struct
import sys
import zlib

CURVES = ["bound", "stop", "tolerance", "patches_projected_mean", "patches_projected_fraction",
          "voxels_projected_mean", "max_rel_error", "mean_rel_error", "p99_rel_error", "seconds",
          "bound_tightness"]
TIMES = ["method", "parameter", "seconds", "max_rel_error", "mean_rel_error", "p99_rel_error"]
RATIOS = ["bound", "ratio"]
SCALING = ["max_patch_size", "patches", "pass", "seconds_per_pixel", "patches_projected_mean"]
TEXT = {"bound", "stop", "method", "pass"}
RUN_FIELDS = ["command", "scene", "width", "height", "threads", "build", "tolerances", "methods",
              "mc_rays", "octree", "radiosity", "exact", "bound_study", "scaling", "stages",
              "stage_groups", "seconds_total"]
EQUAL_TIME_FIELDS = ["computed", "tolerance", "seconds", "max_rel_error",
                     "mc_max_rel_error_at_seconds", "ratio_mc_over_bounded",
                     "mc_rays_for_same_max_error", "bounded_lower_max_error_at_equal_time"]
PLOTS = ["curves.png", "error_vs_time.png", "bound_ratios.png", "scaling.png", "exact.png"]
GUARANTEED = ("conservative", "guaranteed")


class Checker:
    def __init__(self, d):
        self.d = d
        self.failures = []

    def fail(self, name, why):
        self.failures.append(f"{os.path.join(self.d, name)}: {why}")

    def path(self, name):
        p = os.path.join(self.d, name)
        if not os.path.isfile(p):
            self.fail(name, "missing")
            return None
        return p

    def csv(self, name, columns):
        """The rows of a CSV file with exactly these columns (numbers as floats), or None."""
        p = self.path(name)
        if p is None:
            return None
        with open(p, newline="") as f:
            rows = list(csv.reader(f))
        if not rows or rows[0] != columns:
            self.fail(name, f"line 1: the header is not {','.join(columns)}")
            return None
        out = []
        for line, r in enumerate(rows[1:], start=2):
            if len(r) != len(columns):
                self.fail(name, f"line {line}: {len(r)} fields, expected {len(columns)}")
                return None
            row = {}
            for k, v in zip(columns, r):
                if k in TEXT:
                    row[k] = v
                    continue
                try:
                    row[k] = float(v)
                except ValueError:
                    self.fail(name, f"line {line}: {k} '{v}' is not a number")
                    return None
                if not math.isfinite(row[k]):
                    self.fail(name, f"line {line}: {k} is not finite")
                    return None
            out.append(row)
        if not out:
            self.fail(name, "no rows")
        return out

    def json(self, name, fields=()):
        p = self.path(name)
        if p is None:
            return None
        try:
            with open(p) as f:
                v = json.load(f)
        except (json.JSONDecodeError, UnicodeDecodeError) as e:
            self.fail(name, f"not JSON: {e}")
            return None
        missing = [k for k in fields if not isinstance(v, dict) or k not in v]
        if missing:
            self.fail(name, "missing fields " + ", ".join(missing))
        return v

    def png(self, name):
        p = self.path(name)
        if p is None:
            return
        why = png_problem(open(p, "rb").read())
        if why:
            self.fail(name, why)


def png_problem(data):
    """Why data is not a valid PNG, or "" when it is."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return "not a PNG (bad signature)"
    pos, chunks, idat = 8, [], b""
    while pos < len(data):
        if pos + 12 > len(data):
            return f"truncated chunk at byte {pos}"
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if len(body) != length or pos + 12 + length > len(data):
            return f"truncated {kind!r} chunk at byte {pos}"
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        if zlib.crc32(kind + body) & 0xFFFFFFFF != crc:
            return f"bad CRC in the {kind!r} chunk at byte {pos}"
        chunks.append((kind, body))
        if kind == b"IDAT":
            idat += body
        pos += 12 + length
        if kind == b"IEND":
            break
    if not chunks or chunks[0][0] != b"IHDR" or len(chunks[0][1]) != 13:
        return "the first chunk is not a 13-byte IHDR"
    if chunks[-1][0] != b"IEND" or pos != len(data):
        return "does not end with IEND"
    w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", chunks[0][1])
    channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}.get(colour)
    if w == 0 or h == 0 or channels is None or depth not in (1, 2, 4, 8, 16):
        return f"bad IHDR ({w} x {h}, depth {depth}, colour type {colour})"
    try:
        raw = zlib.decompress(idat)
    except zlib.error as e:
        return f"the image data does not inflate: {e}"
    if interlace == 0:
        expected = h * (1 + (w * channels * depth + 7) // 8)
        if len(raw) != expected:
            return f"the image data is {len(raw)} bytes, IHDR implies {expected}"
    return ""


def check(d):
    c = Checker(d)
    curves = c.csv("curves.csv", CURVES)
    times = c.csv("error_vs_time.csv", TIMES)
    c.csv("bound_ratios.csv", RATIOS)
    c.csv("scaling.csv", SCALING)
    c.json("run.json", RUN_FIELDS)
    c.json("microbench.json", ["benchmarks"])
    c.json("equal_time.json", EQUAL_TIME_FIELDS)
    cj = c.json("curves.json")
    if cj is not None and curves is not None:
        if not isinstance(cj, list) or len(cj) != len(curves):
            c.fail("curves.json", f"not a list of the {len(curves)} rows of curves.csv")
        else:
            for i, (j, r) in enumerate(zip(cj, curves)):
                missing = [k for k in CURVES if not isinstance(j, dict) or k not in j]
                if missing:
                    c.fail("curves.json", f"row {i}: missing {', '.join(missing)}")
                    break
                if any(j[k] != r[k] if k in TEXT else
                       not math.isclose(float(j[k]), r[k], rel_tol=1e-9, abs_tol=1e-300)
                       for k in CURVES):
                    c.fail("curves.json", f"row {i} differs from curves.csv line {i + 2}")
                    break
    p = c.path("report.md")
    if p is not None and os.path.getsize(p) == 0:
        c.fail("report.md", "empty")
    for name in PLOTS:
        c.png(name)
    if curves is not None:
        for m in dict.fromkeys((r["bound"], r["stop"]) for r in curves):
            c.png(os.path.join("error_maps", f"{m[0]}_{m[1]}.png"))
        g = sorted((r for r in curves if (r["bound"], r["stop"]) == GUARANTEED),
                   key=lambda r: r["tolerance"])
        if not g:
            c.fail("curves.csv", "no conservative:guaranteed rows")
        for r in g:
            if r["max_rel_error"] > r["tolerance"]:
                c.fail("curves.csv", f"conservative:guaranteed at tolerance {r['tolerance']:g}: "
                                     f"max_rel_error {r['max_rel_error']:.6g} > the tolerance")
        for a, b in zip(g, g[1:]):
            if b["patches_projected_fraction"] > a["patches_projected_fraction"]:
                c.fail("curves.csv", "conservative:guaranteed patches_projected_fraction "
                                     f"increases from {a['patches_projected_fraction']:.6g} at "
                                     f"tolerance {a['tolerance']:g} to "
                                     f"{b['patches_projected_fraction']:.6g} at "
                                     f"{b['tolerance']:g}")
    if times is not None:
        mc = [int(r["parameter"]) for r in times if r["method"] == "monte-carlo"]
        if not mc:
            c.fail("error_vs_time.csv", "no monte-carlo rows")
        else:
            c.png(os.path.join("error_maps", f"monte-carlo_{max(mc)}.png"))
    return c.failures


def main(argv):
    if len(argv) != 2 or argv[1].startswith("-"):
        print("usage: check_report.py DIR", file=sys.stderr)
        return 2
    if not os.path.isdir(argv[1]):
        print(f"check_report: {argv[1]}: not a folder", file=sys.stderr)
        return 1
    failures = check(argv[1])
    for f in failures:
        print(f"check_report: {f}", file=sys.stderr)
    if failures:
        print(f"check_report: {argv[1]}: {len(failures)} failure(s)", file=sys.stderr)
        return 1
    print(f"check_report: {argv[1]}: every file exists and parses; conservative:guaranteed "
          "holds max_rel_error <= tolerance and a non-increasing patches_projected_fraction")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
