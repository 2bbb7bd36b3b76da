"""nusselt.Region against the C++ API (the helper clip_areas, which calls hemisphere/boolean.h
directly on the same pairs, read as hex floats) and against closed forms.

The helper is built with the package when NUSSELT_PYTHON_TEST_HELPER=ON (scripts/test.sh does
this) and found through NUSSELT_CLIP_AREAS or in build/python/ of the repository.
"""

from __future__ import annotations

import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

import nusselt

REPO = pathlib.Path(__file__).resolve().parents[2]


def helper() -> pathlib.Path:
    path = pathlib.Path(os.environ.get("NUSSELT_CLIP_AREAS", REPO / "build" / "python" / "clip_areas"))
    if not path.is_file():
        pytest.fail(
            f"the C++ helper {path} is missing: build the package with "
            "-C cmake.define.NUSSELT_PYTHON_TEST_HELPER=ON -C build-dir=build/python "
            "(scripts/test.sh does), or set NUSSELT_CLIP_AREAS"
        )
    return path


def star_polygon(rng, k):
    """k points around a random direction c (c_z >= 0.6) at gnomonic radius <= 0.5, counter-
    clockwise seen from outside, each at its own distance from the origin: a simple region."""
    c = rng.normal(size=3)
    c[2] = abs(c[2])
    c /= np.linalg.norm(c)
    if c[2] < 0.6:
        c = np.array([c[0], c[1], 0.0]) * 0.8 / max(np.hypot(c[0], c[1]), 1e-9) + [0, 0, 0.6]
        c /= np.linalg.norm(c)
    u = np.cross(c, [0.3, -0.5, 0.8])
    u /= np.linalg.norm(u)
    v = np.cross(c, u)
    theta = np.sort(rng.uniform(0, 2 * math.pi, k))
    r = rng.uniform(0.1, 0.5, k)
    p = c + r[:, None] * (np.cos(theta)[:, None] * u + np.sin(theta)[:, None] * v)
    return p * rng.uniform(0.5, 4.0, (k, 1))


def special_pairs():
    """Contacts other clippers get wrong (docs/ARCHITECTURE.md "Where other clippers break"),
    seen from x = 0 with n = +z: shared edges, a shared vertex, identical regions, containment,
    a hole, collinear overlapping edges."""
    sq = lambda x0, y0, x1, y1: [[x0, y0, 1], [x1, y0, 1], [x1, y1, 1], [x0, y1, 1]]
    hole = [sq(-1, -1, 1, 1), sq(-0.5, -0.5, 0.5, 0.5)[::-1]]
    return [
        ([sq(0, 0, 1, 1)], [sq(1, 0, 2, 1)]),  # a shared side
        ([sq(0, 0, 1, 1)], [sq(1, 1, 2, 2)]),  # a shared vertex
        ([sq(0, 0, 1, 1)], [sq(0, 0, 1, 1)]),  # identical
        ([sq(-1, -1, 1, 1)], [sq(-0.25, -0.25, 0.25, 0.25)]),  # containment
        (hole, [sq(0, -0.25, 2, 0.25)]),  # a region with a hole, cut across it
        ([sq(0, 0, 2, 1)], [sq(1, 0, 3, 1)]),  # collinear overlapping edges
        ([sq(0, 0, 1, 1)], [sq(0.5, -1, 0.75, 2)]),  # a band through a square
        ([[[1, 0, 0], [0, 1, 0], [0, 0, 1]]], [sq(-0.5, -0.5, 0.5, 0.5)]),  # on the horizon
    ]


def write_pairs(pairs, x, n) -> str:
    hexs = lambda v: " ".join(float(c).hex() for c in v)
    out = [str(len(pairs))]
    for a, b in pairs:
        out.append(f"{hexs(x)} {hexs(n)}")
        for region in (a, b):
            out.append(str(len(region)))
            for loop in region:
                out.append(f"{len(loop)} " + " ".join(hexs(p) for p in loop))
    return "\n".join(out) + "\n"


def run_helper(pairs, x, n):
    res = subprocess.run([str(helper())], input=write_pairs(pairs, x, n), capture_output=True, text=True, check=True)
    rows = []
    for line in res.stdout.splitlines():
        va, vb, *areas = line.split()
        rows.append((va == "1", vb == "1", [float.fromhex(v) for v in areas]))
    return rows


@pytest.mark.parametrize("x", [(0.0, 0.0, 0.0), (0.125, -0.25, -0.5)])
def test_areas_equal_the_cpp_api(x):
    rng = np.random.default_rng(11)
    n = (0.0, 0.0, 1.0)
    pairs = special_pairs() if x == (0.0, 0.0, 0.0) else []
    for _ in range(300):
        pairs.append(([star_polygon(rng, rng.integers(3, 9))], [star_polygon(rng, rng.integers(3, 9))]))
    # Seen from a shifted x the same points are other directions; the points are moved along so
    # that they stay above x's horizon.
    shift = np.asarray(x)
    pairs = [([np.asarray(l, float) + shift for l in a], [np.asarray(l, float) + shift for l in b]) for a, b in pairs]
    want = run_helper(pairs, x, n)
    assert len(want) == len(pairs)
    checked = 0
    for i, ((a, b), (va, vb, areas)) in enumerate(zip(pairs, want)):
        ra = nusselt.Region(a, x=x, n=n, check=False)
        rb = nusselt.Region(b, x=x, n=n, check=False)
        assert ra.is_valid() == va and rb.is_valid() == vb, i
        if not (va and vb):
            continue
        got = [ra.area(), rb.area(), (ra & rb).area(), (ra - rb).area(), (ra | rb).area()]
        assert got == areas, (i, got, areas)  # the same doubles through the same C++ code
        # Measure identities (rounded): |A| + |B| = |A u B| + |A n B|, |A| = |A - B| + |A n B|.
        assert abs(got[0] + got[1] - got[4] - got[2]) < 1e-12
        assert abs(got[0] - got[3] - got[2]) < 1e-12
        checked += 1
    assert checked >= 250, checked


def test_closed_forms():
    h = nusselt.Region.hemisphere()
    assert abs(h.area() - 2 * math.pi) < 1e-14
    assert abs(h.form_factor() - 1.0) < 1e-14
    octant = nusselt.Region([[[1, 0, 0], [0, 1, 0], [0, 0, 1]]])
    assert abs(octant.area() - math.pi / 2) < 1e-14
    assert abs((h - octant).area() - 1.5 * math.pi) < 1e-13
    assert abs((h & octant).area() - math.pi / 2) < 1e-14
    assert abs((h | octant).area() - 2 * math.pi) < 1e-14
    # A region with a hole: one piece, one hole; the hole's area counts negative.
    sq = lambda s: [[-s, -s, 1], [s, -s, 1], [s, s, 1], [-s, s, 1]]
    ring = nusselt.Region([sq(1), sq(0.5)[::-1]])
    assert ring.topology() == (1, 1)
    assert abs(ring.area() - (nusselt.Region([sq(1)]).area() - nusselt.Region([sq(0.5)]).area())) < 1e-14
    assert ring.locate([0, 0, 1]) == "outside"
    assert ring.locate([0.75, 0, 1]) == "inside"
    assert ring.locate([0.5, 0, 1]) == "boundary"


def test_loops_are_arrays():
    pts = [[1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [-1.0, -1.0, 1.0]]
    r = nusselt.Region([pts])
    assert len(r) == 1 and r.vertex_count == 3 and not r.empty()
    (loop,) = list(r)
    assert loop.dtype == np.float64 and loop.shape == (3, 3)
    assert loop.tolist() == pts  # explicit vertices seen from x = 0: the points themselves
    x = (0.5, 0.25, -1.0)
    shifted = nusselt.Region([np.asarray(pts) + x], x=x)
    assert shifted.loops()[0].tolist() == pts  # directions p - x
    # Intersection vertices are implicit; their directions lie on both boundaries' circles.
    b = nusselt.Region([[[0, 0, 1], [2, 0, 1], [2, 2, 1], [0, 2, 1]]])
    cut = r & b
    for loop in cut:
        assert loop.shape[1] == 3 and np.isfinite(loop).all()
    empty = nusselt.Region([])
    assert empty.empty() and empty.area() == 0.0 and list(empty) == []


def test_invalid_regions():
    bowtie = [[1, 1, 1], [-1, -1, 1], [1, -1, 1], [-1, 1, 1]]
    with pytest.raises(nusselt.InputError, match="degenerate-input: Region: the region is not valid: "):
        nusselt.Region([bowtie])
    r = nusselt.Region([bowtie], check=False)
    assert not r.is_valid() and isinstance(r.invalid_reason(), str)
    with pytest.raises(ValueError, match="intersection: the region is not valid"):
        r & nusselt.Region.hemisphere()
    with pytest.raises(ValueError, match="area: the region is not valid"):
        r.area()
    with pytest.raises(ValueError, match="not valid"):
        nusselt.Region([[[1, 0, 1], [0, 1, 1]]])  # two vertices
    with pytest.raises(ValueError, match="not valid"):
        nusselt.Region([[[1, 0, -1], [0, 1, 1], [-1, -1, 1]]])  # below the horizon of n
    assert nusselt.Region([[[1, 0, 1], [0, 1, 1], [-1, -1, 1]]]).invalid_reason() is None
    with pytest.raises(ValueError, match=r"non-finite-input: .*loop 0, row 1"):
        nusselt.Region([[[1, 0, 1], [0, np.nan, 1], [-1, -1, 1]]])
    with pytest.raises(ValueError, match=r"loop 0 has shape \(3, 2\)"):
        nusselt.Region([[[1, 0], [0, 1], [-1, -1]]])
    with pytest.raises(ValueError, match="n is the zero vector"):
        nusselt.Region([], n=(0, 0, 0))
    with pytest.raises(ValueError, match="different centres or normals"):
        nusselt.Region.hemisphere() & nusselt.Region.hemisphere(x=(0, 0, 1))
    with pytest.raises(ValueError):
        nusselt.Region.hemisphere(n=(0, 0, 0))
