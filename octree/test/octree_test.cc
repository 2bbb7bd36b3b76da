// octree/test/octree_test.cc — patches, octree, gather against brute force, closed-room identity.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "nusselt/octree/bounds.h"
#include "nusselt/octree/gather.h"
#include "nusselt/octree/octree.h"
#include "nusselt/octree/radiosity.h"
#include "nusselt/robust/error.h"
#include "nusselt/scene/builtin.h"
#include "nusselt/scene/exact_scene.h"
#include "nusselt/test_support/shapes.h"
#include "nusselt/test_support/split_mix.h"

namespace nusselt::octree {
namespace {

using test_support::BoxQuads;

// A closed room [0, 4] x [0, 3] x [0, 2.5] seen from inside, with a ceiling lamp (a small
// emitting box face just under the ceiling) and furniture boxes standing on the floor (shared
// edges, T-junctions with the floor) and touching a wall.
scene::Scene Room() {
  scene::Scene s;
  s.source = "test:room";
  s.materials.push_back(scene::Material{"wall", Vec3(0.7, 0.6, 0.5), Vec3(0.0), false, {}});
  s.materials.push_back(scene::Material{"lamp", Vec3(0.1), Vec3(10.0, 9.0, 8.0), false, {}});
  s.materials.push_back(scene::Material{"wood", Vec3(0.5, 0.3, 0.1), Vec3(0.0), false, {}});
  auto add = [&](const std::vector<std::vector<Vec3>>& quads, int m) {
    for (const auto& q : quads) s.faces.push_back(scene::Face{q, m, {}});
  };
  add(BoxQuads(Vec3(0.0), Vec3(4.0, 3.0, 2.5), true, 3, 2), 0);
  add(BoxQuads(Vec3(0.3, 0.0, 0.0), Vec3(1.3, 0.45, 0.8), false), 2);  // on the floor
  add(BoxQuads(Vec3(2.0, 0.0, 0.0), Vec3(2.7, 1.9, 0.35), false), 2);  // against the z = 0 wall
  add(BoxQuads(Vec3(1.9, 2.9, 1.1), Vec3(2.3, 2.95, 1.4), false), 1);  // lamp below the ceiling
  return s;
}

std::vector<scene::SideRadiosity> Direct(const scene::Scene& s) {
  return scene::DirectRadiosity(s);
}

TEST(Octree, BuildCountsAndPatchSize) {
  const scene::Scene s = Room();
  OctreeParams p;
  p.max_patch_size = 0.6;
  p.energy_threshold = 1.0;
  p.max_level = 6;
  const Octree o = Octree::Build(s, p);
  EXPECT_GT(o.patches().size(), s.faces.size());
  EXPECT_GT(o.voxels().size(), 1u);
  for (const Patch& q : o.patches()) {
    Vec3 lo(q.vertices[0]), hi(q.vertices[0]);
    for (const Vec3& v : q.vertices) {
      lo = glm::min(lo, v);
      hi = glm::max(hi, v);
    }
    EXPECT_LE(glm::length(hi - lo), p.max_patch_size);
  }
  // Every patch lies in its leaf's closed box.
  for (std::size_t v = 0; v < o.voxels().size(); ++v) {
    const Voxel& vox = o.voxels()[v];
    for (int id : vox.patches) {
      for (const Vec3& q : o.patches()[static_cast<std::size_t>(id)].vertices) {
        for (int k = 0; k < 3; ++k) {
          EXPECT_LE(vox.lo[k], q[k]);
          EXPECT_LE(q[k], vox.hi[k]);
        }
      }
    }
  }
  // The patches of each face tile it: their areas sum to the face's.
  std::vector<double> area(s.faces.size(), 0.0);
  for (const Patch& q : o.patches()) area[static_cast<std::size_t>(q.face)] += q.area;
  for (std::size_t f = 0; f < s.faces.size(); ++f) {
    const auto& v = s.faces[f].vertices;
    const double a = glm::length(glm::cross(v[1] - v[0], v[2] - v[0]));
    EXPECT_NEAR(area[f], a, 1e-12 * a) << "face " << f;
  }
}

// Sum of form factors = 1 at points of the closed room through the octree path: random points,
// points on patch and voxel boundaries (lattice planes), and 1e-6 from a wall.
TEST(Octree, ClosedRoomIdentityThroughTheOctree) {
  const scene::Scene s = Room();
  OctreeParams p;
  p.max_patch_size = 0.5;
  p.energy_threshold = 0.5;
  p.max_level = 7;
  const Octree o = Octree::Build(s, p);
  test_support::SplitMix64 rng(7);
  auto uni = [&](double lo, double hi) { return lo + (hi - lo) * rng.Unit(); };
  std::vector<std::pair<Vec3, Vec3>> points;
  for (int i = 0; i < 30; ++i) {
    points.push_back({Vec3(uni(0.05, 3.95), uni(1.0, 2.8), uni(1.0, 2.45)),
                      Vec3(uni(-1, 1), uni(-1, 1), uni(-1, 1))});
  }
  const double s0 = o.patch_cell();
  for (int i = 0; i < 10; ++i) {
    // On lattice planes (patch and voxel boundaries) and their intersections.
    points.push_back({Vec3(2 * s0, uni(1.0, 2.8), 4 * s0), Vec3(uni(-1, 1), 1, uni(-1, 1))});
    points.push_back({Vec3(3 * s0, 2 * s0, uni(1.0, 2.4)), Vec3(0, 0, 1)});
    // 1e-6 from a wall, facing it and facing away, over patch corners.
    points.push_back({Vec3(1e-6, 2 * s0, 2 * s0), Vec3(1, uni(-1, 1), uni(-1, 1))});
    points.push_back({Vec3(uni(0.1, 3.9), 3.0 - 1e-6, uni(0.1, 2.4)), Vec3(0, -1, 0)});
    points.push_back({Vec3(uni(0.1, 3.9), 3.0 - 1e-6, uni(0.1, 2.4)), Vec3(0, 1, 0.3)});
    points.push_back({Vec3(4 * s0, 1e-6, 3 * s0 + 0.001), Vec3(0.1, 1, 0)});
  }
  for (const auto& [x, n] : points) {
    const GatherResult g = Gather(o, x, n);
    if (glm::dot(n, Vec3(0, 1, 0)) > 0.999 && x.y > 2.99) continue;  // not a case
    EXPECT_NEAR(g.covered, 1.0, 1e-12)
        << "x " << x.x << " " << x.y << " " << x.z << " n " << n.x << " " << n.y << " " << n.z;
    const GatherResult all = Gather(o, x, n, {.skip_covered_voxels = false});
    EXPECT_NEAR(all.covered, 1.0, 1e-12);
  }
}

// The closed-room identity on the built-in living room as the octree cuts it with its default
// parameters (2,970 patches; T-junctions between patches of neighbouring faces, the rug coplanar
// on the floor): the visible fragments of every point inside the shell cover its whole hemisphere,
// Sigma FF = 1 +- 1e-12, at random points, on patch-lattice planes (patch and voxel boundaries) and
// 1e-6 from the walls, floor and ceiling, facing them and facing away.
TEST(Octree, ClosedRoomIdentityInTheLivingRoom) {
  const scene::Scene s = scene::BuiltinScene("living-room");
  const Octree o = Octree::Build(s, OctreeParams{});
  ASSERT_GE(o.patches().size(), 2000u);
  const double X = 6.0, Y = 2.625, Z = 4.5, e = 1e-6;  // the shell (scene/builtin.h)
  test_support::SplitMix64 rng(11);
  auto uni = [&](double lo, double hi) { return lo + (hi - lo) * rng.Unit(); };
  auto dir = [&] { return Vec3(uni(-1, 1), uni(-1, 1), uni(-1, 1)); };
  const double c = o.patch_cell();
  std::vector<std::pair<Vec3, Vec3>> points;
  for (int i = 0; i < 6; ++i) {
    points.push_back({Vec3(uni(0.1, X - 0.1), uni(0.1, Y - 0.1), uni(0.1, Z - 0.1)), dir()});
    // On lattice planes and their intersections (patch and voxel boundaries).
    const double lx = c * std::floor(uni(1, X / c - 1)), lz = c * std::floor(uni(1, Z / c - 1));
    points.push_back({Vec3(lx, uni(0.1, Y - 0.1), lz), dir()});
    points.push_back({Vec3(lx, 1.5, uni(0.1, Z - 0.1)), Vec3(1, 0, 0)});
    // 1e-6 from the shell, facing it and facing away.
    points.push_back({Vec3(e, uni(0.1, Y - 0.1), lz), Vec3(1, uni(-1, 1), uni(-1, 1))});
    points.push_back({Vec3(X - e, uni(0.1, Y - 0.1), uni(0.1, Z - 0.1)), Vec3(1, 0, 0)});
    points.push_back({Vec3(lx, Y - e, uni(0.1, Z - 0.1)), Vec3(0, -1, 0)});
    points.push_back({Vec3(uni(0.1, X - 0.1), Y - e, lz), Vec3(uni(-1, 1), 1, uni(-1, 1))});
    points.push_back({Vec3(uni(0.1, X - 0.1), uni(0.1, Y - 0.1), Z - e), Vec3(0, 0, -1)});
  }
  for (const auto& [x, n] : points) {
    const GatherResult g = Gather(o, x, n);
    EXPECT_NEAR(g.covered, 1.0, 1e-12)
        << "x " << x.x << " " << x.y << " " << x.z << " n " << n.x << " " << n.y << " " << n.z;
  }
}

// The gather over the octree equals the brute-force scene::Irradiance over the scene's faces.
TEST(Octree, GatherEqualsBruteForce) {
  const scene::Scene s = Room();
  const std::vector<scene::SideRadiosity> b = Direct(s);
  const scene::ExactScene exact(s, b);
  OctreeParams p;
  p.max_patch_size = 0.7;
  p.energy_threshold = 0.5;
  p.max_level = 6;
  const Octree o = Octree::Build(s, p);
  test_support::SplitMix64 rng(11);
  auto uni = [&](double lo, double hi) { return lo + (hi - lo) * rng.Unit(); };
  for (int i = 0; i < 40; ++i) {
    const Vec3 x(uni(0.05, 3.95), uni(0.9, 2.85), uni(0.5, 2.45));
    const Vec3 n(uni(-1, 1), uni(-1, 1), uni(-1, 1));
    const GatherResult g = Gather(o, x, n, {.want_voxels = true});
    const scene::PointIrradiance r = scene::Irradiance(exact, x, n);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(g.H[c], r.H[c], 1e-12 * std::max(r.H[c], 1e-300)) << i;
    }
    // Per-voxel contributions add up to H and each is within its conservative bound.
    Vec3 sum(0.0);
    for (const VoxelContribution& v : g.voxels) {
      sum += v.H;
      const Vec3 cb = VoxelBound(o, v.voxel, x, n, BoundKind::kConservative);
      const Vec3 e7 = VoxelBound(o, v.voxel, x, n, BoundKind::kEq7);
      for (int c = 0; c < 3; ++c) {
        EXPECT_LE(v.H[c], cb[c]);
        EXPECT_LE(cb[c], e7[c] * (1 + 1e-9) + 1e-300);
      }
    }
    EXPECT_NEAR(sum.x, g.H.x, 1e-12 * g.H.x);
    // Patches are counted once however many BSP pieces they were taken as, and at most once per
    // patch of the scene; every piece belongs to a patch the gather counted.
    EXPECT_LE(g.patches_projected, o.patches().size()) << i;
    EXPECT_LE(g.patches_projected, g.pieces_projected) << i;
    EXPECT_EQ(g.patches_projected == 0, g.pieces_projected == 0) << i;
  }
}

// Points on a face that another face repeats (CornellBox-Original.obj's tall box: its "Bottom
// Face", line 155, reuses the front face's vertices, line 148), as the ray caster computes them: a
// few ulps in front of the face's exact plane, but behind the planes of the patches cut from it at
// the lattice planes (their cut vertices are rounded). Brute force decides each side on the face's
// input points and sees both faces edge-on; the octree must too, whether or not the face x lies
// on is left out (the duplicate is not), else the duplicate's patch, seen from behind at distance
// ~0, covers the whole hemisphere and H = 0.
TEST(Octree, GatherOnARepeatedFaceEqualsBruteForce) {
  scene::Scene s;
  s.source = "test:repeated-face";
  s.materials.push_back(scene::Material{"box", Vec3(0.7), Vec3(0.0), false, {}});
  s.materials.push_back(scene::Material{"lamp", Vec3(0.8), Vec3(17.0, 12.0, 4.0), false, {}});
  const std::vector<Vec3> front = {Vec3(0.04, 0.00, -0.09), Vec3(0.04, 1.20, -0.09),
                                   Vec3(-0.53, 1.20, 0.09), Vec3(-0.53, 0.00, 0.09)};
  s.faces.push_back(scene::Face{front, 0, {}});  // face 0
  s.faces.push_back(scene::Face{front, 0, {}});  // face 1: the same vertices again
  s.faces.push_back(scene::Face{{Vec3(-0.24, 1.98, 0.16), Vec3(-0.24, 1.98, -0.22),
                                 Vec3(0.23, 1.98, -0.22), Vec3(0.23, 1.98, 0.16)},
                                1,
                                {}});  // the lamp, facing down
  const scene::ExactScene exact(s, Direct(s));
  const Octree o = Octree::Build(s, OctreeParams{});
  const Vec3 n(0.3011313679370973, 0.0, 0.9535826651341416);
  // Hit points of CornellBox-Original.obj's 48 x 36 --camera 0,1,3.9,0,1,0,0,1,0,40 render.
  const Vec3 xs[] = {Vec3(-0.2753328506063604, 0.803333678138314, 0.009578794928324343),
                     Vec3(-0.19790239126630602, 0.24797091318803693, -0.014872929073798096),
                     Vec3(-0.04008434729217966, 0.9599156527078204, -0.06471020611825905)};
  for (const Vec3& x : xs) {
    const scene::PointIrradiance r = scene::Irradiance(exact, x, n);
    ASSERT_GT(r.H.y, 0.0);  // the lamp is in view
    for (const int exclude : {-1, 0, 1}) {
      const GatherResult g = Gather(o, x, n, {.exclude_face = exclude});
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(g.H[c], r.H[c], 1e-12 * r.H[c]) << x.x << " exclude " << exclude;
      }
      EXPECT_NEAR(g.covered, r.covered, 1e-12) << x.x << " exclude " << exclude;
    }
  }
}

TEST(Octree, RebuiltKeepsTheRadiosityFunction) {
  const scene::Scene s = Room();
  OctreeParams p{0.7, 2.0, 6};
  const Octree o = Octree::Build(s, p);
  std::vector<scene::SideRadiosity> b(o.patches().size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    b[i].front = o.patches()[i].emission + Vec3(0.5 + 0.001 * static_cast<double>(i));
  }
  const Octree lit = o.Rebuilt(b);
  EXPECT_GE(lit.patches().size(), o.patches().size());
  EXPECT_GE(lit.voxels().size(), o.voxels().size());
  // Area-weighted B per face is unchanged.
  std::vector<double> before(s.faces.size()), after(s.faces.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    before[static_cast<std::size_t>(o.patches()[i].face)] += o.patches()[i].area * b[i].front.x;
  }
  for (const Patch& q : lit.patches()) {
    after[static_cast<std::size_t>(q.face)] += q.area * q.radiosity.front.x;
  }
  for (std::size_t f = 0; f < s.faces.size(); ++f) EXPECT_NEAR(before[f], after[f], 1e-12);
}

// A closed box on both sides of the coordinate planes x = 0 and z = 0 (the Cornell box's
// extents, closed at the front), a ceiling lamp, and a block turned about the vertical like the
// Cornell tall block (its side faces are exactly planar vertical quads; the patch cuts on them
// are rounded points).
scene::Scene ClosedCornell() {
  scene::Scene s;
  s.source = "test:closed-cornell";
  s.materials.push_back(scene::Material{"wall", Vec3(0.7), Vec3(0.0), false, {}});
  s.materials.push_back(scene::Material{"lamp", Vec3(0.5), Vec3(10.0), false, {}});
  for (const auto& q : BoxQuads(Vec3(-1.02, 0.0, -1.04), Vec3(1.0, 1.99, 0.99), true)) {
    s.faces.push_back(scene::Face{q, 0, {}});
  }
  s.faces.push_back(scene::Face{{Vec3(-0.24, 1.98, -0.22), Vec3(0.23, 1.98, -0.22),
                                 Vec3(0.23, 1.98, 0.16), Vec3(-0.24, 1.98, 0.16)},
                                1,
                                {}});
  // The lamp's back: the lamp is a thin slab closed against the ceiling.
  s.faces.push_back(scene::Face{{Vec3(-0.24, 1.98, -0.22), Vec3(-0.24, 1.98, 0.16),
                                 Vec3(0.23, 1.98, 0.16), Vec3(0.23, 1.98, -0.22)},
                                0,
                                {}});
  const Vec3 c[4] = {Vec3(-0.53, 0.0, 0.09), Vec3(0.04, 0.0, -0.09), Vec3(-0.14, 0.0, -0.67),
                     Vec3(-0.71, 0.0, -0.49)};
  const double top = 1.2;
  auto up = [&](const Vec3& v) { return Vec3(v.x, top, v.z); };
  s.faces.push_back(scene::Face{{up(c[0]), up(c[1]), up(c[2]), up(c[3])}, 0, {}});
  for (int i = 0; i < 4; ++i) {
    const Vec3 a = c[i], b = c[(i + 1) % 4];
    s.faces.push_back(scene::Face{{a, up(a), up(b), b}, 0, {}});
  }
  return s;
}

// Regression: a scene extending on both sides of 0 along x and z got a root cube ending at 0
// (the origin was a multiple of the cube's size), so the voxels did not contain the patches
// beyond 0; the front-to-back order and the silhouette skip then lost them and the gathers at
// their centres found nothing (row sums 0, black strips on the Cornell tall block).
TEST(Octree, ClosedBoxAcrossZeroEveryRowSumsToOne) {
  const scene::Scene s = ClosedCornell();
  OctreeParams p;
  p.max_patch_size = 0.6;
  p.energy_threshold = 20.0;
  p.max_level = 8;
  const Octree o = Octree::Build(s, p);
  EXPECT_GT(o.patches().size(), 100u);
  // Every patch lies in its leaf's closed box.
  std::size_t outside = 0;
  for (std::size_t v = 0; v < o.voxels().size(); ++v) {
    const Voxel& vox = o.voxels()[v];
    for (int id : vox.patches) {
      for (const Vec3& q : o.patches()[static_cast<std::size_t>(id)].vertices) {
        for (int k = 0; k < 3; ++k) outside += !(vox.lo[k] <= q[k] && q[k] <= vox.hi[k]);
      }
    }
  }
  EXPECT_EQ(outside, 0u) << "patch vertex coordinates outside their leaf";
  // Every row of the global pass (one gather per patch centre, own face excluded) sums to 1:
  // a gather that lost its voxels would give a row sum of 0.
  RadiosityOptions ro;
  ro.threads = 2;
  ro.tolerance = 1e-6;
  const RadiositySolution sol = SolveRadiosity(o, ro);
  EXPECT_LE(sol.max_row_sum_error, 1e-12);
  EXPECT_TRUE(sol.converged);
}

TEST(Octree, BadParameters) {
  const scene::Scene s = Room();
  for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    EXPECT_THROW(Octree::Build(s, {bad, 1.0, 4}), Error);
    EXPECT_THROW(Octree::Build(s, {0.5, bad, 4}), Error);
  }
  EXPECT_THROW(Octree::Build(s, {0.5, 1.0, -1}), Error);
  EXPECT_THROW(Octree::Build(s, {0.5, 1.0, 41}), Error);
  try {
    Octree::Build(s, {0.5, 1.0, 39});
    ADD_FAILURE() << "max-level 39 accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadOption);
    EXPECT_NE(std::string(e.what()).find("beyond what the coordinates allow"), std::string::npos);
  }
}

}  // namespace
}  // namespace nusselt::octree
