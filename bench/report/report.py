#!/usr/bin/python3
"""bench/report/report.py — plots and report.md of a `nusselt-bench curves` run.

    report.py DIR            plots (curves.png, error_vs_time.png, bound_ratios.png, scaling.png)
                             and DIR/report.md from the tables of DIR; exit 1 when a table is
                             missing or malformed, or a must-show property fails
    report.py DIR --check    only read and check the tables (no plots): what CI runs

The tables and their columns are listed in bench/src/curves/curves_command.h. Every number the
report states is computed here from those tables; nothing is typed in by hand except the paper's
own figures (PAPER below), which are quoted as the paper states them.
"""

import csv
import json
import math
import os
import re
import subprocess
import sys

# The paper's reported point (its §5, figure 7): at tolerance 20 % about 1,200 of its 2,985
# patches (40 %) were projected per pixel, with a maximum image error of 2 %.
PAPER = {"tolerance": 0.2, "patches": 1200, "scene_patches": 2985, "fraction": 0.40,
         "max_error": 0.02}
CURVE_COLUMNS = ["bound", "stop", "tolerance", "patches_projected_mean",
                 "patches_projected_fraction", "voxels_projected_mean", "max_rel_error",
                 "mean_rel_error", "p99_rel_error", "seconds", "bound_tightness"]
TIME_COLUMNS = ["method", "parameter", "seconds", "max_rel_error", "mean_rel_error",
                "p99_rel_error"]
GUARANTEED = "conservative:guaranteed"


class BadTable(Exception):
    pass


def read_csv(path, columns):
    if not os.path.isfile(path):
        raise BadTable(f"{path}: missing")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or rows[0] != columns:
        raise BadTable(f"{path}:1: header is not {','.join(columns)}")
    out = []
    for i, r in enumerate(rows[1:], start=2):
        if len(r) != len(columns):
            raise BadTable(f"{path}:{i}: {len(r)} fields, expected {len(columns)}")
        row = {}
        for k, v in zip(columns, r):
            if k in ("bound", "stop", "method", "pass"):
                row[k] = v
            else:
                try:
                    row[k] = float(v)
                except ValueError:
                    raise BadTable(f"{path}:{i}: {k} '{v}' is not a number")
                if not math.isfinite(row[k]):
                    raise BadTable(f"{path}:{i}: {k} is not finite")
        out.append(row)
    return out


def read_json(path):
    if not os.path.isfile(path):
        raise BadTable(f"{path}: missing")
    try:
        with open(path) as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise BadTable(f"{path}:{e.lineno}: {e.msg}")


def png_ok(path):
    if not os.path.isfile(path):
        raise BadTable(f"{path}: missing")
    with open(path, "rb") as f:
        if f.read(8) != b"\x89PNG\r\n\x1a\n":
            raise BadTable(f"{path}: not a PNG file")


def load(d):
    t = {}
    t["curves"] = read_csv(os.path.join(d, "curves.csv"), CURVE_COLUMNS)
    t["curves_json"] = read_json(os.path.join(d, "curves.json"))
    if len(t["curves_json"]) != len(t["curves"]):
        raise BadTable(f"{d}/curves.json: {len(t['curves_json'])} rows, curves.csv has "
                       f"{len(t['curves'])}")
    t["times"] = read_csv(os.path.join(d, "error_vs_time.csv"), TIME_COLUMNS)
    t["ratios"] = read_csv(os.path.join(d, "bound_ratios.csv"), ["bound", "ratio"])
    t["scaling"] = read_csv(os.path.join(d, "scaling.csv"),
                            ["max_patch_size", "patches", "pass", "seconds_per_pixel",
                             "patches_projected_mean"])
    t["run"] = read_json(os.path.join(d, "run.json"))
    mb = os.path.join(d, "microbench.json")
    t["micro"] = read_json(mb) if os.path.exists(mb) else None
    png_ok(os.path.join(d, "exact.png"))
    for name in os.listdir(os.path.join(d, "error_maps")):
        png_ok(os.path.join(d, "error_maps", name))
    if not t["curves"]:
        raise BadTable(f"{d}/curves.csv: no rows")
    return t


def methods_of(curves):
    seen = []
    for r in curves:
        m = f"{r['bound']}:{r['stop']}"
        if m not in seen:
            seen.append(m)
    return seen


def rows_of(curves, method):
    return sorted((r for r in curves if f"{r['bound']}:{r['stop']}" == method),
                  key=lambda r: r["tolerance"])


def must_show(t):
    """The issue's must-show properties that the tables decide: (name, passed, detail)."""
    out = []
    g = rows_of(t["curves"], GUARANTEED)
    if g:
        bad = [r for r in g if r["max_rel_error"] > r["tolerance"]]
        out.append(("conservative:guaranteed max_rel_error <= tolerance at every tolerance",
                    not bad, ", ".join(f"{r['tolerance']:g}: {r['max_rel_error']:.4g}" for r in g)))
        inc = [(a, b) for a, b in zip(g, g[1:])
               if b["patches_projected_fraction"] > a["patches_projected_fraction"]]
        out.append(("conservative:guaranteed patches_projected_fraction non-increasing in the "
                    "tolerance", not inc,
                    ", ".join(f"{r['tolerance']:g}: {r['patches_projected_fraction']:.4f}"
                              for r in g)))
    return out


# ---- Equal-time comparison with Monte Carlo ----

def loglog_fit(xs, ys):
    """Least-squares line through (log x, log y): (a, b) with log y = a + b log x."""
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    n = len(lx)
    mx, my = sum(lx) / n, sum(ly) / n
    sxx = sum((x - mx) ** 2 for x in lx)
    b = sum((x - mx) * (y - my) for x, y in zip(lx, ly)) / sxx if sxx > 0 else 0.0
    return my - b * mx, b


def loglog_interp(xs, ys, x):
    """y at x by piecewise-linear interpolation in log-log; outside the range by the least-squares
    power law of all points. Returns (y, how) with how 'interpolated' or 'extrapolated'."""
    pts = sorted(zip(xs, ys))
    if pts[0][0] <= x <= pts[-1][0]:
        for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
            if x0 <= x <= x1:
                if x1 == x0:
                    return y0, "interpolated"
                f = (math.log(x) - math.log(x0)) / (math.log(x1) - math.log(x0))
                return math.exp(math.log(y0) + f * (math.log(y1) - math.log(y0))), "interpolated"
    a, b = loglog_fit(xs, ys)
    return math.exp(a + b * math.log(x)), "extrapolated"


def tail_power_law(ns, errs):
    """The power law e = e_last (n / n_last)^b through Monte Carlo's last two runs, b clamped to
    <= 0 (its expected error does not grow with N): the regime a longer run continues, where the
    least-squares fit over all runs would carry the steeper fall of its first, noise-dominated
    ray counts. Returns (n_last, e_last, b)."""
    (n0, e0), (n1, e1) = sorted(zip(ns, errs))[-2:]
    b = (math.log(e1) - math.log(e0)) / (math.log(n1) - math.log(n0)) if n1 > n0 else 0.0
    return n1, e1, min(b, 0.0)


def mc_error_at(ns, errs, n):
    """Monte Carlo's error at n rays: log-log interpolation between its runs, beyond the largest
    by tail_power_law, below the smallest by the least-squares power law. Returns (e, how)."""
    if n > max(ns):
        n1, e1, b = tail_power_law(ns, errs)
        return e1 * (n / n1) ** b, (f"extrapolated beyond its largest N ({int(n1)}) along its last "
                                    f"two runs (N^{b:.2f})")
    return loglog_interp(ns, errs, n)


def equal_time(t):
    """At the wall time T of conservative:guaranteed at the tolerance nearest 0.2: its max error E,
    Monte Carlo's max error at time T on its error-vs-time curve (log-log), their ratio, and the N
    Monte Carlo needs to reach E (on its error-vs-N curve, log-log). None without a guaranteed row
    or with fewer than two Monte Carlo runs."""
    g = rows_of(t["curves"], GUARANTEED)
    mc = sorted((r for r in t["times"] if r["method"] == "monte-carlo"),
                key=lambda r: r["parameter"])
    mc = [r for r in mc if r["max_rel_error"] > 0 and r["seconds"] > 0]
    if not g or len(mc) < 2:
        return None
    ref = min(g, key=lambda r: abs(r["tolerance"] - 0.2))
    T, E = ref["seconds"], ref["max_rel_error"]
    secs = [r["seconds"] for r in mc]
    ns = [r["parameter"] for r in mc]
    errs = [r["max_rel_error"] for r in mc]
    # Monte Carlo's max error at time T. Within the time span of its runs (and when its times grow
    # with N, i.e. are not all overhead), piecewise-linear in (log seconds, log error) between
    # them. Outside it, or when short runs are dominated by the frame's fixed cost (primary rays,
    # threads) so that time says little about N: the affine time model seconds = a + c N (least
    # squares over the runs; one ray cast per sample), N_T = (T - a) / c, and the error at N_T on
    # the error-vs-N curve (interpolated, else the least-squares power law); the report says which.
    increasing = all(s1 > s0 for s0, s1 in zip(secs, secs[1:]))
    if increasing and secs[0] <= T <= secs[-1]:
        mc_err, _ = loglog_interp(secs, errs, T)
        mc_mean, _ = loglog_interp(secs, [max(r["mean_rel_error"], 1e-300) for r in mc], T)
        n_t, _ = loglog_interp(secs, ns, T)
        how_t = "interpolated in log-log on its error-vs-time curve"
    else:
        mn, ms = sum(ns) / len(ns), sum(secs) / len(secs)
        snn = sum((n - mn) ** 2 for n in ns)
        c = sum((n - mn) * (x - ms) for n, x in zip(ns, secs)) / snn if snn > 0 else 0.0
        if c <= 0:
            c = ms / mn
        a0 = max(0.0, ms - c * mn)
        n_t = max((T - a0) / c, ns[0] if T < a0 else 1.0)
        mc_err, how_n = mc_error_at(ns, errs, n_t)
        mc_mean, _ = mc_error_at(ns, [max(r["mean_rel_error"], 1e-300) for r in mc], n_t)
        how_t = (f"from the time model seconds = {a0:.3g} + {c:.3g} N (least squares over its "
                 f"runs), at N = {n_t:,.0f}, {how_n} in log-log on its error-vs-N curve"
                 + (" (T is below its fixed cost: taken at its smallest N, in its favour)"
                    if T < a0 else ""))
    res = {"tolerance": ref["tolerance"], "seconds": T, "max_error": E, "n_at_time": n_t,
           "mean_error": ref["mean_rel_error"], "mc_max_error": mc_err, "mc_mean_error": mc_mean,
           "time_how": how_t, "mc_seconds_range": [min(secs), max(secs)]}
    res["ratio"] = mc_err / E if E > 0 else math.inf
    a, b = loglog_fit(ns, errs)
    res["mc_slope"] = b
    if E <= 0:
        res["n_needed"], res["n_how"] = math.inf, "the bounded pass is exact here"
    elif min(errs) <= E:
        # The smallest N whose max error is at or below E, refined by log-log interpolation.
        pts = list(zip(ns, errs))
        for (n0, e0), (n1, e1) in zip(pts, pts[1:]):
            if e0 > E >= e1:
                f = (math.log(E) - math.log(e0)) / (math.log(e1) - math.log(e0))
                res["n_needed"] = math.exp(math.log(n0) + f * (math.log(n1) - math.log(n0)))
                break
        else:
            res["n_needed"] = next(n for n, e in pts if e <= E)
        res["n_how"] = "interpolated between the measured ray counts"
    else:
        n1, e1, bt = tail_power_law(ns, errs)
        if bt < 0:
            res["n_needed"] = n1 * (E / e1) ** (1.0 / bt)
            res["n_how"] = (f"not reached by the largest N measured ({int(n1)}, max error "
                            f"{pct(e1)}); extrapolated along its last two runs, max error ~ "
                            f"N^{bt:.2f}")
        else:
            res["n_needed"], res["n_how"] = math.inf, (
                f"never, on these runs: its max error does not fall between its last two ray "
                f"counts ({pct(e1)} at N = {int(n1)})")
    if math.isfinite(res["n_needed"]):
        # Time is affine in N (one ray cast per sample): beyond the runs, the last one scaled.
        res["n_seconds"] = (loglog_interp(ns, secs, res["n_needed"])[0]
                            if res["n_needed"] <= ns[-1] else secs[-1] * res["n_needed"] / ns[-1])
    else:
        res["n_seconds"] = math.inf
    res["holds"] = res["ratio"] > 1
    # A max error that all but stops falling (an unbiased estimator's falls as N^-0.5, by half
    # over the last 4x of N): at the worst pixel Monte Carlo converges to something other than
    # the exact image (a bias of one of the two there).
    means = [max(r["mean_rel_error"], 1e-300) for r in mc]
    _, _, b_max = tail_power_law(ns, errs)
    _, _, b_mean = tail_power_law(ns, means)
    res["mc_max_error_stalls"] = b_max > -0.15
    res["mc_tail_slopes"] = [b_max, b_mean]
    return res


def equal_time_json(eq):
    """equal_time's result as the JSON object of equal_time.json (infinities as null)."""
    if eq is None:
        return {"computed": False,
                "why": "no conservative:guaranteed row or fewer than two Monte Carlo runs"}
    fin = lambda x: x if math.isfinite(x) else None
    return {"computed": True,
            "method": GUARANTEED, "tolerance": eq["tolerance"],
            "seconds": eq["seconds"], "max_rel_error": eq["max_error"],
            "mean_rel_error": eq["mean_error"],
            "mc_max_rel_error_at_seconds": eq["mc_max_error"],
            "mc_mean_rel_error_at_seconds": eq["mc_mean_error"],
            "mc_rays_at_seconds": eq["n_at_time"],
            "mc_at_seconds_how": eq["time_how"],
            "mc_seconds_measured": eq["mc_seconds_range"],
            "ratio_mc_over_bounded": fin(eq["ratio"]),
            "mc_rays_for_same_max_error": fin(eq["n_needed"]),
            "mc_rays_for_same_max_error_how": eq["n_how"],
            "mc_seconds_for_same_max_error": fin(eq["n_seconds"]),
            "mc_max_error_slope_in_n": eq["mc_slope"],
            "mc_max_error_stalls": eq["mc_max_error_stalls"],
            "mc_last_two_runs_slopes_max_mean": eq["mc_tail_slopes"],
            "bounded_lower_max_error_at_equal_time": eq["holds"]}


# ---- Plots ----

def plots(d, t):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curves, run = t["curves"], t["run"]
    patches = run["octree"]["patches"]
    markers = ["o", "s", "^", "D", "v", "P"]

    # Figure 7: patches projected and max error vs tolerance.
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.3))
    for i, m in enumerate(methods_of(curves)):
        rs = rows_of(curves, m)
        tol = [100 * r["tolerance"] for r in rs]
        a1.plot(tol, [100 * r["patches_projected_fraction"] for r in rs], marker=markers[i % 6],
                label=m)
        a2.plot(tol, [100 * r["max_rel_error"] for r in rs], marker=markers[i % 6], label=m)
    a1.plot([100 * PAPER["tolerance"]], [100 * PAPER["fraction"]], "k*", ms=14,
            label=f"paper: ~{PAPER['patches']:,} of {PAPER['scene_patches']:,} patches")
    a2.plot([100 * PAPER["tolerance"]], [100 * PAPER["max_error"]], "k*", ms=14,
            label="paper: 2 % max error")
    tmax = max(100 * r["tolerance"] for r in curves)
    a2.plot([0, tmax], [0, tmax], "k:", lw=1, label="error = tolerance")
    a1.set_xlabel("tolerance (%)")
    # GatherStats::patches_projected counts distinct patches taken from the leaves' BSPs
    # (octree/gather.h), however many pieces the BSP split them into.
    a1.set_ylabel(f"patches projected per pixel (% of the {patches:,} patches)")
    a1.set_title("Patches projected per pixel")
    a2.set_xlabel("tolerance (%)")
    a2.set_ylabel("max relative image error (%)")
    a2.set_title("Maximum image error")
    for a in (a1, a2):
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(f"Tolerance curves (paper fig. 7), {run['scene']}, {run['width']}x{run['height']}")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "curves.png"), dpi=120)
    plt.close(fig)

    # Error vs time, log-log.
    fig, ax = plt.subplots(figsize=(7.5, 5))
    mc = sorted((r for r in t["times"] if r["method"] == "monte-carlo"),
                key=lambda r: r["parameter"])
    series = [("monte-carlo", mc)] + [
        (m, sorted((r for r in t["times"] if r["method"] == m), key=lambda r: r["seconds"]))
        for m in methods_of(curves)]
    for i, (name, rs) in enumerate(series):
        rs = [r for r in rs if r["seconds"] > 0]
        if not rs:
            continue
        xs = [r["seconds"] for r in rs]
        line, = ax.plot(xs, [max(r["max_rel_error"], 1e-9) for r in rs], marker=markers[i % 6],
                        label=f"{name} max")
        ax.plot(xs, [max(r["mean_rel_error"], 1e-9) for r in rs], marker=markers[i % 6],
                ls="--", color=line.get_color(), alpha=0.6, label=f"{name} mean")
        if name == "monte-carlo":
            for r in rs:
                ax.annotate(f"N={int(r['parameter'])}", (r["seconds"], r["max_rel_error"]),
                            fontsize=7, xytext=(3, 3), textcoords="offset points")
    eq = equal_time(t)
    if eq:
        ax.axvline(eq["seconds"], color="gray", lw=0.8, ls=":")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time of the frame's pixels (s)")
    ax.set_ylabel("relative image error")
    ax.set_title("Error vs time: Monte Carlo (N rays/pixel) and the error-bounded pass")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "error_vs_time.png"), dpi=120)
    plt.close(fig)

    # Bound study histograms.
    kinds = [k for k in ("eq7", "eq8", "conservative") if any(r["bound"] == k for r in t["ratios"])]
    fig, axes = plt.subplots(1, max(1, len(kinds)), figsize=(4 * max(1, len(kinds)), 3.6),
                             sharey=True, squeeze=False)
    for ax, k in zip(axes[0], kinds):
        vals = [r["ratio"] for r in t["ratios"] if r["bound"] == k]
        pos = [math.log10(v) for v in vals if v > 0]
        zeros = len(vals) - len(pos)
        ax.hist(pos, bins=40, color="tab:blue")
        ax.axvline(0, color="red", lw=1, label="contributed = bound")
        ax.set_title(f"{k} ({len(vals):,} voxels, {zeros:,} with 0)", fontsize=9)
        ax.set_xlabel("log10(contributed / bound) per projected voxel")
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel("voxels")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "bound_ratios.png"), dpi=120)
    plt.close(fig)

    # Scaling.
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    for name in sorted({r["pass"] for r in t["scaling"]}):
        rs = sorted((r for r in t["scaling"] if r["pass"] == name), key=lambda r: r["patches"])
        a1.plot([r["patches"] for r in rs], [r["seconds_per_pixel"] for r in rs], marker="o",
                label=name)
        a2.plot([r["patches"] for r in rs], [r["patches_projected_mean"] for r in rs], marker="o",
                label=name)
    ns = sorted({r["patches"] for r in t["scaling"]})
    if len(ns) > 1:
        base = [r for r in t["scaling"] if r["patches"] == ns[0] and r["pass"] == "exact"]
        if base:
            s0 = base[0]["seconds_per_pixel"]
            a1.plot(ns, [s0 * n / ns[0] for n in ns], "k:", lw=1, label="O(n)")
            a1.plot(ns, [s0 * (n / ns[0]) ** 2 for n in ns], "k--", lw=1, label="O(n²)")
    for a in (a1, a2):
        a.set_xscale("log")
        a.set_yscale("log")
        a.set_xlabel("patches in the scene")
        a.grid(alpha=0.3, which="both")
        a.legend(fontsize=8)
    a1.set_ylabel("seconds per pixel (one thread)")
    a2.set_ylabel("patches projected per pixel")
    fig.suptitle("Scaling with the patch count")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "scaling.png"), dpi=120)
    plt.close(fig)


# ---- The report ----

def machine():
    cpu, cores = "unknown", os.cpu_count()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return cpu, cores


def git_commit():
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        c = subprocess.run(["git", "-C", here, "rev-parse", "HEAD"], capture_output=True,
                           text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", here, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        return c + (" (with uncommitted changes)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def pct(x):
    return f"{100 * x:.3g} %"


def table(header, rows):
    s = "| " + " | ".join(header) + " |\n|" + "---|" * len(header) + "\n"
    for r in rows:
        s += "| " + " | ".join(str(c) for c in r) + " |\n"
    return s


def bound_summary(t):
    out = {}
    for k in ("eq7", "eq8", "conservative"):
        v = sorted(r["ratio"] for r in t["ratios"] if r["bound"] == k)
        if v:
            out[k] = {"n": len(v), "mean": sum(v) / len(v), "median": v[len(v) // 2],
                      "max": v[-1], "over": sum(1 for x in v if x > 1.0)}
    return out


def report(d, t, checks):
    run, curves = t["run"], t["curves"]
    cpu, cores = machine()
    patches = run["octree"]["patches"]
    L = []
    L.append(f"# Tolerance curves of the error-bounded local pass ({run['scene']})\n")
    L.append("Generated by `bench/report/report.py` from the tables of `nusselt-bench curves`; "
             "every number below is computed from those tables.\n")
    L.append("## Set-up\n")
    L.append(table(["", ""], [
        ["command", f"`{run['command']}`"],
        ["git commit", git_commit()],
        ["machine", f"{cpu}, {cores} hardware threads (the run used {run['threads']})"],
        ["compiler and flags", run["build"]],
        ["scene", f"{run['scene']}: {run['faces']:,} faces, {patches:,} patches, "
                  f"{run['octree']['leaves']:,} octree leaves (depth {run['octree']['depth']}); "
                  f"max patch size {run['octree']['max_patch_size']} m, energy threshold "
                  f"{run['octree']['energy_threshold']}, max level {run['octree']['max_level']}"],
        ["image", f"{run['width']} x {run['height']}, one primary ray per pixel (the centre)"],
        ["global pass", f"{run['radiosity']['iterations']} Gauss-Seidel sweeps, residual "
                        f"{run['radiosity']['residual']:.2g}, "
                        f"{run['radiosity']['seconds_total']:.1f} s"],
        ["whole run", f"{run['seconds_total']:.1f} s"],
    ]))
    o = run["octree"]
    if run.get("quick"):
        L.append(f"\n**This is a --quick run** (CI's size): a {run['width']} x {run['height']} "
                 f"image, {len(run['tolerances'])} tolerances, and a coarser octree than the full "
                 f"report's: max patch size {o['max_patch_size']:g} m and energy threshold "
                 f"{o['energy_threshold']:g} (the defaults are {o.get('default_max_patch_size', 1):g} m "
                 f"and {o.get('default_energy_threshold', 20):g}), so {o['patches']:,} patches in "
                 f"{o['voxels']:,} voxels. With so few voxels the error-bounded pass has little to "
                 "skip: its figures show that the tables and checks work, not the paper's "
                 "savings; run the full report for those.\n")
    elif (o["max_patch_size"], o["energy_threshold"]) != (o.get("default_max_patch_size", 1.0),
                                                          o.get("default_energy_threshold", 20.0)):
        L.append(f"\nThe octree is not the default: max patch size {o['max_patch_size']:g} m, "
                 f"energy threshold {o['energy_threshold']:g}.\n")
    if run.get("stage_groups"):
        total = run["seconds_total"]
        L.append("\nWhere the wall time of this run went (run.json `stages` has every stage; the "
                 "report script's own time is not in it):\n")
        L.append(table(["stage", "runs", "seconds", "share"],
                       [[g["group"], g["stages"], f"{g['seconds']:.1f}",
                         pct(g["seconds"] / total) if total > 0 else "-"]
                        for g in run["stage_groups"]]))
    L.append("\nErrors are per pixel, relative to the exact image B = E + rho H where it is > 0 "
             "(the largest over the channels), over the pixels that see a surface. Times are the "
             "wall time of the frame's pixels (the global pass, octree and ray-casting structures "
             "are shared by every method and not counted).\n")

    L.append("## Must-show checks\n")
    L.append(table(["property", "holds", "values"],
                   [[n, "yes" if ok else "**NO**", v] for n, ok, v in checks]))

    # Figure 7.
    L.append("\n## Tolerance curves (paper figure 7)\n")
    L.append("![tolerance curves](curves.png)\n")
    L.append(table(["method", "tolerance", "patches/pixel", "fraction", "voxels/pixel",
                    "max err", "mean err", "p99 err", "seconds", "bound tightness"],
                   [[f"{r['bound']}:{r['stop']}", f"{r['tolerance']:g}",
                     f"{r['patches_projected_mean']:.1f}", pct(r["patches_projected_fraction"]),
                     f"{r['voxels_projected_mean']:.1f}", pct(r["max_rel_error"]),
                     pct(r["mean_rel_error"]), pct(r["p99_rel_error"]), f"{r['seconds']:.2f}",
                     f"{r['bound_tightness']:.3g}"] for r in curves]))
    ex = run["exact"]
    L.append(f"\nThe exact pass: {ex['patches_projected_mean']:.1f} patches projected per pixel "
             f"({pct(ex['patches_projected_mean'] / patches)} of the scene), "
             f"{ex['voxels_projected_mean']:.1f} voxels, {ex['seconds']:.2f} s.\n")

    # Findings.
    L.append("## Findings\n")
    near = {m: min(rows_of(curves, m), key=lambda r: abs(r["tolerance"] - 0.2))
            for m in methods_of(curves)}
    parts = [f"{m} projects {pct(r['patches_projected_fraction'])} of the patches "
             f"({r['patches_projected_mean']:.0f} of {patches:,}) with a max error of "
             f"{pct(r['max_rel_error'])}" for m, r in near.items()]
    L.append(f"**The paper's point.** At tolerance 20 % the paper projects about "
             f"{PAPER['patches']:,} of {PAPER['scene_patches']:,} patches (40 %) per pixel with a "
             f"maximum image error of 2 %. Here, at tolerance "
             f"{list(near.values())[0]['tolerance']:g}: " + "; ".join(parts) + ". The exact pass "
             f"itself projects {pct(ex['patches_projected_mean'] / patches)}: the octree's "
             "front-to-back order and the covered-voxel skip already leave most patches out, so "
             "the fraction the error-bounded pass saves is relative to that, not to the whole "
             "scene.\n")
    g = rows_of(curves, GUARANTEED)
    if g:
        worst = max(g, key=lambda r: r["max_rel_error"] / r["tolerance"] if r["tolerance"] > 0
                    else 0)
        L.append(f"**The guaranteed stop.** With the conservative bound and the guaranteed rule "
                 f"the max error stays at or below the tolerance at every tolerance "
                 f"({'it does' if checks and checks[0][1] else 'it does NOT'}; the closest is "
                 f"{pct(worst['max_rel_error'])} at tolerance {worst['tolerance']:g}: the "
                 "theorem of bounded_gather.h bounds the relative error of H by the tolerance, "
                 "and the image error rho dH / (E + rho H) <= dH / H by the same).\n")
    over = [r for r in curves if r["stop"] == "paper" and r["max_rel_error"] > r["tolerance"]]
    L.append("**The paper's stop rule.** " + (
        "It exceeded the tolerance in " + ", ".join(
            f"{r['bound']}:{r['stop']} at {r['tolerance']:g} ({pct(r['max_rel_error'])})"
            for r in over) + ": eq. 10 is not a bound on what remains." if over else
        "It stayed within the tolerance at every tolerance and bound measured here, although "
        "eq. 10 is not a bound on what remains (bounded_gather.h shows why); a scene with a "
        "bright voxel filling the uncovered region would break it.") + "\n")
    cost = []
    for r in g:
        p = [x for x in curves if x["bound"] == "conservative" and x["stop"] == "paper"
             and x["tolerance"] == r["tolerance"]]
        if p and p[0]["seconds"] > 0:
            cost.append(f"{r['tolerance']:g}: {r['seconds'] / p[0]['seconds']:.2f}x the time, "
                        f"{r['patches_projected_mean'] / max(p[0]['patches_projected_mean'], 1e-9):.2f}x the patches")
    if cost:
        L.append("**What the guarantee costs.** conservative:guaranteed against conservative:paper "
                 "at equal tolerance: " + "; ".join(cost) + ".\n")
    sec = [(f"{r['bound']}:{r['stop']} {r['tolerance']:g}", r["seconds"]) for r in curves]
    L.append(f"**Where the time goes.** The global pass took "
             f"{run['radiosity']['seconds_total']:.1f} s (form factors "
             f"{run['radiosity']['seconds_form_factors']:.1f} s, solve "
             f"{run['radiosity']['seconds_solve']:.2f} s); the exact frame {ex['seconds']:.2f} s; "
             f"the error-bounded frames {min(s for _, s in sec):.2f} to "
             f"{max(s for _, s in sec):.2f} s. Every error-bounded pixel first sorts all leaves "
             "by their bound (one silhouette per leaf, and for the conservative bound one "
             "unoccluded projection per patch), which is why a large tolerance does not reach "
             "zero cost.\n")

    # Monte Carlo.
    L.append("## Monte Carlo at equal time\n")
    L.append("![error vs time](error_vs_time.png)\n")
    mc = sorted((r for r in t["times"] if r["method"] == "monte-carlo"),
                key=lambda r: r["parameter"])
    L.append(table(["rays per pixel", "seconds", "max err", "mean err", "p99 err"],
                   [[int(r["parameter"]), f"{r['seconds']:.2f}", pct(r["max_rel_error"]),
                     pct(r["mean_rel_error"]), pct(r["p99_rel_error"])] for r in mc]))
    eq = equal_time(t)
    if eq:
        n_txt = (f"about {eq['n_needed']:,.0f} rays per pixel ({eq['n_how']}; about "
                 f"{eq['n_seconds']:.3g} s for this frame)") if math.isfinite(eq["n_needed"]) \
            else eq["n_how"]
        L.append(f"\nAt the wall time of conservative:guaranteed at tolerance {eq['tolerance']:g} "
                 f"({eq['seconds']:.3g} s) its max error is {pct(eq['max_error'])} (mean "
                 f"{pct(eq['mean_error'])}). Monte Carlo's max error at the same time is "
                 f"{pct(eq['mc_max_error'])} (mean {pct(eq['mc_mean_error'])}), "
                 f"{eq['time_how']} (its runs took "
                 f"{eq['mc_seconds_range'][0]:.3g} to {eq['mc_seconds_range'][1]:.3g} s; in "
                 f"{eq['seconds']:.3g} s it would cast about {eq['n_at_time']:,.0f} rays per "
                 f"pixel): **Monte Carlo's max error is {eq['ratio']:.3g} times the "
                 f"error-bounded pass's**. Monte Carlo's max error falls as "
                 f"N^{eq['mc_slope']:.2f} (the standard error of a mean falls as N^-0.5); to "
                 f"reach {pct(eq['max_error'])} it needs {n_txt}. The issue asks for the "
                 f"error-bounded pass to have the lower max error at equal time: "
                 f"{'it does on this run' if eq['holds'] else '**it does NOT** on this run'}. "
                 "The same figures are in equal_time.json.\n")
        if eq["mc_max_error_stalls"]:
            L.append(f"**Monte Carlo's max error stalls**: over its last two ray counts it falls as "
                     f"N^{eq['mc_tail_slopes'][0]:.2f} while its mean error falls as "
                     f"N^{eq['mc_tail_slopes'][1]:.2f}. At the worst pixel it seems to converge "
                     "to something other than the exact image: a bias of the Monte Carlo gather or "
                     "of the exact pass there (the error map of the largest N shows where), which "
                     "decides the equal-time comparison and is to be looked into.\n")
    else:
        L.append("\nNo equal-time comparison: " + equal_time_json(None)["why"] + ".\n")
    L.append("Error maps at the tolerance nearest 0.2 (per-pixel relative error, heat map with "
             "its colour bar):\n")
    for name in sorted(os.listdir(os.path.join(d, "error_maps"))):
        L.append(f"- `{name}`: ![{name}](error_maps/{name})")
    L.append("")

    # Bound study.
    L.append("\n## Bound study (paper §5)\n")
    L.append("![bound ratios](bound_ratios.png)\n")
    bs = bound_summary(t)
    L.append(table(["bound", "voxels", "mean contributed/bound", "median", "max",
                    "voxels above 1"],
                   [[k, f"{v['n']:,}", f"{v['mean']:.3g}", f"{v['median']:.3g}",
                     f"{v['max']:.3g}", f"{v['over']:,}"] for k, v in bs.items()]))
    st = run["bound_study"]
    L.append(f"\nMeasured at {st['points']:,} points (pixel stride {st['stride']}), over every "
             "leaf the exact pass projected there: contributed = the leaf's true occluded "
             "contribution C(x, v), bound = octree::VoxelBound of each kind.\n")
    if "eq7" in bs:
        med = bs["eq7"]["median"]
        orders = -math.log10(med) if med > 0 else math.inf
        L.append(f"**Eq. 7.** The paper says it overestimates \"by several orders of magnitude\": "
                 f"the median leaf contributes {med:.3g} of its eq. 7 bound "
                 f"({orders:.2g} orders of magnitude), the mean {bs['eq7']['mean']:.3g}.\n")
    if "eq8" in bs:
        L.append(f"**Eq. 8.** The paper says \"up to 56 percent\" of the bound is contributed: "
                 f"here the largest share is {bs['eq8']['max']:.3g} "
                 f"({'above 1: eq. 8 is not a bound' if bs['eq8']['max'] > 1 else 'below 1'}), "
                 f"{bs['eq8']['over']:,} of {bs['eq8']['n']:,} leaves contribute more than their "
                 f"eq. 8 value, the median share is {bs['eq8']['median']:.3g}.\n")
    if "conservative" in bs:
        c = bs["conservative"]
        L.append(f"**Conservative (ours).** Median share {c['median']:.3g}, mean {c['mean']:.3g}, "
                 f"max {c['max']:.3g} ({c['over']:,} leaves above 1, "
                 f"{'none, as proven' if c['over'] == 0 else 'a VIOLATION of the proof'}).\n")

    # Scaling.
    L.append("## Scaling with the patch count\n")
    L.append("![scaling](scaling.png)\n")
    sc = t["scaling"]
    L.append(table(["max patch size", "patches", "pass", "seconds per pixel (1 thread)",
                    "patches projected per pixel"],
                   [[f"{r['max_patch_size']:g}", f"{int(r['patches']):,}", r["pass"],
                     f"{r['seconds_per_pixel']:.4g}", f"{r['patches_projected_mean']:.1f}"]
                    for r in sc]))
    for name in sorted({r["pass"] for r in sc}):
        rs = [r for r in sc if r["pass"] == name]
        if len(rs) > 1 and all(r["seconds_per_pixel"] > 0 for r in rs):
            _, b = loglog_fit([r["patches"] for r in rs], [r["seconds_per_pixel"] for r in rs])
            _, bp = loglog_fit([r["patches"] for r in rs],
                               [max(r["patches_projected_mean"], 1e-9) for r in rs])
            L.append(f"**{name}.** Seconds per pixel grow as n^{b:.2f} and patches projected as "
                     f"n^{bp:.2f} with the patch count n (log-log least squares over "
                     f"{len(rs)} sizes). The paper states the brute force is O(n^2) in the worst "
                     "case (every patch against every covered cell); the per-pixel cost here "
                     f"is {'below' if b < 2 else 'at or above'} that.\n")
    L.append("The patch lattice is dyadic (octree.h): halving the patch size multiplies the patch "
             "count of large faces by 4 and leaves small faces whole, so the sizes give the patch "
             "counts in the table rather than exactly 0.5x, 2x, 4x.\n")

    # Micro-benchmarks.
    L.append("## Micro-benchmarks (`nusselt-bench`, kept in microbench.json)\n")
    m = t["micro"]
    if m is None:
        L.append("Not run (--no-microbench).\n")
    else:
        rows = []
        for b in m.get("benchmarks", []):
            if b.get("run_type", "iteration") != "iteration":
                continue
            shares = ", ".join(f"{k[6:]} {b[k]:.2f}" for k in sorted(b) if k.startswith("share_")
                               and b[k] > 0)
            rows.append([b["name"], f"{b['real_time']:.4g} {b.get('time_unit', 'ns')}",
                         shares or "-"])
        L.append(table(["benchmark", "time per call", "stage shares"], rows))
        ctx = m.get("context", {})
        L.append(f"\nBuild: {ctx.get('nusselt_build', '?')}; {ctx.get('num_cpus', '?')} CPUs at "
                 f"{ctx.get('mhz_per_cpu', '?')} MHz. `bench/report_predicates.py` checks the "
                 "ratios of a full run.\n")

    with open(os.path.join(d, "report.md"), "w") as f:
        f.write("\n".join(L) + "\n")


def main(argv):
    if len(argv) < 2 or len(argv) > 3 or (len(argv) == 3 and argv[2] != "--check"):
        print("usage: report.py DIR [--check]", file=sys.stderr)
        return 2
    d = argv[1]
    try:
        t = load(d)
    except BadTable as e:
        print(f"report.py: bad-file: {e}", file=sys.stderr)
        return 1
    checks = must_show(t)
    if len(argv) == 2:
        plots(d, t)
        report(d, t, checks)
        with open(os.path.join(d, "equal_time.json"), "w") as f:
            json.dump(equal_time_json(equal_time(t)), f, indent=2)
            f.write("\n")
        for name in ("curves.png", "error_vs_time.png", "bound_ratios.png", "scaling.png"):
            png_ok(os.path.join(d, name))
    failed = [n for n, ok, _ in checks if not ok]
    for n in failed:
        print(f"report.py: check failed: {n}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
