"""nusselt: exact spherical predicates over numpy arrays, the robust spherical clipper, scenes,
exact and error-bounded irradiance and the renderer, from the C++ library of the same name
(bound with nanobind).

Every decision is an exact sign: a floating-point filter with a rigorous error bound, then exact
arithmetic when the filter cannot decide (robust/include/nusselt/robust/predicates.h). Only
measurements (areas, form factors, irradiance) are rounded, with the accuracy the C++ headers
state.

Errors: bad input raises nusselt.InputError (a ValueError) and bad files nusselt.FileError (an
OSError), both subclasses of nusselt.Error, with the C++ message ("code: what was wrong") and
`.code` the C++ code name. The interpreter never crashes on bad input.
"""

from __future__ import annotations

from typing import NamedTuple, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import _core
from ._core import GlobalSolution, Region

__all__ = [
    "Edge",
    "Error",
    "FileError",
    "GlobalSolution",
    "InputError",
    "Irradiance",
    "Plane",
    "Region",
    "Render",
    "Scene",
    "compare_along_arc",
    "implicit_side",
    "load",
    "orient",
    "plane_side",
]

__version__ = "0.1.0"

class Error(Exception):
    """Base of the exceptions nusselt raises: a nusselt::Error of the C++ library, with its
    message unchanged ("code: what was wrong"). `code` is the C++ code name: non-finite-input,
    precondition, degenerate-input, bad-file or bad-option."""

    code: str = ""


class InputError(Error, ValueError):
    """Bad arguments (a ValueError): non-finite coordinates, a violated precondition, degenerate
    input, wrong shapes, a bad option. The message names the argument and, for arrays, the row."""


class FileError(Error, OSError):
    """A missing, unreadable or malformed file (an OSError); the message names the file and,
    where known, the line ("bad-file: FILE:LINE: reason")."""


_core._set_exception_types(InputError, FileError)

ArrayLike = npt.ArrayLike
Signs = Union[np.int8, npt.NDArray[np.int8]]


def _input_error(code: str, message: str) -> InputError:
    """An InputError in the C++ form "code: message" (checks made here, before the C++)."""
    e = InputError(f"{code}: {message}")
    e.code = code
    return e


def _rows(function: str, name: str, value: ArrayLike) -> Tuple[np.ndarray, bool]:
    """value as a float64 (M, 3) array, and whether it was given as rows ((N, 3)) rather than
    as one point ((3,)); any other shape is an InputError naming the argument."""
    a = np.asarray(value, dtype=np.float64)
    if a.ndim == 1 and a.shape[0] == 3:
        return a.reshape(1, 3), False
    if a.ndim == 2 and a.shape[1] == 3:
        return a, True
    raise _input_error(
        "precondition", f"{function}: argument {name} has shape {a.shape}, expected (3,) or (N, 3)"
    )


def _broadcast(function: str, args: Sequence[Tuple[str, ArrayLike]]) -> Tuple[list, bool]:
    """The arguments as (M, 3) arrays with M = 1 or one common N (numpy's broadcasting of the
    leading dimension), and whether any argument had rows (the result then has N rows)."""
    out = []
    rows = None
    any_rows = False
    for name, value in args:
        a, is_rows = _rows(function, name, value)
        any_rows = any_rows or is_rows
        if is_rows and a.shape[0] != 1:
            if rows is None:
                rows = (name, a.shape[0])
            elif a.shape[0] != rows[1]:
                raise _input_error(
                    "precondition",
                    f"{function}: arguments {rows[0]} ({rows[1]} rows) and "
                    f"{name} ({a.shape[0]} rows) do not broadcast",
                )
        out.append(a)
    return out, any_rows


def _result(signs: np.ndarray, any_rows: bool) -> Signs:
    return signs if any_rows else signs[0]


class Edge:
    """The great circle through the centre x and the points a, b (robust::GreatCircle::Edge):
    oriented normal (a - x) x (b - x); its positive side holds the directions d with n . d > 0.
    Edge(b, a) is the same circle reversed. a and b: single points or (N, 3) rows. Degenerate
    (n = 0: a == b, a or b equal to x, or x, a, b collinear): every predicate on it is 0."""

    __slots__ = ("a", "b")

    def __init__(self, a: ArrayLike, b: ArrayLike) -> None:
        self.a = a
        self.b = b

    def __repr__(self) -> str:
        return f"Edge({self.a!r}, {self.b!r})"


class Plane:
    """The great circle of the plane through the centre x with normal n (robust::GreatCircle::
    Plane; the horizon of x is Plane(N)). n need not be unit length; n = 0 is degenerate (every
    predicate on it is 0). n: a single vector or (N, 3) rows."""

    __slots__ = ("n",)

    def __init__(self, n: ArrayLike) -> None:
        self.n = n

    def __repr__(self) -> str:
        return f"Plane({self.n!r})"


Circle = Union[Edge, Plane, Tuple[ArrayLike, ArrayLike]]
_UNUSED = np.zeros((1, 3))


def _circle(function: str, name: str, c: Circle) -> list:
    """[(name, p), (name, q)] and whether c is a plane; a 2-tuple (a, b) is Edge(a, b)."""
    if isinstance(c, Plane):
        return [(f"{name}.n", c.n), (f"{name}.b", _UNUSED)], True
    if isinstance(c, Edge):
        return [(f"{name}.a", c.a), (f"{name}.b", c.b)], False
    if isinstance(c, tuple) and len(c) == 2:
        return [(f"{name}.a", c[0]), (f"{name}.b", c[1])], False
    raise _input_error(
        "precondition",
        f"{function}: argument {name} must be nusselt.Edge(a, b), nusselt.Plane(n) "
        f"or a pair (a, b), not {type(c).__name__}",
    )


def orient(x: ArrayLike, a: ArrayLike, b: ArrayLike, c: ArrayLike) -> Signs:
    """Orient(x, a, b, c) = sign det(a - x, b - x, c - x), exactly, per row.

    The side of the point c w.r.t. the great circle through a and b seen from x; equivalently
    the orientation of the tetrahedron (x, a, b, c). Right-handed: +1 when c - x points to the
    side into which (a - x) x (b - x) points; seen from x, with c on the positive side, the
    directions to a and b turn counter-clockwise from a to b. Degree 3.

    Properties: swapping any two of a, b, c negates it; cyclic permutations keep it;
    orient(x, a, b, c) = -orient(a, x, b, c). Zero exactly when x, a, b, c are coplanar, in
    particular when two of them coincide. Exact for all finite doubles, subnormals included.

    Arguments: single points (3,) or (N, 3) arrays, broadcast like numpy (a single point is used
    for every row). Returns int8 signs (-1, 0, 1): an np.int8 for single points, else shape (N,).
    The loop runs in C++ with the GIL released.

    Raises InputError: a NaN or an infinity (the message names the argument and its row), a
    shape other than (3,) or (N, 3), row counts that do not broadcast.
    """
    (vx, va, vb, vc), rows = _broadcast("orient", [("x", x), ("a", a), ("b", b), ("c", c)])
    return _result(_core.orient(vx, va, vb, vc), rows)


def plane_side(x: ArrayLike, n: ArrayLike, v: ArrayLike) -> Signs:
    """PlaneSide(x, n, v) = sign(n . (v - x)), exactly, per row.

    The side of the point v w.r.t. the plane through x with normal n; with n = N, the surface
    normal at x, this is the horizon test: +1 above the tangent plane of x, 0 on it. Degree 2.
    Negating n negates it. Zero exactly when v - x is orthogonal to n, when v == x, or when
    n = 0; n need not be unit length.

    Arguments, result and errors as for orient.
    """
    (vx, vn, vv), rows = _broadcast("plane_side", [("x", x), ("n", n), ("v", v)])
    return _result(_core.plane_side(vx, vn, vv), rows)


def implicit_side(x: ArrayLike, c1: Circle, c2: Circle, c3: Circle) -> Signs:
    """ImplicitSide(x, c1, c2, c3) = sign det(n1, n2, n3) = sign((n1 x n2) . n3), exactly.

    The side, w.r.t. the circle c3, of the implicit point n1 x n2: the one of the two antipodal
    intersections of c1 and c2 that n1 x n2 points to (the other has the opposite side). Each
    circle is nusselt.Edge(a, b) (normal (a - x) x (b - x); a pair (a, b) means the same) or
    nusselt.Plane(n). Degree 6 when all three are edges, lower with planes.

    Properties: alternating in (c1, c2, c3): swapping two circles negates it, cyclic
    permutations keep it; reversing one edge negates it. Zero exactly when the three planes share
    a line through x (the implicit point lies on c3), in particular when two circles are the same
    plane or a circle is degenerate.

    Points broadcast as in orient (the circles' points and normals are arguments too, named
    c1.a, c1.b, c1.n, ... in messages); result and errors as for orient.
    """
    p1, plane1 = _circle("implicit_side", "c1", c1)
    p2, plane2 = _circle("implicit_side", "c2", c2)
    p3, plane3 = _circle("implicit_side", "c3", c3)
    args, rows = _broadcast("implicit_side", [("x", x)] + p1 + p2 + p3)
    vx, a1, b1, a2, b2, a3, b3 = args
    return _result(_core.implicit_side(vx, a1, b1, plane1, a2, b2, plane2, a3, b3, plane3), rows)


def compare_along_arc(x: ArrayLike, a: ArrayLike, b: ArrayLike, d1: Circle, d2: Circle) -> Signs:
    """CompareAlongArc(x, a, b, d1, d2): the order in which the circles d1 and d2 cross the
    shorter arc from a to b seen from x, exactly, per row.

    Each crossing is a + t_i (b - a) seen from x, t_i = (n_i . A) / (n_i . A - n_i . B) with
    A = a - x, B = b - x; the result is sign(t1 - t2): -1 when d1 crosses first (nearer to a),
    0 when both cross at the same point, +1 when d2 crosses first. Swapping d1 and d2 negates it;
    reversing the arc negates it; reversing the orientation of d1 or d2 does not change it.

    Precondition, per row: each d_i has a and b on different sides (side(a) != side(b), so it
    crosses or touches the closed arc and does not contain it); a row that violates it raises
    InputError naming the row. Circles as in implicit_side; arguments, result and other errors
    as for orient.
    """
    p1, plane1 = _circle("compare_along_arc", "d1", d1)
    p2, plane2 = _circle("compare_along_arc", "d2", d2)
    args, rows = _broadcast("compare_along_arc", [("x", x), ("a", a), ("b", b)] + p1 + p2)
    vx, va, vb, a1, b1, a2, b2 = args
    return _result(_core.compare_along_arc(vx, va, vb, a1, b1, plane1, a2, b2, plane2), rows)


class Irradiance(NamedTuple):
    """Irradiance at N points (scene/exact_scene.h PointIrradiance, or the octree passes'
    results, localpass/render.h GatherStats; one row per point)."""

    H: np.ndarray
    """(N, 3) float64: H(x) = sum over faces of B * FF (paper eq. 4), RGB, units of the
    radiosities (direct lighting: those of the emissions, W m^-2); exact, or within the
    tolerance of the error-bounded pass."""
    covered: np.ndarray
    """(N,) float64: the sum of the form factors of everything visible (1 when the hemisphere
    is entirely covered, e.g. inside a closed room); the error-bounded pass: of what it
    projected before it stopped."""
    patches_projected: np.ndarray
    """(N,) int64: convex pieces taken from the front-to-back order before the hemisphere was
    covered, the scene ended, or the stop rule held."""
    fully_covered: np.ndarray
    """(N,) bool: no empty cell left above the horizon (decided exactly)."""


class Render(NamedTuple):
    """A frame of Scene.render(details=True) (localpass/render.h Frame)."""

    image: np.ndarray
    """(height, width, 3) float32: B = E + rho * H per pixel (paper eq. 1; mean over samples)."""
    H: np.ndarray
    """(height, width, 3) float64: the irradiance, mean over the pixel's samples."""
    hit: np.ndarray
    """(height, width) bool: some sample of the pixel met a face."""
    patches_projected: np.ndarray
    """(height, width) float64: patches projected, mean over the samples that hit."""
    sample_pixel: np.ndarray
    """(S, 2) int64: (col, row) of every sample that hit, in row, column, sample order."""
    sample_x: np.ndarray
    """(S, 3) float64: its hit point x."""
    sample_normal: np.ndarray
    """(S, 3) float64: the unit normal N used (towards the camera)."""
    sample_H: np.ndarray
    """(S, 3) float64: H(x) of that sample."""


class Scene:
    """A scene read by nusselt.load: planar faces counter-clockwise seen from the front, with
    materials (diffuse reflectance, emission from the front side, sidedness; scene/scene.h)."""

    __slots__ = ("_scene",)

    def __init__(self, scene: _core.Scene) -> None:
        self._scene = scene

    @property
    def source(self) -> str:
        """The source as given to load (a path or builtin:NAME)."""
        return self._scene.source

    @property
    def face_count(self) -> int:
        """The number of faces."""
        return self._scene.face_count

    @property
    def emitter_count(self) -> int:
        """The number of faces that emit in some channel."""
        return self._scene.emitter_count

    @property
    def material_names(self) -> list:
        """The materials' names, in the scene's order."""
        return self._scene.material_names

    @property
    def warnings(self) -> list:
        """The readers' warnings ("FILE:LINE: ..."); they never change the geometry."""
        return self._scene.warnings

    def face(self, k: int) -> np.ndarray:
        """The vertices of face k, (m, 3), counter-clockwise seen from its front."""
        return self._scene.face(k)

    def face_emission(self) -> np.ndarray:
        """The front-side emission E of every face, (F, 3) (W m^-2; 0 without a material)."""
        return self._scene.face_emission()

    def irradiance(
        self,
        points: ArrayLike,
        normals: ArrayLike,
        direct: bool = True,
        *,
        radiosity: Optional[ArrayLike] = None,
        solution: Optional[GlobalSolution] = None,
        method: Optional[str] = None,
        tolerance: Optional[float] = None,
        bound: str = "conservative",
        stop: str = "guaranteed",
        cull_backfaces: bool = False,
        threads: int = 1,
    ) -> Irradiance:
        """Irradiance H(x) = sum over surfaces A of B_s(A) * FF(x, A_vis(x)) (paper eq. 4) at
        each point with its normal, the visible part of each surface decided by exact
        predicates, only the form factors rounded (hemisphere/form_factor.h states their
        accuracy).

        points, normals: (3,) or (N, 3), broadcast like numpy; normals need not be unit length.

        Which radiosities the surfaces send:
          - direct=True (default): each face its emission from its front (direct lighting);
          - radiosity=: an (F, 3) array of front radiosities, or (F, 2, 3) front and back
            (brute force only);
          - direct=False: the global pass: solution= (from Scene.solve), or without it the
            default solution (Scene.solve() with its defaults, solved on first use with
            `threads` threads and kept).

        How H is computed (method):
          - "brute_force": scene::ExactScene over every face (with direct=False: over every
            patch of the solution's lit octree, each sending its solved radiosity). Exact; the
            reference of the other passes.
          - "octree": the local pass over the octree (direct lighting: the octree built on the
            emission with the default octree parameters of Scene.solve; global: the solution's
            lit octree). tolerance=0: the exact pass (paper fig. 4, localpass::OctreeGather):
            equal to the brute force over the same patches up to the order of summation.
            tolerance > 0: the error-bounded pass (paper fig. 6, localpass::BoundedIrradiance):
            leaves in order of decreasing bound `bound` ("eq7", "eq8" or "conservative";
            octree/bounds.h), every leaf that may hide the next one projected first, until the
            stop rule holds: "guaranteed" (H_exact lies in [H_proj, H_proj + U], H_proj what
            was projected and U a proven bound on what is left; the pass stops when the point
            of that interval with the least relative error, which it reports, is within the
            tolerance of every value of it) or "paper" (eq. 10 as printed, which guarantees
            nothing). With bound="conservative" (or "eq7") and stop="guaranteed",
            |H - H_exact| <= tolerance * H_exact per channel, H_exact the exact pass over the
            same octree (a theorem of localpass/bounded_gather.h); eq8 is not a bound.
          - None (default): "octree" when a tolerance is given or direct=False, else
            "brute_force".
        covered and patches_projected are those of the pass run (the bounded pass: the covered
        region's form factor and the patches projected when it stopped).

        cull_backfaces drops faces seen from behind (valid for closed solids only; brute force
        with direct lighting or radiosity= only). threads: query threads (>= 1).

        x sees a face's front when strictly on the side its normal points to; a face whose plane
        contains x is skipped; coplanar overlapping faces: the earlier one is in front.

        Returns Irradiance(H, covered, patches_projected, fully_covered), one row per point.
        Raises InputError: non-finite points, normals or radiosities (naming argument and row),
        a zero normal, wrong shapes; a bad option (an unknown method, bound or stop name, a
        tolerance that is negative or not finite, a tolerance > 0 with method="brute_force",
        radiosity= or cull_backfaces with an octree pass), with the C++ message.
        """
        (p, n), _ = _broadcast("irradiance", [("points", points), ("normals", normals)])
        r = None
        if radiosity is not None:
            r = np.asarray(radiosity, dtype=np.float64)
        h, covered, projected, full = self._scene._irradiance(
            p,
            n,
            bool(direct),
            r,
            solution,
            bool(cull_backfaces),
            int(threads),
            "" if method is None else str(method),
            None if tolerance is None else float(tolerance),
            str(bound),
            str(stop),
        )
        return Irradiance(h, covered, projected, full)

    def render(
        self,
        width: int,
        height: int,
        *,
        camera: Optional[Tuple[ArrayLike, ArrayLike, ArrayLike, float]] = None,
        spp: int = 1,
        direct: bool = True,
        solution: Optional[GlobalSolution] = None,
        method: Optional[str] = None,
        tolerance: Optional[float] = None,
        bound: str = "conservative",
        stop: str = "guaranteed",
        threads: int = 1,
        details: bool = False,
    ) -> Union[np.ndarray, "Render"]:
        """The local pass as a frame (localpass::Render, localpass/render.h): per pixel sample
        the first face its camera ray meets (raycast.h: a watertight double-precision ray
        caster), x the hit point, N the face's unit normal turned towards the camera, and the
        radiosity leaving x towards the camera, B = E + rho * H(x) (paper eq. 1, per RGB
        channel, W m^-2), E and rho those of the side seen (the back of a one-sided face is
        black, E = 0 on a back). A pixel is the mean over its samples; a sample that meets
        nothing counts as 0.

        width, height: the image size in pixels (> 0). camera: (eye, look_at, up,
        vertical_fov_degrees), or None for the scene's own camera (Mitsuba XML, built-in
        scenes). Pixel (col, row), row 0 at the top; one sample per pixel is the pixel centre,
        spp > 1 stratified samples from a counter hash (camera.h), so the frame does not depend
        on threads (0: every core).

        H(x) is exactly what irradiance(x, N, ...) returns with the same direct, solution,
        method, tolerance, bound and stop (its docstring says what they choose); the default is
        the brute force over the faces for direct lighting, the exact octree pass for
        direct=False.

        Returns the image B as float32 (height, width, 3); with details=True a Render with the
        image, H, the hit mask, the patches projected and every sample that hit (pixel, x, N, H).
        Raises InputError for a bad option (the C++ message: the camera or size PinholeCamera
        refuses, spp < 1, an unknown method, bound or stop, a bad tolerance), a scene without
        faces, or a scene without a camera when camera=None.
        """
        cam = None
        if camera is not None:
            ok = isinstance(camera, (tuple, list)) and len(camera) == 4
            parts = []
            if ok:
                for v in camera[:3]:
                    a = np.asarray(v, dtype=np.float64).ravel()
                    ok = ok and a.shape == (3,)
                    parts.extend(float(c) for c in a)
                ok = ok and np.ndim(camera[3]) == 0
            if not ok:
                raise _input_error(
                    "bad-option",
                    "render: camera must be (eye, look_at, up, vertical_fov_degrees): three "
                    "points and a number",
                )
            cam = parts + [float(camera[3])]
        out = self._scene._render(
            int(width),
            int(height),
            cam,
            int(spp),
            bool(direct),
            solution,
            int(threads),
            "" if method is None else str(method),
            None if tolerance is None else float(tolerance),
            str(bound),
            str(stop),
        )
        if not details:
            return out[0]
        return Render(*out)

    def solve(
        self,
        *,
        max_patch_size: float = 1.0,
        energy_threshold: float = 20.0,
        max_level: int = 8,
        threads: int = 1,
        tolerance: float = 1e-9,
        max_iterations: int = 1000,
    ) -> GlobalSolution:
        """The coarse global pass (octree/octree.h, octree/radiosity.h): the faces cut into
        patches of diagonal <= max_patch_size on one dyadic lattice, the energy octree built on
        the emission (eq. 5, 6: a voxel is split while |B| * diagonal >= energy_threshold and its
        level < max_level), the radiosity B_i = E_i + rho_i sum_j F_ij B_j (paper eq. 1; F_ij
        from patch i's centre, an exact gather) solved by Gauss-Seidel to the relative residual
        `tolerance` or max_iterations sweeps, and the octree rebuilt on the solution.

        Returns a GlobalSolution for irradiance(direct=False, solution=...). Raises InputError
        for bad parameters (naming them) and for a scene without an emitter.
        """
        return self._scene._solve(
            float(max_patch_size),
            float(energy_threshold),
            int(max_level),
            int(threads),
            float(tolerance),
            int(max_iterations),
        )

    def load_solution(self, path: str) -> GlobalSolution:
        """A GlobalSolution read from SOLUTION.json (GlobalSolution.save, `nusselt radiosity`;
        octree/solution.h): the octree built on the file's parameters, checked against this
        scene, rebuilt on its radiosities. Its converged is False (the file does not say).
        Raises FileError ("bad-file: PATH: reason") for a missing or malformed file or one made
        for another scene."""
        return self._scene.load_solution(str(path))

    def __repr__(self) -> str:
        return f"Scene({self.source!r}, {self.face_count} faces, {self.emitter_count} emitters)"


def load(
    source: str,
    *,
    planarity_tolerance: float = 1e-6,
    allow_non_planar: bool = False,
    allow_missing_materials: bool = False,
    two_sided: bool = False,
    emitters: Optional[dict] = None,
) -> Scene:
    """Reads a scene with scene::LoadScene: "builtin:NAME" (e.g. "builtin:living-room"), or a
    file whose extension (any case) is .obj (Wavefront OBJ + MTL) or .xml (Mitsuba 0.6 or 3.x
    scene XML). Every face is validated by the same rules in every format.

    planarity_tolerance: largest distance of a face's vertices from its plane relative to its
    diameter accepted as planar (faces within it are split into exactly planar triangles).
    allow_non_planar: faces beyond it become a warning instead of an error. allow_missing_
    materials: a missing MTL or undefined material becomes a warning (material -1: black,
    one-sided). two_sided: every material is two-sided. emitters: {material name: (r, g, b)}
    makes that material emit (W m^-2, finite, >= 0) from its faces' front sides.

    Raises FileError (an OSError) for a missing, unreadable or malformed file, with
    "bad-file: FILE:LINE: reason"; InputError for a bad option (an unknown built-in name, a
    tolerance that is not finite and positive, an emitter naming no material).
    """
    pairs = []
    for name, rgb in (emitters or {}).items():
        pairs.append((str(name), [float(v) for v in np.asarray(rgb, dtype=np.float64).ravel()]))
    return Scene(
        _core._load(
            str(source),
            float(planarity_tolerance),
            bool(allow_non_planar),
            bool(allow_missing_materials),
            bool(two_sided),
            pairs,
        )
    )
