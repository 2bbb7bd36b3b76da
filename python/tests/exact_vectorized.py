"""The exact reference of exact_reference.py over whole arrays: the same definitions, evaluated on
numpy object arrays of Python integers (C loops over exact Python ints instead of an interpreter
loop over Fractions).

Exactness of the scaling: a finite double is M * 2^E with integers M (|M| < 2^53) and E. Each
case (one row of every argument) is multiplied by 2^-Emin, Emin the smallest exponent among its
non-zero coordinates, which turns every coordinate into the exact integer M << (E - Emin).
Every predicate's sign is unchanged by multiplying all inputs of a case by the same positive
factor s: orient is homogeneous of degree 3 (s^3), plane_side of degree 2, implicit_side is
linear in each normal (an edge normal scales by s^2, a plane normal by s), and compare_along_arc
compares the crossing parameters t_i, which are invariant. test_predicates.py also checks this
module against the Fraction one (exact_reference.py) case by case on a sample.
"""

from __future__ import annotations

import numpy as np


def exact_integers(*arrays: np.ndarray) -> list:
    """The arrays (each (N, 3) float64, one row per case) as object arrays of Python ints, every
    case scaled by its own power of two (see the module comment)."""
    stacked = np.stack([np.asarray(a, dtype=np.float64) for a in arrays], axis=1)  # (N, k, 3)
    m, e = np.frexp(stacked)
    mant = np.ldexp(m, 53).astype(np.int64)  # exact: |m| < 1 has 53 significant bits
    exp = e.astype(np.int64) - 53
    big = np.iinfo(np.int64).max
    emin = np.where(mant != 0, exp, big).min(axis=(1, 2), keepdims=True)
    emin = np.where(emin == big, 0, emin)
    shift = np.where(mant != 0, exp - emin, 0)
    ints = mant.astype(object) << shift.astype(object)
    return [ints[:, i, :] for i in range(len(arrays))]


def _cross(a, b):
    return np.stack(
        [
            a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
            a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
            a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0],
        ],
        axis=1,
    )


def _dot(a, b):
    return a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1] + a[:, 2] * b[:, 2]


def _sign(v) -> np.ndarray:
    return np.array(v > 0, dtype=np.int8) - np.array(v < 0, dtype=np.int8)


def orient(x, a, b, c) -> np.ndarray:
    X, A, B, C = exact_integers(x, a, b, c)
    return _sign(_dot(_cross(A - X, B - X), C - X))


def plane_side(x, n, v) -> np.ndarray:
    X, N, V = exact_integers(x, n, v)
    return _sign(_dot(N, V - X))


def _normals(X, circles_ints, kinds):
    out = []
    for (p, q), kind in zip(circles_ints, kinds):
        out.append(p if kind == "plane" else _cross(p - X, q - X))
    return out


def implicit_side(x, circles) -> np.ndarray:
    """circles: three (kind, p, q) with kind "edge" (points p, q) or "plane" (normal p)."""
    ints = exact_integers(x, *[a for c in circles for a in (c[1], c[2])])
    X = ints[0]
    pairs = [(ints[1 + 2 * i], ints[2 + 2 * i]) for i in range(3)]
    n1, n2, n3 = _normals(X, pairs, [c[0] for c in circles])
    return _sign(_dot(_cross(n1, n2), n3))


def compare_along_arc(x, a, b, circles):
    """(signs, precondition): sign(t1 - t2) per row and whether each row meets the precondition
    (each d_i has a and b on different sides); signs are 0 where it does not."""
    ints = exact_integers(x, a, b, *[v for c in circles for v in (c[1], c[2])])
    X, A, B = ints[0], ints[1] - ints[0], ints[2] - ints[0]
    pairs = [(ints[3 + 2 * i], ints[4 + 2 * i]) for i in range(2)]
    n1, n2 = _normals(X, pairs, [c[0] for c in circles])
    p1, p2 = _dot(n1, A), _dot(n2, A)
    q1, q2 = p1 - _dot(n1, B), p2 - _dot(n2, B)
    ok = (_sign(p1) != _sign(p1 - q1)) & (_sign(p2) != _sign(p2 - q2))
    # t1 - t2 = p1/q1 - p2/q2 = (p1 q2 - p2 q1) / (q1 q2); q_i != 0 where ok.
    signs = _sign(p1 * q2 - p2 * q1) * _sign(q1 * q2)
    return np.where(ok, signs, 0).astype(np.int8), ok
