"""The predicates over arrays against the exact reference (independent of the C++).

Per predicate and class (random, nearly degenerate), NUSSELT_CASES cases (default 1e5) are
generated with numpy and compared sign by sign with exact_vectorized (exact integer arithmetic);
that module is itself checked against the Fraction definitions of exact_reference.py on a sample
of the same cases. Nearly degenerate classes must actually be degenerate: a share of zero signs
and of both signs is required, so a generator that drifts into generic position fails.
"""

from __future__ import annotations

import numpy as np
import pytest

import cases as gen
import exact_reference as ref
import exact_vectorized as ev
import nusselt
from conftest import cases

SAMPLE = 300  # cases per test checked against the Fraction reference as well


def describe(args, names, i) -> str:
    return ", ".join(f"{n}=({', '.join(float(v).hex() for v in a[i])})" for n, a in zip(names, args))


def check(got, want, args, names, near):
    got = np.asarray(got)
    assert got.dtype == np.int8 and got.shape == want.shape
    bad = np.flatnonzero(got != want)
    assert bad.size == 0, (
        f"{bad.size} wrong signs; first: row {bad[0]}: got {got[bad[0]]}, exact {want[bad[0]]}: "
        + describe(args, names, bad[0])
    )
    if near:
        # Nearly degenerate inputs: zeros and both signs must all be present.
        for s in (-1, 0, 1):
            assert np.count_nonzero(want == s) > want.size // 100, f"sign {s} rare: {np.bincount(want + 1)}"


def sample(rng, n):
    return rng.choice(n, size=min(SAMPLE, n), replace=False)


@pytest.mark.parametrize("near", [False, True], ids=["random", "near"])
def test_orient(rng, near):
    args = (gen.orient_near if near else gen.orient_random)(rng, cases())
    want = ev.orient(*args)
    check(nusselt.orient(*args), want, args, "xabc", near)
    for i in sample(rng, len(want)):
        assert ref.orient(*(a[i] for a in args)) == want[i], describe(args, "xabc", i)


@pytest.mark.parametrize("near", [False, True], ids=["random", "near"])
def test_plane_side(rng, near):
    args = (gen.plane_side_near if near else gen.plane_side_random)(rng, cases())
    want = ev.plane_side(*args)
    check(nusselt.plane_side(*args), want, args, "xnv", near)
    for i in sample(rng, len(want)):
        assert ref.plane_side(*(a[i] for a in args)) == want[i], describe(args, "xnv", i)


@pytest.mark.parametrize("near", [False, True], ids=["random", "near"])
def test_implicit_side_edges(rng, near):
    args = (gen.implicit_side_near if near else gen.implicit_side_random)(rng, cases())
    x, a1, b1, a2, b2, a3, b3 = args
    want = ev.implicit_side(x, [("edge", a1, b1), ("edge", a2, b2), ("edge", a3, b3)])
    got = nusselt.implicit_side(x, nusselt.Edge(a1, b1), nusselt.Edge(a2, b2), (a3, b3))
    names = ["x", "c1.a", "c1.b", "c2.a", "c2.b", "c3.a", "c3.b"]
    check(got, want, args, names, near)
    for i in sample(rng, len(want)):
        r = ref.implicit_side(x[i], ("edge", a1[i], b1[i]), ("edge", a2[i], b2[i]), ("edge", a3[i], b3[i]))
        assert r == want[i], describe(args, names, i)


def test_implicit_side_with_plane(rng):
    # A quarter of the size: the plane variant is the same code path with one factor replaced.
    args = gen.implicit_side_plane_near(rng, max(cases() // 4, 1000))
    x, a1, b1, nrm, a3, b3 = args
    want = ev.implicit_side(x, [("edge", a1, b1), ("plane", nrm, nrm), ("edge", a3, b3)])
    got = nusselt.implicit_side(x, nusselt.Edge(a1, b1), nusselt.Plane(nrm), nusselt.Edge(a3, b3))
    names = ["x", "c1.a", "c1.b", "c2.n", "c3.a", "c3.b"]
    check(got, want, args, names, False)
    for i in sample(rng, len(want)):
        r = ref.implicit_side(x[i], ("edge", a1[i], b1[i]), ("plane", nrm[i]), ("edge", a3[i], b3[i]))
        assert r == want[i], describe(args, names, i)


@pytest.mark.parametrize("near", [False, True], ids=["random", "near"])
def test_compare_along_arc(rng, near):
    args = (gen.compare_along_arc_near if near else gen.compare_along_arc_random)(rng, cases())
    x, a, b, p1, q1, p2, q2 = args
    want, ok = ev.compare_along_arc(x, a, b, [("edge", p1, q1), ("edge", p2, q2)])
    assert ok.mean() > 0.9, f"only {ok.mean():.1%} of the rows meet the precondition"
    kept = [v[ok] for v in args]
    names = ["x", "a", "b", "d1.a", "d1.b", "d2.a", "d2.b"]
    got = nusselt.compare_along_arc(
        kept[0], kept[1], kept[2], nusselt.Edge(kept[3], kept[4]), nusselt.Edge(kept[5], kept[6])
    )
    check(got, want[ok], kept, names, near)
    for i in sample(rng, len(x)):
        xi, ai, bi = x[i], a[i], b[i]
        d1, d2 = ("edge", p1[i], q1[i]), ("edge", p2[i], q2[i])
        pre = ref.compare_along_arc_precondition(xi, ai, bi, d1) and ref.compare_along_arc_precondition(xi, ai, bi, d2)
        assert pre == ok[i], describe(args, names, i)
        if pre:
            assert ref.compare_along_arc(xi, ai, bi, d1, d2) == want[i], describe(args, names, i)
    # A row that violates the precondition raises, naming the row.
    if not ok.all():
        first = int(np.flatnonzero(~ok)[0])
        with pytest.raises(nusselt.InputError, match=rf"compare_along_arc: row {first}: "):
            nusselt.compare_along_arc(x, a, b, nusselt.Edge(p1, q1), nusselt.Edge(p2, q2))


def test_must_show_single_points():
    # The first line: a point 1e-300 above the plane is on the positive side.
    s = nusselt.orient(np.zeros(3), [1, 0, 0], [0, 1, 0], [0.3, 0.7, 1e-300])
    assert s == 1 and isinstance(s, np.int8)
    assert nusselt.orient(np.zeros(3), [1, 0, 0], [0, 1, 0], [0.3, 0.7, -1e-300]) == -1
    assert nusselt.orient(np.zeros(3), [1, 0, 0], [0, 1, 0], [0.3, 0.7, 0.0]) == 0


def test_broadcasting_and_strides():
    rng = np.random.default_rng(5)
    x, a, b, c = rng.uniform(-1, 1, (4, 50, 3))
    full = nusselt.orient(x, a, b, c)
    # A single point is used for every row, like numpy.
    one = nusselt.orient(x[7], a, b, c)
    assert one.shape == (50,)
    assert (one == ev.orient(np.broadcast_to(x[7], (50, 3)), a, b, c)).all()
    # Non-contiguous views (every other row, Fortran order) give the same signs.
    big = rng.uniform(-1, 1, (100, 3))
    view = big[::2]
    assert (nusselt.orient(view, a, b, c) == ev.orient(np.ascontiguousarray(view), a, b, c)).all()
    assert (nusselt.orient(np.asfortranarray(x), a, b, c) == full).all()
    # Lists and (1, 3) arrays broadcast too; zero rows give an empty result.
    assert (nusselt.orient(x.tolist(), a, b, c[:1]) == ev.orient(x, a, b, np.repeat(c[:1], 50, 0))).all()
    assert nusselt.orient(np.zeros((0, 3)), a[0], b[0], c[0]).shape == (0,)
    # Properties of the definitions: swaps negate, cyclic permutations keep.
    assert (nusselt.orient(x, b, a, c) == -full).all()
    assert (nusselt.orient(x, b, c, a) == full).all()
    assert (nusselt.plane_side(x, -a, b) == -nusselt.plane_side(x, a, b)).all()
