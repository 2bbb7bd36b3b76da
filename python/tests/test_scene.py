"""nusselt.load and Scene.irradiance against closed forms, on OBJ files written here.

References: the form factor from a differential area to a parallel rectangle with one corner
above it (J. R. Howell, A Catalog of Radiation Heat Transfer Configuration Factors, B-3), summed
over the four quarters of a square centred above the point; and covered = 1 inside a closed box.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import nusselt


def corner_rectangle_ff(a: float, b: float, h: float) -> float:
    """Form factor from a point to a parallel a x b rectangle at height h, one corner above it."""
    x, y = a / h, b / h
    sx, sy = math.sqrt(1 + x * x), math.sqrt(1 + y * y)
    return (x / sx * math.atan(y / sx) + y / sy * math.atan(x / sy)) / (2 * math.pi)


def write_square_emitter(tmp_path, s=0.5, h=1.0, emission=(1.0, 2.0, 4.0)):
    """A square of side 2s at height h centred over the origin, facing down, emitting E."""
    (tmp_path / "light.mtl").write_text(
        "newmtl light\nKd 0 0 0\nKe {} {} {}\n".format(*emission)
    )
    obj = tmp_path / "light.obj"
    obj.write_text(
        "mtllib light.mtl\n"
        f"v {-s} {-s} {h}\nv {-s} {s} {h}\nv {s} {s} {h}\nv {s} {-s} {h}\n"
        "usemtl light\nf 1 2 3 4\n"
    )
    return obj


def write_box(tmp_path):
    """The unit cube [0, 1]^3 as six quads facing inwards; the top emits 1."""
    (tmp_path / "box.mtl").write_text("newmtl wall\nKd 0.5 0.5 0.5\nnewmtl top\nKd 0 0 0\nKe 1 1 1\n")
    v = [(i, j, k) for i in (0, 1) for j in (0, 1) for k in (0, 1)]
    idx = {p: n + 1 for n, p in enumerate(v)}
    # Each face counter-clockwise seen from inside the cube.
    faces = {
        "wall": [
            [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)],  # floor, normal +z
            [(0, 0, 0), (0, 0, 1), (1, 0, 1), (1, 0, 0)],  # y = 0, normal +y
            [(0, 1, 0), (1, 1, 0), (1, 1, 1), (0, 1, 1)],  # y = 1, normal -y
            [(0, 0, 0), (0, 1, 0), (0, 1, 1), (0, 0, 1)],  # x = 0, normal +x
            [(1, 0, 0), (1, 0, 1), (1, 1, 1), (1, 1, 0)],  # x = 1, normal -x
        ],
        "top": [[(0, 0, 1), (0, 1, 1), (1, 1, 1), (1, 0, 1)]],  # normal -z
    }
    lines = ["mtllib box.mtl"] + [f"v {a} {b} {c}" for a, b, c in v]
    for mat, quads in faces.items():
        lines.append(f"usemtl {mat}")
        lines += ["f " + " ".join(str(idx[p]) for p in q) for q in quads]
    obj = tmp_path / "box.obj"
    obj.write_text("\n".join(lines) + "\n")
    return obj


def test_square_emitter_closed_form(tmp_path):
    scene = nusselt.load(write_square_emitter(tmp_path))
    assert scene.face_count == 1 and scene.emitter_count == 1
    assert scene.material_names == ["light"]
    want = 4 * corner_rectangle_ff(0.5, 0.5, 1.0)
    r = scene.irradiance(np.zeros(3), [0, 0, 1])
    assert isinstance(r, nusselt.Irradiance)
    assert r.H.shape == (1, 3) and r.covered.shape == (1,)
    np.testing.assert_allclose(r.H[0], np.array([1.0, 2.0, 4.0]) * want, rtol=1e-12)
    assert abs(r.covered[0] - want) < 1e-12
    assert r.patches_projected[0] == 1 and not r.fully_covered[0]
    # Off-centre points: the sum of the four corner rectangles with signed sides.
    pts = np.array([[0.1, -0.2, 0.0], [0.3, 0.3, 0.25], [0.45, 0.0, -1.0]])
    r = scene.irradiance(pts, [0, 0, 1], threads=2)
    for i, (px, py, pz) in enumerate(pts):
        h = 1.0 - pz
        ff = sum(corner_rectangle_ff(abs(cx - px), abs(cy - py), h) for cx in (-0.5, 0.5) for cy in (-0.5, 0.5))
        assert abs(r.H[i, 0] - ff) < 1e-12 * max(1.0, ff), (i, r.H[i, 0], ff)
    # Seen from above the emitter's plane: its back, black and one-sided.
    r = scene.irradiance([0, 0, 2], [0, 0, -1])
    assert r.H[0].tolist() == [0.0, 0.0, 0.0] and r.covered[0] > 0


def test_closed_box_is_covered(tmp_path):
    scene = nusselt.load(write_box(tmp_path))
    rng = np.random.default_rng(3)
    pts = rng.uniform(0.05, 0.95, (20, 3))
    nrm = rng.normal(size=(20, 3))
    r = scene.irradiance(pts, nrm)
    np.testing.assert_allclose(r.covered, 1.0, atol=1e-12)
    assert r.fully_covered.all()
    # Explicit radiosities: every face sends 1 from its front, so H = covered = 1.
    r2 = scene.irradiance(pts, nrm, radiosity=np.ones((scene.face_count, 3)))
    np.testing.assert_allclose(r2.H, 1.0, atol=1e-12)
    # Front and back given separately ((F, 2, 3)); inside the box only fronts are seen.
    both = np.zeros((scene.face_count, 2, 3))
    both[:, 0, :] = 2.0
    both[:, 1, :] = 7.0
    np.testing.assert_allclose(scene.irradiance(pts, nrm, radiosity=both).H, 2.0, atol=1e-12)
    # Options: emitters override and two-sided materials are passed to LoadScene.
    s2 = nusselt.load(write_box(tmp_path), emitters={"wall": (3, 3, 3)}, two_sided=True)
    assert s2.emitter_count == 6


def test_scene_errors(tmp_path):
    with pytest.raises(OSError, match="bad-file: .*missing.obj"):
        nusselt.load(tmp_path / "missing.obj")
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
    with pytest.raises(nusselt.FileError, match=r"bad\.obj:4"):
        nusselt.load(bad)
    with pytest.raises(nusselt.FileError, match="extension|expected"):
        nusselt.load(tmp_path / "scene.ply")
    with pytest.raises(nusselt.InputError, match="bad-option: .*built-in"):
        nusselt.load("builtin:no-such-scene")
    with pytest.raises(nusselt.InputError, match="bad-option"):
        nusselt.load(write_square_emitter(tmp_path), planarity_tolerance=float("nan"))
    with pytest.raises(nusselt.InputError, match="bad-option"):
        nusselt.load(write_square_emitter(tmp_path), emitters={"no-such-material": (1, 1, 1)})
    with pytest.raises(TypeError):
        nusselt.load(write_square_emitter(tmp_path), no_such_option=True)
    scene = nusselt.load(write_square_emitter(tmp_path))
    with pytest.raises(ValueError, match=r"non-finite-input: irradiance: argument points, row 1"):
        scene.irradiance([[0, 0, 0], [0, np.inf, 0]], [0, 0, 1])
    with pytest.raises(ValueError, match=r"argument normals, row 0: zero normal"):
        scene.irradiance([0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match=r"argument normals has shape \(2,\)"):
        scene.irradiance([0, 0, 0], [0, 0])
    with pytest.raises(ValueError, match="radiosity has 2 rows"):
        scene.irradiance([0, 0, 0], [0, 0, 1], radiosity=np.ones((2, 3)))
    with pytest.raises(ValueError, match="threads"):
        scene.irradiance([0, 0, 0], [0, 0, 1], threads=0)


def test_global_pass_in_a_closed_box(tmp_path):
    scene = nusselt.load(write_box(tmp_path))
    sol = scene.solve(max_patch_size=0.5, threads=2)
    assert isinstance(sol, nusselt.GlobalSolution)
    assert sol.converged and sol.iterations >= 1 and sol.residual <= 1e-9
    assert sol.patches >= sol.patches_solved >= scene.face_count and sol.leaves >= 1
    B = sol.patch_radiosity()
    assert B.shape == (sol.patches, 6)
    # B = E + rho sum F B with rho = 0.5, E <= 1 and row sums <= 1 (up to the rows' error):
    # 0 <= B <= E_max / (1 - rho) = 2; the emitter's front sends at least its E.
    assert (B >= 0).all() and (B <= 2 * (1 + sol.max_row_sum_error) + 1e-12).all()
    rng = np.random.default_rng(4)
    pts = rng.uniform(0.1, 0.9, (10, 3))
    nrm = rng.normal(size=(10, 3))
    direct = scene.irradiance(pts, nrm)
    full = scene.irradiance(pts, nrm, direct=False, solution=sol)
    np.testing.assert_allclose(full.covered, 1.0, atol=1e-12)  # the gather sees the closed box
    assert full.fully_covered.all()
    # Reflected light only adds: direct <= global <= 2 (the bound on B above).
    assert (full.H >= direct.H - 1e-12).all() and (full.H > direct.H + 1e-3).any()
    assert (full.H <= 2 * (1 + sol.max_row_sum_error) + 1e-12).all()
    # Without solution= the default solution is solved once and kept.
    default = scene.irradiance(pts[:2], nrm[:2], direct=False)
    assert default.H.shape == (2, 3) and (default.H >= direct.H[:2] - 1e-12).all()


def test_global_pass_errors(tmp_path):
    dark = tmp_path / "dark.obj"
    dark.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    with pytest.raises(nusselt.InputError, match="emitter"):
        nusselt.load(dark, allow_missing_materials=True).solve()
    scene = nusselt.load(write_box(tmp_path))
    with pytest.raises(nusselt.InputError, match="bad-option: .*max_patch_size|bad-option: .*patch"):
        scene.solve(max_patch_size=-1.0)
    with pytest.raises(nusselt.InputError, match="bad-option"):
        scene.solve(max_level=99)
    sol = scene.solve(max_patch_size=1.0)
    with pytest.raises(nusselt.InputError, match="solution= is the global pass"):
        scene.irradiance([0.5, 0.5, 0.5], [0, 0, 1], solution=sol)
    with pytest.raises(nusselt.InputError, match="cull_backfaces"):
        scene.irradiance([0.5, 0.5, 0.5], [0, 0, 1], direct=False, solution=sol, cull_backfaces=True)


def test_every_format_load_scene_knows():
    # The built-in scene and Mitsuba XML come through scene::LoadScene like OBJ.
    room = nusselt.load("builtin:living-room")
    assert room.source == "builtin:living-room" and room.face_count > 100 and room.emitter_count > 0
    assert room.face(0).shape[1] == 3


def test_mitsuba_xml(tmp_path):
    write_square_emitter(tmp_path)
    (tmp_path / "scene.xml").write_text(
        '<scene version="0.6.0">\n'
        '  <shape type="obj"><string name="filename" value="light.obj"/>\n'
        '    <bsdf type="diffuse"><rgb name="reflectance" value="0 0 0"/></bsdf>\n'
        '    <emitter type="area"><rgb name="radiance" value="1 1 1"/></emitter>\n'
        "  </shape>\n</scene>\n"
    )
    scene = nusselt.load(tmp_path / "scene.xml")
    assert scene.face_count == 1 and scene.emitter_count == 1
    # Mitsuba's area emitter gives radiance L; the emitted radiosity is E = pi L.
    r = scene.irradiance([0, 0, 0], [0, 0, 1])
    assert abs(r.H[0, 0] - math.pi * 4 * corner_rectangle_ff(0.5, 0.5, 1.0)) < 1e-12
    (tmp_path / "broken.xml").write_text("<scene><shape type='obj'>\n")
    with pytest.raises(nusselt.FileError, match=r"broken\.xml"):
        nusselt.load(tmp_path / "broken.xml")
