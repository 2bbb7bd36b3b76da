"""The local passes over the octree (Scene.irradiance with method/tolerance/bound/stop) and the
frame (Scene.render), on a small closed scene written here: the unit box facing inwards with a
block standing inside it (so that surfaces hide each other), lit by the ceiling.

References, each independent of the code under test:
- the brute force (scene::ExactScene over every face, or over the solution's patches), a
  different algorithm from the octree passes: the exact pass over the octree must equal it to
  1e-12 relative (both are exact up to the rounding of the form factors and their sum);
- the theorem of localpass/bounded_gather.h: with bound="conservative" (or eq7) and
  stop="guaranteed", |H - H_exact| <= tolerance * H_exact in every channel, H_exact from the
  brute force;
- the frame: the camera rays of camera.h and their first hit with the scene's boxes computed
  here in numpy (slab intersection), the face hit and its material known from the scene this file
  writes, and B = E + rho * H (paper eq. 1) with H from Scene.irradiance at the same point.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import nusselt

BLOCK_LO = np.array([0.35, 0.3, 0.0])
BLOCK_HI = np.array([0.65, 0.55, 0.45])
# Reflectance per material (the MTL written below); the ceiling emits LIGHT.
# Dyadic values, so that the MTL's decimal text is read as exactly these doubles.
RHO = {
    "floor": (0.625, 0.5, 0.375),
    "wall": (0.5, 0.5, 0.5),
    "block": (0.75, 0.25, 0.125),
    "top": (0, 0, 0),
}
LIGHT = (1.0, 0.75, 0.5)


def quad(lo, hi, axis, at, inward_positive):
    """The axis-aligned square of the box [lo, hi] in the plane coordinate[axis] = at, counter-
    clockwise seen from the side of +axis when inward_positive, else from -axis."""
    i, j = (axis + 1) % 3, (axis + 2) % 3
    pts = []
    for a, b in [(lo[i], lo[j]), (hi[i], lo[j]), (hi[i], hi[j]), (lo[i], hi[j])]:
        p = [0.0, 0.0, 0.0]
        p[axis], p[i], p[j] = at, a, b
        pts.append(p)
    # (e_i, e_j, e_axis) is right-handed: this order is counter-clockwise seen from +axis.
    return pts if inward_positive else pts[::-1]


def write_room(tmp_path):
    """The room OBJ: the unit box's six faces facing inwards (ceiling: material top, emitting
    LIGHT; floor; four walls) and the block's five visible faces facing outwards (no bottom: it
    stands on the floor)."""
    mtl = [f"newmtl {m}\nKd {r} {g} {b}" for m, (r, g, b) in RHO.items()]
    mtl.append("Ke {} {} {}".format(*LIGHT))  # for "top", the last material
    (tmp_path / "room.mtl").write_text("\n".join(mtl) + "\n")
    zero, one = np.zeros(3), np.ones(3)
    faces = [("floor", quad(zero, one, 2, 0.0, True)), ("top", quad(zero, one, 2, 1.0, False))]
    for axis in (0, 1):
        faces.append(("wall", quad(zero, one, axis, 0.0, True)))
        faces.append(("wall", quad(zero, one, axis, 1.0, False)))
    for axis in (0, 1):
        faces.append(("block", quad(BLOCK_LO, BLOCK_HI, axis, BLOCK_LO[axis], False)))
        faces.append(("block", quad(BLOCK_LO, BLOCK_HI, axis, BLOCK_HI[axis], True)))
    faces.append(("block", quad(BLOCK_LO, BLOCK_HI, 2, BLOCK_HI[2], True)))
    lines = ["mtllib room.mtl"]
    for k, (mat, pts) in enumerate(faces):
        lines += [f"v {float(x)!r} {float(y)!r} {float(z)!r}" for x, y, z in pts]
        lines += [f"usemtl {mat}", "f " + " ".join(str(4 * k + i + 1) for i in range(4))]
    path = tmp_path / "room.obj"
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.fixture(scope="module")
def room(tmp_path_factory):
    return nusselt.load(write_room(tmp_path_factory.mktemp("room")))


@pytest.fixture(scope="module")
def solution(room):
    # A few hundred patches and a few levels: the bounded pass has leaves to leave out.
    return room.solve(max_patch_size=0.9, energy_threshold=0.3, max_level=5, threads=2)


def inside_points(rng, count):
    """Random points strictly inside the room and outside the block, random normals."""
    out = []
    while len(out) < count:
        p = rng.uniform(0.02, 0.98, 3)
        if np.all(p > BLOCK_LO - 0.02) and np.all(p < BLOCK_HI + 0.02):
            continue
        out.append(p)
    return np.array(out), rng.normal(size=(count, 3))


def assert_relative(got, want, rtol):
    """|got - want| <= rtol |want| elementwise (so got == want exactly where want is 0)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.abs(got - want) / np.abs(want)
    err = np.where(want == 0, np.where(got == 0, 0.0, np.inf), rel)
    worst = np.unravel_index(np.argmax(err), err.shape)
    assert err[worst] <= rtol, f"row {worst[0]}: {got[worst[0]]} vs {want[worst[0]]}"


def test_exact_octree_pass_equals_brute_force(room, solution):
    p, n = inside_points(np.random.default_rng(13), 60)
    # Direct lighting: the octree of the emission against ExactScene over the faces.
    bf = room.irradiance(p, n, method="brute_force")
    ex = room.irradiance(p, n, tolerance=0)
    # Normals facing away from the ceiling see no light; most points see some.
    assert np.all(bf.covered > 0.999) and np.mean(bf.H[:, 0] > 0) > 0.5
    assert_relative(ex.H, bf.H, 1e-12)
    np.testing.assert_allclose(ex.covered, bf.covered, rtol=1e-12)
    assert np.array_equal(ex.fully_covered, bf.fully_covered)
    # tolerance=0 and method="octree" are the same pass.
    same = room.irradiance(p, n, method="octree")
    assert np.array_equal(same.H, ex.H)
    # The global pass: the solution's lit octree against ExactScene over its patches.
    bf = room.irradiance(p, n, direct=False, solution=solution, method="brute_force")
    ex = room.irradiance(p, n, direct=False, solution=solution, tolerance=0.0, threads=2)
    assert_relative(ex.H, bf.H, 1e-12)
    np.testing.assert_allclose(ex.covered, 1.0, rtol=1e-12)  # a closed room


@pytest.mark.parametrize("bound", ["conservative", "eq7"])
def test_guaranteed_stop_bounds_the_error(room, solution, bound):
    p, n = inside_points(np.random.default_rng(7), 120)
    exact = room.irradiance(p, n, direct=False, solution=solution, method="brute_force").H
    full = room.irradiance(p, n, direct=False, solution=solution, tolerance=0)
    left_out = 0
    for t in (0.05, 0.2, 0.5):
        r = room.irradiance(
            p, n, direct=False, solution=solution, tolerance=t, bound=bound, stop="guaranteed"
        )
        # The theorem, up to the rounding of the form factors (a few ulps relative, shared with
        # the exact pass): 1e-12 relative above the bound.
        excess = np.abs(r.H - exact) - t * exact * (1 + 1e-12)
        i = np.unravel_index(np.argmax(excess), excess.shape)[0]
        assert np.all(excess <= 0), (
            f"tolerance {t}, bound {bound}: at {p[i].tolist()} normal {n[i].tolist()}: "
            f"H {r.H[i]} vs exact {exact[i]}"
        )
        assert np.all(r.patches_projected <= full.patches_projected)
        left_out += int(np.sum(r.patches_projected < full.patches_projected))
    # The pass did stop early somewhere (else the check above would be the exact pass's).
    assert left_out > 0


def test_paper_stop_and_eq8_run(room, solution):
    # No guarantee to check (bounded_gather.h: eq. 10 bounds nothing, eq8 is not a bound); the
    # result lies between what was projected and everything: 0 <= H, and it stops earlier.
    p, n = inside_points(np.random.default_rng(3), 30)
    full = room.irradiance(p, n, direct=False, solution=solution, tolerance=0)
    for bound in ("conservative", "eq7", "eq8"):
        r = room.irradiance(
            p, n, direct=False, solution=solution, tolerance=0.5, bound=bound, stop="paper"
        )
        assert np.all(np.isfinite(r.H)) and np.all(r.H >= 0)
        assert np.all(r.patches_projected <= full.patches_projected)


# ---- The frame ----

CAMERA = ([0.93, 0.9, 0.85], [0.3, 0.35, 0.2], [0, 0, 1], 75.0)


def camera_rays(camera, width, height):
    """The pixel-centre rays of camera.h: d = w + ((2 (col + 1/2) / W - 1) tan(fov/2) W/H) u +
    ((1 - 2 (row + 1/2) / H) tan(fov/2)) v, w the view direction, u = w x up, v = u x w."""
    eye, look, up, fov = (np.asarray(c, dtype=float) for c in camera)
    w = (look - eye) / np.linalg.norm(look - eye)
    u = np.cross(w, up)
    u /= np.linalg.norm(u)
    v = np.cross(u, w)
    t = math.tan(math.radians(float(fov)) / 2)
    col, row = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    sx = (2 * col / width - 1) * t * width / height
    sy = (1 - 2 * row / height) * t
    return eye, w + sx[..., None] * u + sy[..., None] * v


def first_hit(eye, d):
    """The first face the ray eye + t d meets, for a ray from inside the room, outside the block:
    (x, unit normal towards the ray, material, the distance of x from the face's edges)."""
    # Leaving the unit box: the smallest positive exit parameter.
    safe = np.where(d == 0, 1, d)
    t_exit = np.where(d > 0, (1 - eye) / safe, np.where(d < 0, -eye / safe, np.inf))
    axis = int(np.argmin(t_exit))
    t = t_exit[axis]
    normal = np.zeros(3)
    normal[axis] = -np.sign(d[axis])
    material = ("top" if d[2] > 0 else "floor") if axis == 2 else "wall"
    lo, hi = np.zeros(3), np.ones(3)
    # Entering the block (slabs), when before the exit.
    with np.errstate(divide="ignore", invalid="ignore"):
        t0 = (BLOCK_LO - eye) / d
        t1 = (BLOCK_HI - eye) / d
    t_near, t_far = np.minimum(t0, t1), np.maximum(t0, t1)
    entry_axis = int(np.argmax(t_near))
    if t_near[entry_axis] <= t_far.min() and 0 < t_near[entry_axis] < t:
        axis, t = entry_axis, t_near[entry_axis]
        normal = np.zeros(3)
        normal[axis] = -np.sign(d[axis])
        material = "block"
        lo, hi = BLOCK_LO, BLOCK_HI
    x = eye + t * d
    # On the face's plane exactly (eye + t d is rounded, and a point behind a wall sees nothing).
    x[axis] = (lo if normal[axis] > 0 else hi)[axis] if material != "block" else (
        hi if normal[axis] > 0 else lo
    )[axis]
    others = [k for k in range(3) if k != axis]
    margin = min(min(x[k] - lo[k], hi[k] - x[k]) for k in others)
    return x, normal, material, margin


def test_render_pixels_are_eq1_of_irradiance(room, solution):
    width, height = 12, 9
    for options in (
        dict(method="brute_force"),
        dict(direct=False, solution=solution, tolerance=0),
        dict(direct=False, solution=solution, tolerance=0.2, bound="conservative",
             stop="guaranteed"),
    ):
        f = room.render(width, height, camera=CAMERA, details=True, threads=2, **options)
        assert isinstance(f, nusselt.Render)
        assert f.image.dtype == np.float32 and f.image.shape == (height, width, 3)
        assert f.hit.all() and len(f.sample_x) == width * height  # a closed room
        eye, dirs = camera_rays(CAMERA, width, height)
        want_pixel = np.array([(c, r) for r in range(height) for c in range(width)])
        assert np.array_equal(f.sample_pixel, want_pixel)
        xs, ns, es, rhos = [], [], [], []
        for k, (col, row) in enumerate(want_pixel):
            x, normal, material, margin = first_hit(eye, dirs[row, col])
            assert margin > 1e-6, f"pixel ({col}, {row}) is too near an edge to name its face"
            np.testing.assert_allclose(f.sample_x[k], x, rtol=0, atol=1e-12)
            # The face's unit normal is a measurement (a normalised cross product): ulps.
            np.testing.assert_allclose(f.sample_normal[k], normal, rtol=0, atol=1e-15)
            xs.append(x)
            ns.append(normal)
            es.append(LIGHT if material == "top" else (0, 0, 0))
            rhos.append(RHO[material])
        # H of every pixel is Scene.irradiance at the render's point and normal, bit for bit
        # (the same gather), and near it at the point computed here.
        h = room.irradiance(f.sample_x, f.sample_normal, **options).H
        assert np.array_equal(f.sample_H, h)
        assert np.array_equal(f.H.reshape(-1, 3), h)
        h_here = room.irradiance(np.array(xs), np.array(ns), **options).H
        np.testing.assert_allclose(h, h_here, rtol=1e-9)
        # eq. 1 per pixel, in float64 as the frame sums it, then float32.
        b = np.array(es) + np.array(rhos) * h
        assert np.array_equal(f.image.reshape(-1, 3), b.astype(np.float32))
        assert np.all(f.patches_projected > 0)
        # Without details: the image alone, the same.
        img = room.render(width, height, camera=CAMERA, threads=1, **options)
        assert np.array_equal(img, f.image)


def test_render_samples_per_pixel(room):
    f = room.render(4, 3, camera=CAMERA, spp=3, details=True, method="brute_force")
    assert len(f.sample_x) == 4 * 3 * 3
    h = room.irradiance(f.sample_x, f.sample_normal, method="brute_force").H
    assert np.array_equal(f.sample_H, h)
    for col in range(4):
        for row in range(3):
            k = (f.sample_pixel[:, 0] == col) & (f.sample_pixel[:, 1] == row)
            assert k.sum() == 3
            # The pixel's H is the mean of its samples' (all hit), summed in sample order.
            acc = np.zeros(3)
            for hk in h[k]:
                acc = acc + hk
            assert np.array_equal(f.H[row, col], acc * (1 / 3))


def test_pass_and_render_errors(room, solution, tmp_path):
    p, n = np.array([0.2, 0.8, 0.5]), np.array([0.0, 0.0, 1.0])
    cases = [
        (dict(tolerance=-0.1), r"bad-option: the tolerance must be finite and >= 0, not -0\.1"),
        (dict(tolerance=float("nan")), "bad-option: the tolerance must be finite and >= 0, not"),
        (dict(tolerance=float("inf")), "bad-option: the tolerance must be finite and >= 0, not"),
        (dict(tolerance=0.1, bound="eq9"),
         "bad-option: irradiance: bound 'eq9' is not eq7, eq8 or conservative"),
        (dict(tolerance=0.1, stop="never"),
         "bad-option: irradiance: stop 'never' is not paper or guaranteed"),
        (dict(method="fast"), "bad-option: irradiance: method 'fast' is not brute_force or octree"),
        (dict(method="brute_force", tolerance=0.2), "a tolerance > 0 needs method='octree'"),
        (dict(tolerance=0, radiosity=np.zeros((room.face_count, 3))),
         "radiosity= needs method='brute_force'"),
        (dict(tolerance=0, cull_backfaces=True), "cull_backfaces applies to the brute force"),
        (dict(direct=True, solution=solution, tolerance=0.1), "solution= is the global pass"),
    ]
    for kwargs, message in cases:
        with pytest.raises(nusselt.InputError, match=message) as e:
            room.irradiance(p, n, **kwargs)
        assert isinstance(e.value, ValueError) and e.value.code == "bad-option"
    # Shapes and values are checked as for the brute force.
    with pytest.raises(ValueError, match=r"argument points has shape \(2, 2\)"):
        room.irradiance(np.zeros((2, 2)), n, tolerance=0.2)
    with pytest.raises(ValueError, match=r"arguments points \(3 rows\) and normals \(2 rows\)"):
        room.irradiance(np.full((3, 3), 0.5), np.ones((2, 3)), tolerance=0.2)
    with pytest.raises(ValueError, match=r"non-finite-input: irradiance: argument points, row 0"):
        room.irradiance([np.nan, 0.5, 0.5], n, tolerance=0.2)

    render_cases = [
        (dict(width=0, height=3), "bad-option"),
        (dict(spp=0), "bad-option: render: spp must be at least 1"),
        (dict(threads=-1), "bad-option: render: threads must be >= 0"),
        (dict(tolerance=-1), "bad-option: the tolerance must be finite and >= 0"),
        (dict(tolerance=0.1, stop="sometimes"),
         "render: stop 'sometimes' is not paper or guaranteed"),
        (dict(tolerance=0.1, bound="loose"),
         "render: bound 'loose' is not eq7, eq8 or conservative"),
        (dict(camera=([0.5, 0.5, 0.5], [0.5, 0.5, 0.5], [0, 0, 1], 60.0)), "bad-option"),
        (dict(camera=([0.5, 0.5, 0.5], [0.2, 0.5, 0.5], [0, 0, 1], 180.0)), "bad-option"),
        (dict(camera=([0.5, 0.5], [0.2, 0.5, 0.5], [0, 0, 1], 60.0)), "render: camera must be"),
        (dict(camera=([np.nan, 0.5, 0.5], [0.2, 0.5, 0.5], [0, 0, 1], 60.0)), "bad-option"),
        (dict(camera=None), "has no camera: give camera="),
    ]
    for kwargs, message in render_cases:
        args = dict(width=4, height=3, camera=CAMERA)
        args.update(kwargs)
        with pytest.raises(nusselt.InputError, match=message):
            room.render(args.pop("width"), args.pop("height"), **args)


def test_solution_file_round_trip(room, solution, tmp_path):
    path = tmp_path / "room.solution.json"
    solution.save(str(path))
    back = room.load_solution(path)
    assert back.patches == solution.patches and back.iterations == solution.iterations
    # 17 significant digits read back bit for bit (octree/solution.h): the same radiosities.
    assert np.array_equal(back.patch_radiosity(), solution.patch_radiosity())
    p, n = inside_points(np.random.default_rng(5), 10)
    want = room.irradiance(p, n, direct=False, solution=solution, tolerance=0.2).H
    got = room.irradiance(p, n, direct=False, solution=back, tolerance=0.2).H
    assert np.array_equal(got, want)
    with pytest.raises(nusselt.FileError, match="bad-file: .*missing.json"):
        room.load_solution(tmp_path / "missing.json")
    (tmp_path / "broken.json").write_text("{")
    with pytest.raises(nusselt.FileError, match="broken.json"):
        room.load_solution(tmp_path / "broken.json")
    # Made for another scene: the room without its block.
    other_obj = tmp_path / "other.obj"
    room_lines = write_room(tmp_path).read_text().splitlines()
    other_obj.write_text("\n".join(room_lines[: 1 + 6 * 6]) + "\n")  # header + 6 faces
    other = nusselt.load(other_obj)
    assert other.face_count == 6
    with pytest.raises(nusselt.FileError, match="room.solution.json"):
        other.load_solution(path)
    with pytest.raises(nusselt.FileError, match="cannot write"):
        solution.save(str(tmp_path / "no-such-folder" / "s.json"))
