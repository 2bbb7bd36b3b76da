"""Vectorised generators of predicate inputs, seeded (numpy's PCG64): random well-conditioned
cases and nearly degenerate ones (configurations that are degenerate before rounding, moved by
a few ulps, so the true sign is tiny and -1, 0 and 1 all occur), with a share of exactly
degenerate rows (the true sign is 0) mixed in.

Each function returns the arguments as float64 arrays of shape (N, 3).
"""

from __future__ import annotations

import numpy as np


def _uniform(rng, n, k=1):
    return [rng.uniform(-1.0, 1.0, (n, 3)) for _ in range(k)]


def _ulps(rng, v, reach=3):
    """v moved by an independent integer number of ulps in [-reach, reach] per coordinate."""
    k = rng.integers(-reach, reach + 1, v.shape).astype(np.float64)
    return v + k * np.spacing(v)


def _small_ints(rng, n, k, low=-4, high=5):
    return [rng.integers(low, high, (n, 3)).astype(np.float64) for _ in range(k)]


def _exact_rows(rng, n, share=0.05):
    return rng.random(n) < share


def orient_random(rng, n):
    return _uniform(rng, n, 4)


def orient_near(rng, n):
    x, a, b = _uniform(rng, n, 3)
    s, t = rng.uniform(-2.0, 2.0, (2, n, 1))
    c = _ulps(rng, x + s * (a - x) + t * (b - x))
    # Exactly coplanar rows: small integers on a plane z = const, or c equal to a.
    zero = _exact_rows(rng, n)
    xi, ai, bi, ci = _small_ints(rng, n, 4)
    for p in (ai, bi, ci):
        p[:, 2] = xi[:, 2]
    pick = rng.random(n) < 0.5
    ci = np.where(pick[:, None], ci, ai)
    x, a, b, c = (np.where(zero[:, None], e, v) for e, v in ((xi, x), (ai, a), (bi, b), (ci, c)))
    return [x, a, b, c]


def plane_side_random(rng, n):
    return _uniform(rng, n, 3)


def plane_side_near(rng, n):
    x, nrm, r = _uniform(rng, n, 3)
    v = _ulps(rng, x + np.cross(nrm, r))
    zero = _exact_rows(rng, n)
    xi, ni, vi = _small_ints(rng, n, 3)
    ni[:, :2] = 0.0  # a vertical normal and v on x's height: exactly on the plane
    vi[:, 2] = xi[:, 2]
    x, nrm, v = (np.where(zero[:, None], e, w) for e, w in ((xi, x), (ni, nrm), (vi, v)))
    return [x, nrm, v]


def implicit_side_random(rng, n):
    """[x, a1, b1, a2, b2, a3, b3]: three edge circles."""
    return _uniform(rng, n, 7)


def implicit_side_near(rng, n):
    """Three edge circles, c3 through a point near the implicit point n1 x n2 (a few ulps off);
    exactly degenerate rows have c3 = c2 reversed."""
    x, a1, b1, a2, b2, q = _uniform(rng, n, 6)
    d = np.cross(np.cross(a1 - x, b1 - x), np.cross(a2 - x, b2 - x))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    p = _ulps(rng, x + rng.uniform(0.5, 2.0, (n, 1)) * d)
    zero = _exact_rows(rng, n)
    a3 = np.where(zero[:, None], b2, p)
    b3 = np.where(zero[:, None], a2, q)
    return [x, a1, b1, a2, b2, a3, b3]


def implicit_side_plane_near(rng, n):
    """c1 an edge, c2 a plane (a horizon), c3 an edge through a point near n1 x n2."""
    x, a1, b1, nrm, q = _uniform(rng, n, 5)
    d = np.cross(np.cross(a1 - x, b1 - x), nrm)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    p = _ulps(rng, x + rng.uniform(0.5, 2.0, (n, 1)) * d)
    return [x, a1, b1, nrm, p, q]


def compare_along_arc_random(rng, n):
    """[x, a, b, p1, q1, p2, q2]: d_i = Edge(p_i, q_i) with p_i on the chord from a to b (t_i in
    (0.05, 0.95)), so most rows meet the precondition."""
    x, a, b, q1, q2 = _uniform(rng, n, 5)
    t1, t2 = rng.uniform(0.05, 0.95, (2, n, 1))
    return [x, a, b, a + t1 * (b - a), q1, a + t2 * (b - a), q2]


def compare_along_arc_near(rng, n):
    """Both circles through nearly the same point of the chord (a few ulps apart); exactly
    degenerate rows: x = 0, small-integer a and b, both circles through a + b."""
    x, a, b, q1, q2 = _uniform(rng, n, 5)
    t = rng.uniform(0.05, 0.95, (n, 1))
    m = a + t * (b - a)
    p1, p2 = _ulps(rng, m), _ulps(rng, m)
    zero = _exact_rows(rng, n)
    ai, bi, qi1, qi2 = _small_ints(rng, n, 4)
    mi = ai + bi
    x = np.where(zero[:, None], 0.0, x)
    a, b = np.where(zero[:, None], ai, a), np.where(zero[:, None], bi, b)
    p1, p2 = np.where(zero[:, None], mi, p1), np.where(zero[:, None], mi, p2)
    q1, q2 = np.where(zero[:, None], qi1, q1), np.where(zero[:, None], qi2, q2)
    return [x, a, b, p1, q1, p2, q2]
