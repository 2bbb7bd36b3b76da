"""Bad input to the predicates raises a Python exception with the C++ message (nusselt.Error,
a ValueError), naming the argument and the row; never a crash or a wrong sign."""

from __future__ import annotations

import numpy as np
import pytest

import nusselt

P = np.random.default_rng(1).uniform(-1, 1, (4, 10, 3))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("arg", range(4))
def test_orient_non_finite_names_argument_and_row(bad, arg):
    args = [p.copy() for p in P]
    args[arg][6, 1] = bad
    name = "xabc"[arg]
    with pytest.raises(nusselt.InputError, match=rf"^non-finite-input: orient: argument {name}, row 6: ") as e:
        nusselt.orient(*args)
    assert e.value.code == "non-finite-input"
    assert isinstance(e.value, ValueError) and isinstance(e.value, nusselt.Error)


def test_non_finite_in_every_predicate():
    x, a, b, c = P
    bad = a.copy()
    bad[3, 2] = np.nan
    with pytest.raises(ValueError, match="plane_side: argument n, row 3"):
        nusselt.plane_side(x, bad, b)
    with pytest.raises(ValueError, match=r"implicit_side: argument c2\.b, row 3"):
        nusselt.implicit_side(x, (a, b), (c, bad), (b, c))
    with pytest.raises(ValueError, match=r"implicit_side: argument c3\.n, row 3"):
        nusselt.implicit_side(x, (a, b), (c, a), nusselt.Plane(bad))
    with pytest.raises(ValueError, match=r"compare_along_arc: argument d1\.a, row 3"):
        nusselt.compare_along_arc(x, a, b, nusselt.Edge(bad, c), nusselt.Edge(c, a))
    # A single point: row 0 of that argument.
    with pytest.raises(ValueError, match="orient: argument c, row 0"):
        nusselt.orient(x, a, b, [0, 0, np.nan])


def test_shapes():
    x, a, b, c = P
    with pytest.raises(ValueError, match=r"orient: argument a has shape \(2,\)"):
        nusselt.orient(x, [1, 0], b, c)
    with pytest.raises(ValueError, match=r"argument c has shape \(10, 4\)"):
        nusselt.orient(x, a, b, np.zeros((10, 4)))
    with pytest.raises(ValueError, match=r"shape \(2, 10, 3\)"):
        nusselt.orient(x, a, b, np.zeros((2, 10, 3)))
    with pytest.raises(ValueError, match=r"arguments x \(10 rows\) and c \(9 rows\) do not broadcast"):
        nusselt.orient(x, a, b, c[:9])
    with pytest.raises(ValueError, match="must be nusselt.Edge"):
        nusselt.implicit_side(x, a, (a, b), (b, c))
    with pytest.raises(ValueError):
        nusselt.orient(x, a, b, "not a number")


def test_compare_along_arc_precondition_names_the_row():
    x = np.zeros((3, 3))
    a, b = [1, 0, 1], [0, 1, 1]
    # Row 2's d1 is the arc's own circle: it contains the arc instead of crossing it.
    p = np.array([[1, 1, 0.5], [1, 1, 0.5], [1, 0, 1]], float)
    q = np.array([[0, 0, 1], [0, 0, 1], [0, 1, 1]], float)
    ok = nusselt.compare_along_arc(x[:2], a, b, nusselt.Edge(p[:2], q[:2]), nusselt.Edge(p[:2], q[:2]))
    assert ok.tolist() == [0, 0]
    with pytest.raises(nusselt.InputError, match=r"^precondition: compare_along_arc: row 2: "):
        nusselt.compare_along_arc(x, a, b, nusselt.Edge(p, q), nusselt.Edge(p[0], q[0]))


def test_core_functions_are_safe_when_called_directly():
    # The module checks broadcasting itself (the package normally checks first).
    from nusselt import _core

    with pytest.raises(ValueError, match="do not broadcast"):
        _core.orient(P[0], P[1][:3], P[2], P[3])
    with pytest.raises(TypeError):  # not an array of rows
        _core.orient(P[0], "abc", P[2], P[3])
    # float32 rows are converted (exactly) to float64.
    a32 = P[1].astype(np.float32)
    assert (_core.orient(P[0], a32, P[2], P[3]) == _core.orient(P[0], a32.astype(np.float64), P[2], P[3])).all()


def test_exception_classes_and_codes(tmp_path):
    x, a, b, c = P
    with pytest.raises(nusselt.InputError) as e:
        nusselt.orient(x, [1, 0], b, c)  # checked in Python
    assert e.value.code == "precondition" and str(e.value).startswith("precondition: ")
    with pytest.raises(nusselt.InputError) as e:
        nusselt.Region([[[1, 0, 1], [0, 1, 1]]])  # checked in C++
    assert e.value.code == "degenerate-input"
    with pytest.raises(nusselt.FileError) as e:
        nusselt.load(tmp_path / "missing.obj")
    assert e.value.code == "bad-file" and isinstance(e.value, OSError)
    assert issubclass(nusselt.InputError, nusselt.Error) and issubclass(nusselt.FileError, nusselt.Error)
