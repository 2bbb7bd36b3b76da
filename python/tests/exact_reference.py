"""Exact reference signs of nusselt's predicates, in Python rationals (fractions.Fraction).

Independent of the C++: each double is converted to the Fraction it equals exactly
(Fraction(float) is exact), and each predicate is the sign of its defining polynomial
(robust/include/nusselt/robust/predicates.h), written directly from the definition:

  orient(x, a, b, c)          = sign det(a - x, b - x, c - x)
  plane_side(x, n, v)         = sign(n . (v - x))
  implicit_side(x, c1, c2, c3) = sign det(n1, n2, n3), n = (a - x) x (b - x) or the plane normal
  compare_along_arc(...)      = sign(t1 - t2), t_i = (n_i . A) / (n_i . A - n_i . B)

compare_along_arc compares the two crossing parameters themselves (rational division), not the
C++ reduction to ImplicitSide, so the two routes are different formulas.

A circle is ("edge", a, b) or ("plane", n), points are 3-tuples of floats.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Sequence, Tuple

Vec = Tuple[Fraction, Fraction, Fraction]


def q(p: Sequence[float]) -> Vec:
    return (Fraction(float(p[0])), Fraction(float(p[1])), Fraction(float(p[2])))


def sub(a: Vec, b: Vec) -> Vec:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a: Vec, b: Vec) -> Vec:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a: Vec, b: Vec) -> Fraction:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def sign(v: Fraction) -> int:
    return (v > 0) - (v < 0)


def orient(x, a, b, c) -> int:
    X = q(x)
    A, B, C = sub(q(a), X), sub(q(b), X), sub(q(c), X)
    return sign(dot(cross(A, B), C))


def plane_side(x, n, v) -> int:
    return sign(dot(q(n), sub(q(v), q(x))))


def normal(x: Vec, circle) -> Vec:
    if circle[0] == "plane":
        return q(circle[1])
    return cross(sub(q(circle[1]), x), sub(q(circle[2]), x))


def implicit_side(x, c1, c2, c3) -> int:
    X = q(x)
    return sign(dot(cross(normal(X, c1), normal(X, c2)), normal(X, c3)))


def side_of_point(x, circle, p) -> int:
    """The side of the explicit point p w.r.t. the circle (orient or plane_side)."""
    X = q(x)
    return sign(dot(normal(X, circle), sub(q(p), X)))


def compare_along_arc_precondition(x, a, b, d) -> bool:
    """True when the circle d has a and b on different sides (the C++ precondition)."""
    return side_of_point(x, d, a) != side_of_point(x, d, b)


def compare_along_arc(x, a, b, d1, d2) -> int:
    X = q(x)
    A, B = sub(q(a), X), sub(q(b), X)
    t = []
    for d in (d1, d2):
        n = normal(X, d)
        na, nb = dot(n, A), dot(n, B)
        t.append(na / (na - nb))  # na != nb under the precondition
    return sign(t[0] - t[1])
