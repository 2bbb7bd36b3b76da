// hemisphere/test/coverage_test.cc — exact visibility on closed scenes: the visible fragments'
// form factors sum to 1 (the invariant of docs/ARCHITECTURE.md), whatever the degeneracies, and do
// not depend on the input order.
#include "nusselt/hemisphere/coverage.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <string>

#include "nusselt/hemisphere/form_factor.h"
#include "nusselt/hemisphere/polygon_bsp.h"
#include "nusselt/hemisphere/projection.h"
#include "nusselt/test_support/shapes.h"

namespace nusselt::hemisphere {
namespace {

// A quad (a, a + u, a + u + v, a + v): counter-clockwise seen from the side u x v points to.
ScenePolygon Quad(const Vec3& a, const Vec3& u, const Vec3& v, int id) {
  return ScenePolygon{{a, a + u, a + u + v, a + v}, id};
}

// Axis-aligned box [lo, hi] with faces facing inward (inward = true) or outward; each face split
// into nu x nv patches.
void AddBox(std::vector<ScenePolygon>& s, const Vec3& lo, const Vec3& hi, bool inward, int nu,
            int nv, int& id) {
  for (std::vector<Vec3>& q : test_support::BoxQuads(lo, hi, inward, nu, nv)) {
    s.push_back(ScenePolygon{std::move(q), id++});
  }
}

struct Result {
  double ff_sum = 0, sa_sum = 0;
  std::map<int, double> ff_by_id;
  bool fully_covered = false;
  std::size_t fragments = 0;
};

Result Visibility(const std::vector<ScenePolygon>& scene, const Vec3& x, const Vec3& n,
                  const PolygonBspOptions& options = {}) {
  PolygonBsp bsp(scene, options);
  CoverageBsp cover(x, n);
  Result r;
  std::vector<VisibleFragment> vis;
  bsp.FrontToBack(x, [&](const ScenePolygon& p) {
    const Projection pr = ProjectConvex(x, p.vertices);
    if (pr.polygon.empty()) return true;
    cover.Insert(ClipToHemisphere(x, n, pr.polygon), p.id, &vis);
    return !cover.FullyCovered();
  });
  for (const VisibleFragment& f : vis) {
    const std::vector<Vec3> d = f.polygon.Directions(x);
    const PolygonMeasure m = Measure(d, n);
    r.ff_sum += m.form_factor;
    r.sa_sum += m.solid_angle;
    r.ff_by_id[f.id] += m.form_factor;
  }
  r.fully_covered = cover.FullyCovered();
  r.fragments = vis.size();
  return r;
}

Vec3 RandomUnit(std::mt19937_64& g) {
  std::normal_distribution<double> nd;
  Vec3 v(nd(g), nd(g), nd(g));
  return v / std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
}

TEST(Coverage, RoomFormFactorsSumToOne) {
  std::vector<ScenePolygon> room;
  int id = 0;
  AddBox(room, Vec3(0.0), Vec3(1.0), true, 1, 1, id);
  std::mt19937_64 g(1);
  std::uniform_real_distribution<double> u(0.01, 0.99);
  for (int i = 0; i < 200; ++i) {
    const Vec3 x(u(g), u(g), u(g));
    const Vec3 n = RandomUnit(g);
    const Result r = Visibility(room, x, n);
    ASSERT_NEAR(r.ff_sum, 1.0, 1e-12) << i;
    ASSERT_NEAR(r.sa_sum, 2 * std::numbers::pi, 1e-11) << i;
    EXPECT_TRUE(r.fully_covered) << i;
  }
}

TEST(Coverage, TJunctionsAndPointsNearWalls) {
  // Walls split into different grids: vertices of one patch lie on the edges of the adjacent
  // walls' patches (T-junctions along every room edge).
  std::vector<ScenePolygon> room;
  int id = 0;
  AddBox(room, Vec3(0.0), Vec3(2.0, 1.0, 1.5), true, 3, 2, id);
  std::mt19937_64 g(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    Vec3 x(2.0 * u(g), u(g), 1.5 * u(g));
    if (i % 3 == 0) x.z = 1e-6;        // 1e-6 above the floor
    if (i % 3 == 1) x.x = 2.0 - 1e-6;  // 1e-6 from a wall
    Vec3 n = RandomUnit(g);
    if (i % 4 == 0) n = Vec3(1e-9, 1.0, 0.0);  // nearly parallel to the floor and side walls
    if (i % 3 == 0) n = Vec3(0.3, -0.2, 1.0);  // looking up from near the floor
    const Result r = Visibility(room, x, n);
    ASSERT_NEAR(r.ff_sum, 1.0, 1e-12) << i << " x=" << x.x << "," << x.y << "," << x.z;
  }
}

TEST(Coverage, CoplanarOverlapsAndInterpenetratingBoxes) {
  std::vector<ScenePolygon> scene;
  int id = 0;
  AddBox(scene, Vec3(0.0), Vec3(4.0), true, 2, 2, id);
  // A rug lying exactly on the floor, overlapping floor patches (coplanar overlap).
  scene.push_back(Quad(Vec3(0.5, 0.5, 0.0), Vec3(2.0, 0.0, 0.0), Vec3(0.0, 1.5, 0.0), id++));
  // Two boxes through each other, and one through the floor and a wall.
  AddBox(scene, Vec3(1.0, 1.0, 1.0), Vec3(2.0, 2.0, 2.0), false, 1, 1, id);
  AddBox(scene, Vec3(1.5, 1.2, 1.3), Vec3(2.6, 1.8, 2.4), false, 1, 1, id);
  AddBox(scene, Vec3(3.0, 3.0, -0.5), Vec3(4.5, 3.5, 1.0), false, 1, 1, id);
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(0.05, 3.95);
  int tested = 0;
  for (int i = 0; i < 200 && tested < 60; ++i) {
    const Vec3 x(u(g), u(g), u(g));
    const auto inside = [&](const Vec3& lo, const Vec3& hi) {
      return x.x > lo.x && x.x < hi.x && x.y > lo.y && x.y < hi.y && x.z > lo.z && x.z < hi.z;
    };
    if (inside(Vec3(1.0), Vec3(2.0)) || inside(Vec3(1.5, 1.2, 1.3), Vec3(2.6, 1.8, 2.4)) ||
        inside(Vec3(3.0, 3.0, -0.5), Vec3(4.5, 3.5, 1.0))) {
      continue;
    }
    ++tested;
    const Vec3 n = RandomUnit(g);
    const Result r = Visibility(scene, x, n);
    ASSERT_NEAR(r.ff_sum, 1.0, 1e-12) << i;
    // Order independence: a shuffled scene gives the same form factor for every face.
    std::vector<ScenePolygon> shuffled = scene;
    std::shuffle(shuffled.begin(), shuffled.end(), g);
    const Result s = Visibility(shuffled, x, n);
    ASSERT_NEAR(s.ff_sum, 1.0, 1e-12) << i;
    for (const auto& [face, ff] : r.ff_by_id) {
      const double other = s.ff_by_id.count(face) ? s.ff_by_id.at(face) : 0.0;
      // The rug and the floor patches it overlaps are coplanar: which one is credited with the
      // overlap depends on the order (documented); every other face must agree.
      // Floor patches are ids 16..19 (axis z, side 0, 2 x 2 patches), the rug is 24.
      if ((face >= 16 && face <= 19) || face == 24) continue;
      EXPECT_NEAR(ff, other, 1e-12 * std::max(1.0, std::fabs(ff))) << "face " << face;
    }
  }
  EXPECT_GE(tested, 30);
}

// A room [lo, hi] with inward walls where wall k (order -x, +x, -y, +y, -z, +z, as BoxQuads) is
// cut into grid[k] = {nu, nv} patches: neighbouring walls cut their common edge differently, so
// the mesh has T-junctions along every room edge. The id of a patch is 100 * wall + index.
std::vector<ScenePolygon> PatchedRoom(const Vec3& lo, const Vec3& hi,
                                      const std::array<std::array<int, 2>, 6>& grid) {
  std::vector<ScenePolygon> room;
  for (int k = 0; k < 6; ++k) {
    const auto quads = test_support::BoxQuads(lo, hi, true, grid[k][0], grid[k][1]);
    const std::size_t per = static_cast<std::size_t>(grid[k][0] * grid[k][1]);
    for (std::size_t i = 0; i < per; ++i) {
      room.push_back(ScenePolygon{quads[k * per + i], 100 * k + static_cast<int>(i)});
    }
  }
  return room;
}

// Inserts every polygon front to back (no early stop) and reports, besides the sums, after how
// many insertions FullyCovered() first held (-1: never) and after how many the last visible
// fragment came.
struct FullResult {
  Result r;
  int covered_after = -1;
  int last_visible = 0;
  int inserted = 0;
};
FullResult VisibilityAll(const std::vector<ScenePolygon>& scene, const Vec3& x, const Vec3& n) {
  PolygonBsp bsp(scene);
  CoverageBsp cover(x, n);
  FullResult out;
  std::vector<VisibleFragment> vis;
  bsp.FrontToBack(x, [&](const ScenePolygon& p) {
    const Projection pr = ProjectConvex(x, p.vertices);
    ++out.inserted;
    if (!pr.polygon.empty() && cover.Insert(ClipToHemisphere(x, n, pr.polygon), p.id, &vis) > 0) {
      out.last_visible = out.inserted;
    }
    if (out.covered_after < 0 && cover.FullyCovered()) out.covered_after = out.inserted;
    return true;
  });
  for (const VisibleFragment& f : vis) {
    const PolygonMeasure m = Measure(f.polygon.Directions(x), n);
    out.r.ff_sum += m.form_factor;
    out.r.sa_sum += m.solid_angle;
    out.r.ff_by_id[f.id] += m.form_factor;
  }
  out.r.fully_covered = cover.FullyCovered();
  out.r.fragments = vis.size();
  return out;
}

TEST(Coverage, TJunctionRoomsAreFullyCovered) {
  // The stop is topological, so it must fire on T-junction meshes (coincident circles from edges
  // with different endpoints), and what is visible must not change: each wall's form factor, the
  // sum of its patches', equals the form factor of the same wall as one quad (a mesh without
  // T-junctions, an independent computation), and they sum to 1.
  const std::array<std::array<std::array<int, 2>, 6>, 4> grids = {{
      {{{3, 2}, {3, 2}, {3, 2}, {3, 2}, {3, 2}, {3, 2}}},
      {{{1, 1}, {2, 3}, {4, 1}, {1, 5}, {3, 3}, {2, 2}}},
      {{{5, 3}, {1, 2}, {2, 1}, {3, 4}, {1, 3}, {7, 2}}},
      {{{2, 2}, {3, 3}, {4, 4}, {5, 5}, {1, 6}, {6, 1}}},
  }};
  // Sides divisible by every patch count used (420 = 4 * 3 * 5 * 7, scaled by 2^-8), so every
  // patch corner is exact and each wall is tiled without gaps: a room cut at rounded corners has
  // real slivers of positive area between patches, which FullyCovered() rightly reports.
  const Vec3 lo(0.0), hi(420.0 / 256, 210.0 / 256, 315.0 / 256);
  std::vector<ScenePolygon> whole;
  for (int k = 0; k < 6; ++k) {
    whole.push_back(ScenePolygon{test_support::BoxQuads(lo, hi, true, 1, 1)[k], k});
  }
  std::mt19937_64 g(10);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& grid : grids) {
    const std::vector<ScenePolygon> room = PatchedRoom(lo, hi, grid);
    for (int i = 0; i < 40; ++i) {
      Vec3 x(hi.x * u(g), hi.y * u(g), hi.z * u(g));
      if (i % 4 == 0) x.z = 1e-6;                 // 1e-6 above the floor
      if (i % 4 == 1) x.x = hi.x - 1e-6;          // 1e-6 from a wall
      if (i % 4 == 2) x = Vec3(1e-6, 1e-6, x.z);  // 1e-6 from a room edge (two walls)
      Vec3 n = RandomUnit(g);
      if (i % 5 == 0) n = Vec3(0.0, 0.0, 1.0);                 // the floor's normal
      if (i % 5 == 1) n = Vec3(1e-9, 1.0, 0.0);                // nearly parallel to two walls
      if (i % 4 == 1 && i % 5 == 2) n = Vec3(-1.0, 0.0, 0.0);  // facing away from the near wall
      const std::string where = "x=" + std::to_string(x.x) + "," + std::to_string(x.y) + "," +
                                std::to_string(x.z) + " n=" + std::to_string(n.x) + "," +
                                std::to_string(n.y) + "," + std::to_string(n.z);
      const FullResult all = VisibilityAll(room, x, n);
      ASSERT_TRUE(all.r.fully_covered)
          << where << " ff " << (all.r.ff_sum - 1.0) << " frags " << all.r.fragments;
      ASSERT_NEAR(all.r.ff_sum, 1.0, 1e-12) << where;
      // It fires as soon as the last visible fragment is in.
      ASSERT_EQ(all.covered_after, all.last_visible) << where;
      // The early stop (what the exact local pass does) gives the same fragments.
      const Result stop = Visibility(room, x, n);
      ASSERT_TRUE(stop.fully_covered) << where;
      ASSERT_EQ(stop.fragments, all.r.fragments) << where;
      ASSERT_NEAR(stop.ff_sum, all.r.ff_sum, 1e-15) << where;
      // Per wall, against the undivided room.
      const Result ref = Visibility(whole, x, n);
      ASSERT_TRUE(ref.fully_covered) << where;
      for (int k = 0; k < 6; ++k) {
        double wall = 0.0;
        for (const auto& [id, ff] : all.r.ff_by_id) {
          if (id / 100 == k) wall += ff;
        }
        const double expect = ref.ff_by_id.count(k) ? ref.ff_by_id.at(k) : 0.0;
        EXPECT_NEAR(wall, expect, 1e-12) << where << " wall " << k;
      }
    }
  }
}

// The brute-force answer to "is q covered?": insert q into a copy without occluding, count its
// visible fragments, and check their measure is positive when there are any.
bool CoveredByInsertion(const CoverageBsp& cover, const ConvexPolygon& q, const Vec3& n) {
  CoverageBsp copy = cover;
  std::vector<VisibleFragment> vis;
  copy.Insert(q, 0, &vis, false);
  double sa = 0.0;
  for (const VisibleFragment& f : vis)
    sa += Measure(f.polygon.Directions(cover.x()), n).solid_angle;
  EXPECT_EQ(vis.empty(), !(sa > 0.0));
  return vis.empty();
}

TEST(Coverage, CoversAgreesWithInsertion) {
  // A T-junction room with two boxes inside. Queries, after every few insertions of a
  // front-to-back pass: every scene polygon (covered exactly when inserted or hidden; shared
  // boundaries are not gaps), random triangles around x, and the boxes of a 4 x 4 x 4 voxel grid
  // (CoversBox against the insertion of its six faces).
  // The side 420 / 128 makes every patch corner exact (a watertight room), see above; the voxel
  // grid reaches beyond the walls, where everything ends up covered.
  std::vector<ScenePolygon> scene =
      PatchedRoom(Vec3(0.0), Vec3(420.0 / 128), {{{3, 2}, {1, 4}, {2, 2}, {5, 1}, {3, 3}, {7, 1}}});
  int id = 1000;
  AddBox(scene, Vec3(1.0, 1.0, 1.0), Vec3(2.0, 2.0, 2.0), false, 2, 1, id);
  AddBox(scene, Vec3(2.5, 0.5, 0.0), Vec3(3.5, 1.5, 1.0), false, 1, 3, id);
  const PolygonBsp bsp(scene);
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> u(0.05, 3.2);
  int covered = 0, uncovered = 0;
  for (int i = 0; i < 12; ++i) {
    Vec3 x(u(g), u(g), u(g));
    if (x.x > 1.0 && x.x < 2.0 && x.y > 1.0 && x.y < 2.0 && x.z > 1.0 && x.z < 2.0) continue;
    if (x.x > 2.5 && x.x < 3.5 && x.y > 0.5 && x.y < 1.5 && x.z < 1.0) continue;
    if (i % 3 == 0) x.z = 1e-6;
    const Vec3 n = i % 2 ? RandomUnit(g) : Vec3(0.0, 0.0, 1.0);
    CoverageBsp cover(x, n);
    std::vector<ConvexPolygon> projected;
    for (const ScenePolygon& p : scene) {
      const Projection pr = ProjectConvex(x, p.vertices);
      if (!pr.polygon.empty()) projected.push_back(pr.polygon);
    }
    int inserted = 0;
    const auto check = [&] {
      for (const ConvexPolygon& q : projected) {
        const bool c = cover.Covers(q);
        ASSERT_EQ(c, CoveredByInsertion(cover, q, n)) << i << " after " << inserted;
        (c ? covered : uncovered) += 1;
      }
      std::normal_distribution<double> nd(0.0, 1.0);
      for (int t = 0; t < 20; ++t) {
        std::vector<Vec3> tri;
        for (int k = 0; k < 3; ++k) tri.push_back(x + Vec3(nd(g), nd(g), nd(g)));
        const Projection pr = ProjectConvex(x, tri);
        if (pr.polygon.empty()) continue;
        const bool c = cover.Covers(pr.polygon);
        ASSERT_EQ(c, CoveredByInsertion(cover, pr.polygon, n)) << i << " after " << inserted;
        (c ? covered : uncovered) += 1;
      }
      for (int a = 0; a < 4; ++a) {
        for (int b = 0; b < 4; ++b) {
          for (int c = 0; c < 4; ++c) {
            const Vec3 lo(a, b, c), hi(a + 1.0, b + 1.0, c + 1.0);
            bool brute = true;
            for (const std::vector<Vec3>& f : test_support::BoxQuads(lo, hi, false)) {
              const Projection pr = ProjectConvex(x, f);
              if (!pr.polygon.empty() && !CoveredByInsertion(cover, pr.polygon, n)) brute = false;
            }
            const bool fast = cover.CoversBox(lo, hi);
            ASSERT_EQ(fast, brute) << i << " after " << inserted << " box " << a << b << c;
            (fast ? covered : uncovered) += 1;
          }
        }
      }
    };
    check();
    bsp.FrontToBack(x, [&](const ScenePolygon& p) {
      const Projection pr = ProjectConvex(x, p.vertices);
      if (!pr.polygon.empty()) cover.Insert(ClipToHemisphere(x, n, pr.polygon), p.id, nullptr);
      if (++inserted % 7 == 0) check();
      return !HasFatalFailure();
    });
    check();
    ASSERT_TRUE(cover.FullyCovered()) << i;
    // Fully covered: everything is covered.
    for (const ConvexPolygon& q : projected) ASSERT_TRUE(cover.Covers(q)) << i;
  }
  // Both answers occur often (the test would not notice a constant answer otherwise).
  EXPECT_GT(covered, 1000);
  EXPECT_GT(uncovered, 1000);
}

// A UV sphere of centre c and radius r: `rings` x `segments` triangles, facing outward.
void AddSphere(std::vector<ScenePolygon>& s, const Vec3& c, double r, int rings, int segments,
               int& id) {
  const auto at = [&](int i, int j) {
    const double th = std::numbers::pi * i / rings, ph = 2 * std::numbers::pi * j / segments;
    return c + r * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      const Vec3 a = at(i, j), b = at(i + 1, j), cc = at(i + 1, j + 1), d = at(i, j + 1);
      if (i > 0) s.push_back(ScenePolygon{{a, b, d}, id++});
      if (i + 1 < rings) s.push_back(ScenePolygon{{b, cc, d}, id++});
    }
  }
}

TEST(Coverage, SplitterChoicesGiveTheSameVisibility) {
  // The default splitter choice (thin sides first, through a box hierarchy) and the earlier one
  // build different trees; both orders are front to back, so every face gets the same form
  // factor (up to the rounding of the split points), and a closed room sums to 1. The scene is
  // big enough for the pool of the default build (more than 64 pieces) and has curved parts
  // (thin sides), interpenetrating boxes (splits) and coplanar overlaps.
  std::vector<ScenePolygon> scene;
  int id = 0;
  AddBox(scene, Vec3(0.0), Vec3(4.0), true, 3, 3, id);
  AddSphere(scene, Vec3(1.2, 2.6, 1.4), 0.7, 10, 16, id);
  AddSphere(scene, Vec3(2.9, 1.1, 2.5), 0.5, 8, 12, id);
  AddBox(scene, Vec3(1.0, 0.5, 0.0), Vec3(2.5, 1.5, 1.0), false, 2, 2, id);
  AddBox(scene, Vec3(2.0, 1.0, 0.5), Vec3(3.0, 3.5, 1.5), false, 1, 2, id);
  scene.push_back(Quad(Vec3(0.5, 0.5, 0.0), Vec3(2.0, 0.0, 0.0), Vec3(0.0, 1.5, 0.0), id++));
  for (std::size_t k = 0; k < scene.size(); ++k) scene[k].rank = static_cast<int>(k);
  const PolygonBsp thin(scene, PolygonBspOptions{SplitterChoice::kThinSide});
  const PolygonBsp scored(scene, PolygonBspOptions{SplitterChoice::kScoredSample});
  EXPECT_GT(thin.split_count(), 0u);
  std::mt19937_64 g(12);
  std::uniform_real_distribution<double> u(0.05, 3.95);
  int tested = 0;
  for (int i = 0; i < 100 && tested < 16; ++i) {
    const Vec3 x(u(g), u(g), u(g));
    const auto in_sphere = [&](const Vec3& c, double r) {
      const Vec3 d = x - c;
      return d.x * d.x + d.y * d.y + d.z * d.z < (r + 0.05) * (r + 0.05);
    };
    const auto in_box = [&](const Vec3& lo, const Vec3& hi) {
      return x.x > lo.x && x.x < hi.x && x.y > lo.y && x.y < hi.y && x.z > lo.z && x.z < hi.z;
    };
    if (in_sphere(Vec3(1.2, 2.6, 1.4), 0.7) || in_sphere(Vec3(2.9, 1.1, 2.5), 0.5) ||
        in_box(Vec3(1.0, 0.5, 0.0), Vec3(2.5, 1.5, 1.0)) ||
        in_box(Vec3(2.0, 1.0, 0.5), Vec3(3.0, 3.5, 1.5))) {
      continue;
    }
    ++tested;
    const Vec3 n = RandomUnit(g);
    const Result a = Visibility(scene, x, n, PolygonBspOptions{SplitterChoice::kThinSide});
    const Result b = Visibility(scene, x, n, PolygonBspOptions{SplitterChoice::kScoredSample});
    ASSERT_NEAR(a.ff_sum, 1.0, 1e-12) << i;
    ASSERT_NEAR(b.ff_sum, 1.0, 1e-12) << i;
    for (const auto& [face, ff] : a.ff_by_id) {
      const double other = b.ff_by_id.count(face) ? b.ff_by_id.at(face) : 0.0;
      EXPECT_NEAR(ff, other, 1e-12) << i << " face " << face;
    }
    for (const auto& [face, ff] : b.ff_by_id) {
      if (!a.ff_by_id.count(face)) {
        EXPECT_NEAR(ff, 0.0, 1e-12) << i << " face " << face;
      }
    }
  }
  EXPECT_GE(tested, 12);
}

}  // namespace
}  // namespace nusselt::hemisphere
